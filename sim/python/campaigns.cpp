// sim/python/campaigns.cpp: campaigns and calibration from Python
// (mpsquake.campaign, mpsquake.campaign_samples, mpsquake.calibrate;
// docs/python.md, "Campaigns and calibration").
//
// Both run in a thread of their own while the calling thread waits with the
// GIL released, taking it back every 0.1 s to look for Ctrl-C. A signal sets
// the stop flag (running samples checkpoint and stop, as under the program's
// Ctrl-C); the call returns once they have, and raises KeyboardInterrupt.
// The same call again resumes from the store.
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <atomic>
#include <chrono>
#include <exception>
#include <thread>

#include "mpsquake/sim/calibration.hpp"
#include "mpsquake/sim/campaign.hpp"

namespace py = pybind11;
using namespace mpsquake;

namespace {

template <class F>
auto interruptible(F work) -> decltype(work(std::declval<std::atomic<bool>&>())) {
  using R = decltype(work(std::declval<std::atomic<bool>&>()));
  std::atomic<bool> stop{false}, finished{false};
  std::exception_ptr fault;
  R result{};
  bool interrupted = false;
  {
    py::gil_scoped_release release;
    std::thread t([&] {
      try {
        result = work(stop);
      } catch (...) {
        fault = std::current_exception();
      }
      finished = true;
    });
    for (int k = 0; !finished.load(); ++k) {
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
      if (!interrupted && k % 10 == 9) {
        py::gil_scoped_acquire g;
        if (PyErr_CheckSignals() != 0) {
          PyErr_Clear();  // raised below, once the work has stopped
          interrupted = true;
          stop = true;
        }
      }
    }
    t.join();
  }
  if (fault) std::rethrow_exception(fault);
  if (interrupted) {
    PyErr_SetNone(PyExc_KeyboardInterrupt);
    throw py::error_already_set();
  }
  return result;
}

std::vector<std::string> sets_of(const py::object& o) {
  std::vector<std::string> out;
  if (o.is_none()) return out;
  if (py::isinstance<py::dict>(o)) {
    for (auto [k, v] : o.cast<py::dict>()) {
      std::string val;
      if (py::isinstance<py::bool_>(v)) val = v.cast<bool>() ? "true" : "false";
      else if (py::isinstance<py::str>(v)) val = "\"" + v.cast<std::string>() + "\"";
      else val = py::str(v).cast<std::string>();
      out.push_back(py::str(k).cast<std::string>() + "=" + val);
    }
    return out;
  }
  return o.cast<std::vector<std::string>>();
}

py::dict samples_of(const campaign_sample& s) {
  py::dict d;
  d["index"] = s.index;
  d["hash"] = s.hash;
  d["overrides"] = s.overrides;
  d["values"] = s.values;
  d["motion"] = s.motion;
  d["particles"] = s.particles;
  return d;
}

}  // namespace

void bind_campaigns(py::module_& m) {
  m.def(
      "campaign_samples",
      [](const std::filesystem::path& file, const py::object& sets) {
        const campaign_spec spec = load_campaign(file, sets_of(sets));
        py::list out;
        for (const auto& s : spec.expanded) out.append(samples_of(s));
        return out;
      },
      py::arg("file"), py::arg("sets") = py::none(),
      "campaign_samples(file, sets=None) -> list[dict]\n\n"
      "The samples of a campaign file (docs/campaigns.md), validated: index, hash (the store's key), the "
      "overrides of the base scene, the parameters' values, the motion file, the estimated particles. "
      "`sets` ({key: value} or 'key=value' strings) apply to the base scene. Raises SceneError.");
  m.def(
      "campaign",
      [](const std::filesystem::path& file, const std::filesystem::path& out, unsigned threads, const py::object& sets,
         const std::string& shard, bool progress, std::size_t limit, bool retry_failed) {
        const campaign_spec spec = load_campaign(file, sets_of(sets));
        campaign_options o;
        o.out = out;
        o.threads = threads;
        o.progress = progress;
        o.limit = limit;
        o.retry_failed = retry_failed;
        if (!shard.empty()) parse_shard(shard, o.shard, o.shards);
        const campaign_summary sum = interruptible([&](std::atomic<bool>& stop) {
          o.stop = &stop;
          return run_campaign(spec, o);
        });
        py::dict d;
        d["samples"] = sum.samples;
        d["done"] = sum.done;
        d["unstable"] = sum.unstable;
        d["failed"] = sum.failed;
        d["skipped"] = sum.skipped;
        d["run"] = sum.run;
        d["wall_s"] = sum.wall_s;
        d["particle_steps"] = sum.particle_steps;
        d["store"] = (out / "campaign.sqlite").string();
        return d;
      },
      py::arg("file"), py::arg("out"), py::arg("threads") = 0, py::arg("sets") = py::none(), py::arg("shard") = "",
      py::arg("progress") = false, py::arg("limit") = 0, py::arg("retry_failed") = false,
      "campaign(file, out, threads=0, sets=None, shard='', progress=False, limit=0, retry_failed=False) -> dict\n\n"
      "Runs the samples of a campaign file not done yet into out/campaign.sqlite, as `mpsquake campaign FILE "
      "--out OUT` (docs/campaigns.md): several at once in one oneTBB arena of `threads` workers (0: all cores), "
      "resuming what an earlier call or the program left. The GIL is released; Ctrl-C stops it (running samples "
      "checkpoint) and raises KeyboardInterrupt. Returns the counts. Read the results with the sqlite3 module.");
  m.def(
      "calibrate",
      [](const std::filesystem::path& file, const std::filesystem::path& out, unsigned threads, const py::object& sets,
         bool progress) {
        const calibration_spec spec = load_calibration(file, sets_of(sets));
        calibration_options o;
        o.out = out;
        o.threads = threads;
        o.progress = progress;
        const calibration_result r = interruptible([&](std::atomic<bool>& stop) {
          o.stop = &stop;
          return run_calibration(spec, o);
        });
        py::dict d, answer;
        for (std::size_t k = 0; k < spec.unknowns.size(); ++k)
          answer[py::str(spec.unknowns[k].name)] = k < r.answer.size() ? r.answer[k] : NAN;
        d["met"] = r.met;
        d["answer"] = answer;
        d["lower"] = py::make_tuple(r.lower_lo, r.lower_hi);
        d["upper"] = py::make_tuple(r.upper_lo, r.upper_hi);
        d["message"] = r.message;
        d["stopped"] = r.stopped;
        d["run_now"] = r.run_now;
        d["wall_s"] = r.wall_s;
        d["particle_steps"] = r.particle_steps;
        py::list ev;
        for (const auto& e : r.evaluations) {
          py::dict x;
          x["stage"] = e.stage;
          x["x"] = e.x;
          x["metric"] = e.metric;
          x["status"] = e.status;
          x["members"] = e.members;
          x["from_store"] = e.from_store;
          if (spec.target == calibration_spec::target_kind::macro_strength) {  // the point's fitted envelope
            x["macro_cohesion_kPa"] = e.macro_cohesion_kPa;
            x["macro_friction_deg"] = e.macro_friction_deg;
            x["macro_q_kPa"] = e.macro_q_kPa;
          }
          ev.append(x);
        }
        d["evaluations"] = ev;
        return d;
      },
      py::arg("file"), py::arg("out"), py::arg("threads") = 0, py::arg("sets") = py::none(),
      py::arg("progress") = false,
      "calibrate(file, out, threads=0, sets=None, progress=False) -> dict\n\n"
      "Searches the unknowns of a calibration file for its target, as `mpsquake calibrate FILE --out OUT` "
      "(docs/calibration.md), every evaluation a row of out/campaign.sqlite (a second call replays the search "
      "from the store). Returns met, answer {name: value}, the interval's ends (lower, upper: each a bracket), "
      "the evaluations and the message. GIL released; Ctrl-C raises KeyboardInterrupt.");
}
