// kernels/timestep.cpp: Lanczos estimate of the highest natural frequency.
#include "mpsquake/timestep.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <sstream>
#include <stdexcept>

namespace mpsquake {

std::string dt_estimate::report() const {
  std::ostringstream o;
  o.precision(6);
  o << "stable step: omega_max = " << omega_max << " rad/s, dt_limit = " << dt_limit
    << " s (2/omega_max x " << safety << ", " << iterations << " Lanczos steps); closed form: "
    << "rotation " << dt_rotation << " s";
  if (dt_translation > 0) o << ", translation " << dt_translation << " s";
  if (damping_factor < 1)
    o << "; Rayleigh damping lowers it by " << damping_factor << " from " << dt_undamped
      << " s (uniform h_max would give xi = " << xi << ", factor "
      << std::sqrt(1 + xi * xi) - xi << ")";
  return o.str();
}

void check_time_step(double dt, const dt_estimate& est, const std::string& what) {
  if (!(dt > 0) || !std::isfinite(dt)) {
    std::ostringstream o;
    o << what << ": " << dt << " s is not a positive time step";
    throw std::invalid_argument(o.str());
  }
  if (dt > est.dt_limit) {
    std::ostringstream o;
    o.precision(6);
    o << what << ": " << dt << " s is above the stable limit " << est.dt_limit << " s ("
      << dt / est.dt_limit << " of it; " << est.report() << ")";
    throw std::invalid_argument(o.str());
  }
}

namespace {

// The operator S K S of the stable-step problem (S = diag(sm), sm = M^-1/2
// undamped, sqrt(M^-1 d(dt)) for the damped limit), applied through the
// force kernels: K y = -(f(u0 + eps y) - f(u0)) / eps. The restoring force
// is linear in the displacement about the reference state (small strain),
// so the one-sided difference is as good as the central one (rounding only,
// of relative size 1e-16 / 1e-7) at half the force evaluations.
struct scaled_stiffness {
  model<double>& m;
  executor& run;
  const std::size_t n, S;
  const isa k = best_isa();
  const pair_coeffs<double> pc;
  std::vector<double> u0x, u0y, t0;  // the base state
  std::vector<double> sm;            // the scale per dof
  std::vector<double> y;             // scratch: S x
  avector<double> fx, fy, tq, f0x, f0y, t0q;
  // the bond form's damped limit: moduli (c0 + c1 beta_i) mu_i, ... (set_moduli)
  bool scaled_moduli = false;
  avector<double> mu_s, lam_s;

  scaled_stiffness(model<double>& m_, executor& run_)
      : m(m_), run(run_), n(m_.n), S(m_.stride), pc(m_.coeffs()),
        u0x(m_.ux[m_.cur].begin(), m_.ux[m_.cur].end()),
        u0y(m_.uy[m_.cur].begin(), m_.uy[m_.cur].end()),
        t0(m_.th[m_.cur].begin(), m_.th[m_.cur].end()), sm(3 * n), y(3 * n), fx(S), fy(S), tq(S),
        f0x(S), f0y(S), t0q(S) {
    for (std::size_t i = 0; i < n; ++i) {
      sm[3 * i] = sm[3 * i + 1] = std::sqrt(m.inv_m[i]);
      sm[3 * i + 2] = std::sqrt(m.inv_i[i]);
    }
    forces_at(nullptr, 0, f0x, f0y, t0q);
  }

  // The forces at u0 + eps y (u0 for y null) into ox, oy, ot.
  void forces_at(const std::vector<double>* yy, double eps, avector<double>& ox,
                 avector<double>& oy, avector<double>& ot) {
    run.parallel_for(n, 4096, [&](std::size_t b, std::size_t e) {
      for (std::size_t i = b; i < e; ++i) {
        if (yy)
          m.set_displacement(i, u0x[i] + eps * (*yy)[3 * i], u0y[i] + eps * (*yy)[3 * i + 1],
                             t0[i] + eps * (*yy)[3 * i + 2]);
        else
          m.set_displacement(i, u0x[i], u0y[i], t0[i]);
      }
    });
    const auto nv = m.neighbours();
    auto mv = m.material_data();
    if (scaled_moduli) {
      mv.mu = mu_s.data();
      mv.lam = lam_s.data();
    }
    const auto sv = m.state();
    run.parallel_for(S, 1024, [&](std::size_t b, std::size_t e) {
      pressure_pass<double>(k, nv, mv, sv, pc, m.p.data(), b, e);
    });
    const force_view<double> out{ox.data(), oy.data(), ot.data()};
    run.parallel_for(S, 1024, [&](std::size_t b, std::size_t e) {
      force_pass<double>(k, nv, mv, sv, pc, m.p.data(), out, b, e);
    });
  }

  // K becomes c0 K + c1 K_beta: the stiffness of the model with moduli
  // (c0 + c1 beta_i) mu_i, (c0 + c1 beta_i) lam_i (it is linear in them)
  void set_moduli(double c0, double c1) {
    scaled_moduli = true;
    mu_s.assign(S, 0);
    lam_s.assign(S, 0);
    for (std::size_t i = 0; i < n; ++i) {
      const double c = c0 + c1 * m.damp_beta[i];
      mu_s[i] = c * m.mu[i];
      lam_s[i] = c * m.lam[i];
    }
    forces_at(nullptr, 0, f0x, f0y, t0q);
  }

  // out = S K S x
  void apply(const std::vector<double>& x, std::vector<double>& out) {
    double ymax = 0;
    for (std::size_t d = 0; d < 3 * n; ++d) {
      y[d] = sm[d] * x[d];
      ymax = std::max(ymax, std::abs(y[d]));
    }
    out.assign(3 * n, 0);
    if (ymax == 0) return;
    const double eps = 1e-7 * m.D / ymax;
    forces_at(&y, eps, fx, fy, tq);
    for (std::size_t i = 0; i < n; ++i) {
      out[3 * i] = -sm[3 * i] * (fx[i] - f0x[i]) / eps;
      out[3 * i + 1] = -sm[3 * i + 1] * (fy[i] - f0y[i]) / eps;
      out[3 * i + 2] = -sm[3 * i + 2] * (tq[i] - t0q[i]) / eps;
    }
  }
};

// The first Lanczos vector: random (seeded), or `start` plus a tenth of the
// random vector, so every region is explored; unit length.
std::vector<double> lanczos_start(std::size_t N, std::uint64_t seed, const std::vector<double>* start) {
  std::vector<double> v(N);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> U(-1, 1);
  double nrm = 0;
  for (auto& a : v) {
    a = U(rng);
    nrm += a * a;
  }
  if (start) {
    double ns = 0;
    for (double a : *start) ns += a * a;
    const double cs = 1 / std::sqrt(ns), cr = 0.1 / std::sqrt(nrm);
    for (std::size_t d = 0; d < N; ++d) v[d] = cs * (*start)[d] + cr * v[d];
    nrm = 0;
    for (double a : v) nrm += a * a;
  }
  for (auto& a : v) a /= std::sqrt(nrm);
  return v;
}

// The eigenproblem of the Lanczos tridiagonal so far (alpha, beta); its size.
int solve_tridiagonal(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>& es,
                      const std::vector<double>& alpha, const std::vector<double>& beta,
                      int options) {
  const int kk = int(alpha.size());
  Eigen::VectorXd diag(kk), sub(std::max(kk - 1, 1));
  for (int q = 0; q < kk; ++q) diag[q] = alpha[std::size_t(q)];
  for (int q = 0; q + 1 < kk; ++q) sub[q] = beta[std::size_t(q)];
  es.computeFromTridiagonal(diag, sub.head(std::max(kk - 1, 0)), options);
  return kk;
}

// Lanczos on S K S: the largest Ritz value, the steps used (it) and, when
// `ritz` is given, its Ritz vector (the basis kept in float: it only seeds
// the next solve). `start` seeds the first Lanczos vector (random when null).
double lanczos_top(scaled_stiffness& A, const dt_options& opt, int& it, int max_it,
                   const std::vector<double>* start, std::vector<double>* ritz) {
  const std::size_t N = 3 * A.n;
  std::vector<double> v = lanczos_start(N, opt.seed, start), vprev(N, 0), w(N);
  const int min_it = start ? std::min(max_it, 30) : 0;
  std::vector<float> basis;
  if (ritz) basis.reserve(std::size_t(max_it) * N);
  std::vector<double> alpha, beta;
  double top = 0, top_prev = -1;
  int calm = 0;
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es;
  for (it = 0; it < max_it; ++it) {
    if (ritz) basis.insert(basis.end(), v.begin(), v.end());
    A.apply(v, w);
    double a = 0;
    for (std::size_t d = 0; d < N; ++d) a += w[d] * v[d];
    const double bprev = beta.empty() ? 0 : beta.back();
    double b = 0;
    for (std::size_t d = 0; d < N; ++d) {
      w[d] -= a * v[d] + bprev * vprev[d];
      b += w[d] * w[d];
    }
    b = std::sqrt(b);
    alpha.push_back(a);
    solve_tridiagonal(es, alpha, beta, Eigen::EigenvaluesOnly);
    top = es.eigenvalues().maxCoeff();
    bool stop = false;
    if (top_prev > 0 && std::abs(top - top_prev) < opt.tolerance * top) {
      stop = ++calm >= 3 && it + 1 >= min_it;
    } else {
      calm = 0;
    }
    top_prev = top;
    if (stop || b < 1e-300) {
      ++it;
      break;
    }
    beta.push_back(b);
    vprev.swap(v);
    for (std::size_t d = 0; d < N; ++d) v[d] = w[d] / b;
  }
  if (ritz) {
    const int kk = solve_tridiagonal(es, alpha, beta, Eigen::ComputeEigenvectors);
    Eigen::Index top_i = 0;
    es.eigenvalues().maxCoeff(&top_i);
    ritz->assign(N, 0);
    for (int q = 0; q < kk; ++q) {
      const double cq = es.eigenvectors()(q, top_i);
      const float* bq = basis.data() + std::size_t(q) * N;
      for (std::size_t d = 0; d < N; ++d) (*ritz)[d] += cq * double(bq[d]);
    }
  }
  return top;
}

// Rayleigh damping. The stiffness part, on the previous step's force, is
// explicit: for one mode the central-difference limit becomes
// (2/w)(sqrt(1 + xi^2) - xi), xi = a2 h w / 2 (method spec), i.e. the
// condition dt^2/4 w^2 + dt (a2 h / 2) w^2 <= 1. With particle-wise h the
// same condition for the whole system reads
//   lambda(dt) = lambda_max( S K S ) <= 1,  S^2 = M^-1 d(dt),
//   d_i(dt) = dt^2/4 + dt beta_i / 2  (beta_i = a2 h_i),
// which reduces to the modal formula for uniform h and lets a lightly
// damped stiff layer keep a larger step than the worst h at the global
// omega_max would. The mass part (alpha = a1 h) is centred (kernels.hpp)
// and does not lower the limit; boundary dashpots are centred too. xi and
// the factor reported are those of the uniform-h_max bound.
//
// lambda(dt) = 1 is solved by an eigenvector iteration: for the top Ritz
// vector x of the last solve, y = S x is a mode shape whose Rayleigh
// quotient at any dt,
//   q_y(dt) = y^T K y / sum_d m_d y_d^2 / d_i(dt)  (<= lambda(dt)),
// costs no force evaluation (y^T K y = theta ||x||^2 / ... from the solve).
// The dt with q_y(dt) = 1 is at or above the limit; a Lanczos solve there,
// seeded with x, gives lambda and the next shape. dt falls to the limit in
// a few solves; the result is divided by the last lambda (> 1 by at most
// the tolerance) so that the step returned is on the stable side.
struct damped_limit {
  scaled_stiffness& A;
  const dt_options& opt;
  const bool keep_basis;
  std::vector<double> md;  // mass per dof

  damped_limit(scaled_stiffness& A_, const dt_options& o, bool keep) : A(A_), opt(o), keep_basis(keep), md(3 * A_.n) {
    const model<double>& m = A.m;
    for (std::size_t i = 0; i < A.n; ++i) {
      // fixed particles (inverse mass 0) take no part: their y is 0
      md[3 * i] = md[3 * i + 1] = m.inv_m[i] > 0 ? 1 / m.inv_m[i] : 0;
      md[3 * i + 2] = m.inv_i[i] > 0 ? 1 / m.inv_i[i] : 0;
    }
  }
  double dfun(std::size_t i, double dt) const { return dt * dt / 4 + dt * A.m.damp_beta[i] / 2; }
  void scale_for(double dt) {
    for (std::size_t i = 0; i < A.n; ++i) {
      const double d = dfun(i, dt);
      A.sm[3 * i] = A.sm[3 * i + 1] = std::sqrt(A.m.inv_m[i] * d);
      A.sm[3 * i + 2] = std::sqrt(A.m.inv_i[i] * d);
    }
  }
  // The dt at which shape ys has q_y = 1 (on the stable side of the root),
  // or a negative value when the bracket [lo/2, 1.01 dt_u] holds no root.
  double root_of_shape(const std::vector<double>& ys, double yky, double lo_bound, double dt_u) const {
    // q_y(t) = 1: sum_d m_d y_d^2 / d_i(t) = y^T K y, decreasing in t
    auto rhs = [&](double t) {
      double s2 = 0;
      for (std::size_t i = 0; i < A.n; ++i) {
        const double inv_d = 1 / dfun(i, t);
        s2 += (md[3 * i] * ys[3 * i] * ys[3 * i] + md[3 * i + 1] * ys[3 * i + 1] * ys[3 * i + 1] +
               md[3 * i + 2] * ys[3 * i + 2] * ys[3 * i + 2]) * inv_d;
      }
      return s2 - yky;
    };
    double a = lo_bound * 0.5, b = dt_u * 1.01;
    if (rhs(a) <= 0 || rhs(b) >= 0) return -1;
    for (int q = 0; q < 80 && (b - a) > 1e-12 * b; ++q) {
      const double c2 = 0.5 * (a + b);
      (rhs(c2) > 0 ? a : b) = c2;
    }
    return a;  // q_y(a) <= 1
  }
  // Fills dt_limit, damping_factor, xi of e (omega_max, iterations set);
  // xr is the top Ritz vector of the undamped solve (empty: none kept).
  void run(dt_estimate& e, double top, std::vector<double>& xr) {
    const std::size_t N = 3 * A.n;
    double hmax = 0;
    for (const material& mt : A.m.materials) hmax = std::max(hmax, mt.damping);
    e.xi = A.m.rayleigh_a2 * hmax * e.omega_max / 2;
    const double dt_u = 2 / e.omega_max;
    const double lo_bound = dt_u * (std::sqrt(1 + e.xi * e.xi) - e.xi);  // uniform h_max
    double dt = lo_bound, lam = 0;
    if (!xr.empty()) {
      // shape of the undamped top mode at d = 1 (sm = sqrt(M^-1)): y = sm x
      std::vector<double> ys(N);
      double th = top;
      for (int round = 0; round < 8; ++round) {
        double xx = 0;
        for (std::size_t d = 0; d < N; ++d) {
          ys[d] = A.sm[d] * xr[d];
          xx += xr[d] * xr[d];
        }
        // y^T K y = x^T (S K S) x ~ theta ||x||^2
        const double dt_new = root_of_shape(ys, th * xx, lo_bound, dt_u);
        if (dt_new < 0) break;  // no root in the bracket: fall back below
        scale_for(dt_new);
        std::vector<double> start(N);
        for (std::size_t d = 0; d < N; ++d) start[d] = A.sm[d] > 0 ? ys[d] / A.sm[d] : 0;
        int its = 0;
        lam = lanczos_top(A, opt, its, std::min(opt.max_iterations, 60), &start,
                          keep_basis ? &xr : nullptr);
        e.iterations += its;
        th = lam;
        const double change = std::abs(dt_new - dt) / dt_new;
        dt = dt_new;
        if (lam <= 1 + 1e-3 || change < 1e-4) break;
      }
    }
    if (lam <= 0) {  // no usable shape: the uniform-h_max bound, checked
      dt = lo_bound;
      scale_for(dt);
      int its = 0;
      lam = lanczos_top(A, opt, its, opt.max_iterations, nullptr, nullptr);
      e.iterations += its;
    }
    // lambda(dt) grows at least linearly in dt: dt / lambda is at or below the limit
    const double a = lam > 1 ? dt / lam : dt;
    e.dt_limit = opt.safety * a;
    e.damping_factor = a / dt_u;
  }

  // x^T (c0 K + c1 K_beta) x / x^T x in the coordinates of S = M^-1/2
  double quotient(const std::vector<double>& x, double c0, double c1) {
    A.set_moduli(c0, c1);
    std::vector<double> out;
    A.apply(x, out);
    double num = 0, den = 0;
    for (std::size_t d = 0; d < x.size(); ++d) {
      num += x[d] * out[d];
      den += x[d] * x[d];
    }
    return den > 0 ? num / den : 0;
  }

  // The bond form (rayleigh_form::bond), C_K = K_beta (the model with moduli
  // beta_i mu_i, beta_i lam_i): the same one-step condition reads
  //   lambda(dt) = lambda_max( M^-1/2 (dt^2/4 K + dt/2 K_beta) M^-1/2 ) <= 1,
  // and dt^2/4 K + dt/2 K_beta is the stiffness of the model with moduli
  // d_i(dt) mu_i, d_i(dt) lam_i (d_i as above): the force kernels apply it.
  // K_beta <= beta_max K (both are sums of the same positive semi-definite
  // bond and pressure terms with weights linear in the moduli), so the
  // uniform-h_max bound is safe here too. For the top Ritz vector x,
  // a = x^T K x / x^T x and b = x^T K_beta x / x^T x give that mode's root
  // dt of a dt^2/4 + b dt/2 = 1; a Lanczos solve there gives lambda and the
  // next shape; dt / lambda (lambda > 1) is returned, as above.
  void run_bond(dt_estimate& e, std::vector<double>& xr) {
    double hmax = 0;
    for (const material& mt : A.m.materials) hmax = std::max(hmax, mt.damping);
    e.xi = A.m.rayleigh_a2 * hmax * e.omega_max / 2;
    const double dt_u = 2 / e.omega_max;
    const double lo_bound = dt_u * (std::sqrt(1 + e.xi * e.xi) - e.xi);
    auto root = [&](const std::vector<double>& x) {
      const double a = quotient(x, 1, 0), b = quotient(x, 0, 1);
      const double t = a > 0 ? 2 / (b / 2 + std::sqrt(b * b / 4 + a)) : dt_u;
      return std::clamp(t, lo_bound, dt_u);
    };
    double dt = xr.empty() ? lo_bound : root(xr), lam = 0;
    for (int round = 0; round < 8; ++round) {
      A.set_moduli(dt * dt / 4, dt / 2);
      const std::vector<double> start = xr;
      int its = 0;
      lam = lanczos_top(A, opt, its, opt.max_iterations, start.empty() ? nullptr : &start,
                        keep_basis ? &xr : nullptr);
      e.iterations += its;
      if (xr.empty() || std::abs(lam - 1) <= 1e-3) break;
      const double dt_new = root(xr);
      const double change = std::abs(dt_new - dt) / dt_new;
      if (change < 1e-4) break;
      dt = dt_new;
    }
    const double a = lam > 1 ? dt / lam : dt;
    e.dt_limit = opt.safety * a;
    e.damping_factor = a / dt_u;
  }
};

}  // namespace

template <class Real>
dt_estimate estimate_stable_dt(const model<Real>& src, const dt_options& opt, executor* ex) {
  serial_executor serial;
  executor& run = ex ? *ex : serial;
  model<double> m = convert<double>(src);
  scaled_stiffness A(m, run);
  const std::size_t n = m.n;
  // The basis of a solve that returns its Ritz vector is kept (float); above
  // this size the damped estimate seeds from random vectors instead.
  const bool keep_basis = double(3 * n) * opt.max_iterations * sizeof(float) <= 1024.0 * 1024 * 1024;
  const bool damped = m.damped();
  std::vector<double> xr;  // the top Ritz vector (scaled coordinates) of the last solve
  int it = 0;
  const double top =
      lanczos_top(A, opt, it, opt.max_iterations, nullptr, damped && keep_basis ? &xr : nullptr);
  dt_estimate e;
  e.omega_max = std::sqrt(std::max(top, 0.0));
  e.safety = opt.safety;
  e.dt_limit = e.omega_max > 0 ? opt.safety * 2 / e.omega_max : 0;
  e.iterations = it;
  double vs = 0, vp = 0;
  for (const material& mt : m.materials) {
    vs = std::max(vs, mt.vs());
    vp = std::max(vp, mt.vp());
  }
  e.dt_undamped = e.dt_limit;
  if (damped && e.omega_max > 0) {
    damped_limit dl(A, opt, keep_basis);
    if (m.bond_damped())
      dl.run_bond(e, xr);
    else
      dl.run(e, top, xr);
  }
  e.dt_rotation = 2 * m.D / (std::sqrt(24.0) * vs);
  if (std::abs(m.re / m.D - 2.1) < 1e-9) e.dt_translation = m.D / vp;
  return e;
}

template dt_estimate estimate_stable_dt<float>(const model<float>&, const dt_options&, executor*);
template dt_estimate estimate_stable_dt<double>(const model<double>&, const dt_options&, executor*);

}  // namespace mpsquake
