cmake_minimum_required(VERSION 3.25)
project(flexcond VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Header-only flexible multibody dynamics with two-step dynamic condensation")

set(FLEXCOND_TOP_LEVEL OFF)
if(CMAKE_SOURCE_DIR STREQUAL PROJECT_SOURCE_DIR)
  set(FLEXCOND_TOP_LEVEL ON)
endif()
option(FLEXCOND_BUILD_TESTS "Build the doctest suite" ${FLEXCOND_TOP_LEVEL})
option(FLEXCOND_BUILD_EXAMPLES "Build the examples" ${FLEXCOND_TOP_LEVEL})
option(FLEXCOND_BUILD_BENCH "Build the Google Benchmark programs" ${FLEXCOND_TOP_LEVEL})
# Tune this build's own programs (examples, bench, tests) for the CPU that compiles them. Every
# translation unit of the build gets the flag, so Eigen's alignment agrees across them (mixing
# flags between units that share Eigen types breaks it); never set on the INTERFACE target.
option(FLEXCOND_NATIVE "Compile the project's own programs with -march=native" OFF)
if(FLEXCOND_NATIVE AND FLEXCOND_TOP_LEVEL)
  add_compile_options(-march=native)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Boost 1.74 REQUIRED)  # Hana is header-only
# Spectra ships no CMake package on Debian; it is header-only, so a path is enough.
find_path(SPECTRA_INCLUDE_DIR Spectra/SymGEigsShiftSolver.h REQUIRED)

add_library(flexcond INTERFACE)
add_library(flexcond::flexcond ALIAS flexcond)
target_compile_features(flexcond INTERFACE cxx_std_20)
file(GLOB_RECURSE FLEXCOND_HEADERS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/include/flexcond/*.hpp)
target_sources(flexcond INTERFACE
  FILE_SET HEADERS BASE_DIRS ${PROJECT_SOURCE_DIR}/include FILES ${FLEXCOND_HEADERS})
target_include_directories(flexcond SYSTEM INTERFACE ${SPECTRA_INCLUDE_DIR})
target_link_libraries(flexcond INTERFACE Eigen3::Eigen Boost::headers)

# Flags for the project's own targets only; never put on the INTERFACE target.
add_library(flexcond_warnings INTERFACE)
target_compile_options(flexcond_warnings INTERFACE -Wall -Wextra -Wpedantic -Werror)
# GCC 12 at -O3 reports a false -Wuse-after-free inside Eigen's aligned_free (inlined from a
# PermutationMatrix copy in reduction/orthonormalize.hpp); the same known false positive as
# yixuan/spectra#141. Kept as a warning, not an error.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_GREATER_EQUAL 12)
  target_compile_options(flexcond_warnings INTERFACE -Wno-error=use-after-free)
  # With -march=native on AVX-512 machines GCC 12 reports false -W(maybe-)uninitialized inside its
  # own avx512fintrin.h/avxintrin.h (the self-initialised __Y of _mm*_undefined_pd), reached from
  # Eigen's packet code; hundreds per build, so they are off for native builds only.
  if(FLEXCOND_NATIVE)
    target_compile_options(flexcond_warnings INTERFACE -Wno-maybe-uninitialized -Wno-uninitialized)
  endif()
endif()

# Set-up code for the links of the examples and tests, compiled once (see support/link_models.cpp).
if(FLEXCOND_BUILD_TESTS OR FLEXCOND_BUILD_EXAMPLES OR FLEXCOND_BUILD_BENCH)
  add_library(flexcond_link_models OBJECT support/link_models.cpp)
  target_link_libraries(flexcond_link_models PUBLIC flexcond::flexcond PRIVATE flexcond_warnings)
  # Set-up code runs once per link (milliseconds) but is the slowest unit to compile, and its time
  # is front-end work that -O3 only adds to: -O1 saves a fifth of it (78 -> 62 s, native Release).
  target_compile_options(flexcond_link_models PRIVATE -O1)
endif()
# The spin-up beam's runs at 4, 8, 16 and 32 modes, shared by its example and its test.
if(FLEXCOND_BUILD_TESTS OR FLEXCOND_BUILD_EXAMPLES)
  add_library(flexcond_spin_up_runs OBJECT support/spin_up_runs.cpp)
  target_link_libraries(flexcond_spin_up_runs PUBLIC flexcond::flexcond PRIVATE flexcond_warnings)
endif()
# The accuracy study's single-pendulum runs (flexcond/study/), shared by the study program
# (bench/accuracy_vs_time.cpp) and the advisor's test.
if(FLEXCOND_BUILD_TESTS OR FLEXCOND_BUILD_BENCH)
  add_library(flexcond_study_single OBJECT support/study_single.cpp)
  target_link_libraries(flexcond_study_single PUBLIC flexcond::flexcond PRIVATE flexcond_warnings)
endif()

if(FLEXCOND_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(FLEXCOND_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(FLEXCOND_BUILD_BENCH)
  find_package(benchmark QUIET)
  if(benchmark_FOUND)
    add_subdirectory(bench)
  else()
    message(STATUS "flexcond: Google Benchmark not found, bench/ skipped")
  endif()
endif()

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
install(TARGETS flexcond EXPORT flexcondTargets FILE_SET HEADERS)
install(EXPORT flexcondTargets NAMESPACE flexcond:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/flexcond)
configure_package_config_file(cmake/flexcondConfig.cmake.in
  ${PROJECT_BINARY_DIR}/flexcondConfig.cmake INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/flexcond)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/flexcondConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/flexcondConfig.cmake ${PROJECT_BINARY_DIR}/flexcondConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/flexcond)
