# One static library per folder of lib/stewart/, depending one way
# (doc/architecture.md; tests/layout/check_layout.py enforces it):
#
#   common  <-  model  <-  control, estimation  <-  sim  <-  io  <-  experiment  <-  app
#
# Each third-party library stays private to one folder: SUNDIALS to sim/cvode/,
# HDF5 and zlib to io/, yaml-cpp to experiment/spec/ (CLI11 to app/); the
# stewart:: targets are defined in cmake/third_party.cmake (static by default).
# STEWART_UNITY_BUILD (scripts/test's two trees): each library compiled as a
# few unity files, so that Eigen's templates the files share are
# instantiated and optimised once a batch instead of once a file. The
# results are the same, bit for bit; the default builds file by file, whose
# stewart-run is a few percent faster (doc/benchmarks.md).
option(STEWART_UNITY_BUILD "Compile the libraries as unity batches" OFF)
function(stewart_folder_library name folder)
  file(GLOB_RECURSE sources CONFIGURE_DEPENDS
       ${CMAKE_CURRENT_SOURCE_DIR}/stewart/${folder}/*.cc)
  add_library(${name} STATIC ${sources})
  target_include_directories(${name} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_features(${name} PUBLIC cxx_std_17)
endfunction()

# common: what every folder uses, none of it physics: the status type, the
# number formatter, the user-error base and the exit codes, the small
# fixed-size linear-algebra kernels; Eigen only.
stewart_folder_library(stewart_common common)
target_link_libraries(stewart_common PUBLIC Eigen3::Eigen)

# model: frames, kinematics, dynamics, the augmented model and its
# linearisation.
stewart_folder_library(stewart_model model)
target_link_libraries(stewart_model PUBLIC stewart_common)

# control: pole placement, LQR, the controller, the reference feedforward.
stewart_folder_library(stewart_control control)
target_link_libraries(stewart_control PUBLIC stewart_model)

# estimation: the EKF, the multiple-hypothesis EKF, NEES.
stewart_folder_library(stewart_estimation estimation)
target_link_libraries(stewart_estimation PUBLIC stewart_model)

# sim: the CVODE plant, sensors, actuators, force profiles, references, the
# closed loop, its monitors and metrics.
stewart_folder_library(stewart_sim sim)
target_link_libraries(stewart_sim PUBLIC stewart_control stewart_estimation
                                  PRIVATE stewart::cvode)

# io: the HDF5 trace file; zlib compresses the chunks before HDF5 writes them.
stewart_folder_library(stewart_io io)
target_link_libraries(stewart_io PUBLIC stewart_sim PRIVATE stewart::hdf5 stewart::zlib)

# experiment/spec: the YAML experiment spec (experiment/spec.h), its
# diagnostics and CSV force profiles. A target of its own so that the fuzzer
# instruments only it (see the top-level CMakeLists.txt).
add_library(stewart_spec STATIC)
file(GLOB_RECURSE STEWART_SPEC_SOURCES CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_SOURCE_DIR}/stewart/experiment/spec/*.cc)
target_sources(stewart_spec PRIVATE ${STEWART_SPEC_SOURCES})
target_include_directories(stewart_spec PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(stewart_spec PUBLIC stewart_sim PRIVATE stewart::yaml_cpp)

# experiment: runs specs into trace files (the CLI's library): the runner,
# shards and merge, analysis reports, show, CSV export.
file(GLOB STEWART_EXPERIMENT_SOURCES CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_SOURCE_DIR}/stewart/experiment/*.cc)
add_library(stewart_experiment STATIC ${STEWART_EXPERIMENT_SOURCES})
target_include_directories(stewart_experiment PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(stewart_experiment PUBLIC stewart_spec stewart_io)

if(STEWART_UNITY_BUILD)
  set_target_properties(stewart_common stewart_model stewart_control stewart_estimation
                        stewart_sim stewart_io stewart_spec stewart_experiment
                        PROPERTIES UNITY_BUILD ON)
endif()
