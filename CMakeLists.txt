cmake_minimum_required(VERSION 3.25)
project(hugbench VERSION 0.1.0 LANGUAGES C)

set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

# -Werror: on with -DHUG_WERROR=ON, or when the environment sets HUG_WERROR=ON
# (as .ci/run does, so that CI runs the README's command unchanged).
set(_hug_werror_default OFF)
if("$ENV{HUG_WERROR}" STREQUAL "ON")
  set(_hug_werror_default ON)
endif()
option(HUG_WERROR "Treat compiler warnings as errors" ${_hug_werror_default})
option(HUG_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)

# The C library's interfaces: POSIX and the GNU extensions (sendmmsg,
# mkostemp, pipe2, sched_setaffinity, open_memstream ...), for every file,
# here only.  (strerror_r is then GNU's, returning the message.)
add_compile_definitions(_GNU_SOURCE)

# Warnings and options for every hugbench target (not for imported ones).
add_library(hug_warnings INTERFACE)
target_compile_options(hug_warnings INTERFACE
  -Wall -Wextra -pedantic -Wconversion -Wshadow -Wdouble-promotion
  -Wstrict-prototypes -Wmissing-prototypes -Wformat=2 -Wundef
  -Wcast-qual -Wwrite-strings -Wvla -Wnull-dereference
  $<$<BOOL:${HUG_WERROR}>:-Werror>)
# ThreadSanitizer (exclusive with HUG_SANITIZE): CI runs the tests labelled
# "tsan" with it -- those that run the real-time thread beside the writer,
# the live feed (DDS), the Modbus server and the power-supply link.
option(HUG_TSAN "Build with ThreadSanitizer" OFF)
if(HUG_TSAN AND HUG_SANITIZE)
  message(FATAL_ERROR "HUG_TSAN and HUG_SANITIZE cannot be combined")
endif()
if(HUG_TSAN)
  target_compile_options(hug_warnings INTERFACE -fsanitize=thread -fno-omit-frame-pointer)
  target_link_options(hug_warnings INTERFACE -fsanitize=thread)
endif()
# Fuzzing (tests/fuzz): a build tree of its own with clang, every target
# instrumented for libFuzzer and under ASan + UBSan.
option(HUG_FUZZ "Build the libFuzzer targets (clang only; tests/fuzz)" OFF)
if(HUG_FUZZ)
  if(NOT CMAKE_C_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "HUG_FUZZ needs clang (-DCMAKE_C_COMPILER=clang)")
  endif()
  target_compile_options(hug_warnings INTERFACE
    -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
    -fno-omit-frame-pointer)
  target_link_options(hug_warnings INTERFACE -fsanitize=address,undefined)
endif()
if(HUG_SANITIZE)
  target_compile_options(hug_warnings INTERFACE
    -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  target_link_options(hug_warnings INTERFACE -fsanitize=address,undefined)
endif()

# Every dependency is looked up here, once (Debian's packages: .ci/setup).
find_package(PkgConfig REQUIRED)
pkg_check_modules(CYAML REQUIRED IMPORTED_TARGET libcyaml yaml-0.1)
pkg_check_modules(CMOCKA REQUIRED IMPORTED_TARGET cmocka)
pkg_check_modules(MODBUS REQUIRED IMPORTED_TARGET libmodbus)  # bench I/O (bench/MODBUS.md)
pkg_check_modules(SOCKETCAN REQUIRED IMPORTED_TARGET libsocketcan)  # can_io: the CAN controller (canio_ctl.h)
pkg_check_modules(JANSSON REQUIRED IMPORTED_TARGET jansson)  # run.json, verdicts.json, campaign.json
pkg_check_modules(GSL REQUIRED IMPORTED_TARGET gsl)  # campaigns: truncated-normal draws
pkg_check_modules(LIBXML2 IMPORTED_TARGET libxml-2.0)  # the fuzz targets' HTML oracle (HUG_FUZZ)
find_package(Threads REQUIRED)
find_package(CycloneDDS REQUIRED)  # dds/: the live feed

enable_testing()

add_subdirectory(plant)
add_subdirectory(can_io)
add_subdirectory(dds)
add_subdirectory(reports)
add_subdirectory(fixtures)
add_subdirectory(bench)
add_subdirectory(tests)

# Every benchmark of the project, into reports/BENCHMARKS.md (bench/perf/benchmarks.sh).
add_custom_target(benchmarks
  COMMAND bash ${CMAKE_SOURCE_DIR}/bench/perf/benchmarks.sh ${CMAKE_BINARY_DIR}
  DEPENDS hugbench hugctl plant_bench can_bench can_rtt_bench dds_bench modbus_bench test_rt
  USES_TERMINAL
  COMMENT "hugbench: every benchmark, into reports/BENCHMARKS.md")

# The README's main job: `cmake --build build --target main` runs one full
# 35 deg dive-and-climb cycle of the reference controller against the bench
# on virtual CAN (bench/cli/main_run.sh), and prints its summary.
add_custom_target(main
  COMMAND bash ${CMAKE_SOURCE_DIR}/bench/cli/main_run.sh ${CMAKE_BINARY_DIR}
  DEPENDS hugbench hugctl
  USES_TERMINAL
  COMMENT "hugbench: a 35 deg dive-and-climb cycle of the reference controller on virtual CAN")

# The stored golden runs that `hugbench test --baseline fixtures/baselines`
# compares with (fixtures/baselines/README.md): the nominal scenario run again
# and stored, its tolerances.txt kept.
add_custom_target(baselines
  COMMAND sh ${CMAKE_SOURCE_DIR}/fixtures/baselines/regenerate.sh $<TARGET_FILE:hugbench>
          ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR}/baselines-run
  DEPENDS hugbench
  USES_TERMINAL
  COMMENT "hugbench: the golden runs of fixtures/baselines, run again and stored")
