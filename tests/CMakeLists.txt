# One test executable per tests/<module>/<name>_test.cc, registered with ctest.
# Labels (ctest -L / -LE):
#   unit    the GoogleTest cases of the libraries
#   cli     through the installed stewart-run: end_to_end_test, the Python
#           suites of tests/cli/ and tests/scripts/, the paper's regression
#   slurm   the private Slurm cluster
#   long    the simulated hour
#   layout  the layout rules
# Without the app (STEWART_BUILD_APP=OFF, the sanitizer build) only unit and
# layout are registered; without the unit tests (STEWART_BUILD_UNIT_TESTS=OFF,
# the release build of scripts/test) no unit.
include(GoogleTest)

add_library(stewart_test_utils INTERFACE)
target_include_directories(stewart_test_utils INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(stewart_test_utils INTERFACE stewart_sim GTest::gtest GTest::gtest_main)

set(STEWART_TESTS_NEEDING_INSTALL end_to_end_test)
function(stewart_add_test source)
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  # -O1 (the last -O wins): the tests' own code is checks and set-up, the
  # numbers come from the libraries (built as configured); it compiles
  # about a quarter faster than -O3 and gives the same results (no
  # fast-math, no FMA contraction on the x86-64 baseline). -O0 would compile
  # faster still, but the linker may then take a test's unoptimised copy of
  # an inline library function (Eigen's, the filter's) for the library's
  # own: the simulations in the tests would run several times slower.
  target_compile_options(${name} PRIVATE -O1)
  target_link_libraries(${name} PRIVATE stewart_test_utils ${ARGN})
  if(name IN_LIST STEWART_TESTS_NEEDING_INSTALL)  # they run the installed stewart-run
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60
                         PROPERTIES FIXTURES_REQUIRED stewart_installed LABELS cli)
  else()
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)
  endif()
endfunction()

file(GLOB STEWART_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*/*_test.cc)
foreach(source ${STEWART_TEST_SOURCES})
  get_filename_component(name ${source} NAME_WE)
  if(name IN_LIST STEWART_TESTS_NEEDING_INSTALL)
    if(STEWART_BUILD_APP)
      stewart_add_test(${source})
    endif()
  elseif(STEWART_BUILD_UNIT_TESTS)
    stewart_add_test(${source})
  endif()
endforeach()

# The HDF5 trace file's tests (tests/io/): they link stewart_io (the only
# target with HDF5); the h5py check runs tests/io/read_trace.py with
# /usr/bin/python3.
file(GLOB STEWART_IO_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/io/*_test.cc)
foreach(source ${STEWART_IO_TESTS})
  get_filename_component(name ${source} NAME_WE)
  if(NOT TARGET ${name})
    continue()
  endif()
  target_link_libraries(${name} PRIVATE stewart_io GTest::gmock)
  target_compile_definitions(${name} PRIVATE
    STEWART_READ_TRACE_PY="${CMAKE_CURRENT_SOURCE_DIR}/io/read_trace.py"
    STEWART_PYTHON="/usr/bin/python3")
endforeach()
foreach(name spec_yaml_test yaml_number_test pose_check_test)
  if(TARGET ${name})
    target_link_libraries(${name} PRIVATE stewart_spec)
  endif()
endforeach()
if(TARGET scenario_profiles_test)  # force profiles through the spec and the hash
  target_link_libraries(scenario_profiles_test PRIVATE stewart_experiment)
endif()
foreach(name ascii_header_test summary_line_test)  # the CSV headers, the summary line
  if(TARGET ${name})
    target_link_libraries(${name} PRIVATE stewart_experiment)
  endif()
endforeach()

# The tests through the installed binary, where the app is built (not in the
# sanitizer build: they run once, in the release build).
if(STEWART_BUILD_APP)
  # End to end through the installed binary: install into the build tree first.
  set(STEWART_TEST_PREFIX ${CMAKE_BINARY_DIR}/test-install)
  # stewart_add_cli_test(NAME TIMEOUT COMMAND...): a test of label cli that
  # needs the installed binary.
  function(stewart_add_cli_test name timeout)
    add_test(NAME ${name} COMMAND ${ARGN})
    set_tests_properties(${name} PROPERTIES FIXTURES_REQUIRED stewart_installed
                                            TIMEOUT ${timeout} LABELS cli)
  endfunction()
  add_test(NAME Cli.Install
           COMMAND ${CMAKE_COMMAND} --install ${CMAKE_BINARY_DIR} --prefix ${STEWART_TEST_PREFIX})
  set_tests_properties(Cli.Install PROPERTIES FIXTURES_SETUP stewart_installed LABELS cli)
  stewart_add_cli_test(Cli.EndToEnd 600
                       /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/cli/cli_test.py
                         ${STEWART_TEST_PREFIX}/bin/stewart-run ${PROJECT_SOURCE_DIR}/experiments)
  # The physical-validity monitors and three spec messages through the binary.
  stewart_add_cli_test(Cli.Validity 300
                       /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/cli/validity_test.py
                         ${STEWART_TEST_PREFIX}/bin/stewart-run)

  # Faults of the machine through the binary: a full disk (small tmpfs mounts
  # of its own), SIGKILLed runs, experiments too big for their disk, --resume
  # under a full disk, the size bound against real files.
  stewart_add_cli_test(Cli.Faults 300
                       /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/cli/fault_test.py
                         ${STEWART_TEST_PREFIX}/bin/stewart-run ${PROJECT_SOURCE_DIR}/experiments)
  # scripts/animate and scripts/plot_run on traces of the installed binary: the
  # animation's frames and drawn platform, a plot of every experiment (~20 s).
  stewart_add_cli_test(Cli.Scripts 300
                       /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/scripts/scripts_test.py
                         ${STEWART_TEST_PREFIX}/bin/stewart-run ${PROJECT_SOURCE_DIR})

  # The multiple-hypothesis EKF's targets on force steps that are not the
  # paper's (scripts/mh_scenarios.py --quick: six steps, about 5 s).
  stewart_add_cli_test(Cli.MhScenarios 120
                       /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/mh_scenarios.py
                         ${STEWART_TEST_PREFIX}/bin/stewart-run --quick)

  # The real-study targets on the same steps: believed 0.1 mm encoders and a
  # 5-sample delay, then a design-model error with a lagging actuator and
  # integral action (scripts/real_study.py --quick: twelve runs, about 6 s).
  stewart_add_cli_test(Cli.RealStudy 120
                       /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/real_study.py
                         ${STEWART_TEST_PREFIX}/bin/stewart-run --quick)

  # Regression of the paper's reproduction against results/reference/ and the paper.
  stewart_add_cli_test(Regression.Paper 600
                       /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/regression/regression_test.py
                         ${STEWART_TEST_PREFIX}/bin/stewart-run)

  # The simulated hour with its memory flat (scripts/long_run.py, about a
  # minute). Not under the sanitizers: several times slower there, and ASan's
  # allocator (quarantine, shadow memory) makes resident memory no measure of
  # the program's.
  if(NOT STEWART_SANITIZE)
    add_test(NAME LongRun.SimulatedHourMemoryIsFlat
             COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/long_run.py
                     --binary ${STEWART_TEST_PREFIX}/bin/stewart-run)
    set_tests_properties(LongRun.SimulatedHourMemoryIsFlat PROPERTIES
                         FIXTURES_REQUIRED stewart_installed TIMEOUT 900 LABELS long
                         COST 1000)  # started first: it runs beside the rest
  endif()

  # The binary's files against the library's numbers (needs the installed binary).
  if(TARGET end_to_end_test)
    target_link_libraries(end_to_end_test PRIVATE stewart_experiment)
    target_compile_definitions(end_to_end_test PRIVATE
      STEWART_RUN_BINARY="${STEWART_TEST_PREFIX}/bin/stewart-run"
      STEWART_EXPERIMENTS_DIR="${PROJECT_SOURCE_DIR}/experiments")
  endif()

  # scripts/slurm/ on a private single-node Slurm (munged, slurmctld, slurmd started
  # and stopped by the test, as root): a 4-task array of an 8-point sweep plus its
  # merge job, compared with the unsharded run.
  add_test(NAME Slurm.ArrayAndMerge
           COMMAND /bin/bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm/slurm_test.sh
                   ${STEWART_TEST_PREFIX}/bin/stewart-run ${PROJECT_SOURCE_DIR})
  set_tests_properties(Slurm.ArrayAndMerge PROPERTIES
                       FIXTURES_REQUIRED stewart_installed TIMEOUT 300 RUN_SERIAL TRUE
                       LABELS slurm)
endif()

# Sweeps, --jobs, --shard and merge through the runner library.
if(TARGET sweep_test)
  target_link_libraries(sweep_test PRIVATE stewart_experiment)
endif()
if(TARGET spec_fuzz_regression_test)
  target_link_libraries(spec_fuzz_regression_test PRIVATE stewart_spec)
endif()

# The layout rules: folders depend one way, third-party headers each in one
# folder, no file in lib/ or app/ over 600 lines (tests/layout/check_layout.py).
add_test(NAME Layout.Rules
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/layout/check_layout.py
                 ${PROJECT_SOURCE_DIR})
set_tests_properties(Layout.Rules PROPERTIES LABELS layout)
