// sim/output.cpp: the result files of `mpsquake run` (docs/result-files.md).
//
// Crash safety. Every append ends with the file's own flush: the CSV row goes
// out in one write(2); result.h5 is H5Fflush'ed after each sample and each
// snapshot; result.xmf is written to a temporary file and renamed over the
// old one, after the HDF5 flush, so it only ever names flushed datasets. A
// run killed between two flushes (even by SIGKILL) leaves the state of the
// last flush on disk, and a kill inside a flush should cost at most the
// append being flushed:
//  * file-space strategy NONE (no free-space manager, no aggregators):
//    space freed during the run is never reused, so nothing the last-flushed
//    metadata points at is overwritten before the next flush;
//  * B-tree nodes that do not split in a run of ordinary length (group leaf
//    K 256, chunk-index K 256, 64 KiB chunks) and a local heap for the
//    snapshot names that never moves, so appends only add entries to
//    existing nodes in place. A split rewrites old entries into new nodes,
//    and a kill inside the flush that writes them can lose earlier objects
//    (the stress test saw it with HDF5's defaults);
//  * H5Fflush writes dirty metadata in address order (the superblock last),
//    old objects first. So t is created after the histories (its extent,
//    the sample count, is written after theirs), and a snapshot is built
//    unlinked, flushed, linked, flushed, counted, flushed;
//  * superblock version 2 (what strategy NONE needs) has no "file open for
//    writing" flag, so readers open a killed file without h5clear (SWMR's
//    version 3 superblock would need it);
//  * the extendable datasets are filled with NaN, so a region whose extent
//    reached the disk before its data reads as NaN, never as plausible 0.
// Not covered: splits in very long runs, a kill inside the flush of a
// sample that opens a new chunk (the superblock's end of file may lag the
// chunk index), power cuts (nothing is fsync'ed). docs/result-files.md has
// the details and the test results.
#include "mpsquake/sim/output.hpp"

#include <hdf5.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <limits>
#include <set>
#include <stdexcept>
#include <string>
#include <system_error>
#include <utility>

#include "hdf5_glue.hpp"
#include "xdmf.hpp"

namespace mpsquake {

namespace {

namespace fs = std::filesystem;

using namespace h5glue;

// ------------------------------------------------------------------ helpers

std::string utc_now() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

std::string errno_text(int e) { return std::error_code(e, std::generic_category()).message(); }

void check_receiver_names(const std::vector<receiver_point>& receivers) {
  std::set<std::string> seen;
  for (const receiver_point& r : receivers) {
    if (r.name.empty()) throw std::invalid_argument("result_writer: a receiver has an empty name");
    if (r.name.find_first_of(",\"\r\n") != std::string::npos)
      throw std::invalid_argument("result_writer: receiver name '" + r.name +
                                  "' contains a comma, quote or line break (it heads CSV columns)");
    if (!seen.insert(r.name).second)
      throw std::invalid_argument("result_writer: receiver name '" + r.name + "' is used twice");
  }
}

// Symbol-table leaf nodes of 2 x 256 links: /snapshots gets no split before
// 512 snapshots (cost: 20 KiB per group). Chunk B-tree nodes of 2 x 256
// chunks: with 64 KiB chunks a receiver history gets no split before 512
// chunks (420,000 samples of 5 receivers; cost: 20 KiB per time series).
constexpr unsigned group_leaf_k = 256;
constexpr unsigned chunk_btree_k = 256;

constexpr const char* field_names[] = {"ux", "uy", "vx", "vy", "theta", "p", "sxx", "syy", "sxy"};
constexpr const char* field_units[] = {"m", "m", "m/s", "m/s", "rad", "Pa", "Pa", "Pa", "Pa"};
constexpr std::size_t n_fields = std::size(field_names);

std::span<const double> field(const snapshot_fields& f, std::size_t k) {
  const std::span<const double> all[n_fields] = {f.ux, f.uy, f.vx, f.vy, f.theta,
                                                 f.p,  f.sxx, f.syy, f.sxy};
  return all[k];
}


}  // namespace

// ------------------------------------------------------------------- writer

struct result_writer::impl {
  fs::path dir, csv_path, h5_path, xmf_path, xmf_tmp_path;
  std::vector<receiver_point> receivers;
  std::size_t n = 0;  // particles
  std::vector<double> ref_x, ref_y;  // x0, y0: reference positions, for the snapshot geometry
  std::chrono::steady_clock::time_point created = std::chrono::steady_clock::now();

  std::FILE* csv = nullptr;
  std::string row;  // one CSV row, formatted before its single write

  h5_id file, receivers_t, receivers_acc, receivers_vel, receivers_disp, snapshots_group;
  std::size_t samples = 0;
  std::vector<double> snapshot_times;
  double last_t = 0;
  bool finishing = false;  // finish() entered: the destructor writes no stats
  std::vector<float> scratch;

  ~impl() {
    close_all();
    close_csv(false);
  }

  herr_t close_all() noexcept {
    herr_t st = 0;
    for (h5_id* h : {&receivers_t, &receivers_acc, &receivers_vel, &receivers_disp, &snapshots_group})
      if (h->reset() < 0) st = -1;
    if (file.reset() < 0) st = -1;
    return st;
  }

  // -------------------------------------------------------------- CSV

  void csv_write_row() {
    if (std::fwrite(row.data(), 1, row.size(), csv) != row.size() || std::fflush(csv) != 0)
      throw std::runtime_error(csv_path.string() + ": write failed: " + errno_text(errno));
  }

  void open_csv() {
    csv = std::fopen(csv_path.c_str(), "w");
    if (csv == nullptr)
      throw std::runtime_error(csv_path.string() + ": cannot create the file: " + errno_text(errno));
    row = "t";
    for (const receiver_point& r : receivers) row += "," + r.name + "_ax," + r.name + "_ay";
    row += '\n';
    csv_write_row();
  }

  void close_csv(bool check) {
    if (csv == nullptr) return;
    const int st = std::fclose(csv);
    csv = nullptr;
    if (check && st != 0)
      throw std::runtime_error(csv_path.string() + ": close failed: " + errno_text(errno));
  }

  // ------------------------------------------------------------- HDF5

  void attr_string(hid_t obj, const char* name, const std::string& value) {
    h5_id type = vlen_string_type(h5_path);
    h5_id space = checked(H5Screate(H5S_SCALAR), H5Sclose, h5_path, "cannot create a dataspace");
    const std::string what = std::string("cannot write attribute ") + name;
    h5_id a = checked(H5Acreate2(obj, name, type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT),
                      H5Aclose, h5_path, what);
    const char* p = value.c_str();
    checked(H5Awrite(a.get(), type.get(), &p), h5_path, what);
  }

  // Writes (creating on first use) a scalar numeric attribute.
  template <class T>
  void attr_scalar(hid_t obj, const char* name, hid_t file_type, hid_t mem_type, T value) {
    const std::string what = std::string("cannot write attribute ") + name;
    const htri_t exists = H5Aexists(obj, name);
    if (exists < 0) fail_h5(h5_path, what);
    h5_id a;
    if (exists > 0) {
      a = checked(H5Aopen(obj, name, H5P_DEFAULT), H5Aclose, h5_path, what);
    } else {
      h5_id space = checked(H5Screate(H5S_SCALAR), H5Sclose, h5_path, "cannot create a dataspace");
      a = checked(H5Acreate2(obj, name, file_type, space.get(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose,
                  h5_path, what);
    }
    checked(H5Awrite(a.get(), mem_type, &value), h5_path, what);
  }
  void attr_double(hid_t obj, const char* name, double v) {
    attr_scalar(obj, name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, v);
  }
  // counts as signed 64-bit: numpy turns uint64 - int into a float
  void attr_count(hid_t obj, const char* name, std::size_t v) {
    attr_scalar(obj, name, H5T_STD_I64LE, H5T_NATIVE_INT64, std::int64_t(v));
  }

  void units(hid_t obj, const std::string& u) { attr_string(obj, "units", u); }

  // A fixed 1-D dataset written whole.
  h5_id write_fixed(hid_t loc, const char* name, hid_t file_type, hid_t mem_type, const void* data,
                    std::size_t count) {
    const std::string what = std::string("cannot write dataset ") + name;
    h5_id space = make_space({hsize_t(count)}, {}, h5_path);
    h5_id d = checked(H5Dcreate2(loc, name, file_type, space.get(), H5P_DEFAULT, H5P_DEFAULT,
                                 H5P_DEFAULT),
                      H5Dclose, h5_path, what);
    if (count > 0) checked(H5Dwrite(d.get(), mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data), h5_path, what);
    return d;
  }

  // An extendable time series [0][tail...], chunked along the first axis,
  // NaN-filled.
  h5_id create_series(hid_t loc, const char* name, const dims& tail, hsize_t chunk_rows) {
    const std::string what = std::string("cannot create dataset ") + name;
    dims cur{0}, max{H5S_UNLIMITED}, chunk{chunk_rows};
    for (hsize_t t : tail) {
      cur.push_back(t);
      max.push_back(t);
      chunk.push_back(std::max<hsize_t>(t, 1));
    }
    h5_id space = make_space(cur, max, h5_path);
    h5_id dcpl = checked(H5Pcreate(H5P_DATASET_CREATE), H5Pclose, h5_path, what);
    checked(H5Pset_chunk(dcpl.get(), int(chunk.size()), chunk.data()), h5_path, what);
    const double nan = std::numeric_limits<double>::quiet_NaN();
    checked(H5Pset_fill_value(dcpl.get(), H5T_NATIVE_DOUBLE, &nan), h5_path, what);
    return checked(H5Dcreate2(loc, name, H5T_IEEE_F64LE, space.get(), H5P_DEFAULT, dcpl.get(),
                              H5P_DEFAULT),
                   H5Dclose, h5_path, what);
  }

  // Appends one row (tail elements of double) at index `row_index`.
  void append_row(const h5_id& d, const char* name, hsize_t row_index, const double* data) {
    const std::string what = std::string("cannot append to dataset ") + name;
    h5_id fspace = checked(H5Dget_space(d.get()), H5Sclose, h5_path, what);
    const int rank = H5Sget_simple_extent_ndims(fspace.get());
    if (rank < 1) fail_h5(h5_path, what);
    dims cur(std::size_t(rank), 0);
    H5Sget_simple_extent_dims(fspace.get(), cur.data(), nullptr);
    cur[0] = row_index + 1;
    checked(H5Dset_extent(d.get(), cur.data()), h5_path, what);
    fspace = checked(H5Dget_space(d.get()), H5Sclose, h5_path, what);
    dims start(cur.size(), 0), count = cur;
    start[0] = row_index;
    count[0] = 1;
    checked(H5Sselect_hyperslab(fspace.get(), H5S_SELECT_SET, start.data(), nullptr, count.data(),
                                nullptr),
            h5_path, what);
    h5_id mspace = make_space(count, {}, h5_path);
    checked(H5Dwrite(d.get(), H5T_NATIVE_DOUBLE, mspace.get(), fspace.get(), H5P_DEFAULT, data),
            h5_path, what);
  }

  // A float32 snapshot field, contiguous and uncompressed: shuffle +
  // deflate (level 1) saved 15-25 % on fields in motion, at 20 times the
  // time (150 ms against 7 ms per wave-slope snapshot); `h5repack` can
  // compress a finished file.
  void write_field(hid_t group, const char* name, const dims& shape, const float* data,
                   const char* unit) {
    const std::string what = std::string("cannot write dataset ") + name;
    h5_id space = make_space(shape, {}, h5_path);
    h5_id d = checked(H5Dcreate2(group, name, H5T_IEEE_F32LE, space.get(), H5P_DEFAULT, H5P_DEFAULT,
                                 H5P_DEFAULT),
                      H5Dclose, h5_path, what);
    if (shape[0] > 0)
      checked(H5Dwrite(d.get(), H5T_NATIVE_FLOAT, H5S_ALL, H5S_ALL, H5P_DEFAULT, data), h5_path, what);
    units(d.get(), unit);
  }

  void flush_h5() { checked(H5Fflush(file.get(), H5F_SCOPE_LOCAL), h5_path, "flush failed"); }

  void write_stats(const run_stats& s) {
    const hid_t root = file.get();
    attr_count(root, "steps", s.steps);
    attr_double(root, "simulated_time", s.simulated_time);
    attr_double(root, "wall_seconds", s.wall_seconds);
    attr_double(root, "particle_steps_per_second", s.particle_steps_per_second);
    attr_scalar(root, "completed", H5T_STD_I8LE, H5T_NATIVE_INT8, std::int8_t(s.completed ? 1 : 0));
  }

  void create_h5(const run_info& info, std::span<const std::int32_t> id, std::span<const double> x0,
                 std::span<const double> y0, std::span<const std::int32_t> material) {
    h5_id fcpl = checked(H5Pcreate(H5P_FILE_CREATE), H5Pclose, h5_path, "cannot create the file");
    // No reuse of freed space: see the crash-safety note at the top.
    checked(H5Pset_file_space_strategy(fcpl.get(), H5F_FSPACE_STRATEGY_NONE, 0, 1), h5_path,
            "cannot create the file");
    // B-tree nodes that do not split as the file grows (see the top).
    checked(H5Pset_sym_k(fcpl.get(), 16, group_leaf_k), h5_path, "cannot create the file");
    checked(H5Pset_istore_k(fcpl.get(), chunk_btree_k), h5_path, "cannot create the file");
    file = checked(H5Fcreate(h5_path.c_str(), H5F_ACC_TRUNC, fcpl.get(), H5P_DEFAULT), H5Fclose,
                   h5_path, "cannot create the file");

    const hid_t root = file.get();
    attr_string(root, "format", "mpsquake result 1 (docs/result-files.md)");
    attr_string(root, "created", utc_now());
    attr_string(root, "scene_name", info.scene_name);
    attr_string(root, "scene_path", info.scene_path);
    attr_string(root, "scene_text", info.scene_text);
    attr_string(root, "overrides", info.overrides);
    attr_string(root, "revision", info.revision.empty() ? std::string("unknown") : info.revision);
    attr_string(root, "precision", info.precision);
    attr_string(root, "kernels", info.kernels);
    attr_scalar(root, "threads", H5T_STD_U32LE, H5T_NATIVE_UINT32, std::uint32_t(info.threads));
    attr_double(root, "D", info.D);
    attr_double(root, "dt", info.dt);
    attr_double(root, "dt_limit", info.dt_limit);
    attr_count(root, "particles", n);
    write_stats(run_stats{});  // "interrupted" until finish() says otherwise

    // /particles: fixed, in the order of every snapshot
    h5_id particles = checked(H5Gcreate2(root, "particles", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
                              H5Gclose, h5_path, "cannot create group /particles");
    write_fixed(particles.get(), "id", H5T_STD_I32LE, H5T_NATIVE_INT32, id.data(), n);
    units(write_fixed(particles.get(), "x0", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, x0.data(), n).get(), "m");
    units(write_fixed(particles.get(), "y0", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, y0.data(), n).get(), "m");
    write_fixed(particles.get(), "material", H5T_STD_I32LE, H5T_NATIVE_INT32, material.data(), n);
    {  // the Polyvertex connectivity of result.xmf: 0 .. n-1
      std::vector<std::int32_t> vertex(n);
      for (std::size_t i = 0; i < n; ++i) vertex[i] = std::int32_t(i);
      write_fixed(particles.get(), "vertex", H5T_STD_I32LE, H5T_NATIVE_INT32, vertex.data(), n);
    }

    // /receivers
    const std::size_t nr = receivers.size();
    h5_id rg = checked(H5Gcreate2(root, "receivers", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
                       H5Gclose, h5_path, "cannot create group /receivers");
    {
      std::vector<const char*> names;
      std::vector<double> xs, ys;
      for (const receiver_point& r : receivers) {
        names.push_back(r.name.c_str());
        xs.push_back(r.x);
        ys.push_back(r.y);
      }
      h5_id st = vlen_string_type(h5_path);
      write_fixed(rg.get(), "names", st.get(), st.get(), names.data(), nr);
      units(write_fixed(rg.get(), "x", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, xs.data(), nr).get(), "m");
      units(write_fixed(rg.get(), "y", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, ys.data(), nr).get(), "m");
    }
    // chunks of about 64 KiB: one (partly filled) chunk per dataset is
    // rewritten by each flush
    const hsize_t rows =
        std::clamp<hsize_t>(hsize_t(65536 / (16 * std::max<std::size_t>(nr, 1))), 64, 8192);
    receivers_acc = create_series(rg.get(), "acceleration", {nr, 2}, rows);
    units(receivers_acc.get(), "m/s2");
    receivers_vel = create_series(rg.get(), "velocity", {nr, 2}, rows);
    units(receivers_vel.get(), "m/s");
    receivers_disp = create_series(rg.get(), "displacement", {nr, 2}, rows);
    units(receivers_disp.get(), "m");
    // t last: a flush writes metadata in address order, so the extent of t
    // (the sample count readers use) never reaches the disk before those of
    // the histories
    receivers_t = create_series(rg.get(), "t", {}, 8192);
    units(receivers_t.get(), "s");

    {
      // a local heap for the names of 8192 snapshots, never moved
      h5_id gcpl = checked(H5Pcreate(H5P_GROUP_CREATE), H5Pclose, h5_path,
                           "cannot create group /snapshots");
      checked(H5Pset_local_heap_size_hint(gcpl.get(), 8 * 8192), h5_path,
              "cannot create group /snapshots");
      snapshots_group = checked(H5Gcreate2(root, "snapshots", H5P_DEFAULT, gcpl.get(), H5P_DEFAULT),
                                H5Gclose, h5_path, "cannot create group /snapshots");
    }
    attr_count(snapshots_group.get(), "count", 0);
    flush_h5();
  }

  // ------------------------------------------------------------- XDMF

  void write_xmf() {
    const std::string x = xdmf_text(h5_path.filename().string(), n, snapshot_times, field_names);

    std::FILE* f = std::fopen(xmf_tmp_path.c_str(), "w");
    if (f == nullptr)
      throw std::runtime_error(xmf_tmp_path.string() + ": cannot create the file: " + errno_text(errno));
    const bool ok = std::fwrite(x.data(), 1, x.size(), f) == x.size();
    const int e = errno;
    if (std::fclose(f) != 0 || !ok) {
      const int e2 = ok ? errno : e;
      std::error_code ignore;
      fs::remove(xmf_tmp_path, ignore);
      throw std::runtime_error(xmf_tmp_path.string() + ": write failed: " + errno_text(e2));
    }
    std::error_code ec;
    fs::rename(xmf_tmp_path, xmf_path, ec);
    if (ec)
      throw std::runtime_error(xmf_path.string() + ": cannot replace it by " +
                               xmf_tmp_path.filename().string() + ": " + ec.message());
  }

  // -------------------------------------------------------- interrupted

  // The statistics of a run that did not reach finish(): what the writer
  // itself knows (the last time written, its own age).
  run_stats interrupted() const {
    run_stats s;
    s.simulated_time = last_t;
    s.wall_seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - created).count();
    s.completed = false;
    return s;
  }
};

result_writer::result_writer(const std::filesystem::path& dir, const run_info& info,
                             std::vector<receiver_point> receivers, std::span<const std::int32_t> id,
                             std::span<const double> x0, std::span<const double> y0,
                             std::span<const std::int32_t> material)
    : p_(std::make_unique<impl>()) {
  const std::size_t n = id.size();
  if (x0.size() != n || y0.size() != n || material.size() != n)
    throw std::invalid_argument("result_writer: id, x0, y0, material must have the same length (" +
                                std::to_string(n) + ", " + std::to_string(x0.size()) + ", " +
                                std::to_string(y0.size()) + ", " + std::to_string(material.size()) +
                                ")");
  if (n > std::size_t(std::numeric_limits<std::int32_t>::max()))
    throw std::invalid_argument("result_writer: too many particles");
  check_receiver_names(receivers);

  impl& p = *p_;
  p.dir = dir;
  p.csv_path = dir / "receivers.csv";
  p.h5_path = dir / "result.h5";
  p.xmf_path = dir / "result.xmf";
  p.xmf_tmp_path = dir / "result.xmf.tmp";
  p.receivers = std::move(receivers);
  p.n = n;
  p.ref_x.assign(x0.begin(), x0.end());
  p.ref_y.assign(y0.begin(), y0.end());
  p.row.reserve(32 + 40 * p.receivers.size());

  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw std::runtime_error(dir.string() + ": cannot create the output directory: " + ec.message());
  if (!fs::is_directory(dir, ec))
    throw std::runtime_error(dir.string() + ": cannot create the output directory: not a directory");

  hdf5_quiet quiet;
  // result.h5 first: HDF5's lock on it stops a second writer into the same
  // directory before it truncates anything else
  p.create_h5(info, id, x0, y0, material);
  p.open_csv();
}

result_writer::~result_writer() {
  if (!p_) return;
  impl& p = *p_;
  hdf5_quiet quiet;
  if (!p.finishing && p.file) {
    try {
      p.write_stats(p.interrupted());
      p.flush_h5();
    } catch (...) {  // a destructor reports nothing; the file keeps its last flush
    }
  }
  p.close_all();
  p.close_csv(false);
  H5Eclear2(H5E_DEFAULT);
}

void result_writer::add_sample(double t, std::span<const double> acc, std::span<const double> vel,
                               std::span<const double> disp) {
  impl& p = *p_;
  if (p.finishing) throw std::logic_error("result_writer::add_sample after finish()");
  const std::size_t m = 2 * p.receivers.size();
  if (acc.size() != m || vel.size() != m || disp.size() != m)
    throw std::invalid_argument("result_writer::add_sample: expected " + std::to_string(m) +
                                " values (2 per receiver) in acc, vel and disp");
  hdf5_quiet quiet;

  char num[40];
  std::snprintf(num, sizeof num, "%.12g", t);
  p.row = num;
  for (double a : acc) {
    std::snprintf(num, sizeof num, ",%.9g", a);
    p.row += num;
  }
  p.row += '\n';
  p.csv_write_row();

  // the histories first, t last: a reader takes len(t) as the sample count
  const hsize_t k = p.samples;
  p.append_row(p.receivers_acc, "/receivers/acceleration", k, acc.data());
  p.append_row(p.receivers_vel, "/receivers/velocity", k, vel.data());
  p.append_row(p.receivers_disp, "/receivers/displacement", k, disp.data());
  p.append_row(p.receivers_t, "/receivers/t", k, &t);
  p.flush_h5();
  ++p.samples;
  p.last_t = std::max(p.last_t, t);
}

void result_writer::add_snapshot(double t, const snapshot_fields& f) {
  impl& p = *p_;
  if (p.finishing) throw std::logic_error("result_writer::add_snapshot after finish()");
  for (std::size_t j = 0; j < n_fields; ++j)
    if (field(f, j).size() != p.n)
      throw std::invalid_argument(std::string("result_writer::add_snapshot: field ") + field_names[j] +
                                  " has " + std::to_string(field(f, j).size()) + " values, expected " +
                                  std::to_string(p.n));
  hdf5_quiet quiet;

  const std::size_t k = p.snapshot_times.size();
  const std::string name = snapshot_name(k);
  const std::string what = "cannot create group /snapshots/" + name;
  // Committed in three flushes, since one H5Fflush writes its metadata in
  // address order, old objects (the /snapshots header with `count`) before
  // new ones: (1) the group is built unlinked and flushed; (2) it is linked;
  // (3) `count` is raised. A kill anywhere leaves count <= the linked
  // snapshots, each of them complete. A group of a failed earlier attempt
  // at this snapshot is replaced.
  const htri_t exists = H5Lexists(p.snapshots_group.get(), name.c_str(), H5P_DEFAULT);
  if (exists > 0) checked(H5Ldelete(p.snapshots_group.get(), name.c_str(), H5P_DEFAULT), p.h5_path, what);
  h5_id g = checked(H5Gcreate_anon(p.file.get(), H5P_DEFAULT, H5P_DEFAULT), H5Gclose, p.h5_path, what);
  {
    h5_id space = checked(H5Screate(H5S_SCALAR), H5Sclose, p.h5_path, what);
    h5_id d = checked(H5Dcreate2(g.get(), "t", H5T_IEEE_F64LE, space.get(), H5P_DEFAULT,
                                 H5P_DEFAULT, H5P_DEFAULT),
                      H5Dclose, p.h5_path, "cannot write dataset /snapshots/" + name + "/t");
    checked(H5Dwrite(d.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, &t), p.h5_path,
            "cannot write dataset /snapshots/" + name + "/t");
    p.units(d.get(), "s");
  }
  p.scratch.resize(3 * p.n);
  for (std::size_t j = 0; j < n_fields; ++j) {
    const std::span<const double> v = field(f, j);
    for (std::size_t i = 0; i < p.n; ++i) p.scratch[i] = float(v[i]);
    p.write_field(g.get(), field_names[j], {hsize_t(p.n)}, p.scratch.data(), field_units[j]);
  }
  // current positions x0 + u, z = 0 (XDMF cannot add arrays)
  {
    for (std::size_t i = 0; i < p.n; ++i) {
      p.scratch[3 * i] = float(p.ref_x[i] + f.ux[i]);
      p.scratch[3 * i + 1] = float(p.ref_y[i] + f.uy[i]);
      p.scratch[3 * i + 2] = 0.0f;
    }
    p.write_field(g.get(), "xyz", {hsize_t(p.n), 3}, p.scratch.data(), "m");
  }
  if (f.has_broken) {
    if (f.broken.size() % 2 != 0)
      throw std::invalid_argument("result_writer::add_snapshot: broken pairs: odd count");
    const hsize_t pairs = f.broken.size() / 2;
    const std::string bw = "cannot write dataset /snapshots/" + name + "/broken";
    h5_id space = make_space({pairs, 2}, {}, p.h5_path);
    h5_id d = checked(H5Dcreate2(g.get(), "broken", H5T_STD_I32LE, space.get(), H5P_DEFAULT,
                                 H5P_DEFAULT, H5P_DEFAULT),
                      H5Dclose, p.h5_path, bw);
    if (pairs > 0)
      checked(H5Dwrite(d.get(), H5T_NATIVE_INT32, H5S_ALL, H5S_ALL, H5P_DEFAULT, f.broken.data()),
              p.h5_path, bw);
    p.attr_string(d.get(), "description", "broken bonds: pairs of particle positions in /particles order");
  }
  p.flush_h5();
  checked(H5Olink(g.get(), p.snapshots_group.get(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT),
          p.h5_path, "cannot link group /snapshots/" + name);
  g.reset();
  p.flush_h5();
  p.attr_count(p.snapshots_group.get(), "count", k + 1);
  p.flush_h5();
  p.snapshot_times.push_back(t);
  p.last_t = std::max(p.last_t, t);
  p.write_xmf();
}

std::size_t result_writer::snapshots() const noexcept { return p_->snapshot_times.size(); }

void result_writer::write_collapse(const collapse_report& r) {
  impl& p = *p_;
  if (p.finishing) throw std::logic_error("result_writer::write_collapse after finish()");
  hdf5_quiet quiet;
  const std::string what = "cannot write group /collapse";
  const hid_t root = p.file.get();
  if (H5Lexists(root, "collapse", H5P_DEFAULT) > 0)
    checked(H5Ldelete(root, "collapse", H5P_DEFAULT), p.h5_path, what);
  h5_id g = checked(H5Gcreate_anon(p.file.get(), H5P_DEFAULT, H5P_DEFAULT), H5Gclose, p.h5_path, what);
  const std::size_t n = r.stage.size();
  auto i32 = [&](const char* name, const std::vector<std::int32_t>& v, const char* unit) {
    h5_id d = p.write_fixed(g.get(), name, H5T_STD_I32LE, H5T_NATIVE_INT32, v.data(), n);
    if (*unit) p.units(d.get(), unit);
  };
  auto i64 = [&](const char* name, const std::vector<std::int64_t>& v) {
    p.write_fixed(g.get(), name, H5T_STD_I64LE, H5T_NATIVE_INT64, v.data(), n);
  };
  auto f64 = [&](const char* name, const std::vector<double>& v, const char* unit) {
    h5_id d = p.write_fixed(g.get(), name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, v.data(), n);
    p.units(d.get(), unit);
  };
  i32("stage", r.stage, "");
  f64("amplitude_m_s2", r.amplitude, "m/s2");
  f64("t_end_s", r.t_end, "s");
  f64("slope_top_ux_m", r.slope_top_ux, "m");
  f64("slope_top_uy_m", r.slope_top_uy, "m");
  i64("slipping", r.slipping);
  i64("broken", r.broken);
  i64("contacts", r.contacts);
  i32("snapshot", r.snapshot, "");
  f64("particle_steps_per_second", r.particle_steps_per_second, "1/s");
  f64("contact_share", r.contact_share, "1");
  p.attr_scalar(g.get(), "collapse_stage", H5T_STD_I32LE, H5T_NATIVE_INT32, r.collapse_stage);
  p.attr_double(g.get(), "threshold_m", r.threshold);
  p.attr_string(g.get(), "receiver", r.receiver);
  p.flush_h5();
  checked(H5Olink(g.get(), root, "collapse", H5P_DEFAULT, H5P_DEFAULT), p.h5_path, what);
  g.reset();
  p.flush_h5();
}

void result_writer::finish(const run_stats& s) {
  impl& p = *p_;
  if (p.finishing) throw std::logic_error("result_writer::finish called twice");
  p.finishing = true;
  hdf5_quiet quiet;
  p.write_stats(s);
  p.flush_h5();
  if (p.close_all() < 0) fail_h5(p.h5_path, "close failed");
  p.close_csv(true);
}

const std::filesystem::path& result_writer::directory() const noexcept { return p_->dir; }

}  // namespace mpsquake
