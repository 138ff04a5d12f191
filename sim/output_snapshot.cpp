// sim/output_snapshot.cpp: result_writer's snapshots and stage report
// (docs/result-files.md; the writer in sim/output.cpp).
#include "output_impl.hpp"

namespace mpsquake {

using namespace h5glue;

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
  p.broken_pairs.push_back(f.has_broken ? (long long)(f.broken.size() / 2) : -1);
  p.last_t = std::max(p.last_t, t);
  p.write_xmf(p.h5_path, p.xmf_path);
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


}  // namespace mpsquake
