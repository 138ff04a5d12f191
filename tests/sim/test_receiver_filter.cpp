// tests/sim/test_receiver_filter.cpp: the low-pass filter of receiver records
// (sim/receiver_filter.hpp): a sine in the passband comes through with its
// amplitude and phase, one above the records' Nyquist frequency (which would
// alias into them) is removed, a constant passes exactly, a pulse is not
// delayed, and the end of a run gives its last samples.
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>
#include <vector>

#include "../../sim/receiver_filter.hpp"

using mpsquake::detail::lowpass_decimator;

namespace {

// Filters x(t_j) (one channel, step dt, a sample every `per` steps) and
// returns the samples.
template <class F>
std::vector<double> decimate(F&& x, std::size_t steps, std::size_t per, double dt, double cutoff) {
  lowpass_decimator f(1, per, dt, cutoff);
  std::vector<double> out;
  double v = 0;
  for (std::size_t j = 0; j < steps; ++j) {
    const double xj = x(double(j) * dt);
    f.push(&xj);
    while (f.ready()) {
      f.pop(&v);
      out.push_back(v);
    }
  }
  while (f.pending()) {
    f.pop(&v);
    out.push_back(v);
  }
  return out;
}

}  // namespace

TEST_CASE("receiver filter: passband, stopband, zero phase", "[filter]") {
  const double dt = 1e-4, T = 0.01;  // 100 steps per sample, Nyquist 50 Hz
  const std::size_t per = 100, steps = 200001;  // 20 s
  const double cutoff = 0.4 / T;
  const double pi = std::numbers::pi;
  const std::size_t H = lowpass_decimator(1, per, dt, cutoff).half_length();
  const std::size_t skip = H / per + 2;  // samples near the ends use a partial window
  SECTION("a constant passes exactly, all samples are there") {
    const auto y = decimate([](double) { return 3.25; }, steps, per, dt, cutoff);
    REQUIRE(y.size() == (steps - 1) / per + 1);
    for (double v : y) CHECK(v == Approx(3.25).epsilon(1e-12));
  }
  SECTION("a 10 Hz sine (in the passband) keeps its amplitude and phase") {
    auto x = [&](double t) { return std::sin(2 * pi * 10 * t + 0.3); };
    const auto y = decimate(x, steps, per, dt, cutoff);
    for (std::size_t k = skip; k + skip < y.size(); ++k)
      CHECK(std::abs(y[k] - x(double(k) * T)) < 2e-3);
  }
  SECTION("a 130 Hz sine (it would alias to 30 Hz) is removed below -60 dB") {
    auto x = [&](double t) { return std::sin(2 * pi * 130 * t); };
    const auto y = decimate(x, steps, per, dt, cutoff);
    double peak = 0;
    for (std::size_t k = skip; k + skip < y.size(); ++k) peak = std::max(peak, std::abs(y[k]));
    CHECK(peak < 1e-3);
    // the raw samples of it are the aliased 30 Hz sine at full amplitude
    double raw = 0;
    for (std::size_t k = 0; k < y.size(); ++k) raw = std::max(raw, std::abs(x(double(k) * T)));
    CHECK(raw > 0.9);
  }
  SECTION("a smooth pulse is not delayed") {
    auto x = [&](double t) { return std::exp(-std::pow((t - 10.0) / 0.1, 2)); };
    const auto y = decimate(x, steps, per, dt, cutoff);
    std::size_t kmax = 0;
    for (std::size_t k = 0; k < y.size(); ++k)
      if (y[k] > y[kmax]) kmax = k;
    CHECK(kmax == 1000);  // t = 10 s
    CHECK(y[kmax] == Approx(1.0).epsilon(2e-3));
  }
  SECTION("a cutoff at or above the Nyquist frequency is refused") {
    CHECK_THROWS(lowpass_decimator(1, per, dt, 50.0));
  }
}
