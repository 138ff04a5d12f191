/* tests/package/consumer/consumer_c.c: a C program built against the
 * installed C API through pkg-config only (mpsquake.pc; relocate.sh):
 *   cc consumer_c.c $(pkg-config --cflags --libs mpsquake)
 * It checks the header and library versions agree, then steps a small
 * clamped bar given by arrays with a force at its tip. */
#include <mpsquake/mpsquake.h>
#include <stdio.h>

int main(void) {
  if (mpsq_version() != MPSQ_VERSION) {
    fprintf(stderr, "consumer_c: header %d, library %d\n", MPSQ_VERSION, mpsq_version());
    return 1;
  }
  enum { NX = 20, NY = 4, N = NX * NY };
  double x[N], y[N], fx[N] = {0}, fy[N] = {0}, uy[N];
  int32_t mat[N];
  uint8_t fixed[N];
  for (int i = 0; i < N; ++i) {
    x[i] = 0.05 + 0.1 * (i % NX);
    y[i] = 0.05 + 0.1 * (i / NX);
    mat[i] = 0;
    fixed[i] = i % NX == 0;
  }
  mpsq_material m = {2000, 50e6, 75e6, 0};
  mpsq_body b = {0};
  b.n = N; b.x = x; b.y = y; b.material = mat; b.materials = &m; b.n_materials = 1;
  b.D = 0.1; b.re_over_D = 2.1; b.fixed = fixed; b.dt_factor = 0.9;
  mpsq_sim* s = NULL;
  char err[512];
  if (mpsq_create_from_arrays(&b, NULL, &s, err, sizeof err) != MPSQ_OK) {
    fprintf(stderr, "consumer_c: %s\n", err);
    return 1;
  }
  mpsq_state_view v;
  mpsq_state(s, &v);
  for (size_t i = 0; i < v.n; ++i)
    if (v.id[i] == N - 1) fy[i] = 100;
  if (mpsq_set_external_force(s, fx, fy, N) != MPSQ_OK || mpsq_step(s, 200) != MPSQ_OK ||
      mpsq_copy_field(s, MPSQ_FIELD_UY, uy, N) != MPSQ_OK) {
    fprintf(stderr, "consumer_c: %s\n", mpsq_last_error(s));
    return 1;
  }
  printf("consumer_c: mpsquake %s: %d particles, 200 steps, tip uy = %.6g m\n",
         mpsq_version_string(), N, uy[N - 1]);
  mpsq_destroy(s);
  return uy[N - 1] > 0 ? 0 : 1;
}
