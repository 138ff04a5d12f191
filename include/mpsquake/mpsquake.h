/* mpsquake/mpsquake.h: the C API of mpsquake (C11; a stable ABI).
 *
 * For hosts that embed the kernels from C, Fortran (iso_c_binding, see
 * examples/mpsquake_f.f90) or any language with a C FFI. docs/c-api.md
 * has the whole story; in short:
 *
 *   mpsq_options o; mpsq_options_init(&o);
 *   mpsq_sim* s = NULL; char err[512];
 *   const char* set[] = {"lattice.D=4"};
 *   if (mpsq_create_from_file("cases/column-1d.toml", set, 1, &o, &s, err, sizeof err) != MPSQ_OK)
 *     { fprintf(stderr, "%s\n", err); return 1; }
 *   while (mpsq_time(s) < 1.0 && mpsq_step(s, 1) == MPSQ_OK) { ... }
 *   mpsq_destroy(s);
 *
 * Handles are opaque. No C++ type crosses this header and no C++ exception
 * leaves it: every function returns a status (or a plain value documented
 * as such); the message of the last failure on a handle is
 * mpsq_last_error(handle); a failed create writes its message into the
 * caller's buffer. The library never calls exit() or abort() on bad input.
 * There is no global mutable state: several handles may be used at the same
 * time from different threads (one thread per handle at a time).
 *
 * ABI: the library is libmpsquake.so.MPSQ_ABI_VERSION. Within one ABI
 * version, functions are only added and the structs below only grow at
 * their end; mpsq_options carries its own size (struct_size) so a host
 * built against an older header keeps working.
 */
#ifndef MPSQUAKE_MPSQUAKE_H
#define MPSQUAKE_MPSQUAKE_H

#include <stddef.h>
#include <stdint.h>

#define MPSQ_VERSION_MAJOR 0
#define MPSQ_VERSION_MINOR 1
#define MPSQ_VERSION_PATCH 0
/** (major * 10000 + minor * 100 + patch) of this header */
#define MPSQ_VERSION (MPSQ_VERSION_MAJOR * 10000 + MPSQ_VERSION_MINOR * 100 + MPSQ_VERSION_PATCH)
/** The shared library's SOVERSION: libmpsquake.so.1 */
#define MPSQ_ABI_VERSION 1

#if defined(_WIN32)
#  if defined(MPSQ_BUILDING)
#    define MPSQ_API __declspec(dllexport)
#  else
#    define MPSQ_API __declspec(dllimport)
#  endif
#elif defined(__GNUC__)
#  define MPSQ_API __attribute__((visibility("default")))
#else
#  define MPSQ_API
#endif

#ifdef __cplusplus
extern "C" {
#endif

/** Status codes: every call that can fail returns one. */
typedef enum mpsq_status {
  MPSQ_OK = 0,
  MPSQ_ERR_NULL = 1,      /**< a required pointer argument was NULL */
  MPSQ_ERR_ARGUMENT = 2,  /**< a value out of range, a wrong array length, an unknown name */
  MPSQ_ERR_SCENE = 3,     /**< the scene (file or override) was refused: the message names file and key */
  MPSQ_ERR_IO = 4,        /**< a file could not be read or written */
  MPSQ_ERR_STATE = 5,     /**< not allowed now (e.g. the run is over, the handle has no scene) */
  MPSQ_ERR_UNSTABLE = 6,  /**< the run became unstable (the message says where) */
  MPSQ_ERR_MEMORY = 7,    /**< out of memory */
  MPSQ_ERR_INTERNAL = 8,  /**< any other failure inside the library */
  /* not codes: they make every int a valid value of the type in C++, so that
     the library can refuse a wrong value a C caller passes (no undefined
     behaviour in reading it; found by UBSan) */
  MPSQ_STATUS_MIN_ENUM_ = -0x7fffffff - 1,
  MPSQ_STATUS_MAX_ENUM_ = 0x7fffffff
} mpsq_status;

/** The version of the library actually loaded (MPSQ_VERSION's encoding). */
MPSQ_API int mpsq_version(void);
/** "0.1.0": the loaded library's version, a static string. */
MPSQ_API const char* mpsq_version_string(void);
/** A static string naming a status ("MPSQ_ERR_SCENE", ...). */
MPSQ_API const char* mpsq_status_name(mpsq_status s);

/* ------------------------------------------------------------ scheduling */

/** One task of the library: run items [start, end) (Box2D v3's b2TaskCallback). */
typedef void mpsq_task_fn(int32_t start, int32_t end, uint32_t worker_index, void* task_context);
/** The host's scheduler (Box2D v3's b2EnqueueTaskCallback / b2FinishTaskCallback):
 *  enqueue_task must have `task` run over [0, item_count) in ranges of at
 *  least min_range items (any split, on any of its threads, each item once)
 *  and return a handle that finish_task waits on; it may instead run the
 *  whole task before returning and return NULL (then finish_task is not
 *  called). The library calls enqueue_task/finish_task from the thread that
 *  steps the handle, one task at a time; results are bitwise the same for
 *  any split and any number of workers. */
typedef void* mpsq_enqueue_task_fn(mpsq_task_fn* task, int32_t item_count, int32_t min_range,
                                   void* task_context, void* user_context);
typedef void mpsq_finish_task_fn(void* user_task, void* user_context);

/** Options of a create call. Fill with mpsq_options_init, then change fields. */
typedef struct mpsq_options {
  uint32_t struct_size;  /**< sizeof(mpsq_options), set by mpsq_options_init */
  /** The library's own oneTBB executor: 0 or 1: serial (no thread is
   *  created), n > 1: a oneTBB arena of n workers, -1: all cores.
   *  Ignored when enqueue_task is set. */
  int32_t threads;
  /** The host's scheduler; NULL: the above. */
  mpsq_enqueue_task_fn* enqueue_task;
  mpsq_finish_task_fn* finish_task;
  uint32_t worker_count;   /**< the host scheduler's workers (worker_index < worker_count) */
  void* user_context;      /**< passed to enqueue_task and finish_task */
  /** 1: the base's incident motion (the viscous base's 2E input) is set by
   *  the host before each step with mpsq_set_base_input; the scene's own
   *  [input.x], [input.y] are then not used. 0: the scene's motions. */
  int32_t host_base_input;
  /** 1 (default): refuse a scene that does not fit the machine's memory or
   *  step budget before building it (like `mpsquake run`); 0: no check. */
  int32_t check_limits;
} mpsq_options;

/** Default options (serial, the scene's own motions, limits checked). */
MPSQ_API void mpsq_options_init(mpsq_options* o);

/* ------------------------------------------------------------ create */

typedef struct mpsq_sim mpsq_sim;

/** A simulation of a scene file (docs/scene-files.md) with overrides
 *  ("key=value", as `mpsquake run --set`; NULL when n_overrides is 0).
 *  opt NULL: defaults. On failure *out is NULL and the message (file, key,
 *  what was expected) is written into err (err_len bytes, always
 *  NUL-terminated; err may be NULL). */
MPSQ_API mpsq_status mpsq_create_from_file(const char* path, const char* const* overrides,
                                           size_t n_overrides, const mpsq_options* opt,
                                           mpsq_sim** out, char* err, size_t err_len);

/** One material of a body given by arrays (SI units). */
typedef struct mpsq_material {
  double density;        /**< kg/m3 */
  double shear_modulus;  /**< Pa */
  double lame_lambda;    /**< Pa (plane strain) */
  double damping_ratio;  /**< Rayleigh h (0.05 = 5 %); 0: undamped */
} mpsq_material;

/** A body from the host's arrays; the library copies them (the host may
 *  free them after the create call). Bonds: those of the lattice builder
 *  (every pair closer than re = re_over_D * D), or the host's own list, a
 *  subset of those pairs (e.g. with cracks or joints cut by the host). */
typedef struct mpsq_body {
  size_t n;                  /**< particles */
  const double* x;           /**< n reference positions (m) */
  const double* y;
  const int32_t* material;   /**< n indices into materials */
  const mpsq_material* materials;
  size_t n_materials;
  double D;                  /**< particle spacing (m); volume D^2 per unit thickness */
  double re_over_D;          /**< influence radius over D (2.1 is typical) */
  double period_x;           /**< > 0: periodic in x with this period (m) */
  const uint8_t* fixed;      /**< NULL or n flags: 1 clamps the particle */
  /** NULL: every pair closer than re is bonded. Else n_bonds pairs
   *  (bonds[2k], bonds[2k+1]) of particle indices, each pair closer than re
   *  (in either order, duplicates allowed); only these are bonded. */
  const int32_t* bonds;
  size_t n_bonds;
  double rayleigh_f1_hz;     /**< Rayleigh reference frequencies, used when a material is damped */
  double rayleigh_f2_hz;
  double dt_factor;          /**< time step = dt_factor times the stable limit, in (0, 1] */
  double duration;           /**< s; mpsq_step refuses to go past it (0: no end) */
} mpsq_body;

MPSQ_API mpsq_status mpsq_create_from_arrays(const mpsq_body* body, const mpsq_options* opt,
                                             mpsq_sim** out, char* err, size_t err_len);

/** A scene's result files (receivers.csv, result.h5, result.xmf:
 *  docs/result-files.md) into directory `dir` from now on, as
 *  `mpsquake run --out dir` writes them; before the first step only, and
 *  refused (MPSQ_ERR_IO, naming the folder) where another run writes or
 *  holds its files. Completed at mpsq_destroy. */
MPSQ_API mpsq_status mpsq_attach_output(mpsq_sim* s, const char* dir);

/** Frees the handle (NULL: nothing). Result files, if any, are closed. */
MPSQ_API void mpsq_destroy(mpsq_sim* s);

/** The message of the last failed call on this handle ("" if none). Valid
 *  until the next call on the handle. NULL handle: a static message. */
MPSQ_API const char* mpsq_last_error(const mpsq_sim* s);

/* ------------------------------------------------------------ stepping */

/** Advances `count` steps. MPSQ_ERR_STATE once the run is over (its
 *  duration reached; a scene's duration, or mpsq_body.duration). */
MPSQ_API mpsq_status mpsq_step(mpsq_sim* s, size_t count);
/** Steps until time >= t on the step grid (or the run's end). */
MPSQ_API mpsq_status mpsq_run_until(mpsq_sim* s, double t);
/** Time of the run (s): step k is at k dt. NaN for a NULL handle. */
MPSQ_API double mpsq_time(const mpsq_sim* s);
MPSQ_API double mpsq_dt(const mpsq_sim* s);        /**< s; NaN for NULL */
MPSQ_API double mpsq_duration(const mpsq_sim* s);  /**< s; 0: no end; NaN for NULL */
MPSQ_API size_t mpsq_steps(const mpsq_sim* s);     /**< steps of the run so far; 0 for NULL */
/** 1 when the run is over (finished or unstable), 0 if not, -1 for NULL. */
MPSQ_API int mpsq_over(const mpsq_sim* s);

/* ------------------------------------------------------------ views */

/** The particle state without copying, in storage order (`id` is each
 *  particle's identity: its index in the scene's or host's order). Valid
 *  until the next mpsq_step / mpsq_run_until / mpsq_destroy on the handle
 *  (the state is double-buffered: the pointers change every step). In a
 *  "float" scene the _f arrays are set and the double ones NULL. */
typedef struct mpsq_state_view {
  size_t n;
  int32_t single_precision;
  const int32_t* id;
  const int32_t* material;
  const double* x0;
  const double* y0;
  const double *ux, *uy, *theta, *vx, *vy;  /**< u^n, theta^n; v^{n-1/2} */
  const float *ux_f, *uy_f, *theta_f, *vx_f, *vy_f;
} mpsq_state_view;

MPSQ_API mpsq_status mpsq_state(const mpsq_sim* s, mpsq_state_view* out);

/** The fields mpsq_copy_field copies. */
typedef enum mpsq_field {
  MPSQ_FIELD_UX = 0, MPSQ_FIELD_UY, MPSQ_FIELD_THETA, MPSQ_FIELD_VX, MPSQ_FIELD_VY,
  MPSQ_FIELD_X0, MPSQ_FIELD_Y0,
  /* not fields: every int is a valid value of the type in C++, so that a
     wrong one is refused with MPSQ_ERR_ARGUMENT, not undefined (UBSan) */
  MPSQ_FIELD_MIN_ENUM_ = -0x7fffffff - 1,
  MPSQ_FIELD_MAX_ENUM_ = 0x7fffffff
} mpsq_field;
/** Copies one field into the host's array `dst` of exactly `len` = particle
 *  count doubles, in identity order (dst[id]): for hosts that own their
 *  arrays (and for float scenes, converted to double). */
MPSQ_API mpsq_status mpsq_copy_field(const mpsq_sim* s, mpsq_field f, double* dst, size_t len);
/** Particle count; 0 for NULL. */
MPSQ_API size_t mpsq_particle_count(const mpsq_sim* s);

/** The receivers of a scene ([[receivers]]) and their records so far,
 *  without copying: sample k of receiver r in direction c (0: x, 1: y) is
 *  acc[(k * n_receivers + r) * 2 + c] (m/s2), vel (m/s), disp (m), at t[k].
 *  Valid until the next step. A body from arrays has no receivers. */
typedef struct mpsq_receiver_view {
  size_t n_receivers;
  size_t n_samples;
  const double* t;
  const double* acc;
  const double* vel;
  const double* disp;
} mpsq_receiver_view;
MPSQ_API mpsq_status mpsq_receivers(const mpsq_sim* s, mpsq_receiver_view* out);
/** Receiver r's name (valid while the handle lives); NULL if out of range. */
MPSQ_API const char* mpsq_receiver_name(const mpsq_sim* s, size_t r);

/* ------------------------------------------------------------ coupling */

/** The base's incident velocity e'(t) (m/s) for the next step, in x and y
 *  (the viscous base applies the 2E input 2 e'(t) - v: method spec
 *  Eqs. 21-24). Only on a handle created with host_base_input = 1 and a
 *  viscous base; the value holds until set again. To match a scene's own
 *  motion, pass its velocity at mpsq_time(s). */
MPSQ_API mpsq_status mpsq_set_base_input(mpsq_sim* s, double vx, double vy);

/** External forces (N per unit thickness), LAMMPS fix external style: the
 *  library reads fx[i], fy[i] (storage order of mpsq_state, length n) at the
 *  start of every step and adds dt f / m to each particle's velocity before
 *  the step's own forces (a kick: the same as adding f to the step's force
 *  up to round-off; clamped particles do not move). The arrays are the
 *  host's: it may change their contents between steps; they must live
 *  until unset (NULL, NULL, 0). */
MPSQ_API mpsq_status mpsq_set_external_force(mpsq_sim* s, const double* fx, const double* fy, size_t n);

/** The same through a callback the library calls at the start of every
 *  step: it fills fx, fy (length n, zeroed before the call, storage order)
 *  from the state view and the time. NULL unsets it. A callback replaces an
 *  array set by mpsq_set_external_force and the other way round. */
typedef void mpsq_force_fn(void* ctx, double t, const mpsq_state_view* state, double* fx, double* fy);
MPSQ_API mpsq_status mpsq_set_force_callback(mpsq_sim* s, mpsq_force_fn* fn, void* ctx);

#ifdef __cplusplus
}
#endif
#endif /* MPSQUAKE_MPSQUAKE_H */
