/* test_modbus's helpers, shared by its files (test_modbus.c, where they are
 * defined, and test_modbus_rtu.c). */
#ifndef HUG_TEST_MODBUS_H
#define HUG_TEST_MODBUS_H

#include <stddef.h>

#include <modbus/modbus.h>

#define MAP_VERSION 2 /* bench/MODBUS.md */

/* Starts `hugbench run` for `secs` and reads the port it listens on; with
 * `rtu` (--modbus-rtu's argument) it serves RTU too. */
void start_bench_rtu(double secs, const char *rtu);
/* Waits for the bench to end; its exit status (-1: killed). */
int wait_bench(void);
/* A client of the bench's TCP server, connected. */
modbus_t *client(void);
/* Polls until the simulated time passes t; the time read then. */
double wait_sim_time(modbus_t *c, double t, const char *what);
/* Polls until discrete input `addr` reads `value`. */
void wait_input_bit(modbus_t *c, int addr, int value, const char *what);
/* The run's record file `name`, read whole (a static buffer). */
char *slurp(const char *name);
/* Removes the run's directory. */
void cleanup(void);
/* Whether Debian's mbpoll is installed. */
int have_mbpoll(void);
/* Runs `mbpoll ARGS` into out (its standard output and error); its status. */
int mbpoll(const char *args, char *out, size_t size);

/* test_modbus_rtu.c */
void test_rtu(void **state);

#endif
