add_executable(bench_step bench_step.cpp $<TARGET_OBJECTS:flexcond_link_models>)
target_link_libraries(bench_step PRIVATE flexcond::flexcond flexcond_warnings benchmark::benchmark)
