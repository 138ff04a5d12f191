// sim/motion.cpp: input motions (method spec, "Input motions").
//
// Each motion gives the acceleration a(t) of the incident wave and its
// velocity e'(t) = integral of a from 0 to t, which drives the viscous base
// (Eqs. 21-24), and its displacement (the integral of the velocity from 0),
// which moves a rigid shaking table. Every motion is 0 for t < 0. Velocities
// and displacements are exact: closed forms for the Ricker wavelet and the
// stepped sinusoid, the exact integrals of the piecewise-linear acceleration
// for a recorded accelerogram.
//
// Ricker displacement: d/dt exp(-s^2) = -2 (pi fc)^2 (t - t0) exp(-s^2), so
// the integral of e' from 0 is d = A (exp(-s0^2) - exp(-s^2)) / (2 (pi fc)^2),
// s0 = -pi fc t0: a Gaussian dip of depth A / (2 (pi fc)^2) centred on t0.
// It does not return exactly to 0: the motion starts at t = 0, not at minus
// infinity, so d ends at A exp(-s0^2) / (2 (pi fc)^2) (5.2e-5 of the dip for
// t0 = 1 / fc, 7e-18 for the wave-slope input, fc t0 = 2). That is the
// motion as defined (a = 0 before 0); nothing is corrected.
//
// Stepped sinusoid (seed Fig. 4). The taper is applied to the DISPLACEMENT,
// as a shaking table is driven: in a stage of length T starting at t_k,
//   d(tau) = -(A / w^2) W(tau) sin(w tau),  tau = t - t_k,  w = 2 pi f,
//   v = d',  a = d'' = A [W sin(w tau) - (W'' sin(w tau) + 2 w W' cos(w tau)) / w^2],
// with W the Tukey (cosine) window: W = (1 - cos(pi tau / Tt)) / 2 over the
// first Tt = taper_cycles / f, 1 on the plateau, the mirror image over the last
// Tt. W = W' = 0 at both ends of the stage, so d and v = -(A / w^2)(W' sin +
// w W cos) are exactly 0 there: velocity and displacement return to 0 at the
// end of every stage for any cycle counts, with nothing left to cancel
// numerically. On the plateau a = A sin(w tau) exactly; inside the tapers the
// correction terms are O(1 / taper_cycles) of A: the peak of |a| in a taper is
// 1.049 A for taper_cycles = 1, 1.0002 A for 2, below A from 3. For integer or
// half-integer taper_cycles a is also continuous where the plateau begins and
// ends (W'' jumps there but sin(w Tt) = 0). A stage's `cycles` is its whole
// length, tapers included (10 cycles with 2-cycle tapers: 6 at full
// amplitude); a stage of amplitude 0 is a rest of `cycles` / f seconds (the
// centrifuge case's 2 s between stages is {0, 4} at 2 Hz).
//
// Accelerograms. Two-column text or PEER NGA AT2 (4 header lines, NPTS and DT
// on line 4 as "NPTS=  5000, DT= .0050 SEC" or the older "5000 0.0050 [NPTS,
// DT]"; values in g, several per line, sample i at t = i DT). Acceleration is
// linear between samples and 0 outside [t_first, t_last]; velocity is its
// exact integral: piecewise quadratic, the trapezoid sums at the samples,
// constant after t_last; displacement is the exact integral of that:
// piecewise cubic, d_{i+1} = d_i + v_i h + h^2 (2 a_i + a_{i+1}) / 6 at the
// samples, linear (v_last) after t_last.
// Baseline correction: a linear baseline b(tau) = c1 + 2 c2 tau (tau = t -
// t_first) is removed from the acceleration, i.e. c1 tau + c2 tau^2 from the
// velocity and c1 tau^2 / 2 + c2 tau^3 / 3 from the displacement. Its two
// coefficients are fixed by two exact end conditions instead of a least-squares
// fit: the corrected velocity and displacement are both 0 at t_last. A
// least-squares trend on the velocity leaves a residual end velocity and does
// not control the displacement; the end conditions recover a constant
// acceleration offset exactly (c1 = offset, c2 = 0) when the true motion itself
// ends at rest, and start the velocity at 0 (the baseline has no constant term).
#include "mpsquake/sim/motion.hpp"

#include "accelerogram_file.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numbers>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string_view>
#include <system_error>
#include <utility>

namespace mpsquake {
namespace {

constexpr double standard_gravity = 9.81;  // m/s2 per g, as kernels/model.cpp

using detail::format_number;

// ---------------------------------------------------------------------------
// Ricker wavelet

// a = A (1 - 2 s^2) exp(-s^2), s = pi fc (t - t0); e' = A (t - t0) exp(-s^2)
// (d/dt of (t - t0) exp(-s^2) is (1 - 2 s^2) exp(-s^2)). Both are 0 for t < 0.
class ricker_motion final : public motion {
 public:
  ricker_motion(double amplitude, double fc_hz, double t0) : a_(amplitude), fc_(fc_hz), t0_(t0) {}
  double acceleration(double t) const override {
    if (t < 0) return 0;
    const double s = std::numbers::pi * fc_ * (t - t0_);
    return a_ * (1 - 2 * s * s) * std::exp(-s * s);
  }
  double velocity(double t) const override {
    if (t < 0) return 0;
    const double s = std::numbers::pi * fc_ * (t - t0_);
    return a_ * (t - t0_) * std::exp(-s * s);
  }
  double displacement(double t) const override {
    if (t < 0) return 0;
    const double b = std::numbers::pi * fc_;
    const double s = b * (t - t0_), s0 = b * t0_;
    return a_ / (2 * b * b) * (std::exp(-s0 * s0) - std::exp(-s * s));
  }
  // exp(-s^2) < 1e-10 beyond |s| = 4.8: the wavelet is over by t0 + 4.8 / (pi fc).
  double duration() const override { return t0_ + 4.8 / (std::numbers::pi * fc_); }
  std::string describe() const override {
    return "ricker A=" + format_number(a_) + " m/s2 fc=" + format_number(fc_) +
           " Hz t0=" + format_number(t0_) + " s";
  }
  motion_record record() const override { return {"ricker", {a_, fc_, t0_}, {}}; }

 private:
  double a_, fc_, t0_;
};

// ---------------------------------------------------------------------------
// Stepped sinusoid

struct stage_span {
  double start = 0;      // s
  double length = 0;     // s
  double amplitude = 0;  // m/s2
};

// Tukey window W and its first two derivatives at tau in a stage of length T
// with tapers of length tt (2 tt <= T).
struct window_value {
  double w, dw, ddw;
};

window_value tukey(double tau, double T, double tt) {
  const double beta = std::numbers::pi / tt;
  if (tau < tt) {
    return {0.5 * (1 - std::cos(beta * tau)), 0.5 * beta * std::sin(beta * tau),
            0.5 * beta * beta * std::cos(beta * tau)};
  }
  if (tau > T - tt) {
    const double u = T - tau;
    return {0.5 * (1 - std::cos(beta * u)), -0.5 * beta * std::sin(beta * u),
            0.5 * beta * beta * std::cos(beta * u)};
  }
  return {1, 0, 0};
}

class stepped_sine_motion final : public motion {
 public:
  stepped_sine_motion(double f, std::vector<sine_stage> stages, double taper_cycles, double t_start)
      : f_(f), omega_(2 * std::numbers::pi * f), taper_cycles_(taper_cycles), t_start_(t_start),
        stages_(std::move(stages)) {
    double start = t_start;
    for (const auto& s : stages_) {
      spans_.push_back({start, s.cycles / f, s.amplitude});
      start += s.cycles / f;
    }
    end_ = start;
  }

  double acceleration(double t) const override {
    const stage_span* s = find(t);
    if (!s) return 0;
    const double tau = t - s->start;
    const window_value w = tukey(tau, s->length, taper_cycles_ / f_);
    const double sn = std::sin(omega_ * tau), cs = std::cos(omega_ * tau);
    return s->amplitude * (w.w * sn - (w.ddw * sn + 2 * omega_ * w.dw * cs) / (omega_ * omega_));
  }
  double velocity(double t) const override {
    const stage_span* s = find(t);
    if (!s) return 0;
    const double tau = t - s->start;
    const window_value w = tukey(tau, s->length, taper_cycles_ / f_);
    const double sn = std::sin(omega_ * tau), cs = std::cos(omega_ * tau);
    return -s->amplitude / (omega_ * omega_) * (w.dw * sn + omega_ * w.w * cs);
  }
  // d = -(A / w^2) W sin(w tau): exact, 0 at both ends of every stage and in
  // the rests.
  double displacement(double t) const override {
    const stage_span* s = find(t);
    if (!s) return 0;
    const double tau = t - s->start;
    const window_value w = tukey(tau, s->length, taper_cycles_ / f_);
    return -s->amplitude / (omega_ * omega_) * w.w * std::sin(omega_ * tau);
  }
  double duration() const override { return end_; }
  motion_record record() const override {
    motion_record r{"stepped-sine", {f_, taper_cycles_, t_start_}, {}};
    for (const sine_stage& s : stages_) {
      r.values.push_back(s.amplitude);
      r.values.push_back(s.cycles);
    }
    return r;
  }
  std::string describe() const override {
    std::string out = "stepped sine f=" + format_number(f_) + " Hz taper=" +
                      format_number(taper_cycles_) + " cycles t_start=" + format_number(t_start_) +
                      " s stages(m/s2 x cycles)=";
    for (std::size_t i = 0; i < stages_.size(); ++i) {
      if (i) out += ',';
      out += format_number(stages_[i].amplitude);
      out += 'x';
      out += format_number(stages_[i].cycles);
    }
    return out;
  }

 private:
  // The stage holding t (amplitude-0 stages are skipped: the motion is 0 there).
  const stage_span* find(double t) const {
    if (t < t_start_ || t >= end_) return nullptr;
    auto it = std::upper_bound(spans_.begin(), spans_.end(), t,
                               [](double x, const stage_span& s) { return x < s.start; });
    if (it == spans_.begin()) return nullptr;
    const stage_span* s = &*(it - 1);
    return s->amplitude != 0 ? s : nullptr;
  }

  double f_, omega_, taper_cycles_, t_start_;
  std::vector<sine_stage> stages_;
  std::vector<stage_span> spans_;
  double end_ = 0;
};

// ---------------------------------------------------------------------------
// Accelerograms: the motion

class accelerogram_motion final : public motion {
 public:
  accelerogram_motion(std::vector<double> t, std::vector<double> a, std::vector<double> v,
                      std::vector<double> d, std::string summary)
      : t_(std::move(t)), a_(std::move(a)), v_(std::move(v)), d_(std::move(d)),
        summary_(std::move(summary)) {}

  double acceleration(double t) const override {
    if (!(t >= t_.front()) || t > t_.back()) return 0;
    const std::size_t i = interval(t);
    const double h = t_[i + 1] - t_[i];
    return a_[i] + (a_[i + 1] - a_[i]) * (t - t_[i]) / h;
  }
  double velocity(double t) const override {
    if (!(t > t_.front())) return 0;
    if (t >= t_.back()) return v_.back();
    const std::size_t i = interval(t);
    const double h = t_[i + 1] - t_[i], tau = t - t_[i];
    return v_[i] + a_[i] * tau + (a_[i + 1] - a_[i]) * tau * tau / (2 * h);
  }
  double displacement(double t) const override {
    if (!(t > t_.front())) return 0;
    if (t >= t_.back()) return d_.back() + v_.back() * (t - t_.back());
    const std::size_t i = interval(t);
    const double h = t_[i + 1] - t_[i], tau = t - t_[i];
    return d_[i] + tau * (v_[i] + tau * (a_[i] / 2 + (a_[i + 1] - a_[i]) * tau / (6 * h)));
  }
  double duration() const override { return t_.back(); }
  std::string describe() const override { return summary_; }
  motion_record record() const override {
    motion_record r{"accelerogram", {double(t_.size())}, summary_};
    for (const auto* x : {&t_, &a_, &v_, &d_}) r.values.insert(r.values.end(), x->begin(), x->end());
    return r;
  }

 private:
  // i with t_i <= t < t_{i+1} (the last interval for t = t_last).
  std::size_t interval(double t) const {
    const auto it = std::upper_bound(t_.begin(), t_.end(), t);
    const auto i = static_cast<std::size_t>(it - t_.begin());
    return std::min(i == 0 ? 0 : i - 1, t_.size() - 2);
  }

  std::vector<double> t_, a_, v_, d_;  // samples (s, m/s2), velocity (m/s), displacement (m)
  std::string summary_;
};

}  // namespace

std::unique_ptr<motion> make_ricker(double amplitude, double fc_hz, double t0) {
  if (!(fc_hz > 0) || !std::isfinite(fc_hz) || !std::isfinite(amplitude) || !std::isfinite(t0))
    throw std::invalid_argument("make_ricker: fc must be > 0 and A, fc, t0 finite");
  return std::make_unique<ricker_motion>(amplitude, fc_hz, t0);
}

std::unique_ptr<motion> make_stepped_sine(double frequency_hz, std::vector<sine_stage> stages,
                                          double taper_cycles, double t_start) {
  if (!std::isfinite(frequency_hz) || !(frequency_hz > 0))
    throw std::invalid_argument("make_stepped_sine: expected a finite frequency > 0 Hz");
  if (!std::isfinite(taper_cycles) || !(taper_cycles > 0))
    throw std::invalid_argument("make_stepped_sine: expected finite taper_cycles > 0");
  if (!std::isfinite(t_start) || t_start < 0)
    throw std::invalid_argument("make_stepped_sine: expected a finite t_start >= 0 s");
  if (stages.empty()) throw std::invalid_argument("make_stepped_sine: expected at least one stage");
  for (std::size_t i = 0; i < stages.size(); ++i) {
    const auto& s = stages[i];
    const std::string which = "make_stepped_sine: stage " + std::to_string(i + 1) + ": ";
    if (!std::isfinite(s.amplitude) || !std::isfinite(s.cycles) || !(s.cycles > 0))
      throw std::invalid_argument(which + "expected a finite amplitude and finite cycles > 0");
    if (s.amplitude != 0 && s.cycles < 2 * taper_cycles) {
      throw std::invalid_argument(which + "expected cycles >= 2 taper_cycles (" +
                                  format_number(2 * taper_cycles) + "), got " +
                                  format_number(s.cycles));
    }
  }
  return std::make_unique<stepped_sine_motion>(frequency_hz, std::move(stages), taper_cycles,
                                               t_start);
}

std::unique_ptr<motion> motion_from_record(const motion_record& r) {
  const std::vector<double>& v = r.values;
  if (r.kind == "ricker" && v.size() == 3) return make_ricker(v[0], v[1], v[2]);
  if (r.kind == "stepped-sine" && v.size() >= 5 && v.size() % 2 == 1) {
    std::vector<sine_stage> stages;
    for (std::size_t k = 3; k < v.size(); k += 2) stages.push_back({v[k], v[k + 1]});
    return make_stepped_sine(v[0], std::move(stages), v[1], v[2]);
  }
  if (r.kind == "accelerogram" && !v.empty() && v[0] >= 2 && v.size() == 1 + 4 * std::size_t(v[0])) {
    const std::size_t n = std::size_t(v[0]);
    auto part = [&](std::size_t q) {
      return std::vector<double>(v.begin() + long(1 + q * n), v.begin() + long(1 + (q + 1) * n));
    };
    return std::make_unique<accelerogram_motion>(part(0), part(1), part(2), part(3), r.text);
  }
  throw std::invalid_argument("motion_from_record: malformed record of kind \"" + r.kind + "\" (" +
                              std::to_string(v.size()) + " values)");
}

std::unique_ptr<motion> read_accelerogram(const std::string& path,
                                          const accelerogram_options& options) {
  if (!std::isfinite(options.scale) || !std::isfinite(options.units_to_si))
    throw std::invalid_argument(path + ": accelerogram scale and units_to_si must be finite");
  detail::accelerogram_samples s = detail::read_accelerogram_samples(path, options.format);
  const bool at2 = s.at2;

  const double factor = (at2 ? standard_gravity : options.units_to_si) * options.scale;
  std::vector<double>& t = s.t;
  std::vector<double>& a = s.a;
  const std::size_t n = t.size();
  for (double& x : a) {
    x *= factor;
    if (!std::isfinite(x))
      throw std::runtime_error(path + ": acceleration overflows after scaling by " +
                               format_number(factor));
  }

  // Exact integrals of the piecewise-linear acceleration over [t_first, t_last]:
  // the end velocity V and the end displacement D.
  auto end_state = [&t, &a, n]() {
    double v = 0, d = 0;
    for (std::size_t i = 0; i + 1 < n; ++i) {
      const double h = t[i + 1] - t[i];
      d += v * h + h * h * (2 * a[i] + a[i + 1]) / 6;
      v += 0.5 * h * (a[i] + a[i + 1]);
    }
    return std::pair{v, d};
  };
  double c1 = 0, c2 = 0;
  if (options.baseline_correction) {
    // c1 T + c2 T^2 = V and c1 T^2/2 + c2 T^3/3 = D (see the file comment).
    const auto [v_end, d_end] = end_state();
    const double T = t[n - 1] - t[0];
    c1 = -2 * v_end / T + 6 * d_end / (T * T);
    c2 = 3 * v_end / (T * T) - 6 * d_end / (T * T * T);
    for (std::size_t i = 0; i < n; ++i) a[i] -= c1 + 2 * c2 * (t[i] - t[0]);
  }
  std::vector<double> v(n, 0.0), d(n, 0.0);
  for (std::size_t i = 0; i + 1 < n; ++i) {
    const double h = t[i + 1] - t[i];
    d[i + 1] = d[i] + v[i] * h + h * h * (2 * a[i] + a[i + 1]) / 6;
    v[i + 1] = v[i] + 0.5 * h * (a[i] + a[i + 1]);
  }

  double pga = 0, dt_min = t[1] - t[0], dt_max = dt_min;
  for (std::size_t i = 0; i < n; ++i) {
    pga = std::max(pga, std::abs(a[i]));
    if (i + 1 < n) {
      dt_min = std::min(dt_min, t[i + 1] - t[i]);
      dt_max = std::max(dt_max, t[i + 1] - t[i]);
    }
  }
  const bool uniform = dt_max - dt_min <= 1e-9 * dt_max;
  std::string summary = "accelerogram " + path + " (" + (at2 ? "PEER AT2" : "columns") + ") n=" +
                        std::to_string(n) + " dt=" + format_number(dt_min) +
                        (uniform ? "" : ".." + format_number(dt_max)) + " s t=" +
                        format_number(t[0]) + ".." + format_number(t[n - 1]) +
                        " s PGA=" + format_number(pga) + " m/s2 scale=" +
                        format_number(options.scale) + " baseline=";
  summary += options.baseline_correction
                 ? "end v,d=0 (offset " + format_number(c1) + " m/s2, slope " +
                       format_number(2 * c2) + " m/s3)"
                 : "none";
  return std::make_unique<accelerogram_motion>(std::move(t), std::move(a), std::move(v),
                                               std::move(d), std::move(summary));
}

}  // namespace mpsquake
