// sim/scene/overrides.cpp: the --set overrides ("lattice.D=4",
// "materials.rock.damping_percent=5", "materials[1].poisson=0.3"): a dotted
// TOML key path, whose array elements are named by index or by their `name`,
// and a TOML value, written into the parsed document before any section is
// read. A malformed override is refused as
//   "<file>: --set <text>: expected <what>, got <what was given>".
#include <algorithm>
#include <cctype>
#include <string>
#include <utility>
#include <vector>

#include "toml_reader.hpp"

namespace mpsquake::scene_io {
namespace {

struct segment {
  std::string text;
  bool bracketed = false;  ///< [n]
  bool quoted_key = false;
};

[[noreturn]] void bad_override(const ctx& c, const std::string& text, std::string_view expected,
                               std::string_view got) {
  throw scene_error(c.source + ": --set " + text + ": expected " + std::string(expected) +
                    ", got " + std::string(got));
}

/// Splits "a.b[2].\"c d\"=value" into segments and the value text.
std::pair<std::vector<segment>, std::string> split_override(const ctx& c, const std::string& text) {
  const std::string form =
      "key=value with a dotted key (lattice.D=4, materials.rock.damping_percent=5)";
  std::vector<segment> segs;
  std::size_t i = 0;
  auto skip_ws = [&] {
    while (i < text.size() && (text[i] == ' ' || text[i] == '\t')) ++i;
  };
  bool need_key = true;
  for (;;) {
    skip_ws();
    if (i >= text.size()) bad_override(c, text, form, "no '='");
    const char ch = text[i];
    if (need_key) {
      segment s;
      if (ch == '"') {
        s.quoted_key = true;
        for (++i; i < text.size() && text[i] != '"'; ++i) {
          if (text[i] == '\\' && i + 1 < text.size()) ++i;
          s.text += text[i];
        }
        if (i >= text.size()) bad_override(c, text, form, "an unterminated quoted key");
        ++i;
      } else {
        while (i < text.size() && (std::isalnum(static_cast<unsigned char>(text[i])) ||
                                   text[i] == '_' || text[i] == '-'))
          s.text += text[i++];
        if (s.text.empty())
          bad_override(c, text, form, "an empty key at column " + std::to_string(i + 1));
      }
      segs.push_back(std::move(s));
      need_key = false;
    } else if (ch == '.') {
      ++i;
      need_key = true;
    } else if (ch == '[') {
      segment s;
      s.bracketed = true;
      for (++i; i < text.size() && std::isdigit(static_cast<unsigned char>(text[i])); ++i)
        s.text += text[i];
      if (s.text.empty() || i >= text.size() || text[i] != ']')
        bad_override(c, text, form + " ([n]: an index)", "a malformed index");
      ++i;
      segs.push_back(std::move(s));
    } else if (ch == '=') {
      ++i;
      break;
    } else {
      bad_override(c, text, form, std::string("'") + ch + "' at column " + std::to_string(i + 1));
    }
  }
  if (need_key) bad_override(c, text, form, "a key ending in '.'");
  std::string value = text.substr(i);
  while (!value.empty() && (value.back() == ' ' || value.back() == '\t')) value.pop_back();
  const auto b = value.find_first_not_of(" \t");
  value = b == std::string::npos ? "" : value.substr(b);
  return {std::move(segs), std::move(value)};
}


}  // namespace

/// Writes one override into the document and records its normalised key.
void apply_override(ctx& c, toml::table& doc, const std::string& text) {
  auto [segs, value_text] = split_override(c, text);
  toml::table parsed;
  try {
    parsed = toml::parse("v = " + value_text, "--set " + text);
  } catch (const toml::parse_error& e) {
    bad_override(
        c, text,
        "a TOML value after '=' (a number, true/false, an array, or a string in double quotes: "
        "base.kind=\"fixed\")",
        in_quotes(value_text) + " (" + std::string(e.description()) + ")");
  }
  toml::node* value = parsed.get("v");

  toml::node* cur = &doc;
  std::string key;  // normalised path of cur
  for (std::size_t k = 0; k < segs.size(); ++k) {
    const segment& s = segs[k];
    const bool last = k + 1 == segs.size();
    if (toml::table* t = cur->as_table(); t && !s.bracketed) {
      const std::string next = join(key, s.text);
      if (last) {
        t->insert_or_assign(s.text, std::move(*value));
        key = next;
        break;
      }
      toml::node* child = t->get(s.text);
      if (!child) child = &t->insert_or_assign(s.text, toml::table{}).first->second;
      cur = child;
      key = next;
    } else if (toml::array* a = cur->as_array()) {
      // an element by index, or the element table whose name is the segment
      std::size_t idx = a->size();
      const bool digits = !s.quoted_key && std::all_of(s.text.begin(), s.text.end(), [](char ch) {
        return std::isdigit(static_cast<unsigned char>(ch));
      });
      if (digits) {
        idx = s.text.size() < 10 ? std::stoul(s.text) : a->size();
      } else {
        for (std::size_t e = 0; e < a->size(); ++e)
          if (auto* et = a->get(e)->as_table())
            if (auto* nm = et->get("name");
                nm && nm->is_string() && nm->as_string()->get() == s.text)
              idx = e;
      }
      if (idx >= a->size()) {
        std::vector<std::string> names;
        for (std::size_t e = 0; e < a->size(); ++e)
          if (auto* et = a->get(e)->as_table())
            if (auto* nm = et->get("name"); nm && nm->is_string())
              names.push_back(nm->as_string()->get());
        std::string exp = "an index 0.." + std::to_string(a->size()) + " (exclusive) into " + key;
        if (!names.empty())
          exp += " or the name of one of its elements (" + list_quoted(names) + ")";
        bad_override(c, text, exp, in_quotes(s.text) + (digits ? "" : suggestion(s.text, names)));
      }
      key = elem(key, idx);
      if (last) {
        a->replace(a->cbegin() + std::ptrdiff_t(idx), std::move(*value));
        break;
      }
      cur = a->get(idx);
    } else {
      bad_override(c, text,
                   (key.empty() ? std::string("the scene") : key) + " to be a table or an array",
                   describe_typed(*cur));
    }
  }
  c.overrides.push_back({key, text});
}

}  // namespace mpsquake::scene_io
