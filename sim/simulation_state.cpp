// sim/simulation_state.cpp: saved states (simulation::save, simulation::restore;
// the file format in docs/result-files.md, "Saved states").
//
// A restore rebuilds the simulation from the saved scene (the same lattice,
// boundary, stable step and stepper, deterministically) and then overwrites
// every array and counter that a run changes with the saved ones: the
// model's arrays in full (a scene with failure re-sorts them), the solver's
// bond state, contacts, Verlet lists and counters, and the loop's step
// index, receivers, stage report and static stage. Then the next step reads
// bitwise what the saved one would have read.
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <iterator>
#include <optional>

#include "mpsquake/failure_solver.hpp"
#include "mpsquake/solver.hpp"
#include "simulation_impl.hpp"
#include "state_archive.hpp"

namespace mpsquake {

namespace detail {

namespace {

void io_polygon(state_archive& a, polygon& p) { a.vec(p.vertices); }

void io_motion(state_archive& a, std::shared_ptr<const motion>& m) {
  bool have = m != nullptr;
  a.flag(have);
  if (!have) {
    m.reset();
    return;
  }
  motion_record r;
  if (!a.reading()) {
    r = m->record();
    if (r.kind.empty())
      throw std::invalid_argument("simulation::save: the motion \"" + m->describe() +
                                  "\" has no motion_record: a scene with it cannot be saved");
  }
  a.str(r.kind);
  a.vec(r.values);
  a.str(r.text);
  if (a.reading()) {
    try {
      m = motion_from_record(r);
    } catch (const std::exception& e) {
      a.fail(std::string("a motion of the scene: ") + e.what());
    }
  }
}

// a count of items each at least `bytes` long, checked against what is left
void io_count(state_archive& a, std::size_t& n, std::size_t now) {
  n = now;
  a.size(n);
  if (a.reading() && n > a.bytes().size()) a.fail("truncated or corrupt: a count of " + std::to_string(n));
}

}  // namespace

// Every field of the scene, in the order of scene.hpp. A field added to the
// scene must be added here (and the format version raised).
void io_scene(state_archive& a, scene& sc) {
  a.section("scene");
  std::string path = sc.path.string();
  a.str(path);
  sc.path = path;
  a.str(sc.text);
  a.strs(sc.overrides);
  a.str(sc.name);
  lattice_spec& l = sc.lattice;
  a.pod(l.D);
  a.pod(l.re_over_D);
  io_polygon(a, l.domain);
  a.pod(l.offset_x);
  a.pod(l.offset_y);
  std::size_t n = 0;
  io_count(a, n, l.materials.size());
  l.materials.resize(n);
  for (material& m : l.materials) {
    a.str(m.name);
    for (double* x : {&m.rho, &m.mu, &m.lambda, &m.damping, &m.cohesion, &m.friction_deg}) a.pod(*x);
  }
  io_count(a, n, l.regions.size());
  l.regions.resize(n);
  for (region& r : l.regions) {
    io_polygon(a, r.shape);
    a.pod(r.material);
  }
  a.pod(l.default_material);
  a.pod(l.period_x);
  a.pod(l.period_y);
  a.pod(l.order);
  a.pod(l.cell_over_D);
  a.flag(l.lattice_layout);
  a.pod(l.surface);
  a.str(sc.precision);
  a.pod(sc.f1_hz);
  a.pod(sc.f2_hz);
  a.pod(sc.damping_form);
  a.pod(sc.base);
  a.pod(sc.base_medium);
  io_motion(a, sc.input_x);
  io_motion(a, sc.input_y);
  io_count(a, n, sc.receivers.size());
  sc.receivers.resize(n);
  for (receiver_spec& r : sc.receivers) {
    a.str(r.name);
    a.pod(r.x);
    a.pod(r.y);
    a.pod(r.radius);
  }
  for (double* x : {&sc.duration, &sc.dt_factor, &sc.sample_dt, &sc.snapshot_dt}) a.pod(*x);
  a.pod(sc.filter);
  a.pod(sc.filter_cutoff_hz);
  a.flag(sc.failure.enabled);
  a.pod(sc.failure.skin_over_D);
  a.pod(sc.gravity.g);
  a.pod(sc.gravity.static_max_s);
  a.pod(sc.gravity.static_tolerance);
  a.flag(sc.container.enabled);
  io_motion(a, sc.container.table_x);
  a.str(sc.collapse.receiver);
  a.pod(sc.collapse.threshold_m);
  a.vec(sc.collapse.stage_end_s);
  a.vec(sc.collapse.stage_amplitude);
  // [biaxial] is not here: save refuses a biaxial scene (its loading state is
  // not archived); the campaigns' content hash adds its fields itself
}

template <class Real>
void io_model(state_archive& a, model<Real>& m) {
  a.same(m.n, "the particle count");
  a.same(m.stride, "the particle storage");
  a.same(m.slots, "the neighbour slots");
  a.same(m.D, "D");
  a.same(m.re, "re");
  a.same(m.n0, "n0");
  for (auto* v : {&m.x0, &m.y0}) a.vec(*v);
  for (auto* v : {&m.id, &m.mat, &m.nbonds}) a.vec(*v);
  a.vec(m.index_of_id);
  for (auto* v : {&m.inv_m, &m.inv_i, &m.mu, &m.lam}) a.vec(*v);
  for (int b = 0; b < 2; ++b)
    for (auto* v : {&m.ux[b], &m.uy[b], &m.th[b], &m.qs[b], &m.qc[b]}) a.vec(*v);
  a.pod(m.cur);
  for (auto* v : {&m.vx, &m.vy, &m.om, &m.p, &m.fx, &m.fy, &m.tq}) a.vec(*v);
  a.pod(m.rayleigh_a1);
  a.pod(m.rayleigh_a2);
  for (auto* v : {&m.damp_alpha, &m.damp_beta, &m.gx_prev, &m.gy_prev, &m.gt_prev}) a.vec(*v);
  a.pod(m.damping_form);  // the bond form: its moduli and g_beta^{n-1} (in g*_prev)
  for (auto* v : {&m.damp_mu, &m.damp_lam, &m.damp_p, &m.damp_fx, &m.damp_fy, &m.damp_tq}) a.vec(*v);
  a.vec(m.damp_full);  // the bond form's tiles: whether g*_prev holds g_beta or F there
  a.vec(m.nbr);
  for (auto* v : {&m.r0x, &m.r0y, &m.inv_r0}) a.vec(*v);
  a.flag(m.lattice_layout);
  for (auto* v : {&m.lat_r0x, &m.lat_r0y, &m.lat_inv_r0}) a.vec(*v);
  a.vec(m.runs);
  a.pod(m.order);
  if (a.reading()) {
    const std::size_t S = m.stride;
    bool ok = m.cur == 0 || m.cur == 1;
    for (auto* v : {&m.id, &m.mat, &m.nbonds}) ok = ok && v->size() == S;
    for (auto* v : {&m.inv_m, &m.mu, &m.ux[0], &m.ux[1], &m.vx, &m.p}) ok = ok && v->size() == S;
    ok = ok && m.nbr.size() == std::size_t(m.slots) * S;
    ok = ok && m.damp_full.size() == (m.bond_damped() ? S / max_lanes : 0);
    for (std::size_t i = 0; ok && i < m.n; ++i) {
      const std::int32_t id = m.id[i];
      ok = id >= 0 && std::size_t(id) < m.index_of_id.size() &&
           m.index_of_id[std::size_t(id)] == std::int32_t(i);
    }
    if (!ok) a.fail("the particle arrays do not fit the scene");
  }
}
template void io_model(state_archive&, model<float>&);
template void io_model(state_archive&, model<double>&);

void io_result(state_archive& a, run_result& r) {
  receiver_history& h = r.receivers;
  a.strs(h.names);
  a.vec(h.at);
  a.vec(h.particle);
  for (auto* v : {&h.t, &h.acc, &h.vel, &h.disp}) a.vec(*v);
  const std::size_t w = 2 * h.names.size();
  if (a.reading() && (h.at.size() != h.names.size() || h.acc.size() != w * h.t.size() ||
                      h.vel.size() != h.acc.size() || h.disp.size() != h.acc.size()))
    a.fail("the receiver history is inconsistent");
  a.pod(r.static_time);
  a.pod(r.static_broken);
  collapse_report& c = r.collapse;
  a.vec(c.stage);
  for (auto* v : {&c.amplitude, &c.t_end, &c.slope_top_ux, &c.slope_top_uy}) a.vec(*v);
  for (auto* v : {&c.slipping, &c.broken, &c.contacts}) a.vec(*v);
  a.vec(c.snapshot);
  // (particle_steps_per_second, contact_share: wall clock, saved apart)
  a.pod(c.collapse_stage);
  a.pod(c.threshold);
  a.str(c.receiver);
  a.pod(r.broken);
  a.pod(r.contacts);
  a.pod(r.contacts_formed);
  a.str(r.unstable);
  a.vec(r.broken_midpoints);
}

namespace {

// The header: magic, version, a byte-order mark, the payload's size and its
// 64-bit FNV-1a hash.
constexpr char magic[8] = {'M', 'P', 'S', 'Q', 'S', 'A', 'V', 'E'};
constexpr std::uint32_t format_version = 5;  // 2: receiver radius and filter; 3: rayleigh.form;
                                             // 4: lattice.surface_correction; 5: the bond
                                             // form's tiles (model::damp_full)
constexpr std::uint32_t byte_order = 0x01020304;
constexpr std::size_t header_bytes = 32;

std::uint64_t fnv1a(const std::string& s) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : s) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}

template <class T>
void put(std::string& s, T v) {
  s.append(reinterpret_cast<const char*>(&v), sizeof v);
}
template <class T>
T get(const std::string& s, std::size_t at) {
  T v;
  std::memcpy(&v, s.data() + at, sizeof v);
  return v;
}

[[noreturn]] void io_fail(const std::filesystem::path& f, const std::string& what, int err) {
  throw std::runtime_error(f.string() + ": " + what + (err ? std::string(": ") + std::strerror(err) : ""));
}

}  // namespace

void write_state_file(const std::filesystem::path& file, const std::string& payload) {
  std::string h(magic, sizeof magic);
  put(h, format_version);
  put(h, byte_order);
  put(h, std::uint64_t(payload.size()));
  put(h, fnv1a(payload));
  std::filesystem::path tmp = file;
  tmp += ".tmp-" + std::to_string(::getpid());
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) io_fail(tmp, "cannot create the saved state", errno);
  auto write_all = [&](const std::string& s) {
    std::size_t done = 0;
    while (done < s.size()) {
      const ssize_t k = ::write(fd, s.data() + done, s.size() - done);
      if (k < 0 && errno == EINTR) continue;
      if (k <= 0) return false;
      done += std::size_t(k);
    }
    return true;
  };
  if (!write_all(h) || !write_all(payload) || ::fsync(fd) != 0) {
    const int err = errno;
    ::close(fd);
    ::unlink(tmp.c_str());
    io_fail(tmp, "cannot write the saved state", err);
  }
  if (::close(fd) != 0) {
    const int err = errno;
    ::unlink(tmp.c_str());
    io_fail(tmp, "cannot write the saved state", err);
  }
  if (::rename(tmp.c_str(), file.c_str()) != 0) {
    const int err = errno;
    ::unlink(tmp.c_str());
    io_fail(file, "cannot rename " + tmp.string() + " to it", err);
  }
  // the rename itself on disk (best effort)
  const std::filesystem::path dir = file.has_parent_path() ? file.parent_path() : ".";
  const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd >= 0) {
    ::fsync(dfd);
    ::close(dfd);
  }
}

std::string read_state_file(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) io_fail(file, "cannot open the saved state", errno);
  std::string s((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) io_fail(file, "cannot read the saved state", errno);
  const std::string bad = ": not a usable mpsquake saved state: ";
  if (s.size() < sizeof magic || std::memcmp(s.data(), magic, sizeof magic) != 0)
    throw std::runtime_error(file.string() + bad + "no MPSQSAVE header (not a file of simulation::save)");
  if (s.size() < header_bytes)
    throw std::runtime_error(file.string() + bad + "truncated in its header (" +
                             std::to_string(s.size()) + " bytes)");
  const auto version = get<std::uint32_t>(s, 8);
  if (version != format_version)
    throw std::runtime_error(file.string() + bad + "format version " + std::to_string(version) +
                             ", this build reads version " + std::to_string(format_version));
  if (get<std::uint32_t>(s, 12) != byte_order)
    throw std::runtime_error(file.string() + bad + "written on a machine of another byte order");
  const auto size = get<std::uint64_t>(s, 16);
  if (size != s.size() - header_bytes)
    throw std::runtime_error(file.string() + bad + (size > s.size() - header_bytes ? "truncated" : "corrupt") +
                             ": the header gives " + std::to_string(size) + " bytes of state, the file has " +
                             std::to_string(s.size() - header_bytes));
  std::string payload = s.substr(header_bytes);
  if (fnv1a(payload) != get<std::uint64_t>(s, 24))
    throw std::runtime_error(file.string() + bad + "corrupt: the checksum does not match the contents");
  return payload;
}

}  // namespace detail

// --- the solvers' state ------------------------------------------------------

template <class Real>
void elastic_solver<Real>::io_state(detail::state_archive& a) {
  a.same(m_.stride, "the particle storage");
  a.same(dt_, "the time step");
  a.pod(time_);
  a.size(steps_);
  a.same(boundaries_.size(), "the boundaries");
  for (boundary_data& b : boundaries_) {
    a.same(b.index.size(), "a boundary's particles");
    a.vec(b.index);
    for (auto* v : {&b.rate_x, &b.rate_y, &b.fx, &b.fy, &b.vx_old, &b.vy_old}) a.vec(*v);
  }
}

template <class Real>
void failure_solver<Real>::io_state(detail::state_archive& a) {
  const std::size_t S = m_.stride;
  a.same(S, "the particle storage");
  a.same(dt_, "the time step");
  a.pod(time_);
  a.size(steps_);
  for (double* x : {&gx_, &gy_, &body_ax_, &body_ay_, &max_speed_}) a.pod(*x);
  a.pod(stats_);  // (timings_: wall clock, saved apart: simulation::impl::io_state)
  // bonds
  a.same(bonds_.slots, "the bond slots");
  a.vec(bonds_.j);
  a.vec(bonds_.runs);
  a.size(bonds_.reach);
  a.vec(bonds_.changed);
  for (auto* v : {&bonds_.r0x, &bonds_.r0y, &bonds_.sepx, &bonds_.sepy, &bonds_.w, &bonds_.inv_r0,
                  &bonds_.w_initial, &bonds_.lat_sepx, &bonds_.lat_sepy, &bonds_.lat_inv_r0})
    a.vec(*v);
  // per particle
  for (auto* v : {&coh_, &tanphi_, &mass_, &slipped_, &broken_}) a.vec(*v);
  for (auto* v : {&real_, &fixed_}) a.vec(*v);
  a.vec(open_bits_);
  a.flag(any_open_);
  a.flag(ccounts_written_);
  a.pod(contact_slots_);
  // contacts and the Verlet list
  for (auto* v : {&cj_, &ccount_, &ccounts_}) a.vec(*v);
  for (auto* v : {&cr0x_, &cr0y_, &cinv_r0_, &cw_}) a.vec(*v);
  a.vec(cand_.start);
  a.vec(cand_.j);
  for (auto* v : {&ux_build_, &uy_build_, &ux_sort_, &uy_sort_}) a.vec(*v);
  a.flag(have_build_);
  a.same(walls_.size(), "the walls");
  for (plane_wall& wl : walls_) {
    for (double* x : {&wl.px, &wl.py, &wl.nx, &wl.ny, &wl.tanphi}) a.pod(*x);
    a.vec(wl.near);
    a.vec(wl.active);
    a.vec(wl.anchor);
    a.pod(wl.slipping);
  }
  if (a.reading()) {
    const std::size_t C = std::size_t(opt_.contact_capacity), K = std::size_t(m_.slots) * S;
    bool ok = bonds_.j.size() == K && bonds_.w.size() == K && bonds_.r0x.size() == K &&
              mass_.size() == S && real_.size() == S && ccount_.size() == S &&
              ccounts_.size() == 4 * S && cj_.size() == C * S && cw_.size() == C * S &&
              cand_.start.size() == S + 1 &&
              open_bits_.size() == std::size_t(open_slot_words(m_.slots)) * S;
    for (const auto& j : bonds_.j) ok = ok && std::size_t(j) < S;
    for (std::int32_t j : cj_) ok = ok && j >= -1 && std::size_t(j + 1) <= S;
    for (std::int32_t j : cand_.j) ok = ok && j >= 0 && std::size_t(j) < S;
    for (const plane_wall& wl : walls_) {
      ok = ok && wl.active.size() == wl.anchor.size();
      for (std::int32_t i : wl.near) ok = ok && i >= 0 && std::size_t(i) < S;
      for (std::int32_t i : wl.active) ok = ok && i >= 0 && std::size_t(i) < S;
    }
    if (!ok) a.fail("the failure solver's arrays do not fit the scene");
  }
}

template void elastic_solver<float>::io_state(detail::state_archive&);
template void elastic_solver<double>::io_state(detail::state_archive&);
template void failure_solver<float>::io_state(detail::state_archive&);
template void failure_solver<double>::io_state(detail::state_archive&);

// --- the simulation ------------------------------------------------------------

void simulation::impl::io_state(detail::state_archive& a) {
  a.section("loop");
  a.size(n);
  a.same(total, "the step count of the run");
  a.same(per_sample, "the steps per sample");
  a.same(snap_every, "the steps per snapshot");
  a.flag(started);
  a.flag(static_done);
  a.flag(over);
  a.flag(interrupted);
  a.section("result");
  detail::io_result(a, res);
  io_typed(a);
  // Last, the figures of the wall clock (not of the state: two runs to the
  // same step differ only here), and their length in the payload's last 8
  // bytes: the leading part of two saved states compares bitwise.
  const std::size_t wall_at = a.position();
  a.section("wall clock");
  a.pod(stepping_wall);
  a.vec(res.collapse.particle_steps_per_second);
  a.vec(res.collapse.contact_share);
  io_wall(a);
  a.same(std::uint64_t(a.position() - wall_at), "the length of the wall-clock figures");
  if (a.reading()) {
    if (res.collapse.particle_steps_per_second.size() != res.collapse.stage.size() ||
        res.collapse.contact_share.size() != res.collapse.stage.size())
      a.fail("the stage report is inconsistent");
    if (n > total + 1 || (started && !static_done)) a.fail("the loop's state is inconsistent");
    // a run saved after a stop goes on; a finished or unstable one stays over
    if (over && interrupted && res.unstable.empty()) over = interrupted = false;
    attachable = true;
    finished = false;
  }
}

void simulation::save(const std::filesystem::path& file) const {
  impl& p = *p_;
  if (p.started && !p.static_done)
    throw std::logic_error("simulation::save: " + file.string() +
                           ": the static stage was stopped part way; there is no state to go on from");
  detail::state_archive a;
  scene sc = p.sc;
  detail::io_scene(a, sc);
  a.section("options");
  std::string k(isa_name(p.opt.kernels));
  a.str(k);
  a.pod(p.opt.unchecked_dt_scale);
  p.io_state(a);
  detail::write_state_file(file, a.bytes());
}

simulation simulation::restore(const std::filesystem::path& file, const simulation_options& opt) {
  detail::state_archive a(detail::read_state_file(file), file.string());
  scene sc;
  detail::io_scene(a, sc);
  a.section("options");
  std::string k;
  a.str(k);
  simulation_options o = opt;
  a.pod(o.unchecked_dt_scale);
  bool known = false;
  for (isa i : {isa::scalar, isa::sse2, isa::avx2, isa::avx512})
    if (k == isa_name(i)) {
      o.kernels = i;
      known = true;
    }
  if (!known) a.fail("unknown kernels \"" + k + "\"");
  if (!isa_available(o.kernels))
    throw std::runtime_error(file.string() + ": saved with the " + k +
                             " kernels, which this CPU or build does not have: the run cannot go on "
                             "bitwise");
  std::optional<simulation> s;
  try {
    s.emplace(sc, o);
  } catch (const std::invalid_argument& e) {
    a.fail(std::string("its scene: ") + e.what());
  }
  s->p_->io_state(a);
  if (!a.at_end()) a.fail("bytes after the end of the state");
  return std::move(*s);
}

}  // namespace mpsquake
