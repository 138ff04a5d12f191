/* tests/capi/test_capi.c: the C API (include/mpsquake/mpsquake.h) from C,
 * including hostile input (NULL pointers, a missing file, a bad key, wrong
 * array lengths): each gives its status and a message naming what was
 * wrong, never a dead process. Also: every executor gives the same bits,
 * the host's base input equals the scene's own motion bitwise, external
 * forces move a body from arrays.
 *   test_capi SOURCE_DIR OUT_DIR   (CTest capi_unit, label unit) */
#include "capi_test_util.h"

static char scene_path[4096];
static const char* small[] = {"lattice.D=4", "run.duration_s=1.0"};

static mpsq_sim* open_scene(const mpsq_options* o) {
  mpsq_sim* s = NULL;
  char err[1024];
  mpsq_status st = mpsq_create_from_file(scene_path, small, 2, o, &s, err, sizeof err);
  if (st != MPSQ_OK) fprintf(stderr, "create: %s: %s\n", mpsq_status_name(st), err);
  CHECK(st == MPSQ_OK && s != NULL);
  return s;
}

static void test_version(void) {
  CHECK(mpsq_version() == MPSQ_VERSION);
  char v[32];
  snprintf(v, sizeof v, "%d.%d.%d", MPSQ_VERSION_MAJOR, MPSQ_VERSION_MINOR, MPSQ_VERSION_PATCH);
  CHECK(strcmp(mpsq_version_string(), v) == 0);
  CHECK(strcmp(mpsq_status_name(MPSQ_ERR_SCENE), "MPSQ_ERR_SCENE") == 0);
}

static void test_hostile_create(void) {
  mpsq_sim* s = (mpsq_sim*)&s; /* must be reset to NULL on failure */
  char err[1024];
  mpsq_status st;
  CHECK(mpsq_create_from_file(scene_path, NULL, 0, NULL, NULL, err, sizeof err) == MPSQ_ERR_NULL);
  CHECK(strstr(err, "out") != NULL);
  CHECK(mpsq_create_from_file(NULL, NULL, 0, NULL, &s, err, sizeof err) == MPSQ_ERR_NULL);
  CHECK(s == NULL && strstr(err, "path") != NULL);
  /* a missing file: IO, the message names the file */
  st = mpsq_create_from_file("/nonexistent/column.toml", NULL, 0, NULL, &s, err, sizeof err);
  CHECK(st == MPSQ_ERR_IO && s == NULL && strstr(err, "/nonexistent/column.toml") != NULL);
  /* a bad key: SCENE, the message names the key */
  const char* bad_key[] = {"lattice.nope=3"};
  st = mpsq_create_from_file(scene_path, bad_key, 1, NULL, &s, err, sizeof err);
  CHECK(st == MPSQ_ERR_SCENE && s == NULL && strstr(err, "nope") != NULL);
  if (st != MPSQ_ERR_SCENE) fprintf(stderr, "bad key: %s: %s\n", mpsq_status_name(st), err);
  /* a bad value */
  const char* bad_value[] = {"lattice.D=-1"};
  st = mpsq_create_from_file(scene_path, bad_value, 1, NULL, &s, err, sizeof err);
  CHECK(st == MPSQ_ERR_SCENE && strstr(err, "lattice.D") != NULL);
  /* not key=value */
  const char* not_kv[] = {"lattice.D"};
  CHECK(mpsq_create_from_file(scene_path, not_kv, 1, NULL, &s, err, sizeof err) == MPSQ_ERR_SCENE);
  /* a NULL override, overrides NULL with a count */
  const char* null_ov[] = {"lattice.D=4", NULL};
  CHECK(mpsq_create_from_file(scene_path, null_ov, 2, NULL, &s, err, sizeof err) == MPSQ_ERR_NULL);
  CHECK(strstr(err, "overrides[1]") != NULL);
  CHECK(mpsq_create_from_file(scene_path, NULL, 3, NULL, &s, err, sizeof err) == MPSQ_ERR_NULL);
  /* options: no struct_size, threads out of range, half the task callbacks */
  mpsq_options o;
  memset(&o, 0, sizeof o);
  CHECK(mpsq_create_from_file(scene_path, small, 2, &o, &s, err, sizeof err) == MPSQ_ERR_ARGUMENT);
  CHECK(strstr(err, "struct_size") != NULL);
  mpsq_options_init(&o);
  o.threads = -7;
  CHECK(mpsq_create_from_file(scene_path, small, 2, &o, &s, err, sizeof err) == MPSQ_ERR_ARGUMENT);
  mpsq_options_init(&o);
  o.enqueue_task = two_thread_enqueue;
  CHECK(mpsq_create_from_file(scene_path, small, 2, &o, &s, err, sizeof err) == MPSQ_ERR_ARGUMENT);
  /* host base input on a scene without a viscous base */
  mpsq_options_init(&o);
  o.host_base_input = 1;
  const char* fixed[] = {"lattice.D=4", "base.kind=\"fixed\""};
  st = mpsq_create_from_file(scene_path, fixed, 2, &o, &s, err, sizeof err);
  CHECK(st == MPSQ_ERR_ARGUMENT || st == MPSQ_ERR_SCENE);
  CHECK(s == NULL);
  /* a tiny error buffer is still NUL-terminated; no buffer at all is fine */
  char tiny[4] = {'x', 'x', 'x', 'x'};
  CHECK(mpsq_create_from_file(NULL, NULL, 0, NULL, &s, tiny, sizeof tiny) == MPSQ_ERR_NULL && tiny[3] == '\0');
  CHECK(mpsq_create_from_file(NULL, NULL, 0, NULL, &s, NULL, 0) == MPSQ_ERR_NULL);
}

static void test_null_handle(void) {
  CHECK(mpsq_step(NULL, 1) == MPSQ_ERR_NULL);
  CHECK(mpsq_run_until(NULL, 1) == MPSQ_ERR_NULL);
  CHECK(isnan(mpsq_time(NULL)) && isnan(mpsq_dt(NULL)));
  CHECK(mpsq_over(NULL) == -1 && mpsq_particle_count(NULL) == 0);
  CHECK(mpsq_last_error(NULL) != NULL);
  mpsq_state_view v;
  CHECK(mpsq_state(NULL, &v) == MPSQ_ERR_NULL);
  CHECK(mpsq_set_base_input(NULL, 0, 0) == MPSQ_ERR_NULL);
  CHECK(mpsq_receiver_name(NULL, 0) == NULL);
  mpsq_destroy(NULL);
}

static void test_scene_handle(void) {
  mpsq_sim* s = open_scene(NULL);
  if (!s) return;
  const size_t n = mpsq_particle_count(s);
  CHECK(n > 100);
  CHECK(mpsq_step(s, 10) == MPSQ_OK);
  CHECK(mpsq_steps(s) == 10 && mpsq_time(s) == 10 * mpsq_dt(s));
  mpsq_state_view v;
  CHECK(mpsq_state(s, &v) == MPSQ_OK && v.n == n && v.ux && v.vy && v.id && !v.single_precision);
  CHECK(mpsq_state(s, NULL) == MPSQ_ERR_NULL && strstr(mpsq_last_error(s), "out") != NULL);
  /* wrong lengths */
  double* buf = (double*)malloc((n + 1) * sizeof(double));
  CHECK(mpsq_copy_field(s, MPSQ_FIELD_UX, buf, n + 1) == MPSQ_ERR_ARGUMENT);
  CHECK(strstr(mpsq_last_error(s), "particle count") != NULL);
  CHECK(mpsq_copy_field(s, (mpsq_field)42, buf, n) == MPSQ_ERR_ARGUMENT);
  CHECK(mpsq_copy_field(s, MPSQ_FIELD_UX, NULL, n) == MPSQ_ERR_NULL);
  CHECK(mpsq_copy_field(s, MPSQ_FIELD_UX, buf, n) == MPSQ_OK && mpsq_last_error(s)[0] == '\0');
  /* the copy in identity order equals the view in storage order */
  int same = 1;
  for (size_t i = 0; i < v.n; ++i) same &= buf[v.id[i]] == v.ux[i];
  CHECK(same);
  CHECK(mpsq_set_external_force(s, buf, buf, n - 1) == MPSQ_ERR_ARGUMENT);
  CHECK(mpsq_set_external_force(s, NULL, buf, n) == MPSQ_ERR_NULL);
  CHECK(mpsq_set_base_input(s, 1, 1) == MPSQ_ERR_STATE); /* not a host_base_input handle */
  CHECK(mpsq_run_until(s, NAN) == MPSQ_ERR_ARGUMENT);
  /* receivers */
  mpsq_receiver_view r;
  CHECK(mpsq_receivers(s, &r) == MPSQ_OK && r.n_receivers == 1 && r.n_samples >= 1);
  CHECK(mpsq_receiver_name(s, 0) && strcmp(mpsq_receiver_name(s, 0), "surface") == 0);
  CHECK(mpsq_receiver_name(s, 1) == NULL);
  /* to the end, then past it */
  CHECK(mpsq_run_until(s, 1e9) == MPSQ_OK);
  CHECK(mpsq_over(s) == 1);
  CHECK(mpsq_step(s, 1) == MPSQ_ERR_STATE && strstr(mpsq_last_error(s), "over") != NULL);
  CHECK(mpsq_receivers(s, &r) == MPSQ_OK && r.n_samples > 50);
  free(buf);
  mpsq_destroy(s);
}

/* result files as mpsquake run writes them */
static char out_dir[4096];
static void test_output(void) {
  mpsq_sim* s = open_scene(NULL);
  if (!s) return;
  CHECK(mpsq_attach_output(s, NULL) == MPSQ_ERR_NULL);
  CHECK(mpsq_attach_output(s, "/proc/no/such/place") == MPSQ_ERR_IO);
  CHECK(strstr(mpsq_last_error(s), "/proc/no/such/place") != NULL);
  CHECK(mpsq_attach_output(s, out_dir) == MPSQ_OK);
  mpsq_sim* t = open_scene(NULL); /* the same folder, taken by s */
  CHECK(mpsq_attach_output(t, out_dir) == MPSQ_ERR_IO);
  CHECK(mpsq_step(t, 1) == MPSQ_OK && mpsq_attach_output(t, out_dir) == MPSQ_ERR_STATE);
  mpsq_destroy(t);
  CHECK(mpsq_run_until(s, 1e9) == MPSQ_OK);
  mpsq_destroy(s);
  char f[4200];
  snprintf(f, sizeof f, "%s/receivers.csv", out_dir);
  FILE* csv = fopen(f, "r");
  CHECK(csv != NULL);
  int lines = 0;
  for (int ch; csv && (ch = fgetc(csv)) != EOF;) lines += ch == '\n';
  if (csv) fclose(csv);
  CHECK(lines > 100); /* header and a row per sample (5 ms over 1 s) */
}

/* the surface record of a handle stepped to its end */
static double* record_of(mpsq_sim* s, size_t* len) {
  if (!mpsq_over(s)) CHECK(mpsq_run_until(s, 1e9) == MPSQ_OK);
  mpsq_receiver_view r;
  mpsq_receivers(s, &r);
  *len = r.n_samples * r.n_receivers * 2;
  double* out = (double*)malloc(3 * *len * sizeof(double));
  memcpy(out, r.acc, *len * sizeof(double));
  memcpy(out + *len, r.vel, *len * sizeof(double));
  memcpy(out + 2 * *len, r.disp, *len * sizeof(double));
  *len *= 3;
  return out;
}

static void test_executors_bitwise(void) {
  mpsq_options o;
  size_t n0 = 0, n1 = 0, n2 = 0, n3 = 0;
  mpsq_options_init(&o);
  mpsq_sim* a = open_scene(&o);
  o.threads = 2;
  mpsq_sim* b = open_scene(&o);
  mpsq_options_init(&o);
  o.enqueue_task = two_thread_enqueue;
  o.finish_task = two_thread_finish;
  o.worker_count = 2;
  mpsq_sim* c = open_scene(&o);
  int calls = 0;
  o.enqueue_task = inline_enqueue;
  o.finish_task = inline_finish;
  o.user_context = &calls;
  o.worker_count = 1;
  mpsq_sim* d = open_scene(&o);
  if (!a || !b || !c || !d) return;
  double *ra = record_of(a, &n0), *rb = record_of(b, &n1), *rc = record_of(c, &n2), *rd = record_of(d, &n3);
  CHECK(n0 > 0 && n0 == n1 && n0 == n2 && n0 == n3);
  CHECK(memcmp(ra, rb, n0 * sizeof(double)) == 0);
  CHECK(memcmp(ra, rc, n0 * sizeof(double)) == 0);
  CHECK(memcmp(ra, rd, n0 * sizeof(double)) == 0);
  CHECK(calls > 100); /* the host's scheduler was used */
  double peak = 0;
  for (size_t i = 0; i < n0; ++i) peak = fmax(peak, fabs(ra[i]));
  CHECK(peak > 0.1); /* the Ricker arrived: the records are not all zero */
  free(ra); free(rb); free(rc); free(rd);
  mpsq_destroy(a); mpsq_destroy(b); mpsq_destroy(c); mpsq_destroy(d);
}

/* the host drives the base with its own Ricker: bitwise the scene's */
static void test_host_base_input(void) {
  mpsq_options o;
  mpsq_options_init(&o);
  mpsq_sim* ref = open_scene(&o);
  o.host_base_input = 1;
  mpsq_sim* h = open_scene(&o);
  if (!ref || !h) return;
  size_t n0 = 0, n1 = 0;
  double* r0 = record_of(ref, &n0);
  while (!mpsq_over(h)) {
    const double v = host_ricker_velocity(1.0, 4.0, 0.5, mpsq_time(h));
    CHECK(mpsq_set_base_input(h, v, v) == MPSQ_OK);
    CHECK(mpsq_step(h, 1) == MPSQ_OK);
  }
  CHECK(mpsq_set_base_input(h, NAN, 0) == MPSQ_ERR_ARGUMENT);
  CHECK(mpsq_run_until(h, 1e9) == MPSQ_ERR_STATE); /* over: no step to take */
  CHECK(mpsq_run_until(h, 0.5) == MPSQ_OK);        /* already past that time */
  double* r1 = record_of(h, &n1);
  CHECK(n0 == n1 && memcmp(r0, r1, n0 * sizeof(double)) == 0);
  free(r0);
  free(r1);
  mpsq_destroy(ref);
  mpsq_destroy(h);
}

/* a cantilever from the host's arrays: a tip force bends it; the force
 * array and the force callback give the same bits */
enum { NX = 40, NY = 5 };
typedef struct tip_ctx { int tip; double f; } tip_ctx;
static void tip_force(void* ctx, double t, const mpsq_state_view* v, double* fx, double* fy) {
  (void)t;
  (void)fx;
  const tip_ctx* c = (const tip_ctx*)ctx;
  for (size_t i = 0; i < v->n; ++i)
    if (v->id[i] == c->tip) fy[i] = c->f;
}

static mpsq_sim* bar(mpsq_body* b, double* x, double* y, int32_t* mat, uint8_t* fixed, mpsq_material* m) {
  for (int j = 0; j < NY; ++j)
    for (int i = 0; i < NX; ++i) {
      x[j * NX + i] = 0.05 + 0.1 * i;
      y[j * NX + i] = 0.05 + 0.1 * j;
      mat[j * NX + i] = 0;
      fixed[j * NX + i] = i == 0;
    }
  m->density = 2000;
  m->shear_modulus = 50e6;
  m->lame_lambda = 75e6;
  m->damping_ratio = 0;
  memset(b, 0, sizeof *b);
  b->n = NX * NY;
  b->x = x;
  b->y = y;
  b->material = mat;
  b->materials = m;
  b->n_materials = 1;
  b->D = 0.1;
  b->re_over_D = 2.1;
  b->fixed = fixed;
  b->dt_factor = 0.9;
  b->duration = 0;
  mpsq_sim* s = NULL;
  char err[512];
  mpsq_status st = mpsq_create_from_arrays(b, NULL, &s, err, sizeof err);
  if (st != MPSQ_OK) fprintf(stderr, "create_from_arrays: %s\n", err);
  CHECK(st == MPSQ_OK);
  return s;
}

static void test_arrays(void) {
  static double x[NX * NY], y[NX * NY], fx[NX * NY], fy[NX * NY], u1[NX * NY], u2[NX * NY];
  static int32_t mat[NX * NY];
  static uint8_t fixed[NX * NY];
  mpsq_material m;
  mpsq_body b;
  mpsq_sim* s = bar(&b, x, y, mat, fixed, &m);
  if (!s) return;
  const int tip = (NY / 2) * NX + NX - 1;
  mpsq_state_view v;
  mpsq_state(s, &v);
  memset(fx, 0, sizeof fx);
  memset(fy, 0, sizeof fy);
  for (size_t i = 0; i < v.n; ++i)
    if (v.id[i] == tip) fy[i] = 1000;
  CHECK(mpsq_set_external_force(s, fx, fy, NX * NY) == MPSQ_OK);
  CHECK(mpsq_step(s, 500) == MPSQ_OK);
  CHECK(mpsq_copy_field(s, MPSQ_FIELD_UY, u1, NX * NY) == MPSQ_OK);
  CHECK(u1[tip] > 1e-7); /* pushed up */
  CHECK(u1[0] == 0);     /* clamped */
  mpsq_destroy(s);
  /* the callback, the same force */
  s = bar(&b, x, y, mat, fixed, &m);
  tip_ctx c = {tip, 1000};
  CHECK(mpsq_set_force_callback(s, tip_force, &c) == MPSQ_OK);
  CHECK(mpsq_step(s, 500) == MPSQ_OK);
  CHECK(mpsq_copy_field(s, MPSQ_FIELD_UY, u2, NX * NY) == MPSQ_OK);
  CHECK(memcmp(u1, u2, sizeof u1) == 0);
  CHECK(mpsq_receivers(s, &(mpsq_receiver_view){0}) == MPSQ_OK);
  CHECK(mpsq_set_base_input(s, 0, 0) == MPSQ_ERR_STATE);
  mpsq_destroy(s);
  /* without the force nothing moves */
  s = bar(&b, x, y, mat, fixed, &m);
  CHECK(mpsq_step(s, 100) == MPSQ_OK && mpsq_copy_field(s, MPSQ_FIELD_UY, u2, NX * NY) == MPSQ_OK);
  CHECK(u2[tip] == 0);
  mpsq_destroy(s);

  /* the host's own bonds: all the builder's pairs given = bitwise the same
   * body; the bar cut at x = 2 m (no bond across) lets its free half fly */
  {
    static int32_t pairs[2 * NX * NY * 16];
    size_t np = 0, np_cut = 0;
    for (int a = 0; a < NX * NY; ++a)
      for (int c = a + 1; c < NX * NY; ++c)
        if (hypot(x[c] - x[a], y[c] - y[a]) < 2.1 * 0.1) {
          pairs[2 * np] = a;
          pairs[2 * np + 1] = c;
          ++np;
        }
    mpsq_body g = b;
    g.bonds = pairs;
    g.n_bonds = np;
    mpsq_sim* sb = NULL;
    char e2[512];
    CHECK(mpsq_create_from_arrays(&g, NULL, &sb, e2, sizeof e2) == MPSQ_OK);
    mpsq_state(sb, &v);
    for (size_t i = 0; i < v.n; ++i) fy[i] = v.id[i] == tip ? 1000 : 0;
    CHECK(mpsq_set_external_force(sb, fx, fy, NX * NY) == MPSQ_OK && mpsq_step(sb, 500) == MPSQ_OK);
    CHECK(mpsq_copy_field(sb, MPSQ_FIELD_UY, u2, NX * NY) == MPSQ_OK);
    CHECK(memcmp(u1, u2, sizeof u1) == 0);
    mpsq_destroy(sb);
    for (size_t k = 0; k < np; ++k)
      if ((x[pairs[2 * k]] < 2.0) == (x[pairs[2 * k + 1]] < 2.0)) {
        pairs[2 * np_cut] = pairs[2 * k];
        pairs[2 * np_cut + 1] = pairs[2 * k + 1];
        ++np_cut;
      }
    CHECK(np_cut < np);
    g.n_bonds = np_cut;
    CHECK(mpsq_create_from_arrays(&g, NULL, &sb, e2, sizeof e2) == MPSQ_OK);
    mpsq_state(sb, &v);
    for (size_t i = 0; i < v.n; ++i) fy[i] = v.id[i] == tip ? 1000 : 0;
    CHECK(mpsq_set_external_force(sb, fx, fy, NX * NY) == MPSQ_OK && mpsq_step(sb, 500) == MPSQ_OK);
    CHECK(mpsq_copy_field(sb, MPSQ_FIELD_UY, u2, NX * NY) == MPSQ_OK);
    /* no bond across the cut: the clamped half feels nothing (exactly 0),
     * the free half moves; uncut, the clamped half bends too */
    int still = 1;
    for (int i = 0; i < NX * NY; ++i)
      if (x[i] < 2.0) still &= u2[i] == 0;
    CHECK(still);
    CHECK(u2[tip] > 1e-4 && u1[NX / 2 - 2] != 0);
    mpsq_destroy(sb);
    /* a bond beyond re, a bond to itself, out of range, NULL with a count */
    pairs[0] = 0;
    pairs[1] = NX - 1;
    g.n_bonds = 1;
    CHECK(mpsq_create_from_arrays(&g, NULL, &sb, e2, sizeof e2) == MPSQ_ERR_ARGUMENT && strstr(e2, "bonds[0]") &&
          strstr(e2, "closer than re"));
    pairs[1] = 0;
    CHECK(mpsq_create_from_arrays(&g, NULL, &sb, e2, sizeof e2) == MPSQ_ERR_ARGUMENT && strstr(e2, "bonds[0]"));
    pairs[1] = NX * NY;
    CHECK(mpsq_create_from_arrays(&g, NULL, &sb, e2, sizeof e2) == MPSQ_ERR_ARGUMENT);
    g.bonds = NULL;
    CHECK(mpsq_create_from_arrays(&g, NULL, &sb, e2, sizeof e2) == MPSQ_ERR_NULL && sb == NULL);
  }

  /* hostile bodies */
  char err[512];
  mpsq_sim* t = (mpsq_sim*)&t;
  mpsq_body h = b;
  CHECK(mpsq_create_from_arrays(NULL, NULL, &t, err, sizeof err) == MPSQ_ERR_NULL && t == NULL);
  h.x = NULL;
  CHECK(mpsq_create_from_arrays(&h, NULL, &t, err, sizeof err) == MPSQ_ERR_NULL && strstr(err, "mpsq_body.x"));
  h = b;
  h.n = 0;
  CHECK(mpsq_create_from_arrays(&h, NULL, &t, err, sizeof err) == MPSQ_ERR_ARGUMENT && strstr(err, "mpsq_body.n"));
  h = b;
  mat[7] = 3; /* only one material */
  CHECK(mpsq_create_from_arrays(&h, NULL, &t, err, sizeof err) == MPSQ_ERR_ARGUMENT && strstr(err, "material[7]"));
  mat[7] = 0;
  h.D = -0.1;
  CHECK(mpsq_create_from_arrays(&h, NULL, &t, err, sizeof err) == MPSQ_ERR_ARGUMENT && strstr(err, "mpsq_body.D"));
  h = b;
  h.dt_factor = 1.5;
  CHECK(mpsq_create_from_arrays(&h, NULL, &t, err, sizeof err) == MPSQ_ERR_ARGUMENT && strstr(err, "dt_factor"));
  h = b;
  mpsq_material bad = m;
  bad.density = 0;
  h.materials = &bad;
  CHECK(mpsq_create_from_arrays(&h, NULL, &t, err, sizeof err) == MPSQ_ERR_ARGUMENT && strstr(err, "materials[0]"));
  h = b;
  x[3] = NAN;
  CHECK(mpsq_create_from_arrays(&h, NULL, &t, err, sizeof err) == MPSQ_ERR_ARGUMENT);
  x[3] = 0.35;
  /* a body with an end: mpsq_step stops there */
  h = b;
  h.duration = 1e-3;
  CHECK(mpsq_create_from_arrays(&h, NULL, &t, err, sizeof err) == MPSQ_OK);
  CHECK(mpsq_run_until(t, 1.0) == MPSQ_OK && mpsq_over(t) == 1);
  CHECK(fabs(mpsq_time(t) - 1e-3) <= mpsq_dt(t));
  CHECK(mpsq_step(t, 1) == MPSQ_ERR_STATE);
  mpsq_destroy(t);
}

int main(int argc, char** argv) {
  if (argc < 3) {
    fprintf(stderr, "usage: test_capi SOURCE_DIR OUT_DIR (OUT_DIR: a new folder for result files)\n");
    return 2;
  }
  snprintf(scene_path, sizeof scene_path, "%s/cases/column-1d.toml", argv[1]);
  snprintf(out_dir, sizeof out_dir, "%s", argv[2]);
  test_version();
  test_hostile_create();
  test_null_handle();
  test_scene_handle();
  test_executors_bitwise();
  test_host_base_input();
  test_arrays();
  test_output();
  if (g_failures) fprintf(stderr, "%d checks failed\n", g_failures);
  else printf("test_capi: all checks passed\n");
  return g_failures ? 1 : 0;
}
