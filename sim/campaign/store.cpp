// sim/campaign/store.cpp: the campaign store (sim/campaign/store.hpp).
#include "store.hpp"

#include <sqlite3.h>

#include <chrono>
#include <cmath>
#include <ctime>
#include <set>
#include <stdexcept>

namespace mpsquake::detail {

namespace {

constexpr int store_format = 1;

std::string status_text(sample_status s) { return status_name(s); }

sample_status status_of(const std::string& s) {
  for (auto v : {sample_status::pending, sample_status::running, sample_status::done, sample_status::unstable,
                 sample_status::failed})
    if (s == status_name(v)) return v;
  return sample_status::pending;
}

// a prepared statement, finalised on scope exit
struct stmt {
  sqlite3_stmt* p = nullptr;
  stmt(sqlite3* db, const std::string& sql, const std::filesystem::path& file) {
    if (sqlite3_prepare_v2(db, sql.c_str(), -1, &p, nullptr) != SQLITE_OK)
      throw std::runtime_error(file.string() + ": " + sqlite3_errmsg(db) + " (in: " + sql.substr(0, 80) + ")");
  }
  ~stmt() { sqlite3_finalize(p); }
  stmt(const stmt&) = delete;
  stmt& operator=(const stmt&) = delete;
};

std::string text_col(sqlite3_stmt* s, int i) {
  const unsigned char* t = sqlite3_column_text(s, i);
  return t ? reinterpret_cast<const char*>(t) : "";
}

std::string now_utc() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char b[32];
  std::strftime(b, sizeof b, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return b;
}

struct stored_row {
  std::size_t idx;
  sample_status st;
  std::string overrides;
};

bool finished(sample_status s) {
  return s == sample_status::done || s == sample_status::unstable || s == sample_status::failed;
}

// Refuses a store whose finished samples `spec` would not reproduce: another
// format, other metrics, or a finished sample that is no longer a sample of
// the campaign (unless keep_other_rows).
void refuse_changes(const std::filesystem::path& file, const campaign_spec& spec, std::map<std::string, std::string>& meta,
                    const std::map<std::string, stored_row>& rows, bool keep_other_rows) {
  std::size_t n_finished = 0;
  for (const auto& [h, r] : rows) n_finished += finished(r.st);
  const std::string sig = spec.record_signature();
  if (meta.count("format") && meta["format"] != std::to_string(store_format))
    throw std::runtime_error(file.string() + ": a campaign store of format " + meta["format"] + ", expected " +
                             std::to_string(store_format) + ": use a new --out folder");
  if (meta.count("record") && meta["record"] != sig && n_finished > 0)
    throw std::runtime_error(file.string() + ": refused: its " + std::to_string(n_finished) +
                             " finished samples recorded other metrics than " + spec.file.string() +
                             " asks for now (stored: " + meta["record"] + "; now: " + sig +
                             "): run the changed campaign into a new --out folder");
  // every finished sample must still be a sample of the campaign, with the same scene
  std::map<std::string, const campaign_sample*> now;
  for (const auto& s : spec.expanded) now[s.hash] = &s;
  for (const auto& [h, r] : rows) {
    if (!finished(r.st) || now.count(h) || keep_other_rows) continue;
    std::string what = "sample " + std::to_string(r.idx) + " (" + r.overrides + ")";
    for (const auto& s : spec.expanded)
      if (s.index == r.idx) {
        what += " now resolves to another scene (hash " + s.hash + ", was " + h + ")";
        break;
      }
    throw std::runtime_error(file.string() + ": refused: " + what + ", finished in this store, is not a sample of " +
                             spec.file.string() + " as it is now: the campaign file (or its scene, or a motion "
                             "file) changed what finished samples ran; run it into a new --out folder");
  }
}

}  // namespace

std::string sql_name(const std::string& s) {
  std::string q = "\"";
  for (char ch : s) q += ch == '"' ? std::string("\"\"") : std::string(1, ch);
  return q + "\"";
}

const char* fixed_columns =
    "hash TEXT PRIMARY KEY, idx INTEGER NOT NULL, status TEXT NOT NULL, message TEXT, motion TEXT, "
    "overrides TEXT, particle_steps REAL, steps INTEGER, t_end REAL, early_stop INTEGER, series TEXT, "
    "wall_s REAL, resumed INTEGER, host TEXT, updated TEXT";

campaign_store::campaign_store(const std::filesystem::path& file, const campaign_spec& spec, int shard, int shards,
                               bool keep_other_rows)
    : file_(file), spec_(spec) {
  if (sqlite3_open_v2(file.c_str(), &db_, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE | SQLITE_OPEN_NOMUTEX, nullptr) !=
      SQLITE_OK) {
    const std::string msg = db_ ? sqlite3_errmsg(db_) : "out of memory";
    sqlite3_close(db_);
    db_ = nullptr;
    throw std::runtime_error(file.string() + ": cannot open the campaign store: " + msg);
  }
  try {
    sqlite3_busy_timeout(db_, 10000);
    exec("PRAGMA journal_mode=WAL");
    exec("PRAGMA synchronous=NORMAL");  // with WAL: a killed process loses nothing committed
    exec("CREATE TABLE IF NOT EXISTS meta (key TEXT PRIMARY KEY, value TEXT)");
    std::string cols = fixed_columns;
    for (const auto& p : spec.parameters) cols += ", " + sql_name(p.name);
    for (const auto& m : spec.metrics) cols += ", " + sql_name(m.name) + " REAL";
    exec("CREATE TABLE IF NOT EXISTS samples (" + cols + ")");

    std::map<std::string, std::string> meta;
    {
      stmt q(db_, "SELECT key, value FROM meta", file_);
      while (sqlite3_step(q.p) == SQLITE_ROW) meta[text_col(q.p, 0)] = text_col(q.p, 1);
    }
    std::map<std::string, stored_row> rows;
    {
      stmt q(db_, "SELECT hash, idx, status, overrides FROM samples", file_);
      while (sqlite3_step(q.p) == SQLITE_ROW)
        rows[text_col(q.p, 0)] = {std::size_t(sqlite3_column_int64(q.p, 1)), status_of(text_col(q.p, 2)), text_col(q.p, 3)};
    }
    refuse_changes(file, spec, meta, rows, keep_other_rows);
    // parameters and metrics added since (a column each)
    std::set<std::string> have;
    {
      stmt q(db_, "PRAGMA table_info(samples)", file_);
      while (sqlite3_step(q.p) == SQLITE_ROW) have.insert(text_col(q.p, 1));
    }
    for (const auto& p : spec.parameters)
      if (!have.count(p.name)) exec("ALTER TABLE samples ADD COLUMN " + sql_name(p.name));
    for (const auto& m : spec.metrics)
      if (!have.count(m.name)) exec("ALTER TABLE samples ADD COLUMN " + sql_name(m.name) + " REAL");
    exec("BEGIN IMMEDIATE");
    {
      stmt q(db_, "INSERT OR REPLACE INTO meta (key, value) VALUES (?, ?)", file_);
      for (auto [k, v] : std::map<std::string, std::string>{
               {"format", std::to_string(store_format)}, {"record", spec.record_signature()}, {"campaign_file", spec.file.string()},
               {"campaign_text", spec.text}, {"scene_file", spec.scene_file.string()},
               {"shard", std::to_string(shard) + "/" + std::to_string(shards)}}) {
        if (k == "shard" && meta.count("shard")) continue;  // set by the first run into this store
        sqlite3_bind_text(q.p, 1, k.c_str(), -1, SQLITE_TRANSIENT);
        sqlite3_bind_text(q.p, 2, v.c_str(), -1, SQLITE_TRANSIENT);
        if (sqlite3_step(q.p) != SQLITE_DONE) throw std::runtime_error(file.string() + ": " + sqlite3_errmsg(db_));
        sqlite3_reset(q.p);
      }
    }
    {  // the design index follows the campaign file (a sample may have moved in it)
      stmt q(db_, "UPDATE samples SET idx = ? WHERE hash = ?", file_);
      for (const auto& s : spec.expanded) {
        auto it = rows.find(s.hash);
        if (it == rows.end() || it->second.idx == s.index) continue;
        sqlite3_bind_int64(q.p, 1, sqlite3_int64(s.index));
        sqlite3_bind_text(q.p, 2, s.hash.c_str(), -1, SQLITE_TRANSIENT);
        sqlite3_step(q.p);
        sqlite3_reset(q.p);
      }
    }
    exec("COMMIT");
    for (auto& [h, r] : rows) status_[h] = r.st;
  } catch (...) {
    sqlite3_close(db_);
    db_ = nullptr;
    throw;
  }
}

campaign_store::~campaign_store() { sqlite3_close(db_); }

void campaign_store::exec(const std::string& sql) {
  char* err = nullptr;
  if (sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, &err) != SQLITE_OK) {
    const std::string msg = err ? err : sqlite3_errmsg(db_);
    sqlite3_free(err);
    throw std::runtime_error(file_.string() + ": " + msg + " (in: " + sql.substr(0, 80) + ")");
  }
}

void campaign_store::upsert(const campaign_sample& s, const sample_result* r, const std::string& host) {
  std::string cols = "hash, idx, status, message, motion, overrides, particle_steps, steps, t_end, early_stop, series, "
                     "wall_s, resumed, host, updated";
  std::string marks = "?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?";
  for (const auto& p : spec_.parameters) {
    cols += ", " + sql_name(p.name);
    marks += ", ?";
  }
  if (r)
    for (const auto& m : spec_.metrics) {
      cols += ", " + sql_name(m.name);
      marks += ", ?";
    }
  stmt q(db_, "INSERT OR REPLACE INTO samples (" + cols + ") VALUES (" + marks + ")", file_);
  std::string overrides;
  for (std::size_t j = 0; j < s.values.size(); ++j)
    overrides += (j ? " " : "") + spec_.parameters[j].key + "=" + s.values[j];
  int k = 1;
  const auto text = [&](const std::string& v) { sqlite3_bind_text(q.p, k++, v.c_str(), -1, SQLITE_TRANSIENT); };
  const auto real = [&](double v) {
    if (std::isfinite(v)) sqlite3_bind_double(q.p, k++, v);
    else sqlite3_bind_null(q.p, k++);
  };
  text(s.hash);
  sqlite3_bind_int64(q.p, k++, sqlite3_int64(s.index));
  text(r ? status_text(r->status) : status_text(sample_status::running));
  text(r ? r->message : "");
  text(s.motion);
  text(overrides);
  real(r ? r->particle_steps : NAN);
  sqlite3_bind_int64(q.p, k++, r ? sqlite3_int64(r->steps) : 0);
  real(r ? r->t_end : NAN);
  sqlite3_bind_int(q.p, k++, r && r->early_stop);
  text(r ? r->series : "");
  real(r ? r->wall_s : NAN);
  sqlite3_bind_int(q.p, k++, r && r->resumed);
  text(host);
  text(now_utc());
  for (const std::string& v : s.values) {
    // a number as a number (the report and Python see REALs), anything else as its TOML text
    char* end = nullptr;
    const double x = std::strtod(v.c_str(), &end);
    if (end && *end == '\0' && !v.empty() && std::isfinite(x)) sqlite3_bind_double(q.p, k++, x);
    else text(v);
  }
  if (r)
    for (double m : r->metrics) real(m);
  exec("BEGIN IMMEDIATE");
  if (sqlite3_step(q.p) != SQLITE_DONE) {
    const std::string msg = sqlite3_errmsg(db_);
    exec("ROLLBACK");
    throw std::runtime_error(file_.string() + ": cannot record sample " + std::to_string(s.index) + ": " + msg);
  }
  exec("COMMIT");
  status_[s.hash] = r ? r->status : sample_status::running;
}

void campaign_store::mark_running(const campaign_sample& s, const std::string& host) { upsert(s, nullptr, host); }

void campaign_store::record(const campaign_sample& s, const sample_result& r, const std::string& host) {
  upsert(s, &r, host);
}

}  // namespace mpsquake::detail
