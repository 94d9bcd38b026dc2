# stewart_core: the numerical core (model, control, estimation, metrics); Eigen only.
file(GLOB STEWART_CORE_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/stewart/model/*.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/stewart/control/*.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/stewart/estimation/*.cc)
add_library(stewart_core STATIC ${STEWART_CORE_SOURCES})
target_include_directories(stewart_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(stewart_core PUBLIC Eigen3::Eigen)
target_compile_features(stewart_core PUBLIC cxx_std_17)

# stewart_sim: the CVODE plant and the closed loop. SUNDIALS stays private:
# its headers appear only in sim/cvode_plant.cc.
file(GLOB STEWART_SIM_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/stewart/sim/*.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/stewart/experiment/*.cc)
list(FILTER STEWART_SIM_SOURCES EXCLUDE REGEX "(spec_yaml|yaml_diagnosis|runner|analysis_report|merge|show|export_csv)\.cc$")
if(STEWART_SIM_SOURCES)
  add_library(stewart_sim STATIC ${STEWART_SIM_SOURCES})
  target_link_libraries(stewart_sim PUBLIC stewart_core PRIVATE SUNDIALS::cvode)
else()  # a tree without sim sources yet builds the core alone
  add_library(stewart_sim INTERFACE)
  target_link_libraries(stewart_sim INTERFACE stewart_core)
endif()

# stewart_io: the HDF5 trace file. HDF5 stays private: its headers appear
# only in io/hdf5_writer.cc. Both targets are needed (hdf5_cpp alone fails to
# link with "H5check_version ... DSO missing").
# zlib compresses the chunks before HDF5 writes them (hdf5_writer.cc).
find_package(HDF5 REQUIRED COMPONENTS C CXX)
find_package(ZLIB REQUIRED)
add_library(stewart_io STATIC ${CMAKE_CURRENT_SOURCE_DIR}/stewart/io/hdf5_writer.cc)
target_link_libraries(stewart_io PUBLIC stewart_sim PRIVATE hdf5::hdf5_cpp hdf5::hdf5 ZLIB::ZLIB)

# stewart_spec: the YAML experiment spec (experiment/spec.h). yaml-cpp stays
# private: its headers appear only in experiment/spec_yaml.cc and
# experiment/yaml_diagnosis.cc (clearer parse-error messages).
find_package(yaml-cpp 0.7 REQUIRED)
add_library(stewart_spec STATIC ${CMAKE_CURRENT_SOURCE_DIR}/stewart/experiment/spec_yaml.cc
                                ${CMAKE_CURRENT_SOURCE_DIR}/stewart/experiment/yaml_diagnosis.cc)
target_link_libraries(stewart_spec PUBLIC stewart_sim PRIVATE yaml-cpp)

# stewart_experiment: runs specs into trace files (the CLI's library).
add_library(stewart_experiment STATIC
  ${CMAKE_CURRENT_SOURCE_DIR}/stewart/experiment/runner.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/stewart/experiment/merge.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/stewart/experiment/analysis_report.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/stewart/experiment/show.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/stewart/experiment/export_csv.cc)
target_link_libraries(stewart_experiment PUBLIC stewart_spec stewart_io)
