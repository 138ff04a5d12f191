// sim/receiver_set.hpp: what the run loop records at its receivers
// (sim/simulation.cpp). Each receiver is a surface particle, or the mean of
// the particles within its radius (receiver_spec::radius); its record is the
// value at each sample (output.receiver_filter = "none") or every step
// through the low-pass filter before decimation ("lowpass",
// sim/receiver_filter.hpp). Absolute motion: in a container, the table's
// motion is added (its acceleration, velocity and displacement are exact).
#pragma once
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "mpsquake/model.hpp"
#include "mpsquake/motion.hpp"
#include "mpsquake/sim/scene.hpp"
#include "receiver_filter.hpp"
#include "state_archive.hpp"

namespace mpsquake::detail {

template <class Real>
struct receiver_set {
  std::vector<std::int32_t> rid;                  ///< each receiver's particle (identity)
  std::vector<std::vector<std::int32_t>> around;  ///< with a radius: the particles averaged
  std::unique_ptr<lowpass_decimator> filt;        ///< "lowpass" only
  std::shared_ptr<const motion> table;            ///< the shaking table's motion (null: none)
  std::vector<double> vb, acc, vel, disp, step_vals, filtered;
  std::size_t per_sample = 1;
  double dt = 0;
  const model<Real>* m_ = nullptr;

  std::size_t size() const { return rid.size(); }
  std::size_t pidx(std::size_t r) const { return std::size_t(m_->index_of_id[std::size_t(rid[r])]); }

  /// After rid is filled: the radius groups and the filter. Returns how the
  /// records are decimated (receiver_history::filter).
  std::string set_up(const scene& sc, const model<Real>& m, std::size_t per, double step) {
    m_ = &m;
    per_sample = per;
    dt = step;
    const std::size_t R = rid.size();
    for (auto* v : {&vb, &acc, &vel, &disp}) v->assign(2 * R, 0);
    around.assign(R, {});
    for (std::size_t r = 0; r < R; ++r) {
      const double rad = sc.receivers[r].radius;
      if (!(rad > 0)) continue;
      const std::size_t c = pidx(r);
      for (std::size_t i = 0; i < m.n; ++i)
        if (std::hypot(m.x0[i] - m.x0[c], m.y0[i] - m.y0[c]) <= rad * (1 + 1e-12))
          around[r].push_back(m.id[i]);
      std::sort(around[r].begin(), around[r].end());  // a fixed order of summation
    }
    if (sc.filter != receiver_filter::lowpass) return "none (the value at each sample)";
    // the records' interval as run (per_sample steps of dt: sample_dt, unless
    // a test scales the step after it was chosen)
    const double T = double(per_sample) * dt;
    const double cutoff = sc.filter_cutoff_hz > 0 ? std::min(sc.filter_cutoff_hz, 0.475 / T) : 0.4 / T;
    filt = std::make_unique<lowpass_decimator>(6 * R, per_sample, dt, cutoff);
    return filt->describe();
  }

  // The mean over a receiver's particles of f(storage index) (the one particle
  // without a radius).
  template <class F>
  double mean_over(std::size_t r, F&& f) const {
    if (around[r].empty()) return f(pidx(r));
    double sum = 0;
    for (std::int32_t id : around[r]) sum += f(std::size_t(m_->index_of_id[std::size_t(id)]));
    return sum / double(around[r].size());
  }
  /// Before the step from t_n: v^{n-1/2} and u^n.
  void before(double tn) {
    const model<Real>& m = *m_;
    const auto s = m.state();
    for (std::size_t r = 0; r < rid.size(); ++r) {
      vb[2 * r] = mean_over(r, [&](std::size_t i) { return double(m.vx[i]); });
      vb[2 * r + 1] = mean_over(r, [&](std::size_t i) { return double(m.vy[i]); });
      const double ux = mean_over(r, [&](std::size_t i) { return double(s.ux[i]); });
      disp[2 * r] = table ? ux + table->displacement(tn) : ux;
      disp[2 * r + 1] = mean_over(r, [&](std::size_t i) { return double(s.uy[i]); });
    }
  }
  /// After it: a = (v^{n+1/2} - v^{n-1/2}) / dt, v their mean, at t_n.
  void measure_after(double tn) {
    const model<Real>& m = *m_;
    const double at = table ? table->acceleration(tn) : 0.0;
    const double vt = table ? table->velocity(tn) : 0.0;
    for (std::size_t r = 0; r < rid.size(); ++r) {
      const double vx = mean_over(r, [&](std::size_t i) { return double(m.vx[i]); });
      const double vy = mean_over(r, [&](std::size_t i) { return double(m.vy[i]); });
      acc[2 * r] = table ? (vx - vb[2 * r]) / dt + at : (vx - vb[2 * r]) / dt;
      acc[2 * r + 1] = (vy - vb[2 * r + 1]) / dt;
      vel[2 * r] = table ? 0.5 * (vx + vb[2 * r]) + vt : 0.5 * (vx + vb[2 * r]);
      vel[2 * r + 1] = 0.5 * (vy + vb[2 * r + 1]);
    }
  }
  /// After the step from t_n: with the filter, this step into it and every
  /// sample whose window is complete to `sink`; else, at a sample, the value.
  template <class Sink>
  void after(double tn, bool sample, Sink&& sink) {
    if (!filt) {
      if (!sample) return;
      measure_after(tn);
      sink(tn, acc, vel, disp);
      return;
    }
    measure_after(tn);
    const std::size_t R2 = 2 * rid.size();
    step_vals.resize(3 * R2);
    std::copy(acc.begin(), acc.end(), step_vals.begin());
    std::copy(vel.begin(), vel.end(), step_vals.begin() + long(R2));
    std::copy(disp.begin(), disp.end(), step_vals.begin() + long(2 * R2));
    filt->push(step_vals.data());
    while (filt->ready()) emit(sink);
  }
  /// The end of a run (or a stop): the filter's last samples, from the part
  /// of their window that exists.
  template <class Sink>
  void flush(Sink&& sink) {
    while (filt && filt->pending()) emit(sink);
  }
  template <class Sink>
  void emit(Sink&& sink) {
    const std::size_t R2 = 2 * rid.size();
    filtered.resize(3 * R2);
    const double t = double(filt->next() * per_sample) * dt;
    filt->pop(filtered.data());
    const std::span<const double> f(filtered);
    sink(t, f.subspan(0, R2), f.subspan(R2, R2), f.subspan(2 * R2, R2));
  }
  /// Saved states: v^{n-1/2} of the last sample and the filter's window.
  void io(state_archive& a) {
    a.vec(vb);
    if (filt) filt->io(a);
  }
};

}  // namespace mpsquake::detail
