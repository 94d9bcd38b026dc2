# Standalone project: the libFuzzer target of the spec loader (spec_fuzz.cc).
# Not part of the default build; scripts/fuzz configures it with clang into
# build-fuzz/:
#   cmake -S tests/fuzz -B build-fuzz -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang
# Every library it links (stewart_spec and below, from lib/) is compiled with
# the fuzzer's coverage instrumentation plus ASan and UBSan; yaml-cpp, SUNDIALS
# and the C++ standard library are Debian's uninstrumented builds.
cmake_minimum_required(VERSION 3.20)
project(stewart_fuzz LANGUAGES C CXX)  # C is needed by FindHDF5 (in lib/)

if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "tests/fuzz needs clang (libFuzzer): configure with "
                      "-DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang")
endif()
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()
# The usual fuzzing flags (as OSS-Fuzz): -O1 and line tables only, faster to
# compile than -O2 -g; assertions stay on (no -DNDEBUG).
set(CMAKE_C_FLAGS_RELWITHDEBINFO "-O1 -gline-tables-only")
set(CMAKE_CXX_FLAGS_RELWITHDEBINFO "-O1 -gline-tables-only")
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)

set(STEWART_FUZZ_SANITIZERS address,undefined)
add_compile_options(-fsanitize=fuzzer-no-link,${STEWART_FUZZ_SANITIZERS}
                    -fno-omit-frame-pointer -fno-sanitize-recover=all)
add_link_options(-fsanitize=${STEWART_FUZZ_SANITIZERS})

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(SUNDIALS 6.4 REQUIRED COMPONENTS cvode)

get_filename_component(STEWART_ROOT ${CMAKE_CURRENT_SOURCE_DIR}/../.. ABSOLUTE)
# Only the targets spec_fuzz needs are built (EXCLUDE_FROM_ALL).
add_subdirectory(${STEWART_ROOT}/lib ${CMAKE_CURRENT_BINARY_DIR}/lib EXCLUDE_FROM_ALL)

# The libraries below the spec are only called to validate a resolved run:
# -O0 (the last -O wins) compiles their Eigen code about 1.3 times as fast
# as -O1 and costs the fuzzer little speed.
target_compile_options(stewart_core PRIVATE -O0)
target_compile_options(stewart_sim PRIVATE -O0)

add_executable(spec_fuzz spec_fuzz.cc)
target_link_libraries(spec_fuzz PRIVATE stewart_spec)
target_link_options(spec_fuzz PRIVATE -fsanitize=fuzzer)
# yaml-cpp: only for the target's work-budget estimate (spec_fuzz.cc).
target_link_libraries(spec_fuzz PRIVATE yaml-cpp)
