find_package(doctest REQUIRED)

add_library(flexcond_doctest_main OBJECT doctest_main.cpp)
target_link_libraries(flexcond_doctest_main PUBLIC doctest::doctest flexcond::flexcond flexcond_warnings)

# flexcond_test(<name> <source> [LABELS l...]): one focused executable per test file, so the
# Eigen-heavy translation units build in parallel and a failure names its layer.
function(flexcond_test name source)
  cmake_parse_arguments(FT "" "" "LABELS" ${ARGN})
  add_executable(${name} ${source} $<TARGET_OBJECTS:flexcond_doctest_main>)
  target_link_libraries(${name} PRIVATE doctest::doctest flexcond::flexcond flexcond_warnings)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  add_test(NAME ${name} COMMAND ${name})
  if(NOT FT_LABELS)
    set(FT_LABELS unit)
  endif()
  set_tests_properties(${name} PROPERTIES LABELS "${FT_LABELS}")
endfunction()

flexcond_test(test_fem_element fem/test_beam_element.cpp)
flexcond_test(test_fem_analytic fem/test_beam_analytic.cpp)
flexcond_test(test_fem_input fem/test_fem_input.cpp)
flexcond_test(test_reduction reduction/test_reduction.cpp)
flexcond_test(test_reduction_input reduction/test_reduction_input.cpp)
flexcond_test(test_reduction_sparse reduction/test_reduction_sparse.cpp)
# Modal section loads (strain / bending-moment sensor) against cantilever statics.
flexcond_test(test_section_loads reduction/test_section_loads.cpp)

# Run-time tests: they get link models from the precompiled set-up unit and include no FE or
# reduction code themselves.
function(flexcond_dynamics_test name source)
  flexcond_test(${name} ${source} ${ARGN})
  target_sources(${name} PRIVATE $<TARGET_OBJECTS:flexcond_link_models>)
endfunction()

flexcond_dynamics_test(test_solvers_agree system/test_solvers_agree.cpp)
flexcond_dynamics_test(test_conservation system/test_conservation.cpp)
# The sparse conventional solve (the cost study's baseline) against the dense one.
flexcond_dynamics_test(test_conventional_sparse system/test_conventional_sparse.cpp)
flexcond_dynamics_test(test_limits system/test_limits.cpp)
flexcond_dynamics_test(test_no_allocation system/test_no_allocation.cpp)
# The counting operator new/delete pair malloc/free on purpose.
target_compile_options(test_no_allocation PRIVATE -Wno-mismatched-new-delete)
flexcond_dynamics_test(test_joint_jacobians joints/test_joint_jacobians.cpp)
# Guards for the speed redesign: momentum, signed energy, solver trajectories, tip regression.
flexcond_dynamics_test(test_redesign_guards system/test_redesign_guards.cpp)
# A float scene through the whole step, against the same runs in double.
flexcond_dynamics_test(test_float_scene system/test_float_scene.cpp)
# The Gram form of the body condensation against the direct form, both condensed solvers.
flexcond_dynamics_test(test_gram_condensation system/test_gram_condensation.cpp)
# Malloc-level allocation count (operator new and malloc/calloc/realloc/aligned allocations),
# with NDEBUG so Eigen's own malloc assertion is off and only the counters decide.
flexcond_dynamics_test(test_no_allocation_ndebug system/test_no_allocation_ndebug.cpp)
target_compile_definitions(test_no_allocation_ndebug PRIVATE NDEBUG)
target_compile_options(test_no_allocation_ndebug PRIVATE -Wno-mismatched-new-delete)
# The same check on the float scene and the Gram-form condensation, in its own unit.
flexcond_dynamics_test(test_no_allocation_variants system/test_no_allocation_variants.cpp)
target_compile_definitions(test_no_allocation_variants PRIVATE NDEBUG)
target_compile_options(test_no_allocation_variants PRIVATE -Wno-mismatched-new-delete)
# Generator of support/pendulum_tip_reference.hpp (run once, by hand; see the header).
add_executable(make_pendulum_tip_reference EXCLUDE_FROM_ALL tools/make_pendulum_tip_reference.cpp
               $<TARGET_OBJECTS:flexcond_link_models>)
target_link_libraries(make_pendulum_tip_reference PRIVATE flexcond::flexcond flexcond_warnings)
target_include_directories(make_pendulum_tip_reference PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
flexcond_test(test_body_dynamics body/test_body_dynamics.cpp)
flexcond_test(test_full_order body/test_full_order.cpp)
flexcond_dynamics_test(test_hard_cases integrators/test_hard_cases.cpp)
flexcond_dynamics_test(test_generalized_alpha integrators/test_generalized_alpha.cpp)
flexcond_dynamics_test(test_hard_cases_implicit integrators/test_hard_cases_implicit.cpp LABELS long)
flexcond_dynamics_test(test_template_extremes integrators/test_template_extremes.cpp)
flexcond_test(test_dependent_basis integrators/test_dependent_basis.cpp)

# Compile-time topology check: this must fail to compile with a readable message.
set(FLEXCOND_FAILTEST_INCLUDES -I${PROJECT_SOURCE_DIR}/include -isystem ${EIGEN3_INCLUDE_DIR})
if(NOT Boost_INCLUDE_DIRS STREQUAL "/usr/include")  # a system dir as -isystem breaks include_next
  list(APPEND FLEXCOND_FAILTEST_INCLUDES -isystem ${Boost_INCLUDE_DIRS})
endif()
add_test(NAME failtest_joint_missing_body
         COMMAND ${CMAKE_CXX_COMPILER} -std=c++20 -fsyntax-only ${FLEXCOND_FAILTEST_INCLUDES}
                 ${CMAKE_CURRENT_SOURCE_DIR}/failtest/joint_missing_body.cpp)
set_tests_properties(failtest_joint_missing_body PROPERTIES LABELS failtest
  PASS_REGULAR_EXPRESSION "names a body the scene does not have")

# The run-time wing alone, as an embedded target builds it: no set-up header (FLEXCOND_RUNTIME_ONLY
# turns each into an #error), no exceptions, no RTTI.
add_executable(test_runtime_wing runtime/runtime_wing_step.cpp $<TARGET_OBJECTS:flexcond_link_models>)
target_link_libraries(test_runtime_wing PRIVATE flexcond::flexcond flexcond_warnings)
target_compile_definitions(test_runtime_wing PRIVATE FLEXCOND_RUNTIME_ONLY)
target_compile_options(test_runtime_wing PRIVATE -fno-exceptions -fno-rtti)
add_test(NAME test_runtime_wing COMMAND test_runtime_wing)
set_tests_properties(test_runtime_wing PROPERTIES LABELS unit PASS_REGULAR_EXPRESSION "runtime wing: ok")
# Applied loads, actuators, spring-dampers and sensors against closed-form mechanics.
flexcond_dynamics_test(test_loads_and_sensors effects/test_loads_and_sensors.cpp)
# Modal damping effects: logarithmic decrement of an uncoupled mode, every integrator.
flexcond_dynamics_test(test_damping effects/test_damping.cpp)
# Inertia coupling levels: constant / first-order blocks, energy of each level.
flexcond_dynamics_test(test_inertia_coupling body/test_inertia_coupling.cpp)
# Geometric stiffening: FE axial forces, Euler load, rotating-cantilever frequencies (builds
# its own links: a set-up and run-time unit).
flexcond_test(test_geometric_stiffening effects/test_geometric_stiffening.cpp)
# The spin-up beam: bounded with stiffening (converged), divergent without.
flexcond_test(test_spin_up effects/test_spin_up.cpp)
target_sources(test_spin_up PRIVATE $<TARGET_OBJECTS:flexcond_spin_up_runs>)
target_compile_definitions(test_spin_up PRIVATE FLEXCOND_SPIN_UP_RUNS_PRECOMPILED)
# A joint type defined in the test (not in include/) through all three solvers.
flexcond_dynamics_test(test_user_joint joints/test_user_joint.cpp)
# Driven (rheonomic) revolute and prismatic joints.
flexcond_dynamics_test(test_driven_joint joints/test_driven_joint.cpp)
# The mode/step advisor: its picks for three tip budgets on the single pendulum, rerun against
# the all-mode reference; no cheaper point of the measured study (docs/data/) meets them.
flexcond_dynamics_test(test_advisor study/test_advisor.cpp)
target_sources(test_advisor PRIVATE $<TARGET_OBJECTS:flexcond_study_single>)
target_compile_definitions(test_advisor PRIVATE FLEXCOND_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# Bounded by the study data (the picks and the cheaper points near each budget): 9 s measured.
set_tests_properties(test_advisor PROPERTIES TIMEOUT 300)
