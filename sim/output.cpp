// sim/output.cpp: the result files of `mpsquake run` (docs/result-files.md).
//
// One run per directory. The writer holds a result_folder (the directory's
// flock, taken before any file is opened; sim/result_folder.cpp) and writes
// receivers.csv.part, result.h5.part and result.xmf.part, each created new;
// finish() of a completed run renames them, result.h5 last (commit() in
// sim/output_impl.hpp). Whatever did not complete keeps the .part names.
// Below, "result.h5" etc. stand for the files as written.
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
#include "output_impl.hpp"

namespace mpsquake {

using namespace h5glue;

void quiet_hdf5_for_program() {
  H5dont_atexit();  // fails harmlessly when the library is already in use
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
}

namespace {
void check_arguments(const std::vector<receiver_point>& receivers, std::span<const std::int32_t> id,
                     std::span<const double> x0, std::span<const double> y0,
                     std::span<const std::int32_t> material) {
  const std::size_t n = id.size();
  if (x0.size() != n || y0.size() != n || material.size() != n)
    throw std::invalid_argument("result_writer: id, x0, y0, material must have the same length (" +
                                std::to_string(n) + ", " + std::to_string(x0.size()) + ", " +
                                std::to_string(y0.size()) + ", " + std::to_string(material.size()) +
                                ")");
  if (n > std::size_t(std::numeric_limits<std::int32_t>::max()))
    throw std::invalid_argument("result_writer: too many particles");
  check_receiver_names(receivers);
}
}  // namespace

result_writer::result_writer(const std::filesystem::path& dir, const run_info& info,
                             std::vector<receiver_point> receivers, std::span<const std::int32_t> id,
                             std::span<const double> x0, std::span<const double> y0,
                             std::span<const std::int32_t> material)
    : p_(std::make_unique<impl>()) {
  check_arguments(receivers, id, x0, y0, material);
  open(result_folder::acquire(dir, false), info, std::move(receivers), id, x0, y0, material);
}

result_writer::result_writer(std::shared_ptr<result_folder> folder, const run_info& info,
                             std::vector<receiver_point> receivers, std::span<const std::int32_t> id,
                             std::span<const double> x0, std::span<const double> y0,
                             std::span<const std::int32_t> material)
    : p_(std::make_unique<impl>()) {
  if (!folder) throw std::invalid_argument("result_writer: no result folder");
  check_arguments(receivers, id, x0, y0, material);
  open(std::move(folder), info, std::move(receivers), id, x0, y0, material);
}

void result_writer::open(std::shared_ptr<result_folder> folder, const run_info& info,
                         std::vector<receiver_point> receivers, std::span<const std::int32_t> id,
                         std::span<const double> x0, std::span<const double> y0,
                         std::span<const std::int32_t> material) {
  const fs::path dir = folder->path();
  impl& p = *p_;
  p.folder = std::move(folder);
  p.dir = dir;
  p.csv_final = dir / "receivers.csv";
  p.h5_final = dir / "result.h5";
  p.xmf_final = dir / "result.xmf";
  p.csv_path = dir / "receivers.csv.part";
  p.h5_path = dir / "result.h5.part";
  p.xmf_path = dir / "result.xmf.part";
  p.xmf_tmp_path = dir / "result.xmf.tmp";
  p.receivers = std::move(receivers);
  p.n = id.size();
  p.ref_x.assign(x0.begin(), x0.end());
  p.ref_y.assign(y0.begin(), y0.end());
  p.row.reserve(32 + 40 * p.receivers.size());

  hdf5_quiet quiet;
  // The folder's lock is held and it holds no run files (result_folder):
  // both files are created new (H5F_ACC_EXCL, "wx"), never truncated.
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

void result_writer::finish(const run_stats& s) {
  impl& p = *p_;
  if (p.finishing) throw std::logic_error("result_writer::finish called twice");
  p.finishing = true;
  hdf5_quiet quiet;
  p.write_stats(s);
  p.flush_h5();
  if (p.close_all() < 0) fail_h5(p.h5_path, "close failed");
  p.close_csv(true);
  if (s.completed) p.commit();
}

const std::filesystem::path& result_writer::directory() const noexcept { return p_->dir; }

}  // namespace mpsquake
