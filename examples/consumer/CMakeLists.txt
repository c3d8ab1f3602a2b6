# A project of its own that uses an installed sqe, as a user's would. The test suite installs sqe
# to a scratch prefix and builds this twice (tests/consumer_project.cmake):
#   -DSQE_PARTS=core,backends     only those components (no Cairo, no pkg-config needed)
#   (SQE_PARTS empty)              the umbrella target sqe::sqe
cmake_minimum_required(VERSION 3.20)
project(sqe_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
set(SQE_PARTS "" CACHE STRING "sqe components to find, comma-separated; empty: all of sqe (sqe::sqe)")

if(SQE_PARTS)
  string(REPLACE "," ";" SQE_PARTS "${SQE_PARTS}")
  find_package(sqe REQUIRED COMPONENTS ${SQE_PARTS})
  add_executable(consumer harmonic_core.cpp)
  list(TRANSFORM SQE_PARTS PREPEND "sqe::")
  target_link_libraries(consumer PRIVATE ${SQE_PARTS})
else()
  find_package(sqe REQUIRED)
  add_executable(consumer readme.cpp)
  target_link_libraries(consumer PRIVATE sqe::sqe)
endif()
