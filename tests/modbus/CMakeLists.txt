# The bench as a Modbus TCP server (bench/MODBUS.md), on loopback.
add_executable(test_modbus test_modbus.c test_modbus_rtu.c)
target_link_libraries(test_modbus PRIVATE PkgConfig::MODBUS PkgConfig::CMOCKA hug_bench_io hug_warnings)
target_compile_definitions(test_modbus PRIVATE HUGBENCH="$<TARGET_FILE:hugbench>")
add_dependencies(test_modbus hugbench)
add_test(NAME test_modbus COMMAND test_modbus)
set_tests_properties(test_modbus PROPERTIES LABELS "modbus;tsan" TIMEOUT 300
  ENVIRONMENT "CMOCKA_MESSAGE_OUTPUT=stdout")

# The map as served is the map documented: bench/modbus-map.csv (what tools
# read) and the table in bench/MODBUS.md are `hugbench modbus-map` output.
add_test(NAME modbus_map_csv COMMAND sh -c "$<TARGET_FILE:hugbench> modbus-map --csv | diff -u ${PROJECT_SOURCE_DIR}/bench/modbus-map.csv -")
add_test(NAME modbus_map_doc COMMAND sh -c "$<TARGET_FILE:hugbench> modbus-map --markdown > map.md && grep -qxFf map.md ${PROJECT_SOURCE_DIR}/bench/MODBUS.md && [ $(grep -cxFf map.md ${PROJECT_SOURCE_DIR}/bench/MODBUS.md) -eq $(wc -l < map.md) ]")
set_tests_properties(modbus_map_csv modbus_map_doc PROPERTIES LABELS "unit" TIMEOUT 60)

hug_pin_dds()
