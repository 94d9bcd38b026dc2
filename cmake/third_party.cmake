# The third-party libraries as four interface targets, linked statically or
# shared (STEWART_STATIC_THIRD_PARTY):
#
#   stewart::cvode     SUNDIALS CVODE             (sim/cvode/)
#   stewart::hdf5      HDF5, C and C++ APIs        (io/)
#   stewart::zlib      zlib                        (io/)
#   stewart::yaml_cpp  yaml-cpp                    (experiment/spec/)
#
# Static is the default because of start-up time (issue 16): Debian's shared
# libhdf5_serial needs libcurl and libcrypto (for its S3 driver, which stewart
# never uses), and with them some 30 more shared libraries (gnutls, krb5,
# ldap, ...). Loading and relocating 42 libraries cost 21 ms of CPU per
# stewart-run process, 10 % of a traced 8 s step (scripts/bench_speed.py).
# Linked statically, only the HDF5 objects stewart uses are pulled in, none
# of them needs curl or crypto, and --as-needed drops those two from the
# link. The archives come with the same Debian -dev packages as the shared
# libraries (libhdf5-dev, libyaml-cpp-dev, zlib1g-dev; SUNDIALS's with
# libsundials-dev, or from cmake/sundials_from_source.cmake's build at -O2).
#
# Executables are linked as -no-pie when static: Debian's libhdf5_cpp.a makes
# a PIE link warn about relocations in .text.

option(STEWART_STATIC_THIRD_PARTY
       "Link SUNDIALS, HDF5, yaml-cpp and zlib statically (faster start-up)" ON)

if(STEWART_STATIC_THIRD_PARTY)
  set(HDF5_USE_STATIC_LIBRARIES ON)
  set(ZLIB_USE_STATIC_LIBS ON)
endif()
find_package(HDF5 REQUIRED COMPONENTS C CXX)
find_package(ZLIB REQUIRED)
find_package(yaml-cpp 0.7 REQUIRED)

add_library(stewart_third_party_cvode INTERFACE)
add_library(stewart_third_party_hdf5 INTERFACE)
add_library(stewart_third_party_zlib INTERFACE)
add_library(stewart_third_party_yaml_cpp INTERFACE)
add_library(stewart::cvode ALIAS stewart_third_party_cvode)
add_library(stewart::hdf5 ALIAS stewart_third_party_hdf5)
add_library(stewart::zlib ALIAS stewart_third_party_zlib)
add_library(stewart::yaml_cpp ALIAS stewart_third_party_yaml_cpp)

target_link_libraries(stewart_third_party_zlib INTERFACE ZLIB::ZLIB)

if(NOT STEWART_STATIC_THIRD_PARTY)
  target_link_libraries(stewart_third_party_cvode INTERFACE SUNDIALS::cvode)
  # Both HDF5 targets are needed (hdf5_cpp alone fails to link with
  # "H5check_version ... DSO missing").
  target_link_libraries(stewart_third_party_hdf5 INTERFACE hdf5::hdf5_cpp hdf5::hdf5)
  target_link_libraries(stewart_third_party_yaml_cpp INTERFACE yaml-cpp)
  return()
endif()

# A shared object (the Python module, python/CMakeLists.txt) sets the target
# property STEWART_SHARED_THIRD_PARTY: Debian's archives are not
# position-independent, so it links Debian's shared libraries instead. The
# SUNDIALS built from source is PIC and stays static (the same CVODE code as
# the CLI's).
set(stewart_shared "$<BOOL:$<TARGET_PROPERTY:STEWART_SHARED_THIRD_PARTY>>")
if(SUNDIALS_DIR STREQUAL stewart_sundials_own_dir)
  target_link_libraries(stewart_third_party_cvode INTERFACE SUNDIALS::cvode_static)
else()
  target_link_libraries(stewart_third_party_cvode INTERFACE
                        "$<IF:${stewart_shared},SUNDIALS::cvode,SUNDIALS::cvode_static>")
endif()

# FindHDF5's static list: libhdf5_cpp.a, libhdf5.a and their dependencies as
# h5cc reports them. zlib comes from stewart::zlib (static); curl and crypto
# only serve the S3 driver, whose objects are never pulled in.
set(stewart_hdf5_libraries ${HDF5_CXX_LIBRARIES})
list(REMOVE_DUPLICATES stewart_hdf5_libraries)
list(FILTER stewart_hdf5_libraries EXCLUDE REGEX "/lib(z|curl|crypto)\\.so$")
# Debian's szip (libsz, a front of libaec) as archives too, when installed:
# two shared objects fewer for the dynamic loader to map and relocate at
# every start.
find_library(STEWART_SZ_ARCHIVE NAMES libsz.a)
find_library(STEWART_AEC_ARCHIVE NAMES libaec.a)
if(STEWART_SZ_ARCHIVE AND STEWART_AEC_ARCHIVE)
  list(TRANSFORM stewart_hdf5_libraries REPLACE "^.*/libsz\\.so$" "${STEWART_SZ_ARCHIVE}")
  list(APPEND stewart_hdf5_libraries ${STEWART_AEC_ARCHIVE})
endif()
target_include_directories(stewart_third_party_hdf5 SYSTEM INTERFACE ${HDF5_INCLUDE_DIRS})
target_compile_definitions(stewart_third_party_hdf5 INTERFACE ${HDF5_DEFINITIONS})
target_link_libraries(stewart_third_party_hdf5 INTERFACE ${stewart_hdf5_libraries} ZLIB::ZLIB)

find_library(STEWART_YAML_CPP_ARCHIVE NAMES libyaml-cpp.a REQUIRED)
get_target_property(stewart_yaml_includes yaml-cpp INTERFACE_INCLUDE_DIRECTORIES)
if(stewart_yaml_includes)
  target_include_directories(stewart_third_party_yaml_cpp SYSTEM INTERFACE ${stewart_yaml_includes})
endif()
target_link_libraries(stewart_third_party_yaml_cpp INTERFACE
                      "$<IF:${stewart_shared},yaml-cpp,${STEWART_YAML_CPP_ARCHIVE}>")

add_link_options(-Wl,--as-needed $<$<STREQUAL:$<TARGET_PROPERTY:TYPE>,EXECUTABLE>:-no-pie>)
