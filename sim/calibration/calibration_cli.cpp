// sim/calibration/calibration_cli.cpp: `mpsquake calibrate FILE --out DIR`
// (docs/calibration.md).
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>

#include "../campaign/campaign_cli.hpp"
#include "mpsquake/sim/calibration.hpp"

namespace mpsquake {

namespace {

std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (char ch : s) q += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
  return q + "'";
}

void write_file(const std::filesystem::path& p, const std::string& text) {
  const auto part = p.string() + ".part";
  {
    std::ofstream out(part);
    out << text;
    if (!out.flush()) throw std::runtime_error(part + ": cannot write");
  }
  std::filesystem::rename(part, p);
}

std::string target_text(const calibration_spec& spec) {
  char b[256];
  switch (spec.target) {
    case calibration_spec::target_kind::collapse_stage: return "collapse in stage " + std::to_string(spec.stage);
    case calibration_spec::target_kind::match:
      std::snprintf(b, sizeof b, "metric %s = %.10g", spec.metric.name.c_str(), spec.value);
      return b;
    case calibration_spec::target_kind::minimise: return "minimise " + spec.metric.name;
    case calibration_spec::target_kind::macro_strength: break;
  }
  std::string s3;
  for (double v : spec.confining_kPa) s3 += (s3.empty() ? "" : ", ") + std::to_string(int(std::lround(v)));
  std::snprintf(b, sizeof b, "macro strength c' = %.6g kPa, phi' = %.6g deg (biaxial tests at sigma3 = %s kPa)",
                spec.macro_cohesion_kPa, spec.macro_friction_deg, s3.c_str());
  return b;
}

// the evaluation at the answer (the best one the search saw)
const calibration_evaluation* answer_evaluation(const calibration_result& r) {
  for (const auto& e : r.evaluations)
    if (e.x == r.answer) return &e;
  return nullptr;
}

std::string macro_answer(const calibration_spec& spec, const calibration_result& r) {
  const calibration_evaluation* a = answer_evaluation(r);
  char b[512];
  std::string q;  // the peaks at each confining pressure
  if (a)
    for (double v : a->macro_q_kPa) {
      std::snprintf(b, sizeof b, "%s%.17g", q.empty() ? "" : ", ", v);
      q += b;
    }
  std::snprintf(b, sizeof b,
                "[macro]\n# the Mohr-Coulomb envelope fitted to the biaxial tests at the answer, and the target\n"
                "cohesion_kPa = %.17g\nfriction_deg = %.17g\ntarget_cohesion_kPa = %.17g\ntarget_friction_deg = %.17g\n"
                "# RMS relative difference of the peak deviators from the target envelope's\nmisfit = %.10g\n"
                "# the peak deviators (the ensemble's median at each confining pressure)\nq_peak_kPa = [%s]\n",
                a ? a->macro_cohesion_kPa : NAN, a ? a->macro_friction_deg : NAN, spec.macro_cohesion_kPa,
                spec.macro_friction_deg, a ? a->metric : NAN, q.c_str());
  std::string s = b, s3;
  for (double v : spec.confining_kPa) {
    std::snprintf(b, sizeof b, "%s%.10g", s3.empty() ? "" : ", ", v);
    s3 += b;
  }
  return s + "confining_kPa = [" + s3 + "]\n";
}

}  // namespace

int calibrate_command(const calibrate_cli& c) {
  if (c.out.empty()) throw std::runtime_error("--out is empty: give the calibration folder");
  const calibration_spec spec = load_calibration(c.file, c.sets);
  calibration_options o;
  o.out = c.out;
  o.threads = c.threads;
  o.progress = !c.quiet;
  o.stop = c.stop;
  const bool macro = spec.target == calibration_spec::target_kind::macro_strength;
  if (o.progress)
    std::fprintf(stderr, "calibrate %s: %zu unknown(s), target %s, store %s/campaign.sqlite\n", c.file.c_str(),
                 spec.unknowns.size(), target_text(spec).c_str(), c.out.c_str());
  const calibration_result r = run_calibration(spec, o);

  // the evaluations, in the order the search asked for them
  std::string csv = "n,stage";
  for (const auto& u : spec.unknowns) csv += "," + u.name;
  csv += "," + std::string(macro ? "misfit" : spec.metric.name) + (macro ? ",macro_cohesion_kPa,macro_friction_deg" : "") +
         ",status,from_store,wall_s,particle_steps,early_stop,members\n";
  for (std::size_t i = 0; i < r.evaluations.size(); ++i) {
    const auto& e = r.evaluations[i];
    char b[64];
    csv += std::to_string(i + 1) + "," + e.stage;
    for (double x : e.x) {
      std::snprintf(b, sizeof b, ",%.17g", x);
      csv += b;
    }
    std::snprintf(b, sizeof b, ",%.10g", e.metric);
    csv += b;
    if (macro) {
      std::snprintf(b, sizeof b, ",%.6g,%.6g", e.macro_cohesion_kPa, e.macro_friction_deg);
      csv += b;
    }
    csv += "," + e.status + "," + (e.from_store ? "1" : "0");
    std::snprintf(b, sizeof b, ",%.3f,%.6g,%d,", e.wall_s, e.particle_steps, int(e.early_stop));
    csv += b + e.members + "\n";
  }
  write_file(std::filesystem::path(c.out) / "calibration.csv", csv);

  std::string ans = "# mpsquake calibrate " + c.file + "\n# " + (r.met ? "target met" : "target NOT met") + "; " +
                    r.message + "\n[answer]\n";
  char b[1024];
  for (std::size_t k = 0; k < spec.unknowns.size(); ++k) {
    std::snprintf(b, sizeof b, "\"%s\" = %.17g  # %s\n", spec.unknowns[k].name.c_str(),
                  k < r.answer.size() ? r.answer[k] : NAN, spec.unknowns[k].key.c_str());
    ans += b;
  }
  if (macro) ans += macro_answer(spec, r);
  if (spec.bracketed()) {
    std::snprintf(b, sizeof b,
                  "[interval]\n# the values of %s that meet the target: from the lower end to the upper end;\n"
                  "# each end lies between its two numbers (equal: a bound of the search)\nlower = [%.17g, %.17g]\n"
                  "upper = [%.17g, %.17g]\n",
                  spec.unknowns[0].name.c_str(), r.lower_lo, r.lower_hi, r.upper_lo, r.upper_hi);
    ans += b;
  }
  std::snprintf(b, sizeof b, "[cost]\nevaluations = %zu\nrun_now = %zu\nparticle_steps = %.6g\nwall_s = %.1f\n",
                r.evaluations.size(), r.run_now, r.particle_steps, r.wall_s);
  ans += b;
  write_file(std::filesystem::path(c.out) / "answer.toml", ans);

  std::printf("calibrate %s: %s after %zu evaluations (%zu run now, %.3g particle-steps, %.1f s)%s%s\n", c.file.c_str(),
              r.met ? "target met" : "target NOT met", r.evaluations.size(), r.run_now, r.particle_steps, r.wall_s,
              r.message.empty() ? "" : "; ", r.message.c_str());
  for (std::size_t k = 0; k < spec.unknowns.size(); ++k)
    std::printf("  %s = %.6g\n", spec.unknowns[k].name.c_str(), k < r.answer.size() ? r.answer[k] : NAN);
  if (macro) {
    const calibration_evaluation* a = answer_evaluation(r);
    std::printf("  macro strength there: c' = %.6g kPa, phi' = %.6g deg (target %.6g kPa, %.6g deg), misfit %.4g\n",
                a ? a->macro_cohesion_kPa : NAN, a ? a->macro_friction_deg : NAN, spec.macro_cohesion_kPa,
                spec.macro_friction_deg, a ? a->metric : NAN);
  }
  if (spec.bracketed())
    std::printf("  interval: lower end in [%.6g, %.6g], upper end in [%.6g, %.6g]\n", r.lower_lo, r.lower_hi,
                r.upper_lo, r.upper_hi);
  std::printf("  %s/answer.toml, %s/calibration.csv\n", c.out.c_str(), c.out.c_str());
  if (!c.plot_script.empty() && std::filesystem::exists("/usr/bin/python3")) {
    const std::string cmd = "/usr/bin/python3 " + shell_quote(c.plot_script.string()) + " " + shell_quote(c.out);
    if (std::system(cmd.c_str()) != 0) std::fprintf(stderr, "calibrate: warning: the plot failed (%s)\n", cmd.c_str());
  }
  if (r.stopped) return 130;
  return r.met ? 0 : 1;
}

}  // namespace mpsquake
