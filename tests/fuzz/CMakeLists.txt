# Fuzz targets (libFuzzer from Debian's clang; tests/fuzz/README.md).
#
# They are built in a tree of their own (clang, -DHUG_FUZZ=ON: every library
# instrumented, ASan + UBSan), which the test fuzz_build configures and
# builds under the main build (build/fuzz); each fuzz_NAME test then runs
# one target for HUG_FUZZ_SECONDS (default 6) from its seed corpus
# (corpus/NAME) and fails on any crash, sanitizer report or broken oracle.
set(HUG_FUZZ_TARGETS can_frame candump vehicle scenario psu_desc modbus report set campaign)

if(HUG_FUZZ)
  if(NOT LIBXML2_FOUND)
    message(FATAL_ERROR "HUG_FUZZ needs libxml2 (libxml2-dev)")
  endif()
  add_custom_target(fuzzers)
  foreach(t IN LISTS HUG_FUZZ_TARGETS)
    add_executable(fuzz_${t} fuzz_${t}.c)
    target_link_libraries(fuzz_${t} PRIVATE hug_bench hug_can_io hug_reports hug_warnings)
    target_compile_definitions(fuzz_${t} PRIVATE HUG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
    add_dependencies(fuzzers fuzz_${t})
  endforeach()
  # the server's request check, from the bench's Modbus library (bench/io)
  target_link_libraries(fuzz_modbus PRIVATE hug_bench_io PkgConfig::MODBUS Threads::Threads)
  target_link_libraries(fuzz_report PRIVATE PkgConfig::LIBXML2)
  target_link_libraries(fuzz_campaign PRIVATE hug_bench_campaign)
else()
  find_program(HUG_CLANG NAMES clang-14 clang)
  set(_dir ${CMAKE_BINARY_DIR}/fuzz)
  if(DEFINED ENV{HUG_FUZZ_SECONDS})
    set(_secs $ENV{HUG_FUZZ_SECONDS})
  else()
    set(_secs 6)
  endif()
  add_test(NAME fuzz_build
    COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/build.sh "${HUG_CLANG}" ${PROJECT_SOURCE_DIR} ${_dir})
  set_tests_properties(fuzz_build PROPERTIES FIXTURES_SETUP fuzzers LABELS "fuzz" TIMEOUT 1200)
  foreach(t IN LISTS HUG_FUZZ_TARGETS)
    add_test(NAME fuzz_${t}
      COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/run.sh ${_dir}/tests/fuzz/fuzz_${t}
        ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${t} ${CMAKE_CURRENT_BINARY_DIR}/work/${t} ${_secs})
    set_tests_properties(fuzz_${t} PROPERTIES FIXTURES_REQUIRED fuzzers LABELS "fuzz"
      TIMEOUT 1800)
  endforeach()
endif()

hug_costs()
