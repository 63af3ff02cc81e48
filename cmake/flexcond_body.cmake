# flexcond_add_body(<target> NAME <identifier> [NAMESPACE <ns>] ARGS <flexcond-reduce options>...)
#
# Reduces a body once, at build time, with flexcond-reduce (tools/flexcond_reduce.cpp), and makes
# <target> an INTERFACE library whose include directory holds the generated header <identifier>.hpp
# (the body's values as constexpr data and `<ns>::<identifier>()`, the model; default namespace
# flexcond_bodies) and, beside it, the body file <identifier>.fcbody (target property
# FLEXCOND_BODY_FILE). A target that links <target> compiles the body into the program without any
# set-up code:
#
#   flexcond_add_body(arm_link NAME arm_link ARGS --modes 4 --length 0.8 --elements 10)
#   target_link_libraries(hil PRIVATE arm_link flexcond::kernels flexcond::flexcond)
#   // hil.cpp: #include "arm_link.hpp"  ...  const auto link = flexcond_bodies::arm_link();
function(flexcond_add_body target)
  cmake_parse_arguments(FB "" "NAME;NAMESPACE" "ARGS" ${ARGN})
  if(NOT FB_NAME)
    message(FATAL_ERROR "flexcond_add_body(${target}): NAME <identifier> is required")
  endif()
  if(NOT FB_NAMESPACE)
    set(FB_NAMESPACE flexcond_bodies)
  endif()
  set(dir ${CMAKE_CURRENT_BINARY_DIR}/flexcond_bodies/${target})
  set(header ${dir}/${FB_NAME}.hpp)
  set(file ${dir}/${FB_NAME}.fcbody)
  add_custom_command(OUTPUT ${header} ${file}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${dir}
    COMMAND flexcond::reduce ${FB_ARGS} --name ${FB_NAME} --namespace ${FB_NAMESPACE} --header ${header} --file ${file}
    DEPENDS flexcond::reduce
    COMMENT "flexcond-reduce: ${FB_NAME}"
    VERBATIM)
  add_custom_target(${target}_reduce DEPENDS ${header} ${file})
  add_library(${target} INTERFACE)
  target_include_directories(${target} INTERFACE ${dir})
  # Followed transitively: every target that links ${target} is built after the body is written.
  add_dependencies(${target} ${target}_reduce)
  set_target_properties(${target} PROPERTIES FLEXCOND_BODY_FILE ${file})
endfunction()
