// mpsquake/sim/scene.hpp: a scene as read from a TOML scene file (cases/*.toml).
//
// load_scene reads and validates every field before anything runs: unknown
// keys, missing fields, values out of range or in the wrong units are
// rejected with a scene_error whose message names the file, the key and what
// was expected (for example
//   "cases/x.toml: materials[1].poisson: expected 0 <= nu < 0.5, got 0.52").
// The schema is documented in docs/scene-files.md; cases/wave-slope.toml is
// the shared wave-slope case.
#pragma once
#include <filesystem>
#include <memory>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "mpsquake/model.hpp"
#include "mpsquake/sim/motion.hpp"

namespace mpsquake {

class scene_error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class base_kind { free, fixed, viscous };

struct receiver_spec {
  std::string name;
  double x = 0;
  double y = 0;
  /// 0: the record of the surface particle nearest to (x, y); > 0: the mean
  /// of the particles within this radius (m) of that particle (reference
  /// positions), as an accelerometer of that size records.
  double radius = 0;
};

/// How receiver records are decimated to output.sample_dt_s.
enum class receiver_filter { none, lowpass };

/// Failure and new contacts (method spec "Failure"; issue 4). Off: the scene
/// runs the elastic step of before and pays nothing for failure.
struct failure_spec {
  bool enabled = false;
  double skin_over_D = 0.3;  ///< Verlet skin of the contact candidate list, in D
};

/// Gravity and the static initial state (method spec "Gravity and the
/// initial state"): gravity g (m/s2, downwards; N g for a centrifuge at N g)
/// is brought to the static state with heavy mass-proportional damping
/// until the kinetic energy has died away (below `static_tolerance` times
/// the work done by gravity, or after `static_max_s` of simulated time),
/// then velocities are reset and the dynamic stage starts (t = 0).
struct gravity_spec {
  double g = 0;                 ///< m/s2; 0: no gravity, no static stage
  double static_max_s = 10.0;   ///< s, upper bound of the static stage
  double static_tolerance = 1e-6;
};

/// A rigid container on a shaking table (issue 4): the table is the
/// domain's bottom edge (two rows of rigid particles below it, bonded to the
/// body: no slip, no breakage), the side walls the domain's left and right
/// edges (two columns of rigid particles outside, frictional: contacts with
/// the body's friction angle, no cohesion). Table and walls move together
/// with the table motion `table_x` (horizontal acceleration).
struct container_spec {
  bool enabled = false;
  std::shared_ptr<const motion> table_x;  ///< table acceleration (null: none)
};

/// Collapse criterion (cases/centrifuge-collapse): the permanent horizontal
/// displacement of `receiver` relative to the table exceeds `threshold_m`
/// at the end of a stage of the table motion.
struct collapse_spec {
  std::string receiver;         ///< a receiver name; "" : no criterion
  double threshold_m = 1.0;
  /// Stage boundaries of the table motion (s): the end time of every stage,
  /// rest included, and each stage's amplitude (m/s2), for the report.
  std::vector<double> stage_end_s;
  std::vector<double> stage_amplitude;
};

/// The biaxial test (cases/biaxial.toml, docs/scene-files.md "[biaxial]"):
/// a width x 2 width specimen of the scene's one material on the square
/// lattice, rigid platens (two rows of fixed particles) bonded to its top
/// and bottom, a confining pressure on its two lateral faces as a traction
/// that follows the deforming surface, the top platen driven down at a
/// constant axial strain rate; no gravity (sim/biaxial_driver.hpp).
struct biaxial_spec {
  bool enabled = false;
  double width = 0;             ///< m (the specimen is width x 2 width)
  double confining = 0;         ///< sigma3 (Pa, compression positive)
  double strain_rate = 0;       ///< axial strain rate (1/s)
  double axial_strain_end = 0;  ///< the test ends at this axial strain
  double confine_s = 0;         ///< sigma3 ramped up smoothly over the first half, held the second
  double ramp_s = 0;            ///< the platen's velocity ramped up smoothly over this time
  /// The test ends early once the deviator has fallen below (1 - peak_drop)
  /// times its peak (after the peak); 0: it runs to axial_strain_end.
  double peak_drop = 0.2;
};

struct scene {
  std::filesystem::path path;          ///< the file read ("" for parse_scene)
  std::string text;                    ///< the file's text as read
  std::vector<std::string> overrides;  ///< the --set key=value applied, in order
  std::string name;

  /// Geometry, lattice, materials (with their damping ratio h), layers as
  /// regions, periodic x (lattice.period_x > 0). Storage fields (tile_w...)
  /// are left at their defaults; the driver chooses them.
  lattice_spec lattice;
  std::string precision = "double";  ///< "double" or "float"

  /// Rayleigh reference frequencies (Hz), for h = 1: a1 = 2 w1 w2 / (w1 + w2),
  /// a2 = 2 / (w1 + w2). Both 0 when no material is damped.
  double f1_hz = 0;
  double f2_hz = 0;
  /// rayleigh.form: the stiffness part's form (model.hpp rayleigh_form),
  /// "particle" (the paper's, default) or "bond".
  rayleigh_form damping_form = rayleigh_form::particle;

  /// The base (the bottom row of particles): free, fixed, or viscous with 2E
  /// input; `base_medium` is the material (index) of the medium below, whose
  /// rho Vp (normal) and rho Vs (tangential) make the dashpots.
  base_kind base = base_kind::free;
  int base_medium = -1;
  /// Incident motions of the 2E input (null: none in that direction).
  std::shared_ptr<const motion> input_x;
  std::shared_ptr<const motion> input_y;

  std::vector<receiver_spec> receivers;  ///< in the file's order

  double duration = 0;    ///< simulated time (s)
  double dt_factor = 0.9; ///< time step as a fraction of the estimated stable step (0, 1]
  double sample_dt = 0;   ///< receiver sampling interval (s)
  double snapshot_dt = 0; ///< particle-field snapshot interval (s); 0: none
  /// none: the value at each sample (a point in time); lowpass: filtered
  /// over every step before decimation (sim/receiver_filter.hpp).
  receiver_filter filter = receiver_filter::none;
  double filter_cutoff_hz = 0;  ///< lowpass: -6 dB point (0: 0.4 / sample_dt)
  failure_spec failure;
  gravity_spec gravity;
  container_spec container;
  collapse_spec collapse;
  biaxial_spec biaxial;
};

/// Reads, applies `overrides` ("lattice.D=4", "materials.0.damping=0.05",
/// ...: a dotted TOML path; the value parsed as TOML) and validates.
scene load_scene(const std::filesystem::path& file, std::span<const std::string> overrides = {});
/// The same from text; `source` names it in messages.
scene parse_scene(const std::string& text, const std::string& source,
                  std::span<const std::string> overrides = {});

}  // namespace mpsquake
