# The HUG CAN protocol (no interface needed).
hug_test(test_protocol)

# Interoperation: canmatrix (Debian's python3-canmatrix) reads can_io/hug.dbc
# and decodes frames packed by hugbench to the same physical values.
add_executable(canio_vectors canio_vectors.c)
target_link_libraries(canio_vectors PRIVATE hug_can_io hug_warnings)
add_test(NAME protocol_canmatrix
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/dbc_decode.py
          ${PROJECT_SOURCE_DIR}/can_io/hug.dbc $<TARGET_FILE:canio_vectors>)
set_tests_properties(protocol_canmatrix PROPERTIES LABELS "unit" TIMEOUT 120)

# The committed DBC is what 'hugbench dbc' generates.
add_test(NAME protocol_dbc_check COMMAND hugbench dbc --check ${PROJECT_SOURCE_DIR}/can_io/hug.dbc)

# The bus-load table in can_io/README.md is what 'hugbench dbc --load' prints.
add_test(NAME protocol_bus_load_doc
  COMMAND sh -c "$<TARGET_FILE:hugbench> dbc --load > load.txt && grep -qF -f load.txt ${PROJECT_SOURCE_DIR}/can_io/README.md && test $(grep -cFx -f load.txt ${PROJECT_SOURCE_DIR}/can_io/README.md) -eq $(wc -l < load.txt)"
  WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})

# Over a real CAN socket (vcan): run by the 'vcan' test.
hug_vcan_test(test_vcan_protocol)

hug_pin_dds()

# canmatrix names the values of the frames a run put on the bus (its
# trace.log), as the DBC's VAL_ tables give them, and they agree with the
# controller mode changes the bench recorded.
add_test(NAME protocol_canmatrix_names
  COMMAND sh -c "rm -rf names && $1 test --no-dds --quiet --out names $2/fixtures/scenarios/depth-sensor-loss.yaml > /dev/null && /usr/bin/python3 $2/tests/protocol/dbc_names_bus.py $2/can_io/hug.dbc names/depth-sensor-loss"
          sh $<TARGET_FILE:hugbench> ${PROJECT_SOURCE_DIR}
  WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(protocol_canmatrix_names PROPERTIES LABELS "unit" TIMEOUT 300)
