# Google Benchmark executables (not ctest): one per bench/*_bench.cc.
file(GLOB STEWART_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cc)
foreach(source ${STEWART_BENCH_SOURCES})
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE stewart_sim benchmark::benchmark)
endforeach()
target_link_libraries(closed_loop_bench PRIVATE stewart_io)  # the traced scenario
