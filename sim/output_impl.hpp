// sim/output_impl.hpp: the state and the HDF5, CSV and XDMF primitives of
// result_writer (private to sim/; used by sim/output.cpp and
// sim/output_snapshot.cpp). The crash-safety notes are at the top of
// sim/output.cpp.
#pragma once
#include "mpsquake/sim/output.hpp"
#include "mpsquake/sim/result_folder.hpp"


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

namespace output_detail {

namespace fs = std::filesystem;

using namespace h5glue;

// ------------------------------------------------------------------ helpers

inline std::string utc_now() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

inline std::string errno_text(int e) { return std::error_code(e, std::generic_category()).message(); }

inline void check_receiver_names(const std::vector<receiver_point>& receivers) {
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

inline std::span<const double> field(const snapshot_fields& f, std::size_t k) {
  const std::span<const double> all[n_fields] = {f.ux, f.uy, f.vx, f.vy, f.theta,
                                                 f.p,  f.sxx, f.syy, f.sxy};
  return all[k];
}


}  // namespace output_detail

using namespace output_detail;

// ------------------------------------------------------------------- writer

struct result_writer::impl {
  // While the run is going the files have their .part names (csv_path,
  // h5_path, xmf_path); finish() of a completed run renames them to the
  // final ones. HDF5 and CSV messages name the file actually written.
  std::shared_ptr<result_folder> folder;  // the directory's lock, held while the writer lives
  fs::path dir, csv_path, h5_path, xmf_path, xmf_tmp_path;
  fs::path csv_final, h5_final, xmf_final;
  std::vector<receiver_point> receivers;
  std::size_t n = 0;  // particles
  std::vector<double> ref_x, ref_y;  // x0, y0: reference positions, for the snapshot geometry
  std::chrono::steady_clock::time_point created = std::chrono::steady_clock::now();

  std::FILE* csv = nullptr;
  std::string row;  // one CSV row, formatted before its single write

  h5_id file, receivers_t, receivers_acc, receivers_vel, receivers_disp, snapshots_group;
  std::size_t samples = 0;
  std::vector<double> snapshot_times;
  std::vector<long long> broken_pairs;  // per snapshot; -1: no broken dataset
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
    csv = std::fopen(csv_path.c_str(), "wx");  // never an existing file
    if (csv == nullptr)
      throw std::runtime_error(csv_path.string() + ": cannot create the file: " + errno_text(errno));
    // the units in the header, in brackets (docs/result-files.md)
    row = "t [s]";
    for (const receiver_point& r : receivers) row += "," + r.name + "_ax [m/s2]," + r.name + "_ay [m/s2]";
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

  // /particles: fixed, in the order of every snapshot
  void write_particles(hid_t root, std::span<const std::int32_t> id, std::span<const double> x0,
                       std::span<const double> y0, std::span<const std::int32_t> material) {
    h5_id particles = checked(H5Gcreate2(root, "particles", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
                              H5Gclose, h5_path, "cannot create group /particles");
    write_fixed(particles.get(), "id", H5T_STD_I32LE, H5T_NATIVE_INT32, id.data(), n);
    units(write_fixed(particles.get(), "x0", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, x0.data(), n).get(), "m");
    units(write_fixed(particles.get(), "y0", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, y0.data(), n).get(), "m");
    write_fixed(particles.get(), "material", H5T_STD_I32LE, H5T_NATIVE_INT32, material.data(), n);
    {  // reference positions x0, y0, 0: the geometry of the broken bonds in result.xmf
      std::vector<double> xyz0(3 * n, 0.0);
      for (std::size_t i = 0; i < n; ++i) {
        xyz0[3 * i] = x0[i];
        xyz0[3 * i + 1] = y0[i];
      }
      h5_id space = make_space({hsize_t(n), 3}, {}, h5_path);
      h5_id d = checked(H5Dcreate2(particles.get(), "xyz0", H5T_IEEE_F64LE, space.get(), H5P_DEFAULT,
                                   H5P_DEFAULT, H5P_DEFAULT),
                        H5Dclose, h5_path, "cannot write dataset /particles/xyz0");
      if (n > 0)
        checked(H5Dwrite(d.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, xyz0.data()), h5_path,
                "cannot write dataset /particles/xyz0");
      units(d.get(), "m");
    }
    {  // the Polyvertex connectivity of result.xmf: 0 .. n-1
      std::vector<std::int32_t> vertex(n);
      for (std::size_t i = 0; i < n; ++i) vertex[i] = std::int32_t(i);
      write_fixed(particles.get(), "vertex", H5T_STD_I32LE, H5T_NATIVE_INT32, vertex.data(), n);
    }

  }

  // /receivers: names, positions, and the histories (extendable)
  void create_receivers(hid_t root, const run_info& info) {
    const std::size_t nr = receivers.size();
    h5_id rg = checked(H5Gcreate2(root, "receivers", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
                       H5Gclose, h5_path, "cannot create group /receivers");
    if (!info.receiver_filter.empty()) attr_string(rg.get(), "filter", info.receiver_filter);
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
    file = checked(H5Fcreate(h5_path.c_str(), H5F_ACC_EXCL, fcpl.get(), H5P_DEFAULT), H5Fclose,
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

    // in this order (a flush writes metadata in address order; see the top)
    write_particles(root, id, x0, y0, material);
    create_receivers(root, info);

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

  // The XMF naming the HDF5 file `h5` (its name beside it), written to
  // result.xmf.tmp and renamed to `target`.
  void write_xmf(const fs::path& h5, const fs::path& target) {
    const std::string x = xdmf_text(h5.filename().string(), n, snapshot_times, field_names, broken_pairs);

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
    fs::rename(xmf_tmp_path, target, ec);
    if (ec)
      throw std::runtime_error(target.string() + ": cannot replace it by " +
                               xmf_tmp_path.filename().string() + ": " + ec.message());
  }

  // ------------------------------------------------------------- commit

  static void rename_or_throw(const fs::path& from, const fs::path& to) {
    std::error_code ec;
    fs::rename(from, to, ec);
    if (ec)
      throw std::runtime_error(to.string() + ": cannot rename " + from.filename().string() +
                               " to it: " + ec.message());
  }

  // A completed run's files get their final names, result.h5 last: a
  // directory with result.h5 and no .part file holds a complete run. A kill
  // in between leaves result.h5.part, so the run still reads as unfinished.
  void commit() {
    rename_or_throw(csv_path, csv_final);
    if (!snapshot_times.empty()) {
      write_xmf(h5_final, xmf_final);
      std::error_code ec;
      fs::remove(xmf_path, ec);
      if (ec) throw std::runtime_error(xmf_path.string() + ": cannot remove it: " + ec.message());
    }
    rename_or_throw(h5_path, h5_final);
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

}  // namespace mpsquake
