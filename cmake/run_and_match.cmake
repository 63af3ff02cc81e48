# ctest helper: runs COMMAND (a ;-list) and passes only when it exits with 0 AND its standard
# output matches every regular expression in MATCH (a ;-list). ctest's own PASS_REGULAR_EXPRESSION
# ignores the exit code, so a program that prints the line and then fails would pass.
#   cmake -DCOMMAND="prog;arg" -DMATCH="re1;re2" -P run_and_match.cmake
execute_process(COMMAND ${COMMAND} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
message("${out}")
if(err)
  message("${err}")
endif()
if(NOT rc STREQUAL "0")
  message(FATAL_ERROR "run_and_match: exit status ${rc} (want 0): ${COMMAND}")
endif()
foreach(re IN LISTS MATCH)
  if(NOT out MATCHES "${re}")
    message(FATAL_ERROR "run_and_match: output does not match '${re}'")
  endif()
endforeach()
