# Fuzz targets of the readers a user feeds files to: the CalculiX matrix run, Matrix Market and
# the body-file loader. With FLEXCOND_FUZZ=ON (clang and libFuzzer, scripts/sanitize.sh) each is a
# libFuzzer program and a bounded run of it is a test; otherwise each runs once over its seed
# corpus (corpus/<target>), so every build compiles the targets and checks their seeds.
option(FLEXCOND_FUZZ "Build the fuzz targets with libFuzzer (clang)" OFF)
set(FLEXCOND_FUZZ_RUNS 20000 CACHE STRING "Executions of each fuzz target in its test")

set(targets calculix matrix_market body_file)
if(FLEXCOND_FUZZ)
  # Coverage feedback from the readers in the set-up library too, not only from the target.
  target_compile_options(flexcond_setup PRIVATE -fsanitize=fuzzer-no-link)
endif()
foreach(t IN LISTS targets)
  set(corpus ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${t})
  if(FLEXCOND_FUZZ)
    add_executable(fuzz_${t} fuzz_${t}.cpp)
    target_compile_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
    target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
    # New inputs go to the build's own corpus (the first directory); the seeds are only read.
    set(work ${CMAKE_CURRENT_BINARY_DIR}/corpus_${t})
    file(MAKE_DIRECTORY ${work})
    add_test(NAME fuzz_${t} COMMAND fuzz_${t} -runs=${FLEXCOND_FUZZ_RUNS} -max_len=16384 -timeout=20
                                    -rss_limit_mb=2048 -print_final_stats=1 ${work} ${corpus})
  else()
    add_executable(fuzz_${t} fuzz_${t}.cpp fuzz_main.cpp)
    file(GLOB seeds CONFIGURE_DEPENDS ${corpus}/*)
    add_test(NAME fuzz_${t} COMMAND fuzz_${t} ${seeds})
  endif()
  target_link_libraries(fuzz_${t} PRIVATE flexcond::setup flexcond::flexcond flexcond_warnings)
  set_tests_properties(fuzz_${t} PROPERTIES LABELS "unit;fuzz")
endforeach()

add_executable(flexcond_fuzz_seeds EXCLUDE_FROM_ALL make_seeds.cpp)
target_link_libraries(flexcond_fuzz_seeds PRIVATE flexcond::setup flexcond::flexcond flexcond_warnings)
