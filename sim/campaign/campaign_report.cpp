// sim/campaign/campaign_report.cpp: the store as a CSV (and plots), and the
// merge of the stores of shards (mpsquake/sim/campaign.hpp).
#include <sqlite3.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <set>
#include <stdexcept>

#include "mpsquake/sim/campaign.hpp"
#include "store.hpp"

namespace mpsquake {

namespace {

struct db_handle {
  sqlite3* db = nullptr;
  db_handle(const std::filesystem::path& file, int flags) {
    if (sqlite3_open_v2(file.c_str(), &db, flags, nullptr) != SQLITE_OK) {
      const std::string msg = db ? sqlite3_errmsg(db) : "out of memory";
      sqlite3_close(db);
      throw std::runtime_error(file.string() + ": cannot open the campaign store: " + msg);
    }
    sqlite3_busy_timeout(db, 10000);
  }
  ~db_handle() { sqlite3_close(db); }
  db_handle(const db_handle&) = delete;
  db_handle& operator=(const db_handle&) = delete;
};

std::string csv_cell(const unsigned char* t) {
  if (!t) return "";
  std::string s = reinterpret_cast<const char*>(t);
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char ch : s) q += ch == '"' ? std::string("\"\"") : std::string(1, ch);
  return q + "\"";
}

std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (char ch : s) q += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
  return q + "'";
}

}  // namespace

std::size_t campaign_report(const std::filesystem::path& dir, const std::filesystem::path& plot_script) {
  const std::filesystem::path file = dir / "campaign.sqlite";
  std::error_code ec;
  if (!std::filesystem::exists(file, ec))
    throw std::runtime_error(file.string() + ": no campaign store (run the campaign into " + dir.string() + " first)");
  db_handle h(file, SQLITE_OPEN_READONLY);
  sqlite3_stmt* q = nullptr;
  if (sqlite3_prepare_v2(h.db, "SELECT * FROM samples ORDER BY idx", -1, &q, nullptr) != SQLITE_OK)
    throw std::runtime_error(file.string() + ": " + sqlite3_errmsg(h.db));
  const std::filesystem::path csv = dir / "report.csv", part = dir / "report.csv.part";
  std::size_t rows = 0;
  {
    std::ofstream out(part);
    const int n = sqlite3_column_count(q);
    for (int i = 0; i < n; ++i) out << (i ? "," : "") << sqlite3_column_name(q, i);
    out << "\n";
    while (sqlite3_step(q) == SQLITE_ROW) {
      for (int i = 0; i < n; ++i) {
        out << (i ? "," : "");
        if (sqlite3_column_type(q, i) == SQLITE_FLOAT) {
          char b[40];
          std::snprintf(b, sizeof b, "%.17g", sqlite3_column_double(q, i));
          out << b;
        } else {
          out << csv_cell(sqlite3_column_text(q, i));
        }
      }
      out << "\n";
      ++rows;
    }
    sqlite3_finalize(q);
    if (!out.flush()) throw std::runtime_error(part.string() + ": cannot write the report");
  }
  std::filesystem::rename(part, csv);
  if (!plot_script.empty()) {
    const std::string cmd = "/usr/bin/python3 " + shell_quote(plot_script.string()) + " " + shell_quote(dir.string());
    if (std::system(cmd.c_str()) != 0)
      std::fprintf(stderr, "campaign: warning: the plots failed (%s); report.csv is written\n", cmd.c_str());
  }
  return rows;
}

std::map<std::string, stored_sample> read_store(const std::filesystem::path& dir, const campaign_spec& spec) {
  std::map<std::string, stored_sample> out;
  const std::filesystem::path file = dir / "campaign.sqlite";
  std::error_code ec;
  if (!std::filesystem::exists(file, ec)) return out;
  db_handle h(file, SQLITE_OPEN_READONLY);
  std::string cols = "hash, status, message, wall_s, particle_steps, early_stop";
  for (const auto& m : spec.metrics) cols += ", " + detail::sql_name(m.name);
  sqlite3_stmt* q = nullptr;
  if (sqlite3_prepare_v2(h.db, ("SELECT " + cols + " FROM samples").c_str(), -1, &q, nullptr) != SQLITE_OK)
    throw std::runtime_error(file.string() + ": " + sqlite3_errmsg(h.db));
  const auto text = [&](int i) {
    const unsigned char* t = sqlite3_column_text(q, i);
    return t ? std::string(reinterpret_cast<const char*>(t)) : std::string();
  };
  while (sqlite3_step(q) == SQLITE_ROW) {
    stored_sample s;
    const std::string st = text(1);
    for (auto v : {sample_status::pending, sample_status::running, sample_status::done, sample_status::unstable,
                   sample_status::failed})
      if (st == status_name(v)) s.status = v;
    s.message = text(2);
    s.wall_s = sqlite3_column_double(q, 3);
    s.particle_steps = sqlite3_column_double(q, 4);
    s.early_stop = sqlite3_column_int(q, 5) != 0;
    for (std::size_t k = 0; k < spec.metrics.size(); ++k)
      s.metrics.push_back(sqlite3_column_type(q, int(6 + k)) == SQLITE_NULL ? NAN : sqlite3_column_double(q, int(6 + k)));
    out[text(0)] = std::move(s);
  }
  sqlite3_finalize(q);
  return out;
}

std::size_t campaign_merge(const campaign_spec& spec, const std::vector<std::filesystem::path>& shards,
                           const std::filesystem::path& out) {
  std::filesystem::create_directories(out);
  const std::filesystem::path file = out / "campaign.sqlite";
  { detail::campaign_store create(file, spec); }  // the merged store, checked against the campaign
  db_handle h(file, SQLITE_OPEN_READWRITE);
  const auto exec = [&](const std::string& sql) {
    char* err = nullptr;
    if (sqlite3_exec(h.db, sql.c_str(), nullptr, nullptr, &err) != SQLITE_OK) {
      const std::string msg = err ? err : sqlite3_errmsg(h.db);
      sqlite3_free(err);
      throw std::runtime_error(file.string() + ": " + msg);
    }
  };
  std::vector<std::string> cols;
  {
    sqlite3_stmt* q = nullptr;
    sqlite3_prepare_v2(h.db, "PRAGMA table_info(samples)", -1, &q, nullptr);
    while (sqlite3_step(q) == SQLITE_ROW) cols.emplace_back(reinterpret_cast<const char*>(sqlite3_column_text(q, 1)));
    sqlite3_finalize(q);
  }
  std::string list;
  for (const auto& c : cols) list += (list.empty() ? "" : ", ") + detail::sql_name(c);
  const std::string sig = spec.record_signature();
  for (const auto& dir : shards) {
    const std::filesystem::path sf = dir / "campaign.sqlite";
    std::error_code ec;
    if (std::filesystem::equivalent(sf, file, ec)) continue;
    if (!std::filesystem::exists(sf, ec)) throw std::runtime_error(sf.string() + ": no campaign store to merge");
    {
      db_handle s(sf, SQLITE_OPEN_READONLY);
      sqlite3_stmt* q = nullptr;
      sqlite3_prepare_v2(s.db, "SELECT value FROM meta WHERE key = 'record'", -1, &q, nullptr);
      std::string rec;
      if (sqlite3_step(q) == SQLITE_ROW) rec = reinterpret_cast<const char*>(sqlite3_column_text(q, 0));
      sqlite3_finalize(q);
      if (rec != sig)
        throw std::runtime_error(sf.string() + ": refused: a store of a campaign that records other metrics (" + rec +
                                 "; this one: " + sig + ")");
    }
    {
      sqlite3_stmt* a = nullptr;
      sqlite3_prepare_v2(h.db, "ATTACH DATABASE ? AS shard", -1, &a, nullptr);
      sqlite3_bind_text(a, 1, sf.c_str(), -1, SQLITE_TRANSIENT);
      const int rc = sqlite3_step(a);
      sqlite3_finalize(a);
      if (rc != SQLITE_DONE) throw std::runtime_error(sf.string() + ": cannot attach: " + sqlite3_errmsg(h.db));
    }
    try {
      exec("BEGIN IMMEDIATE");
      // a finished row of the shard replaces a row here that is not finished; finished rows here stay
      exec("INSERT OR REPLACE INTO samples (" + list + ") SELECT " + list +
           " FROM shard.samples WHERE status IN ('done', 'unstable', 'failed') AND hash NOT IN "
           "(SELECT hash FROM main.samples WHERE status IN ('done', 'unstable', 'failed'))");
      exec("COMMIT");
    } catch (...) {
      sqlite3_exec(h.db, "ROLLBACK", nullptr, nullptr, nullptr);
      sqlite3_exec(h.db, "DETACH DATABASE shard", nullptr, nullptr, nullptr);
      throw;
    }
    exec("DETACH DATABASE shard");
    // their time series
    if (std::filesystem::is_directory(dir / "series", ec)) {
      std::filesystem::create_directories(out / "series");
      for (const auto& e : std::filesystem::directory_iterator(dir / "series")) {
        if (e.path().extension() != ".h5") continue;
        const auto to = out / "series" / e.path().filename();
        if (!std::filesystem::exists(to, ec)) std::filesystem::copy_file(e.path(), to);
      }
    }
  }
  sqlite3_stmt* q = nullptr;
  sqlite3_prepare_v2(h.db, "SELECT count(*) FROM samples", -1, &q, nullptr);
  sqlite3_step(q);
  const std::size_t n = std::size_t(sqlite3_column_int64(q, 0));
  sqlite3_finalize(q);
  return n;
}

}  // namespace mpsquake
