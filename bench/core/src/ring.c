#include <string.h>

#include "hug/bench_ring.h"

int bench_ring_init(bench_ring_t *r, void *storage, size_t capacity, size_t size) {
  if (!r || !storage || capacity < 2 || (capacity & (capacity - 1)) != 0 || size == 0) return -1;
  r->buf = storage;
  r->size = size;
  r->mask = capacity - 1;
  atomic_init(&r->head, 0);
  atomic_init(&r->tail, 0);
  atomic_init(&r->dropped, 0);
  r->high_water = 0;
  return 0;
}

int bench_ring_push(bench_ring_t *r, const void *rec) {
  size_t h = atomic_load_explicit(&r->head, memory_order_relaxed);
  size_t t = atomic_load_explicit(&r->tail, memory_order_acquire);
  if (h - t > r->mask) {
    atomic_fetch_add_explicit(&r->dropped, 1, memory_order_relaxed);
    return -1;
  }
  memcpy(r->buf + (h & r->mask) * r->size, rec, r->size);
  atomic_store_explicit(&r->head, h + 1, memory_order_release);
  if (h + 1 - t > r->high_water) r->high_water = h + 1 - t;
  return 0;
}

int bench_ring_pop(bench_ring_t *r, void *rec) {
  size_t t = atomic_load_explicit(&r->tail, memory_order_relaxed);
  size_t h = atomic_load_explicit(&r->head, memory_order_acquire);
  if (t == h) return 0;
  memcpy(rec, r->buf + (t & r->mask) * r->size, r->size);
  atomic_store_explicit(&r->tail, t + 1, memory_order_release);
  return 1;
}

size_t bench_ring_count(const bench_ring_t *r) {
  return atomic_load_explicit(&r->head, memory_order_acquire) -
         atomic_load_explicit(&r->tail, memory_order_acquire);
}

size_t bench_ring_capacity(const bench_ring_t *r) {
  return r->mask + 1;
}

uint64_t bench_ring_dropped(const bench_ring_t *r) {
  return atomic_load_explicit(&r->dropped, memory_order_relaxed);
}
