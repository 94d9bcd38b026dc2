find_package(CLI11 2.1 REQUIRED)

set(STEWART_VERSION_HEADER ${CMAKE_CURRENT_BINARY_DIR}/generated/stewart/version.h)
add_custom_target(stewart_version
  COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR} -DOUT=${STEWART_VERSION_HEADER}
          -DVERSION=${PROJECT_VERSION} -P ${PROJECT_SOURCE_DIR}/cmake/version.cmake
  BYPRODUCTS ${STEWART_VERSION_HEADER}
  COMMENT "" VERBATIM)

add_executable(stewart-run stewart_run.cc estimate_command.cc process_memory.cc)
add_dependencies(stewart-run stewart_version)
target_include_directories(stewart-run PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(stewart-run PRIVATE stewart_experiment CLI11::CLI11)
# Which CVODE is linked (cmake/sundials_from_source.cmake), for --version.
target_compile_definitions(stewart-run PRIVATE "STEWART_CVODE_BUILD=\"${STEWART_CVODE_BUILD}\"")
install(TARGETS stewart-run RUNTIME DESTINATION bin)

# The C++ runtime linked into the executable too, when the third-party
# libraries are (cmake/third_party.cmake): then the dynamic loader does not
# relocate libstdc++ and resolve its symbols at every start, which would be
# a third of the start-up of `stewart-run --version` (doc/benchmarks.md,
# "Measurements behind design choices"). GCC's runtime library exception
# allows it. Not under the sanitizers, whose runtimes replace parts of the
# C++ runtime.
if(STEWART_STATIC_THIRD_PARTY AND NOT STEWART_SANITIZE)
  target_link_options(stewart-run PRIVATE -static-libstdc++ -static-libgcc)
endif()
