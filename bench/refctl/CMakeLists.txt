# The reference controller's logic: the board's control law and protocol
# state machine as a library (no I/O, no clock, no allocation), beside the
# bench's core.  It links hug_can_io only.  hugctl, the program around it
# (SocketCAN, clocks, options, log), is a fixture: fixtures/controller.
add_library(hug_refctl STATIC src/refctl.c src/refctl_args.c)
target_include_directories(hug_refctl PUBLIC include PRIVATE src)
target_link_libraries(hug_refctl PUBLIC hug_can_io m PRIVATE hug_warnings)
