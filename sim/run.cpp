// sim/run.cpp: running a scene (see mpsquake/sim/run.hpp): a thin user of
// mpsquake::simulation (sim/simulation.cpp), which holds the run loop.
#include "mpsquake/sim/run.hpp"

#include <cstdio>
#include <string>

#include "mpsquake/failure_solver.hpp"
#include "mpsquake/sim/result_folder.hpp"
#include "mpsquake/sim/run_estimate.hpp"
#include "mpsquake/sim/simulation.hpp"
#include "run_internal.hpp"

#ifndef MPSQUAKE_REVISION
#define MPSQUAKE_REVISION "unknown"
#endif

namespace mpsquake {

std::string detail::fmt_time(double s) {
  char b[32];
  if (s < 120)
    std::snprintf(b, sizeof b, "%.0f s", s);
  else
    std::snprintf(b, sizeof b, "%dm%02ds", int(s) / 60, int(s) % 60);
  return b;
}


template <class Real>
std::unique_ptr<result_writer> detail::open_result_writer(
    const scene& sc, std::shared_ptr<result_folder> dir, const model<Real>& m, const std::string& kernels,
    unsigned threads, double dt, double dt_limit, const std::vector<receiver_point>& rpts,
    const std::vector<std::size_t>& real, const std::string& receiver_filter) {
  run_info info;
  info.receiver_filter = receiver_filter;
  info.scene_name = sc.name;
  info.scene_path = sc.path.string();
  info.scene_text = sc.text;
  for (const std::string& o : sc.overrides) info.overrides += o + "\n";
  info.revision = MPSQUAKE_REVISION;
  info.precision = sizeof(Real) == 8 ? "double" : "float";
  info.kernels = kernels;
  info.threads = threads;
  info.D = m.D;
  info.dt = dt;
  info.dt_limit = dt_limit;
  info.particles = m.particles();
  std::vector<std::int32_t> id, mat;
  std::vector<double> x0, y0;
  for (std::size_t i : real) {
    id.push_back(m.id[i]);
    mat.push_back(m.mat[i]);
    x0.push_back(m.x0[i]);
    y0.push_back(m.y0[i]);
  }
  return std::make_unique<result_writer>(std::move(dir), info, rpts, id, x0, y0, mat);
}
template std::unique_ptr<result_writer> detail::open_result_writer<float>(
    const scene&, std::shared_ptr<result_folder>, const model<float>&, const std::string&, unsigned, double,
    double, const std::vector<receiver_point>&, const std::vector<std::size_t>&,
    const std::string&);
template std::unique_ptr<result_writer> detail::open_result_writer<double>(
    const scene&, std::shared_ptr<result_folder>, const model<double>&, const std::string&, unsigned, double,
    double, const std::vector<receiver_point>&, const std::vector<std::size_t>&,
    const std::string&);

run_result run_scene(const scene& sc, const run_options& opt) {
  simulation_options so;
  so.threads = opt.threads;
  so.kernels = opt.kernels;
  so.stop = opt.stop;
  so.progress = opt.progress;
  so.progress_interval = opt.progress_interval;
  so.unchecked_dt_scale = opt.unchecked_dt_scale;
  so.check_limits = opt.check_limits;
  if (opt.check_limits) check_fits(estimate_run(sc), sc, machine_limits(opt.out));
  simulation s(sc, so);
  if (opt.folder)
    s.attach_output(opt.folder);
  else if (!opt.out.empty())
    s.attach_output(result_folder::acquire(opt.out, opt.overwrite));
  s.run();
  s.finish();
  if (!s.unstable().empty()) throw instability_error(s.unstable());
  return s.result();
}

}  // namespace mpsquake
