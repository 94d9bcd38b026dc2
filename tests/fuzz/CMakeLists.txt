# The libFuzzer target of the spec loader and the --set parser (spec_fuzz.cc),
# added by the top-level CMakeLists.txt when configured with
# -DSTEWART_BUILD_FUZZER=ON and clang. scripts/fuzz configures and builds it
# in build-asan/ with ASan + UBSan (the build scripts/test-sanitizers runs
# the suite in): the spec loader (stewart_spec) carries the fuzzer's
# coverage instrumentation, every library the sanitizers; yaml-cpp, SUNDIALS
# and the C++ standard library are Debian's uninstrumented builds.
target_compile_options(stewart_spec PRIVATE -fsanitize=fuzzer-no-link)
add_executable(spec_fuzz spec_fuzz.cc)
target_compile_options(spec_fuzz PRIVATE -fsanitize=fuzzer-no-link)
target_link_libraries(spec_fuzz PRIVATE stewart_spec)
target_link_options(spec_fuzz PRIVATE -fsanitize=fuzzer)
# yaml-cpp: only for the target's work-budget estimate (spec_fuzz.cc).
target_link_libraries(spec_fuzz PRIVATE stewart::yaml_cpp)
