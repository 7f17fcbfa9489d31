#include "core/RunConfig.hpp"

#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "core/ConfigReader.hpp"
#include "physics/Restitution.hpp"
#include "core/NumberText.hpp"

namespace repose {

const std::vector<std::string> resumable_keys = {"run.steps", "run.thermo_every", "run.checkpoint_every", "run.backend",
                                                 "output.file", "output.checkpoint", "output.snapshot_every",
                                                 "parallel.px", "parallel.py"};

ContactParams wall_params(const RunConfig& c, ContactParams pair) {
  if (c.youngs_modulus > 0) {
    const double ratio = hertz_estar_rigid(c.youngs_modulus, c.poisson_ratio) / hertz_estar_pair(c.youngs_modulus, c.poisson_ratio);
    pair.kn *= ratio;
    pair.kt *= ratio;
  }
  const RunConfig::WallKeys& w = c.wall;
  auto given = [](double v) { return !std::isnan(v); };
  if (given(w.kn)) pair.kt = 2.0 / 7.0 * (pair.kn = w.kn);
  if (given(w.kt)) pair.kt = w.kt;
  if (given(w.gamma_n)) pair.gamma_t = 0.5 * (pair.gamma_n = w.gamma_n);
  if (given(w.gamma_t)) pair.gamma_t = w.gamma_t;
  if (given(w.mu)) pair.mu = w.mu;
  return pair;
}

const std::vector<ConfigChoice>& config_choices() {
  static const std::vector<ConfigChoice> all = {
      {"units.system", {"reduced", "si"}},
      {"scene.kind", {"chute", "lammps_data", "state", "gas", "impact"}},
      {"scene.preset", {"custom", "paper", "paper_large"}},
      {"scene.target", {"sphere", "wall"}},
      {"engine.kind", {"soft", "event_driven", "hybrid"}},
      {"hybrid.start", {"soft", "event_driven"}},
      {"contact.model", {"hooke", "hertz"}},
      {"run.backend", {"default", "serial", "openmp", "cuda"}},
      {"sweep.steady_test", {"change", "relaxation"}},
  };
  return all;
}

namespace {

// contact.youngs_modulus and contact.poisson_ratio: Hertz' law for two spheres of one material,
// F = 4/3 E* sqrt(R* delta) delta with E* = E / (2 (1 - nu^2)), in place of contact.kn.
void read_material(ConfigTable& tc, RunConfig& c) {
  tc.get("youngs_modulus", c.youngs_modulus, 1e-12, 1e30);
  tc.get("poisson_ratio", c.poisson_ratio, -0.999, 0.5);
  if (!tc.has("youngs_modulus")) {
    if (tc.has("poisson_ratio")) tc.fail("poisson_ratio", "needs youngs_modulus");
    return;
  }
  if (c.setup.normal_model != "hertz") tc.fail("youngs_modulus", "is only for model = 'hertz' (a Hooke spring has no material law)");
  if (tc.has("kn")) tc.fail("youngs_modulus", "and kn are exclusive: give one");
  tc.require("poisson_ratio");
  c.setup.params.kn = 4.0 / 3.0 * hertz_estar_pair(c.youngs_modulus, c.poisson_ratio);
}

// [wall]: LAMMPS' fix wall/gran takes its own contact parameters; here each defaults to the
// pairs' (wall_params). The event-driven engine's walls use the [collision] rule instead.
void read_walls(const ConfigDocument& doc, RunConfig& c) {
  ConfigTable tw = doc.table("wall");
  RunConfig::WallKeys& w = c.wall;
  tw.get("kn", w.kn, 1e-12, 1e30);
  tw.get("kt", w.kt, 0, 1e30);
  tw.get("gamma_n", w.gamma_n, 0, 1e12);
  tw.get("gamma_t", w.gamma_t, 0, 1e12);
  tw.get("mu", w.mu, 0, 1e6);
  tw.reject_unknown();
  if (c.setup.engine != "event_driven") return;
  for (const char* key : {"kn", "kt", "gamma_n", "gamma_t", "mu"})
    if (tw.has(key)) tw.fail(key, "is for the soft-sphere engine's walls; event-driven collisions with a wall use the [collision] rule");
}

const std::vector<std::string>& allowed(const std::string& key) {
  for (const ConfigChoice& c : config_choices())
    if (key == c.key) return c.values;
  throw std::logic_error("no choice list for " + key);
}

void read_multiple_tau(ConfigTable& t, const char* prefix, MultipleTauSpec& s) {
  const std::string p(prefix);
  const std::string points = p + "_points", combine = p + "_combine", levels = p + "_levels";
  const std::string thin_level = p + "_thin_level", thin = p + "_thin";
  t.get(points.c_str(), s.points, 2, 1024);
  t.get(combine.c_str(), s.combine, 2, 64);
  t.get(levels.c_str(), s.levels, 1, 40);
  t.get(thin_level.c_str(), s.thin_level, 1, 40);
  t.get(thin.c_str(), s.thin, 1, 1e6);
  if (s.points % s.combine != 0) t.fail(points.c_str(), "must be a multiple of " + combine + " (" + std::to_string(s.combine) + ")");
}

void read_analysis(ConfigTable t, AnalysisSpec& a) {
  t.get("enabled", a.enabled);
  t.get("correlate_every", a.correlate_every, 0, 2e9);
  read_multiple_tau(t, "msd", a.displacement);
  t.get("force_every", a.force_every, 0, 2e9);
  read_multiple_tau(t, "force", a.force);
  t.get("pf_every", a.pf_every, 0, 2e9);
  t.get("pf_max", a.pf_max, 1e-3, 1e6);
  t.get("pf_bins", a.pf_bins, 1, 1e7);
  t.get("z_high", a.z_high, 0, 100);
  t.get("z_low", a.z_low, 0, 100);
  t.get("profile_every", a.profile_every, 0, 2e9);
  t.get("bin_width", a.bin_width, 1e-3, 1e6);
  t.get("network_every", a.network_every, 0, 2e9);
  t.reject_unknown();
}

void read_sweep(ConfigTable t, SweepSpec& s) {
  t.get("theta_start", s.theta_start, -90, 90);
  t.get("theta_end", s.theta_end, -90, 90);
  t.get("step", s.step, 0.001, 45);
  t.get("fine_step", s.fine_step, 0.001, 45);
  t.get("fine_below", s.fine_below, -90, 90);
  t.get("window", s.window, 1, 9e18);
  t.get("min_windows", s.min_windows, 2, 1e6);
  t.get("max_windows", s.max_windows, 2, 1e6);
  t.get("steady_tolerance", s.steady_tolerance, 1e-9, 10);
  std::string test = s.relaxation_test ? "relaxation" : "change";
  t.choice("steady_test", test, allowed("sweep.steady_test"));
  s.relaxation_test = test == "relaxation";
  t.get("ke_stop", s.ke_stop, 0, 1e6);
  t.get("bisections", s.bisections, 0, 60);
  t.get("raise_step", s.raise_step, 0.001, 45);
  t.get("raise_max", s.raise_max, -90, 90);
  t.get("ke_start", s.ke_start, 0, 1e6);
  s.raise_only = t.has("raise_from");
  t.get("raise_from", s.raise_from, -90, 90);
  t.get("hold", s.hold);
  t.get("tilt_rate", s.tilt_rate, 0, 1e6);
  t.get("tilt_every", s.tilt_every, 1, 9e18);
  t.get("lower_rate", s.lower_rate, 0, 1e6);
  if (s.hold && s.tilt_rate > 0) t.fail("tilt_rate", "cannot be combined with sweep.hold (a hold raises nothing)");
  if (s.lower_rate > 0 && s.hold) t.fail("lower_rate", "cannot be combined with sweep.hold (a hold lowers nothing)");
  if (s.lower_rate > 0 && s.raise_only) t.fail("lower_rate", "cannot be combined with sweep.raise_from (a raise from rest lowers nothing)");
  if (s.lower_rate > 0 && t.has("bisections") && s.bisections > 0)
    t.fail("bisections", "cannot be combined with sweep.lower_rate: a continuous lowering brackets theta_r by its thermo rows (set 0)");
  if (s.window % s.tilt_every != 0)
    t.fail("tilt_every", "must divide sweep.window (" + std::to_string(s.window) + " steps), so that every window starts a gravity update");
  if (s.hold && s.raise_only) t.fail("hold", "cannot be combined with sweep.raise_from (a hold lowers nothing and raises nothing)");
  if (!s.hold && s.theta_end >= s.theta_start) t.fail("theta_end", "must be below theta_start (" + number_text(s.theta_start) + ")");
  if (!s.hold && s.max_windows < s.min_windows) t.fail("max_windows", "must be >= min_windows (a hold alone has no min_windows)");
  if (s.ke_start <= s.ke_stop) t.fail("ke_start", "must be above ke_stop");
  if (s.raise_only && s.tilt_rate > 0 && s.raise_from >= s.raise_max)
    t.fail("raise_from", "must be below raise_max (" + number_text(s.raise_max) + "), where the continuous tilt ends");
  if (s.raise_only && s.tilt_rate == 0 && s.raise_from + s.raise_step > s.raise_max + 1e-9)
    t.fail("raise_from", "plus raise_step (" + number_text(s.raise_step) + ") must not exceed raise_max (" + number_text(s.raise_max) + ")");
  t.reject_unknown();
}

// [scene] kind = "gas": the keys of GasSpec (the seed is scene.seed).
void read_gas(ConfigTable& ts, RunConfig& c) {
  const bool gas = c.scene_kind == "gas";
  for (const char* key : {"cells", "phi", "temperature", "periodic_z"})
    if (!gas && ts.has(key)) ts.fail(key, "is only for kind = 'gas'");
  if (!gas) return;
  ts.get("cells", c.gas.cells, 1, 2000);
  ts.get("phi", c.gas.phi, 1e-6, 0.6);
  ts.get("temperature", c.gas.temperature, 1e-12, 1e12);
  c.gas.seed = c.chute.seed;
  bool periodic_z = true;
  ts.get("periodic_z", periodic_z);
  c.gas.walls = !periodic_z;
  c.setup.event_driven.periodic_z = periodic_z;
}

// [scene] kind = "impact": ImpactSpec (the density is scene.density). The restitution derivation
// ([contact] restitution) then uses the impact's spheres.
void read_impact(ConfigTable& ts, RunConfig& c) {
  const bool impact = c.scene_kind == "impact";
  for (const char* key : {"radius", "speed", "angle", "target"})
    if (!impact && ts.has(key)) ts.fail(key, "is only for kind = 'impact'");
  if (!impact) return;
  ImpactSpec& s = c.impact;
  ts.get("radius", s.radius, 1e-300, 1e300);
  ts.get("speed", s.speed, 0, 1e300);
  ts.get("angle", s.angle_deg, 0, 89.999);
  std::string target = "sphere";
  ts.choice("target", target, allowed("scene.target"));
  s.wall = target == "wall";
  s.density = c.chute.density;
  c.chute.radius_min = c.chute.radius_max = s.radius;
}

// SI units have no natural scale: every scale the reduced defaults would set must be given.
void require_scales(const ConfigDocument& doc, const RunConfig& c) {
  if (c.units != "si") return;
  if (c.scene_kind == "chute" || c.scene_kind == "gas")
    doc.table("scene").fail("kind", "builds its scene in reduced units (diameters); with units.system = 'si' use "
                                    "'impact' or 'lammps_data'");
  const std::pair<const char*, const char*> needed[] = {
      {"scene", "density"}, {"contact", "kn"}, {"gravity", "g"}, {"run", "dt"}, {"run", "skin"}};
  for (const auto& [table, key] : needed)
    if (!doc.table(table).has(key) && !(std::string(key) == "kn" && doc.table(table).has("youngs_modulus")))
      throw ConfigError(c.source + ": key '" + table + "." + key + "' must be given with units.system = 'si' "
                        "(its default is in reduced units)" + (std::string(key) == "kn" ? "; or youngs_modulus with model = 'hertz'" : ""));
  const ConfigTable contact = doc.table("contact");
  if (!contact.has("gamma_n") && !contact.has("restitution"))
    throw ConfigError(c.source + ": key 'contact.gamma_n' or 'contact.restitution' must be given with units.system = 'si'");
  if (c.scene_kind == "impact" && !doc.table("scene").has("radius"))
    throw ConfigError(c.source + ": key 'scene.radius' must be given with units.system = 'si'");
}

// [engine] kind and the event-driven collision rule, [collision].
void read_engine(const ConfigDocument& doc, RunConfig& c) {
  EngineSetup& s = c.setup;
  ConfigTable te = doc.table("engine");
  te.choice("kind", s.engine, allowed("engine.kind"));
  if (c.scene_kind == "state" && s.engine != "soft")
    te.fail("kind", "must be 'soft' for scene.kind = 'state' (the state carries soft-sphere springs)");
  te.reject_unknown();
  ConfigTable th = doc.table("hybrid");
  for (const char* key : {"start", "check_every", "z_to_hard", "z_to_soft", "hold"})
    if (s.engine != "hybrid" && th.has(key)) th.fail(key, "is only for engine.kind = 'hybrid'");
  th.choice("start", s.hybrid.start, allowed("hybrid.start"));
  th.get("check_every", s.hybrid.check_every, 1, 9e18);
  th.get("z_to_hard", s.hybrid.z_to_hard, 0, 100);
  th.get("z_to_soft", s.hybrid.z_to_soft, 0, 100);
  th.get("hold", s.hybrid.hold, 1, 1e6);
  if (s.hybrid.z_to_soft <= s.hybrid.z_to_hard)
    th.fail("z_to_soft", "must be above z_to_hard (" + number_text(s.hybrid.z_to_hard) + "): the hysteresis");
  th.reject_unknown();
  if (s.engine != "event_driven" && s.event_driven.periodic_z)
    doc.table("scene").fail("periodic_z", "= true needs engine.kind = 'event_driven' (the soft-sphere engine is periodic "
                                          "in x and y only; set periodic_z = false for walls at z = 0 and z = L)");
  ConfigTable tc = doc.table("collision");
  HardSphereRule& r = s.event_driven.rule;
  tc.get("restitution", r.e, 0, 1);
  tc.get("mu", r.mu, 0, 1e6);
  tc.get("beta0", r.beta0, -1, 1);
  tc.get("v_bizon", r.v_bizon, 0, 1e12);
  tc.get("t_c", r.t_c, 0, 1e12);
  tc.get("contact_window", s.event_driven.contact_window, 1e-12, 1e12);
  if (r.beta0 > -1 && r.mu == 0) tc.fail("beta0", "needs mu > 0 (rough spheres: Walton's rule limits the tangential impulse by mu)");
  tc.reject_unknown();
}

// The hybrid's hard phase collides like its soft phase unless told otherwise: e from the Hooke law
// in closed form (two mean spheres), mu from [contact], beta0 (below), and the TC model with t_c = the soft
// contact time (a hard collision within one soft contact time of the last is elastic: the soft
// spheres would still be in that contact), which keeps clusters from collapsing.
void hybrid_collision_defaults(const ConfigDocument& doc, RunConfig& c) {
  const ConfigTable tc = doc.table("collision");
  EngineSetup& s = c.setup;
  const ContactParams& p = s.params;
  if (!tc.has("restitution")) {
    if (s.normal_model != "hooke")
      tc.fail("restitution", "must be given for engine.kind = 'hybrid' with contact.model = 'hertz' (its e depends on the speed)");
    const double r = c.scene_kind == "gas" ? 0.5 : 0.5 * (c.chute.radius_min + c.chute.radius_max);
    const double meff = 0.5 * sphere_mass(r, c.scene_kind == "gas" ? 6.0 / pi : c.chute.density);
    s.event_driven.rule.e = p.limit_damping ? hooke_restitution_clipped(p.kn, p.gamma_n, meff) : hooke_restitution(p.kn, p.gamma_n, meff);
    if (!tc.has("t_c"))
      s.event_driven.rule.t_c = p.limit_damping ? hooke_contact_time_clipped(p.kn, p.gamma_n, meff) : hooke_contact_time(p.kn, p.gamma_n, meff);
  }
  if (!tc.has("mu") && s.friction) s.event_driven.rule.mu = p.mu;
  // A sticking Cundall-Strack contact with k_t = 2/7 k_n oscillates with the normal period, and
  // gamma_t = gamma_n/2 damps it 7/4 times as fast: beta0 = e^(7/4) (an approximation).
  if (!tc.has("beta0") && s.event_driven.rule.mu > 0) s.event_driven.rule.beta0 = std::pow(s.event_driven.rule.e, 1.75);
}

}  // namespace

RunConfig parse_config(const std::string& text, const std::string& name, const std::vector<std::string>& overrides) {
  const ConfigDocument doc(text, name, overrides);
  doc.only_sections({"units", "scene", "engine", "hybrid", "contact", "wall", "collision", "gravity", "run", "output", "analysis", "sweep", "parallel"});
  RunConfig c;
  c.source = name;
  c.text = doc.effective_text();
  c.trajectory_text = doc.effective_text(resumable_keys);

  ConfigTable tu = doc.table("units");
  tu.choice("system", c.units, allowed("units.system"));
  tu.reject_unknown();

  ConfigTable ts = doc.table("scene");
  std::string preset = "custom";
  ts.choice("kind", c.scene_kind, allowed("scene.kind"));
  ts.choice("preset", preset, allowed("scene.preset"));
  if (preset == "paper") { c.chute.lx = 20; c.chute.ly = 10; c.chute.n_flowing = 8000; }
  if (preset == "paper_large") { c.chute.lx = 100; c.chute.ly = 40; c.chute.n_flowing = 160000; }
  ts.get("lx", c.chute.lx, 1e-3, 1e6);
  ts.get("ly", c.chute.ly, 1e-3, 1e6);
  ts.get("n_flowing", c.chute.n_flowing, 0, 2e9);
  ts.get("radius_min", c.chute.radius_min, 1e-6, 1e6);
  ts.get("radius_max", c.chute.radius_max, 1e-6, 1e6);
  ts.get("density", c.chute.density, 1e-12, 1e12);
  ts.get("base_ratio", c.chute.base_ratio, 0.05, 20);
  ts.get("base_band", c.chute.base_band, 0.5, 20);
  ts.get("initial_speed", c.chute.initial_speed, 0, 1e3);
  ts.get("fill_spacing", c.chute.fill_spacing, 1.0, 100);
  ts.get("seed", c.chute.seed, 0, 9.2e18);
  ts.path("data_file", c.data_file);
  ts.get("floor", c.chute.floor);
  ts.get("floor_z", c.floor_z);
  ts.path("state_file", c.state_file);
  ts.get("state_group", c.state_group);
  ts.get("replicate_x", c.replicate[0], 1, 1e4);
  ts.get("replicate_y", c.replicate[1], 1, 1e4);
  ts.get("velocity_noise", c.velocity_noise, 0, 1e6);
  read_gas(ts, c);
  read_impact(ts, c);
  if (c.chute.radius_max < c.chute.radius_min) ts.fail("radius_max", "must be >= radius_min");
  if (c.scene_kind == "lammps_data") ts.require("data_file");
  if (c.scene_kind == "state") ts.require("state_file");
  if (c.scene_kind != "state" && ts.has("state_file")) ts.fail("state_file", "is only for kind = 'state'");
  const bool loaded = c.scene_kind == "state" || c.scene_kind == "lammps_data";
  if (!loaded && c.velocity_noise > 0) ts.fail("velocity_noise", "is for loaded scenes (kind = 'state' or 'lammps_data'); a built chute has initial_speed");
  if ((c.scene_kind == "gas" || c.scene_kind == "impact") && c.replicate[0] * c.replicate[1] > 1)
    ts.fail(ts.has("replicate_x") ? "replicate_x" : "replicate_y", "is for chute scenes (kind = 'chute', 'lammps_data' or 'state')");
  if (c.scene_kind == "chute" && !std::isnan(c.floor_z)) ts.fail("floor_z", "is only for kind = 'lammps_data' (a chute places its floor itself)");
  ts.reject_unknown();

  EngineSetup& s = c.setup;
  read_engine(doc, c);
  ContactParams& p = s.params;
  ConfigTable tc = doc.table("contact");
  tc.choice("model", s.normal_model, allowed("contact.model"));
  tc.get("friction", s.friction);
  tc.get("kn", p.kn, 1e-12, 1e30);
  read_material(tc, c);
  p.kt = 2.0 / 7.0 * p.kn;
  tc.get("kt", p.kt, 0, 1e30);
  tc.get("gamma_n", p.gamma_n, 0, 1e12);
  tc.get("restitution", c.restitution, 1e-6, 1.0);
  if (c.restitution > 0) {
    if (tc.has("gamma_n")) tc.fail("restitution", "and gamma_n are exclusive: give one");
    if (s.normal_model != "hooke") tc.fail("restitution", "is only derived in closed form for model = 'hooke'");
    // gamma_n from e with the particle-particle m_eff of two mean spheres (docs/physics.md).
    const double r = 0.5 * (c.chute.radius_min + c.chute.radius_max);
    const double meff = 0.5 * sphere_mass(r, c.chute.density);
    const double l = std::log(c.restitution);
    p.gamma_n = -2.0 * l * std::sqrt(p.kn / meff / (pi * pi + l * l));
  }
  p.gamma_t = 0.5 * p.gamma_n;
  tc.get("gamma_t", p.gamma_t, 0, 1e12);
  tc.get("mu", p.mu, 0, 1e6);
  tc.get("mu_roll", p.mu_roll, 0, 10);
  if (p.mu_roll > 0 && !s.friction) tc.fail("mu_roll", "needs friction = true (rolling resistance acts on spinning spheres)");
  tc.get("limit_damping", p.limit_damping);
  tc.reject_unknown();
  if (s.engine == "hybrid") hybrid_collision_defaults(doc, c);
  read_walls(doc, c);

  ConfigTable tg = doc.table("gravity");
  tg.get("g", s.gravity.g, 0, 1e12);
  tg.get("theta", s.gravity.theta_deg, -90, 90);
  if (s.event_driven.periodic_z && std::fabs(s.gravity.vector().z) > 0)
    tg.fail(tg.has("theta") ? "theta" : "g", "gives gravity a z component, which a scene periodic in z cannot have (set g = 0 or theta = 90)");
  tg.reject_unknown();

  ConfigTable tr = doc.table("run");
  tr.get("dt", s.dt, 1e-15, 1e3);
  tr.get("steps", c.steps, 0, 9e18);
  tr.get("skin", s.skin, 1e-6, 1e3);
  tr.get("thermo_every", c.thermo_every, 1, 2e9);
  tr.get("check_every", s.check_every, 1, 2e9);
  tr.get("sort_every", s.sort_every, 0, 2e9);
  tr.get("energy_ledger", s.energy_ledger);
  if (!s.energy_ledger && s.engine != "soft")
    tr.fail("energy_ledger", "is false, but engine.kind = '" + s.engine + "': only the soft-sphere engine runs without its ledger");
  tr.choice("backend", c.backend, allowed("run.backend"));
  if (s.engine != "soft" && c.backend == "cuda")
    tr.fail("backend", "is 'cuda', but engine.kind = '" + s.engine + "' runs on the host (use 'serial' or 'openmp')");
  tr.get("checkpoint_every", c.checkpoint_every, 0, 9e18);
  if (c.checkpoint_every % c.thermo_every != 0)
    tr.fail("checkpoint_every", "must be a multiple of run.thermo_every (" + std::to_string(c.thermo_every) + ")");
  tr.reject_unknown();

  ConfigTable to = doc.table("output");
  to.path("file", c.output);
  c.checkpoint = c.output + ".checkpoint";
  to.path("checkpoint", c.checkpoint);
  if (c.checkpoint == c.output) to.fail("checkpoint", "is output.file ('" + c.output + "'); the checkpoint needs a file of its own");
  to.get("snapshot_every", c.snapshot_every, 0, 9e18);
  if (c.snapshot_every % c.thermo_every != 0)
    to.fail("snapshot_every", "must be a multiple of run.thermo_every (" + std::to_string(c.thermo_every) + ")");
  to.reject_unknown();

  read_analysis(doc.table("analysis"), c.analysis);
  read_sweep(doc.table("sweep"), c.sweep);

  ConfigTable tp = doc.table("parallel");
  tp.get("px", s.parallel.grid[0], 0, 1e6);
  tp.get("py", s.parallel.grid[1], 0, 1e6);
  if ((s.parallel.grid[0] == 0) != (s.parallel.grid[1] == 0)) {
    const bool x = s.parallel.grid[0] != 0;
    tp.fail(x ? "px" : "py", std::string("is given without parallel.") + (x ? "py" : "px") +
                                 " (give both, or neither: the grid is then chosen from the rank count)");
  }
  tp.reject_unknown();
  require_scales(doc, c);
  return c;
}

RunConfig load_config(const std::string& path, const std::vector<std::string>& overrides) {
  std::ifstream in(path);
  if (!in) throw ConfigError(path + ": cannot open the configuration file");
  std::stringstream buf;
  buf << in.rdbuf();
  return parse_config(buf.str(), path, overrides);
}

namespace {
// The flat walls' contact, where it differs from the pairs'.
std::string describe_walls(const RunConfig& c) {
  const ContactParams& p = c.setup.params;
  const ContactParams w = wall_params(c, p);
  if (w.kn == p.kn && w.kt == p.kt && w.gamma_n == p.gamma_n && w.gamma_t == p.gamma_t && w.mu == p.mu)
    return "\n  flat walls (where the scene has them): the same contact as two spheres, with m_eff = m_i";
  std::ostringstream o;
  o << "\n  flat walls (where the scene has them; [wall]): kn = " << w.kn << ", kt = " << w.kt << ", gamma_n = " << w.gamma_n
    << ", gamma_t = " << w.gamma_t << ", mu = " << w.mu << ", m_eff = m_i";
  return o.str();
}

std::string describe_engine(const RunConfig& c) {
  const auto& s = c.setup;
  const HardSphereRule& r = s.event_driven.rule;
  std::ostringstream o;
  o << "\nengine: " << s.engine;
  if (s.engine == "soft") return o.str() + " (soft-sphere DEM; the contact law below)";
  if (s.engine == "hybrid") {
    const HybridSetup& h = s.hybrid;
    o << " (starts " << h.start << "; every " << h.check_every << " steps the expected coordination z is measured: soft to hard "
      << "when z < " << h.z_to_hard << " for " << h.hold << " checks, hard to soft when z > " << h.z_to_soft
      << " or on inelastic collapse; soft phase: the [contact] law; hard phase:)";
  } else {
    o << " (hard spheres, exact flights under gravity; the [contact] law is not used)";
  }
  o << "\n  collision: e = " << r.e
    << (r.v_bizon > 0 ? ", e(v) = 1 - (1 - e)(v_n / " + number_text(r.v_bizon) + ")^(3/4) below it (Bizon)" : std::string(" (constant)"))
    << (r.mu > 0 ? ", Walton rough spheres mu = " + number_text(r.mu) + ", beta0 = " + number_text(r.beta0) : std::string(", smooth (no spin exchange)"))
    << "\n  TC model: " << (r.t_c > 0 ? "collisions within t_c = " + number_text(r.t_c) + " of a partner's last are elastic" : std::string("off"))
    << "; walls and frozen spheres: infinite mass, the same rule"
    << "\n  contacts for z, P(f) and the network: pairs that collided in the last " << s.event_driven.contact_window
    << " tau, force = impulse / window; run.dt is only the clock of sampling and output";
  return o.str();
}
}  // namespace

std::string describe(const RunConfig& c) {
  const auto& s = c.setup;
  const auto& p = s.params;
  std::ostringstream o;
  o << (c.units == "si" ? std::string("units: SI (m, kg, s, N); every scale given in the configuration\n")
                        : std::string("units: reduced (diameter d = 1 of a mean flowing sphere, mass m = 1, g = 1, tau = sqrt(d/g))\n"))
    << "scene: " << c.scene_kind;
  if (c.scene_kind == "chute")
    o << ", Lx = " << c.chute.lx << ", Ly = " << c.chute.ly << ", N flowing = " << c.chute.n_flowing
      << ", radii [" << c.chute.radius_min << ", " << c.chute.radius_max << "], seed " << c.chute.seed
      << "\n  base: frozen spheres (diameter ratio " << c.chute.base_ratio << ") cut as a " << c.chute.base_band
      << "-radius band below the top of a poured, settled bed (docs/physics.md)"
      << (c.chute.floor ? "; a flat backstop wall under the band" : "; no backstop wall");
  else if (c.scene_kind == "gas")
    o << ", " << 4 * c.gas.cells * c.gas.cells * c.gas.cells << " spheres (d = 1, m = 1) on an fcc lattice, phi = "
      << c.gas.phi << ", T = " << c.gas.temperature << (c.gas.walls ? ", flat walls at z = 0 and L" : ", periodic in z");
  else if (c.scene_kind == "impact")
    o << ": " << (c.impact.wall ? "a sphere onto the wall z = 0" : "two equal spheres") << ", radius " << c.impact.radius
      << ", density " << c.impact.density << ", relative speed " << c.impact.speed << " at " << c.impact.angle_deg
      << " deg from the line of centres, starting 0.1 radius apart";
  else if (c.scene_kind == "lammps_data")
    o << " from " << c.data_file << " (type 1 flowing, 2 frozen; shear history starts at zero)"
      << (std::isnan(c.floor_z) ? "; no floor wall" : "; floor wall at z = " + number_text(c.floor_z));
  else if (c.scene_kind == "state")
    o << " from " << c.state_file << ", group " << c.state_group
      << " (its particles, box, floor and tangential springs; forces recomputed with this configuration)";
  if (c.replicate[0] * c.replicate[1] > 1)
    o << "\n  replicated " << c.replicate[0] << " x " << c.replicate[1] << " over the periodic plane (springs follow their pairs)";
  if (c.velocity_noise > 0)
    o << "\n  velocity noise: uniform in [-" << c.velocity_noise << ", " << c.velocity_noise << "] per component, flowing spheres, seed " << c.chute.seed;
  o << "\ncontact: " << s.normal_model << (s.friction ? " with Cundall-Strack friction" : ", frictionless")
    << (c.youngs_modulus > 0 ? "\n  material: E = " + number_text(c.youngs_modulus) + ", nu = " + number_text(c.poisson_ratio) +
                                   ": kn = 4/3 E* with E* = E / (2 (1 - nu^2)) for two spheres; walls rigid, "
                                   "E* = E / (1 - nu^2): their kn and kt twice the values below"
                             : std::string())
    << "\n  kn = " << p.kn << ", kt = " << p.kt << ", gamma_n = " << p.gamma_n << (c.restitution > 0 ? " (from e)" : "")
    << ", gamma_t = " << p.gamma_t << (p.gamma_t == 0.5 * p.gamma_n ? " (= gamma_n/2, LAMMPS' default)" : "")
    << ", mu = " << p.mu
    << (p.mu_roll > 0 ? ", rolling resistance mu_roll = " + number_text(p.mu_roll) + " (torque mu_roll R_eff |F_n|)" : std::string(", no rolling resistance"))
    << "\n  normal force " << (p.limit_damping ? "clipped at zero (never attractive)" : "may turn attractive at the end of a contact (LAMMPS default)")
    << "\n  frozen (base) partners have infinite mass: m_eff = m_i"
    << describe_walls(c)
    << describe_engine(c)
    << "\ngravity: g = " << s.gravity.g << " at theta = " << s.gravity.theta_deg << " deg, g (sin theta, 0, -cos theta)"
    << "\nrun: dt = " << s.dt << ", steps = " << c.steps << ", skin = " << s.skin << " (rebuild at half the skin)"
    << ", thermo every " << c.thermo_every << ", overlap check every " << s.check_every
    << ", spatial sort every " << s.sort_every << " neighbour builds"
    << "\nenergy ledger: " << (s.energy_ledger ? "on (dissipation booked by kind; the log's ledger column is the energy balance residual)"
                                                : "off (run.energy_ledger = false: no dissipation booked, the log's ledger column says off)")
    << "\ncoordination: z counts overlapping pairs per flowing particle; z_flowing without and z_all with base contacts"
    << "\nparallel: under mpirun the box is split into px x py subdomains in x, y ("
    << (s.parallel.grid[0] ? std::to_string(s.parallel.grid[0]) + " x " + std::to_string(s.parallel.grid[1]) : std::string("chosen from the rank count"))
    << "); one process runs the whole box"
    << "\noutput: " << c.output << "; checkpoint " << c.checkpoint
    << (c.checkpoint_every > 0 ? " every " + std::to_string(c.checkpoint_every) + " steps and" : "") << " at the end";
  return o.str();
}

}  // namespace repose
