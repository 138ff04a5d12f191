// sim/calibration/search.cpp: run_calibration (mpsquake/sim/calibration.hpp).
//
// The bracketing search works on all evaluations of its stage so far: for
// each end of the target interval it takes the largest evaluated value
// below the end and the smallest above it (the collapse stage is
// non-decreasing in the unknown; a non-monotone result is reported), and
// while a bracket is wider than the tolerance it asks for points inside it,
// `parallel` per round, k-secting (in log space for a log unknown). A side
// with no evaluation asks for the bound first; an end the bounds do not
// bracket is the bound. Several unknowns, or a misfit to minimise, go to
// NLopt's BOBYQA (derivative-free, bounded, one evaluation at a time) in the
// unit cube. Every evaluation goes through run_campaign into the one store.
#include <nlopt.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <set>
#include <sstream>

#include "mpsquake/sim/biaxial.hpp"
#include "mpsquake/sim/calibration.hpp"
#include "mpsquake/sim/scene.hpp"

namespace mpsquake {

namespace {

std::string num_text(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.17g", v);
  std::string s = b;
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";
  return s;
}

std::string short_num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.5g", v);
  return b;
}

// The search's runner: turns points into campaign samples, runs the new
// ones (all `parallel` of a round at once), and remembers every evaluation.
class evaluator {
 public:
  evaluator(const calibration_spec& spec, const calibration_options& opt) : spec_(spec), opt_(opt) {
    if (spec.target == calibration_spec::target_kind::collapse_stage) {  // a slope that stood: the strongest
      order_ = [](double m) { return m == 0 ? std::numeric_limits<double>::infinity() : m; };
      unorder_ = [](double m) { return std::isinf(m) ? 0.0 : m; };
    } else {
      order_ = unorder_ = [](double m) { return m; };
    }
    cs_.file = spec.file;
    cs_.text = spec.text;
    cs_.scene_file = spec.scene_file;
    cs_.design = "list";
    for (const auto& u : spec.unknowns) {
      campaign_parameter p;
      p.key = u.key;
      p.name = u.name;
      cs_.parameters.push_back(p);
    }
    if (macro()) {  // each test's sigma3 is a column of the store too
      campaign_parameter p;
      p.key = "biaxial.confining_kPa";
      p.name = "confining_kPa";
      cs_.parameters.push_back(p);
    }
    cs_.metrics = {spec.metric};
    cs_.early_stop = true;
    cs_.checkpoint_s = spec.checkpoint_s;
    stored_ = read_store(opt.out, cs_);
    for (auto& [h, r] : stored_)
      if (r.status == sample_status::done || r.status == sample_status::unstable || r.status == sample_status::failed)
        stored_before_.insert(h);
  }

  /// Evaluates `xs` at `stage` ("coarse" or "fine"): their metric (NaN when
  /// a sample is unstable or failed).
  std::vector<double> run(const std::string& stage, const std::vector<std::vector<double>>& xs) {
    // each point's ensemble: its members at x (1 + jitter (2 j / (n - 1) - 1)), j = 0 .. n - 1
    // (a macro-strength point's members: one biaxial test per confining
    // pressure and ensemble member, member j at sigma3 number j % nc)
    const std::size_t ne = std::max<std::size_t>(1, spec_.ensemble), nc = macro() ? spec_.confining_kPa.size() : 1;
    const std::size_t n = ne * nc;
    std::vector<std::size_t> batch;  // positions in cs_.expanded (which grows), n per point
    for (const auto& x : xs)
      for (std::size_t j = 0; j < n; ++j) {
        const std::size_t je = j / nc;
        const double f = ne == 1 ? 1.0 : 1.0 + spec_.jitter * (2.0 * double(je) / double(ne - 1) - 1.0);
        std::vector<std::string> over = spec_.scene_overrides, values;
        if (stage == "coarse") over.insert(over.end(), spec_.coarse_overrides.begin(), spec_.coarse_overrides.end());
        std::string what = stage;
        for (std::size_t k = 0; k < x.size(); ++k) {
          const auto& u = spec_.unknowns[k];
          values.push_back(num_text(std::clamp(x[k] * f, u.min, u.max)));
          over.push_back(u.key + "=" + values.back());
          what += " " + over.back();
        }
        if (macro()) {
          values.push_back(num_text(spec_.confining_kPa[j % nc]));
          over.push_back("biaxial.confining_kPa=" + values.back());
          what += " " + over.back();
        }
        cs_.expanded.push_back(resolve_sample(cs_, cs_.expanded.size(), over, values, what));
        batch.push_back(cs_.expanded.size() - 1);
      }
    // the store's samples: this batch (the earlier ones are recorded)
    campaign_spec now = cs_;
    now.expanded.clear();
    std::set<std::string> in_batch;  // a member clipped to a bound may repeat another: run it once
    for (std::size_t i : batch)
      if (in_batch.insert(cs_.expanded[i].hash).second) now.expanded.push_back(cs_.expanded[i]);
    campaign_options o;
    o.out = opt_.out;
    o.threads = opt_.threads;
    // a long evaluation (a fine D) shows how far its runs are, every 30 s
    o.progress = opt_.progress;
    o.banner = false;
    o.progress_interval = 30;
    const std::string first = std::to_string(evaluations.size() + 1);
    o.progress_label = "calibrate: " + stage +
                       (xs.size() > 1 ? " evaluations " + first + "-" + std::to_string(evaluations.size() + xs.size())
                                      : " evaluation " + first) + ", runs";
    o.stop = opt_.stop;
    o.keep_other_rows = true;
    bool any_new = false;
    for (std::size_t i : batch) {
      auto it = stored_.find(cs_.expanded[i].hash);
      any_new |= it == stored_.end() || it->second.status == sample_status::running ||
                 it->second.status == sample_status::pending;
    }
    if (any_new) {
      const campaign_summary sum = run_campaign(now, o);
      if (sum.stopped) throw stopped_error();
      stored_ = read_store(opt_.out, cs_);
    }
    std::vector<double> out;
    std::string line;
    for (std::size_t i = 0; i < xs.size(); ++i) {
      calibration_evaluation e;
      e.stage = stage;
      e.x = xs[i];
      e.from_store = true;
      std::vector<double> ms;  // the members' metrics, in the metric's order (macro: all, in member order)
      std::size_t done = 0;
      for (std::size_t j = 0; j < n; ++j) {
        const campaign_sample& s = cs_.expanded[batch[i * n + j]];
        const stored_sample& r = stored_.at(s.hash);
        const double m = r.status == sample_status::done ? r.metrics.at(0) : NAN;
        if (r.status == sample_status::done) ++done;
        if (r.status == sample_status::done || macro()) ms.push_back(order_(m));
        e.members += (j ? " " : "") + (r.status == sample_status::done ? short_num(m) : std::string(status_name(r.status)));
        e.from_store = e.from_store && stored_before_.count(s.hash) > 0;
        e.wall_s += r.wall_s;
        e.particle_steps += r.particle_steps;
        e.early_stop = e.early_stop || r.early_stop;
      }
      if (macro()) {
        macro_misfit(e, ms, nc);
      } else {
        // the median member (the lower middle one of an even count); NaN unless most members finished
        std::sort(ms.begin(), ms.end());
        e.status = 2 * done > n ? "done" : "failed";
        e.metric = e.status == "done" ? unorder_(ms[(ms.size() - 1) / 2]) : NAN;
      }
      evaluations.push_back(e);
      out.push_back(e.metric);
      std::string x;
      for (double v : e.x) x += (x.empty() ? "" : ", ") + short_num(v);
      line += std::string(line.empty() ? "" : "; ") + "(" + x + ") -> " +
              (e.status == "done" ? short_num(e.metric) : e.status) + (n > 1 ? " [" + e.members + "]" : "") +
              (e.from_store ? " (stored)" : "");
    }
    if (opt_.progress) {
      std::string names;
      for (const auto& u : spec_.unknowns) names += (names.empty() ? "" : ", ") + u.name;
      std::fprintf(stderr, "calibrate: %s, evaluation %zu: (%s) = %s [%s]\n", stage.c_str(), evaluations.size(),
                   names.c_str(), line.c_str(), spec_.metric.name.c_str());
    }
    return out;
  }

  struct stopped_error {};
  std::vector<calibration_evaluation> evaluations;

 private:
  bool macro() const { return spec_.target == calibration_spec::target_kind::macro_strength; }

  // A macro-strength point from its tests' peak deviators (kPa, member j
  // at confining pressure j % nc; NaN: not finished): at each confining
  // pressure q is the median of the ensemble's members; the envelope fitted
  // to those q gives c' and phi', and the misfit is the RMS relative
  // difference sqrt(mean(((q_fit - q_target) / q_target)^2)) between the
  // fitted envelope's peaks and the target envelope's at the tests'
  // confining pressures (so the scatter of the tests about their own line,
  // the fit's residual, does not count; where no envelope fits, peaks that
  // fall with sigma3, the tests' q stand for q_fit). NaN unless, at every
  // confining pressure, most members finished.
  void macro_misfit(calibration_evaluation& e, const std::vector<double>& members, std::size_t nc) const {
    e.status = "done";
    e.metric = NAN;
    std::vector<double> q(nc);
    for (std::size_t k = 0; k < nc; ++k) {
      std::vector<double> m;
      for (std::size_t j = k; j < members.size(); j += nc)
        if (!std::isnan(members[j])) m.push_back(members[j]);
      std::sort(m.begin(), m.end());
      if (2 * m.size() <= members.size() / nc) e.status = "failed";
      else q[k] = m[(m.size() - 1) / 2];
    }
    if (e.status != "done") return;
    e.macro_q_kPa = q;
    std::vector<double> s3, qp;
    for (std::size_t k = 0; k < nc; ++k) {
      s3.push_back(1e3 * spec_.confining_kPa[k]);
      qp.push_back(1e3 * q[k]);
    }
    bool fitted = false;
    try {
      const mohr_coulomb_fit f = fit_mohr_coulomb(s3, qp);
      e.macro_cohesion_kPa = f.cohesion / 1e3;
      e.macro_friction_deg = f.friction_deg;
      fitted = true;
    } catch (const std::invalid_argument&) {
    }
    double sum = 0;
    for (std::size_t k = 0; k < nc; ++k) {
      const double qt = mohr_coulomb_q_peak(1e3 * spec_.macro_cohesion_kPa, spec_.macro_friction_deg, s3[k]);
      const double qf = fitted ? mohr_coulomb_q_peak(1e3 * e.macro_cohesion_kPa, e.macro_friction_deg, s3[k]) : qp[k];
      sum += ((qf - qt) / qt) * ((qf - qt) / qt);
    }
    e.metric = std::sqrt(sum / double(nc));
  }


  std::function<double(double)> order_, unorder_;
  const calibration_spec& spec_;
  const calibration_options& opt_;
  campaign_spec cs_;
  std::map<std::string, stored_sample> stored_;
  std::set<std::string> stored_before_;  // finished before this run
};

double to_u(const calibration_unknown& u, double x) { return u.log ? std::log(x) : x; }
// (clamped: exp(log(max)) may round above max)
double from_u(const calibration_unknown& u, double v) { return std::clamp(u.log ? std::exp(v) : v, u.min, u.max); }

// One end of the target interval between the points classified "below" and "above".
struct bracket {
  bool have_lo = false, have_hi = false;
  double lo = 0, hi = 0;  // in u
};

// The bracketing search in one unknown. `side(metric)` classifies an
// evaluation for each end: for end e, true when the evaluation is above it.
struct bracket_search {
  const calibration_spec& spec;
  evaluator& ev;
  std::size_t ends;  // 2: the interval's two ends; 1: a root
  std::function<bool(std::size_t end, double metric)> above;
  std::function<double(double metric)> order;  // the metric's order (collapse: a slope that stood is the largest)
  std::string message;
  std::size_t reversals = 0;

  // For each end: lo, the largest value evaluated below it; hi, the
  // smallest value above lo evaluated above it. For a monotone metric that
  // is the bracket of the end; for one that is not, it brackets the last
  // crossing, and the search still converges (to that crossing).
  std::vector<bracket> brackets(const std::vector<std::pair<double, double>>& pts) const {  // (u, metric)
    std::vector<bracket> b(ends);
    for (std::size_t e = 0; e < ends; ++e) {
      for (auto [u, m] : pts)
        if (!std::isnan(m) && !above(e, m) && (!b[e].have_lo || u > b[e].lo)) b[e].lo = u, b[e].have_lo = true;
      for (auto [u, m] : pts)
        if (!std::isnan(m) && above(e, m) && (!b[e].have_lo || u > b[e].lo) && (!b[e].have_hi || u < b[e].hi))
          b[e].hi = u, b[e].have_hi = true;
    }
    return b;
  }

  /// Runs until every end is bracketed within `tol` (relative, in u's
  /// units: log space for a log unknown) or unbracketed at a bound.
  std::vector<bracket> run(const std::string& stage, double u_min, double u_max, std::vector<double> start,
                           double tol, std::size_t& budget) {
    const calibration_unknown& un = spec.unknowns[0];
    std::vector<std::pair<double, double>> pts;
    const auto eval = [&](std::vector<double> us) {
      std::sort(us.begin(), us.end());
      us.erase(std::unique(us.begin(), us.end()), us.end());
      std::vector<std::vector<double>> xs;
      for (double u : us) xs.push_back({from_u(un, u)});
      const auto m = ev.run(stage, xs);
      for (std::size_t i = 0; i < us.size(); ++i) pts.push_back({us[i], m[i]});
      budget -= std::min(budget, us.size());
    };
    const double width_tol = un.log ? tol : tol * std::max(std::abs(u_min), std::abs(u_max));
    eval(start);
    for (;;) {
      // monotone? the metric must not fall as the unknown rises
      auto sorted = pts;
      std::sort(sorted.begin(), sorted.end());
      reversals = 0;
      std::string first;
      for (std::size_t i = 1; i < sorted.size(); ++i)
        if (!std::isnan(sorted[i].second) && !std::isnan(sorted[i - 1].second) &&
            order(sorted[i].second) < order(sorted[i - 1].second)) {
          if (reversals++ == 0)
            first = num_text(sorted[i - 1].second) + " at " + un.name + " = " + num_text(from_u(un, sorted[i - 1].first)) +
                    " to " + num_text(sorted[i].second) + " at " + num_text(from_u(un, sorted[i].first));
        }
      if (reversals)
        message = "not monotone (" + stage + "): the metric falls " + std::to_string(reversals) +
                  " time(s) as " + un.name + " rises, first from " + first;
      const auto b = brackets(pts);
      std::vector<double> ask;
      const auto evaluated = [&](double u) {
        return std::any_of(pts.begin(), pts.end(), [&](auto& p) { return p.first == u; });
      };
      std::vector<std::pair<double, double>> open;  // brackets to narrow
      for (const auto& e : b) {
        if (!e.have_lo && !evaluated(u_min)) ask.push_back(u_min);
        else if (!e.have_hi && !evaluated(u_max)) ask.push_back(u_max);
        else if (e.have_lo && e.have_hi && e.hi - e.lo > width_tol) open.push_back({e.lo, e.hi});
      }
      std::sort(open.begin(), open.end());
      open.erase(std::unique(open.begin(), open.end()), open.end());
      if (ask.empty() && !open.empty()) {
        // `parallel` points over the open brackets (k-section of each)
        const std::size_t per = std::max<std::size_t>(1, spec.parallel / open.size());
        for (const auto& [lo, hi] : open)
          for (std::size_t j = 1; j <= per; ++j) ask.push_back(lo + (hi - lo) * double(j) / double(per + 1));
      }
      if (ask.empty()) return b;
      if (budget == 0) {
        message = "stopped at max_evaluations before the brackets were narrow enough";
        return b;
      }
      if (ask.size() > budget) ask.resize(budget);
      eval(ask);
    }
  }
};

std::string fmt_interval(const calibration_unknown& u, const bracket& b, double u_min, double u_max) {
  if (!b.have_lo) return "below the bound " + num_text(from_u(u, u_min));
  if (!b.have_hi) return "above the bound " + num_text(from_u(u, u_max));
  char s[96];
  std::snprintf(s, sizeof s, "in [%.6g, %.6g]", from_u(u, b.lo), from_u(u, b.hi));
  return s;
}

void bracketing(const calibration_spec& spec, const calibration_options& opt, evaluator& ev, calibration_result& res) {
  const calibration_unknown& un = spec.unknowns[0];
  const double u_min = to_u(un, un.min), u_max = to_u(un, un.max);
  bracket_search bs{spec, ev, 1, {}, {}, {}, 0};
  if (spec.target == calibration_spec::target_kind::collapse_stage) {
    const double k = spec.stage;
    bs.ends = 2;
    // a slope that stood (stage 0) is stronger than any collapse
    bs.above = [k](std::size_t e, double m) { return m == 0 || (e == 0 ? m >= k : m > k); };
    bs.order = [](double m) { return m == 0 ? std::numeric_limits<double>::infinity() : m; };
  } else {
    const double v = spec.value;
    bs.above = [v](std::size_t, double m) { return m >= v; };
    bs.order = [](double m) { return m; };
  }
  std::size_t budget = spec.max_evaluations;
  std::vector<double> start;
  for (std::size_t j = 0; j < spec.parallel; ++j)  // the bounds and points between them
    start.push_back(u_min + (u_max - u_min) * double(j) / double(std::max<std::size_t>(1, spec.parallel - 1)));
  if (spec.parallel == 1) start = {u_min, u_max};
  std::vector<bracket> b;
  if (!spec.coarse_overrides.empty()) {
    b = bs.run("coarse", u_min, u_max, start, spec.coarse_rel_tol, budget);
    if (opt.progress)
      for (std::size_t e = 0; e < b.size(); ++e)
        std::fprintf(stderr, "calibrate: coarse: %s end %zu %s\n", un.name.c_str(), e + 1,
                     fmt_interval(un, b[e], u_min, u_max).c_str());
    // the fine stage starts from the coarse brackets, widened
    const double w = un.log ? std::log(spec.coarse_widen) : (spec.coarse_widen - 1) * (u_max - u_min) * 0.05;
    start.clear();
    for (const auto& e : b) {
      if (e.have_lo) start.push_back(std::max(u_min, e.lo - w));
      if (e.have_hi) start.push_back(std::min(u_max, e.hi + w));
    }
  }
  b = bs.run("fine", u_min, u_max, start, spec.rel_tol, budget);
  res.message = bs.message;
  if (opt.progress)
    for (std::size_t e = 0; e < b.size(); ++e)
      std::fprintf(stderr, "calibrate: fine: %s end %zu %s\n", un.name.c_str(), e + 1, fmt_interval(un, b[e], u_min, u_max).c_str());
  // an end the evaluations bracket: [lo, hi]; one beyond a bound: that bound
  const auto end_of = [&](const bracket& e, double& lo, double& hi) {
    if (e.have_lo && e.have_hi) {
      lo = from_u(un, e.lo);
      hi = from_u(un, e.hi);
    } else {
      lo = hi = e.have_lo ? un.max : un.min;
    }
  };
  end_of(b[0], res.lower_lo, res.lower_hi);
  if (spec.target == calibration_spec::target_kind::collapse_stage) {
    end_of(b[1], res.upper_lo, res.upper_hi);
    // the answer: of the fine evaluations that gave the stage, the one
    // nearest the middle (in u) of the values known to give it
    // (the values above the lower end's bracket and below the upper end's:
    // every value evaluated there gave the stage)
    const double a = to_u(un, res.lower_hi), z = to_u(un, res.upper_lo), mid = 0.5 * (a + z);
    double best = NAN;
    std::string seen;
    for (const auto& e : ev.evaluations)
      if (e.stage == "fine" && e.metric == spec.stage) {
        seen += (seen.empty() ? "" : ", ") + num_text(e.x[0]);
        const double u = to_u(un, e.x[0]);
        if (u >= a && u <= z && (std::isnan(best) || std::abs(u - mid) < std::abs(to_u(un, best) - mid))) best = e.x[0];
      }
    res.met = !std::isnan(best);
    res.answer = {best};
    if (!res.met)
      res.message += std::string(res.message.empty() ? "" : "; ") +
                     (seen.empty() ? "no evaluation gave stage " + std::to_string(spec.stage)
                                   : "stage " + std::to_string(spec.stage) + " was given by " + un.name + " = " + seen +
                                         ", but not between the ends' brackets (the metric is not monotone there)");
  } else {
    res.upper_lo = res.lower_lo;
    res.upper_hi = res.lower_hi;
    res.met = b[0].have_lo && b[0].have_hi;
    res.answer = {res.met ? from_u(un, 0.5 * (b[0].lo + b[0].hi)) : NAN};
  }
}

struct nlopt_ctx {
  const calibration_spec* spec;
  evaluator* ev;
  double best = std::numeric_limits<double>::infinity();
  std::vector<double> best_x;
};

double objective(unsigned n, const double* z, double*, void* data) {
  auto* c = static_cast<nlopt_ctx*>(data);
  std::vector<double> x(n);
  for (unsigned k = 0; k < n; ++k) {
    const auto& u = c->spec->unknowns[k];
    x[k] = from_u(u, to_u(u, u.min) + z[k] * (to_u(u, u.max) - to_u(u, u.min)));
  }
  const double m = c->ev->run("fine", {x}).at(0);
  double f = std::isnan(m) ? 1e30 : m;
  if (c->spec->target == calibration_spec::target_kind::macro_strength) f = std::isnan(m) ? 1e30 : m * m;
  if (c->spec->target == calibration_spec::target_kind::match) {
    const double scale = c->spec->value != 0 ? std::abs(c->spec->value) : 1.0;
    f = std::isnan(m) ? 1e30 : ((m - c->spec->value) / scale) * ((m - c->spec->value) / scale);
  }
  if (f < c->best) {
    c->best = f;
    c->best_x = x;
  }
  return f;
}

void optimise(const calibration_spec& spec, evaluator& ev, calibration_result& res) {
  const unsigned n = unsigned(spec.unknowns.size());
  nlopt_opt o = nlopt_create(NLOPT_LN_BOBYQA, n);
  std::vector<double> lo(n, 0.0), hi(n, 1.0), z(n, 0.5);
  nlopt_set_lower_bounds(o, lo.data());
  nlopt_set_upper_bounds(o, hi.data());
  nlopt_ctx c{&spec, &ev, std::numeric_limits<double>::infinity(), {}};
  nlopt_set_min_objective(o, objective, &c);
  nlopt_set_xtol_rel(o, spec.rel_tol);
  nlopt_set_maxeval(o, int(spec.max_evaluations));
  double f = 0;
  const nlopt_result r = nlopt_optimize(o, z.data(), &f);
  nlopt_destroy(o);
  res.answer = c.best_x;
  res.misfit = c.best;
  res.met = r > 0 && (spec.target == calibration_spec::target_kind::minimise || c.best < spec.rel_tol * spec.rel_tol);
  res.message = "NLopt BOBYQA: " + std::string(nlopt_result_to_string(r));
}

}  // namespace

calibration_result run_calibration(const calibration_spec& spec, const calibration_options& opt) {
  const auto t0 = std::chrono::steady_clock::now();
  std::filesystem::create_directories(opt.out);
  evaluator ev(spec, opt);
  calibration_result res;
  try {
    if (spec.bracketed()) bracketing(spec, opt, ev, res);
    else optimise(spec, ev, res);
  } catch (const evaluator::stopped_error&) {
    res.stopped = true;
    res.message = "stopped: run the same command again to resume";
  }
  res.evaluations = ev.evaluations;
  for (const auto& e : res.evaluations) {
    if (!e.from_store) ++res.run_now;
    res.particle_steps += e.particle_steps;
  }
  res.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return res;
}

}  // namespace mpsquake
