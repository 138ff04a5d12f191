// mpsquake -- exact / analytic reference solutions for verification tests.
//
// Dependency-free (C++20 standard library only).  Everything lives in
// namespace mpsquake::exact.  All quantities are SI-consistent but the
// functions are unit-agnostic (any consistent unit system works).
//
// ---------------------------------------------------------------------------
// 1. Elastic wave speeds (plane strain)
// ---------------------------------------------------------------------------
//   Vp = sqrt((lambda + 2 mu) / rho),   Vs = sqrt(mu / rho).
//   Plane strain is a genuine 3-D state (eps_zz = 0), so these are the
//   ordinary 3-D body-wave speeds, and Vp/Vs = sqrt((2 - 2 nu)/(1 - 2 nu)) with
//   nu the (3-D) Poisson ratio.
//   Source: any elasticity text, e.g. Achenbach, "Wave Propagation in Elastic
//   Solids" (1973), ch. 4.
//
// ---------------------------------------------------------------------------
// 2. Rayleigh surface wave (Lord Rayleigh 1885; Achenbach 1973 ch. 5;
//    Graff, "Wave Motion in Elastic Solids" 1975 ch. 6)
// ---------------------------------------------------------------------------
//   With xi = c_R / Vs and kk = Vs / Vp, the Rayleigh equation is
//       (2 - xi^2)^2 = 4 sqrt(1 - kk^2 xi^2) sqrt(1 - xi^2),
//   which has exactly one root in (0, 1) besides the trivial xi = 0 (for
//   -1 < nu <= 1/2).  rayleigh_speed_ratio() brackets it in (1e-3, 1) and
//   bisects to the last representable digit (|error| < 1e-15).
//   Check value: nu = 1/4 (lambda = mu) gives the closed form
//   xi^2 = 2 - 2/sqrt(3), xi = 0.9194016...
//
//   Eigenfunction (derived here; equivalent to Achenbach ch. 5 up to notation).
//   Coordinates: x horizontal, y up, free surface y = 0, solid y <= 0,
//   depth z = -y >= 0.  Potentials, with time factor cos(omega t),
//       u = grad(phi) + curl(psi e)  (written in (x, z), z down):
//       u_x = phi_x - psi_z,     u_z = phi_z + psi_x,
//       phi = A e^{-q z} e^{i k x},  psi = B e^{-s z} e^{i k x},
//       q = k sqrt(1 - c^2/Vp^2),   s = k sqrt(1 - c^2/Vs^2),  omega = c k.
//   sigma_xz(z=0) = 0 gives B = -2 i k q A / (k^2 + s^2); sigma_zz(z=0) = 0 then
//   reduces to (k^2 + s^2)^2 = 4 k^2 q s, i.e. the Rayleigh equation.  Taking
//   the real part and normalising so that the surface vertical amplitude is 1:
//       u_x(x, y, t) = U(z) sin(k x) cos(omega t)
//       u_y(x, y, t) = W(z) cos(k x) cos(omega t)        (y up, u_y = -u_z)
//       W(z) = [ 2 e^{-s z} - (2 - xi^2) e^{-q z} ] / xi^2,            W(0) = 1
//       U(z) = [ (2 - xi^2) e^{-q z} - 2 (q/k)(s/k) e^{-s z} ] / ((q/k) xi^2)
//   U(0)/W(0) = 0.681 for nu = 1/4 (the classic H/V amplitude ratio).
//   The standing wave moves particles along straight lines; the travelling
//   wave u_x = U sin(kx - wt), u_y = W cos(kx - wt) (retrograde ellipse at the
//   surface) is displacement(x, y, t) + displacement(x - pi/(2k), y, t - pi/(2w)).
//   Since c < Vs < Vp we have 0 < s < q, so U and W decay at least like
//   e^{-s z} with depth; W does not change sign, U changes sign once (at
//   z = 0.19 wavelengths for nu = 1/4; the horizontal motion reverses).
//
// ---------------------------------------------------------------------------
// 3. Cantilever beam natural frequencies
// ---------------------------------------------------------------------------
//   Rectangular section of unit width: A = h, I = h^3 / 12 (h = depth).
//
//   Euler-Bernoulli (e.g. Timoshenko, Young & Weaver, "Vibration Problems in
//   Engineering"; Blevins, "Formulas for Natural Frequency and Mode Shape"):
//       omega_n = (beta_n L)^2 / L^2 * sqrt(E I / (rho A)),
//       1 + cos(beta L) cosh(beta L) = 0,
//       beta_n L = 1.8751040687, 4.6940911330, 7.8547574382, 10.9955407349, ...
//   (solved here to machine precision for any n).
//
//   Timoshenko (Timoshenko 1921; frequency equation as in T.C. Huang,
//   J. Appl. Mech. 28 (1961) 579).  Equations, harmonic in time:
//       kappa G A (w'' - theta') + rho A omega^2 w = 0
//       E I theta'' + kappa G A (w' - theta) + rho I omega^2 theta = 0
//   Clamped at x = 0 (w = theta = 0), free at x = L
//   (M = E I theta' = 0, Q = kappa G A (w' - theta) = 0).
//   Non-dimensional: xi = x/L, b^2 = rho A omega^2 L^4 / (E I),
//   r^2 = I/(A L^2), s^2 = E I/(kappa G A L^2).  Solutions e^{Lambda xi} have
//       Lambda^2 = b^2 alpha^2  or  Lambda^2 = -b^2 beta^2,
//       alpha^2 = ( -(r^2+s^2) + sqrt((r^2-s^2)^2 + 4/b^2) ) / 2,
//       beta^2  = ( +(r^2+s^2) + sqrt((r^2-s^2)^2 + 4/b^2) ) / 2.
//   alpha^2 > 0 below the cut-off omega_c = sqrt(kappa G A/(rho I))
//   (b^2 r^2 s^2 < 1) and alpha^2 < 0 above it.  We use the basis
//       W1 = cosh(b alpha xi),         theta1 = b e sinh(b alpha xi)/alpha
//       W2 = alpha sinh(b alpha xi),   theta2 = b e cosh(b alpha xi)
//       W3 = cos(b beta xi),           theta3 = -p sin(b beta xi)
//       W4 = sin(b beta xi),           theta4 = +p cos(b beta xi)
//   with e = alpha^2 + s^2, p = b (beta^2 - s^2)/beta > 0 (W = w/L).  All of
//   these are real, entire functions of alpha^2, so the same formulas hold on
//   both sides of the cut-off (cosh -> cos, sinh(.)/alpha -> sin(.)/|alpha|)
//   and stay linearly independent at the cut-off itself.  The frequency
//   equation is det(B(b)) = 0 for the 4x4 boundary-condition matrix, rows
//   W(0), theta(0), theta'(1), W'(1) - theta(1).  For r, s -> 0 it reduces to
//   1 + cos cosh = 0.  Roots are found by scanning sqrt(b) in small steps and
//   bisecting each sign change; mode n is the n-th root (the second spectrum
//   above the cut-off is included, ordered by frequency).
//
//   Shear coefficient: Cowper (J. Appl. Mech. 33 (1966) 335) for a rectangle,
//       kappa = 10 (1 + nu) / (12 + 11 nu);
//   the other common choice is kappa = 5/6 (energy/parabolic-shear value,
//   Reissner / Mindlin).
//   Plane strain: a beam cut from a plane-strain body has eps_zz = 0, which
//   stiffens bending: pass E' = E / (1 - nu^2) as E (G is unchanged).  (Some
//   authors also use nu' = nu/(1 - nu) in Cowper's formula; the caller
//   decides.)
//
// ---------------------------------------------------------------------------
// 4. Vertically incident SH / P waves in horizontal layers (Haskell 1953,
//    BSSA 43, 17; Thomson 1950, J. Appl. Phys. 21, 89; in the notation of
//    Kramer, "Geotechnical Earthquake Engineering" (1996) sec. 7.2 and of
//    SHAKE, Schnabel, Lysmer & Seed 1972)
// ---------------------------------------------------------------------------
//   1-D wave equation with Rayleigh damping (C = alpha_R M_mass + beta_R K):
//       rho (u_tt + alpha_R u_t) = d/dz ( M (u_z + beta_R u_zt) ),
//   alpha_R = a1 * h, beta_R = a2 * h (a1, a2 are Rayleigh coefficients per
//   unit "h"; set h = 1 to pass alpha_R, beta_R directly).  With time factor
//   e^{i omega t}:
//       M*(omega)   = M (1 + i omega a2 h),
//       rho*(omega) = rho (1 - i a1 h / omega),
//       k* = omega sqrt(rho*/M*)   (Re k* > 0, Im k* <= 0).
//   M = G for SH waves, M = lambda + 2G (constrained modulus) for P waves; the
//   mathematics is identical, the caller stores the appropriate modulus.
//   In layer m (local depth zeta in [0, H_m]):
//       u = E_m e^{+i k_m zeta} + F_m e^{-i k_m zeta}
//   (E_m up-going, F_m down-going for e^{i omega t}).  Free surface: E_1 = F_1,
//   u_surface = 2 E_1.  Continuity of u and M* u_z at each interface, with
//   a_m = (k_m M*_m)/(k_{m+1} M*_{m+1}):
//       E_{m+1} = [E_m (1 + a_m) e^{i k_m H_m} + F_m (1 - a_m) e^{-i k_m H_m}]/2
//       F_{m+1} = [E_m (1 - a_m) e^{i k_m H_m} + F_m (1 + a_m) e^{-i k_m H_m}]/2
//   Conventions (base_reference):
//     outcrop ("2E"): T = u_surface / (2 E_base), the ratio of surface motion to
//                     the motion of the outcropping half-space (twice the
//                     incident up-going wave).  Same material everywhere ->
//                     T = e^{-i k H}: |T| = 1, pure delay H/V.
//     within ("E+F"): T = u_surface / (E_base + F_base), ratio to the actual
//                     motion at the top of the half-space (the "rigid base"
//                     input); one layer -> T = 1 / cos(k* H) exactly.
//   Undamped layer (Vs, H) on a half-space: |T| peaks at
//   f_n = (2n - 1) Vs / (4 H) with peak value Z_base / Z_layer (outcrop).
//   Sign convention: displacement, velocity and acceleration transfer
//   functions are identical (linear system).  For omega < 0 the Hermitian
//   extension conj(T(-omega)) is returned; T(0) = 1.
// ---------------------------------------------------------------------------
#pragma once

#include <array>
#include <complex>
#include <span>

namespace mpsquake::exact {

// ---- 1. wave speeds --------------------------------------------------------
double plane_strain_vp(double lambda, double mu, double rho);
double vs(double mu, double rho);
// Lame constants from (E, nu).
double lame_lambda(double E, double nu);
double shear_modulus(double E, double nu);

// ---- 2. Rayleigh waves -----------------------------------------------------
// c_R / Vs for Poisson ratio nu in (-1, 0.5].  Throws std::invalid_argument.
double rayleigh_speed_ratio(double poisson);
// Same, parameterised by (Vs/Vp)^2 = mu/(lambda+2mu) in [0, 0.75).
double rayleigh_speed_ratio_from_kk2(double vs_over_vp_squared);

struct rayleigh_mode {
  // material and wave
  double lambda = 0, mu = 0, rho = 0;
  double k = 0;   // wavenumber [1/length]
  // derived
  double vp = 0, vs = 0;
  double xi = 0;      // c/Vs (root of the Rayleigh equation)
  double c = 0;       // phase speed
  double omega = 0;   // angular frequency = c k

  // Builds the mode for the given material and wavenumber.
  static rayleigh_mode make(double lambda, double mu, double rho, double k);

  struct amplitude { double U, W; };
  // U(z), W(z) at depth z = -y >= 0 (evaluated from the current xi, k, vp, vs;
  // the formulas extend analytically to z < 0).  W(0) = 1.
  amplitude at_depth(double z) const;
  // (u_x, u_y) at (x, y), y <= 0, at time t (factor cos(omega t)).
  std::array<double, 2> displacement(double x, double y, double t = 0.0) const;
  // Decay exponents q = k sqrt(1 - c^2/Vp^2), s = k sqrt(1 - c^2/Vs^2).
  double q() const;
  double s() const;
};

// ---- 3. cantilever beams ---------------------------------------------------
// Cowper's shear coefficient for a rectangle: 10(1+nu)/(12+11nu).
double shear_coefficient_rectangle(double nu);

// beta_n L of the clamped-free Euler-Bernoulli beam (1 + cos cosh = 0), n >= 1.
double euler_bernoulli_cantilever_betaL(int mode);
// omega_n [rad/s] of a clamped-free Euler-Bernoulli beam, unit width.
double euler_bernoulli_cantilever_omega(int mode, double length, double depth,
                                        double E, double rho);
// omega_n [rad/s] of a clamped-free Timoshenko beam, unit width
// (A = depth, I = depth^3/12).  mode >= 1; frequencies above the cut-off
// sqrt(kappa G A/(rho I)) are handled (second spectrum included).
double timoshenko_cantilever_omega(int mode, double length, double depth,
                                   double E, double G, double rho,
                                   double kappa);
// Cut-off angular frequency sqrt(kappa G A / (rho I)) = sqrt(12 kappa G/(rho h^2)).
double timoshenko_cutoff_omega(double depth, double G, double rho,
                               double kappa);
// The (real) characteristic determinant as a function of the dimensionless
// b = omega L^2 sqrt(rho A/(E I)); exposed for tests.
double timoshenko_cantilever_determinant(double b, double r2, double s2);

// ---- 4. layered soil transfer function -------------------------------------
struct layer {
  double thickness;   // H [length]
  double rho;         // density
  double modulus;     // G (SH) or lambda + 2G (P)
  double h  = 0.0;    // damping multiplier (see header comment)
  double a1 = 0.0;    // mass-proportional Rayleigh coefficient (x h) [1/s]
  double a2 = 0.0;    // stiffness-proportional Rayleigh coefficient (x h) [s]
};

struct halfspace {
  double rho;
  double modulus;
  double h  = 0.0;
  double a1 = 0.0;
  double a2 = 0.0;
};

enum class base_reference {
  outcrop,   // T = u_surface / (2 E_base)       ("2E")
  within     // T = u_surface / (E_base + F_base) ("E+F")
};

// Complex modulus, omega^2 * complex density and wavenumber of a layer.
std::complex<double> complex_modulus(double modulus, double h, double a2,
                                     double omega);
std::complex<double> complex_wavenumber(double rho, double modulus, double h,
                                        double a1, double a2, double omega);

// Surface / base transfer function for vertically incident waves.
std::complex<double> layered_transfer(double omega,
                                      std::span<const layer> layers,
                                      const halfspace& base,
                                      base_reference ref =
                                          base_reference::outcrop);

}  // namespace mpsquake::exact
