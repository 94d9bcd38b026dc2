# One test executable per tests/<module>/<name>_test.cc, registered with ctest.
include(GoogleTest)

add_library(stewart_test_utils INTERFACE)
target_include_directories(stewart_test_utils INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(stewart_test_utils INTERFACE stewart_sim GTest::gtest GTest::gtest_main)

function(stewart_add_test source)
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE stewart_test_utils ${ARGN})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

file(GLOB STEWART_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*/*_test.cc)
foreach(source ${STEWART_TEST_SOURCES})
  stewart_add_test(${source})
endforeach()
