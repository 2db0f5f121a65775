# libhug_can_io: the HUG CAN protocol (message table, pack/unpack, E2E
# counter + CRC, DBC export), the SocketCAN transport and candump-format
# traces.  The reference controller links this library only.
file(GLOB HUG_CANIO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.c)
add_library(hug_can_io STATIC ${HUG_CANIO_SOURCES})
target_include_directories(hug_can_io PUBLIC include PRIVATE src)
target_link_libraries(hug_can_io PUBLIC m PRIVATE hug_warnings)
target_compile_definitions(hug_can_io PRIVATE _DEFAULT_SOURCE)
