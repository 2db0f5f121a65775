# CAN protocol and transport tests
hug_test(test_trace)
# the one naming rule of rejected frames, and events.csv's frame_rejected
hug_test(test_reject_name)
# the CAN controller's decisions (--bitrate, hug.dbc's bitrate, link kinds)
hug_test(test_canctl)
target_link_libraries(test_canctl PRIVATE hug_can_ctl)
hug_vcan_test(test_socketcan test_socketcan_link.c test_socketcan_recv.c)
# --bitrate and the controller's state on vcan: "do not apply"; a bitrate
# other than hug.dbc's refused
add_test(NAME canctl_vcan
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/canctl_vcan.sh $<TARGET_FILE:hugbench> ${CMAKE_CURRENT_BINARY_DIR}/canctl-vcan)
set_tests_properties(canctl_vcan PROPERTIES LABELS "vcan" SKIP_RETURN_CODE 77 TIMEOUT 120)

hug_pin_dds()
