# One benchmark binary from focused translation units, so they compile in parallel.
# Fig. 2 is split by mode count (bench_solve_*.cpp): in one unit it compiled for over half an hour.
add_executable(bench_step bench_main.cpp bench_solve_0_4.cpp bench_solve_8.cpp bench_solve_16.cpp bench_solve_32.cpp
               bench_solve_64.cpp bench_integrators.cpp bench_growth.cpp bench_growth_large.cpp bench_effects.cpp
               bench_scalar.cpp)
find_package(Threads REQUIRED)
target_link_libraries(bench_step PRIVATE flexcond::default_links flexcond::setup flexcond::kernels flexcond::flexcond flexcond_warnings benchmark::benchmark Threads::Threads)

# The accuracy-versus-time study (no Google Benchmark: whole runs timed with steady_clock).
add_executable(accuracy_vs_time accuracy_vs_time.cpp ${PROJECT_SOURCE_DIR}/support/study_ten_link.cpp
               ${PROJECT_SOURCE_DIR}/support/study_ten_link_many.cpp
               $<TARGET_OBJECTS:flexcond_study_single>)
target_link_libraries(accuracy_vs_time PRIVATE flexcond::default_links flexcond::setup flexcond::kernels flexcond::flexcond flexcond_warnings Threads::Threads)

# Per-step latency of generalized-alpha: median, p99, p99.9 and the worst of 1e5 steps, default and
# real-time contract (no Google Benchmark: every step timed on its own).
add_executable(step_latency step_latency.cpp $<TARGET_OBJECTS:flexcond_closed_loop_arm>)
target_compile_definitions(step_latency PRIVATE FLEXCOND_CLOSED_LOOP_ARM_PRECOMPILED)
target_link_libraries(step_latency PRIVATE flexcond::default_links flexcond::setup flexcond::kernels flexcond::flexcond flexcond_warnings)

# The parts of one step (evaluation, kinematics, factorisation, substitution) against whole steps.
add_executable(step_parts step_parts.cpp)
target_link_libraries(step_parts PRIVATE flexcond::default_links flexcond::setup flexcond::kernels flexcond::flexcond flexcond_warnings)

# The Newton iteration's contraction against the exact Jacobian of the step (docs/stability.md).
add_executable(newton_contraction newton_contraction.cpp)
target_link_libraries(newton_contraction PRIVATE flexcond::setup flexcond::kernels flexcond::flexcond flexcond_warnings)

# How far a generalized-alpha configuration carries the ten-link pendulum (docs/stability.md).
add_executable(real_time_reach real_time_reach.cpp)
target_link_libraries(real_time_reach PRIVATE flexcond::setup flexcond::kernels flexcond::flexcond flexcond_warnings)
