cmake_minimum_required(VERSION 3.20)
project(stewart VERSION 0.1.0 LANGUAGES C CXX)  # C is needed by FindHDF5

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(STEWART_BUILD_TESTS "Build the GoogleTest suite" ON)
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
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(SUNDIALS 6.4 REQUIRED COMPONENTS cvode)

add_subdirectory(lib)
add_subdirectory(app)

if(STEWART_BUILD_TESTS)
  find_package(GTest REQUIRED)
  enable_testing()
  add_subdirectory(tests)
endif()
if(STEWART_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
