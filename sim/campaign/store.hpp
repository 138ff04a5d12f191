// sim/campaign/store.hpp: the campaign's store, one SQLite database per
// campaign (DIR/campaign.sqlite; docs/campaigns.md, "The store").
//
// Table `samples`: one row per sample, keyed by the content hash of its
// resolved scene, with its design index, status, message, metrics (a
// column each, named as in the campaign file), parameters (a column each),
// wall time and particle-steps. Table `meta`: what the rows depend on
// beside their scenes (the metrics' definitions). Each record is one
// transaction (WAL journal): a killed process leaves every row either as it
// was or as written, never half.
//
// Only the writer opens it: the single process of run_campaign, or rank 0
// of an MPI campaign. Not thread-safe by itself: the caller serialises.
#pragma once
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "mpsquake/sim/campaign.hpp"

struct sqlite3;

namespace mpsquake::detail {

class campaign_store {
 public:
  /// Opens (creates) the store of `spec` at `file`. Refused with a
  /// std::runtime_error giving the reason when the store holds finished
  /// samples that `spec` no longer has or records differently (a metric
  /// changed, a sample's scene changed): the campaign file changed what
  /// finished samples ran. `shard`, `shards`: the samples this run may
  /// hold (all when shards = 1).
  campaign_store(const std::filesystem::path& file, const campaign_spec& spec, int shard = 0, int shards = 1,
                 bool keep_other_rows = false);
  ~campaign_store();
  campaign_store(const campaign_store&) = delete;
  campaign_store& operator=(const campaign_store&) = delete;

  /// Status of every sample in the store, by hash.
  const std::map<std::string, sample_status>& statuses() const noexcept { return status_; }
  /// Marks a sample as started (its row exists from then on).
  void mark_running(const campaign_sample& s, const std::string& host);
  /// Records a sample's result (one transaction).
  void record(const campaign_sample& s, const sample_result& r, const std::string& host);

  const std::filesystem::path& file() const noexcept { return file_; }

 private:
  void exec(const std::string& sql);
  void upsert(const campaign_sample& s, const sample_result* r, const std::string& host);
  std::filesystem::path file_;
  const campaign_spec& spec_;
  sqlite3* db_ = nullptr;
  std::map<std::string, sample_status> status_;
};

/// Quotes an SQL identifier ("name", '"' doubled).
std::string sql_name(const std::string& s);

}  // namespace mpsquake::detail
