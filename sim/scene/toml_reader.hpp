// sim/scene/toml_reader.hpp: the TOML plumbing of scene reading (private to
// sim/): numbers and values as they read in messages, "did you mean" hints,
// where a problem is and the message
//   "<file>[:line:col]: <key path>: expected <what>, got <value>[ (from --set ...)]",
// and `table_in`, one table of the schema: it rejects the keys the schema
// does not know and reads each field with its type checked.
//
// The readers of the sections (sim/scene/sections.hpp) are written against
// this header only; the --set overrides are in sim/scene/overrides.cpp.
#pragma once
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <toml++/toml.h>

#include "mpsquake/sim/scene.hpp"

namespace mpsquake::scene_io {

constexpr double standard_gravity = 9.81;  // m/s2, as the shared cases convert g

// --- values as they read in messages

/// Shortest round-trip form of a number ("0.52", "1e+12").
std::string num(double v);
/// A derived value (1 / fc, 3 re, a unit conversion): six digits.
std::string approx(double v);
/// "text" in double quotes, '"' and '\' escaped.
std::string in_quotes(std::string_view s);
/// "a", "b", "c" (each quoted).
std::string list_quoted(const std::vector<std::string>& v);
/// The value as it reads in a message: numbers plain, strings quoted,
/// containers by kind.
std::string describe(const toml::node& n);
/// The same with the type named, for type errors ("the string \"x\"").
std::string describe_typed(const toml::node& n);
/// "; did you mean \"x\"?" naming the closest candidates, or "".
std::string suggestion(std::string_view given, const std::vector<std::string>& candidates);

// --- where a problem is, and the message

struct override_record {
  std::string key;   ///< normalised key path ("materials[2].poisson")
  std::string text;  ///< as given ("materials.rock.poisson=0.3")
};

/// What every reader knows of the file being read.
struct ctx {
  std::string source;         ///< the file's name in messages
  std::filesystem::path dir;  ///< relative paths in the scene are relative to it
  std::vector<override_record> overrides;
};

/// Throws the scene_error "<source>[:line:col]: <key>: expected <expected>,
/// got <got>[ (from --set ...)]"; line:column only for what was read from
/// the file, the --set that wrote `key` (or a key inside it) named.
[[noreturn]] void fail_at(const ctx& c, const toml::source_region* at, std::string_view key,
                          std::string_view expected, std::string_view got);
/// The same at a node (nullptr: no line).
[[noreturn]] void fail(const ctx& c, const toml::node* at, std::string_view key,
                       std::string_view expected, std::string_view got);

/// "path.key" ("key" at the top).
std::string join(std::string_view path, std::string_view key);
/// "path[i]".
std::string elem(std::string_view path, std::size_t i);

// --- reading one table of the schema

/// One table of the scene: construction rejects the keys not in `keys`
/// (`what` names the table in that message); the getters check types, and
/// the opt_ ones give nothing for a missing key.
class table_in {
 public:
  table_in(const ctx& c, const toml::table& t, std::string path, std::string_view what,
           std::vector<std::string> keys);

  const ctx& context() const { return c_; }
  const std::string& path() const { return path_; }
  std::string key(std::string_view k) const { return join(path_, k); }
  const toml::node* find(std::string_view k) const { return t_.get(k); }
  bool has(std::string_view k) const { return find(k) != nullptr; }

  /// A problem with the value of `k` (at the value, else at the table).
  [[noreturn]] void bad(std::string_view k, std::string_view expected, std::string_view got) const;
  [[noreturn]] void missing(std::string_view k, std::string_view expected) const;

  /// A finite number (an integer or a float); `what` is the expectation.
  std::optional<double> opt_number(std::string_view k, std::string_view what) const;
  double number(std::string_view k, std::string_view what) const;
  std::optional<std::string> opt_string(std::string_view k, std::string_view what) const;
  std::string string(std::string_view k, std::string_view what) const;
  std::optional<bool> opt_bool(std::string_view k, std::string_view what) const;
  const toml::table* opt_table(std::string_view k, std::string_view what) const;
  const toml::table& table(std::string_view k, std::string_view what) const;
  const toml::array* opt_array(std::string_view k, std::string_view what) const;
  /// An array of tables (`[[k]]`), each element checked to be a table.
  std::vector<const toml::table*> opt_tables(std::string_view k, std::string_view what) const;

 private:
  const ctx& c_;
  const toml::table& t_;
  std::string path_;
};

/// A point [x, y] (m) at `n`, named `key` in messages.
point2 read_point(const ctx& c, const toml::node& n, const std::string& key);

/// Writes the --set override `text` ("a.b[2].c=value") into `doc` and
/// records its normalised key in `c.overrides` (sim/scene/overrides.cpp).
void apply_override(ctx& c, toml::table& doc, const std::string& text);

}  // namespace mpsquake::scene_io
