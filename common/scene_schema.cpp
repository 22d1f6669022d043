// Every scene key, its type, default, range and unit. Defaults are the paper's values
// (Tables 1-4, section 3.3) and docs/mr-sequence.md's timeline unless a comment says otherwise.
#include "common/scene_schema.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "common/format.h"

namespace fbmr {
namespace {

constexpr double inf = std::numeric_limits<double>::infinity();

Range positive() { return {0.0, inf, false, false}; }
Range nonNegative() { return {0.0, inf, true, false}; }
Range closed(double lo, double hi) { return {lo, hi, true, true}; }
Range halfOpen(double lo, double hi) { return {lo, hi, true, false}; }

KeySpec real(std::string key, std::optional<double> fallback, Range range, std::string doc) {
  KeySpec s{std::move(key), ValueType::real, std::nullopt, range, {}, std::move(doc)};
  if (fallback) s.fallback = *fallback;
  return s;
}
KeySpec integer(std::string key, std::optional<std::int64_t> fallback, Range range, std::string doc) {
  KeySpec s{std::move(key), ValueType::integer, std::nullopt, range, {}, std::move(doc)};
  if (fallback) s.fallback = *fallback;
  return s;
}
KeySpec boolean(std::string key, bool fallback, std::string doc) {
  return {std::move(key), ValueType::boolean, fallback, {}, {}, std::move(doc)};
}
KeySpec choice(std::string key, std::string fallback, std::vector<std::string> choices, std::string doc) {
  return {std::move(key), ValueType::text, std::move(fallback), {}, std::move(choices), std::move(doc)};
}
KeySpec text(std::string key, std::optional<std::string> fallback, std::string doc) {
  KeySpec s{std::move(key), ValueType::text, std::nullopt, {}, {}, std::move(doc)};
  if (fallback) s.fallback = *fallback;
  return s;
}

std::vector<KeySpec> buildSchema() {
  return {
      // --- [bed]: the tube (paper Table 1) -------------------------------------------------
      real("bed.diameter_m", 0.044, positive(), "inner tube diameter, m"),
      real("bed.height_m", 0.12, positive(), "top of the simulated domain above the distributor, m"),

      // --- [particles] (paper Table 1) ---------------------------------------------------------
      integer("particles.count", std::nullopt, closed(1, 1e9), "number of particles"),
      real("particles.diameter_m", 1.2e-3, positive(), "mean particle diameter, m"),
      real("particles.density_kg_m3", 900.0, positive(), "particle density, kg/m^3"),
      real("particles.diameter_spread", 0.0, halfOpen(0.0, 0.3),
           "relative standard deviation of the diameter (0 = monodisperse)"),
      integer("particles.seed", 1, closed(0, 9.2e18), "seed of the initial placement / packing"),
      text("particles.from_file", std::nullopt, "HDF5 state to start from (record layout)"),

      // --- [motion] ----------------------------------------------------------------------------
      choice("motion.kind", "dem", {"dem", "kinematic"},
             "dem: contact mechanics (+ fluid if [fluid]); kinematic: prescribed velocity field"),
      choice("motion.field", "plug", {"plug", "gulf_stream", "rest", "pulsed"},
             "kinematic field: plug v=V; gulf_stream v=V(1-2r^2/R^2); rest; pulsed v=V sin(2 pi t/T)"),
      real("motion.velocity_m_s", 0.1, {-inf, inf, false, false}, "kinematic velocity scale V, m/s"),
      real("motion.period_s", 0.06, positive(), "pulsed field period T, s"),
      real("motion.bed_height_m", 0.03, positive(),
           "kinematic: particles fill z in [0, bed_height) and wrap periodically, m"),

      // --- [contact] (paper Table 2; meaning of the damping values: docs/physics.md 2.3) -----------
      choice("contact.model", "hertz_tsuji", {"hertz_tsuji", "linear_spring_dashpot"},
             "normal + tangential contact law (docs/physics.md 2; the linear law: 2.6)"),
      real("contact.restitution", 0.972, {0.0, 1.0, false, true},
           "linear_spring_dashpot: coefficient of restitution that sets its dashpot (hertz_tsuji: "
           "contact.normal_damping)"),
      real("contact.characteristic_velocity_m_s", 0.5, positive(),
           "linear_spring_dashpot: impact speed at which its spring gives Hertz's peak overlap, m/s"),
      real("contact.youngs_modulus_pa", 1.2e8, positive(), "Young's modulus, Pa"),
      real("contact.poisson_ratio", 0.33, halfOpen(0.0, 0.5), "Poisson's ratio"),
      real("contact.friction", 0.1, nonNegative(), "Coulomb sliding friction coefficient"),
      real("contact.normal_damping", 0.02, nonNegative(), "normal damping coefficient (Tsuji alpha)"),
      real("contact.tangential_damping", 1e-4, nonNegative(), "tangential damping coefficient"),

      real("contact.neighbour_skin_m", 1.2e-4, positive(), "Verlet neighbour-list skin, m (0.1 d)"),
      integer("contact.sort_interval_steps", 1000, closed(0, 1e9),
              "re-sort the particles' rows by position every this many steps (locality and parallel "
              "pair blocks as the bed mixes; 0: sort once at start)"),
      real("contact.max_overlap_fraction", 0.05, {0.0, 1.0, false, true},
           "an overlap beyond this fraction of the smaller diameter stops the run (InstabilityError)"),

      // --- [walls]: cylinder wall, distributor plate, optional lid (docs/physics.md 3) ---------------
      real("walls.youngs_modulus_pa", 1.2e8, positive(), "wall Young's modulus, Pa"),
      real("walls.poisson_ratio", 0.33, halfOpen(0.0, 0.5), "wall Poisson's ratio"),
      real("walls.friction", 0.1, nonNegative(), "particle-wall Coulomb friction coefficient"),
      boolean("walls.lid", true, "a reflecting lid at bed.height_m (a safety net above the bed)"),

      // --- [packing]: simulate --pack inserts and settles the bed (soft, damped, then real) -------
      real("packing.lattice_spacing", 1.08, {1.0, 3.0, false, true}, "insertion lattice spacing / max diameter"),
      real("packing.jitter", 0.02, closed(0.0, 0.5), "random insertion offset / max diameter"),
      real("packing.youngs_modulus_pa", 1.2e5, positive(), "Young's modulus while settling, Pa (softer: larger step)"),
      real("packing.normal_damping", 0.5, nonNegative(), "normal and tangential damping (Tsuji alpha) while settling"),
      real("packing.time_step_s", 1.6e-5, positive(), "time step while settling, s"),
      real("packing.max_duration_s", 1.5, positive(), "longest settling time, s"),
      real("packing.rest_velocity_m_s", 1e-3, positive(), "settled when the rms particle speed is below this, m/s"),
      real("packing.viscous_damping_1_s", 20.0, nonNegative(),
           "drag -c m v on every particle while settling (stops surface particles rolling for ever), 1/s"),
      real("packing.relax_duration_s", 2e-3, nonNegative(), "final relaxation with the scene's real contact law, s"),

      // --- [gravity]: present => gravity on ------------------------------------------------------
      real("gravity.acceleration_m_s2", 9.81, nonNegative(), "magnitude of g, along -z, m/s^2"),

      // --- [fluid] (paper Tables 3 and 4; docs/physics.md sections 4-8) --------------------------------
      choice("fluid.drag", "beetstra", {"beetstra", "wen_yu", "ergun_wen_yu"}, "drag law"),
      real("fluid.superficial_velocity_m_s", 0.6, nonNegative(), "mean superficial inlet velocity, m/s"),
      real("fluid.inlet_velocity_inner_m_s", 1.83, nonNegative(), "interstitial inlet velocity, inner annuli, m/s"),
      real("fluid.inlet_velocity_outer_m_s", 0.89, nonNegative(), "interstitial inlet velocity, outer annulus, m/s"),
      real("fluid.inlet_voidage", 0.4, {0.0, 1.0, false, true}, "inlet voidage"),
      real("fluid.initial_pressure_pa", 1e5, positive(), "initial and outlet pressure, Pa"),
      real("fluid.temperature_k", 298.15, positive(), "gas temperature (isothermal), K"),
      real("fluid.viscosity_pa_s", 1.85e-5, positive(), "gas dynamic viscosity, Pa s"),
      real("fluid.molar_mass_kg_mol", 0.02896, positive(), "gas molar mass, kg/mol"),
      choice("fluid.wall", "full_slip", {"full_slip"}, "gas condition at the tube wall"),
      integer("fluid.annuli", 5, closed(1, 100), "number of annuli of the fluid grid"),
      real("fluid.annulus_width_m", 4.4e-3, positive(), "radial width of each annulus, m"),
      integer("fluid.layers", 23, closed(1, 10000), "number of axial layers"),
      real("fluid.layer_height_m", 5e-3, positive(), "height of each layer, m"),
      choice("fluid.voidage_method", "analytic", {"analytic", "voidage_grid"},
             "particle volume split straight onto the fluid cells, or onto a finer voidage grid first (docs/physics.md "
             "7.4)"),
      real("fluid.voidage_grid_radial_m", 2.2e-3, positive(), "voidage grid annulus width (docs/physics.md 7.1), m"),
      real("fluid.voidage_grid_axial_m", 4e-3, positive(), "voidage grid layer height (docs/physics.md 7.1), m"),
      integer("fluid.steps_per_particle_step", 1, closed(1, 1000),
              "gas sub-cycling: one gas step every N particle steps"),
      integer("fluid.coupling_interval_steps", 1, closed(1, 1000),
              "voidage, gas interpolation and the particle-gas forces refreshed every N particle steps and held "
              "between (fluid_coupling.h)"),
      choice("fluid.inlet_profile", "table3", {"table3", "uniform"},
             "inlet: Table 3's inner/outer annulus velocities scaled to superficial_velocity_m_s, or uniform"),
      choice("fluid.outlet", "characteristic", {"characteristic", "fixed_pressure"},
             "outlet condition: NSCBC (docs/physics.md 8.1) or fixed pressure (reflecting; comparison only)"),
      real("fluid.outlet_relaxation", 0.25, closed(0.0, 2.0), "NSCBC relaxation sigma (docs/physics.md 8.1)"),
      real("fluid.pressure_dissipation", 0.1, closed(0.0, 0.15),
           "mass-flux pressure dissipation xi against checkerboard modes (gas_solver.h)"),
      real("fluid.momentum_dissipation", 0.05, closed(0.0, 0.5),
           "momentum-flux dissipation xi_m against odd-even modes of eps rho u (gas_solver.h)"),
      real("fluid.drag_voidage_min", 0.3, halfOpen(0.05, 1.0),
           "drag-law voidage argument clipped (and counted) below this (docs/physics.md 7.4)"),
      real("fluid.voidage_error_below", 0.2, halfOpen(0.0, 1.0),
           "a cell voidage below this stops the run (InstabilityError, docs/physics.md 7.4)"),

      // --- [integration] ------------------------------------------------------------------------
      real("integration.time_step_s", 1.25e-6, positive(), "particle time step, s"),
      choice("integration.scheme", "ab3", {"ab3", "velocity_verlet"}, "time integrator"),

      // --- [run] ----------------------------------------------------------------------------------
      real("run.duration_s", 1.0, positive(), "simulated time, s (output starts at settle_s)"),
      real("run.settle_s", 0.0, nonNegative(), "start-up time discarded before any output, s"),
      boolean("run.stop_after_mr", false,
              "end the run with the last MR window of the member's block instead of at run.duration_s"),

      // --- [output.frames]: coarse snapshots for time averaging -------------------------------
      real("output.frames.interval_s", 0.01, positive(), "time between frames, s"),
      boolean("output.frames.angular_velocity", false,
              "dem runs with --record: also record each particle's angular velocity per frame (rad/s)"),
      boolean("output.frames.contact_force", false,
              "dem runs with --record: also record each particle's contact force (pairs and walls) per frame (N)"),
      boolean("output.frames.gas_force", false,
              "coupled runs with --record: also record each particle's gas force (drag + pressure gradient) per "
              "frame (N)"),
      boolean("output.frames.gas", false,
              "coupled runs with --record: also record the gas cells' voidage, pressure and velocity per frame, "
              "and the cells' corners once"),

      // --- [map]: the one map grid of docs/mr-sequence.md (pixel edges meet the axis and plate) -------
      integer("map.nx", 64, closed(2, 4096), "pixels along x (read direction)"),
      integer("map.nz", 64, closed(2, 4096), "pixels along z (phase-encode direction)"),
      real("map.pixel_x_m", 0.94e-3, positive(), "pixel width along x, m"),
      real("map.pixel_z_m", 1.04e-3, positive(), "pixel height along z, m"),

      // --- [study]: one acquisition split into members, merged later (common/study.h) ---------
      integer("study.members", 1, closed(1, 1e6), "members the acquisition's excitation schedule is split into"),
      integer("study.member", 0, closed(0, 1e6),
              "this member's index, below study.members: it acquires block k of the schedule"),

      // --- [slice]: the slice every stage images (paper eq 3, 5; common/slice_weights.h): the MR
      // slice of mrsim (mr.slice picks its profile) and the slabs of average's particle methods ---
      real("slice.tophat_halfwidth_m", 2.5e-3, positive(), "top-hat slice: |y - y_c| < halfwidth, m (eq 3)"),
      real("slice.gaussian_sigma_m", 1.165e-3, positive(), "Gaussian slice sigma, m (eq 5)"),
      real("slice.centre_y_m", 0.0, {-inf, inf, false, false}, "slice centre y_c along y, m"),

      // --- [mr]: MR acquisition (docs/mr-sequence.md; times from excitation, effective gradients) ------
      real("mr.excitation_interval_s", 0.01, positive(), "time between excitations, s"),
      real("mr.sample_interval_s", 1e-5, positive(), "position sampling interval in a window, s"),
      real("mr.window_s", 3.38e-3, positive(), "duration of one excitation window, s"),
      integer("mr.averages", 32, closed(1, 100000), "k-space averages (each visits every line)"),
      choice("mr.phase_order", "random_permutation", {"random_permutation", "random_uniform", "sequential"},
             "phase-encode order"),
      integer("mr.seed", 1, closed(0, 9.2e18), "seed of the phase-encode order"),
      choice("mr.slice", "gaussian", {"gaussian", "tophat"}, "the MR slice's profile (its size: [slice])"),
      real("mr.slice_pulse_s", 1.53e-3, nonNegative(), "time of the slice-selective 180 pulse, s"),
      boolean("mr.motion_during_sequence", true, "integrate motion through the window (off: frozen)"),
      boolean("mr.t2star", true, "apply T2* weighting along the read direction"),
      real("mr.t2star_s", 0.6e-3, positive(), "T2*, s"),
      real("mr.flow_gradient_t_m", 0.045, positive(), "flow-encode gradient amplitude, T/m"),
      real("mr.flow_lobe1_start_s", 0.05e-3, nonNegative(), "start of flow lobe 1, s"),
      real("mr.flow_lobe_duration_s", 0.56e-3, positive(), "flow lobe half period delta, s"),
      real("mr.flow_separation_s", 2e-3, positive(), "lobe separation Delta, s"),
      real("mr.phase_encode_start_s", 0.70e-3, nonNegative(), "start of phase-encode/prephase lobes, s"),
      real("mr.phase_encode_duration_s", 0.30e-3, positive(), "duration of phase-encode lobes, s"),
      real("mr.readout_start_s", 2.74e-3, nonNegative(), "start of the read gradient, s"),
      real("mr.echo_time_s", 3.06e-3, positive(), "time of the echo (k_x = 0), s"),
      real("mr.dwell_s", 1e-5, positive(), "readout dwell time t_d, s"),
      real("mr.mask_threshold", 0.1, closed(0.0, 1.0), "magnitude mask as a fraction of the maximum"),
      real("mr.isocentre_x_m", 0.0, {-inf, inf, false, false}, "gradient isocentre x, m"),
      real("mr.isocentre_z_m", 33.28e-3, {-inf, inf, false, false}, "gradient isocentre z, m"),
      real("mr.coil_z_min_m", 0.0, {-inf, inf, false, false}, "bottom of the coil's sensitive region, m"),
      real("mr.coil_z_max_m", 66.56e-3, {-inf, inf, false, false}, "top of the coil's sensitive region, m"),
      real("mr.encoding_warn_fraction", 0.9, {0.0, 1.0, false, true},
           "report pixels whose |v| exceeds this fraction of the encoding limit"),
      real("mr.jump_speed_m_s", 10.0, positive(),
           "a particle moving faster than this between two samples has jumped (no signal), m/s"),
  };
}

}  // namespace

std::string Range::describe() const {
  auto num = [](double v) {
    if (std::isinf(v)) return std::string(v > 0 ? "inf" : "-inf");
    std::ostringstream s;
    s << v;
    return s.str();
  };
  return std::string(loClosed ? "[" : "(") + num(lo) + ", " + num(hi) + (hiClosed ? "]" : ")");
}

const std::vector<KeySpec>& sceneSchema() {
  static const std::vector<KeySpec> schema = buildSchema();
  return schema;
}

const KeySpec* findKeySpec(std::string_view key) {
  const auto& schema = sceneSchema();
  auto it = std::find_if(schema.begin(), schema.end(), [&](const KeySpec& s) { return s.key == key; });
  return it == schema.end() ? nullptr : &*it;
}

// Retired keys and the key that replaced each. The slice average and mrsim image is one set of
// keys, [slice], so the two stages cannot be given different slices.
constexpr RetiredKey c_retiredKeys[] = {
    {"average.tophat_halfwidth_m", "slice.tophat_halfwidth_m"},
    {"average.gaussian_sigma_m", "slice.gaussian_sigma_m"},
    {"average.slice_centre_y_m", "slice.centre_y_m"},
    {"mr.slice_halfwidth_m", "slice.tophat_halfwidth_m"},
    {"mr.slice_sigma_m", "slice.gaussian_sigma_m"},
    {"mr.slice_centre_y_m", "slice.centre_y_m"},
};

const RetiredKey* findRetiredKey(std::string_view key) {
  for (const auto& r : c_retiredKeys)
    if (r.key == key) return &r;
  return nullptr;
}

bool isRetiredTable(std::string_view tablePath) {
  const std::string prefix = std::string(tablePath) + ".";
  for (const auto& r : c_retiredKeys)
    if (r.key.compare(0, prefix.size(), prefix) == 0) return true;
  return false;
}

bool isDeclaredTable(std::string_view tablePath) {
  const std::string prefix = std::string(tablePath) + ".";
  for (const auto& s : sceneSchema())
    if (s.key.compare(0, prefix.size(), prefix) == 0) return true;
  return false;
}

std::string keyUnit(const KeySpec& spec) {
  if (spec.type != ValueType::real) return "";
  // Longest suffixes first: "_m_s" before "_s", "_pa_s" before "_s", "_t_m" before "_m".
  static const std::pair<const char*, const char*> suffixes[] = {
      {"_kg_m3", "kg/m^3"}, {"_kg_mol", "kg/mol"}, {"_m_s2", "m/s^2"}, {"_pa_s", "Pa s"},
      {"_m_s", "m/s"},      {"_t_m", "T/m"},       {"_1_s", "1/s"},    {"_pa", "Pa"},
      {"_k", "K"},          {"_m", "m"},           {"_s", "s"}};
  for (const auto& [suffix, unit] : suffixes) {
    const std::string_view sfx(suffix);
    if (spec.key.size() > sfx.size() && spec.key.compare(spec.key.size() - sfx.size(), sfx.size(), sfx) == 0)
      return unit;
  }
  return "1";
}

namespace {

std::string tableOfKey(const std::string& key) { return key.substr(0, key.rfind('.')); }

const char* typeWord(ValueType t) {
  switch (t) {
    case ValueType::real:
      return "real";
    case ValueType::integer:
      return "integer";
    case ValueType::boolean:
      return "boolean";
    case ValueType::text:
      return "text";
  }
  return "?";
}

std::string describeDefault(const KeySpec& spec) {
  if (!spec.fallback) return spec.type == ValueType::text ? "(unset)" : "(required)";
  const SceneValue& v = *spec.fallback;
  if (const auto* d = std::get_if<double>(&v)) return formatNumber(*d);
  if (const auto* i = std::get_if<std::int64_t>(&v)) return std::to_string(*i);
  if (const auto* b = std::get_if<bool>(&v)) return *b ? "true" : "false";
  return "\"" + std::get<std::string>(v) + "\"";
}

std::string describeAllowed(const KeySpec& spec) {
  switch (spec.type) {
    case ValueType::real:
    case ValueType::integer:
      return spec.range.describe();
    case ValueType::boolean:
      return "true, false";
    case ValueType::text:
      break;
  }
  if (spec.choices.empty()) return "any text";
  std::string s;
  for (const auto& c : spec.choices) s += (s.empty() ? "" : ", ") + ("\"" + c + "\"");
  return s;
}

// A table cell: a '|' would end it.
std::string cell(const std::string& text) {
  std::string s;
  for (char c : text) s += c == '|' ? std::string("\\|") : std::string(1, c);
  return s;
}

}  // namespace

std::string sceneKeyReference() {
  std::ostringstream out;
  std::string table;
  for (const auto& spec : sceneSchema()) {
    if (tableOfKey(spec.key) != table) {
      table = tableOfKey(spec.key);
      out << "\n## [" << table
          << "]\n\n| key | type | unit | default | allowed | meaning |\n|---|---|---|---|---|---|\n";
    }
    const std::string unit = keyUnit(spec);
    out << "| `" << spec.key << "` | " << typeWord(spec.type) << " | " << (unit.empty() ? "-" : unit) << " | "
        << describeDefault(spec) << " | " << describeAllowed(spec) << " | " << cell(spec.doc) << " |\n";
  }
  return out.str();
}

std::string_view typeName(ValueType t) {
  switch (t) {
    case ValueType::real:
      return "a number";
    case ValueType::integer:
      return "an integer";
    case ValueType::boolean:
      return "true or false";
    case ValueType::text:
      return "a string";
  }
  return "?";
}

}  // namespace fbmr
