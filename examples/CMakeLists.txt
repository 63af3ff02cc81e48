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
