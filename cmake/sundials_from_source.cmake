# CVODE built at -O2 from Debian's own SUNDIALS source package (issue 16).
#
# Debian 12's libsundials-dev 6.4.1+dfsg1-3 is compiled without optimisation:
# its debian/rules passes -DCMAKE_C_FLAGS=-fcommon, which replaces the -g -O2
# that dpkg-buildflags would give, so CVODE's stepping, its error test and its
# fixed-point iteration run as -O0 code (every value through the stack). In a
# traced 8 s step that was 8.6 k instructions of the 136.7 k per sample and
# about 11 % of the process's CPU time (scripts/bench_speed.py,
# doc/benchmarks.md).
#
# With STEWART_CVODE_FROM_SOURCE (the default), configuring stewart builds
# CVODE and SUNDIALS' vector, matrix and solver modules as static libraries
# from the same version's source,
# sundials_6.4.1+dfsg1.orig.tar.xz from Debian's archive, checked against its
# SHA-256 (that of the package's .dsc), and installs them in the build tree
# (_deps/sundials/install); find_package(SUNDIALS) then finds that copy. The
# arithmetic is the same IEEE double code at any optimisation level (x86-64
# without -march: no FMA contraction, no reassociation), so the results are
# bit-identical to those with Debian's binary (checked on the paper's runs:
# identical HDF5 files).
#
# The source is downloaded once per build directory (15 MB); give a local copy
# with -DSTEWART_SUNDIALS_TARBALL=/path/to/sundials_6.4.1+dfsg1.orig.tar.xz on
# a machine without Debian's archive. If neither works, or the sub-build
# fails, configuring warns and falls back to Debian's libsundials-dev: same
# results, slower plant.

option(STEWART_CVODE_FROM_SOURCE
       "Build CVODE at -O2 from Debian's SUNDIALS 6.4.1 source (Debian's binary is -O0)" ON)
set(STEWART_SUNDIALS_TARBALL "" CACHE FILEPATH
    "A local sundials_6.4.1+dfsg1.orig.tar.xz for STEWART_CVODE_FROM_SOURCE (else downloaded)")


function(stewart_build_sundials_from_source prefix_out)
  set(version 6.4.1+dfsg1)
  set(sha256 c61157f1d4be06c704bea40cb131eb63ba2dada161989071604d0a0959cdf04a)
  set(url http://deb.debian.org/debian/pool/main/s/sundials/sundials_${version}.orig.tar.xz)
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
    file(SHA256 ${tarball} actual)
    if(NOT actual STREQUAL sha256)
      message(WARNING "stewart: ${tarball} is not sundials_${version}.orig.tar.xz "
                      "(SHA-256 ${actual}, expected ${sha256})")
      return()
    endif()
  else()
    set(tarball ${deps}/sundials_${version}.orig.tar.xz)
    if(NOT EXISTS ${tarball})
      message(STATUS "stewart: downloading ${url}")
      # A host that cannot reach the archive gives up after 30 s of silence
      # (and falls back), rather than holding the configure for minutes. The
      # hash is checked here, not by EXPECTED_HASH, whose mismatch (an error
      # page, say) is a configure error instead of a fallback.
      file(DOWNLOAD ${url} ${tarball}.part TIMEOUT 300 INACTIVITY_TIMEOUT 30 STATUS status)
      list(GET status 0 code)
      if(code EQUAL 0)
        file(SHA256 ${tarball}.part actual)
        if(NOT actual STREQUAL sha256)
          set(code 1)
          set(status "1;SHA-256 ${actual}, expected ${sha256}")
        endif()
      endif()
      if(NOT code EQUAL 0)
        list(GET status 1 why)
        file(REMOVE ${tarball}.part)
        message(WARNING "stewart: could not download ${url} (${why})")
        return()
      endif()
      file(RENAME ${tarball}.part ${tarball})
    endif()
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
