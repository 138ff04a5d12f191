/* tests/capi/test_capi_threads.c: no global state. Two handles stepped at
 * the same time from two host threads (pthreads) give bitwise the records
 * each gives alone. Handle A: the column with the scene's own Ricker,
 * serial. Handle B: the column driven by the host (a Ricker of twice the
 * amplitude), its loops on the host's own two threads (task callbacks).
 * Also run under ThreadSanitizer (the tsan preset).
 *   test_capi_threads SOURCE_DIR   (CTest capi_threads, label unit) */
#include "capi_test_util.h"

static char scene_path[4096];
static const char* small[] = {"lattice.D=4", "run.duration_s=1.0"};

typedef struct run_job {
  int driven;     /* 0: A, 1: B */
  double* record; /* acc, vel, disp of the surface, concatenated */
  size_t len;
  int ok;
} run_job;

static void* run_one(void* p) {
  run_job* j = (run_job*)p;
  mpsq_options o;
  mpsq_options_init(&o);
  if (j->driven) {
    o.host_base_input = 1;
    o.enqueue_task = two_thread_enqueue;
    o.finish_task = two_thread_finish;
    o.worker_count = 2;
  }
  mpsq_sim* s = NULL;
  char err[1024];
  j->ok = 0;
  if (mpsq_create_from_file(scene_path, small, 2, &o, &s, err, sizeof err) != MPSQ_OK) {
    fprintf(stderr, "create: %s\n", err);
    return NULL;
  }
  while (!mpsq_over(s)) {
    if (j->driven && mpsq_set_base_input(s, host_ricker_velocity(2.0, 4.0, 0.5, mpsq_time(s)),
                                         host_ricker_velocity(2.0, 4.0, 0.5, mpsq_time(s))) != MPSQ_OK)
      break;
    if (mpsq_step(s, j->driven ? 1 : 64) != MPSQ_OK) break;
  }
  mpsq_receiver_view r;
  if (mpsq_over(s) == 1 && mpsq_receivers(s, &r) == MPSQ_OK) {
    const size_t m = r.n_samples * r.n_receivers * 2;
    j->len = 3 * m;
    j->record = (double*)malloc(j->len * sizeof(double));
    memcpy(j->record, r.acc, m * sizeof(double));
    memcpy(j->record + m, r.vel, m * sizeof(double));
    memcpy(j->record + 2 * m, r.disp, m * sizeof(double));
    j->ok = 1;
  } else {
    fprintf(stderr, "run: %s\n", mpsq_last_error(s));
  }
  mpsq_destroy(s);
  return NULL;
}

int main(int argc, char** argv) {
  if (argc < 2) {
    fprintf(stderr, "usage: test_capi_threads SOURCE_DIR\n");
    return 2;
  }
  snprintf(scene_path, sizeof scene_path, "%s/cases/column-1d.toml", argv[1]);
  run_job alone[2] = {{0, NULL, 0, 0}, {1, NULL, 0, 0}}, both[2] = {{0, NULL, 0, 0}, {1, NULL, 0, 0}};
  run_one(&alone[0]);
  run_one(&alone[1]);
  pthread_t th[2];
  for (int k = 0; k < 2; ++k) CHECK(pthread_create(&th[k], NULL, run_one, &both[k]) == 0);
  for (int k = 0; k < 2; ++k) pthread_join(th[k], NULL);
  for (int k = 0; k < 2; ++k) {
    CHECK(alone[k].ok && both[k].ok);
    if (!alone[k].ok || !both[k].ok) continue;
    CHECK(alone[k].len == both[k].len && alone[k].len > 0);
    CHECK(memcmp(alone[k].record, both[k].record, alone[k].len * sizeof(double)) == 0);
  }
  /* the two are different runs (B has twice the input): not a trivial match */
  if (alone[0].ok && alone[1].ok) {
    double pa = 0, pb = 0;
    for (size_t i = 0; i < alone[0].len / 3; ++i) {
      pa = fmax(pa, fabs(alone[0].record[i]));
      pb = fmax(pb, fabs(alone[1].record[i]));
    }
    /* twice the input, about twice the response: the bond kinematics are
     * geometrically nonlinear (rotations), so not exactly (2.00012 here) */
    CHECK(pa > 0.1 && fabs(pb / pa - 2) < 1e-3);
    printf("test_capi_threads: surface peak |a| %.6g (A) and %.6g (B), concurrent = alone, bitwise\n", pa, pb);
  }
  for (int k = 0; k < 2; ++k) {
    free(alone[k].record);
    free(both[k].record);
  }
  if (g_failures) fprintf(stderr, "%d checks failed\n", g_failures);
  return g_failures ? 1 : 0;
}
