// tests/sim/test_motion.cpp: input motions against closed forms and
// independent numerical integrals; accelerogram formats, baseline correction
// and bad input (messages naming the file and the line).
#include <catch2/catch.hpp>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "mpsquake/sim/motion.hpp"

using namespace mpsquake;
using Catch::Matchers::Contains;
namespace fs = std::filesystem;

namespace {

constexpr double pi = std::numbers::pi;

// Composite Simpson integral of f over [a, b] with n (even) panels.
template <class F>
double simpson(F f, double a, double b, int n) {
  const double h = (b - a) / n;
  double sum = f(a) + f(b);
  for (int i = 1; i < n; ++i) sum += (i % 2 ? 4.0 : 2.0) * f(a + i * h);
  return sum * h / 3;
}

double integral_of_acceleration(const motion& m, double a, double b, int n) {
  return simpson([&m](double t) { return m.acceleration(t); }, a, b, n);
}
double integral_of_velocity(const motion& m, double a, double b, int n) {
  return simpson([&m](double t) { return m.velocity(t); }, a, b, n);
}

// The same over a stage of a stepped sine, split where the tapers meet the
// plateau (a or its slope may jump there).
template <class F>
double simpson_stage(F f, double start, double end, double taper, int n) {
  return simpson(f, start, start + taper, n) + simpson(f, start + taper, end - taper, n) +
         simpson(f, end - taper, end, n);
}
double stage_dv(const motion& m, double start, double end, double taper) {
  return simpson_stage([&m](double t) { return m.acceleration(t); }, start, end, taper, 20000);
}
double stage_dd(const motion& m, double start, double end, double taper) {
  return simpson_stage([&m](double t) { return m.velocity(t); }, start, end, taper, 20000);
}

fs::path data_dir() { return fs::path(__FILE__).parent_path() / "data" / "motion"; }

// A scratch directory for files written by a test, removed at the end.
struct scratch_dir {
  fs::path dir;
  scratch_dir() {
    dir = fs::temp_directory_path() / ("mpsquake-test-motion-" + std::to_string(::getpid()));
    fs::create_directories(dir);
  }
  ~scratch_dir() {
    std::error_code ec;
    fs::remove_all(dir, ec);
  }
  std::string write(const std::string& name, const std::string& text) const {
    const fs::path p = dir / name;
    std::ofstream(p, std::ios::binary) << text;
    return p.string();
  }
};

}  // namespace

// ---------------------------------------------------------------------------
// Ricker

TEST_CASE("ricker: velocity is the integral of the acceleration", "[motion][ricker]") {
  const auto m = make_ricker(2.0, 4.0, 0.5);
  // e'(0) = A (0 - t0) exp(-(pi fc t0)^2) = -1 * exp(-39.5): negligible.
  CHECK(std::abs(m->velocity(0.0)) < 1e-15);
  CHECK(m->velocity(-0.1) == 0.0);
  CHECK(m->acceleration(-0.1) == 0.0);
  CHECK(m->acceleration(0.5) == Approx(2.0));
  for (double t : {0.2, 0.4, 0.45, 0.5, 0.55, 0.6, 0.8, 1.2}) {
    INFO("t = " << t);
    const double v_num = integral_of_acceleration(*m, 0.0, t, 2000);
    CHECK(m->velocity(t) == Approx(v_num).margin(1e-10));
  }
  // The peak velocity A / (pi fc sqrt(2e)) is reached at s = -1/sqrt(2).
  const double t_peak = 0.5 - 1.0 / (pi * 4.0 * std::sqrt(2.0));
  CHECK(std::abs(m->velocity(t_peak)) ==
        Approx(2.0 / (pi * 4.0 * std::sqrt(2.0 * std::numbers::e))));
  CHECK(std::abs(m->velocity(m->duration())) < 1e-9);
  CHECK(m->describe() == "ricker A=2 m/s2 fc=4 Hz t0=0.5 s");
}

TEST_CASE("ricker: the wave-slope input starts at rest", "[motion][ricker]") {
  // wave-slope.md: A = 1 m/s2, fc = 4 Hz, t0 = 0.5 s; e'(0) is 0 to 1e-10.
  const auto m = make_ricker(1.0, 4.0, 0.5);
  CHECK(std::abs(m->velocity(0.0)) < 1e-10);
  CHECK(std::abs(m->acceleration(0.0)) < 1e-10);
  CHECK(m->duration() > 0.8);
  CHECK(m->duration() < 3.0);
  CHECK_THROWS_AS(make_ricker(1.0, 0.0, 0.5), std::invalid_argument);
}

// ---------------------------------------------------------------------------
// Stepped sinusoid

TEST_CASE("stepped sine: velocity and displacement return to 0 after every stage",
          "[motion][stepped]") {
  // The centrifuge case at prototype scale: 2 Hz, 10-cycle stages with 2-cycle
  // tapers, 2 s rests (amplitude-0 stages of 4 cycles), 100..300 gal.
  const double f = 2.0, w = 2 * pi * f, t_start = 0.5;
  const std::vector<sine_stage> stages = {{1.0, 10}, {0, 4}, {2.0, 10}, {0, 4}, {3.0, 10}};
  const auto m = make_stepped_sine(f, stages, 2.0, t_start);
  REQUIRE(m->duration() == Approx(t_start + 38 / f));

  double start = t_start;
  for (std::size_t k = 0; k < stages.size(); ++k) {
    const double A = stages[k].amplitude, end = start + stages[k].cycles / f;
    INFO("stage " << k + 1 << " [" << start << ", " << end << "] s");
    if (A == 0) {
      CHECK(m->acceleration(0.5 * (start + end)) == 0.0);
      CHECK(m->velocity(0.5 * (start + end)) == 0.0);
      start = end;
      continue;
    }
    const double v_peak = A / w, d_peak = A / (w * w);
    // The velocity is the integral of the acceleration (checked independently
    // of the closed form) and ends at 0.
    const double dv = stage_dv(*m, start, end, 2.0 / f);
    CHECK(std::abs(dv) < 1e-9 * v_peak);
    CHECK(std::abs(m->velocity(end - 1e-9)) < 1e-6 * v_peak);
    for (double frac : {0.05, 0.13, 0.3, 0.5, 0.77, 0.95}) {
      const double t = start + frac * (end - start);
      CHECK(m->velocity(t) == Approx(integral_of_acceleration(*m, start, t, 20000))
                                  .margin(1e-9 * v_peak));
    }
    // The displacement (integral of the velocity) ends at 0 too.
    const double d_end = stage_dd(*m, start, end, 2.0 / f);
    CHECK(std::abs(d_end) < 1e-9 * d_peak);
    // ...while it is of order d_peak inside the stage (not trivially 0).
    const double d_mid = integral_of_velocity(*m, start, start + 2.75 / f, 4000);
    CHECK(std::abs(d_mid) == Approx(d_peak).epsilon(1e-6));
    // Peak acceleration: exactly A on the plateau, 1.0002 A in 2-cycle tapers.
    CHECK(m->acceleration(start + 2.25 / f) == Approx(A).epsilon(1e-12));
    CHECK(m->acceleration(start + 5.75 / f) == Approx(-A).epsilon(1e-12));
    double a_max = 0;
    for (int i = 0; i <= 20000; ++i)
      a_max = std::max(a_max, std::abs(m->acceleration(start + (end - start) * i / 20000.0)));
    CHECK(a_max >= A * (1 - 1e-9));
    CHECK(a_max <= 1.001 * A);
    start = end;
  }
  CHECK(m->acceleration(0.4) == 0.0);
  CHECK(m->velocity(0.4) == 0.0);
  CHECK(m->velocity(m->duration() + 1.0) == 0.0);
  CHECK_THAT(m->describe(), Contains("f=2 Hz") && Contains("1x10,0x4,2x10,0x4,3x10"));
}

TEST_CASE("stepped sine: non-integer cycle counts still end at rest", "[motion][stepped]") {
  const double f = 1.7, w = 2 * pi * f;
  const auto m = make_stepped_sine(f, {{0.6, 7.3}, {1.1, 3.0}}, 1.3);
  const double ends[] = {7.3 / f, 10.3 / f};
  double start = 0;
  for (int k = 0; k < 2; ++k) {
    const double A = k == 0 ? 0.6 : 1.1;
    INFO("stage " << k + 1);
    CHECK(std::abs(stage_dv(*m, start, ends[k], 1.3 / f)) < 1e-9 * A / w);
    CHECK(std::abs(stage_dd(*m, start, ends[k], 1.3 / f)) < 1e-9 * A / (w * w));
    start = ends[k];
  }
  CHECK_THROWS_AS(make_stepped_sine(2.0, {{1.0, 3.0}}, 2.0), std::invalid_argument);
  CHECK_THROWS_AS(make_stepped_sine(2.0, {{1.0, 10.0}}, 0.0), std::invalid_argument);
  CHECK_THROWS_AS(make_stepped_sine(2.0, {}, 1.0), std::invalid_argument);
}

// ---------------------------------------------------------------------------
// Accelerograms

TEST_CASE("accelerogram: two-column and AT2 files of one record give one motion",
          "[motion][accelerogram]") {
  const std::string at2 = (data_dir() / "rec.at2").string();
  const std::string old_at2 = (data_dir() / "rec_old.at2").string();
  const std::string cols = (data_dir() / "rec_columns.txt").string();
  accelerogram_options in_g;
  in_g.units_to_si = 9.81;

  for (bool baseline : {false, true}) {
    INFO("baseline correction " << baseline);
    accelerogram_options o_at2, o_cols = in_g;
    o_at2.baseline_correction = o_cols.baseline_correction = baseline;
    const auto a = read_accelerogram(at2, o_at2);
    const auto b = read_accelerogram(old_at2, o_at2);
    const auto c = read_accelerogram(cols, o_cols);
    CHECK_THAT(a->describe(), Contains("PEER AT2") && Contains("n=40"));
    CHECK_THAT(c->describe(), Contains("columns") && Contains("n=40"));
    CHECK(a->duration() == Approx(0.39));
    CHECK(c->duration() == Approx(0.39));
    CHECK(b->duration() == a->duration());
    for (double t = -0.02; t < 0.45; t += 0.00337) {
      INFO("t = " << t);
      CHECK(b->acceleration(t) == a->acceleration(t));
      CHECK(b->velocity(t) == a->velocity(t));
      CHECK(c->acceleration(t) == Approx(a->acceleration(t)).margin(1e-12));
      CHECK(c->velocity(t) == Approx(a->velocity(t)).margin(1e-12));
    }
  }
  // Units: the first samples are .4000000E-02 g and .3998610E-01 g at 9.81 m/s2 per g.
  accelerogram_options raw;
  raw.baseline_correction = false;
  const auto a = read_accelerogram(at2, raw);
  CHECK(a->acceleration(0.0) == Approx(0.004 * 9.81).epsilon(1e-12));
  CHECK(a->acceleration(0.01) == Approx(0.0399861 * 9.81).epsilon(1e-12));
  CHECK(a->acceleration(0.005) == Approx(0.5 * (0.004 + 0.0399861) * 9.81).epsilon(1e-12));
  raw.scale = 2.0;
  CHECK(read_accelerogram(at2, raw)->acceleration(0.01) == Approx(2 * 0.0399861 * 9.81));
  // The same file forced to the wrong format fails at its first data line.
  accelerogram_options forced;
  forced.format = accelerogram_format::columns;
  CHECK_THROWS_WITH(read_accelerogram(at2, forced),
                    Contains("rec.at2:1: expected two numbers (time, acceleration), got 'PEER NGA"));
}

TEST_CASE("accelerogram: velocity is the exact integral of the interpolated acceleration",
          "[motion][accelerogram]") {
  accelerogram_options raw;
  raw.baseline_correction = false;
  scratch_dir tmp;
  // Starts at t = 0.2 s with a jump, non-uniform steps.
  const auto m = read_accelerogram(
      tmp.write("steps.txt", "0.2 1.0\n0.25 3.0\n0.4 -2.0\n0.41 0.5\n0.7 0.25\n"), raw);
  CHECK(m->acceleration(0.1) == 0.0);
  CHECK(m->velocity(0.1) == 0.0);
  CHECK(m->velocity(0.2) == 0.0);
  CHECK(m->acceleration(0.2) == 1.0);
  CHECK(m->acceleration(0.325) == Approx(0.5));
  CHECK(m->acceleration(0.8) == 0.0);
  // Trapezoid sums at the samples.
  const double v_041 = 0.05 * 2.0 + 0.15 * 0.5 + 0.01 * -0.75;
  CHECK(m->velocity(0.41) == Approx(v_041).epsilon(1e-12));
  const double v_end = v_041 + 0.29 * 0.375;
  CHECK(m->velocity(0.7) == Approx(v_end).epsilon(1e-12));
  CHECK(m->velocity(5.0) == Approx(v_end).epsilon(1e-12));
  CHECK(m->duration() == 0.7);
  // Between samples: Simpson per interval is exact for the piecewise-linear a.
  const double knots[] = {0.2, 0.25, 0.4, 0.41, 0.7};
  for (double t : {0.21, 0.3, 0.333, 0.405, 0.5, 0.69}) {
    INFO("t = " << t);
    double v = 0, a = 0.2;
    for (double k : knots) {
      if (k <= a) continue;
      const double b = std::min(k, t);
      v += integral_of_acceleration(*m, a, b, 2);
      a = b;
      if (b >= t) break;
    }
    CHECK(m->velocity(t) == Approx(v).epsilon(1e-12));
  }
}

TEST_CASE("accelerogram: baseline correction removes a constant acceleration offset",
          "[motion][accelerogram]") {
  // a = A cos(w t) + c (+ e t) over 6 whole cycles, non-uniform steps: the true
  // motion (without c, e) has v = (A/w) sin(w t) and d = (A/w^2)(1 - cos(w t)),
  // both 0 at the end; the offset alone drifts the velocity by c t (0.3 m/s at
  // 3 s, about 4 times the peak velocity). The linear acceleration drift e t
  // (a quadratic velocity drift) is removed as well.
  const double e = GENERATE(0.0, 0.05);
  INFO("acceleration drift slope e = " << e);
  const double A = 1.5, f = 2.0, w = 2 * pi * f, c = 0.1, T = 3.0;
  std::ostringstream text;
  text << std::setprecision(17) << "# cosine with offset\n";
  std::vector<double> times;
  for (double t = 0; t < T - 1e-9; t += (times.size() % 2 ? 0.003 : 0.002)) times.push_back(t);
  times.push_back(T);
  for (double t : times) text << t << "\t" << A * std::cos(w * t) + c + e * t << "\n";
  scratch_dir tmp;
  const std::string path = tmp.write("offset.txt", text.str());

  accelerogram_options raw;
  raw.baseline_correction = false;
  const auto drifting = read_accelerogram(path, raw);
  CHECK(drifting->velocity(T) == Approx(c * T + e * T * T / 2).epsilon(1e-3));

  const auto m = read_accelerogram(path);
  const double v_peak = A / w, d_peak = A / (w * w);
  CHECK(std::abs(m->velocity(T)) < 1e-12 * v_peak);
  CHECK(std::abs(m->velocity(T + 1)) < 1e-12 * v_peak);
  CHECK(std::abs(integral_of_velocity(*m, 0, T, 60000)) < 1e-6 * d_peak);
  double v_err = 0, a_err = 0;
  for (double t = 0; t <= T; t += 0.0101) {
    v_err = std::max(v_err, std::abs(m->velocity(t) - v_peak * std::sin(w * t)));
    a_err = std::max(a_err, std::abs(m->acceleration(t) - A * std::cos(w * t)));
  }
  CHECK(v_err < 2e-3 * v_peak);  // the linear interpolation of the cosine, not the offset
  CHECK(a_err < 1e-3 * A);  // chord error A (w h)^2 / 8 = 2.7e-4 A of a cosine sampled at <= 3 ms
  CHECK_THAT(m->describe(), Contains("baseline=end v,d=0"));
}

TEST_CASE("accelerogram: bad input names the file, the line and what was expected",
          "[motion][accelerogram][errors]") {
  scratch_dir tmp;
  auto read = [&tmp](const std::string& name, const std::string& text,
                     accelerogram_format format = accelerogram_format::automatic) {
    accelerogram_options o;
    o.format = format;
    return read_accelerogram(tmp.write(name, text), o);
  };
  const std::string missing = (tmp.dir / "no-such-record.txt").string();
  CHECK_THROWS_WITH(read_accelerogram(missing),
                    Contains(missing) && Contains("cannot open"));
  CHECK_THROWS_AS(read_accelerogram(missing), std::runtime_error);
  CHECK_THROWS_WITH(read_accelerogram(tmp.dir.string()), Contains("is a directory"));

  // Two columns.
  CHECK_THROWS_WITH(read("rec.txt", "# t a\n0 0\n0.01 0.1\n0.02 0.2\n\n0.03 abc\n"),
                    Contains("rec.txt:6: expected two numbers (time, acceleration), got "
                             "'0.03 abc'"));
  CHECK_THROWS_WITH(read("three.txt", "0 0\n0.01 0.1 7\n"),
                    Contains("three.txt:2: expected two numbers (time, acceleration)") &&
                        Contains("'0.01 0.1 7'"));
  CHECK_THROWS_WITH(read("one.txt", "0 0\n0.01\n"), Contains("one.txt:2: expected two numbers"));
  CHECK_THROWS_WITH(read("empty.txt", "# nothing\n\n# here\n"),
                    Contains("empty.txt:3: empty record"));
  CHECK_THROWS_WITH(read("zero.txt", ""), Contains("zero.txt:1: empty record"));
  CHECK_THROWS_WITH(read("single.txt", "# one sample\n0 1\n"),
                    Contains("single.txt:2: expected at least two samples"));
  CHECK_THROWS_WITH(read("order.txt", "0 0\n0.01 1\n# c\n0.01 2\n"),
                    Contains("order.txt:4: expected strictly increasing time") &&
                        Contains("(line 2)"));
  CHECK_THROWS_WITH(read("back.txt", "0 0\n0.02 1\n0.01 2\n"),
                    Contains("back.txt:3: expected strictly increasing time"));
  CHECK_THROWS_WITH(read("neg.txt", "-0.01 0\n0 1\n"), Contains("neg.txt:1: expected time >= 0"));
  CHECK_THROWS_WITH(read("nan.txt", "0 0\n0.01 nan\n"),
                    Contains("nan.txt:2: expected finite numbers") && Contains("'0.01 nan'"));
  CHECK_THROWS_WITH(read("inf.txt", "0 0\n0.01 0\n0.02 1e999\n"),
                    Contains("inf.txt:3: expected finite numbers"));
  CHECK_THROWS_WITH(read("inft.txt", "0 0\ninf 0\n"), Contains("inft.txt:2: expected finite"));

  // PEER AT2.
  const std::string head =
      "PEER NGA STRONG MOTION DATABASE RECORD\nTEST\nACCELERATION TIME HISTORY IN UNITS OF G\n";
  CHECK_THROWS_WITH(read("short.at2", head + "NPTS=    12, DT=   .0100 SEC\n"
                                             ".1 .2 .3 .4 .5\n.6 .7 .8 .9 1.0\n"),
                    Contains("short.at2:6: expected NPTS=12 (line 4) values, the file ends "
                             "after 10"));
  CHECK_THROWS_WITH(read("long.at2", head + "NPTS=     6, DT=   .0100 SEC\n"
                                            ".1 .2 .3 .4 .5\n.6 .7\n"),
                    Contains("long.at2:6: expected NPTS=6 (line 4) values, found more: '.7'"));
  CHECK_THROWS_WITH(read("word.at2", head + "NPTS=     6, DT=   .0100 SEC\n.1 .2 .3\n.4 abc .6\n"),
                    Contains("word.at2:6: expected numbers (acceleration in g), got 'abc'"));
  CHECK_THROWS_WITH(read("glued.at2", head + "NPTS=     3, DT=   .0100 SEC\n.1 .2.3\n"),
                    Contains("glued.at2:5: expected numbers (acceleration in g), got '.2.3'"));
  CHECK_THROWS_WITH(read("nan.at2", head + "NPTS=     3, DT=   .0100 SEC\n.1 NaN .3\n"),
                    Contains("nan.at2:5: expected finite accelerations (g), got 'NaN'"));
  CHECK_THROWS_WITH(read("npts0.at2", head + "NPTS=     0, DT=   .0100 SEC\n"),
                    Contains("npts0.at2:4: expected NPTS >= 2 and a finite DT > 0"));
  CHECK_THROWS_WITH(read("dt0.at2", head + "NPTS=     2, DT=   0.0 SEC\n.1 .2\n"),
                    Contains("dt0.at2:4: expected NPTS >= 2 and a finite DT > 0"));
  CHECK_THROWS_WITH(read("nohdr.at2", head + "SAMPLES 3 STEP .01\n.1 .2 .3\n",
                         accelerogram_format::peer_at2),
                    Contains("nohdr.at2:4: expected the PEER AT2 header with NPTS and DT") &&
                        Contains("'SAMPLES 3 STEP .01'"));
  CHECK_THROWS_WITH(read("tiny.at2", "PEER\nX\n", accelerogram_format::peer_at2),
                    Contains("tiny.at2:2: expected 4 header lines"));
  // Automatic detection: without a recognisable line 4 the text header is bad column input.
  CHECK_THROWS_WITH(read("auto.at2", head + "SAMPLES 3 STEP .01\n.1 .2 .3\n"),
                    Contains("auto.at2:1: expected two numbers (time, acceleration) or a PEER "
                             "AT2 header"));
  // The older header; a two-column file whose line 4 looks like "5000 0.005" stays columns.
  CHECK(read("old.at2", head + "  3   .01000   NPTS, DT\n.1 .2 .3\n")->duration() ==
        Approx(0.02));
  const auto cols = read("cols4.txt", "0 1\n0.5 2\n1 3\n5 0.005\n", accelerogram_format::automatic);
  CHECK(cols->duration() == 5.0);
  CHECK_THAT(cols->describe(), Contains("columns"));
}

// ---------------------------------------------------------------------------
// Displacement: the integral of the velocity from 0 (every motion)

namespace {

// Central differences of the displacement against the velocity at the points
// ts: (d(t + h) - d(t - h)) / 2h = v(t) + O(h^2 d''') with round-off
// O(eps d / h); `tol` is absolute.
void check_derivative(const motion& m, std::initializer_list<double> ts, double h, double tol) {
  for (double t : ts) {
    INFO("t = " << t);
    const double fd = (m.displacement(t + h) - m.displacement(t - h)) / (2 * h);
    CHECK(fd == Approx(m.velocity(t)).margin(tol));
  }
}

}  // namespace

TEST_CASE("ricker: displacement is the closed-form integral of the velocity",
          "[motion][ricker][displacement]") {
  const double A = 2.0, fc = 4.0, t0 = 0.5, b = pi * fc;
  const auto m = make_ricker(A, fc, t0);
  CHECK(m->displacement(-0.1) == 0.0);
  CHECK(m->displacement(0.0) == 0.0);
  const double dip = A / (2 * b * b);  // the Gaussian's depth
  // finite differences give the velocity (peak velocity 0.0723 m/s)
  check_derivative(*m, {0.1, 0.3, 0.42, 0.5, 0.55, 0.7, 1.1}, 1e-5, 1e-9);
  // Simpson of the velocity from 0, independently of the closed form
  for (double t : {0.2, 0.45, 0.5, 0.6, 0.9, 1.5}) {
    INFO("t = " << t);
    CHECK(m->displacement(t) == Approx(integral_of_velocity(*m, 0.0, t, 4000)).margin(1e-12));
  }
  // the dip at t0; afterwards it ends near, but not exactly at, 0:
  // A exp(-(pi fc t0)^2) / (2 (pi fc)^2) (a = 0 before t = 0)
  CHECK(m->displacement(t0) == Approx(dip * (std::exp(-b * b * t0 * t0) - 1)).epsilon(1e-14));
  const double d_end = dip * std::exp(-b * b * t0 * t0);
  CHECK(m->displacement(m->duration() + 5) == Approx(d_end).epsilon(1e-12));
  CHECK(d_end > 0);
  CHECK(d_end < 1e-16 * dip);
  // with t0 = 1 / fc the residual is exp(-pi^2) = 5.2e-5 of the dip
  const auto early = make_ricker(A, fc, 1 / fc);
  CHECK(early->displacement(10.0) / dip == Approx(std::exp(-pi * pi)).epsilon(1e-12));
}

TEST_CASE("stepped sine: displacement is exact, and d = v = 0 at every stage end",
          "[motion][stepped][displacement]") {
  // the centrifuge case's table motion at prototype scale: 2 Hz, 100..700 gal
  // stages of 10 cycles with 2-cycle tapers, each followed by a 2 s rest
  const double f = 2.0, w = 2 * pi * f, taper = 2.0;
  const double t_start = GENERATE(0.0, 0.5);
  INFO("t_start = " << t_start);
  std::vector<sine_stage> stages;
  for (int k = 1; k <= 7; ++k) {
    stages.push_back({k * 1.0, 10});
    stages.push_back({0.0, 4});
  }
  const auto m = make_stepped_sine(f, stages, taper, t_start);
  REQUIRE(m->duration() == Approx(t_start + 49.0));
  double start = t_start;
  for (std::size_t k = 0; k < stages.size(); ++k) {
    const double A = stages[k].amplitude, end = start + stages[k].cycles / f;
    INFO("stage " << k + 1 << " [" << start << ", " << end << "] s, A = " << A);
    if (A != 0) {
      const double v_peak = A / w, d_peak = A / (w * w);
      // finite differences of d give v (and of v give a), inside the tapers
      // and on the plateau
      const double h = 1e-5;
      for (double frac : {0.02, 0.1, 0.17, 0.33, 0.5, 0.71, 0.88, 0.97}) {
        const double t = start + frac * (end - start);
        INFO("t = " << t);
        CHECK((m->displacement(t + h) - m->displacement(t - h)) / (2 * h) ==
              Approx(m->velocity(t)).margin(1e-8 * v_peak));
        CHECK((m->velocity(t + h) - m->velocity(t - h)) / (2 * h) ==
              Approx(m->acceleration(t)).margin(1e-7 * A));
        // and d is the integral of v (Simpson, split at the taper ends)
        const double tt = taper / f;
        double d_num = 0;
        if (t <= start + tt) {
          d_num = integral_of_velocity(*m, start, t, 4000);
        } else if (t <= end - tt) {
          d_num = integral_of_velocity(*m, start, start + tt, 4000) +
                  integral_of_velocity(*m, start + tt, t, 4000);
        } else {
          d_num = integral_of_velocity(*m, start, start + tt, 4000) +
                  integral_of_velocity(*m, start + tt, end - tt, 8000) +
                  integral_of_velocity(*m, end - tt, t, 4000);
        }
        CHECK(m->displacement(t) == Approx(d_num).margin(1e-10 * d_peak));
      }
      // on the plateau d = -(A / w^2) sin(w tau): of order d_peak
      CHECK(m->displacement(start + 2.25 / f) == Approx(-d_peak).epsilon(1e-12));
    }
    // at the stage's end (and start) d and v are 0, to round-off
    for (double t : {start, end, end - 1e-12}) {
      INFO("t = " << t);
      CHECK(std::abs(m->displacement(t)) < 1e-12 * (1 + A) / (w * w));
      CHECK(std::abs(m->velocity(t)) < 1e-12 * (1 + A) / w);
    }
    if (A == 0) {
      CHECK(m->displacement(0.5 * (start + end)) == 0.0);
    }
    start = end;
  }
  CHECK(m->displacement(t_start * 0.5) == 0.0);
  CHECK(m->displacement(m->duration() + 1) == 0.0);
}

TEST_CASE("accelerogram: displacement is the exact integral of the velocity",
          "[motion][accelerogram][displacement]") {
  accelerogram_options raw;
  raw.baseline_correction = false;
  scratch_dir tmp;
  const std::string path =
      tmp.write("steps.txt", "0.2 1.0\n0.25 3.0\n0.4 -2.0\n0.41 0.5\n0.7 0.25\n");
  const auto m = read_accelerogram(path, raw);
  CHECK(m->displacement(0.1) == 0.0);
  CHECK(m->displacement(0.2) == 0.0);
  // Simpson per interval is exact for the piecewise-quadratic velocity
  const double knots[] = {0.2, 0.25, 0.4, 0.41, 0.7};
  for (double t : {0.21, 0.25, 0.3, 0.333, 0.4, 0.405, 0.5, 0.69, 0.7}) {
    INFO("t = " << t);
    double d = 0, a = 0.2;
    for (double k : knots) {
      if (k <= a) continue;
      const double b = std::min(k, t);
      d += integral_of_velocity(*m, a, b, 2);
      a = b;
      if (b >= t) break;
    }
    CHECK(m->displacement(t) == Approx(d).epsilon(1e-12));
  }
  // after the record the velocity stays at v_last: d grows linearly
  const double v_end = m->velocity(0.7), d_end = m->displacement(0.7);
  CHECK(v_end != 0.0);
  CHECK(m->displacement(2.0) == Approx(d_end + 1.3 * v_end).epsilon(1e-12));
  check_derivative(*m, {0.22, 0.3, 0.45, 0.6, 1.0}, 1e-6, 1e-7);

  // with baseline correction (the default) d and v are 0 at the last sample
  // and stay 0 after it, and d is still the integral of the corrected v
  const auto c = read_accelerogram(path);
  const double d_scale = 0.1;  // |d| inside is of order 1e-2 m
  CHECK(std::abs(c->velocity(0.7)) < 1e-14);
  CHECK(std::abs(c->displacement(0.7)) < 1e-14 * d_scale);
  CHECK(std::abs(c->displacement(3.0)) < 1e-14 * d_scale);
  check_derivative(*c, {0.22, 0.3, 0.45, 0.6}, 1e-6, 1e-7);
  CHECK(c->displacement(0.5) == Approx(integral_of_velocity(*c, 0.2, 0.25, 2) +
                                       integral_of_velocity(*c, 0.25, 0.4, 2) +
                                       integral_of_velocity(*c, 0.4, 0.41, 2) +
                                       integral_of_velocity(*c, 0.41, 0.5, 2))
                                    .epsilon(1e-12));
}

TEST_CASE("accelerogram: the corrected displacement of a cosine record", "[motion][accelerogram][displacement]") {
  // a = A cos(w t) + c over 6 cycles: the true displacement (A/w^2)(1 - cos w t)
  const double A = 1.5, f = 2.0, w = 2 * pi * f, c = 0.1, T = 3.0;
  std::ostringstream text;
  text << std::setprecision(17);
  for (int i = 0; i <= 1500; ++i) {
    const double t = T * i / 1500;
    text << t << " " << A * std::cos(w * t) + c << "\n";
  }
  scratch_dir tmp;
  const auto m = read_accelerogram(tmp.write("cos.txt", text.str()));
  const double d_peak = A / (w * w);
  double err = 0;
  for (double t = 0; t <= T; t += 0.0137)
    err = std::max(err, std::abs(m->displacement(t) - d_peak * (1 - std::cos(w * t))));
  CHECK(err < 1e-3 * d_peak);  // sampled at 2 ms: interpolation error only
  CHECK(std::abs(m->displacement(T)) < 1e-12 * d_peak);
}
