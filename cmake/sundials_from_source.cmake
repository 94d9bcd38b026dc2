# CVODE built at -O2 from Debian's own SUNDIALS source package.
#
# Debian 12's libsundials-dev 6.4.1+dfsg1-3 is compiled without optimisation:
# its debian/rules passes -DCMAKE_C_FLAGS=-fcommon, which replaces the -g -O2
# that dpkg-buildflags would give, so CVODE's stepping, its error test and its
# fixed-point iteration run as -O0 code (every value through the stack); the
# cost is measured in doc/benchmarks.md (scripts/bench_speed.py).
#
# With STEWART_CVODE_FROM_SOURCE (the default), configuring stewart builds
# CVODE and SUNDIALS' vector, matrix and solver modules as static libraries
# from the same version's source, sundials_6.4.1+dfsg1.orig.tar.xz, checked
# against its SHA-256 (that of the package's .dsc), and installs them in the
# build tree (_deps/sundials/install); find_package(SUNDIALS) then finds that
# copy. The arithmetic is the same IEEE double code at any optimisation level
# (x86-64 without -march: no FMA contraction, no reassociation), so the
# results are bit-identical to those with Debian's binary (checked on the
# paper's runs: identical HDF5 files).
#
# The source comes through Debian's ordinary client, `apt-get source
# --download-only sundials`, run once per build directory into
# _deps/sundials/source (15 MB); it needs deb-src entries in apt's sources,
# which scripts/setup adds when they are missing. Or give a local copy with
# -DSTEWART_SUNDIALS_TARBALL=/path/to/sundials_6.4.1+dfsg1.orig.tar.xz. If
# neither works, or the sub-build fails, configuring warns and falls back to
# Debian's libsundials-dev: same results, slower plant.

option(STEWART_CVODE_FROM_SOURCE
       "Build CVODE at -O2 from Debian's SUNDIALS 6.4.1 source (Debian's binary is -O0)" ON)
set(STEWART_SUNDIALS_TARBALL "" CACHE FILEPATH
    "A local sundials_6.4.1+dfsg1.orig.tar.xz for STEWART_CVODE_FROM_SOURCE (else apt-get source)")

# Debian's source package of SUNDIALS into dir, by `apt-get source
# --download-only` (no dpkg-source, no root); warns with apt's reason when it
# fails (most often: no deb-src entries, which scripts/setup adds).
function(stewart_apt_get_sundials_source dir file)
  find_program(STEWART_APT_GET apt-get)
  if(NOT STEWART_APT_GET)
    message(WARNING "stewart: no apt-get for SUNDIALS' source package "
                    "(-DSTEWART_SUNDIALS_TARBALL=... gives a local copy)")
    return()
  endif()
  file(MAKE_DIRECTORY ${dir})
  set(log ${dir}/apt-get-source.log)
  message(STATUS "stewart: apt-get source --download-only sundials (into ${dir})")
  execute_process(COMMAND ${STEWART_APT_GET} source --download-only sundials
                  WORKING_DIRECTORY ${dir} TIMEOUT 600
                  OUTPUT_FILE ${log} ERROR_FILE ${log} RESULT_VARIABLE failed)
  if(failed)
    file(STRINGS ${log} why REGEX "^E: ")
    message(WARNING "stewart: apt-get source sundials failed: ${why} (log: ${log}; "
                    "scripts/setup adds the deb-src entries it needs)")
  elseif(NOT EXISTS ${dir}/${file})
    message(WARNING "stewart: apt-get source sundials gave no ${file} (log: ${log})")
  endif()
endfunction()

function(stewart_build_sundials_from_source prefix_out)
  set(version 6.4.1+dfsg1)
  set(sha256 c61157f1d4be06c704bea40cb131eb63ba2dada161989071604d0a0959cdf04a)
  set(deps ${CMAKE_BINARY_DIR}/_deps/sundials)
  set(prefix ${deps}/install)
  set(opt_flags "-O2 -DNDEBUG")
  # What the installed copy was built from; a change rebuilds it.
  set(stamp_text "${sha256} ${CMAKE_C_COMPILER} ${opt_flags}")
  set(stamp ${deps}/built-from.txt)
  if(EXISTS ${stamp} AND EXISTS ${prefix}/lib/cmake/sundials/SUNDIALSConfig.cmake)
    file(READ ${stamp} built_from)
    if(built_from STREQUAL stamp_text)
      set(${prefix_out} ${prefix} PARENT_SCOPE)
      return()
    endif()
  endif()

  if(STEWART_SUNDIALS_TARBALL)
    set(tarball ${STEWART_SUNDIALS_TARBALL})
  else()
    set(tarball ${deps}/source/sundials_${version}.orig.tar.xz)
    if(NOT EXISTS ${tarball})
      stewart_apt_get_sundials_source(${deps}/source sundials_${version}.orig.tar.xz)
      if(NOT EXISTS ${tarball})
        return()
      endif()
    endif()
  endif()
  file(SHA256 ${tarball} actual)
  if(NOT actual STREQUAL sha256)
    message(WARNING "stewart: ${tarball} is not sundials_${version}.orig.tar.xz "
                    "(SHA-256 ${actual}, expected ${sha256})")
    return()
  endif()

  message(STATUS "stewart: building CVODE ${version} at ${opt_flags} in ${deps}")
  file(REMOVE_RECURSE ${deps}/src ${deps}/build ${prefix})
  # Only what the library build reads: no examples, documents or tests.
  file(ARCHIVE_EXTRACT INPUT ${tarball} DESTINATION ${deps}/src
       PATTERNS sundials-6.4.1/CMakeLists.txt sundials-6.4.1/LICENSE sundials-6.4.1/NOTICE
                sundials-6.4.1/cmake
                sundials-6.4.1/include sundials-6.4.1/src)
  set(log ${deps}/configure.log)
  execute_process(
    COMMAND ${CMAKE_COMMAND} -S ${deps}/src/sundials-6.4.1 -B ${deps}/build
            -DCMAKE_C_COMPILER=${CMAKE_C_COMPILER} -DCMAKE_BUILD_TYPE=Release
            "-DCMAKE_C_FLAGS_RELEASE=${opt_flags}" -DCMAKE_INSTALL_PREFIX=${prefix}
            -DCMAKE_INSTALL_LIBDIR=lib -DCMAKE_POSITION_INDEPENDENT_CODE=ON
            -DBUILD_SHARED_LIBS=OFF -DBUILD_STATIC_LIBS=ON -DBUILD_CVODE=ON
            -DBUILD_ARKODE=OFF -DBUILD_CVODES=OFF -DBUILD_IDA=OFF -DBUILD_IDAS=OFF
            -DBUILD_KINSOL=OFF -DBUILD_FORTRAN_MODULE_INTERFACE=OFF -DENABLE_MPI=OFF
            -DEXAMPLES_ENABLE_C=OFF -DEXAMPLES_ENABLE_CXX=OFF -DEXAMPLES_INSTALL=OFF
            -DSUNDIALS_TEST_UNITTESTS=OFF -DBUILD_BENCHMARKS=OFF
    OUTPUT_FILE ${log} ERROR_FILE ${log} RESULT_VARIABLE failed)
  if(NOT failed)
    set(log ${deps}/build.log)
    cmake_host_system_information(RESULT cores QUERY NUMBER_OF_LOGICAL_CORES)
    execute_process(COMMAND ${CMAKE_COMMAND} --build ${deps}/build --parallel ${cores}
                    OUTPUT_FILE ${log} ERROR_FILE ${log} RESULT_VARIABLE failed)
  endif()
  if(NOT failed)
    set(log ${deps}/install.log)
    execute_process(COMMAND ${CMAKE_COMMAND} --install ${deps}/build
                    OUTPUT_FILE ${log} ERROR_FILE ${log} RESULT_VARIABLE failed)
  endif()
  if(failed)
    message(WARNING "stewart: building CVODE from source failed (see ${log})")
    return()
  endif()
  file(REMOVE_RECURSE ${deps}/src ${deps}/build)
  file(WRITE ${stamp} "${stamp_text}")
  set(${prefix_out} ${prefix} PARENT_SCOPE)
endfunction()

# SUNDIALS_DIR is a cache variable that find_package prefers to any PATHS:
# point it at the copy to use, so that switching the option (or a fallback)
# in an existing build directory takes effect.
set(stewart_sundials_own_dir ${CMAKE_BINARY_DIR}/_deps/sundials/install/lib/cmake/sundials)
if(STEWART_CVODE_FROM_SOURCE)
  stewart_build_sundials_from_source(stewart_sundials_prefix)
  if(stewart_sundials_prefix)
    set(SUNDIALS_DIR ${stewart_sundials_own_dir} CACHE PATH "SUNDIALS' CMake package" FORCE)
    find_package(SUNDIALS 6.4.1 EXACT REQUIRED COMPONENTS cvode CONFIG)
  else()
    message(WARNING "stewart: falling back to Debian's libsundials-dev, compiled without "
                    "optimisation: the same results, a slower plant "
                    "(-DSTEWART_CVODE_FROM_SOURCE=OFF silences this)")
  endif()
endif()
if(NOT SUNDIALS_FOUND)
  if(SUNDIALS_DIR STREQUAL stewart_sundials_own_dir)
    unset(SUNDIALS_DIR CACHE)
  endif()
  find_package(SUNDIALS 6.4 REQUIRED COMPONENTS cvode)
endif()
# Which CVODE the build uses (stewart-run --version prints it).
if(SUNDIALS_DIR STREQUAL stewart_sundials_own_dir)
  set(STEWART_CVODE_BUILD "SUNDIALS ${SUNDIALS_VERSION} built at -O2 from Debian's source package")
else()
  set(STEWART_CVODE_BUILD
      "SUNDIALS ${SUNDIALS_VERSION} from ${SUNDIALS_DIR} (Debian's is unoptimised)")
endif()
message(STATUS "stewart: CVODE: ${STEWART_CVODE_BUILD}")
