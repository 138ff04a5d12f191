// sim/campaign/campaign_cli.cpp: `mpsquake campaign FILE --out DIR`
// (docs/campaigns.md).
#include "campaign_cli.hpp"

#include <cstdio>
#include <cstdlib>
#include <stdexcept>

#include "mpsquake/sim/campaign.hpp"
#include "mpsquake/sim/scene.hpp"
#ifdef MPSQUAKE_MPI
#include "campaign_mpi.hpp"
#endif

namespace mpsquake {

bool launched_by_mpirun() {
#ifdef MPSQUAKE_MPI
  return std::getenv("OMPI_COMM_WORLD_SIZE") || std::getenv("PMI_SIZE") || std::getenv("PMIX_RANK");
#else
  return false;
#endif
}

namespace {

}  // namespace

int campaign_command(const campaign_cli& c, int argc, char** argv) {
  if (c.out.empty()) throw std::runtime_error("--out is empty: give the campaign folder");
  {
    std::error_code ec;
    const auto st = std::filesystem::status(c.out, ec);
    if (std::filesystem::exists(st) && !std::filesystem::is_directory(st))
      throw std::runtime_error("--out " + c.out + ": exists and is not a directory");
  }
  if (c.report && c.file.empty()) {
    const std::size_t n = campaign_report(c.out, c.plot_script);
    std::printf("report: %zu samples in %s/report.csv\n", n, c.out.c_str());
    return 0;
  }
  campaign_spec spec = load_campaign(c.file, c.sets);
  if (c.checkpoint_s >= 0) spec.checkpoint_s = c.checkpoint_s;
  if (c.list) {
    std::printf("%6s  %-32s  %s\n", "sample", "hash", "overrides of the base scene");
    for (const auto& s : spec.expanded) {
      std::string o;
      for (const auto& x : s.overrides) o += " --set '" + x + "'";
      std::printf("%6zu  %s %s\n", s.index, s.hash.c_str(), o.c_str());
    }
    return 0;
  }
  if (!c.only.empty()) {  // a chosen sample (or a few) alone, recorded like any other
    std::vector<campaign_sample> keep;
    for (std::size_t i : c.only) {
      if (i >= spec.expanded.size())
        throw std::runtime_error("--only " + std::to_string(i) + ": expected a sample index below " +
                                 std::to_string(spec.expanded.size()));
      keep.push_back(spec.expanded[i]);
    }
    spec.expanded = keep;
  }
  if (!c.merge.empty()) {
    std::vector<std::filesystem::path> dirs(c.merge.begin(), c.merge.end());
    const std::size_t n = campaign_merge(spec, dirs, c.out);
    std::printf("merged %zu stores into %s/campaign.sqlite: %zu samples\n", dirs.size(), c.out.c_str(), n);
    return 0;
  }
  campaign_options o;
  o.out = c.out;
  o.threads = c.threads;
  o.progress = !c.quiet;
  o.stop = c.stop;
  o.limit = c.limit;
  o.retry_failed = c.retry_failed;
  if (!c.shard.empty()) parse_shard(c.shard, o.shard, o.shards, "--shard ");
  campaign_summary sum;
#ifdef MPSQUAKE_MPI
  if (launched_by_mpirun()) {
    const int rc = run_campaign_mpi(spec, o, argc, argv, sum);
    if (rc >= 0) return rc;  // a worker rank: nothing to print
  } else
#endif
  {
    (void)argc;
    (void)argv;
    sum = run_campaign(spec, o);
  }
  std::printf("campaign %s: %zu samples, %zu finished before, %zu run now (%zu done, %zu unstable, %zu failed), "
              "%.1f s wall, %.3g particle-steps/s%s\n",
              c.file.c_str(), sum.samples, sum.skipped, sum.run, sum.done, sum.unstable, sum.failed, sum.wall_s,
              sum.wall_s > 0 ? sum.particle_steps / sum.wall_s : 0.0,
              sum.stopped ? " (stopped: run the same command again to resume)" : "");
  std::printf("store: %s/campaign.sqlite\n", c.out.c_str());
  if (c.report) campaign_report(c.out, c.plot_script);
  if (sum.stopped) return 130;
  return sum.failed > 0 ? 1 : 0;  // unstable samples are results, failed ones errors
}

}  // namespace mpsquake
