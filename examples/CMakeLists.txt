add_executable(reduction_accuracy reduction_accuracy.cpp)
target_link_libraries(reduction_accuracy PRIVATE flexcond::flexcond flexcond_warnings)

add_executable(ten_body_pendulum ten_body_pendulum.cpp $<TARGET_OBJECTS:flexcond_link_models>)
target_link_libraries(ten_body_pendulum PRIVATE flexcond::flexcond flexcond_warnings)

add_executable(single_pendulum single_pendulum.cpp $<TARGET_OBJECTS:flexcond_link_models>)
target_link_libraries(single_pendulum PRIVATE flexcond::flexcond flexcond_warnings)
