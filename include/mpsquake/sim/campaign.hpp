// mpsquake/sim/campaign.hpp: campaigns, thousands of runs of one scene as one
// job (docs/campaigns.md).
//
// A campaign file (TOML) names a base scene, the scene keys to vary (any key
// `--set` accepts), a design (an explicit list, a CSV table, a grid, a seeded
// Latin hypercube or Sobol sequence within bounds), optionally a folder of
// accelerograms as one more axis, and the metrics to record per sample.
// load_campaign validates all of it and expands the design into samples,
// each a list of overrides of the base scene. Every sample's resolved scene
// (the scene after its overrides, every field that decides its bits, and the
// code version) gives it a content hash, the key of its row in the store.
//
// run_campaign runs the samples not done yet in one process: one oneTBB
// arena of `threads` workers, several samples at once, a large sample's
// loops parallel inside the same arena (nested, no thread team per sample,
// no oversubscription). One writer, the store (campaign_store, SQLite),
// records each result in its own transaction. A sample's result does not
// depend on what ran it or when: it is bitwise the same for any thread
// count, any order and any number of MPI ranks (campaign_mpi.hpp).
#pragma once
#include <atomic>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace mpsquake {

struct scene;

// A bad campaign file throws scene_error (mpsquake/sim/scene.hpp): the
// message names the file, the line, the key and what was expected, as for a
// scene ("<file>:<line>:<col>: <key>: expected <what>, got <value>").

/// One varied scene key.
struct campaign_parameter {
  std::string key;            ///< a scene key, as --set takes it ("materials.soil.cohesion_kPa")
  std::string name;           ///< its column in the store and report (default: the key)
  double min = 0, max = 0;    ///< bounds (lhs, sobol; grid with `count`)
  bool log = false;           ///< sample log-uniformly within the bounds (lhs, sobol, grid with count)
  std::vector<std::string> values;  ///< the grid's values (TOML values as text)
  std::size_t count = 0;      ///< grid: values evenly spaced in [min, max] when `values` is empty
};

/// What a sample records (docs/campaigns.md, "Metrics").
struct campaign_metric {
  enum class kind {
    peak_displacement,      ///< max over the run of |u(t) - u(0)| at a receiver (m)
    residual_displacement,  ///< |u(end) - u(0)| at a receiver (m)
    peak_velocity,          ///< max |v| (m/s)
    peak_acceleration,      ///< max |a| (m/s2)
    collapse_stage,         ///< the stage report's collapse stage (0: stood through every stage)
    collapse_time,          ///< end time of the collapse stage (s; NaN when it stood)
    broken_bonds,           ///< bonds broken at the end of the run
    nrmse,                  ///< |a - a_ref| / |a_ref| against a column of a reference CSV
    biaxial_peak,           ///< a biaxial scene's peak deviator q_peak = sigma1 - sigma3 (kPa)
  };
  std::string name;
  kind what = kind::peak_displacement;
  std::string receiver;   ///< receiver metrics
  int component = 2;      ///< 0: x, 1: y, 2: the norm of (x, y)
  std::string quantity = "acceleration";  ///< nrmse: acceleration, velocity or displacement
  std::filesystem::path reference;        ///< nrmse: the CSV (t in the first column)
  std::string column;                     ///< nrmse: its column (header up to " [")
  std::vector<double> ref_t, ref_v;       ///< nrmse: the column as read
  /// True when the metric is known once the collapse criterion is met (the
  /// later stages need not run).
  bool decided_at_collapse() const noexcept;
};

/// One sample: the base scene with `overrides`.
struct campaign_sample {
  std::size_t index = 0;                 ///< position in the design (0-based)
  std::vector<std::string> overrides;    ///< key=value, in order
  std::vector<std::string> values;       ///< the parameters' values (TOML text), as the parameters
  std::string motion;                    ///< the accelerogram file's name ("" without a motion axis)
  std::string hash;                      ///< content hash of the resolved scene (hex, 32 digits)
  std::size_t particles = 0;             ///< estimated (run_estimate), for the order samples start in
  double particle_steps = 0;             ///< estimated
  double memory_bytes = 0;               ///< estimated peak memory of a run
};

struct campaign_spec {
  std::filesystem::path file;        ///< the campaign file
  std::string text;                  ///< its text
  std::filesystem::path scene_file;  ///< the base scene (relative paths: to the campaign file)
  std::vector<std::string> scene_overrides;  ///< [campaign] set = [...]: applied to every sample first
  std::vector<campaign_parameter> parameters;
  std::string design = "grid";       ///< list, csv, grid, lhs, sobol
  std::size_t samples = 0;           ///< lhs, sobol
  std::uint64_t seed = 1;            ///< lhs, sobol (a digital shift)
  std::vector<std::vector<std::string>> rows;  ///< list, csv: one row of values per sample
  std::filesystem::path csv;         ///< csv
  // the motion axis: each file of `motion_folder` as `motion_key`
  std::string motion_key;
  std::filesystem::path motion_folder;
  std::vector<std::string> motion_files;  ///< sorted names
  std::string motion_extra;          ///< inline-table keys added to each motion ("format=\"auto\", ...")
  std::vector<campaign_metric> metrics;
  bool time_series = false;          ///< also write each sample's receivers to series/<hash>.h5
  bool early_stop = true;            ///< stop a sample once every metric is decided
  double checkpoint_s = 300;         ///< wall seconds between checkpoints of a sample (0: none)
  std::vector<campaign_sample> expanded;  ///< the samples (load_campaign fills it)
  /// What a finished sample's row depends on beside its scene: the metrics
  /// and time_series (the store refuses a change of it once samples are done).
  std::string record_signature() const;
};

/// Reads and validates a campaign file, reads the base scene and every
/// sample's resolved scene (each checked like `mpsquake run --set`), and
/// fills `expanded` with the samples and their hashes. `cli_sets` are
/// applied to the base scene before the samples' own overrides.
campaign_spec load_campaign(const std::filesystem::path& file, const std::vector<std::string>& cli_sets = {});

/// Status of a sample in the store.
enum class sample_status { pending, running, done, unstable, failed };
const char* status_name(sample_status s) noexcept;

/// A sample of `spec` from its overrides (the full list, applied to the base
/// scene in order) and its parameters' values: the scene is read (a
/// scene_error names `what`, the sample's description, on a bad one) and
/// the hash and estimates are set. load_campaign makes its samples so; a
/// search (calibration) makes its own.
campaign_sample resolve_sample(const campaign_spec& spec, std::size_t index, std::vector<std::string> overrides,
                               std::vector<std::string> values, const std::string& what);

/// A sample's row as stored.
struct stored_sample {
  sample_status status = sample_status::pending;
  std::string message;
  std::vector<double> metrics;  ///< as spec.metrics (NaN where empty)
  double wall_s = 0, particle_steps = 0;
  bool early_stop = false;
};
/// The rows of DIR/campaign.sqlite by hash (empty when there is no store).
std::map<std::string, stored_sample> read_store(const std::filesystem::path& dir, const campaign_spec& spec);

/// Designs in the unit cube [0, 1)^dims, point-major (n x dims values):
/// a Latin hypercube (each dimension's n strata hit once, the order of the
/// strata and the place in each drawn from a seeded mt19937_64 by integer
/// arithmetic only, so the same on every platform), and the Sobol sequence
/// (Joe-Kuo directions, boost::random::sobol) with a seeded digital shift
/// (seed 0: none, the point 0 first).
std::vector<double> latin_hypercube(std::size_t n, std::size_t dims, std::uint64_t seed);
std::vector<double> sobol_points(std::size_t n, std::size_t dims, std::uint64_t seed);

/// The content hash of a resolved scene: every field that decides its
/// results (not its file name, text or overrides), its motions' records, and
/// the code version. Hex, 32 digits (SHA-256, truncated).
std::string scene_content_hash(const scene& sc);


/// The outcome of one sample.
struct sample_result {
  sample_status status = sample_status::failed;
  std::string message;            ///< unstable: the instability message; failed: the error
  std::vector<double> metrics;    ///< as campaign_spec::metrics (NaN where not known)
  double wall_s = 0;
  double particle_steps = 0;      ///< particle-steps run (the static stage included)
  std::uint64_t steps = 0;        ///< steps of the run loop
  double t_end = 0;               ///< simulated time reached (s)
  bool early_stop = false;        ///< stopped once every metric was decided
  bool resumed = false;           ///< continued from a checkpoint
  std::string series;             ///< the time-series file's name in DIR/series ("" none)
};

/// Runs one sample to its result, never throwing for the sample's own
/// faults (an unstable or failed sample is a result). `dir` is the
/// campaign folder: checkpoints in dir/checkpoints, series in dir/series.
/// The loops run through `ex` (not owned; nullptr: serially). `running`
/// (optional) counts the particle-steps of the run loop as they are made,
/// for the campaign's progress line: what the sample added is taken off
/// again when it returns.
class executor;
sample_result run_sample(const campaign_spec& spec, const campaign_sample& s, const std::filesystem::path& dir,
                         executor* ex, const std::atomic<bool>* stop, std::atomic<double>* running = nullptr);

struct campaign_options {
  std::filesystem::path out;       ///< the campaign folder: campaign.sqlite, series/, checkpoints/
  unsigned threads = 0;            ///< workers of the one arena (0: all cores)
  bool progress = true;            ///< progress lines on stderr
  double progress_interval = 5;    ///< s
  bool banner = true;              ///< with progress: the opening line (samples, store)
  std::string progress_label = "campaign";  ///< the progress lines' first word
  const std::atomic<bool>* stop = nullptr;  ///< set: stop (checkpoint running samples) and return
  int shard = 0, shards = 1;       ///< run only the samples with index % shards == shard
  std::size_t limit = 0;           ///< run at most this many samples now (0: all), for tests
  bool retry_failed = false;       ///< run failed samples again (else they stay recorded as failed)
  std::string host;                ///< recorded with each row ("": this machine's name)
  /// Keep finished rows of samples `spec` does not have instead of refusing
  /// the store (a search's store: its earlier evaluations are a cache).
  bool keep_other_rows = false;
};

struct campaign_summary {
  std::size_t samples = 0, done = 0, unstable = 0, failed = 0, skipped = 0, run = 0;
  double wall_s = 0, particle_steps = 0;
  bool stopped = false;
};

/// Runs the samples of `spec` not done yet (resuming), one process.
campaign_summary run_campaign(const campaign_spec& spec, const campaign_options& opt);

/// Writes DIR/report.csv (one line per sample of the store) and, through
/// scripts/plot_campaign.py (`plot_script`; empty: no plots), the PNGs of
/// each metric against each parameter. Returns the number of rows.
std::size_t campaign_report(const std::filesystem::path& dir, const std::filesystem::path& plot_script);

/// Merges the stores of shards (DIR/campaign.sqlite of `--shard k/N` runs of
/// the same campaign) into `out`'s: refused when they are of different
/// campaigns; a sample in several is kept once (a done row over any other).
std::size_t campaign_merge(const campaign_spec& spec, const std::vector<std::filesystem::path>& shards,
                           const std::filesystem::path& out);

/// Reads "k/N" (1 <= k <= N <= 100000) into shard = k - 1 and shards = N;
/// a std::invalid_argument naming `what` (the option) and the text otherwise.
void parse_shard(const std::string& text, int& shard, int& shards, const std::string& what = "shard ");

/// Samples with index % shards == shard (the samples of `--shard k/N`, k = shard + 1).
bool in_shard(const campaign_sample& s, int shard, int shards) noexcept;

}  // namespace mpsquake
