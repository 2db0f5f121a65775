# dds: the bench's live state on DDS (Cyclone DDS): the IDL types (made by
# idlc in the build, in two namings), the publisher and the subscriber the
# monitor uses (hug_dds, prefix ddspub_).  See dds/README.md.

set(HUG_IDL_IN ${CMAKE_CURRENT_SOURCE_DIR}/idl/hugbench.idl.in)
set(HUG_IDL_DIR ${CMAKE_CURRENT_BINARY_DIR}/idl)
# native naming: hugbench::VehicleState, ...
set(MODULE_BEGIN "module hugbench {")
set(MODULE_END "};")
set(S "")
set(EXT "appendable")
configure_file(${HUG_IDL_IN} ${HUG_IDL_DIR}/hugbench.idl @ONLY)
# ROS 2 naming: hugbench_msgs::msg::dds_::VehicleState_, ... (rmw_cyclonedds)
set(MODULE_BEGIN "module hugbench_msgs { module msg { module dds_ {")
set(MODULE_END "}; }; };")
set(S "_")
set(EXT "final")
configure_file(${HUG_IDL_IN} ${HUG_IDL_DIR}/hugbench_msgs.idl @ONLY)

idlc_generate(TARGET hug_dds_types FILES ${HUG_IDL_DIR}/hugbench.idl ${HUG_IDL_DIR}/hugbench_msgs.idl
  WARNINGS no-implicit-extensibility)

# the standard ROS 2 messages (sensor_msgs Imu, FluidPressure, NavSatFix,
# nav_msgs Odometry and what they hold), in rmw_cyclonedds_cpp's naming:
# a target of their own, so that a ROS 2-type subscriber can be built from
# them and Cyclone alone (tests/dds/ros2_std_sub.c)
idlc_generate(TARGET hug_ros2_types FILES ${CMAKE_CURRENT_SOURCE_DIR}/idl/ros2_std.idl
  WARNINGS no-implicit-extensibility)

# idlc's targets carry the generated C as interface sources: linked PUBLIC,
# every program and test that links hug_dds would compile them again.  They
# are compiled once, into hug_dds (linked PRIVATE), and only their headers
# are passed on.
add_library(hug_dds STATIC src/ddspub.c src/lopin.c src/ros2std.c)
target_include_directories(hug_dds PUBLIC include
  $<TARGET_PROPERTY:hug_dds_types,INTERFACE_INCLUDE_DIRECTORIES>
  $<TARGET_PROPERTY:hug_ros2_types,INTERFACE_INCLUDE_DIRECTORIES>)
target_link_libraries(hug_dds PUBLIC CycloneDDS::ddsc m PRIVATE hug_dds_types hug_ros2_types hug_warnings)
