# The ROS 2 messages (dds/ros2/msg/*.msg) and the ROS 2 naming IDL that
# dds/CMakeLists.txt makes from dds/idl/hugbench.idl.in are the same types:
# same structs, same fields in the same order, mapped types, module
# hugbench_msgs::msg::dds_, names ending in "_", @final.  The IDL is written
# by configure_file() when the build is configured (and again whenever the
# template changes), so the test needs nothing built, only that file.
set(HUG_ROS2_IDL ${PROJECT_BINARY_DIR}/dds/idl/hugbench_msgs.idl)
add_test(NAME dds_ros2_msgs
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_ros2_msgs.py
          ${HUG_ROS2_IDL} ${PROJECT_SOURCE_DIR}/dds/ros2/msg)
set_tests_properties(dds_ros2_msgs PROPERTIES LABELS "unit" TIMEOUT 60
  REQUIRED_FILES ${HUG_ROS2_IDL})

# The standard ROS 2 message IDL against the ROS 2 .msg files it is written
# from (tests/dds/ros2_std_msgs: copies of ros2/common_interfaces and
# ros2/rcl_interfaces): the same fields, types and constants
add_test(NAME dds_ros2_std_idl
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_ros2_std_idl.py
          ${PROJECT_SOURCE_DIR}/dds/idl/ros2_std.idl ${CMAKE_CURRENT_SOURCE_DIR}/ros2_std_msgs)
set_tests_properties(dds_ros2_std_idl PROPERTIES LABELS "unit" TIMEOUT 60)

# --ros2-names, --native-names and both (bench/cli's parser of a run's options)
hug_test(test_dds_naming ${PROJECT_SOURCE_DIR}/bench/cli/src/run_options.c)
target_include_directories(test_dds_naming PRIVATE ${PROJECT_SOURCE_DIR}/bench/cli/src)

hug_pin_dds()
