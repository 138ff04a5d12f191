// sim/campaign/sample_run.cpp: one sample of a campaign, from its overrides to
// its result (run_sample, mpsquake/sim/campaign.hpp).
//
// The sample's scene is read again from the base scene and its overrides
// (load_campaign checked it), run by a simulation object stepping in fixed
// chunks; between chunks it may stop early (every metric decided: the
// collapse criterion met) and checkpoint (simulation::save, at most every
// checkpoint_s of wall time, and when the campaign is stopped). A sample
// with a checkpoint resumes from it: simulation::restore continues bitwise
// as if never stopped, so the result does not depend on the stops. The
// chunks end at fixed step counts of the run (multiples of chunk_steps, also
// after a resume from a stop part way through one), so where an early stop
// happens does not depend on the wall clock or the stops either.
#include <hdf5.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <mutex>

#include "../hdf5_glue.hpp"
#include "mpsquake/executor.hpp"
#include "mpsquake/sim/campaign.hpp"
#include "mpsquake/sim/simulation.hpp"

namespace mpsquake {

namespace {

constexpr std::size_t chunk_steps = 256;  // steps between the early-stop and checkpoint checks

// HDF5 (Debian's build) is not thread-safe: every call of this file's
// writer holds this lock. The only process-wide state of campaigns.
std::mutex hdf5_lock;

double norm_or(const std::vector<double>& v, std::size_t i, int component) {
  return component == 2 ? std::hypot(v[i], v[i + 1]) : std::abs(v[i + std::size_t(component)]);
}

double metric_value(const campaign_metric& m, const simulation& s) {
  using K = campaign_metric::kind;
  const collapse_report& st = s.stages();
  switch (m.what) {
    case K::collapse_stage: return double(st.collapse_stage);
    case K::collapse_time:
      for (std::size_t k = 0; k < st.stage.size(); ++k)
        if (st.stage[k] == st.collapse_stage) return st.t_end[k];
      return NAN;
    case K::broken_bonds: return double(s.result().broken);
    case K::biaxial_peak: return s.result().biaxial.enabled ? s.result().biaxial.q_peak / 1e3 : NAN;
    default: break;
  }
  const receiver_history& rh = s.receivers();
  const std::size_t R = rh.names.size(), n = rh.t.size();
  std::size_t r = 0;
  while (r < R && rh.names[r] != m.receiver) ++r;
  if (r == R || n == 0) return NAN;
  const auto at = [&](std::size_t k) { return (k * R + r) * 2; };
  double best = 0;
  switch (m.what) {
    case K::peak_displacement:
      for (std::size_t k = 0; k < n; ++k) {
        const double dx = rh.disp[at(k)] - rh.disp[at(0)], dy = rh.disp[at(k) + 1] - rh.disp[at(0) + 1];
        best = std::max(best, m.component == 2 ? std::hypot(dx, dy) : std::abs(m.component == 0 ? dx : dy));
      }
      return best;
    case K::residual_displacement: {
      const double dx = rh.disp[at(n - 1)] - rh.disp[at(0)], dy = rh.disp[at(n - 1) + 1] - rh.disp[at(0) + 1];
      return m.component == 2 ? std::hypot(dx, dy) : std::abs(m.component == 0 ? dx : dy);
    }
    case K::peak_velocity:
      for (std::size_t k = 0; k < n; ++k) best = std::max(best, norm_or(rh.vel, at(k), m.component));
      return best;
    case K::peak_acceleration:
      for (std::size_t k = 0; k < n; ++k) best = std::max(best, norm_or(rh.acc, at(k), m.component));
      return best;
    case K::nrmse: {
      const std::vector<double>& v = m.quantity == "acceleration" ? rh.acc : m.quantity == "velocity" ? rh.vel : rh.disp;
      double num = 0, den = 0;
      std::size_t k = 0;
      for (std::size_t j = 0; j < m.ref_t.size(); ++j) {
        const double t = m.ref_t[j];
        if (t < rh.t.front() || t > rh.t.back()) continue;
        while (k + 1 < n && rh.t[k + 1] < t) ++k;
        const std::size_t k1 = std::min(k + 1, n - 1);
        const double w = k1 == k ? 0 : (t - rh.t[k]) / (rh.t[k1] - rh.t[k]);
        const double a = (1 - w) * v[at(k) + std::size_t(m.component)] + w * v[at(k1) + std::size_t(m.component)];
        num += (a - m.ref_v[j]) * (a - m.ref_v[j]);
        den += m.ref_v[j] * m.ref_v[j];
      }
      return den > 0 ? std::sqrt(num / den) : NAN;
    }
    default: return NAN;
  }
}

// the receivers of a sample into dir/series/<name>, through <name>.part
void write_series(const std::filesystem::path& dir, const std::string& name, const campaign_sample& smp,
                  const receiver_history& rh) {
  using namespace h5glue;
  std::lock_guard<std::mutex> lock(hdf5_lock);
  hdf5_quiet quiet;
  std::filesystem::create_directories(dir);
  const std::filesystem::path file = dir / name, part = dir / (name + ".part");
  {
    h5_id f = checked(H5Fcreate(part.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), H5Fclose, part,
                      "cannot create the series file");
    const auto put = [&](const char* ds, const std::vector<double>& v, const dims& d) {
      h5_id sp = make_space(d, {}, part);
      h5_id set = checked(H5Dcreate2(f.get(), ds, H5T_IEEE_F64LE, sp.get(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
                          H5Dclose, part, std::string("cannot create ") + ds);
      if (!v.empty())
        checked(H5Dwrite(set.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()), part,
                std::string("cannot write ") + ds);
    };
    const hsize_t n = rh.t.size(), R = rh.names.size();
    put("t", rh.t, {n});
    put("acc", rh.acc, {n, R, 2});
    put("vel", rh.vel, {n, R, 2});
    put("disp", rh.disp, {n, R, 2});
    std::string names, overrides;
    for (const auto& s : rh.names) names += s + "\n";
    for (const auto& o : smp.overrides) overrides += o + "\n";
    h5_id st = vlen_string_type(part);
    for (auto [key, val] : {std::pair<const char*, const std::string*>{"receivers", &names}, {"overrides", &overrides},
                            {"hash", &smp.hash}}) {
      h5_id sp = checked(H5Screate(H5S_SCALAR), H5Sclose, part, "cannot create a dataspace");
      h5_id a = checked(H5Acreate2(f.get(), key, st.get(), sp.get(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose, part,
                        std::string("cannot create the attribute ") + key);
      const char* p = val->c_str();
      checked(H5Awrite(a.get(), st.get(), &p), part, std::string("cannot write the attribute ") + key);
    }
    checked(f.reset(), part, "cannot close the series file");
  }
  std::filesystem::rename(part, file);
}

}  // namespace

const char* status_name(sample_status s) noexcept {
  switch (s) {
    case sample_status::pending: return "pending";
    case sample_status::running: return "running";
    case sample_status::done: return "done";
    case sample_status::unstable: return "unstable";
    case sample_status::failed: return "failed";
  }
  return "?";
}

sample_result run_sample(const campaign_spec& spec, const campaign_sample& smp, const std::filesystem::path& dir,
                         executor* ex, const std::atomic<bool>* stop, std::atomic<double>* running) {
  using clock = std::chrono::steady_clock;
  const auto t0 = clock::now();
  sample_result r;
  r.metrics.assign(spec.metrics.size(), NAN);
  serial_executor serial;
  simulation_options so;
  so.host = ex ? ex : &serial;
  so.stop = stop;
  const std::filesystem::path ckpt = dir / "checkpoints" / (smp.hash + ".state");
  try {
    std::optional<simulation> sim;
    std::error_code ec;
    if (std::filesystem::exists(ckpt, ec)) {
      try {
        sim.emplace(simulation::restore(ckpt, so));
        r.resumed = true;
      } catch (const std::exception& e) {  // a checkpoint of another version or a broken one: start again
        std::fprintf(stderr, "campaign: sample %zu: checkpoint not used (%s): starting it again\n", smp.index, e.what());
        std::filesystem::remove(ckpt, ec);
      }
    }
    if (!sim) sim.emplace(load_scene(spec.scene_file, smp.overrides), so);
    const bool stop_early = spec.early_stop && std::all_of(spec.metrics.begin(), spec.metrics.end(),
                                                           [](const campaign_metric& m) { return m.decided_at_collapse(); });
    auto last_ckpt = clock::now();
    // a biaxial test's loading state is not in a saved state: it runs without checkpoints
    bool can_save = !sim->scene_spec().biaxial.enabled;
    const auto save = [&] {
      if (!can_save) return;
      std::filesystem::create_directories(ckpt.parent_path());
      try {
        sim->save(ckpt);
      } catch (const std::logic_error& e) {  // refused by the scene, not an I/O fault: no checkpoints for it
        can_save = false;
        std::fprintf(stderr, "campaign: sample %zu: no checkpoints (%s)\n", smp.index, e.what());
      }
      last_ckpt = clock::now();
    };
    // chunks end at multiples of chunk_steps of the run, wherever it was resumed
    double counted = 0;  // particle-steps added to *running
    const auto count = [&] {
      if (!running) return;
      const double now = double(sim->steps()) * double(sim->result().particles);
      running->fetch_add(now - counted);
      counted = now;
    };
    struct uncount {  // whatever way the sample ends
      std::atomic<double>* r;
      const double& c;
      ~uncount() {
        if (r) r->fetch_add(-c);
      }
    } take_off{running, counted};
    while (sim->step(chunk_steps - sim->steps() % chunk_steps)) {
      count();
      if (stop_early && sim->stages().collapse_stage != 0) {
        r.early_stop = true;
        break;
      }
      if (stop && stop->load()) break;
      if (spec.checkpoint_s > 0 && std::chrono::duration<double>(clock::now() - last_ckpt).count() > spec.checkpoint_s)
        save();
    }
    if (!sim->unstable().empty()) {
      r.status = sample_status::unstable;
      r.message = sim->unstable();
    } else if (!sim->completed() && !r.early_stop) {
      // stopped from outside (the campaign is stopping): keep where it is, not a result
      if (!sim->over() || (stop && stop->load())) save();
      r.status = sample_status::pending;
      r.message = "stopped";
      r.wall_s = std::chrono::duration<double>(clock::now() - t0).count();
      return r;
    } else {
      r.status = sample_status::done;
    }
    sim->finish();
    r.steps = sim->steps();
    r.t_end = sim->time();
    const double static_steps = sim->dt() > 0 ? std::round(sim->result().static_time / sim->dt()) : 0;
    r.particle_steps = (double(sim->steps()) + static_steps) * double(sim->result().particles);
    if (r.status == sample_status::done) {
      for (std::size_t k = 0; k < spec.metrics.size(); ++k) r.metrics[k] = metric_value(spec.metrics[k], *sim);
      if (spec.time_series) {
        r.series = std::to_string(smp.index) + "-" + smp.hash.substr(0, 12) + ".h5";
        write_series(dir / "series", r.series, smp, sim->receivers());
      }
    }
    std::filesystem::remove(ckpt, ec);
  } catch (const std::exception& e) {
    r.status = sample_status::failed;
    r.message = e.what();
  }
  r.wall_s = std::chrono::duration<double>(clock::now() - t0).count();
  return r;
}

}  // namespace mpsquake
