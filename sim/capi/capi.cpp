// sim/capi/capi.cpp: the C API (include/mpsquake/mpsquake.h) over the
// simulation object (a scene file) and over the kernel library's model and
// elastic_solver (a body from the host's arrays).
//
// Every entry point catches every C++ exception and turns it into a status
// and a message (per handle, or the caller's buffer for a failed create).
// Nothing here is static and mutable: the only statics are constant strings.
#define MPSQ_BUILDING 1
#include "mpsquake/mpsquake.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <exception>
#include <filesystem>
#include <limits>
#include <memory>
#include <mutex>
#include <new>
#include <stdexcept>
#include <string>
#include <vector>

#include "mpsquake/executor.hpp"
#include "mpsquake/model.hpp"
#include "mpsquake/motion.hpp"
#include "mpsquake/sim/scene.hpp"
#include "mpsquake/sim/simulation.hpp"
#include "mpsquake/solver.hpp"
#include "mpsquake/timestep.hpp"

#ifndef MPSQUAKE_VERSION_STRING
#define MPSQUAKE_VERSION_STRING "0.1.0"
#endif

namespace {

using namespace mpsquake;

// ------------------------------------------------------------ errors

struct api_error : std::runtime_error {
  mpsq_status code;
  api_error(mpsq_status c, const std::string& m) : std::runtime_error(m), code(c) {}
};

// The status and message of the exception being handled (call in a catch).
mpsq_status classify(std::string& msg) {
  try {
    throw;
  } catch (const api_error& e) {
    msg = e.what();
    return e.code;
  } catch (const scene_error& e) {
    msg = e.what();
    return MPSQ_ERR_SCENE;
  } catch (const std::bad_alloc&) {
    msg = "out of memory";
    return MPSQ_ERR_MEMORY;
  } catch (const std::invalid_argument& e) {
    msg = e.what();
    return MPSQ_ERR_ARGUMENT;
  } catch (const std::out_of_range& e) {
    msg = e.what();
    return MPSQ_ERR_ARGUMENT;
  } catch (const std::logic_error& e) {
    msg = e.what();
    return MPSQ_ERR_STATE;
  } catch (const std::exception& e) {
    msg = e.what();
    return MPSQ_ERR_INTERNAL;
  } catch (...) {
    msg = "unknown exception";
    return MPSQ_ERR_INTERNAL;
  }
}

void write_err(char* err, std::size_t len, const std::string& msg) {
  if (err == nullptr || len == 0) return;
  const std::size_t k = std::min(len - 1, msg.size());
  std::memcpy(err, msg.data(), k);
  err[k] = '\0';
}

// ------------------------------------------------------------ executors

// The host's scheduler (Box2D v3 style task callbacks) as an executor: the
// items of a task are the grain-sized blocks, so every chunk boundary is a
// multiple of the grain whatever split the host makes.
class host_task_executor final : public executor {
 public:
  host_task_executor(mpsq_enqueue_task_fn* e, mpsq_finish_task_fn* f, unsigned workers, void* user)
      : enqueue_(e), finish_(f), workers_(std::max(1u, workers)), user_(user) {}
  unsigned concurrency() const noexcept override { return workers_; }
  void parallel_for(std::size_t n, std::size_t grain, range_fn body) override {
    if (n == 0) return;
    grain = std::max<std::size_t>(1, grain);
    const std::size_t blocks = (n + grain - 1) / grain;
    if (blocks > std::size_t(std::numeric_limits<int32_t>::max()))
      throw std::invalid_argument("C API task: more blocks than int32_t items");
    task t{body, n, grain, {}, {}, {}};
    void* h = enqueue_(&run, int32_t(blocks), 1, &t, user_);
    if (h != nullptr && finish_ != nullptr) finish_(h, user_);
    if (t.error) std::rethrow_exception(t.error);
  }

 private:
  struct task {
    range_fn body;
    std::size_t n, grain;
    std::atomic<bool> failed;
    std::mutex mu;
    std::exception_ptr error;
  };
  // called on the host's threads: no exception may cross the host's C frames
  static void run(int32_t start, int32_t end, uint32_t, void* ctx) {
    task& t = *static_cast<task*>(ctx);
    if (t.failed.load(std::memory_order_relaxed) || start >= end || start < 0) return;
    try {
      t.body(std::size_t(start) * t.grain, std::min(t.n, std::size_t(end) * t.grain));
    } catch (...) {
      std::lock_guard<std::mutex> lk(t.mu);
      if (!t.error) t.error = std::current_exception();
      t.failed.store(true, std::memory_order_relaxed);
    }
  }
  mpsq_enqueue_task_fn* enqueue_;
  mpsq_finish_task_fn* finish_;
  unsigned workers_;
  void* user_;
};

mpsq_options options_or_default(const mpsq_options* o) {
  mpsq_options d;
  mpsq_options_init(&d);
  if (o == nullptr) return d;
  if (o->struct_size < offsetof(mpsq_options, threads) + sizeof(int32_t) || o->struct_size > sizeof(mpsq_options))
    throw api_error(MPSQ_ERR_ARGUMENT, "mpsq_options.struct_size: expected sizeof(mpsq_options) = " +
                                           std::to_string(sizeof(mpsq_options)) + " (call mpsq_options_init), got " +
                                           std::to_string(o->struct_size));
  std::memcpy(&d, o, o->struct_size);  // an older, shorter struct keeps the new fields' defaults
  d.struct_size = sizeof(mpsq_options);
  if (d.threads < -1)
    throw api_error(MPSQ_ERR_ARGUMENT, "mpsq_options.threads: expected -1 (all cores), 0, 1 or more, got " +
                                           std::to_string(d.threads));
  if ((d.enqueue_task == nullptr) != (d.finish_task == nullptr))
    throw api_error(MPSQ_ERR_ARGUMENT, "mpsq_options: enqueue_task and finish_task are set together or not at all");
  return d;
}

std::unique_ptr<executor> make_executor(const mpsq_options& o) {
  if (o.enqueue_task != nullptr)
    return std::make_unique<host_task_executor>(o.enqueue_task, o.finish_task, o.worker_count, o.user_context);
  if (o.threads == 0 || o.threads == 1) return std::make_unique<serial_executor>();
  return std::make_unique<tbb_executor>(o.threads < 0 ? 0u : unsigned(o.threads));
}

// ------------------------------------------------------------ host base input

// The base's incident velocity as the host sets it before each step: the
// viscous boundary reads velocity(t) once per step at the step's start
// (elastic_solver::apply_boundaries), so returning the value set for this
// step is the host's motion at that time.
struct host_input_cell {
  double v[2] = {0, 0};
};
class host_motion final : public motion {
 public:
  host_motion(std::shared_ptr<const host_input_cell> c, int dir, double until)
      : c_(std::move(c)), dir_(dir), until_(until) {}
  double acceleration(double) const override { return 0; }  // not read by the viscous base
  double velocity(double) const override { return c_->v[dir_]; }
  double displacement(double) const override { return 0; }  // not read by the viscous base
  double duration() const override { return until_; }
  std::string describe() const override { return "set by the host through the C API (mpsq_set_base_input)"; }

 private:
  std::shared_ptr<const host_input_cell> c_;
  int dir_;
  double until_;
};

}  // namespace

// ------------------------------------------------------------ the handle

struct mpsq_sim {
  std::string err;
  std::unique_ptr<executor> ex;  // before the stepper: destroyed after it
  std::shared_ptr<host_input_cell> input;  // host_base_input handles only
  // external forces: the host's arrays, or a callback into our buffers
  const double* ext_fx = nullptr;
  const double* ext_fy = nullptr;
  mpsq_force_fn* force_fn = nullptr;
  void* force_ctx = nullptr;
  std::vector<double> cb_fx, cb_fy;

  virtual ~mpsq_sim() = default;
  virtual std::size_t n() const = 0;
  virtual double time() const = 0;
  virtual double dt() const = 0;
  virtual double duration() const = 0;
  virtual std::size_t steps() const = 0;
  virtual bool over() const = 0;
  /// count steps without forces; returns the status
  virtual mpsq_status advance(std::size_t count) = 0;
  virtual void view(mpsq_state_view& v) const = 0;
  virtual void receivers(mpsq_receiver_view& r) const = 0;
  virtual const char* receiver_name(std::size_t r) const = 0;
  virtual void kick(std::span<const double> fx, std::span<const double> fy) = 0;
  virtual void attach_output(const char* dir) = 0;

  /// Steps to t on the step grid (step k at k dt); to the end for t at or
  /// past the duration.
  virtual mpsq_status run_until(double t) {
    if (duration() > 0 && t >= duration()) {
      while (!over()) {
        const mpsq_status st = step(has_forces() ? 1 : std::size_t(1) << 20);
        if (st != MPSQ_OK) return st;
      }
      return MPSQ_OK;
    }
    const double k = std::ceil(t / dt() - 1e-9);
    if (!std::isfinite(k)) throw api_error(MPSQ_ERR_ARGUMENT, "mpsq_run_until: t: expected a finite time (the run has no end)");
    return k > double(steps()) ? step(std::size_t(k) - steps()) : MPSQ_OK;
  }

  bool has_forces() const { return ext_fx != nullptr || force_fn != nullptr; }
  mpsq_status step(std::size_t count) {
    if (over())
      throw api_error(MPSQ_ERR_STATE, "mpsq_step: the run is over (t = " + std::to_string(time()) +
                                          " s of " + std::to_string(duration()) + " s)");
    if (!has_forces()) return advance(count);
    for (std::size_t k = 0; k < count; ++k) {
      const std::size_t m = n();
      if (force_fn != nullptr) {
        cb_fx.assign(m, 0.0);
        cb_fy.assign(m, 0.0);
        mpsq_state_view v{};
        view(v);
        force_fn(force_ctx, time(), &v, cb_fx.data(), cb_fy.data());
        kick(cb_fx, cb_fy);
      } else {
        kick({ext_fx, m}, {ext_fy, m});
      }
      const mpsq_status st = advance(1);
      if (st != MPSQ_OK || over()) return st;
    }
    return MPSQ_OK;
  }
};

namespace {

// --- a scene: the simulation object
struct scene_sim final : mpsq_sim {
  std::unique_ptr<simulation> sim;
  std::size_t n() const override { return sim->result().particles; }  // noexcept, = particles().n
  double time() const override { return sim->time(); }
  double dt() const override { return sim->dt(); }
  double duration() const override { return sim->duration(); }
  std::size_t steps() const override { return sim->steps(); }
  bool over() const override { return sim->over(); }
  mpsq_status advance(std::size_t count) override {
    sim->step(count);
    if (!sim->unstable().empty()) throw api_error(MPSQ_ERR_UNSTABLE, sim->unstable());
    return MPSQ_OK;
  }
  void view(mpsq_state_view& v) const override {
    const particle_state_view p = sim->particles();
    v.n = p.n;
    v.single_precision = p.single ? 1 : 0;
    v.id = p.id;
    v.material = p.material;
    v.x0 = p.x0;
    v.y0 = p.y0;
    v.ux = p.ux; v.uy = p.uy; v.theta = p.theta; v.vx = p.vx; v.vy = p.vy;
    v.ux_f = p.ux_f; v.uy_f = p.uy_f; v.theta_f = p.theta_f; v.vx_f = p.vx_f; v.vy_f = p.vy_f;
  }
  void receivers(mpsq_receiver_view& r) const override {
    const receiver_history& h = sim->receivers();
    r.n_receivers = h.names.size();
    r.n_samples = h.t.size();
    r.t = h.t.data();
    r.acc = h.acc.data();
    r.vel = h.vel.data();
    r.disp = h.disp.data();
  }
  const char* receiver_name(std::size_t r) const override {
    const receiver_history& h = sim->receivers();
    return r < h.names.size() ? h.names[r].c_str() : nullptr;
  }
  void kick(std::span<const double> fx, std::span<const double> fy) override { sim->add_force_impulse(fx, fy); }
  void attach_output(const char* dir) override {
    if (sim->steps() > 0 || sim->over())
      throw api_error(MPSQ_ERR_STATE, "mpsq_attach_output: expected before the first step, got a handle at step " +
                                          std::to_string(sim->steps()));
    try {
      sim->attach_output(std::filesystem::path(dir));
    } catch (const std::logic_error&) {
      throw;
    } catch (const std::runtime_error& e) {  // the folder: taken, not writable, ...
      throw api_error(MPSQ_ERR_IO, e.what());
    }
  }
};

// --- a body from arrays: the kernel library's model and elastic_solver
struct body_sim final : mpsq_sim {
  model<double> m;
  std::unique_ptr<elastic_solver<double>> sol;
  double dur = 0;
  std::size_t total = 0;  // 0: no end
  std::size_t n() const override { return m.n; }
  double time() const override { return sol->time(); }
  double dt() const override { return sol->dt(); }
  double duration() const override { return dur; }
  std::size_t steps() const override { return sol->steps(); }
  bool over() const override { return total > 0 && sol->steps() >= total; }
  mpsq_status advance(std::size_t count) override {
    if (total > 0) count = std::min(count, total - sol->steps());
    sol->step(count);
    return MPSQ_OK;
  }
  void view(mpsq_state_view& v) const override {
    const auto s = m.state();
    v.n = m.n;
    v.single_precision = 0;
    v.id = m.id.data();
    v.material = m.mat.data();
    v.x0 = m.x0.data();
    v.y0 = m.y0.data();
    v.ux = s.ux; v.uy = s.uy; v.theta = s.th; v.vx = m.vx.data(); v.vy = m.vy.data();
    v.ux_f = v.uy_f = v.theta_f = v.vx_f = v.vy_f = nullptr;
  }
  void receivers(mpsq_receiver_view& r) const override { r = mpsq_receiver_view{}; }
  const char* receiver_name(std::size_t) const override { return nullptr; }
  void attach_output(const char*) override {
    throw api_error(MPSQ_ERR_STATE, "mpsq_attach_output: a body from arrays has no result files (read its views)");
  }
  void kick(std::span<const double> fx, std::span<const double> fy) override {
    const double h = sol->dt();
    for (std::size_t i = 0; i < m.n; ++i) {
      if (m.inv_m[i] == 0) continue;
      m.vx[i] += h * fx[i] * m.inv_m[i];
      m.vy[i] += h * fy[i] * m.inv_m[i];
    }
  }
};

// Keeps only the host's bonds (mpsq_body.bonds) of the lattice builder's
// table (general layout): in each particle's slots the kept bonds move to
// the front in their order, the rest become the builder's empty slots (the
// particle itself, |r0| = re, an inv_r0 just below 1/re: weight exactly 0).
void keep_bonds(model<double>& m, const mpsq_body* b) {
  if (b->bonds == nullptr)
    throw api_error(MPSQ_ERR_NULL, "mpsq_body.bonds: expected " + std::to_string(b->n_bonds) + " pairs, got NULL");
  const std::size_t n = m.n;
  std::vector<std::vector<std::int32_t>> wanted(n);  // by identity: the partner identities
  for (std::size_t k = 0; k < b->n_bonds; ++k) {
    const std::int32_t i = b->bonds[2 * k], j = b->bonds[2 * k + 1];
    if (i < 0 || j < 0 || std::size_t(i) >= n || std::size_t(j) >= n || i == j)
      throw api_error(MPSQ_ERR_ARGUMENT, "mpsq_body.bonds[" + std::to_string(k) + "] = (" + std::to_string(i) + ", " +
                                             std::to_string(j) + "): expected two different particles in 0.." +
                                             std::to_string(n - 1));
    wanted[std::size_t(i)].push_back(j);
    wanted[std::size_t(j)].push_back(i);
  }
  for (auto& w : wanted) std::sort(w.begin(), w.end());
  auto is_wanted = [&](std::int32_t a, std::int32_t c) {
    const auto& w = wanted[std::size_t(a)];
    return std::binary_search(w.begin(), w.end(), c);
  };
  // every host bond must be one of the builder's pairs (closer than re)
  std::vector<std::size_t> found(n, 0);
  const double pad_inv = (1 / m.re) * (1 - 1e-3);
  for (std::size_t i = 0; i < n; ++i) {
    const std::int32_t a = m.id[i];
    int kept = 0;
    for (int k = 0; k < m.nbonds[i]; ++k) {
      const std::size_t off = m.slot(k, i);
      const std::size_t j = std::size_t(m.nbr[off]);
      if (!is_wanted(a, m.id[j])) continue;
      const std::size_t to = m.slot(kept++, i);
      m.nbr[to] = m.nbr[off];
      m.r0x[to] = m.r0x[off];
      m.r0y[to] = m.r0y[off];
      m.inv_r0[to] = m.inv_r0[off];
    }
    for (int k = kept; k < m.slots; ++k) {
      const std::size_t off = m.slot(k, i);
      m.nbr[off] = index_t<double>(i);
      m.r0x[off] = m.re;
      m.r0y[off] = 0;
      m.inv_r0[off] = pad_inv;
    }
    m.nbonds[i] = kept;
    found[std::size_t(a)] = std::size_t(kept);
  }
  for (std::size_t a = 0; a < n; ++a) {
    auto& w = wanted[a];
    const std::size_t distinct = std::size_t(std::unique(w.begin(), w.end()) - w.begin());
    if (found[a] != distinct) {
      const std::size_t ia = std::size_t(m.index_of_id[a]);
      auto kept_partner = [&](std::int32_t c) {
        for (int k = 0; k < m.nbonds[ia]; ++k)
          if (m.id[std::size_t(m.nbr[m.slot(k, ia)])] == c) return true;
        return false;
      };
      for (std::size_t k = 0; k < b->n_bonds; ++k) {  // name the first bond not in the table
        const std::int32_t i = b->bonds[2 * k], j = b->bonds[2 * k + 1];
        if (std::size_t(i) != a && std::size_t(j) != a) continue;
        if (kept_partner(std::size_t(i) == a ? j : i)) continue;
        const double d = std::hypot(b->x[j] - b->x[i], b->y[j] - b->y[i]);
        throw api_error(MPSQ_ERR_ARGUMENT, "mpsq_body.bonds[" + std::to_string(k) + "] = (" + std::to_string(i) + ", " +
                                               std::to_string(j) + "): expected a pair closer than re = " +
                                               std::to_string(m.re) + " m, got particles " + std::to_string(d) +
                                               " m apart (across the period if periodic_x)");
      }
    }
  }
  m.compute_runs();
}

template <class F>
mpsq_status guarded(mpsq_sim* s, F&& f) {
  if (s == nullptr) return MPSQ_ERR_NULL;
  try {
    const mpsq_status st = f();
    if (st == MPSQ_OK) s->err.clear();
    return st;
  } catch (...) {
    return classify(s->err);
  }
}

template <class F>
mpsq_status guarded(const mpsq_sim* s, F&& f) {
  return guarded(const_cast<mpsq_sim*>(s), std::forward<F>(f));
}

void need(const void* p, const char* what) {
  if (p == nullptr) throw api_error(MPSQ_ERR_NULL, std::string(what) + ": expected a pointer, got NULL");
}

std::string finite_check(double v, const char* what) {
  return std::isfinite(v) ? std::string() : std::string(what) + ": expected a finite number";
}

}  // namespace

// ------------------------------------------------------------ C entry points

extern "C" {

MPSQ_API int mpsq_version(void) { return MPSQ_VERSION; }
MPSQ_API const char* mpsq_version_string(void) { return MPSQUAKE_VERSION_STRING; }

MPSQ_API const char* mpsq_status_name(mpsq_status s) {
  switch (s) {
    case MPSQ_OK: return "MPSQ_OK";
    case MPSQ_ERR_NULL: return "MPSQ_ERR_NULL";
    case MPSQ_ERR_ARGUMENT: return "MPSQ_ERR_ARGUMENT";
    case MPSQ_ERR_SCENE: return "MPSQ_ERR_SCENE";
    case MPSQ_ERR_IO: return "MPSQ_ERR_IO";
    case MPSQ_ERR_STATE: return "MPSQ_ERR_STATE";
    case MPSQ_ERR_UNSTABLE: return "MPSQ_ERR_UNSTABLE";
    case MPSQ_ERR_MEMORY: return "MPSQ_ERR_MEMORY";
    case MPSQ_ERR_INTERNAL: return "MPSQ_ERR_INTERNAL";
    default: break;  // the MIN/MAX_ENUM_ sentinels and any other int
  }
  return "unknown mpsq_status";
}

MPSQ_API void mpsq_options_init(mpsq_options* o) {
  if (o == nullptr) return;
  *o = mpsq_options{};
  o->struct_size = sizeof(mpsq_options);
  o->threads = 0;
  o->worker_count = 1;
  o->host_base_input = 0;
  o->check_limits = 1;
}

MPSQ_API mpsq_status mpsq_create_from_file(const char* path, const char* const* overrides, size_t n_overrides,
                                           const mpsq_options* opt, mpsq_sim** out, char* err, size_t err_len) {
  std::string msg;
  try {
    need(out, "mpsq_create_from_file: out");
    *out = nullptr;
    need(path, "mpsq_create_from_file: path");
    if (n_overrides > 0) need(overrides, "mpsq_create_from_file: overrides");
    const mpsq_options o = options_or_default(opt);
    std::vector<std::string> ov;
    for (std::size_t k = 0; k < n_overrides; ++k) {
      if (overrides[k] == nullptr)
        throw api_error(MPSQ_ERR_NULL, "mpsq_create_from_file: overrides[" + std::to_string(k) + "]: expected key=value, got NULL");
      ov.emplace_back(overrides[k]);
    }
    const std::filesystem::path p(path);
    std::error_code ec;
    if (!std::filesystem::is_regular_file(p, ec))
      throw api_error(MPSQ_ERR_IO, std::string(path) + ": expected a readable scene file, got " +
                                       (std::filesystem::exists(p, ec) ? "something that is not a file" : "no such file"));
    scene sc = load_scene(p, ov);
    auto h = std::make_unique<scene_sim>();
    if (o.host_base_input != 0) {
      if (sc.base != base_kind::viscous)
        throw api_error(MPSQ_ERR_ARGUMENT, std::string(path) +
                                               ": base.kind: host_base_input needs a viscous base (the 2E input), got " +
                                               (sc.base == base_kind::fixed ? "\"fixed\"" : "\"free\""));
      h->input = std::make_shared<host_input_cell>();
      sc.input_x = std::make_shared<host_motion>(h->input, 0, sc.duration);
      sc.input_y = std::make_shared<host_motion>(h->input, 1, sc.duration);
    }
    h->ex = make_executor(o);
    simulation_options so;
    so.host = h->ex.get();
    so.check_limits = o.check_limits != 0;
    h->sim = std::make_unique<simulation>(sc, so);
    *out = h.release();
    write_err(err, err_len, "");
    return MPSQ_OK;
  } catch (...) {
    const mpsq_status st = classify(msg);
    write_err(err, err_len, msg);
    return st;
  }
}

MPSQ_API mpsq_status mpsq_create_from_arrays(const mpsq_body* b, const mpsq_options* opt, mpsq_sim** out, char* err,
                                             size_t err_len) {
  std::string msg;
  try {
    need(out, "mpsq_create_from_arrays: out");
    *out = nullptr;
    need(b, "mpsq_create_from_arrays: body");
    const mpsq_options o = options_or_default(opt);
    if (o.host_base_input != 0)
      throw api_error(MPSQ_ERR_ARGUMENT, "mpsq_create_from_arrays: host_base_input: a body from arrays has no viscous base "
                                         "(apply the host's motion as external forces)");
    if (b->n == 0) throw api_error(MPSQ_ERR_ARGUMENT, "mpsq_body.n: expected at least one particle, got 0");
    need(b->x, "mpsq_body.x");
    need(b->y, "mpsq_body.y");
    need(b->material, "mpsq_body.material");
    need(b->materials, "mpsq_body.materials");
    if (b->n_materials == 0) throw api_error(MPSQ_ERR_ARGUMENT, "mpsq_body.n_materials: expected at least 1, got 0");
    if (!(b->D > 0) || !std::isfinite(b->D))
      throw api_error(MPSQ_ERR_ARGUMENT, "mpsq_body.D: expected a spacing > 0 m, got " + std::to_string(b->D));
    if (!(b->re_over_D >= 1) || !(b->re_over_D <= 4))
      throw api_error(MPSQ_ERR_ARGUMENT, "mpsq_body.re_over_D: expected 1 <= re/D <= 4, got " + std::to_string(b->re_over_D));
    if (!(b->dt_factor > 0) || !(b->dt_factor <= 1))
      throw api_error(MPSQ_ERR_ARGUMENT, "mpsq_body.dt_factor: expected 0 < dt_factor <= 1, got " + std::to_string(b->dt_factor));
    if (!(b->duration >= 0) || !std::isfinite(b->duration))
      throw api_error(MPSQ_ERR_ARGUMENT, "mpsq_body.duration: expected >= 0 s (0: no end), got " + std::to_string(b->duration));
    if (!(b->period_x >= 0)) throw api_error(MPSQ_ERR_ARGUMENT, "mpsq_body.period_x: expected >= 0 m (0: not periodic)");
    std::vector<material> mats;
    for (std::size_t k = 0; k < b->n_materials; ++k) {
      const mpsq_material& q = b->materials[k];
      const std::string at = "mpsq_body.materials[" + std::to_string(k) + "]";
      if (!(q.density > 0) || !(q.shear_modulus > 0) || !(q.lame_lambda > -q.shear_modulus) || !(q.damping_ratio >= 0) ||
          !std::isfinite(q.density + q.shear_modulus + q.lame_lambda + q.damping_ratio))
        throw api_error(MPSQ_ERR_ARGUMENT, at + ": expected density > 0, shear_modulus > 0, lame_lambda > -shear_modulus, "
                                                "damping_ratio >= 0 (finite)");
      material mt;
      mt.name = "material " + std::to_string(k);
      mt.rho = q.density;
      mt.mu = q.shear_modulus;
      mt.lambda = q.lame_lambda;
      mt.damping = q.damping_ratio;
      mats.push_back(mt);
    }
    std::vector<point2> pts(b->n);
    std::vector<int> mi(b->n);
    for (std::size_t i = 0; i < b->n; ++i) {
      if (!std::isfinite(b->x[i]) || !std::isfinite(b->y[i]))
        throw api_error(MPSQ_ERR_ARGUMENT, "mpsq_body.x, y[" + std::to_string(i) + "]: expected finite positions");
      if (b->material[i] < 0 || std::size_t(b->material[i]) >= b->n_materials)
        throw api_error(MPSQ_ERR_ARGUMENT, "mpsq_body.material[" + std::to_string(i) + "]: expected 0.." +
                                               std::to_string(b->n_materials - 1) + ", got " + std::to_string(b->material[i]));
      pts[i] = {b->x[i], b->y[i]};
      mi[i] = b->material[i];
    }
    auto h = std::make_unique<body_sim>();
    h->m = build_from_points<double>(pts, mi, mats, b->D, b->re_over_D, b->period_x, 0, 0, false);
    if (b->bonds != nullptr || b->n_bonds > 0) keep_bonds(h->m, b);
    if (b->fixed != nullptr)
      for (std::size_t pid = 0; pid < b->n; ++pid)
        if (b->fixed[pid] != 0) h->m.fix(std::size_t(h->m.index_of_id[pid]));
    bool damped = false;
    for (const material& mt : mats) damped = damped || mt.damping > 0;
    if (damped) h->m.set_rayleigh(b->rayleigh_f1_hz, b->rayleigh_f2_hz);
    h->ex = make_executor(o);  // the stable-step estimate runs on the host's threads too
    const dt_estimate est = estimate_stable_dt(h->m, {}, h->ex.get());
    h->sol = std::make_unique<elastic_solver<double>>(h->m, b->dt_factor * est.dt_limit, est, *h->ex);
    h->dur = b->duration;
    h->total = b->duration > 0 ? std::size_t(std::llround(b->duration / h->sol->dt())) : 0;
    *out = h.release();
    write_err(err, err_len, "");
    return MPSQ_OK;
  } catch (...) {
    const mpsq_status st = classify(msg);
    write_err(err, err_len, msg);
    return st;
  }
}

MPSQ_API mpsq_status mpsq_attach_output(mpsq_sim* s, const char* dir) {
  return guarded(s, [&] {
    need(dir, "mpsq_attach_output: dir");
    s->attach_output(dir);
    return MPSQ_OK;
  });
}

MPSQ_API void mpsq_destroy(mpsq_sim* s) {
  try {
    delete s;  // simulation's destructor does not throw; be safe anyway
  } catch (...) {
  }
}

MPSQ_API const char* mpsq_last_error(const mpsq_sim* s) {
  return s == nullptr ? "mpsq_last_error: NULL handle" : s->err.c_str();
}

MPSQ_API mpsq_status mpsq_step(mpsq_sim* s, size_t count) {
  return guarded(s, [&] { return s->step(count); });
}

MPSQ_API mpsq_status mpsq_run_until(mpsq_sim* s, double t) {
  return guarded(s, [&] {
    if (std::isnan(t)) throw api_error(MPSQ_ERR_ARGUMENT, "mpsq_run_until: t: expected a time (s), got NaN");
    if (s->over() && s->time() < t)
      throw api_error(MPSQ_ERR_STATE, "mpsq_run_until: the run is over (t = " + std::to_string(s->time()) + " s)");
    if (s->over()) return MPSQ_OK;  // already at or past t
    return s->run_until(t);
  });
}

MPSQ_API double mpsq_time(const mpsq_sim* s) { return s ? s->time() : std::nan(""); }
MPSQ_API double mpsq_dt(const mpsq_sim* s) { return s ? s->dt() : std::nan(""); }
MPSQ_API double mpsq_duration(const mpsq_sim* s) { return s ? s->duration() : std::nan(""); }
MPSQ_API size_t mpsq_steps(const mpsq_sim* s) { return s ? s->steps() : 0; }
MPSQ_API int mpsq_over(const mpsq_sim* s) { return s ? (s->over() ? 1 : 0) : -1; }
MPSQ_API size_t mpsq_particle_count(const mpsq_sim* s) { return s ? s->n() : 0; }

MPSQ_API mpsq_status mpsq_state(const mpsq_sim* s, mpsq_state_view* out) {
  return guarded(s, [&] {
    need(out, "mpsq_state: out");
    *out = mpsq_state_view{};
    s->view(*out);
    return MPSQ_OK;
  });
}

MPSQ_API mpsq_status mpsq_copy_field(const mpsq_sim* s, mpsq_field f, double* dst, size_t len) {
  return guarded(s, [&] {
    need(dst, "mpsq_copy_field: dst");
    mpsq_state_view v{};
    s->view(v);
    if (len != v.n)
      throw api_error(MPSQ_ERR_ARGUMENT, "mpsq_copy_field: len: expected the particle count " + std::to_string(v.n) +
                                             ", got " + std::to_string(len));
    const double* d = nullptr;
    const float* fl = nullptr;
    switch (f) {
      case MPSQ_FIELD_UX: d = v.ux; fl = v.ux_f; break;
      case MPSQ_FIELD_UY: d = v.uy; fl = v.uy_f; break;
      case MPSQ_FIELD_THETA: d = v.theta; fl = v.theta_f; break;
      case MPSQ_FIELD_VX: d = v.vx; fl = v.vx_f; break;
      case MPSQ_FIELD_VY: d = v.vy; fl = v.vy_f; break;
      case MPSQ_FIELD_X0: d = v.x0; break;
      case MPSQ_FIELD_Y0: d = v.y0; break;
      default:
        throw api_error(MPSQ_ERR_ARGUMENT, "mpsq_copy_field: field: expected an mpsq_field (0..6), got " +
                                               std::to_string(int(f)));
    }
    for (std::size_t i = 0; i < v.n; ++i) {
      const std::size_t id = std::size_t(v.id[i]);
      if (id >= len) continue;  // identities are 0..n-1
      dst[id] = d ? d[i] : double(fl[i]);
    }
    return MPSQ_OK;
  });
}

MPSQ_API mpsq_status mpsq_receivers(const mpsq_sim* s, mpsq_receiver_view* out) {
  return guarded(s, [&] {
    need(out, "mpsq_receivers: out");
    s->receivers(*out);
    return MPSQ_OK;
  });
}

MPSQ_API const char* mpsq_receiver_name(const mpsq_sim* s, size_t r) {
  return s ? s->receiver_name(r) : nullptr;
}

MPSQ_API mpsq_status mpsq_set_base_input(mpsq_sim* s, double vx, double vy) {
  return guarded(s, [&] {
    if (!s->input)
      throw api_error(MPSQ_ERR_STATE, "mpsq_set_base_input: the handle was not created with mpsq_options.host_base_input = 1");
    std::string e = finite_check(vx, "mpsq_set_base_input: vx");
    if (e.empty()) e = finite_check(vy, "mpsq_set_base_input: vy");
    if (!e.empty()) throw api_error(MPSQ_ERR_ARGUMENT, e);
    s->input->v[0] = vx;
    s->input->v[1] = vy;
    return MPSQ_OK;
  });
}

MPSQ_API mpsq_status mpsq_set_external_force(mpsq_sim* s, const double* fx, const double* fy, size_t n) {
  return guarded(s, [&] {
    if (fx == nullptr && fy == nullptr && n == 0) {
      s->ext_fx = s->ext_fy = nullptr;
      return MPSQ_OK;
    }
    need(fx, "mpsq_set_external_force: fx");
    need(fy, "mpsq_set_external_force: fy");
    if (n != s->n())
      throw api_error(MPSQ_ERR_ARGUMENT, "mpsq_set_external_force: n: expected the particle count " +
                                             std::to_string(s->n()) + ", got " + std::to_string(n));
    s->ext_fx = fx;
    s->ext_fy = fy;
    s->force_fn = nullptr;
    s->force_ctx = nullptr;
    return MPSQ_OK;
  });
}

MPSQ_API mpsq_status mpsq_set_force_callback(mpsq_sim* s, mpsq_force_fn* fn, void* ctx) {
  return guarded(s, [&] {
    s->force_fn = fn;
    s->force_ctx = fn ? ctx : nullptr;
    if (fn) s->ext_fx = s->ext_fy = nullptr;
    return MPSQ_OK;
  });
}

}  // extern "C"
