// sim/campaign/campaign_cli.hpp: `mpsquake campaign` (sim/main.cpp adds the
// subcommand; the work is in sim/campaign/campaign_cli.cpp).
#pragma once
#include <atomic>
#include <filesystem>
#include <string>
#include <vector>

namespace mpsquake {

struct campaign_cli {
  std::string file, out;
  std::vector<std::string> sets, merge;
  std::vector<std::size_t> only;
  std::string shard;  ///< "k/N"
  unsigned threads = 0;
  bool report = false, list = false, quiet = false, retry_failed = false;
  std::size_t limit = 0;
  double checkpoint_s = -1;  ///< < 0: the campaign file's
  std::filesystem::path plot_script;
  const std::atomic<bool>* stop = nullptr;
};

/// Runs the command; returns the exit status (0, 1 when samples failed or
/// went unstable, 130 when stopped). Throws for bad input.
int campaign_command(const campaign_cli& c, int argc, char** argv);

/// True when built with MPI (MPSQUAKE_MPI) and started by mpirun.
bool launched_by_mpirun();

}  // namespace mpsquake

namespace mpsquake {

struct calibrate_cli {
  std::string file, out;
  std::vector<std::string> sets;
  unsigned threads = 0;
  bool quiet = false;
  std::filesystem::path plot_script;
  const std::atomic<bool>* stop = nullptr;
};

/// `mpsquake calibrate FILE --out DIR`: runs the search, prints its progress
/// and answer, writes DIR/calibration.csv, DIR/answer.toml and the plot.
/// Returns 0 when the target is met, 1 when not, 130 when stopped.
int calibrate_command(const calibrate_cli& c);

}  // namespace mpsquake
