// The step tables in docs/step-graph.md against the code: every table between
// `<!-- stages:NAME -->` and `<!-- /stages -->` must list, row by row, the
// stages of the solver's table (name | reads | writes | after) exactly as
// describe() renders them; the dependencies (after) follow from the reads
// and writes. On a difference the test prints the table the code gives.
#include <catch2/catch.hpp>

#include <algorithm>
#include <atomic>
#include <fstream>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "mpsquake/failure_solver.hpp"
#include "mpsquake/solver.hpp"

using namespace mpsquake;

namespace {

const std::string doc_path = std::string(MPSQUAKE_SOURCE_DIR) + "/docs/step-graph.md";

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t");
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(" \t") - b + 1);
}

std::vector<std::string> cells(const std::string& line) {
  std::vector<std::string> out;
  std::string cur;
  for (std::size_t k = 1; k < line.size(); ++k) {  // after the leading '|'
    if (line[k] == '|') {
      out.push_back(trim(cur));
      cur.clear();
    } else {
      cur += line[k];
    }
  }
  return out;
}

std::string markdown(const std::vector<stage_row>& rows) {
  std::ostringstream o;
  o << "| # | stage | reads | writes | after |\n|---|---|---|---|---|\n";
  for (std::size_t k = 0; k < rows.size(); ++k)
    o << "| " << k + 1 << " | " << rows[k].name << " | " << rows[k].reads << " | " << rows[k].writes
      << " | " << rows[k].after << " |\n";
  return o.str();
}

/// The rows of the doc's table `name` (each row its cells); fails if the
/// markers are missing.
std::vector<std::vector<std::string>> doc_table(const std::string& name) {
  std::ifstream in(doc_path);
  REQUIRE(in.good());
  const std::string open = "<!-- stages:" + name + " -->", close = "<!-- /stages -->";
  std::vector<std::vector<std::string>> rows;
  std::string line;
  bool inside = false, found = false, closed = false;
  while (std::getline(in, line)) {
    const std::string t = trim(line);
    if (t == open) {
      inside = found = true;
      continue;
    }
    if (inside && t == close) {
      closed = true;
      break;
    }
    if (!inside || t.empty() || t[0] != '|') continue;
    if (t.find("---") != std::string::npos) continue;  // the separator row
    rows.push_back(cells(t));
  }
  INFO(doc_path << ": the markers " << open << " ... " << close);
  REQUIRE(found);
  REQUIRE(closed);
  REQUIRE(!rows.empty());
  rows.erase(rows.begin());  // the header row
  return rows;
}

void check(const std::string& name, const std::vector<stage_row>& code) {
  const auto doc = doc_table(name);
  const std::string expected = markdown(code);
  INFO(doc_path << ", table " << name << " differs from the code; the code's table is"
                << " (sim_step_table \"[.print]\" prints it unwrapped):\n" << expected);
  CHECK(doc.size() == code.size());
  for (std::size_t k = 0; k < std::min(doc.size(), code.size()); ++k) {
    const std::vector<std::string> want = {std::to_string(k + 1), code[k].name, code[k].reads, code[k].writes,
                                           code[k].after};
    INFO("row " << k + 1);
    CHECK(doc[k] == want);
  }
}

template <class Ctx>
void check_names(std::span<const stage<Ctx>> st, std::span<const char* const> names) {
  for (std::size_t k = 0; k < st.size(); ++k) {
    INFO(st[k].name);
    CHECK(std::string(st[k].name).find('|') == std::string::npos);
    CHECK((st[k].reads | st[k].writes) >> names.size() == 0);  // every array has a name
    CHECK((st[k].once || st[k].chunk));
    for (std::size_t j = 0; j < k; ++j) CHECK(std::string(st[j].name) != st[k].name);
  }
}

}  // namespace

TEST_CASE("docs/step-graph.md lists the elastic step's stages", "[step_table]") {
  using S = elastic_solver<double>;
  check_names(S::stages(), S::array_names());
  check("elastic", describe(S::stages(), S::array_names()));
}

TEST_CASE("docs/step-graph.md lists the failure step's stages", "[step_table]") {
  using S = failure_solver<double>;
  check_names(S::stages(true), S::array_names());
  check_names(S::stages(false), S::array_names());
  check("failure", describe(S::stages(true), S::array_names()));
  check("failure-passes", describe(S::stages(false), S::array_names()));
}

TEST_CASE("the dependencies follow from reads and writes", "[step_table]") {
  // read after write, write after write, write after read; reads alone do not order
  CHECK(must_follow(0, 1, 1, 0));
  CHECK(must_follow(0, 1, 0, 1));
  CHECK(must_follow(1, 0, 0, 1));
  CHECK_FALSE(must_follow(1, 0, 1, 0));
  CHECK_FALSE(must_follow(1, 2, 4, 8));
}

// Hidden: `sim_step_table "[.print]"` prints the tables the doc should hold.
TEST_CASE("print the step tables", "[.print]") {
  using E = elastic_solver<double>;
  using F = failure_solver<double>;
  std::cout << "<!-- stages:elastic -->\n" << markdown(describe(E::stages(), E::array_names()))
            << "<!-- /stages -->\n\n<!-- stages:failure -->\n"
            << markdown(describe(F::stages(true), F::array_names()))
            << "<!-- /stages -->\n\n<!-- stages:failure-passes -->\n"
            << markdown(describe(F::stages(false), F::array_names())) << "<!-- /stages -->\n";
}

namespace {
// A toy step: two independent writers, a chunked stage reading both, a reader.
struct toy {
  std::atomic<int> clock{0};
  int at[4] = {};
  bool fail = false;
  std::vector<int> data = std::vector<int>(5000, 0);
};
enum class toy_array : unsigned { a, b, c };
std::span<const stage<toy>> toy_stages() {
  using A = toy_array;
  static constexpr stage<toy> table[] = {
      {.name = "write a", .writes = arrays({A::a}), .once = [](toy& t) { t.at[0] = ++t.clock; return false; }},
      {.name = "write b",
       .writes = arrays({A::b}),
       .once = [](toy& t) {
         t.at[1] = ++t.clock;
         if (t.fail) throw std::runtime_error("stage b failed");
         return false;
       }},
      {.name = "read a and b, write c",
       .reads = arrays({A::a, A::b}),
       .writes = arrays({A::c}),
       .once = [](toy& t) { t.at[2] = ++t.clock; return true; },
       .chunk = [](toy& t, std::size_t b, std::size_t e) {
         for (std::size_t i = b; i < e; ++i) ++t.data[i];
       }},
      {.name = "read c", .reads = arrays({A::c}), .once = [](toy& t) { t.at[3] = ++t.clock; return false; }},
  };
  return table;
}
}  // namespace

TEST_CASE("a plan runs the stages after their dependencies, on any executor, and survives a throw",
          "[step_table]") {
  const auto deps = stage_dependencies(toy_stages());
  CHECK(deps == std::vector<std::uint64_t>{0, 0, 3, 4});
  serial_executor se;
  tbb_executor t2(2);
  for (executor* ex : {static_cast<executor*>(&se), static_cast<executor*>(&t2)}) {
    toy t;
    step_table<toy> table(toy_stages(), t, t.data.size(), 64);
    const auto plan = ex->plan(table);
    for (int step = 1; step <= 3; ++step) {
      plan->run();
      CHECK(t.at[2] > t.at[0]);
      CHECK(t.at[2] > t.at[1]);
      CHECK(t.at[3] > t.at[2]);
      CHECK(std::count(t.data.begin(), t.data.end(), step) == long(t.data.size()));
    }
    t.fail = true;
    CHECK_THROWS_AS(plan->run(), std::runtime_error);
    t.fail = false;
    const int before = t.data[0];
    plan->run();  // usable again
    CHECK(t.data[0] == before + 1);
    CHECK(t.at[3] > t.at[2]);
  }
}
