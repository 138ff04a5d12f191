// sim/scene/toml_reader.cpp: the TOML plumbing of scene reading (see
// toml_reader.hpp): values in messages, "did you mean", the message and its
// location, table_in and points.
#include "toml_reader.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <limits>

namespace mpsquake::scene_io {
namespace {

// --- "did you mean": edit distance, case-insensitive

std::size_t edit_distance(std::string_view a, std::string_view b) {
  auto low = [](char ch) { return char(std::tolower(static_cast<unsigned char>(ch))); };
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] =
          std::min({row[j] + 1, row[j - 1] + 1, diag + (low(a[i - 1]) == low(b[j - 1]) ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

/// Is `a` the key path `b` or inside it ("a.b[1].c" inside "a.b")?
bool within(std::string_view a, std::string_view b) {
  return a.starts_with(b) && (a.size() == b.size() || a[b.size()] == '.' || a[b.size()] == '[');
}

}  // namespace

// --- values as they read in messages

std::string num(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

/// A derived value (1 / fc, 3 re, a unit conversion): six digits.
std::string approx(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

std::string in_quotes(std::string_view s) {
  std::string o = "\"";
  for (char ch : s) {
    if (ch == '"' || ch == '\\') o += '\\';
    o += ch;
  }
  return o + '"';
}

std::string list_quoted(const std::vector<std::string>& v) {
  std::string o;
  for (std::size_t i = 0; i < v.size(); ++i) o += (i ? ", " : "") + in_quotes(v[i]);
  return o;
}

/// The value as it reads in a message: numbers plain, strings quoted,
/// containers by kind.
std::string describe(const toml::node& n) {
  if (auto* i = n.as_integer()) return std::to_string(i->get());
  if (auto* f = n.as_floating_point()) return num(f->get());
  if (auto* s = n.as_string()) return in_quotes(s->get());
  if (auto* b = n.as_boolean()) return b->get() ? "true" : "false";
  if (auto* a = n.as_array()) return "an array of " + std::to_string(a->size());
  if (n.is_table()) return "a table";
  return "a date/time";
}

/// The same with the type named, for type errors.
std::string describe_typed(const toml::node& n) {
  if (n.is_integer() || n.is_floating_point()) return "the number " + describe(n);
  if (n.is_string()) return "the string " + describe(n);
  if (n.is_boolean()) return "the boolean " + describe(n);
  return describe(n);
}

/// "; did you mean 'x'?" naming the closest candidates, or "".
std::string suggestion(std::string_view given, const std::vector<std::string>& candidates) {
  std::size_t best = std::numeric_limits<std::size_t>::max();
  std::vector<std::string> near;
  for (const auto& c : candidates) {
    std::size_t d = edit_distance(given, c);
    // a key with its unit suffix left off, or the other way round
    const bool prefix = given.size() >= 3 && (c.starts_with(given) || given.starts_with(c));
    if (prefix) d = std::min<std::size_t>(d, 1);
    if (d > std::max<std::size_t>(2, given.size() / 3) && !prefix) continue;
    if (d < best) {
      best = d;
      near.clear();
    }
    if (d == best) near.push_back(c);
  }
  if (near.empty()) return "";
  std::string o = "; did you mean ";
  for (std::size_t i = 0; i < near.size(); ++i)
    o += (i ? (i + 1 == near.size() ? " or " : ", ") : "") + in_quotes(near[i]);
  return o + "?";
}

// --- where a problem is, and the message

void fail_at(const ctx& c, const toml::source_region* at, std::string_view key,
             std::string_view expected, std::string_view got) {
  std::string msg = c.source;
  // line:column only for what was read from the file (not for --set values)
  if (at && at->begin.line > 0 && at->path && *at->path == c.source)
    msg += ":" + std::to_string(at->begin.line) + ":" + std::to_string(at->begin.column);
  msg += ": ";
  msg += key;
  msg += ": expected ";
  msg += expected;
  msg += ", got ";
  msg += got;
  for (auto it = c.overrides.rbegin(); it != c.overrides.rend(); ++it)
    if (within(key, it->key) || within(it->key, key)) {
      msg += " (from --set " + it->text + ")";
      break;
    }
  throw scene_error(msg);
}

void fail(const ctx& c, const toml::node* at, std::string_view key, std::string_view expected,
          std::string_view got) {
  fail_at(c, at ? &at->source() : nullptr, key, expected, got);
}

std::string join(std::string_view path, std::string_view key) {
  return path.empty() ? std::string(key) : std::string(path) + "." + std::string(key);
}
std::string elem(std::string_view path, std::size_t i) {
  return std::string(path) + "[" + std::to_string(i) + "]";
}

// --- reading one table of the schema

table_in::table_in(const ctx& c, const toml::table& t, std::string path, std::string_view what,
                   std::vector<std::string> keys)
    : c_(c), t_(t), path_(std::move(path)) {
  for (auto&& kv : t_) {
    const toml::key& k = kv.first;
    if (std::find(keys.begin(), keys.end(), k.str()) != keys.end()) continue;
    std::string allowed;
    for (std::size_t i = 0; i < keys.size(); ++i) allowed += (i ? ", " : "") + keys[i];
    fail_at(c_, &k.source(), join(path_, k.str()),
            "a key of " + std::string(what) + " (" + allowed + ")",
            "the unknown key " + in_quotes(k.str()) + suggestion(k.str(), keys));
  }
}

void table_in::bad(std::string_view k, std::string_view expected, std::string_view got) const {
  const toml::node* n = find(k);
  fail(c_, n ? n : &t_, key(k), expected, got);
}
void table_in::missing(std::string_view k, std::string_view expected) const {
  fail(c_, &t_, key(k), expected, "nothing (the key is missing)");
}

std::optional<double> table_in::opt_number(std::string_view k, std::string_view what) const {
  const toml::node* n = find(k);
  if (!n) return std::nullopt;
  double v = 0;
  if (auto* i = n->as_integer())
    v = double(i->get());
  else if (auto* f = n->as_floating_point())
    v = f->get();
  else
    bad(k, what, describe_typed(*n));
  if (!std::isfinite(v)) bad(k, "a finite number: " + std::string(what), describe(*n));
  return v;
}
double table_in::number(std::string_view k, std::string_view what) const {
  if (auto v = opt_number(k, what)) return *v;
  missing(k, what);
}

std::optional<std::string> table_in::opt_string(std::string_view k, std::string_view what) const {
  const toml::node* n = find(k);
  if (!n) return std::nullopt;
  if (auto* s = n->as_string()) return s->get();
  bad(k, what, describe_typed(*n));
}
std::string table_in::string(std::string_view k, std::string_view what) const {
  if (auto v = opt_string(k, what)) return *v;
  missing(k, what);
}

std::optional<bool> table_in::opt_bool(std::string_view k, std::string_view what) const {
  const toml::node* n = find(k);
  if (!n) return std::nullopt;
  if (auto* b = n->as_boolean()) return b->get();
  bad(k, what, describe_typed(*n));
}

const toml::table* table_in::opt_table(std::string_view k, std::string_view what) const {
  const toml::node* n = find(k);
  if (!n) return nullptr;
  if (auto* t = n->as_table()) return t;
  bad(k, what, describe_typed(*n));
}
const toml::table& table_in::table(std::string_view k, std::string_view what) const {
  if (auto* t = opt_table(k, what)) return *t;
  missing(k, what);
}

const toml::array* table_in::opt_array(std::string_view k, std::string_view what) const {
  const toml::node* n = find(k);
  if (!n) return nullptr;
  if (auto* a = n->as_array()) return a;
  bad(k, what, describe_typed(*n));
}

std::vector<const toml::table*> table_in::opt_tables(std::string_view k, std::string_view what) const {
  std::vector<const toml::table*> out;
  const toml::array* a = opt_array(k, what);
  if (!a) return out;
  for (std::size_t i = 0; i < a->size(); ++i) {
    const toml::node& e = *a->get(i);
    if (!e.is_table()) fail(c_, &e, elem(key(k), i), what, describe_typed(e));
    out.push_back(e.as_table());
  }
  return out;
}

point2 read_point(const ctx& c, const toml::node& n, const std::string& key) {
  const toml::array* a = n.as_array();
  const std::string what = "a point [x, y] of two numbers (m)";
  if (!a || a->size() != 2) fail(c, &n, key, what, describe_typed(n));
  double xy[2];
  for (std::size_t i = 0; i < 2; ++i) {
    const toml::node& e = *a->get(i);
    if (auto* iv = e.as_integer())
      xy[i] = double(iv->get());
    else if (auto* fv = e.as_floating_point())
      xy[i] = fv->get();
    else
      fail(c, &e, elem(key, i), "a coordinate (number, m)", describe_typed(e));
    if (!std::isfinite(xy[i])) fail(c, &e, elem(key, i), "a finite coordinate (m)", describe(e));
  }
  return {xy[0], xy[1]};
}

}  // namespace mpsquake::scene_io
