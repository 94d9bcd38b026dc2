# Google Benchmark executables (not ctest): one per bench/*_bench.cc, each
# with cvode_context.cc, which names the CVODE linked (STEWART_CVODE_BUILD,
# cmake/sundials_from_source.cmake) in the benchmark's context.
add_library(stewart_bench_cvode_context OBJECT cvode_context.cc)
target_link_libraries(stewart_bench_cvode_context PRIVATE benchmark::benchmark)
target_compile_definitions(stewart_bench_cvode_context PRIVATE
                           "STEWART_CVODE_BUILD=\"${STEWART_CVODE_BUILD}\"")
file(GLOB STEWART_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cc)
foreach(source ${STEWART_BENCH_SOURCES})
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source} $<TARGET_OBJECTS:stewart_bench_cvode_context>)
  target_link_libraries(${name} PRIVATE stewart_sim benchmark::benchmark)
endforeach()
target_link_libraries(closed_loop_bench PRIVATE stewart_io)  # the traced scenario
target_compile_options(floor_bench PRIVATE -O2)  # the floor is defined at -O2
# Not a Google Benchmark: the accuracy study of plant.method.
add_executable(plant_accuracy plant_accuracy.cc)
target_link_libraries(plant_accuracy PRIVATE stewart_sim)
target_compile_definitions(plant_accuracy PRIVATE "STEWART_CVODE_BUILD=\"${STEWART_CVODE_BUILD}\"")
target_link_libraries(sample_parts_bench PRIVATE stewart_io)  # the trace part
