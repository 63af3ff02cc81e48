add_executable(reduction_accuracy reduction_accuracy.cpp)
target_link_libraries(reduction_accuracy PRIVATE flexcond::flexcond flexcond_warnings)

add_executable(ten_body_pendulum ten_body_pendulum.cpp $<TARGET_OBJECTS:flexcond_link_models>)
target_link_libraries(ten_body_pendulum PRIVATE flexcond::flexcond flexcond_warnings)

add_executable(single_pendulum single_pendulum.cpp $<TARGET_OBJECTS:flexcond_link_models>)
target_link_libraries(single_pendulum PRIVATE flexcond::flexcond flexcond_warnings)

# A control loop at 1 ms frames: sensors, a PD torque input, one step (run-time headers only).
add_executable(hil_loop hil_loop.cpp $<TARGET_OBJECTS:flexcond_link_models>)
target_link_libraries(hil_loop PRIVATE flexcond::flexcond flexcond_warnings)
target_compile_definitions(hil_loop PRIVATE FLEXCOND_RUNTIME_ONLY)  # no set-up header, as on a target
if(FLEXCOND_BUILD_TESTS)
  # The loop must run its frames (controller stable, every step ok) and report its frame times.
  add_test(NAME example_hil_loop COMMAND hil_loop --t-end 2)
  set_tests_properties(example_hil_loop PROPERTIES LABELS unit PASS_REGULAR_EXPRESSION "frame time .*median")
endif()

# The spin-up beam with and without geometric stiffening (builds its own link: set-up + run).
add_executable(spin_up_beam spin_up_beam.cpp $<TARGET_OBJECTS:flexcond_spin_up_runs>)
target_compile_definitions(spin_up_beam PRIVATE FLEXCOND_SPIN_UP_RUNS_PRECOMPILED)
target_link_libraries(spin_up_beam PRIVATE flexcond::flexcond flexcond_warnings)

# The inertia coupling levels against the full model on the ten-link pendulum (run-time only).
add_executable(inertia_coupling inertia_coupling.cpp $<TARGET_OBJECTS:flexcond_link_models>)
target_link_libraries(inertia_coupling PRIVATE flexcond::flexcond flexcond_warnings)
target_compile_definitions(inertia_coupling PRIVATE FLEXCOND_RUNTIME_ONLY)
if(FLEXCOND_BUILD_TESTS)
  # The example runs end to end and writes its CSV (the physics is checked in tests/effects/test_spin_up.cpp).
  add_test(NAME example_spin_up_beam COMMAND spin_up_beam --t-end 5 --out ${CMAKE_BINARY_DIR}/results/spin_up_beam_smoke)
  set_tests_properties(example_spin_up_beam PROPERTIES LABELS unit PASS_REGULAR_EXPRESSION "minimum in-plane tip deflection")
  add_test(NAME example_inertia_coupling COMMAND inertia_coupling --t-end 1)
  set_tests_properties(example_inertia_coupling PROPERTIES LABELS unit PASS_REGULAR_EXPRESSION "first order in a")
endif()

# The mode/step advisor on the measured accuracy-versus-time study (flexcond/study/advisor.hpp).
add_executable(advise advise.cpp)
target_link_libraries(advise PRIVATE flexcond::flexcond flexcond_warnings)
target_compile_definitions(advise PRIVATE FLEXCOND_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
if(FLEXCOND_BUILD_TESTS)
  add_test(NAME example_advise COMMAND advise --budget 1e-3 --study ${PROJECT_SOURCE_DIR}/docs/data/accuracy_vs_time.csv)
  set_tests_properties(example_advise PROPERTIES LABELS unit PASS_REGULAR_EXPRESSION "predicted: tip error")
endif()
