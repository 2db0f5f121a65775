# libhug_can_io: the HUG CAN protocol (message table, pack/unpack, E2E
# counter + CRC, DBC export), the SocketCAN transport and candump-format
# traces.  The reference controller links this library only.
file(GLOB HUG_CANIO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.c)
list(REMOVE_ITEM HUG_CANIO_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/src/ctl.c)
add_library(hug_can_io STATIC ${HUG_CANIO_SOURCES})
target_include_directories(hug_can_io PUBLIC include PRIVATE src)
target_link_libraries(hug_can_io PUBLIC m PRIVATE hug_warnings)

# libhug_can_ctl: the CAN controller behind an interface (hug/canio_ctl.h):
# bitrate and restart-ms, state and error counters, through Debian's
# libsocketcan (libsocketcan-dev) and one rtnetlink request.  The bench
# links it; the reference controller does not need it.
add_library(hug_can_ctl STATIC src/ctl.c)
target_include_directories(hug_can_ctl PUBLIC include PRIVATE src)
target_link_libraries(hug_can_ctl PUBLIC hug_can_io PkgConfig::SOCKETCAN m PRIVATE hug_warnings)
