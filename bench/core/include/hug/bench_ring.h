/*
 * hug/bench_ring.h - lock-free single-producer single-consumer ring of
 * fixed-size records, between the real-time thread (producer) and the
 * non-real-time writer (consumer).
 *
 * The caller provides the storage (capacity a power of two, records of
 * `size` bytes).  Push and pop never block, never allocate, and are
 * wait-free; one thread may push and one other thread may pop at the same
 * time.  A push onto a full ring fails and is counted (dropped).
 */
#ifndef HUG_BENCH_RING_H
#define HUG_BENCH_RING_H

#include <stdatomic.h>
#include <stddef.h>
#include <stdint.h>

typedef struct {
  unsigned char *buf;
  size_t size;         /* bytes per record */
  size_t mask;         /* capacity - 1 */
  _Atomic size_t head; /* next slot to write (producer) */
  _Atomic size_t tail; /* next slot to read (consumer) */
  _Atomic uint64_t dropped;
  uint64_t high_water; /* producer's view of the fullest it has been */
} bench_ring_t;

/* storage: capacity * size bytes, capacity a power of two >= 2.
 * Returns 0 or -1 (bad capacity). */
int bench_ring_init(bench_ring_t *r, void *storage, size_t capacity, size_t size);
/* Copies one record in.  Returns 0, or -1 when full (counted in dropped). */
int bench_ring_push(bench_ring_t *r, const void *rec);
/* Copies one record out.  Returns 1, or 0 when empty. */
int bench_ring_pop(bench_ring_t *r, void *rec);
size_t bench_ring_count(const bench_ring_t *r);
size_t bench_ring_capacity(const bench_ring_t *r);
uint64_t bench_ring_dropped(const bench_ring_t *r);

#endif
