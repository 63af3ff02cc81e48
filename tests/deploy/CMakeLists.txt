# A consumer of an installed flexcond (scripts of the suite: tests/deploy/run.sh installs the
# build into a temporary prefix and builds this against it): a run-time-only program whose body
# flexcond-reduce writes at build time, with its integrators compiled in one file, one with the
# installed default link, and a set-up program that reduces both bodies in process.
cmake_minimum_required(VERSION 3.25)
project(flexcond_deploy LANGUAGES CXX)

find_package(flexcond REQUIRED)
flexcond_add_body(deploy_link NAME deploy_link ARGS --modes 4 --length 0.8 --elements 10)

# The integrators of the scene, compiled once for both programs.
add_library(deploy_scene OBJECT scene_instances.cpp)
target_link_libraries(deploy_scene PUBLIC flexcond::kernels flexcond::runtime)
target_compile_definitions(deploy_scene PRIVATE FLEXCOND_RUNTIME_ONLY)

add_executable(deploy_runtime runtime_main.cpp)
target_link_libraries(deploy_runtime PRIVATE deploy_scene deploy_link flexcond::kernels flexcond::runtime)
target_compile_definitions(deploy_runtime PRIVATE FLEXCOND_RUNTIME_ONLY)

# The examples' default link, shipped in the installed archive flexcond::default_links.
add_executable(deploy_default default_main.cpp)
target_link_libraries(deploy_default PRIVATE deploy_scene flexcond::default_links flexcond::kernels flexcond::runtime)
target_compile_definitions(deploy_default PRIVATE FLEXCOND_RUNTIME_ONLY)

add_executable(deploy_setup setup_main.cpp)
target_link_libraries(deploy_setup PRIVATE deploy_scene flexcond::setup flexcond::kernels flexcond::runtime)
