// mpsquake/sim/calibration.hpp: calibration, the search for scene values
// that meet a target (docs/calibration.md).
//
// A calibration file (TOML) names the base scene, the unknowns (scene keys
// with bounds), the target and the search:
//   - a collapse stage k (the slope stands through stage k - 1 and
//     collapses in stage k): one unknown whose larger values make the
//     slope stronger (a cohesion, a friction angle). The collapse stage is
//     then a non-decreasing step function of it, and the values that give
//     stage k are an interval [lower, upper). A bracketing search (k-section
//     in log space, `threads` candidates at once) finds both ends;
//   - a metric to match a value (one unknown, monotone: the same bracketing
//     search on the sign of metric - value; several unknowns: NLopt's
//     derivative-free BOBYQA on the squared relative misfit);
//   - a metric to minimise (an NRMSE against a reference CSV): NLopt.
//   - a macro strength (c', phi') of a biaxial scene: each point is the
//     scene run at every confining pressure of the target (one sample
//     each, all at once), the Mohr-Coulomb envelope fitted to their peak
//     deviators (fit_mohr_coulomb), and the misfit the RMS relative
//     difference between those peaks and the target envelope's at the same
//     confining pressures; NLopt's BOBYQA minimises it.
// An optional coarse stage (`coarse_set`, e.g. a coarser D) brackets first;
// the fine stage at the case's own scene then starts from the coarse
// bracket, widened, and checks it before narrowing it.
//
// Every evaluation is a sample of a campaign (mpsquake/sim/campaign.hpp):
// a row of DIR/campaign.sqlite. The search is deterministic given the
// results, which are deterministic, so a rerun of the same command replays
// it from the store without running anything done and goes on from where
// it stopped.
#pragma once
#include <atomic>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "mpsquake/sim/campaign.hpp"

namespace mpsquake {

struct calibration_unknown {
  std::string key, name;
  double min = 0, max = 0;
  bool log = false;
};

struct calibration_spec {
  std::filesystem::path file;
  std::string text;
  std::filesystem::path scene_file;
  std::vector<std::string> scene_overrides;   ///< [calibration] set: every evaluation
  std::vector<std::string> coarse_overrides;  ///< [calibration] coarse_set: the coarse stage's (empty: none)
  std::vector<calibration_unknown> unknowns;
  enum class target_kind { collapse_stage, match, minimise, macro_strength } target = target_kind::collapse_stage;
  int stage = 0;                 ///< collapse_stage: the stage to collapse in
  campaign_metric metric;        ///< match, minimise: the metric (collapse_stage target: built in)
  double value = 0;              ///< match: the value
  double macro_cohesion_kPa = 0;     ///< macro_strength: the target c'
  double macro_friction_deg = 0;     ///< macro_strength: the target phi'
  std::vector<double> confining_kPa;  ///< macro_strength: the tests' sigma3 (biaxial.confining_kPa)
  double rel_tol = 0.02;         ///< the search stops when brackets are this narrow (relative; log space when log)
  double coarse_rel_tol = 0.1;   ///< the coarse stage's
  double coarse_widen = 1.5;     ///< the fine stage starts from the coarse bracket widened by this factor
  std::size_t max_evaluations = 60;
  /// Candidates per round of a bracketing search (a property of the file,
  /// not of --threads, so that a rerun asks for the same evaluations).
  std::size_t parallel = 2;
  /// Each point evaluated as an ensemble of `ensemble` runs at the unknowns
  /// times 1 + jitter (2 j / (ensemble - 1) - 1), j = 0 .. ensemble - 1, its
  /// metric their median: for a response that is sensitive to small changes
  /// (the collapse stage of a brittle slope), the typical outcome near the
  /// point instead of one draw (1: the point alone).
  std::size_t ensemble = 1;
  double jitter = 0.01;
  double checkpoint_s = 300;

  /// Searched by bracketing (one unknown, a collapse stage or a value to
  /// match): the answer is an interval. Otherwise NLopt.
  bool bracketed() const noexcept {
    return unknowns.size() == 1 && (target == target_kind::collapse_stage || target == target_kind::match);
  }
};

calibration_spec load_calibration(const std::filesystem::path& file, const std::vector<std::string>& cli_sets = {});

struct calibration_options {
  std::filesystem::path out;
  unsigned threads = 0;
  bool progress = true;
  const std::atomic<bool>* stop = nullptr;
};

struct calibration_evaluation {
  std::string stage;        ///< "coarse" or "fine"
  std::vector<double> x;    ///< the unknowns' values
  double metric = 0;        ///< the metric (collapse stage; 0: stood); the ensemble's median;
                            ///< macro_strength: the RMS relative misfit of the peaks
  double macro_cohesion_kPa = NAN, macro_friction_deg = NAN;  ///< macro_strength: the envelope fitted
  std::vector<double> macro_q_kPa;  ///< macro_strength: the peak deviator at each confining pressure (ensemble median)
  std::string members;      ///< the ensemble's metrics, space-separated
  std::string status;       ///< done, unstable, failed
  bool from_store = false;  ///< found done in the store (not run now)
  double wall_s = 0, particle_steps = 0;
  bool early_stop = false;
};

struct calibration_result {
  bool met = false;                   ///< the target is met by `answer`
  std::vector<double> answer;         ///< the unknowns' values found
  /// collapse_stage and one-unknown match: the interval of the unknown that
  /// meets the target, each end known within [end_lo, end_hi] (an end the
  /// bounds do not bracket is the bound, with end_lo = end_hi).
  double lower_lo = 0, lower_hi = 0, upper_lo = 0, upper_hi = 0;
  double misfit = 0;                  ///< match, minimise: at the answer
  std::vector<calibration_evaluation> evaluations;  ///< in the order the search asked for them
  std::size_t run_now = 0;            ///< evaluations run (not from the store)
  double wall_s = 0, particle_steps = 0;
  std::string message;                ///< why the search ended
  bool stopped = false;
};

calibration_result run_calibration(const calibration_spec& spec, const calibration_options& opt);

}  // namespace mpsquake
