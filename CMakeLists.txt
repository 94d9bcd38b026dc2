cmake_minimum_required(VERSION 3.20)
project(stewart VERSION 0.1.0 LANGUAGES C CXX)  # C is needed by FindHDF5

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(STEWART_BUILD_APP "Build stewart-run and the tests through it" ON)
option(STEWART_BUILD_TESTS "Build the GoogleTest suite" ON)
# OFF: only the tests through stewart-run, the Python module's and the layout
# rules; scripts/test builds build/ so, and runs the libraries' tests (label
# unit) once, under the sanitizers, in build-asan/.
option(STEWART_BUILD_UNIT_TESTS "Build the libraries' GoogleTest cases (ctest label unit)" ON)
option(STEWART_BUILD_BENCHMARKS "Build the Google Benchmark executables" ON)
option(STEWART_WERROR "Treat warnings as errors" OFF)

add_compile_options(-Wall -Wextra)
if(STEWART_WERROR)
  add_compile_options(-Werror)
endif()

# Sanitizers for a second build directory (scripts/test-sanitizers):
# -DSTEWART_SANITIZE=address,undefined compiles and links everything with
# -fsanitize=address,undefined; any report aborts (-fno-sanitize-recover).
set(STEWART_SANITIZE "" CACHE STRING
    "Comma-separated -fsanitize= list (e.g. address,undefined); empty: none")
if(STEWART_SANITIZE)
  add_compile_options(-fsanitize=${STEWART_SANITIZE} -fno-omit-frame-pointer
                      -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${STEWART_SANITIZE})
  if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    # Line tables only (the last -g wins): faster to compile than the build
    # type's full -g, and reports keep their file:line stacks. (-O1 compiles
    # faster still but runs the Eigen-heavy tests three times as slowly.)
    add_compile_options(-gline-tables-only)
  endif()
endif()

# The libFuzzer target of the spec loader, tests/fuzz/spec_fuzz (clang; used
# with STEWART_SANITIZE=address,undefined by scripts/fuzz, in the same
# build-asan/ as scripts/test-sanitizers, so that one build serves both).
# Only the spec loader (stewart_spec) and the target carry the fuzzer's
# coverage instrumentation: it guides the search through the code under
# test, and keeps its comparison hooks out of the simulation the other
# tests run.
option(STEWART_BUILD_FUZZER "Build the libFuzzer target tests/fuzz/spec_fuzz (clang)" OFF)
if(STEWART_BUILD_FUZZER AND NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "STEWART_BUILD_FUZZER needs clang (libFuzzer): configure with "
                      "-DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang")
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
include(cmake/sundials_from_source.cmake)  # find_package(SUNDIALS): CVODE at -O2
include(cmake/third_party.cmake)  # stewart::cvode, ::hdf5, ::zlib, ::yaml_cpp

add_subdirectory(lib)
if(STEWART_BUILD_APP)
  add_subdirectory(app)
endif()

if(STEWART_BUILD_TESTS)
  find_package(GTest REQUIRED)
  enable_testing()
  add_subdirectory(tests)
endif()
if(STEWART_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
if(STEWART_BUILD_FUZZER)
  add_subdirectory(tests/fuzz)
endif()

# The Python module (python/, doc/python.md), against Debian's interpreter
# (another python3 may come first on PATH). Not under the sanitizers: an
# instrumented module cannot load into an uninstrumented interpreter.
set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python the module is built for")
find_package(Python3 COMPONENTS Interpreter Development.Module QUIET)
if(Python3_FOUND)
  find_package(pybind11 2.6 CONFIG QUIET)
endif()
if(pybind11_FOUND AND NOT STEWART_SANITIZE)
  set(stewart_python_default ON)
else()
  set(stewart_python_default OFF)
endif()
option(STEWART_BUILD_PYTHON "Build the Python module stewart (pybind11)" ${stewart_python_default})
if(STEWART_BUILD_PYTHON)
  if(NOT pybind11_FOUND)
    message(FATAL_ERROR "STEWART_BUILD_PYTHON needs pybind11 (Debian: pybind11-dev python3-pybind11)")
  endif()
  add_subdirectory(python)
endif()
