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
list(FILTER STEWART_SIM_SOURCES EXCLUDE REGEX "spec_yaml\\.cc$")
if(STEWART_SIM_SOURCES)
  add_library(stewart_sim STATIC ${STEWART_SIM_SOURCES})
  target_link_libraries(stewart_sim PUBLIC stewart_core PRIVATE SUNDIALS::cvode)
else()  # a tree without sim sources yet builds the core alone
  add_library(stewart_sim INTERFACE)
  target_link_libraries(stewart_sim INTERFACE stewart_core)
endif()
