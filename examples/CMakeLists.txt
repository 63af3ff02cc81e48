# flexcond_example_test(<name> MATCH <regex>... COMMAND <exe> <args>...): the example must exit
# with 0 and print lines matching every regex (cmake/run_and_match.cmake; ctest's own
# PASS_REGULAR_EXPRESSION would ignore the exit code).
function(flexcond_example_test name)
  cmake_parse_arguments(FE "" "" "MATCH;COMMAND" ${ARGN})
  list(POP_FRONT FE_COMMAND exe)
  set(cmd $<TARGET_FILE:${exe}> ${FE_COMMAND})
  add_test(NAME ${name}
           COMMAND ${CMAKE_COMMAND} "-DCOMMAND=${cmd}" "-DMATCH=${FE_MATCH}"
                   -P ${PROJECT_SOURCE_DIR}/cmake/run_and_match.cmake
           WORKING_DIRECTORY ${CMAKE_BINARY_DIR})
  set_tests_properties(${name} PROPERTIES LABELS unit)
endfunction()

# README.md's program, shown whole (the suite checks the copy: test_doc_excerpts).
add_executable(quick_start quick_start.cpp)
target_link_libraries(quick_start PRIVATE flexcond::default_links flexcond::kernels flexcond::flexcond flexcond_warnings)
target_compile_definitions(quick_start PRIVATE FLEXCOND_RUNTIME_ONLY)
if(FLEXCOND_BUILD_TESTS)
  flexcond_example_test(example_quick_start MATCH "t = 1.000 s: tip of link 10 at" COMMAND quick_start)
endif()

add_executable(reduction_accuracy reduction_accuracy.cpp)
target_link_libraries(reduction_accuracy PRIVATE flexcond::setup flexcond::kernels flexcond::flexcond flexcond_warnings)

# The main job: run-time headers only, the links shipped in flexcond::default_links.
add_executable(ten_body_pendulum ten_body_pendulum.cpp)
target_link_libraries(ten_body_pendulum PRIVATE flexcond::default_links flexcond::kernels flexcond::flexcond flexcond_warnings)
target_compile_definitions(ten_body_pendulum PRIVATE FLEXCOND_RUNTIME_ONLY)

add_executable(single_pendulum single_pendulum.cpp)
target_link_libraries(single_pendulum PRIVATE flexcond::setup flexcond::kernels flexcond::flexcond flexcond_warnings)

# A control loop at 1 ms frames: sensors, a PD torque input, one step (run-time headers only).
# The link is the body flexcond-reduce wrote at build time (flexcond_add_body, CMakeLists.txt):
# no set-up header and no set-up library, as on a target.
add_executable(hil_loop hil_loop.cpp)
target_link_libraries(hil_loop PRIVATE flexcond_default_link_8 flexcond::kernels flexcond::flexcond flexcond_warnings)
target_compile_definitions(hil_loop PRIVATE FLEXCOND_RUNTIME_ONLY)
if(FLEXCOND_BUILD_TESTS)
  # The loop must run its frames (controller stable, every step ok) and report its frame times.
  flexcond_example_test(example_hil_loop MATCH "frame time .*median" COMMAND hil_loop --t-end 2)
  flexcond_example_test(example_hil_loop_realtime MATCH "fixed-cost real-time scheme;iterations a frame: 2.00 on average, 2 at most"
                        COMMAND hil_loop --t-end 2 --realtime 2)
endif()

# The spin-up beam with and without geometric stiffening (builds its own link: set-up + run).
add_executable(spin_up_beam spin_up_beam.cpp $<TARGET_OBJECTS:flexcond_spin_up_runs>)
target_compile_definitions(spin_up_beam PRIVATE FLEXCOND_SPIN_UP_RUNS_PRECOMPILED)
target_link_libraries(spin_up_beam PRIVATE flexcond::setup flexcond::kernels flexcond::flexcond flexcond_warnings)

# The inertia coupling levels against the full model on the ten-link pendulum (run-time only).
add_executable(inertia_coupling inertia_coupling.cpp)
target_link_libraries(inertia_coupling PRIVATE flexcond::default_links flexcond::kernels flexcond::flexcond flexcond_warnings)
target_compile_definitions(inertia_coupling PRIVATE FLEXCOND_RUNTIME_ONLY)
if(FLEXCOND_BUILD_TESTS)
  # The example runs end to end and writes its CSV (the physics is checked in tests/effects/test_spin_up.cpp).
  flexcond_example_test(example_spin_up_beam MATCH "minimum in-plane tip deflection"
                        COMMAND spin_up_beam --t-end 5 --out ${CMAKE_BINARY_DIR}/results/spin_up_beam_smoke)
  flexcond_example_test(example_inertia_coupling MATCH "first order in a" COMMAND inertia_coupling --t-end 1)
endif()

# The mode/step advisor on the measured accuracy-versus-time study (flexcond/study/advisor.hpp).
add_executable(advise advise.cpp)
target_link_libraries(advise PRIVATE flexcond::setup flexcond::kernels flexcond::flexcond flexcond_warnings)
target_compile_definitions(advise PRIVATE FLEXCOND_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
if(FLEXCOND_BUILD_TESTS)
  flexcond_example_test(example_advise MATCH "predicted: tip error"
                        COMMAND advise --budget 1e-3 --study ${PROJECT_SOURCE_DIR}/docs/data/accuracy_vs_time.csv)
endif()

if(FLEXCOND_BUILD_TESTS)
  # The main job in short: the three solves of the ten-link chain agree (structured against
  # conventional to 1e-9 m and better over 0.05 s; measured 1e-13 ... 1e-12).
  flexcond_example_test(example_ten_body_pendulum
                        MATCH "condensed_structured +[0-9.]+ +[0-9.]+x +[0-9.]+e-(09|1[0-9])"
                        COMMAND ten_body_pendulum --modes 4 --t-end 0.05)
  # The one-iteration real-time scheme through the same three solves (its rho_inf 0.7 by default).
  flexcond_example_test(example_ten_body_pendulum_realtime1
                        MATCH "one iteration" "condensed_structured +[0-9.]+ +[0-9.]+x +[0-9.]+e-(09|1[0-9])"
                        COMMAND ten_body_pendulum --modes 4 --t-end 0.05 --step 1e-3 --integrator realtime1)
  flexcond_example_test(example_single_pendulum MATCH "max \\|tip deflection\\| = [0-9.]+e-0[2-4] m"
                        COMMAND single_pendulum --modes 4 --t-end 0.2)
  flexcond_example_test(example_reduction_accuracy MATCH "Reference: all [0-9]+ modes" COMMAND reduction_accuracy)
endif()

# A chain of solid links from CalculiX (scripts/solid_link.sh): the deck writer (set-up wing) and
# the run (run-time only: the body file and its visual part, the beam link as a generated header).
add_executable(solid_link_deck solid_link_deck.cpp)
target_link_libraries(solid_link_deck PRIVATE flexcond::setup flexcond::flexcond flexcond_warnings)
add_executable(solid_link_pendulum solid_link_pendulum.cpp)
target_link_libraries(solid_link_pendulum PRIVATE flexcond_default_link_8 flexcond::kernels flexcond::flexcond flexcond_warnings)
target_compile_definitions(solid_link_pendulum PRIVATE FLEXCOND_RUNTIME_ONLY)

# A spatial arm of a beam, a CalculiX solid and a rigid payload (docs/guide.md walks through it).
add_executable(spatial_arm spatial_arm.cpp)
target_link_libraries(spatial_arm PRIVATE flexcond::setup flexcond::kernels flexcond::flexcond flexcond_warnings)
if(FLEXCOND_BUILD_TESTS)
  find_program(FLEXCOND_CCX ccx)
  # The arm runs 1 s of frames from its rough pose, assembled first, and writes its VTK series.
  flexcond_example_test(example_spatial_arm MATCH "rough pose: step not_assembled" "assembled: ok"
                        "shoulder tracking error" "arm.pvd"
                        COMMAND spatial_arm --t-end 1 --vtk --every 100 --work ${CMAKE_BINARY_DIR}/results/spatial_arm_smoke
                                --ccx ${FLEXCOND_CCX})
endif()

# A sampled PD loop on a flexible arm against an RK4 reference under the same held inputs: the
# closed-loop hard case of docs/stability.md.
add_executable(closed_loop_arm closed_loop_arm.cpp $<TARGET_OBJECTS:flexcond_closed_loop_arm>)
target_compile_definitions(closed_loop_arm PRIVATE FLEXCOND_CLOSED_LOOP_ARM_PRECOMPILED)
target_link_libraries(closed_loop_arm PRIVATE flexcond::setup flexcond::kernels flexcond::flexcond flexcond_warnings)
