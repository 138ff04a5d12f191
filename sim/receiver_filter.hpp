// sim/receiver_filter.hpp: the low-pass filter of receiver records
// (output.receiver_filter = "lowpass"; docs/result-files.md, "Receivers").
//
// Strong-motion practice: a record is low-pass filtered before it is
// decimated, so that what happens between samples (contact impacts, the
// lattice's highest modes) does not alias into the samples. The filter here
// is a linear-phase FIR over every time step: a windowed sinc (Blackman
// window) with its -6 dB point at `cutoff` (default 0.4 / sample_dt, 80 % of
// the record's Nyquist frequency) and its stopband (74 dB) from the Nyquist
// frequency 0.5 / sample_dt on; the passband is flat to 0.1 % up to
// 2 cutoff - Nyquist (0.3 / sample_dt by default). The window is centred on
// each sample (zero phase: no delay in the record), so sample k is known
// once the run is H steps past it. Before t = 0 the record is extended by
// its first value (the body at rest); at the end of a run (or a stop) the
// last samples use the part of the window that exists, renormalised.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "state_archive.hpp"

namespace mpsquake::detail {

class lowpass_decimator {
 public:
  /// `channels` values per step; a sample every `per_sample` steps of `dt`.
  lowpass_decimator(std::size_t channels, std::size_t per_sample, double dt, double cutoff_hz)
      : C_(channels), per_(per_sample) {
    const double T = double(per_sample) * dt, nyquist = 0.5 / T;
    if (!(cutoff_hz > 0 && cutoff_hz < nyquist))
      throw std::invalid_argument("receiver filter: expected a cutoff below the Nyquist frequency " +
                                  std::to_string(nyquist) + " Hz");
    // Blackman: transition width 5.5 / N (in units of the step rate), from
    // cutoff - w/2 to cutoff + w/2 = Nyquist
    const double width = 2 * (nyquist - cutoff_hz) * dt;
    H_ = std::size_t(std::ceil(5.5 / width / 2));
    const std::size_t N = 2 * H_ + 1;
    h_.resize(N);
    double sum = 0;
    for (std::size_t k = 0; k < N; ++k) {
      const double m = double(k) - double(H_);
      const double x = 2 * cutoff_hz * dt;  // normalised cutoff (cycles per step) x 2
      const double sinc = m == 0 ? x : std::sin(std::numbers::pi * x * m) / (std::numbers::pi * m);
      const double a = 2 * std::numbers::pi * double(k) / double(N - 1);
      h_[k] = sinc * (0.42 - 0.5 * std::cos(a) + 0.08 * std::cos(2 * a));
      sum += h_[k];
    }
    for (double& v : h_) v /= sum;  // unit gain at 0 Hz
    ring_.assign(N * C_, 0);
    first_.assign(C_, 0);
    cutoff_ = cutoff_hz;
  }

  std::size_t half_length() const { return H_; }
  double cutoff() const { return cutoff_; }
  std::string describe() const {
    return "lowpass FIR (Blackman-windowed sinc), -6 dB at " + num(cutoff_) + " Hz, " +
           std::to_string(2 * H_ + 1) + " taps over the time steps, zero phase";
  }

  /// The values of the next step (step index = steps pushed so far).
  void push(const double* x) {
    if (n_ == 0) std::copy(x, x + C_, first_.begin());
    std::copy(x, x + C_, ring_.begin() + long((n_ % (2 * H_ + 1)) * C_));
    ++n_;
  }
  /// Whether the next sample (index next()) has its whole window.
  bool ready() const { return n_ > next_ * per_ + H_; }
  std::size_t next() const { return next_; }
  /// The next sample, filtered over the steps pushed so far (the whole
  /// window when ready(); at the end the part that exists, renormalised).
  void pop(double* out) {
    const long c = long(next_ * per_), N = long(2 * H_ + 1), last = long(n_) - 1;
    std::fill(out, out + C_, 0.0);
    double wsum = 0;
    for (long k = 0; k < N; ++k) {
      const long j = c + k - long(H_);
      if (j > last) break;
      const double w = h_[std::size_t(k)];
      const double* v = j < 0 ? first_.data() : ring_.data() + std::size_t(j % N) * C_;
      for (std::size_t q = 0; q < C_; ++q) out[q] += w * v[q];
      wsum += w;
    }
    if (long(next_ * per_) + long(H_) > last && wsum != 0)
      for (std::size_t q = 0; q < C_; ++q) out[q] /= wsum;
    ++next_;
  }
  /// Samples whose centre step has been pushed (those pop() may still give).
  bool pending() const { return n_ > 0 && next_ * per_ <= n_ - 1; }

  void io(state_archive& a) {
    a.size(n_);
    a.size(next_);
    a.vec(ring_);
    a.vec(first_);
    if (a.reading() && (ring_.size() != (2 * H_ + 1) * C_ || first_.size() != C_))
      a.fail("the receiver filter's state does not fit the scene");
  }

 private:
  static std::string num(double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%.6g", v);
    return b;
  }
  std::size_t C_, per_, H_ = 0;
  std::vector<double> h_, ring_, first_;
  std::size_t n_ = 0, next_ = 0;
  double cutoff_ = 0;
};

}  // namespace mpsquake::detail
