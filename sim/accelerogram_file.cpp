// sim/accelerogram_file.cpp: the parser of accelerogram files: two columns
// (time, acceleration; '#' comments) or PEER NGA AT2 (4 header lines, NPTS
// and DT on line 4, values in g, several per line). Every malformed line is
// reported with the file, the line and what was expected.
#include "accelerogram_file.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string_view>
#include <system_error>

namespace mpsquake::detail {
namespace {

[[noreturn]] void fail(const std::string& path, std::size_t line, const std::string& what) {
  throw std::runtime_error(path + ":" + std::to_string(line) + ": " + what);
}

std::string_view trim(std::string_view s) {
  const auto first = s.find_first_not_of(" \t\r\n\f\v");
  if (first == std::string_view::npos) return {};
  const auto last = s.find_last_not_of(" \t\r\n\f\v");
  return s.substr(first, last - first + 1);
}

bool is_separator(char c) {
  return c == ' ' || c == '\t' || c == ',' || c == ';' || c == '\r' || c == '\f' || c == '\v';
}

std::vector<std::string_view> split(std::string_view s) {
  std::vector<std::string_view> out;
  std::size_t i = 0;
  while (i < s.size()) {
    while (i < s.size() && is_separator(s[i])) ++i;
    std::size_t j = i;
    while (j < s.size() && !is_separator(s[j])) ++j;
    if (j > i) out.push_back(s.substr(i, j - i));
    i = j;
  }
  return out;
}

// Parses one number at the front of s (a leading '+' allowed, as in Fortran
// output); returns the characters consumed, 0 if none. nan and inf parse: the
// caller checks finiteness to give its own message.
std::size_t parse_number(std::string_view s, double& out) {
  std::size_t skip = 0;
  if (!s.empty() && s[0] == '+') {
    if (s.size() > 1 && (s[1] == '+' || s[1] == '-')) return 0;
    skip = 1;
  }
  const char* first = s.data() + skip;
  const char* last = s.data() + s.size();
  const auto r = std::from_chars(first, last, out);
  if (r.ec == std::errc::result_out_of_range) {
    out = std::numeric_limits<double>::infinity();
    // from_chars leaves out untouched on overflow: consume the token as non-finite.
    return static_cast<std::size_t>(r.ptr - s.data());
  }
  if (r.ec != std::errc{}) return 0;
  return static_cast<std::size_t>(r.ptr - s.data());
}

// A whole token as exactly one number.
bool parse_token(std::string_view tok, double& out) {
  const std::size_t n = parse_number(tok, out);
  return n > 0 && n == tok.size();
}

// A line of the two-column layout: blank or comment (nullopt with ok), two
// numbers, or malformed (ok = false).
struct column_line {
  bool ok = true;
  bool data = false;
  double t = 0, a = 0;
};

column_line parse_column_line(std::string_view line) {
  column_line out;
  if (const auto hash = line.find('#'); hash != std::string_view::npos) line = line.substr(0, hash);
  const auto tokens = split(line);
  if (tokens.empty()) return out;
  out.data = true;
  out.ok = tokens.size() == 2 && parse_token(tokens[0], out.t) && parse_token(tokens[1], out.a);
  return out;
}

struct at2_header {
  long long npts = 0;
  double dt = 0;
};

// "NPTS=  5000, DT= .0050 SEC" (either order, ':' for '=' accepted) or the
// older "5000 0.0050" optionally followed by text ("NPTS, DT", "SEC").
std::optional<at2_header> parse_at2_header(std::string_view line) {
  std::string up(line);
  for (char& c : up) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  auto keyword_value = [&up](std::string_view key) -> std::optional<std::string_view> {
    for (auto pos = up.find(key); pos != std::string::npos; pos = up.find(key, pos + 1)) {
      std::size_t i = pos + key.size();
      while (i < up.size() && (up[i] == ' ' || up[i] == '\t')) ++i;
      if (i < up.size() && (up[i] == '=' || up[i] == ':')) {
        ++i;
        while (i < up.size() && (up[i] == ' ' || up[i] == '\t')) ++i;
        return std::string_view(up).substr(i);
      }
    }
    return std::nullopt;
  };
  const auto npts_text = keyword_value("NPTS");
  const auto dt_text = keyword_value("DT");
  if (npts_text && dt_text) {
    at2_header h;
    const auto r = std::from_chars(npts_text->data(), npts_text->data() + npts_text->size(), h.npts);
    if (r.ec != std::errc{}) return std::nullopt;
    if (parse_number(*dt_text, h.dt) == 0) return std::nullopt;
    return h;
  }
  const auto tokens = split(line);
  if (tokens.size() < 2) return std::nullopt;
  at2_header h;
  const auto r = std::from_chars(tokens[0].data(), tokens[0].data() + tokens[0].size(), h.npts);
  if (r.ec != std::errc{} || r.ptr != tokens[0].data() + tokens[0].size()) return std::nullopt;
  if (!parse_token(tokens[1], h.dt)) return std::nullopt;
  for (std::size_t k = 2; k < tokens.size(); ++k) {
    double x;  // a third number would make it a data line, not the header
    if (parse_token(tokens[k], x)) return std::nullopt;
  }
  return h;
}

std::vector<std::string> read_lines(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw std::runtime_error(path + ": is a directory (expected an accelerogram file)");
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw std::runtime_error(path + ": cannot open the accelerogram file (expected a readable "
                                    "two-column or PEER AT2 file)");
  }
  std::vector<std::string> lines;
  for (std::string l; std::getline(in, l);) {
    if (!l.empty() && l.back() == '\r') l.pop_back();
    lines.push_back(std::move(l));
  }
  if (!lines.empty() && lines[0].starts_with("\xEF\xBB\xBF")) lines[0].erase(0, 3);
  return lines;
}

std::string excerpt(std::string_view s) {
  constexpr std::size_t max_len = 60;
  s = trim(s);
  std::string q(1, '\'');
  q += s.substr(0, max_len);
  if (s.size() > max_len) q += "...";
  q += '\'';
  return q;
}

accelerogram_samples read_columns(const std::string& path, const std::vector<std::string>& lines, bool automatic) {
  accelerogram_samples r;
  std::size_t previous_line = 0;
  for (std::size_t k = 0; k < lines.size(); ++k) {
    const std::size_t line_no = k + 1;
    const column_line c = parse_column_line(lines[k]);
    if (!c.data) continue;
    if (!c.ok) {
      fail(path, line_no,
           std::string("expected two numbers (time, acceleration)") +
               (automatic && line_no <= 4 ? " or a PEER AT2 header" : "") + ", got " +
               excerpt(lines[k]));
    }
    if (!std::isfinite(c.t) || !std::isfinite(c.a))
      fail(path, line_no, "expected finite numbers (time, acceleration), got " + excerpt(lines[k]));
    if (c.t < 0) fail(path, line_no, "expected time >= 0 s, got " + format_number(c.t));
    if (!r.t.empty() && !(c.t > r.t.back())) {
      fail(path, line_no,
           "expected strictly increasing time: " + format_number(c.t) +
               " s is not after " + format_number(r.t.back()) + " s (line " +
               std::to_string(previous_line) + ")");
    }
    r.t.push_back(c.t);
    r.a.push_back(c.a);
    previous_line = line_no;
  }
  const std::size_t last_line = std::max<std::size_t>(lines.size(), 1);
  if (r.t.empty())
    fail(path, last_line, "empty record: expected lines of two numbers (time, acceleration)");
  if (r.t.size() < 2)
    fail(path, last_line, "expected at least two samples (time, acceleration), found one");
  return r;
}

accelerogram_samples read_at2(const std::string& path, const std::vector<std::string>& lines) {
  if (lines.size() < 4) {
    fail(path, std::max<std::size_t>(lines.size(), 1),
         "expected 4 header lines (PEER AT2), the file ends after " + std::to_string(lines.size()));
  }
  const auto h = parse_at2_header(lines[3]);
  if (!h) {
    fail(path, 4, "expected the PEER AT2 header with NPTS and DT (e.g. 'NPTS=  5000, DT= .0050 "
                  "SEC' or '5000 0.0050'), got " + excerpt(lines[3]));
  }
  if (h->npts < 2 || !std::isfinite(h->dt) || !(h->dt > 0)) {
    fail(path, 4, "expected NPTS >= 2 and a finite DT > 0 in the PEER AT2 header, got " +
                      excerpt(lines[3]));
  }
  // Every value takes at least one character: a header asking for more values
  // than the file has characters after it is wrong, and must not allocate them.
  std::size_t room = 0;
  for (std::size_t k = 4; k < lines.size(); ++k) room += lines[k].size();
  if (static_cast<unsigned long long>(h->npts) > room) {
    fail(path, 4, "expected NPTS values after the header, but NPTS=" + std::to_string(h->npts) +
                      " exceeds the " + std::to_string(room) +
                      " characters the file has after line 4 (a wrong NPTS?)");
  }
  const auto npts = static_cast<std::size_t>(h->npts);
  accelerogram_samples r;
  r.a.reserve(npts);
  const std::string npts_text = "NPTS=" + std::to_string(npts) + " (line 4)";
  for (std::size_t k = 4; k < lines.size(); ++k) {
    const std::size_t line_no = k + 1;
    for (std::string_view tok : split(lines[k])) {
      // Fortran E-format values may run together ("-.12E-02-.34E-02"): a new
      // number may start at a sign right after the previous one.
      while (!tok.empty()) {
        double x;
        const std::size_t n = parse_number(tok, x);
        if (n == 0 || (n < tok.size() && tok[n] != '-' && tok[n] != '+')) {
          fail(path, line_no, "expected numbers (acceleration in g), got " + excerpt(tok) +
                                  " in " + excerpt(lines[k]));
        }
        if (!std::isfinite(x))
          fail(path, line_no, "expected finite accelerations (g), got " + excerpt(tok.substr(0, n)));
        if (r.a.size() == npts) {
          fail(path, line_no, "expected " + npts_text + " values, found more: " +
                                  excerpt(tok.substr(0, n)) + " is value " +
                                  std::to_string(npts + 1));
        }
        r.a.push_back(x);
        tok.remove_prefix(n);
      }
    }
  }
  if (r.a.size() != npts) {
    fail(path, lines.size(),
         "expected " + npts_text + " values, the file ends after " + std::to_string(r.a.size()));
  }
  r.t.resize(npts);
  for (std::size_t i = 0; i < npts; ++i) r.t[i] = static_cast<double>(i) * h->dt;
  return r;
}

bool looks_like_at2(const std::vector<std::string>& lines) {
  if (lines.size() < 4 || !parse_at2_header(lines[3])) return false;
  // A two-column file can have "5000 0.005" on line 4; an AT2 file has text
  // (title, event, units) in its first lines.
  for (std::size_t k = 0; k < 4; ++k) {
    if (!parse_column_line(lines[k]).ok) return true;
  }
  return false;
}

}  // namespace

accelerogram_samples read_accelerogram_samples(const std::string& path, accelerogram_format format) {
  const std::vector<std::string> lines = read_lines(path);
  const bool at2 = format == accelerogram_format::peer_at2 ||
                   (format == accelerogram_format::automatic && looks_like_at2(lines));
  accelerogram_samples s =
      at2 ? read_at2(path, lines) : read_columns(path, lines, format == accelerogram_format::automatic);
  s.at2 = at2;
  return s;
}

}  // namespace mpsquake::detail
