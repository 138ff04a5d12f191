// tests/sim/output_checks.hpp: what the result-file tests share (test_output.cpp,
// test_output_kill.cpp): a small run's data, the writer driven sample by
// sample, readers and checks of result.h5 (HDF5 C API), result.xmf (a small
// XML reader) and receivers.csv. Each test program includes it once.
#pragma once
#include <catch2/catch.hpp>

#include <hdf5.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "mpsquake/sim/output.hpp"
#include "mpsquake/sim/result_folder.hpp"

namespace fs = std::filesystem;
using namespace mpsquake;

namespace output_test {

// ------------------------------------------------------------ the run

constexpr std::size_t nx = 20, ny = 15, n_particles = nx * ny;
constexpr const char* field_names[] = {"ux", "uy", "vx", "vy", "theta", "p", "sxx", "syy", "sxy"};

std::vector<receiver_point> test_receivers() {
  return {{"slope-top", 10.5, 14.0}, {"mid-face", 15.0, 7.0}, {"toe", 19.5, 0.5}};
}

// Sample k of receiver r, component c of quantity q (0 acc, 1 vel, 2 disp):
// magnitudes from 1 down to 1e-24 so that printing digits matter.
double sample_value(int q, std::size_t k, std::size_t r, std::size_t c) {
  return std::sin(0.37 * double(k) + 1.1 * double(r) + 0.5 * double(c) + 2.0 * q) *
         std::pow(10.0, -8.0 * double(r) - double(q));
}

double field_value(std::size_t j, std::size_t snapshot, std::size_t i) {
  const double scale = j >= 5 ? 2.5e5 : 1e-3;  // Pa for p, stresses; m, m/s, rad otherwise
  return scale * std::sin(0.013 * double(i) * double(j + 1) + 0.7 * double(snapshot));
}

struct run_data {
  std::vector<std::int32_t> id, material;
  std::vector<double> x0, y0;
  run_data() {
    for (std::size_t j = 0; j < ny; ++j)
      for (std::size_t i = 0; i < nx; ++i) {
        id.push_back(std::int32_t(1000 + j * nx + i));
        material.push_back(std::int32_t(j < 5 ? 0 : j < 10 ? 1 : 2));
        x0.push_back(0.5 + double(i));
        y0.push_back(0.5 + double(j));
      }
  }
};

run_info test_info() {
  run_info info;
  info.scene_name = "unit-output";
  info.scene_path = "cases/unit-output.toml";
  info.scene_text = "name = \"unit-output\"\n# a long text: " + std::string(100000, 'x') + "\n";
  info.overrides = "lattice.D=1\nmaterials.0.damping=0.05";
  info.revision = "v0.1.0-test";
  info.precision = "double";
  info.kernels = "avx2";
  info.threads = 2;
  info.D = 1.0;
  info.dt = 1.25e-4;
  info.dt_limit = 1.4e-4;
  info.particles = n_particles;
  return info;
}

void add_sample_k(result_writer& w, std::size_t k, std::size_t n_receivers) {
  std::vector<double> q[3];
  for (int s = 0; s < 3; ++s)
    for (std::size_t r = 0; r < n_receivers; ++r)
      for (std::size_t c = 0; c < 2; ++c) q[s].push_back(sample_value(s, k, r, c));
  w.add_sample(0.01 * double(k), q[0], q[1], q[2]);
}

void add_snapshot_k(result_writer& w, std::size_t k) {
  std::vector<double> v[9];
  for (std::size_t j = 0; j < 9; ++j)
    for (std::size_t i = 0; i < n_particles; ++i) v[j].push_back(field_value(j, k, i));
  snapshot_fields f{v[0], v[1], v[2], v[3], v[4], v[5], v[6], v[7], v[8], {}, false};
  w.add_snapshot(0.05 * double(k), f);
}

// The files of this test process, under the temporary directory; removed
// at exit unless MPSQUAKE_KEEP_TEST_OUTPUT is set (the forked writers
// leave by _exit and remove nothing).
const fs::path& test_root() {
  struct root {
    fs::path path = fs::temp_directory_path() /
                    ("mpsquake_test_output_" + std::to_string(::getpid()));
    ~root() {
      std::error_code ec;
      if (std::getenv("MPSQUAKE_KEEP_TEST_OUTPUT") == nullptr) fs::remove_all(path, ec);
    }
  };
  static const root r;
  return r.path;
}

fs::path fresh_dir(const std::string& name) {
  const fs::path d = test_root() / name;
  fs::remove_all(d);
  return d;
}

std::string slurp(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

// ---------------------------------------------------- HDF5 read helpers

struct h5_file {
  hid_t id;
  explicit h5_file(const fs::path& p) : id(H5Fopen(p.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT)) {}
  ~h5_file() {
    if (id >= 0) H5Fclose(id);
  }
  h5_file(const h5_file&) = delete;
  h5_file& operator=(const h5_file&) = delete;
};

bool exists(hid_t f, const std::string& path) {
  // every link along the path, then the object itself
  std::string sofar;
  std::size_t pos = 1;
  while (pos <= path.size()) {
    const std::size_t next = path.find('/', pos);
    sofar = path.substr(0, next);
    if (H5Lexists(f, sofar.c_str(), H5P_DEFAULT) <= 0) return false;
    if (next == std::string::npos) break;
    pos = next + 1;
  }
  return H5Oexists_by_name(f, path.c_str(), H5P_DEFAULT) > 0;
}

std::vector<hsize_t> shape(hid_t f, const std::string& path) {
  const hid_t d = H5Dopen2(f, path.c_str(), H5P_DEFAULT);
  if (d < 0) return {};
  const hid_t s = H5Dget_space(d);
  std::vector<hsize_t> dims(std::size_t(std::max(0, H5Sget_simple_extent_ndims(s))));
  H5Sget_simple_extent_dims(s, dims.data(), nullptr);
  H5Sclose(s);
  H5Dclose(d);
  return dims;
}

// The class and size of a dataset's file type ("f4", "f8", "i4", "s").
std::string type_of(hid_t f, const std::string& path) {
  const hid_t d = H5Dopen2(f, path.c_str(), H5P_DEFAULT);
  if (d < 0) return "missing";
  const hid_t t = H5Dget_type(d);
  std::string r = "other";
  switch (H5Tget_class(t)) {
    case H5T_FLOAT: r = "f" + std::to_string(H5Tget_size(t)); break;
    case H5T_INTEGER: r = "i" + std::to_string(H5Tget_size(t)); break;
    case H5T_STRING: r = "s"; break;
    default: break;
  }
  H5Tclose(t);
  H5Dclose(d);
  return r;
}

template <class T>
std::vector<T> read(hid_t f, const std::string& path, hid_t mem_type) {
  std::size_t n = 1;
  for (hsize_t d : shape(f, path)) n *= std::size_t(d);
  std::vector<T> v(n);
  const hid_t d = H5Dopen2(f, path.c_str(), H5P_DEFAULT);
  REQUIRE(d >= 0);
  if (n > 0) REQUIRE(H5Dread(d, mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()) >= 0);
  H5Dclose(d);
  return v;
}
std::vector<double> read_f8(hid_t f, const std::string& p) { return read<double>(f, p, H5T_NATIVE_DOUBLE); }
std::vector<float> read_f4(hid_t f, const std::string& p) { return read<float>(f, p, H5T_NATIVE_FLOAT); }
std::vector<std::int32_t> read_i4(hid_t f, const std::string& p) { return read<std::int32_t>(f, p, H5T_NATIVE_INT32); }

std::vector<std::string> read_strings(hid_t f, const std::string& path) {
  const std::size_t n = std::size_t(shape(f, path).at(0));
  std::vector<char*> raw(n, nullptr);
  const hid_t d = H5Dopen2(f, path.c_str(), H5P_DEFAULT);
  const hid_t t = H5Dget_type(d);  // read in the file's own type (UTF-8)
  REQUIRE(H5Tis_variable_str(t) > 0);
  REQUIRE(H5Dread(d, t, H5S_ALL, H5S_ALL, H5P_DEFAULT, raw.data()) >= 0);
  std::vector<std::string> r;
  for (char* s : raw) {
    r.emplace_back(s);
    H5free_memory(s);
  }
  H5Tclose(t);
  H5Dclose(d);
  return r;
}

std::string attr_string(hid_t obj, const char* name) {
  const hid_t a = H5Aopen(obj, name, H5P_DEFAULT);
  if (a < 0) return "<missing>";
  const hid_t t = H5Aget_type(a);  // read in the file's own type (UTF-8)
  char* s = nullptr;
  std::string r = "<unreadable>";
  if (H5Tis_variable_str(t) > 0 && H5Aread(a, t, &s) >= 0 && s != nullptr) {
    r = s;
    H5free_memory(s);
  }
  H5Tclose(t);
  H5Aclose(a);
  return r;
}

double attr_double(hid_t obj, const char* name) {
  const hid_t a = H5Aopen(obj, name, H5P_DEFAULT);
  double v = std::nan("");
  if (a >= 0) {
    H5Aread(a, H5T_NATIVE_DOUBLE, &v);  // converts from any numeric type
    H5Aclose(a);
  }
  return v;
}

double attr_double(hid_t f, const char* obj, const char* name) {
  const hid_t o = H5Oopen(f, obj, H5P_DEFAULT);
  const double v = attr_double(o, name);
  H5Oclose(o);
  return v;
}

// ---------------------------------------------------------- XDMF check

struct xml_element {
  std::string tag;
  std::map<std::string, std::string> attrs;
  std::string text;
};

// A strict-enough XML reader for what result.xmf contains: prolog,
// doctype, comments, elements with quoted attributes, text. Fails (returns
// false with a reason) on unbalanced or malformed markup.
bool parse_xml(const std::string& s, std::vector<xml_element>& out, std::string& why) {
  std::vector<std::size_t> open;  // indices into out
  std::size_t i = 0, roots = 0;
  while (i < s.size()) {
    if (s[i] != '<') {
      const std::size_t j = s.find('<', i);
      const std::string text = s.substr(i, j - i);
      if (open.empty()) {
        if (text.find_first_not_of(" \t\r\n") != std::string::npos) return why = "text outside the root", false;
      } else {
        out[open.back()].text += text;
      }
      if (j == std::string::npos) break;
      i = j;
      continue;
    }
    if (s.compare(i, 4, "<!--") == 0) {
      const std::size_t j = s.find("-->", i);
      if (j == std::string::npos) return why = "unterminated comment", false;
      i = j + 3;
      continue;
    }
    if (s.compare(i, 2, "<?") == 0 || s.compare(i, 2, "<!") == 0) {
      if (!out.empty()) return why = "prolog after the root", false;
      const std::size_t j = s.find('>', i);
      if (j == std::string::npos) return why = "unterminated prolog", false;
      i = j + 1;
      continue;
    }
    const std::size_t j = s.find('>', i);
    if (j == std::string::npos) return why = "unterminated tag", false;
    std::string body = s.substr(i + 1, j - i - 1);
    i = j + 1;
    if (!body.empty() && body[0] == '/') {
      if (open.empty() || out[open.back()].tag != body.substr(1))
        return why = "unbalanced </" + body.substr(1) + ">", false;
      open.pop_back();
      continue;
    }
    const bool self_closing = !body.empty() && body.back() == '/';
    if (self_closing) body.pop_back();
    xml_element e;
    std::size_t k = body.find_first_of(" \t\r\n");
    e.tag = body.substr(0, k);
    if (e.tag.empty()) return why = "empty tag", false;
    while (k != std::string::npos && k < body.size()) {
      k = body.find_first_not_of(" \t\r\n", k);
      if (k == std::string::npos) break;
      const std::size_t eq = body.find('=', k);
      if (eq == std::string::npos || eq + 1 >= body.size() || body[eq + 1] != '"')
        return why = "bad attribute in <" + e.tag + ">", false;
      const std::size_t end = body.find('"', eq + 2);
      if (end == std::string::npos) return why = "unterminated attribute in <" + e.tag + ">", false;
      e.attrs[body.substr(k, eq - k)] = body.substr(eq + 2, end - eq - 2);
      k = end + 1;
    }
    if (open.empty() && ++roots > 1) return why = "two root elements", false;
    out.push_back(e);
    if (!self_closing) open.push_back(out.size() - 1);
  }
  if (!open.empty()) return why = "<" + out[open.back()].tag + "> not closed", false;
  if (roots != 1) return why = "no root element", false;
  return true;
}

std::string trim(const std::string& s) {
  const std::size_t a = s.find_first_not_of(" \t\r\n");
  if (a == std::string::npos) return "";
  return s.substr(a, s.find_last_not_of(" \t\r\n") - a + 1);
}

// result.xmf against result.h5: well formed, a temporal collection whose
// every HDF DataItem names an existing dataset of the stated dimensions and
// type. Returns the times of its grids.
std::vector<double> check_xmf(const fs::path& dir, hid_t f, const std::string& xmf = "result.xmf",
                              const std::string& h5 = "result.h5") {
  std::vector<xml_element> els;
  std::string why;
  const std::string text = slurp(dir / xmf);
  INFO(text.substr(0, 2000));
  REQUIRE(parse_xml(text, els, why));
  REQUIRE(els.at(0).tag == "Xdmf");
  CHECK(els[0].attrs["Version"] == "2.0");
  std::vector<double> times, bond_times;
  std::size_t collections = 0, items = 0, bond_items = 0;
  bool in_bonds = false;  // the "broken bonds" collection comes last
  for (const xml_element& e : els) {
    if (e.tag == "Grid" && e.attrs.count("CollectionType")) {
      ++collections;
      CHECK(e.attrs.at("CollectionType") == "Temporal");
      in_bonds = e.attrs.at("Name") == "broken bonds";
    }
    if (e.tag == "Time") (in_bonds ? bond_times : times).push_back(std::stod(e.attrs.at("Value")));
    if (e.tag == "Topology") CHECK(e.attrs.at("TopologyType") == (in_bonds ? "Polyline" : "Polyvertex"));
    if (e.tag == "Geometry") CHECK(e.attrs.at("GeometryType") == "XYZ");
    if (e.tag != "DataItem") continue;
    ++(in_bonds ? bond_items : items);
    if (in_bonds && e.attrs.at("Format") == "XML") {  // no broken bond: one zero-length segment
      CHECK(e.attrs.at("Dimensions") == "1 2");
      CHECK(trim(e.text) == "0 0");
      continue;
    }
    REQUIRE(e.attrs.at("Format") == "HDF");
    const std::string ref = trim(e.text);
    const std::size_t colon = ref.find(':');
    REQUIRE(colon != std::string::npos);
    CHECK(ref.substr(0, colon) == h5);  // relative to the .xmf
    const std::string path = ref.substr(colon + 1);
    INFO(path);
    REQUIRE(exists(f, path));
    std::string dims;
    for (hsize_t d : shape(f, path)) {
      if (!dims.empty()) dims += ' ';
      dims += std::to_string(d);
    }
    CHECK(dims == e.attrs.at("Dimensions"));
    std::string want = e.attrs.at("NumberType") == "Float" ? "f" : "i";
    want += e.attrs.at("Precision");
    CHECK(type_of(f, path) == want);
  }
  CHECK((collections == 1 || collections == 2));
  CHECK(items == times.size() * (1 + 1 + 9 + 4));  // topology, geometry, fields, fixed
  if (collections == 2) {  // the broken bonds: one grid per snapshot, topology and geometry
    CHECK(bond_times == times);
    CHECK(bond_items == 2 * times.size());
  }
  return times;
}

// ------------------------------------------------------------ CSV check

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> r;
  std::size_t a = 0;
  while (true) {
    const std::size_t b = s.find(sep, a);
    r.push_back(s.substr(a, b - a));
    if (b == std::string::npos) return r;
    a = b + 1;
  }
}

std::string expected_header() {
  std::string h = "t [s]";
  for (const receiver_point& r : test_receivers())
    h += "," + r.name + "_ax [m/s2]," + r.name + "_ay [m/s2]";
  return h;
}

// Every row of receivers.csv complete and equal to the samples written, to
// the printed digits. Returns the number of rows.
std::size_t check_csv(const fs::path& dir, const std::string& name = "receivers.csv") {
  const std::string text = slurp(dir / name);
  REQUIRE(!text.empty());
  CHECK(text.back() == '\n');  // no partial last row
  std::vector<std::string> lines = split(text, '\n');
  lines.pop_back();
  REQUIRE(lines.at(0) == expected_header());
  const std::size_t nr = test_receivers().size();
  std::size_t bad = 0;
  for (std::size_t k = 0; k + 1 < lines.size(); ++k) {
    INFO("receivers.csv line " << k + 2 << ": " << lines[k + 1]);
    const std::vector<std::string> v = split(lines[k + 1], ',');
    REQUIRE(v.size() == 1 + 2 * nr);
    if (std::abs(std::stod(v[0]) - 0.01 * double(k)) > 1e-12 * (1 + 0.01 * double(k))) ++bad;
    for (std::size_t r = 0; r < nr; ++r)
      for (std::size_t c = 0; c < 2; ++c) {
        const double want = sample_value(0, k, r, c);
        // %.9g: relative error at most 5e-9 of the value, at any magnitude
        if (!(std::abs(std::stod(v[1 + 2 * r + c]) - want) <= 5e-9 * std::abs(want))) ++bad;
      }
  }
  CHECK(bad == 0);
  return lines.size() - 1;
}

// The receiver histories of result.h5: the first `at_least` samples present
// and bitwise equal to what was written (doubles). Returns the sample count.
std::size_t check_receivers(hid_t f, std::size_t at_least) {
  const std::size_t nr = test_receivers().size();
  const std::vector<hsize_t> st = shape(f, "/receivers/t");
  REQUIRE(st.size() == 1);
  const std::size_t n = std::size_t(st[0]);
  REQUIRE(n >= at_least);
  const std::vector<double> t = read_f8(f, "/receivers/t");
  std::size_t bad_t = 0;
  for (std::size_t k = 0; k < n; ++k)
    if (t[k] != 0.01 * double(k)) ++bad_t;
  CHECK(bad_t == 0);
  const char* names[] = {"/receivers/acceleration", "/receivers/velocity", "/receivers/displacement"};
  for (int q = 0; q < 3; ++q) {
    INFO(names[q]);
    const std::vector<hsize_t> s = shape(f, names[q]);
    REQUIRE(s.size() == 3);
    REQUIRE(s[0] >= n);  // histories are appended before t
    CHECK(s[1] == nr);
    CHECK(s[2] == 2);
    CHECK(type_of(f, names[q]) == "f8");
    const std::vector<double> v = read_f8(f, names[q]);
    std::size_t bad = 0;
    for (std::size_t k = 0; k < n; ++k)
      for (std::size_t r = 0; r < nr; ++r)
        for (std::size_t c = 0; c < 2; ++c)
          if (v[(k * nr + r) * 2 + c] != sample_value(q, k, r, c)) ++bad;
    CHECK(bad == 0);
  }
  return n;
}

// Snapshot k complete: t, the nine fields as float32 of the values written,
// xyz = float(x0 + u), 0.
void check_snapshot(hid_t f, std::size_t k, const run_data& rd) {
  char g[32];
  std::snprintf(g, sizeof g, "/snapshots/%06zu", k);
  INFO(g);
  REQUIRE(exists(f, g));
  CHECK(read_f8(f, std::string(g) + "/t").at(0) == 0.05 * double(k));
  for (std::size_t j = 0; j < 9; ++j) {
    const std::string p = std::string(g) + "/" + field_names[j];
    INFO(p);
    REQUIRE(shape(f, p) == std::vector<hsize_t>{n_particles});
    CHECK(type_of(f, p) == "f4");
    const std::vector<float> v = read_f4(f, p);
    std::size_t bad = 0;
    for (std::size_t i = 0; i < n_particles; ++i)
      if (v[i] != float(field_value(j, k, i))) ++bad;
    CHECK(bad == 0);
  }
  const std::string p = std::string(g) + "/xyz";
  REQUIRE(shape(f, p) == (std::vector<hsize_t>{n_particles, 3}));
  const std::vector<float> xyz = read_f4(f, p);
  std::size_t bad = 0;
  for (std::size_t i = 0; i < n_particles; ++i)
    if (xyz[3 * i] != float(rd.x0[i] + field_value(0, k, i)) ||
        xyz[3 * i + 1] != float(rd.y0[i] + field_value(1, k, i)) || xyz[3 * i + 2] != 0.0f)
      ++bad;
  CHECK(bad == 0);
}

void check_particles(hid_t f, const run_data& rd) {
  CHECK(read_i4(f, "/particles/id") == rd.id);
  CHECK(read_i4(f, "/particles/material") == rd.material);
  CHECK(read_f8(f, "/particles/x0") == rd.x0);
  CHECK(read_f8(f, "/particles/y0") == rd.y0);
  const std::vector<std::int32_t> vertex = read_i4(f, "/particles/vertex");
  REQUIRE(vertex.size() == n_particles);
  std::size_t bad = 0;
  for (std::size_t i = 0; i < n_particles; ++i)
    if (vertex[i] != std::int32_t(i)) ++bad;
  CHECK(bad == 0);
}

bool have_python_module(const char* module) {
  if (!fs::exists("/usr/bin/python3")) return false;
  const std::string cmd = std::string("/usr/bin/python3 -c 'import ") + module + "' >/dev/null 2>&1";
  return std::system(cmd.c_str()) == 0;
}

const fs::path source_dir = fs::path(__FILE__).parent_path();

// Runs fn with stderr redirected to a file; returns what was written to it.
template <class F>
std::string capture_stderr(F&& fn) {
  const fs::path tmp = fs::temp_directory_path() / ("mpsquake_test_stderr_" + std::to_string(::getpid()));
  std::fflush(stderr);
  const int saved = ::dup(2);
  std::FILE* f = std::fopen(tmp.c_str(), "w");
  ::dup2(::fileno(f), 2);
  try {
    fn();
  } catch (...) {
    std::fflush(stderr);
    ::dup2(saved, 2);
    ::close(saved);
    std::fclose(f);
    throw;
  }
  std::fflush(stderr);
  ::dup2(saved, 2);
  ::close(saved);
  std::fclose(f);
  const std::string s = slurp(tmp);
  fs::remove(tmp);
  return s;
}

}  // namespace output_test

using namespace output_test;
