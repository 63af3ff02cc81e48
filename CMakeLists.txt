cmake_minimum_required(VERSION 3.25)
project(flexcond VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Flexible multibody dynamics with two-step dynamic condensation: header-only run time, compiled set-up")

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
# Spectra ships no CMake package on Debian; it is header-only, so a path is enough. Only the
# set-up library's own sources include it.
find_path(SPECTRA_INCLUDE_DIR Spectra/SymGEigsShiftSolver.h REQUIRED)

# The run-time wing: header-only (scene, step, solvers, integrators, effects, sensors, output),
# flexcond::runtime (flexcond::flexcond is the same target).
add_library(flexcond INTERFACE)
add_library(flexcond::runtime ALIAS flexcond)
add_library(flexcond::flexcond ALIAS flexcond)
set_target_properties(flexcond PROPERTIES EXPORT_NAME runtime)
target_compile_features(flexcond INTERFACE cxx_std_20)
file(GLOB_RECURSE FLEXCOND_HEADERS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/include/flexcond/*.hpp)
# The accuracy study's tools serve this repository's benchmarks and tests: not installed.
list(FILTER FLEXCOND_HEADERS EXCLUDE REGEX "/flexcond/study/")
target_sources(flexcond INTERFACE
  FILE_SET HEADERS BASE_DIRS ${PROJECT_SOURCE_DIR}/include FILES ${FLEXCOND_HEADERS})
target_link_libraries(flexcond INTERFACE Eigen3::Eigen Boost::headers)
# A scene's Schur pattern (solvers/schur_pattern.hpp) is computed at compile time in O(joints^2)
# steps; clang's default budget of 1 048 576 constexpr steps ends below a 100-link chain.
target_compile_options(flexcond INTERFACE $<$<CXX_COMPILER_ID:Clang,AppleClang>:-fconstexpr-steps=33554432>)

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
  # The same builds report a false -Warray-bounds in _mm512_loadu_pd when Eigen copies a small
  # fixed-size matrix (3 x 2) into a dynamic one (integrators/stability_limit.hpp): the packet loop
  # never runs for 6 entries, which GCC does not see. Kept as a warning, not an error.
  if(FLEXCOND_NATIVE)
    target_compile_options(flexcond_warnings INTERFACE -Wno-maybe-uninitialized -Wno-uninitialized
                                                       -Wno-error=array-bounds)
  endif()
endif()

# The set-up wing, compiled once: FE, reduction (CB/ECB, orthonormalisation, Spectra), inertia
# invariants, geometric stiffness and section loads, the examples' link. Its headers declare;
# only the copy into a fixed-size model (body/reduced_body.hpp) is a template, so no user unit
# parses an eigen-solver. The run-time wing never includes it.
file(GLOB FLEXCOND_SETUP_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/fem/*.cpp
     ${PROJECT_SOURCE_DIR}/src/reduction/*.cpp ${PROJECT_SOURCE_DIR}/src/scenes/*.cpp
     ${PROJECT_SOURCE_DIR}/src/import/*.cpp)
add_library(flexcond_setup ${FLEXCOND_SETUP_SOURCES})
add_library(flexcond::setup ALIAS flexcond_setup)
set_target_properties(flexcond_setup PROPERTIES EXPORT_NAME setup OUTPUT_NAME flexcond_setup
                      POSITION_INDEPENDENT_CODE ON)
target_link_libraries(flexcond_setup PUBLIC flexcond::flexcond)
target_include_directories(flexcond_setup SYSTEM PRIVATE ${SPECTRA_INCLUDE_DIR})
target_include_directories(flexcond_setup PRIVATE ${PROJECT_SOURCE_DIR}/src)
if(FLEXCOND_TOP_LEVEL)
  target_link_libraries(flexcond_setup PRIVATE $<BUILD_INTERFACE:flexcond_warnings>)
endif()

# Optional: the step's per-body and per-joint kernels precompiled for the common mode counts
# (core/precompiled_kernels.hpp). A target that links flexcond::kernels gets
# FLEXCOND_PRECOMPILED_KERNELS and compiles none of them; the run-time wing stays header-only
# without it. Build it with the flags of its users (-march): they share Eigen types.
# FLEXCOND_PRECOMPILE_KERNELS=OFF makes flexcond::kernels an empty interface: every unit then
# instantiates the kernels it uses, which costs less than the whole library for a build of a few
# programs (the sanitizer tier, scripts/sanitize.sh --ci).
option(FLEXCOND_PRECOMPILE_KERNELS "Compile the step's kernels once into flexcond::kernels" ON)
if(FLEXCOND_PRECOMPILE_KERNELS)
  file(GLOB FLEXCOND_KERNEL_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/kernels/*.cpp)
  add_library(flexcond_kernels ${FLEXCOND_KERNEL_SOURCES})
  set_target_properties(flexcond_kernels PROPERTIES EXPORT_NAME kernels POSITION_INDEPENDENT_CODE ON)
  target_link_libraries(flexcond_kernels PUBLIC flexcond::flexcond)
  target_compile_definitions(flexcond_kernels INTERFACE FLEXCOND_PRECOMPILED_KERNELS)
  # g++ stops inlining in a unit once the unit has grown by inline-unit-growth (40 %), and a kernel
  # unit is a hundred instantiations: past the limit the joint kernels' small Eigen products stay
  # calls, 17 % of the one-iteration real-time step (docs/performance.md). The limit lifted, the
  # library's kernels are as fast as the same code inline.
  target_compile_options(flexcond_kernels PRIVATE $<$<CXX_COMPILER_ID:GNU>:--param=inline-unit-growth=2000>)
  if(FLEXCOND_TOP_LEVEL)
    target_link_libraries(flexcond_kernels PRIVATE $<BUILD_INTERFACE:flexcond_warnings>)
  endif()
else()
  add_library(flexcond_kernels INTERFACE)
  set_target_properties(flexcond_kernels PROPERTIES EXPORT_NAME kernels)
  target_link_libraries(flexcond_kernels INTERFACE flexcond::flexcond)
endif()
add_library(flexcond::kernels ALIAS flexcond_kernels)
# flexcond-reduce: reduce a body once and write it as a body file or a generated header for a
# run-time-only target (tools/flexcond_reduce.cpp, reduction/body_export.hpp).
add_executable(flexcond-reduce tools/flexcond_reduce.cpp)
add_executable(flexcond::reduce ALIAS flexcond-reduce)
set_target_properties(flexcond-reduce PROPERTIES EXPORT_NAME reduce)
target_link_libraries(flexcond-reduce PRIVATE flexcond::setup flexcond::flexcond)
if(FLEXCOND_TOP_LEVEL)
  target_link_libraries(flexcond-reduce PRIVATE flexcond_warnings)
endif()
include(cmake/flexcond_body.cmake)  # flexcond_add_body(): a body reduced at build time, shipped as a header
# The examples' default link as flexcond-reduce ships it, at each mode count of
# scenes::default_link<NM>(): flexcond::default_links compiles the generated headers in as data
# (run-time wing, no set-up code), and the run-time-only example (hil_loop) and the tests of the
# shipped body include the 8-mode header (target flexcond_default_link_8) themselves.
set(FLEXCOND_DEFAULT_LINK_MODES 0 1 2 4 8 16 32 64)
add_library(flexcond_default_links STATIC src/default_links/default_link.cpp)
add_library(flexcond::default_links ALIAS flexcond_default_links)
set_target_properties(flexcond_default_links PROPERTIES EXPORT_NAME default_links POSITION_INDEPENDENT_CODE ON)
target_link_libraries(flexcond_default_links PUBLIC flexcond::flexcond)
foreach(nm IN LISTS FLEXCOND_DEFAULT_LINK_MODES)
  flexcond_add_body(flexcond_default_link_${nm} NAME default_link_${nm} ARGS --modes ${nm})
  # The headers are build-time inputs only: include path and build order, no link dependency (an
  # installed flexcond::default_links carries the data in its archive).
  add_dependencies(flexcond_default_links flexcond_default_link_${nm}_reduce)
  target_include_directories(flexcond_default_links PRIVATE
    $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/flexcond_bodies/flexcond_default_link_${nm}>)
endforeach()
if(FLEXCOND_TOP_LEVEL)
  target_link_libraries(flexcond_default_links PRIVATE $<BUILD_INTERFACE:flexcond_warnings>)
endif()

# The spin-up beam's runs at 4, 8, 16 and 32 modes, shared by its example and its test.
if(FLEXCOND_BUILD_TESTS OR FLEXCOND_BUILD_EXAMPLES)
  add_library(flexcond_spin_up_runs OBJECT support/spin_up_runs.cpp)
  target_link_libraries(flexcond_spin_up_runs PUBLIC flexcond::setup flexcond::kernels flexcond::flexcond PRIVATE flexcond_warnings)
endif()
# The closed-loop arm's integrators, shared by its example, its test and the latency bench.
if(FLEXCOND_BUILD_TESTS OR FLEXCOND_BUILD_EXAMPLES OR FLEXCOND_BUILD_BENCH)
  add_library(flexcond_closed_loop_arm OBJECT support/closed_loop_arm_steps.cpp)
  target_link_libraries(flexcond_closed_loop_arm PUBLIC flexcond::setup flexcond::kernels flexcond::flexcond PRIVATE flexcond_warnings)
endif()
# The accuracy study's single-pendulum runs (flexcond/study/), shared by the study program
# (bench/accuracy_vs_time.cpp) and the test groups (the advisor's runs and the single pendulum's
# integrator steps, tests/support/shared_scenes.hpp).
if(FLEXCOND_BUILD_TESTS OR FLEXCOND_BUILD_BENCH)
  add_library(flexcond_study_single OBJECT support/study_single.cpp)
  target_link_libraries(flexcond_study_single PUBLIC flexcond::setup flexcond::kernels flexcond::flexcond PRIVATE flexcond_warnings)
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
install(TARGETS flexcond flexcond_setup flexcond_kernels flexcond_default_links EXPORT flexcondTargets FILE_SET HEADERS
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS flexcond-reduce EXPORT flexcondTargets RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(EXPORT flexcondTargets NAMESPACE flexcond:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/flexcond)
configure_package_config_file(cmake/flexcondConfig.cmake.in
  ${PROJECT_BINARY_DIR}/flexcondConfig.cmake INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/flexcond)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/flexcondConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_SOURCE_DIR}/LICENSE DESTINATION ${CMAKE_INSTALL_DATADIR}/doc/flexcond)
install(FILES ${PROJECT_BINARY_DIR}/flexcondConfig.cmake ${PROJECT_BINARY_DIR}/flexcondConfigVersion.cmake
  ${PROJECT_SOURCE_DIR}/cmake/flexcond_body.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/flexcond)
