// The result files (sim/output.cpp, docs/result-files.md): a small run
// written and read back with the HDF5 C API (datasets, shapes, types,
// values, attributes), receivers.csv (header, digits), result.xmf (well
// formed, every HDF reference an existing dataset of the stated shape, one
// grid per snapshot); runs that stop part way (destructor without finish(),
// SIGKILL of a writing child process at arbitrary points); I/O errors
// (message names the file, HDF5 prints nothing); the files opened by h5py
// and ParaView and plotted by scripts/plot_receivers.py when
// /usr/bin/python3 has them.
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

namespace {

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
  std::string h = "t";
  for (const receiver_point& r : test_receivers()) h += "," + r.name + "_ax," + r.name + "_ay";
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

}  // namespace

// ------------------------------------------------------------------ tests

TEST_CASE("result files of a small run read back", "[output]") {
  const fs::path dir = fresh_dir("complete") / "nested";  // parents created
  const run_data rd;
  const std::size_t n_samples = 7, n_snapshots = 3;
  {
    result_writer w(dir, test_info(), test_receivers(), rd.id, rd.x0, rd.y0, rd.material);
    CHECK(w.directory() == dir);
    for (std::size_t k = 0; k < n_samples; ++k) {
      add_sample_k(w, k, 3);
      if (k % 3 == 0) add_snapshot_k(w, k / 3);
    }
    run_stats s;
    s.steps = 560;
    s.simulated_time = 0.07;
    s.wall_seconds = 1.5;
    s.particle_steps_per_second = 1.12e5;
    s.completed = true;
    w.finish(s);
    CHECK_THROWS_AS(add_sample_k(w, n_samples, 3), std::logic_error);
    CHECK_THROWS_AS(w.finish(s), std::logic_error);
  }
  CHECK(!fs::exists(dir / "result.xmf.tmp"));
  // a completed run: the final names only, the lock file gone with the writer
  for (const char* part : {"result.h5.part", "receivers.csv.part", "result.xmf.part", ".mpsquake.lock"})
    CHECK(!fs::exists(dir / part));

  h5_file f(dir / "result.h5");
  REQUIRE(f.id >= 0);
  const hid_t root = f.id;

  SECTION("run attributes") {
    CHECK(attr_string(root, "scene_name") == "unit-output");
    CHECK(attr_string(root, "scene_path") == "cases/unit-output.toml");
    CHECK(attr_string(root, "scene_text") == test_info().scene_text);  // 100 kB: no 64 kB limit
    CHECK(attr_string(root, "overrides") == test_info().overrides);
    CHECK(attr_string(root, "revision") == "v0.1.0-test");
    CHECK(attr_string(root, "precision") == "double");
    CHECK(attr_string(root, "kernels") == "avx2");
    CHECK(attr_double(root, "threads") == 2);
    CHECK(attr_double(root, "D") == 1.0);
    CHECK(attr_double(root, "dt") == 1.25e-4);
    CHECK(attr_double(root, "dt_limit") == 1.4e-4);
    CHECK(attr_double(root, "particles") == double(n_particles));
    CHECK(attr_double(root, "steps") == 560);
    CHECK(attr_double(root, "simulated_time") == 0.07);
    CHECK(attr_double(root, "wall_seconds") == 1.5);
    CHECK(attr_double(root, "particle_steps_per_second") == 1.12e5);
    CHECK(attr_double(root, "completed") == 1);
    CHECK(attr_string(root, "format").rfind("mpsquake result 1", 0) == 0);
    CHECK(attr_string(root, "created").size() == 20);  // 2024-01-02T03:04:05Z
  }
  SECTION("receivers") {
    CHECK(read_strings(root, "/receivers/names") ==
          std::vector<std::string>{"slope-top", "mid-face", "toe"});
    CHECK(read_f8(root, "/receivers/x") == std::vector<double>{10.5, 15.0, 19.5});
    CHECK(read_f8(root, "/receivers/y") == std::vector<double>{14.0, 7.0, 0.5});
    CHECK(check_receivers(root, n_samples) == n_samples);
    CHECK(shape(root, "/receivers/acceleration")[0] == n_samples);
    const hid_t d = H5Dopen2(root, "/receivers/acceleration", H5P_DEFAULT);
    CHECK(attr_string(d, "units") == "m/s2");
    H5Dclose(d);
  }
  SECTION("particles and snapshots") {
    check_particles(root, rd);
    CHECK(attr_double(root, "/snapshots", "count") == double(n_snapshots));
    hsize_t links = 0;
    const hid_t g = H5Gopen2(root, "/snapshots", H5P_DEFAULT);
    H5Gget_num_objs(g, &links);
    H5Gclose(g);
    CHECK(links == n_snapshots);
    for (std::size_t k = 0; k < n_snapshots; ++k) check_snapshot(root, k, rd);
  }
  SECTION("receivers.csv") { CHECK(check_csv(dir) == n_samples); }
  SECTION("result.xmf") {
    CHECK(check_xmf(dir, root) == std::vector<double>{0.0, 0.05, 0.1});
  }
  SECTION("h5py reads it (optional)") {
    if (!have_python_module("h5py")) {
      WARN("no h5py in /usr/bin/python3: skipped");
      return;
    }
    const std::string cmd = "/usr/bin/python3 " + (source_dir / "output" / "check_h5py.py").string() +
                            " " + dir.string() + " 7 3 300";
    CHECK(std::system(cmd.c_str()) == 0);
  }
  SECTION("ParaView opens result.xmf (optional)") {
    if (!have_python_module("paraview.simple")) {
      WARN("no paraview in /usr/bin/python3: skipped");
      return;
    }
    const std::string cmd = "/usr/bin/python3 " + (source_dir / "output" / "check_paraview.py").string() +
                            " " + (dir / "result.xmf").string() + " 3 300";
    CHECK(std::system(cmd.c_str()) == 0);
  }
  SECTION("plot_receivers.py draws it (optional)") {
    if (!have_python_module("matplotlib")) {
      WARN("no matplotlib in /usr/bin/python3: skipped");
      return;
    }
    // a reference of the same layout, with comment lines and one receiver fewer
    {
      std::ofstream ref(dir / "ref.csv");
      ref << "# a reference\n# t in s\nt,toe_ax,toe_ay,slope-top_ax,slope-top_ay\n";
      for (int k = 0; k < 13; ++k) ref << 0.005 * k << ",0.1,0.2,0.3," << 0.01 * k << "\n";
    }
    const fs::path script = source_dir.parent_path().parent_path() / "scripts" / "plot_receivers.py";
    const std::string cmd = script.string() + " " + dir.string() + " --ref " +
                            (dir / "ref.csv").string() + " --ref-label FEM --out " +
                            (dir / "plot.png").string() + " >/dev/null 2>&1";
    REQUIRE(std::system(cmd.c_str()) == 0);
    CHECK(slurp(dir / "plot.png").substr(0, 8) == "\x89PNG\r\n\x1a\n");
  }
}

TEST_CASE("a writer destroyed without finish() leaves an interrupted run", "[output]") {
  const fs::path dir = fresh_dir("interrupted");
  const run_data rd;
  {
    result_writer w(dir, test_info(), test_receivers(), rd.id, rd.x0, rd.y0, rd.material);
    for (std::size_t k = 0; k < 4; ++k) add_sample_k(w, k, 3);
    add_snapshot_k(w, 0);
    add_snapshot_k(w, 1);
    CHECK(fs::exists(dir / ".mpsquake.lock"));  // the directory is held while the writer lives
  }
  // not completed: the files keep their .part names, and none has the final one
  for (const char* final_name : {"result.h5", "receivers.csv", "result.xmf"})
    CHECK(!fs::exists(dir / final_name));
  h5_file f(dir / "result.h5.part");
  REQUIRE(f.id >= 0);
  CHECK(attr_double(f.id, "completed") == 0);
  CHECK(attr_double(f.id, "steps") == 0);                   // not known to the writer
  CHECK(attr_double(f.id, "simulated_time") == 0.05);       // the last time written
  CHECK(attr_double(f.id, "wall_seconds") >= 0);
  CHECK(check_receivers(f.id, 4) == 4);
  check_snapshot(f.id, 1, rd);
  CHECK(check_xmf(dir, f.id, "result.xmf.part", "result.h5.part").size() == 2);
  CHECK(check_csv(dir, "receivers.csv.part") == 4);
}

TEST_CASE("broken bonds in result.xmf: a Polyline over the reference positions", "[output]") {
  const fs::path dir = fresh_dir("broken");
  const run_data rd;
  const std::vector<std::int32_t> pairs = {0, 1, 5, 6};  // two broken bonds in snapshot 1
  {
    result_writer w(dir, test_info(), test_receivers(), rd.id, rd.x0, rd.y0, rd.material);
    std::vector<double> v(n_particles, 0.0);
    for (std::size_t k = 0; k < 2; ++k) {
      add_sample_k(w, k, 3);
      snapshot_fields f{v, v, v, v, v, v, v, v, v, {}, true};
      if (k == 1) f.broken = pairs;
      w.add_snapshot(0.05 * double(k), f);
    }
    // while the run goes, the .part XMF names the .part HDF5 file
    h5_file part(dir / "result.h5.part");
    REQUIRE(part.id >= 0);
    CHECK(check_xmf(dir, part.id, "result.xmf.part", "result.h5.part").size() == 2);
    run_stats done;
    done.completed = true;
    w.finish(done);
  }
  h5_file f(dir / "result.h5");
  REQUIRE(f.id >= 0);
  CHECK(shape(f.id, "/particles/xyz0") == (std::vector<hsize_t>{n_particles, 3}));
  CHECK(shape(f.id, "/snapshots/000001/broken") == (std::vector<hsize_t>{2, 2}));
  CHECK(check_xmf(dir, f.id) == std::vector<double>{0.0, 0.05});
  const std::string text = slurp(dir / "result.xmf");
  CHECK(text.find("NumberOfElements=\"2\" NodesPerElement=\"2\"") != std::string::npos);
  CHECK(text.find("result.h5:/snapshots/000001/broken") != std::string::npos);
  CHECK(text.find("result.h5:/particles/xyz0") != std::string::npos);
  CHECK(text.find("result.h5.part") == std::string::npos);  // rewritten for the final name
}

TEST_CASE("a run without receivers or snapshots", "[output]") {
  const fs::path dir = fresh_dir("empty");
  const run_data rd;
  {
    result_writer w(dir, test_info(), {}, rd.id, rd.x0, rd.y0, rd.material);
    for (int k = 0; k < 3; ++k) w.add_sample(0.01 * k, {}, {}, {});
    run_stats done;
    done.completed = true;
    w.finish(done);
  }
  CHECK(slurp(dir / "receivers.csv") == "t\n0\n0.01\n0.02\n");
  CHECK(!fs::exists(dir / "result.xmf"));  // written with the first snapshot
  CHECK(!fs::exists(dir / "result.xmf.part"));
  h5_file f(dir / "result.h5");
  REQUIRE(f.id >= 0);
  CHECK(shape(f.id, "/receivers/t") == std::vector<hsize_t>{3});
  CHECK(shape(f.id, "/receivers/acceleration") == (std::vector<hsize_t>{3, 0, 2}));
  CHECK(attr_double(f.id, "/snapshots", "count") == 0);
}

TEST_CASE("result_writer: bad arguments and I/O failures", "[output]") {
  const fs::path base = fresh_dir("errors");
  fs::create_directories(base);
  const run_data rd;
  auto make = [&](const fs::path& dir, std::vector<receiver_point> r = test_receivers()) {
    result_writer w(dir, test_info(), std::move(r), rd.id, rd.x0, rd.y0, rd.material);
  };
  auto message_of = [&](const fs::path& dir) {
    std::string msg;
    const std::string err = capture_stderr([&] {
      try {
        make(dir);
      } catch (const std::runtime_error& e) {
        msg = e.what();
      }
    });
    CHECK(err.empty());  // HDF5's own error stack is not printed
    return msg;
  };

  SECTION("output directory under a regular file") {
    std::ofstream(base / "file") << "x";
    const std::string msg = message_of(base / "file" / "out");
    CHECK_THAT(msg, Catch::Contains((base / "file" / "out").string()) &&
                        Catch::Contains("cannot create the directory"));
  }
  // the obstacles below are put in place after the directory was taken
  // (result_folder refuses a directory that already has files of these names)
  auto message_in = [&](const fs::path& dir, const fs::path& obstacle) {
    std::string msg;
    const std::string err = capture_stderr([&] {
      try {
        auto folder = result_folder::acquire(dir, false);
        fs::create_directories(obstacle);
        result_writer w(folder, test_info(), test_receivers(), rd.id, rd.x0, rd.y0, rd.material);
      } catch (const std::runtime_error& e) {
        msg = e.what();
      }
    });
    CHECK(err.empty());
    return msg;
  };
  SECTION("receivers.csv.part not writable") {
    const std::string msg = message_in(base / "csv", base / "csv" / "receivers.csv.part");
    CHECK_THAT(msg, Catch::Contains("receivers.csv.part") && Catch::Contains("cannot create the file"));
  }
  SECTION("result.h5.part not writable") {
    const std::string msg = message_in(base / "h5", base / "h5" / "result.h5.part");
    CHECK_THAT(msg, Catch::Contains((base / "h5" / "result.h5.part").string()) &&
                        Catch::Contains("cannot create the file"));
  }
  SECTION("a directory holding another run's files is refused, their files untouched") {
    const fs::path dir = base / "old";
    fs::create_directories(dir);
    std::ofstream(dir / "result.h5") << "old";
    const std::string msg = message_of(dir);
    CHECK_THAT(msg, Catch::Contains(dir.string()) && Catch::Contains("holds the results of an earlier run") &&
                        Catch::Contains("--overwrite"));
    CHECK(slurp(dir / "result.h5") == "old");
    CHECK(!fs::exists(dir / "result.h5.part"));
  }
  SECTION("result.xmf not replaceable") {
    const fs::path dir = base / "xmf";
    auto folder = result_folder::acquire(dir, false);
    fs::create_directories(dir / "result.xmf.part" / "occupied");  // rename over a non-empty directory fails
    result_writer w(folder, test_info(), test_receivers(), rd.id, rd.x0, rd.y0, rd.material);
    add_sample_k(w, 0, 3);
    try {
      add_snapshot_k(w, 0);
      FAIL("no exception");
    } catch (const std::runtime_error& e) {
      CHECK_THAT(e.what(), Catch::Contains("result.xmf"));
    }
  }
  SECTION("a second writer into the same directory") {
    const fs::path dir = base / "twice";
    result_writer w(dir, test_info(), test_receivers(), rd.id, rd.x0, rd.y0, rd.material);
    add_sample_k(w, 0, 3);
    const std::string msg = message_of(dir);
    CHECK_THAT(msg, Catch::Contains(dir.string()) && Catch::Contains("in use by another mpsquake run"));
    add_sample_k(w, 1, 3);  // the first writer's files untouched
    run_stats done;
    done.completed = true;
    w.finish(done);
    CHECK(check_csv(dir) == 2);
  }
  SECTION("bad arguments") {
    CHECK_THROWS_AS(make(base / "a", {{"a,b", 0, 0}}), std::invalid_argument);
    CHECK_THROWS_AS(make(base / "a", {{"a", 0, 0}, {"a", 1, 1}}), std::invalid_argument);
    CHECK_THROWS_AS(make(base / "a", {{"", 0, 0}}), std::invalid_argument);
    const std::vector<double> short_x0(rd.x0.begin(), rd.x0.end() - 1);
    CHECK_THROWS_AS(result_writer(base / "a", test_info(), test_receivers(), rd.id, short_x0, rd.y0,
                                  rd.material),
                    std::invalid_argument);
    result_writer w(base / "b", test_info(), test_receivers(), rd.id, rd.x0, rd.y0, rd.material);
    const std::vector<double> five(5, 0.0), six(6, 0.0);
    CHECK_THROWS_AS(w.add_sample(0, five, six, six), std::invalid_argument);
    const std::vector<double> few(10, 0.0), all(n_particles, 0.0);
    snapshot_fields sf{all, all, all, all, all, all, all, few, all, {}, false};
    CHECK_THROWS_WITH(w.add_snapshot(0, sf), Catch::Contains("syy"));
  }
}

// ------------------------------------------------------------ kill test

namespace {

// The child: writes samples (a snapshot every `every` samples) until killed,
// reporting on `report` after each append returned (its flush completed):
// one byte 's' per sample, 'n' per snapshot.
[[noreturn]] void writer_child(const fs::path& dir, int report, std::size_t every) {
  try {
    const run_data rd;
    result_writer w(dir, test_info(), test_receivers(), rd.id, rd.x0, rd.y0, rd.material);
    for (std::size_t k = 0; k < 1000000; ++k) {
      add_sample_k(w, k, 3);
      if (::write(report, "s", 1) != 1) ::_exit(3);
      if (every > 0 && k % every == every - 1) {
        add_snapshot_k(w, k / every);
        if (::write(report, "n", 1) != 1) ::_exit(3);
      }
    }
  } catch (...) {
    ::_exit(2);
  }
  ::_exit(4);  // never killed
}

struct kill_result {
  std::size_t samples = 0, snapshots = 0;  // reported before the kill
};

// Forks a writer, reads its reports until `samples` samples were flushed,
// then SIGKILLs it at once. The child does not wait for the parent: by then
// it is a few appends further, at an arbitrary point of one.
kill_result run_and_kill(const fs::path& dir, std::size_t samples, std::size_t every) {
  int fds[2];
  REQUIRE(::pipe(fds) == 0);
  std::fflush(nullptr);
  const pid_t pid = ::fork();
  REQUIRE(pid >= 0);
  if (pid == 0) {
    ::close(fds[0]);
    writer_child(dir, fds[1], every);
  }
  ::close(fds[1]);
  kill_result r;
  char c = 0;
  while (r.samples < samples && ::read(fds[0], &c, 1) == 1) {
    if (c == 's') ++r.samples;
    if (c == 'n') ++r.snapshots;
  }
  ::kill(pid, SIGKILL);
  int status = 0;
  ::waitpid(pid, &status, 0);
  ::close(fds[0]);
  INFO("child exit status " << (WIFEXITED(status) ? WEXITSTATUS(status) : -1));
  REQUIRE(WIFSIGNALED(status));
  REQUIRE(WTERMSIG(status) == SIGKILL);
  REQUIRE(r.samples == samples);
  return r;
}

// Everything reported before the kill is there and readable, and the files
// are consistent: every snapshot counted is complete, the XMF names only
// existing datasets, the CSV has only complete rows.
void check_killed(const fs::path& dir, const kill_result& r) {
  const run_data rd;
  CHECK(!fs::exists(dir / "result.h5"));  // never the final name before finish()
  h5_file f(dir / "result.h5.part");
  REQUIRE(f.id >= 0);  // opens as is: no h5clear needed
  CHECK(attr_double(f.id, "completed") == 0);
  const std::size_t n = check_receivers(f.id, r.samples);
  const double count = attr_double(f.id, "/snapshots", "count");
  REQUIRE(count >= double(r.snapshots));
  for (std::size_t k = 0; k < std::size_t(count); ++k) check_snapshot(f.id, k, rd);
  if (count > 0) {  // the XMF is rewritten after the flush that counted the snapshot
    const std::size_t grids = check_xmf(dir, f.id, "result.xmf.part", "result.h5.part").size();
    CHECK(grids >= r.snapshots);
    CHECK(double(grids) <= count);
    CHECK(double(grids) >= count - 1);
  }
  // the CSV row goes out before the HDF5 append: at most one row ahead
  const std::size_t rows = check_csv(dir, "receivers.csv.part");
  CHECK(rows >= n);
  CHECK(rows <= n + 1);
}

}  // namespace

TEST_CASE("a writer killed by SIGKILL leaves readable files", "[output][kill]") {
  // Kills land at arbitrary points of the next append: in the CSV write,
  // in the HDF5 appends, in a flush, in a snapshot, in the XMF rewrite.
  const std::size_t counts[] = {1, 5, 37, 120, 301};
  for (std::size_t i = 0; i < std::size(counts); ++i) {
    const fs::path dir = fresh_dir("killed-" + std::to_string(i));
    INFO("killed after " << counts[i] << " samples");
    const kill_result r = run_and_kill(dir, counts[i], 4);
    check_killed(dir, r);
    if (i + 1 == std::size(counts) && have_python_module("h5py")) {
      const std::string cmd = "/usr/bin/python3 " + (source_dir / "output" / "check_h5py.py").string() +
                              " " + dir.string() + " " + std::to_string(r.samples) + " " +
                              std::to_string(r.snapshots) + " 300 --killed";
      CHECK(std::system(cmd.c_str()) == 0);
    }
  }
}

// Many kills, most of them inside an H5Fflush (the writer does little
// else): whether a kill in the middle of a flush can leave files that do not
// read back. Not run by default (about 30 s): `sim_output "[.stress]"`.
TEST_CASE("kill stress", "[.stress]") {
  const int rounds = 300;
  for (int i = 0; i < rounds; ++i) {
    const fs::path dir = fresh_dir("stress");
    const std::size_t samples = std::size_t(1 + (i * 7919) % 400);
    INFO("round " << i << ", killed after " << samples << " samples");
    const kill_result r = run_and_kill(dir, samples, std::size_t(2 + i % 5));
    check_killed(dir, r);
  }
}
