# A tiny project outside the jumpopt build that uses an installed jumpopt through find_package.
# Built and run by run_consumer_test.cmake (CTest: install_and_find_package); to try it by hand:
#   cmake --install build --prefix /tmp/jumpopt-prefix
#   cmake -S tests/consumer -B /tmp/consumer -DCMAKE_PREFIX_PATH=/tmp/jumpopt-prefix
#   cmake --build /tmp/consumer
#   /tmp/consumer/jumpopt_consumer robots/single_dof_leg.yaml examples/tasks/single_leg_max_height.yaml /tmp/c
cmake_minimum_required(VERSION 3.25)
project(jumpopt_consumer LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

# trajopt and report are optional components: a package built without IPOPT has neither the
# optimizer nor the studies, and the consumer then checks the model alone.
find_package(jumpopt 0.1 REQUIRED COMPONENTS core OPTIONAL_COMPONENTS trajopt report)
message(STATUS "jumpopt ${jumpopt_VERSION} from ${jumpopt_DIR}, robots in ${jumpopt_ROBOTS_DIR}")

add_executable(jumpopt_consumer main.cpp)
target_link_libraries(jumpopt_consumer PRIVATE jumpopt::core)
if(jumpopt_trajopt_FOUND)
  target_link_libraries(jumpopt_consumer PRIVATE jumpopt::trajopt)
  target_compile_definitions(jumpopt_consumer PRIVATE JUMPOPT_CONSUMER_WITH_TRAJOPT)
endif()
if(NOT jumpopt_report_FOUND)
  message(FATAL_ERROR "the installed jumpopt has no report component")
endif()
target_link_libraries(jumpopt_consumer PRIVATE jumpopt::report)
