// The exact surface response of a layered column (Haskell-Thomson, outcrop
// "2E" reference) to a Ricker input, for the verification tests.
#pragma once
#include <complex>
#include <numbers>
#include <utility>
#include <unsupported/Eigen/FFT>
#include <vector>

#include "exact.hpp"
#include "mpsquake/model.hpp"

namespace colx {

struct layer_def {
  double thickness;
  mpsquake::material mat;
};

/// Surface acceleration on t_k = k dt (k < count) for the 2E input 2 a(t),
/// a the Ricker acceleration; `p_wave` selects M = lambda + 2 mu, else G.
/// Layers top down; the half-space below is `below`, undamped (a viscous
/// base stands for an elastic half-space).
inline std::vector<double> surface_acceleration(const std::vector<layer_def>& layers,
                                                const mpsquake::material& below, double a1,
                                                double a2, bool p_wave, double A, double fc,
                                                double t0, double dt, std::size_t count) {
  const std::size_t N = 16384;  // 82 s at 5 ms: the damped column has rung down
  std::vector<double> in(N, 0.0);
  for (std::size_t k = 0; k < N; ++k) {
    const double s = std::numbers::pi * fc * (double(k) * dt - t0);
    in[k] = 2 * A * (1 - 2 * s * s) * std::exp(-s * s);
  }
  Eigen::FFT<double> fft;
  std::vector<std::complex<double>> spec;
  fft.fwd(spec, in);
  std::vector<mpsquake::exact::layer> L;
  for (const layer_def& l : layers) {
    const double M = p_wave ? l.mat.lambda + 2 * l.mat.mu : l.mat.mu;
    L.push_back({l.thickness, l.mat.rho, M, l.mat.damping, a1, a2});
  }
  const double Mb = p_wave ? below.lambda + 2 * below.mu : below.mu;
  const mpsquake::exact::halfspace hs{below.rho, Mb, 0.0, 0.0, 0.0};
  // Eigen's FFT uses e^{-i w t} forward; the transfer function is written for
  // the time factor e^{+i w t}: T(w) multiplies the component e^{+i w t}.
  for (std::size_t k = 0; k < spec.size(); ++k) {
    const double kk = k <= N / 2 ? double(k) : double(k) - double(N);
    const double w = 2 * std::numbers::pi * kk / (double(N) * dt);
    spec[k] *= mpsquake::exact::layered_transfer(w, L, hs);
  }
  std::vector<double> out;
  fft.inv(out, spec);
  out.resize(count);
  return out;
}

inline double nrmse(const std::vector<double>& a, const std::vector<double>& ref) {
  double e = 0, r = 0;
  for (std::size_t k = 0; k < ref.size(); ++k) {
    e += (a[k] - ref[k]) * (a[k] - ref[k]);
    r += ref[k] * ref[k];
  }
  return std::sqrt(e / r);
}

/// The elastic bedrock half-space the verification columns stand on when
/// their base medium differs from the bottom layer (36 kN/m3, G 30 GPa,
/// nu 0.30, undamped as the exact solution's half-space).
inline mpsquake::material bedrock() {
  mpsquake::material b = mpsquake::material::from_engineering("bedrock", 36, 30000, 0.30);
  b.damping = 0;
  return b;
}

/// Rayleigh a1 (1/s), a2 (s) of the columns, for h = 1 (f1 = 2 Hz, f2 = 8 Hz).
inline constexpr double column_a1 =
    2 * (2 * std::numbers::pi * 2) * (2 * std::numbers::pi * 8) / (2 * std::numbers::pi * 10);
inline constexpr double column_a2 = 2 / (2 * std::numbers::pi * 10);

/// The x and y accelerations of receiver r over the run.
template <class History>
std::pair<std::vector<double>, std::vector<double>> record_of(const History& h, std::size_t r = 0) {
  const std::size_t S = h.t.size();
  std::vector<double> ax(S), ay(S);
  for (std::size_t s = 0; s < S; ++s) {
    ax[s] = h.ax(s, r);
    ay[s] = h.ay(s, r);
  }
  return {ax, ay};
}

}  // namespace colx
