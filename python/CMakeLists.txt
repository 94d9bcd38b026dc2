# The Python module stewart (doc/python.md): python/stewart/__init__.py and
# the extension stewart._stewart, built into build/python/stewart/ so that
# PYTHONPATH=build/python /usr/bin/python3 -c "import stewart" works, and
# installed by `cmake --install` into STEWART_PYTHON_INSTALL_DIR.
#
# A shared object needs position-independent code throughout: the project's
# libraries are compiled PIC for it (lib/CMakeLists.txt), SUNDIALS from
# source is built PIC (cmake/sundials_from_source.cmake), and yaml-cpp,
# whose Debian archive is not PIC, is linked as Debian's shared library
# (STEWART_SHARED_THIRD_PARTY, cmake/third_party.cmake). The module avoids
# io/'s writers, so it links no HDF5: it gathers the trace's datasets in
# memory from io/trace_columns.cc, compiled in.

pybind11_add_module(stewart_python MODULE NO_EXTRAS
  module.cc closed_loop_binding.cc trace_arrays.cc
  ${PROJECT_SOURCE_DIR}/lib/stewart/io/trace_columns.cc)
set_target_properties(stewart_python PROPERTIES
  OUTPUT_NAME _stewart
  LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python/stewart
  STEWART_SHARED_THIRD_PARTY ON)
target_include_directories(stewart_python PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(stewart_python PRIVATE stewart_spec stewart_sim)

# The pure-Python part, copied beside the extension whenever it changes.
set(stewart_python_init ${PROJECT_BINARY_DIR}/python/stewart/__init__.py)
add_custom_command(OUTPUT ${stewart_python_init}
  COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/stewart/__init__.py
          ${stewart_python_init}
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/stewart/__init__.py VERBATIM)
add_custom_target(stewart_python_files ALL DEPENDS ${stewart_python_init})
add_dependencies(stewart_python stewart_python_files)

# The project's libraries the module links, compiled PIC (each library
# calling its own functions directly, as without PIC:
# -fno-semantic-interposition).
foreach(library stewart_common stewart_model stewart_control stewart_estimation stewart_sim
                stewart_spec)
  set_target_properties(${library} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  target_compile_options(${library} PRIVATE -fno-semantic-interposition)
endforeach()

# lib/pythonX.Y/dist-packages on Debian (on its sys.path under /usr/local),
# site-packages elsewhere.
execute_process(
  COMMAND ${Python3_EXECUTABLE} -c
          "import sys, sysconfig; print('lib/python%d.%d/%s' % (sys.version_info[:2] + ('dist-packages' if 'dist-packages' in sysconfig.get_path('purelib') else 'site-packages',)))"
  OUTPUT_VARIABLE stewart_python_default_dir OUTPUT_STRIP_TRAILING_WHITESPACE)
set(STEWART_PYTHON_INSTALL_DIR "${stewart_python_default_dir}" CACHE STRING
    "Where `cmake --install` puts the stewart package (relative: under the prefix)")
install(TARGETS stewart_python LIBRARY DESTINATION ${STEWART_PYTHON_INSTALL_DIR}/stewart)
install(FILES stewart/__init__.py DESTINATION ${STEWART_PYTHON_INSTALL_DIR}/stewart)

# The pytest suite of tests/python/ (the module against the CLI built beside it).
if(STEWART_BUILD_TESTS)
  add_test(NAME Python.pytest
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider
                   ${PROJECT_SOURCE_DIR}/tests/python
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}/tests/python)
  set_tests_properties(Python.pytest PROPERTIES LABELS cli
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;STEWART_RUN=$<TARGET_FILE:stewart-run>;PYTHONDONTWRITEBYTECODE=1")
endif()
