/* examples/c_host.c: a C host that owns its time loop and its threads and
 * embeds the mpsquake kernels through the C API (include/mpsquake/mpsquake.h).
 *
 *   c_host SCENE OUT [key=value ...]
 *
 * The same as examples/fortran_host.f90, from C, with the host's own
 * scheduler: the library's parallel loops run on the host's two pthreads
 * through Box2D v3 style task callbacks (enqueue_task / finish_task). The
 * host drives the column's viscous base with its own Ricker wavelet (the
 * scene's [input.x] motion computed here, in sim/motion.cpp's order of
 * operations), reads the surface receiver back after every step and writes
 * t, acceleration, velocity, displacement (x, y) with 17 significant
 * digits: bitwise the record of `mpsquake run SCENE` (CTest
 * c_host_column, tests/capi/run_host_check.sh). */
#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>

#include "mpsquake/mpsquake.h"

/* ---- the host's job system: the caller takes the first half of a task's
 * items, a pthread the second; finish_task joins it */
typedef struct job {
  pthread_t th;
  mpsq_task_fn* task;
  int32_t start, end;
  void* ctx;
} job;

static void* job_body(void* p) {
  job* j = (job*)p;
  j->task(j->start, j->end, 1, j->ctx);
  return NULL;
}

static void* enqueue_task(mpsq_task_fn* task, int32_t count, int32_t min_range, void* task_ctx, void* user) {
  long* tasks = (long*)user; /* the host's own counter */
  ++*tasks;
  const int32_t half = count / 2;
  job* j = half >= min_range && count >= 2 ? (job*)malloc(sizeof *j) : NULL;
  if (j) {
    j->task = task;
    j->start = half;
    j->end = count;
    j->ctx = task_ctx;
    if (pthread_create(&j->th, NULL, job_body, j) != 0) {
      free(j);
      j = NULL;
    }
  }
  if (!j) { /* run it all here; NULL tells the library it is done */
    task(0, count, 0, task_ctx);
    return NULL;
  }
  task(0, half, 0, task_ctx);
  return j;
}

static void finish_task(void* user_task, void* user) {
  (void)user;
  job* j = (job*)user_task;
  pthread_join(j->th, NULL);
  free(j);
}

/* the scene's Ricker in velocity (sim/motion.cpp, make_ricker) */
static double ricker_velocity(double A, double fc, double t0, double t) {
  if (t < 0) return 0;
  const double s = 3.141592653589793 * fc * (t - t0);
  return A * (t - t0) * exp(-s * s);
}

int main(int argc, char** argv) {
  if (argc < 3) {
    fprintf(stderr, "usage: c_host SCENE OUT [key=value ...]\n");
    return 2;
  }
  long tasks = 0;
  mpsq_options opt;
  mpsq_options_init(&opt);
  opt.enqueue_task = enqueue_task;
  opt.finish_task = finish_task;
  opt.worker_count = 2;
  opt.user_context = &tasks;
  opt.host_base_input = 1;
  mpsq_sim* sim = NULL;
  char err[1024];
  mpsq_status st = mpsq_create_from_file(argv[1], (const char* const*)(argv + 3), (size_t)(argc - 3), &opt, &sim,
                                         err, sizeof err);
  if (st != MPSQ_OK) {
    fprintf(stderr, "c_host: %s: %s\n", mpsq_status_name(st), err);
    return 1;
  }
  FILE* out = fopen(argv[2], "w");
  if (!out) {
    perror(argv[2]);
    mpsq_destroy(sim);
    return 1;
  }
  fprintf(out, "# t ax ay vx vy dx dy (surface receiver; s, m/s2, m/s, m)\n");
  size_t seen = 0;
  double peak = 0;
  while (!mpsq_over(sim)) { /* the host's time loop */
    const double v = ricker_velocity(1.0, 4.0, 0.5, mpsq_time(sim));
    st = mpsq_set_base_input(sim, v, v);
    if (st == MPSQ_OK) st = mpsq_step(sim, 1);
    if (st != MPSQ_OK) {
      fprintf(stderr, "c_host: %s: %s\n", mpsq_status_name(st), mpsq_last_error(sim));
      fclose(out);
      mpsq_destroy(sim);
      return 1;
    }
    mpsq_receiver_view r;
    mpsq_receivers(sim, &r); /* valid until the next step: copy what is new */
    for (; r.n_receivers > 0 && seen < r.n_samples; ++seen) {
      const size_t i = seen * r.n_receivers * 2; /* receiver 0: the surface */
      fprintf(out, "%.16e %.16e %.16e %.16e %.16e %.16e %.16e\n", r.t[seen], r.acc[i], r.acc[i + 1], r.vel[i],
              r.vel[i + 1], r.disp[i], r.disp[i + 1]);
      peak = fmax(peak, fabs(r.acc[i]));
    }
  }
  fclose(out);
  printf("c_host: %zu particles, %zu steps of %.4g s on the host's 2 threads (%ld tasks), %zu samples, surface "
         "peak ax %.4g m/s2\n",
         mpsq_particle_count(sim), mpsq_steps(sim), mpsq_dt(sim), tasks, seen, peak);
  mpsq_destroy(sim);
  return 0;
}
