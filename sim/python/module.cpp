// sim/python/module.cpp: the Python module mpsquake._core (pybind11), the
// simulation object (mpsquake/sim/simulation.hpp) and the scene reader
// (mpsquake/sim/scene.hpp) as they are, with no layer of their own between.
// The package python/mpsquake/__init__.py re-exports it (docs/python.md).
//
// Stepping releases the GIL, in chunks of about 50 ms of wall time; between
// chunks the GIL is taken back and PyErr_CheckSignals runs, so Ctrl-C raises
// KeyboardInterrupt after the current chunk, leaving the simulation between
// two steps (usable: step on, save, read its state). The first call of a
// scene with gravity runs the static stage, which cannot be cut in chunks:
// there (main thread only) a SIGINT handler of ours sets the simulation's
// stop flag, which stops the static stage and ends the run, and
// KeyboardInterrupt is raised after it.
//
// State arrays are NumPy views of the simulation's own memory: read-only,
// their `base` holding the Python Simulation (so it outlives them), their
// contents valid until the next step (docs/python.md, "Lifetime of views").
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "mpsquake/sim/scene.hpp"
#include "mpsquake/sim/simulation.hpp"

namespace py = pybind11;
using namespace mpsquake;

namespace {

// ---- scenes from Python values --------------------------------------------
// A dict is written as TOML text and read by parse_scene, so a dict scene is
// checked, and named in messages, exactly as a file: numbers as Python's
// repr writes them (the shortest text that reads back the same double), so
// a message says "got 0.52", as the program's.

std::string type_name(const py::handle& v) {
  return py::str(py::type::of(v).attr("__name__")).cast<std::string>();
}

std::string toml_key(const std::string& k) {
  const bool bare = !k.empty() && std::all_of(k.begin(), k.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-';
  });
  if (bare) return k;
  std::string q = "\"";
  for (const char c : k) {
    if (c == '"' || c == '\\') q += '\\';
    q += c;
  }
  return q + "\"";
}

std::string toml_string(const std::string& v) {
  std::string q = "\"";
  for (const char c : v) {
    const auto u = static_cast<unsigned char>(c);
    if (c == '"' || c == '\\') {
      q += '\\';
      q += c;
    } else if (u < 0x20 || u == 0x7f) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", u);
      q += buf;
    } else {
      q += c;
    }
  }
  return q + "\"";
}

bool is_sequence(const py::handle& v) {
  return py::isinstance<py::list>(v) || py::isinstance<py::tuple>(v) ||
         (py::hasattr(v, "tolist") && py::hasattr(v, "ndim") && v.attr("ndim").cast<int>() > 0);
}

/// One Python value as an inline TOML value (bool before int: bool is an int).
std::string toml_value(const py::handle& v, const std::string& where) {
  auto numbers = py::module_::import("numbers");
  if (py::isinstance<py::bool_>(v) || py::isinstance(v, py::module_::import("numpy").attr("bool_")))
    return v.cast<bool>() ? "true" : "false";
  if (py::isinstance(v, numbers.attr("Integral")))
    return py::str(v.attr("__index__")()).cast<std::string>();
  if (py::isinstance(v, numbers.attr("Real"))) {
    const double d = v.attr("__float__")().cast<double>();
    if (std::isnan(d)) return "nan";
    if (std::isinf(d)) return d > 0 ? "inf" : "-inf";
    std::string r = py::repr(py::float_(d)).cast<std::string>();
    if (r.find_first_of(".eE") == std::string::npos) r += ".0";
    return r;
  }
  if (py::isinstance<py::str>(v)) return toml_string(v.cast<std::string>());
  if (py::isinstance(v, py::module_::import("os").attr("PathLike")))
    return toml_string(py::str(py::module_::import("os").attr("fspath")(v)).cast<std::string>());
  if (py::isinstance<py::dict>(v)) {
    std::string r = "{";
    bool first = true;
    for (auto [k, x] : v.cast<py::dict>()) {
      if (!py::isinstance<py::str>(k)) throw py::type_error(where + ": keys must be str, got " + type_name(k));
      const std::string key = k.cast<std::string>();
      r += (first ? " " : ", ") + toml_key(key) + " = " + toml_value(x, where + "." + key);
      first = false;
    }
    return r + (first ? "}" : " }");
  }
  if (is_sequence(v)) {
    const py::object seq = py::isinstance<py::list>(v) || py::isinstance<py::tuple>(v)
                               ? py::reinterpret_borrow<py::object>(v)
                               : v.attr("tolist")();
    std::string r = "[";
    std::size_t i = 0;
    for (const py::handle x : seq) {
      r += (i ? ", " : "") + toml_value(x, where + "[" + std::to_string(i) + "]");
      ++i;
    }
    return r + "]";
  }
  throw py::type_error(where + ": expected a bool, number, str, list or dict, got " + type_name(v));
}

bool is_table_array(const py::handle& v) {
  if (!(py::isinstance<py::list>(v) || py::isinstance<py::tuple>(v)) || py::len(v) == 0) return false;
  for (const py::handle x : v)
    if (!py::isinstance<py::dict>(x)) return false;
  return true;
}

/// A dict as TOML: its plain keys, then its tables ([a.b]) and arrays of
/// tables ([[a.b]]).
void write_table(std::string& out, const py::dict& d, const std::string& name, const std::string& where) {
  std::vector<std::pair<std::string, py::handle>> sub;
  for (auto [k, v] : d) {
    if (!py::isinstance<py::str>(k))
      throw py::type_error((where.empty() ? std::string("scene") : where) + ": keys must be str, got " +
                           type_name(k));
    const std::string key = k.cast<std::string>();
    if (py::isinstance<py::dict>(v) || is_table_array(v)) {
      sub.emplace_back(key, v);
      continue;
    }
    out += toml_key(key) + " = " + toml_value(v, where.empty() ? key : where + "." + key) + "\n";
  }
  for (const auto& [key, v] : sub) {
    const std::string full = name.empty() ? toml_key(key) : name + "." + toml_key(key);
    const std::string w = where.empty() ? key : where + "." + key;
    if (py::isinstance<py::dict>(v)) {
      out += "\n[" + full + "]\n";
      write_table(out, v.cast<py::dict>(), full, w);
    } else {
      std::size_t i = 0;
      for (const py::handle x : v) {
        out += "\n[[" + full + "]]\n";
        write_table(out, x.cast<py::dict>(), full, w + "[" + std::to_string(i++) + "]");
      }
    }
  }
}

std::string dict_to_toml(const py::dict& d) {
  std::string out;
  write_table(out, d, "", "");
  return out;
}

/// Overrides: a dict {"lattice.D": 2} (values as Python values) or a list of
/// "key=value" strings (as the CLI's --set).
std::vector<std::string> to_overrides(const py::object& o) {
  std::vector<std::string> out;
  if (o.is_none()) return out;
  if (py::isinstance<py::dict>(o)) {
    for (auto [k, v] : o.cast<py::dict>()) {
      const std::string key = py::str(k).cast<std::string>();
      out.push_back(key + "=" + toml_value(v, key));
    }
    return out;
  }
  if (py::isinstance<py::str>(o)) return {o.cast<std::string>()};
  for (const py::handle v : o) out.push_back(py::str(v).cast<std::string>());
  return out;
}

scene scene_from_dict(const py::dict& d, const py::object& overrides, const std::string& source) {
  const std::vector<std::string> ov = to_overrides(overrides);
  try {
    return parse_scene(dict_to_toml(d), source, ov);
  } catch (const scene_error& e) {
    // "<dict>:23:11: key: ..." -> "<dict>: key: ...": the line and column
    // are those of the TOML text written from the dict, not the user's
    std::string m = e.what();
    const std::string head = source + ":";
    if (m.compare(0, head.size(), head) == 0) {
      std::size_t i = head.size();
      auto digits = [&] {
        const std::size_t j = i;
        while (i < m.size() && std::isdigit(static_cast<unsigned char>(m[i]))) ++i;
        return i > j;
      };
      if (digits() && i < m.size() && m[i] == ':' && (++i, digits()) && i < m.size() && m[i] == ':')
        m = head + m.substr(i + 1);
    }
    throw scene_error(m);
  }
}

scene scene_from_file(const std::filesystem::path& file, const py::object& overrides) {
  const std::vector<std::string> ov = to_overrides(overrides);
  return load_scene(file, ov);
}

/// A Scene, a path or a dict, as a scene.
scene as_scene(const py::object& o, const py::object& overrides) {
  if (py::isinstance<scene>(o)) {
    if (!overrides.is_none())
      throw py::value_error("overrides apply when a scene is read: pass them to load_scene, or give a file or dict");
    return o.cast<scene>();
  }
  if (py::isinstance<py::dict>(o)) return scene_from_dict(o.cast<py::dict>(), overrides, "<dict>");
  return scene_from_file(o.cast<std::filesystem::path>(), overrides);
}

// ---- the simulation --------------------------------------------------------

/// The Python Simulation: the simulation, the stop flag it watches (the
/// static stage's Ctrl-C), and a flag refusing a second thread while one
/// steps it.
struct py_simulation {
  std::unique_ptr<std::atomic<bool>> stop = std::make_unique<std::atomic<bool>>(false);
  std::unique_ptr<simulation> sim;
  std::atomic<bool> busy{false};
  bool warmed = false;      ///< step(0) done: the static stage is behind
  std::size_t chunk = 1;    ///< steps per GIL-released chunk (adapted to ~50 ms)
};

/// Held while a thread uses the simulation (stepping, saving, making views).
class busy_guard {
 public:
  explicit busy_guard(py_simulation& w) : w_(w) {
    bool expected = false;
    if (!w_.busy.compare_exchange_strong(expected, true))
      throw std::runtime_error("Simulation is in use by another thread (stepping or saving): "
                               "a simulation is stepped by one thread at a time");
  }
  ~busy_guard() { w_.busy.store(false); }
  busy_guard(const busy_guard&) = delete;
  busy_guard& operator=(const busy_guard&) = delete;

 private:
  py_simulation& w_;
};

simulation_options make_options(py_simulation& w, unsigned threads, bool progress) {
  simulation_options opt;
  opt.threads = threads;
  opt.stop = w.stop.get();
  opt.progress = progress;
  return opt;
}

// The static stage's SIGINT handler (main thread only; one at a time: the
// GIL is released while it is installed, but only the main thread installs).
std::atomic<std::atomic<bool>*> g_static_stop{nullptr};
std::atomic<bool> g_static_tripped{false};
extern "C" void static_stage_sigint(int) {
  g_static_tripped.store(true);
  if (auto* f = g_static_stop.load()) f->store(true);
}

bool on_main_thread() {
  auto threading = py::module_::import("threading");
  return threading.attr("current_thread")().is(threading.attr("main_thread")());
}

/// Our SIGINT handler while it lives (restored on every way out, exceptions
/// included).
class static_stage_sigint_scope {
 public:
  explicit static_stage_sigint_scope(std::atomic<bool>* stop) {
    g_static_tripped.store(false);
    g_static_stop.store(stop);
    old_ = PyOS_setsig(SIGINT, static_stage_sigint);
  }
  ~static_stage_sigint_scope() {
    PyOS_setsig(SIGINT, old_);
    g_static_stop.store(nullptr);
  }
  static_stage_sigint_scope(const static_stage_sigint_scope&) = delete;
  static_stage_sigint_scope& operator=(const static_stage_sigint_scope&) = delete;

 private:
  PyOS_sighandler_t old_ = nullptr;
};

/// The first call: the static stage of a scene with gravity (step(0) does
/// only that), with Ctrl-C stopping it through the stop flag.
void warm_up(py_simulation& w) {
  if (w.warmed) return;
  auto signal = py::module_::import("signal");
  const bool ours = on_main_thread() &&
                    signal.attr("getsignal")(SIGINT).is(signal.attr("default_int_handler"));
  bool tripped = false;
  {
    std::optional<static_stage_sigint_scope> handler;
    if (ours) handler.emplace(w.stop.get());
    {
      py::gil_scoped_release nogil;
      w.sim->step(0);
    }
    tripped = ours && g_static_tripped.load();
  }
  w.warmed = true;
  if (tripped) {
    PyErr_SetString(PyExc_KeyboardInterrupt,
                    "interrupted in the static stage under gravity: the run is over (stopped)");
    throw py::error_already_set();
  }
  if (PyErr_CheckSignals() != 0) throw py::error_already_set();
}

/// Up to `count` steps of the loop, in chunks with the GIL released.
bool advance(py_simulation& w, std::size_t count) {
  warm_up(w);
  simulation& s = *w.sim;
  while (count > 0 && !s.over()) {
    const std::size_t k = std::min(count, w.chunk);
    const auto t0 = std::chrono::steady_clock::now();
    {
      py::gil_scoped_release nogil;
      s.step(k);
    }
    const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    count -= k;
    if (took < 0.02 && k == w.chunk && w.chunk < (std::size_t(1) << 30))
      w.chunk *= 2;
    else if (took > 0.1 && w.chunk > 1)
      w.chunk /= 2;
    if (PyErr_CheckSignals() != 0) throw py::error_already_set();
  }
  return !s.over();
}

/// simulation::run_until in chunks (the same steps: to the step grid's
/// ceil(t / dt), or to the end when t >= the duration).
bool advance_until(py_simulation& w, double t) {
  simulation& s = *w.sim;
  if (t >= s.duration()) {
    advance(w, std::numeric_limits<std::size_t>::max());
    return false;
  }
  warm_up(w);
  const double k = std::ceil(t / s.dt() - 1e-9);
  if (k > double(s.steps())) advance(w, std::size_t(k) - s.steps());
  return !s.over();
}

template <class T>
py::array view(const T* p, std::size_t n, py::handle owner) {
  if (!p) return py::array_t<T>(py::ssize_t(0));
  py::array a(py::dtype::of<T>(), {n}, {sizeof(T)}, p, owner);
  py::detail::array_proxy(a.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return a;
}

template <class T>
py::array copy_array(const std::vector<T>& v, std::vector<py::ssize_t> shape) {
  py::array_t<T> a(shape);
  std::copy(v.begin(), v.end(), a.mutable_data());
  return a;
}

py::dict particle_views(py::object self) {
  auto& w = self.cast<py_simulation&>();
  busy_guard g(w);
  const particle_state_view v = w.sim->particles();
  py::dict d;
  d["id"] = view(v.id, v.n, self);
  d["material"] = view(v.material, v.n, self);
  d["x0"] = view(v.x0, v.n, self);
  d["y0"] = view(v.y0, v.n, self);
  if (v.single) {
    d["ux"] = view(v.ux_f, v.n, self);
    d["uy"] = view(v.uy_f, v.n, self);
    d["theta"] = view(v.theta_f, v.n, self);
    d["vx"] = view(v.vx_f, v.n, self);
    d["vy"] = view(v.vy_f, v.n, self);
  } else {
    d["ux"] = view(v.ux, v.n, self);
    d["uy"] = view(v.uy, v.n, self);
    d["theta"] = view(v.theta, v.n, self);
    d["vx"] = view(v.vx, v.n, self);
    d["vy"] = view(v.vy, v.n, self);
  }
  return d;
}

/// The views, or owned copies of them (np.array).
py::dict particle_dict(py::object self, bool copy) {
  py::dict d = particle_views(self);
  if (!copy) return d;
  py::dict c;
  auto np_array = py::module_::import("numpy").attr("array");
  for (auto [k, a] : d) c[k] = np_array(a);
  return c;
}

py::dict receiver_dict(py_simulation& w) {
  busy_guard g(w);
  const receiver_history& r = w.sim->receivers();
  const auto nr = py::ssize_t(r.names.size());
  const auto ns = py::ssize_t(r.t.size());
  py::dict d;
  d["names"] = r.names;
  std::vector<double> at;
  for (const point2& p : r.at) {
    at.push_back(p.x);
    at.push_back(p.y);
  }
  d["at"] = copy_array(at, {py::ssize_t(r.at.size()), 2});
  std::vector<std::int64_t> pid(r.particle.begin(), r.particle.end());
  d["particle"] = copy_array(pid, {py::ssize_t(pid.size())});
  d["filter"] = r.filter;
  d["t"] = copy_array(r.t, {ns});
  // each record shaped by its own length (they are written together)
  auto rec = [&](const std::vector<double>& v) {
    const py::ssize_t s = nr ? py::ssize_t(v.size()) / (2 * nr) : 0;
    std::vector<double> c(v.begin(), v.begin() + s * 2 * nr);
    return copy_array(c, {s, nr, 2});
  };
  d["acc"] = rec(r.acc);
  d["vel"] = rec(r.vel);
  d["disp"] = rec(r.disp);
  return d;
}

py::list stage_dicts(py_simulation& w) {
  busy_guard g(w);
  const collapse_report& c = w.sim->stages();
  py::list out;
  for (std::size_t i = 0; i < c.stage.size(); ++i) {
    py::dict d;
    d["stage"] = c.stage[i];
    auto put = [&](const char* k, const auto& v) {
      if (i < v.size()) d[k] = v[i];
    };
    put("amplitude", c.amplitude);
    put("t_end", c.t_end);
    put("slope_top_ux", c.slope_top_ux);
    put("slope_top_uy", c.slope_top_uy);
    put("slipping", c.slipping);
    put("broken", c.broken);
    put("contacts", c.contacts);
    put("snapshot", c.snapshot);
    put("particle_steps_per_second", c.particle_steps_per_second);
    put("contact_share", c.contact_share);
    d["collapsed"] = c.collapse_stage != 0 && c.stage[i] >= c.collapse_stage;
    out.append(d);
  }
  return out;
}

py::dict result_dict(py_simulation& w) {
  busy_guard g(w);
  const run_result& r = w.sim->result();
  py::dict d;
  d["dt"] = r.dt;
  d["dt_limit"] = r.limit.dt_limit;
  d["particles"] = r.particles;
  d["boundary_particles"] = r.boundary_particles;
  d["damped"] = r.damped;
  d["kernels"] = r.kernels;
  d["setup_seconds"] = r.setup_seconds;
  d["failure"] = r.failure;
  d["static_time"] = r.static_time;
  d["static_broken"] = r.static_broken;
  d["broken"] = r.broken;
  d["contacts"] = r.contacts;
  d["contacts_formed"] = r.contacts_formed;
  d["collapse_stage"] = r.collapse.collapse_stage;
  d["collapse_threshold"] = r.collapse.threshold;
  d["collapse_receiver"] = r.collapse.receiver;
  d["unstable"] = r.unstable;
  return d;
}

std::string scene_repr(const scene& s) {
  return "<mpsquake.Scene '" + s.name + "' from " + (s.path.empty() ? std::string("text") : s.path.string()) +
         ", D = " + std::to_string(s.lattice.D) + " m, " + s.precision + ", " +
         std::to_string(s.duration) + " s>";
}

}  // namespace

void bind_campaigns(py::module_& m);  // sim/python/campaigns.cpp

PYBIND11_MODULE(_core, m) {
  m.doc() = "mpsquake: MPS simulations of elastic solids (earthquake response, slope collapse) "
            "from Python. See docs/python.md.";
#ifdef MPSQUAKE_VERSION
  m.attr("__version__") = MPSQUAKE_VERSION;
#endif

  static py::exception<scene_error> scene_exc(m, "SceneError", PyExc_ValueError);
  scene_exc.doc() =
      "A scene that cannot be read or run: the message names the file (or '<dict>'), the key "
      "and what was expected, as the program's. A subclass of ValueError.";
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const scene_error& e) {
      PyErr_SetString(scene_exc.ptr(), e.what());
    }
  });

  py::class_<scene>(m, "Scene",
                    "A validated scene (load_scene / scene_from_dict). Read-only: change a scene "
                    "by reading it again with overrides.")
      .def_property_readonly("name", [](const scene& s) { return s.name; }, "The scene's name.")
      .def_property_readonly("path", [](const scene& s) { return s.path.string(); },
                             "The file read ('' for a dict or text).")
      .def_property_readonly("text", [](const scene& s) { return s.text; }, "The TOML text read.")
      .def_property_readonly("overrides", [](const scene& s) { return s.overrides; },
                             "The overrides applied, as 'key=value' strings.")
      .def_property_readonly("precision", [](const scene& s) { return s.precision; },
                             "'double' or 'float': the dtype of the state arrays.")
      .def_property_readonly("D", [](const scene& s) { return s.lattice.D; }, "Particle spacing (m).")
      .def_property_readonly("duration", [](const scene& s) { return s.duration; }, "Simulated time (s).")
      .def_property_readonly("sample_dt", [](const scene& s) { return s.sample_dt; },
                             "Receiver sampling interval (s).")
      .def_property_readonly("receivers", [](const scene& s) {
        std::vector<std::string> n;
        for (const auto& r : s.receivers) n.push_back(r.name);
        return n;
      }, "Receiver names, in the file's order.")
      .def_property_readonly("stage_end_s", [](const scene& s) { return s.collapse.stage_end_s; },
                             "The report stages' end times (s) of a stepped-sine table motion ([] otherwise).")
      .def_property_readonly("stage_amplitude", [](const scene& s) { return s.collapse.stage_amplitude; },
                             "The report stages' amplitudes (m/s2).")
      .def("__repr__", &scene_repr);

  m.def("load_scene", &scene_from_file, py::arg("file"), py::arg("overrides") = py::none(),
        "load_scene(file, overrides=None) -> Scene\n\n"
        "Reads and validates a TOML scene file (docs/scene-files.md). `overrides` is a dict "
        "{'lattice.D': 2, 'materials.soil.cohesion_kPa': 50} or a list of 'key=value' strings, "
        "as the program's --set. Raises SceneError naming the file and key.");
  m.def("scene_from_dict", &scene_from_dict, py::arg("scene"), py::arg("overrides") = py::none(),
        py::arg("source") = "<dict>",
        "scene_from_dict(scene, overrides=None, source='<dict>') -> Scene\n\n"
        "A scene from a dict whose nested keys are the TOML file's (e.g. "
        "{'lattice': {'D': 2.0}, 'materials': [{...}], ...}); lists of dicts are arrays of "
        "tables. `source` names it in error messages. Relative file paths in it (accelerograms) "
        "are relative to the current directory.");
  m.def("scene_to_toml", &dict_to_toml, py::arg("scene"), "The TOML text a scene dict is read as (for a look or to save it as a file).");

  py::class_<py_simulation> cls(m, "Simulation",
      "Simulation(scene, threads=0, overrides=None, progress=False, kernels='best')\n\n"
      "One simulation of a scene (a Scene, a file path or a dict). `threads`: workers of its "
      "own executor (0: all cores). `kernels`: the kernels' instruction set, as the program's "
      "--isa (best, scalar, sse2, avx2, avx512: the same bits from each). The GIL is released while it steps, so simulations in "
      "several Python threads run at the same time (give each threads=1 .. cores/n). A "
      "simulation is stepped by one thread at a time.\n\n"
      "State arrays (particles(), ux, ...) are read-only NumPy views of the simulation's memory, "
      "valid until the next step: copy them (np.array(a)) to keep them. Receivers are copies.");
  cls.def(py::init([](const py::object& sc, unsigned threads, const py::object& overrides, bool progress,
                      const std::string& kernels) {
             auto w = std::make_unique<py_simulation>();
             simulation_options opt = make_options(*w, threads, progress);
             try {
               opt.kernels = parse_isa(kernels);
             } catch (const std::exception& e) {
               throw py::value_error(std::string("kernels: ") + e.what());
             }
             const scene s = as_scene(sc, overrides);
             try {
               py::gil_scoped_release nogil;
               w->sim = std::make_unique<simulation>(s, opt);
             } catch (const std::invalid_argument& e) {
               throw scene_error(e.what());
             }
             return w;
           }),
           py::arg("scene"), py::arg("threads") = 0u, py::arg("overrides") = py::none(),
           py::arg("progress") = false, py::arg("kernels") = "best")
      .def_static("restore", [](const std::filesystem::path& file, unsigned threads, bool progress) {
             auto w = std::make_unique<py_simulation>();
             {
               py::gil_scoped_release nogil;
               w->sim = std::make_unique<simulation>(simulation::restore(file, make_options(*w, threads, progress)));
             }
             return w;
           }, py::arg("file"), py::arg("threads") = 0u, py::arg("progress") = false,
           "Simulation.restore(file, threads=0, progress=False) -> Simulation\n\n"
           "A simulation from a state written by save(): stepped on, it gives bitwise what the "
           "saved one would have given. RuntimeError naming the file if it is not a saved state.")
      .def("step", [](py_simulation& w, std::size_t n) {
             busy_guard g(w);
             return advance(w, n);
           }, py::arg("n") = 1,
           "step(n=1) -> bool\n\nAdvances up to n steps (the static stage under gravity first, at "
           "the first call). False once the run is over (finished, stopped or unstable). The GIL "
           "is released; Ctrl-C raises KeyboardInterrupt between two steps.")
      .def("run_until", [](py_simulation& w, double t) {
             busy_guard g(w);
             return advance_until(w, t);
           }, py::arg("t"),
           "run_until(t) -> bool\n\nSteps until time >= t (on the step grid) or the run is over; "
           "False when over.")
      .def("run", [](py_simulation& w) {
             busy_guard g(w);
             return advance_until(w, w.sim->duration());
           }, "run() -> bool\n\nSteps to the scene's duration (returns False: the run is over).")
      .def("save", [](py_simulation& w, const std::filesystem::path& file) {
             busy_guard g(w);
             py::gil_scoped_release nogil;
             w.sim->save(file);
           }, py::arg("file"),
           "save(file)\n\nWrites the whole state (scene included) to `file`, atomically "
           "(docs/result-files.md, 'Saved states').")
      .def("attach_output", [](py_simulation& w, const std::filesystem::path& dir) {
             busy_guard g(w);
             w.sim->attach_output(dir);
           }, py::arg("dir"),
           "attach_output(dir)\n\nWrites the result files (receivers.csv, result.h5, ...) into "
           "`dir` from now on; before the first step only.")
      .def("finish", [](py_simulation& w) {
             busy_guard g(w);
             w.sim->finish();
           }, "finish()\n\nEnds the run: final statistics into the result files, closed.")
      .def("request_stop", [](py_simulation& w) { w.sim->request_stop(); },
           "request_stop()\n\nEnds the run after the current step (safe from another thread).")
      .def_property_readonly("time", [](py_simulation& w) { return w.sim->time(); },
                             "Time of the run (s); 0 at the end of the static stage.")
      .def_property_readonly("dt", [](py_simulation& w) { return w.sim->dt(); }, "Time step (s).")
      .def_property_readonly("steps", [](py_simulation& w) { return w.sim->steps(); },
                             "Steps of the run's loop taken (the static stage's not counted).")
      .def_property_readonly("total_steps", [](py_simulation& w) { return w.sim->total_steps(); },
                             "Steps of the whole run.")
      .def_property_readonly("duration", [](py_simulation& w) { return w.sim->duration(); },
                             "The scene's duration (s).")
      .def_property_readonly("over", [](py_simulation& w) { return w.sim->over(); },
                             "True once finished, stopped or unstable.")
      .def_property_readonly("completed", [](py_simulation& w) { return w.sim->completed(); },
                             "True if the run went to its end.")
      .def_property_readonly("unstable", [](py_simulation& w) { return w.sim->unstable(); },
                             "The instability message, '' if none.")
      .def_property_readonly("scene", [](py_simulation& w) { return w.sim->scene_spec(); },
                             "A copy of the simulation's scene.")
      .def_property_readonly("precision", [](py_simulation& w) { return w.sim->scene_spec().precision; },
                             "'double' or 'float': the dtype of ux, uy, theta, vx, vy.")
      .def("particles", &particle_dict, py::arg("copy") = false,
           "particles(copy=False) -> dict[str, numpy.ndarray]\n\n"
           "The particle state in storage order: ux, uy, theta, vx, vy (float64, or float32 for "
           "precision = 'float'), x0, y0 (float64), id, material (int32). Read-only views without "
           "copying, VALID UNTIL THE NEXT STEP only: the state is double-buffered (after a step "
           "the old views show another state) and a scene with failure re-sorts its particles "
           "(`id` gives each one's identity) into new arrays, freeing the old ones. Each array's "
           "base keeps the simulation alive. copy=True: owned, writeable copies, kept as long "
           "as wanted.")
      .def("receivers", &receiver_dict,
           "receivers() -> dict\n\n"
           "The receiver records so far, copied (the records grow, and reallocate, as the run "
           "goes): names, at [R, 2], particle [R], filter, t [S], acc/vel/disp [S, R, 2] (m/s2, "
           "m/s, m): the samples written so far (a low-pass filtered record: those the "
           "filter's window is past).")
      .def("stages", &stage_dicts,
           "stages() -> list[dict]\n\nThe stage report of the table motion so far (scenes with a "
           "collapse criterion): stage, amplitude, t_end, slope_top_ux, slope_top_uy, slipping, "
           "broken, contacts, snapshot, particle_steps_per_second, contact_share, collapsed.")
      .def("result", &result_dict,
           "result() -> dict\n\nThe run's figures so far: dt, particles, broken, contacts, "
           "static_time, collapse_stage (0: none), unstable, ...")
      .def("__repr__", [](py_simulation& w) {
        const scene& s = w.sim->scene_spec();
        return "<mpsquake.Simulation '" + s.name + "' t = " + std::to_string(w.sim->time()) + " / " +
               std::to_string(s.duration) + " s, " + std::to_string(w.sim->steps()) + " steps" +
               (w.sim->over() ? ", over>" : ">");
      });

  // the state arrays one by one (the same views as particles())
  static std::vector<std::string> docs;  // kept: pybind11 may keep the pointer
  docs.reserve(9);
  for (const char* name : {"ux", "uy", "theta", "vx", "vy", "x0", "y0", "id", "material"}) {
    const std::string key = name;
    docs.push_back("The particles' " + key + " (a read-only view; see particles()).");
    // a py::object, not the dict's item accessor: that would outlive the dict
    cls.def_property_readonly(name, [key](py::object self) -> py::object {
      const py::dict d = particle_views(self);
      return d[key.c_str()];
    },
                              docs.back().c_str());
  }
  bind_campaigns(m);
}
