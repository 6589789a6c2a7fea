# The paper's experiments as programs on the library API.
add_executable(single_leg_max_torque_jump single_leg_max_torque_jump.cpp)
target_link_libraries(single_leg_max_torque_jump PRIVATE jumpopt::core jumpopt_warnings)
target_compile_definitions(single_leg_max_torque_jump PRIVATE JUMPOPT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
if(JUMPOPT_BUILD_TESTS)
  add_test(NAME example_single_leg_max_torque_jump COMMAND single_leg_max_torque_jump)
  set_tests_properties(example_single_leg_max_torque_jump PROPERTIES
    PASS_REGULAR_EXPRESSION "take-off after 9[0-9]\\.[0-9] ms")
endif()
