/* tests/capi/capi_test_util.h: shared by the C tests of the C API: a check
 * macro, the host's Ricker (the same formula as sim/motion.cpp) and a
 * two-thread host scheduler (pthreads) in Box2D v3's task-callback style. */
#ifndef MPSQ_CAPI_TEST_UTIL_H
#define MPSQ_CAPI_TEST_UTIL_H
#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "mpsquake/mpsquake.h"

static int g_failures = 0; /* the test program's own counter, not the library's */
#define CHECK(cond)                                                           \
  do {                                                                        \
    if (!(cond)) {                                                            \
      fprintf(stderr, "%s:%d: CHECK failed: %s\n", __FILE__, __LINE__, #cond); \
      ++g_failures;                                                           \
    }                                                                         \
  } while (0)

/* the Ricker wavelet's velocity e'(t) = A (t - t0) exp(-s^2), s = pi fc (t - t0),
 * in the order of operations of sim/motion.cpp (so bitwise the same) */
static inline double host_ricker_velocity(double A, double fc, double t0, double t) {
  if (t < 0) return 0;
  const double s = 3.141592653589793 * fc * (t - t0);
  return A * (t - t0) * exp(-s * s);
}

/* Two workers: the caller runs the first half of the items, a new pthread
 * the second half; finish_task joins it. */
typedef struct two_thread_job {
  pthread_t th;
  mpsq_task_fn* task;
  int32_t start, end;
  void* ctx;
} two_thread_job;

static inline void* two_thread_body(void* p) {
  two_thread_job* j = (two_thread_job*)p;
  j->task(j->start, j->end, 1, j->ctx);
  return NULL;
}

static inline void* two_thread_enqueue(mpsq_task_fn* task, int32_t count, int32_t min_range, void* task_ctx, void* user) {
  (void)user;
  int32_t half = count / 2;
  if (half < min_range || count < 2) { /* too small to split: run it here */
    task(0, count, 0, task_ctx);
    return NULL;
  }
  two_thread_job* j = (two_thread_job*)malloc(sizeof *j);
  if (!j || (j->task = task, j->start = half, j->end = count, j->ctx = task_ctx,
             pthread_create(&j->th, NULL, two_thread_body, j) != 0)) {
    free(j);
    task(0, count, 0, task_ctx);
    return NULL;
  }
  task(0, half, 0, task_ctx);
  return j;
}

static inline void two_thread_finish(void* user_task, void* user) {
  (void)user;
  two_thread_job* j = (two_thread_job*)user_task;
  pthread_join(j->th, NULL);
  free(j);
}

/* the library's serial path through the host callbacks: everything inline */
static inline void* inline_enqueue(mpsq_task_fn* task, int32_t count, int32_t min_range, void* task_ctx, void* user) {
  (void)min_range;
  int* calls = (int*)user;
  ++*calls;
  /* odd split on purpose: ranges of 3 items */
  for (int32_t b = 0; b < count; b += 3) task(b, b + 3 < count ? b + 3 : count, 0, task_ctx);
  return NULL;
}
static inline void inline_finish(void* t, void* u) {
  (void)t;
  (void)u;
}

#endif
