// mpsquake/sim/output.hpp: the result files of `mpsquake run` (sim/output.cpp).
//
// Into the output directory:
//   receivers.csv  header t,<name>_ax,<name>_ay,... in the scene's receiver
//                  order, accelerations in m/s2, one row per sample; flushed
//                  row by row;
//   result.h5      /receivers/{t, names, x, y, acceleration, velocity,
//                  displacement} (extendable, [samples][receivers][2]),
//                  /particles/{id, x0, y0, material} (fixed), and
//                  /snapshots/<k>/{t, ux, uy, vx, vy, theta, p, sxx, syy, sxy}
//                  per snapshot; attributes: scene text, code revision,
//                  time step, stable step, run statistics;
//   result.xmf     XDMF 2 temporal collections of the snapshots (a
//                  Polyvertex grid over x0 + u; the broken bonds as a
//                  Polyline over x0), opened by ParaView as an animated
//                  particle field; rewritten after every snapshot.
// While the run is going the three files are receivers.csv.part,
// result.h5.part and result.xmf.part; finish() of a completed run renames
// them (result.h5 last). Every append is flushed (H5Fflush, the CSV row, the
// XMF rewrite), so a run stopped or killed part way leaves readable .part
// files with everything written so far. The directory is held by a
// result_folder (mpsquake/sim/result_folder.hpp) for the writer's lifetime.
#pragma once
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <span>
#include <string>
#include <vector>

namespace mpsquake {

class result_folder;

struct run_info {
  std::string scene_name;
  std::string scene_path;
  std::string scene_text;       ///< the scene file as read
  std::string overrides;        ///< the --set values, one per line
  std::string revision;         ///< code revision (git describe), "unknown" if not known
  std::string precision;        ///< "double" / "float"
  std::string kernels;          ///< instruction set of the kernels
  unsigned threads = 0;
  double D = 0;
  double dt = 0;                ///< time step used (s)
  double dt_limit = 0;          ///< estimated stable step (s)
  std::size_t particles = 0;
  /// How the receiver records were decimated (receiver_history::filter):
  /// the /receivers attribute `filter`.
  std::string receiver_filter;
};

struct run_stats {
  std::size_t steps = 0;
  double simulated_time = 0;    ///< s
  double wall_seconds = 0;      ///< of the time stepping
  double particle_steps_per_second = 0;
  bool completed = false;       ///< false when interrupted
};

/// Particle fields of one snapshot, real particles only, in the order of
/// the `x0`, `y0` given to the writer. Stress in Pa (tension positive),
/// p the MPS pressure of Eq. 13.
struct snapshot_fields {
  std::span<const double> ux, uy, vx, vy, theta, p, sxx, syy, sxy;
  /// Broken bonds (scenes with failure): pairs of particle positions in the
  /// snapshot order, flattened (i0, j0, i1, j1, ...); written as
  /// /snapshots/<k>/broken, int32 [pairs][2], when the scene has failure.
  std::span<const std::int32_t> broken;
  bool has_broken = false;
};

/// The per-stage report of a collapse run (/collapse in result.h5; see
/// docs/result-files.md), one entry per stage of the table motion so far.
struct collapse_report {
  std::vector<std::int32_t> stage;         ///< 1, 2, ...
  std::vector<double> amplitude;           ///< m/s2
  std::vector<double> t_end;               ///< s
  std::vector<double> slope_top_ux;        ///< m, permanent, relative to the table
  std::vector<double> slope_top_uy;        ///< m
  std::vector<std::int64_t> slipping;      ///< bonds slipping in the stage's last step
  std::vector<std::int64_t> broken;        ///< bonds broken so far
  std::vector<std::int64_t> contacts;      ///< contacts at the stage end
  std::vector<std::int32_t> snapshot;      ///< snapshot index written at the stage end
  std::vector<double> particle_steps_per_second;  ///< of the stage's stepping (wall time)
  std::vector<double> contact_share;       ///< share of the stage's step time in contact detection and contacts
  std::int32_t collapse_stage = 0;         ///< first stage over the threshold; 0: none
  double threshold = 0;                    ///< m
  std::string receiver;                    ///< the slope-top receiver's name
};

struct receiver_point {
  std::string name;
  double x = 0;  ///< the position of the particle used (m)
  double y = 0;
};

/// For a program that writes results, first thing in main(): turns off
/// HDF5's automatic error printing (H5Eset_auto2; every HDF5 failure of the
/// writer is reported by its exception, naming the file and the cause) and
/// HDF5's clean-up at exit (H5dont_atexit): after a close that failed, e.g.
/// on a full disk, HDF5 1.10's clean-up crashes or prints "infinite loop
/// closing library". The writer closes its files itself.
void quiet_hdf5_for_program();

class result_writer {
 public:
  /// Writes into a directory held by `folder` (result_folder::acquire:
  /// locked, no files of another run): creates receivers.csv.part and
  /// result.h5.part (new files, never an existing one); throws
  /// std::runtime_error naming the file on any I/O failure. id, x0, y0,
  /// material: the real particles, in the order of every snapshot.
  result_writer(std::shared_ptr<result_folder> folder, const run_info& info,
                std::vector<receiver_point> receivers, std::span<const std::int32_t> id,
                std::span<const double> x0, std::span<const double> y0,
                std::span<const std::int32_t> material);
  /// The same into `dir`, taken with result_folder::acquire(dir, false):
  /// refused when another run writes there or its files are there.
  result_writer(const std::filesystem::path& dir, const run_info& info,
                std::vector<receiver_point> receivers, std::span<const std::int32_t> id,
                std::span<const double> x0, std::span<const double> y0,
                std::span<const std::int32_t> material);
  ~result_writer();  ///< closes; writes stats as interrupted if finish() was not called
  result_writer(const result_writer&) = delete;
  result_writer& operator=(const result_writer&) = delete;

  /// One receiver sample at time t: for receiver r, acceleration (ax, ay),
  /// velocity, displacement at index 2 r, 2 r + 1 of each span.
  void add_sample(double t, std::span<const double> acc, std::span<const double> vel,
                  std::span<const double> disp);
  void add_snapshot(double t, const snapshot_fields& f);
  /// (Re)writes the /collapse group with the report so far.
  void write_collapse(const collapse_report& r);
  /// Number of snapshots written so far.
  std::size_t snapshots() const noexcept;
  /// Writes the statistics (also as attributes of result.h5) and closes.
  /// A completed run (s.completed) then renames its files from their .part
  /// names to the final ones (result.h5 last); a run that is not complete
  /// keeps the .part names.
  void finish(const run_stats& s);

  const std::filesystem::path& directory() const noexcept;

 private:
  void open(std::shared_ptr<result_folder> folder, const run_info& info,
            std::vector<receiver_point> receivers, std::span<const std::int32_t> id,
            std::span<const double> x0, std::span<const double> y0,
            std::span<const std::int32_t> material);
  struct impl;
  std::unique_ptr<impl> p_;
};

}  // namespace mpsquake
