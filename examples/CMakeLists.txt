add_executable(example_custom_energy custom_energy.cpp)
target_link_libraries(example_custom_energy PRIVATE sqe::sqe)
add_executable(example_giraffe_asap giraffe_asap.cpp)
target_link_libraries(example_giraffe_asap PRIVATE sqe::sqe)
