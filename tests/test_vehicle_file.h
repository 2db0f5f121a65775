/*
 * test_vehicle_file.h - shared by the two files of the test_vehicle_file
 * executable: test_vehicle_file.c (the files the vehicle loader reads,
 * what they load to, the unit table, the API's edges; main()) and
 * test_vehicle_file_bad.c (the files it refuses).
 */
#ifndef HUG_TEST_VEHICLE_FILE_H
#define HUG_TEST_VEHICLE_FILE_H

#include <stddef.h>

#ifndef HUG_SOURCE_DIR
#error "HUG_SOURCE_DIR must name the source root"
#endif
#define FIXTURES HUG_SOURCE_DIR "/fixtures/vehicles/"
#define DATA HUG_SOURCE_DIR "/tests/data/vehicles/"

/* Loads a file that must fail; checks code, position, field, no change,
 * through bench_vehicle_load and bench_vehicle_load_ex (same code, same
 * message).  line 0: a message without a position; field NULL: any. */
void expect_failure(const char *path, int code, unsigned line, const char *field);

/* The whole file at path, NUL-terminated (free() it); its length in *n. */
unsigned char *slurp(const char *path, size_t *n);

/* Writes text to path (created or truncated). */
void write_file(const char *path, const char *text);

/* The tests of test_vehicle_file_bad.c. */
void test_bad_files(void **state);
void test_messages_say_what(void **state);
void test_missing_file(void **state);
void test_key_cap(void **state);
void test_edits(void **state);
void test_sensor_edits(void **state);
void test_sensor_messages(void **state);
void test_stall_range(void **state);
void test_tail_needs_span(void **state);

#endif
