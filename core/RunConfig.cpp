#include "core/RunConfig.hpp"

#include <toml++/toml.h>

#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "physics/Restitution.hpp"

namespace repose {

namespace {

// Reads typed keys out of one TOML table, remembering which were used so unknown keys can be reported.
class Table {
 public:
  Table(const toml::table* t, std::string name, const std::string& file) : t_(t), name_(std::move(name)), file_(file) {}

  template <class T>
  void get(const char* key, T& out, double lo = -1e300, double hi = 1e300) {
    used_.insert(key);
    if (!t_) return;
    const toml::node* n = t_->get(key);
    if (!n) return;
    if constexpr (std::is_same_v<T, bool>) {
      auto v = n->value_exact<bool>();
      if (!v) fail(n, key, "must be true or false");
      out = *v;
    } else if constexpr (std::is_same_v<T, std::string>) {
      auto v = n->value_exact<std::string>();
      if (!v) fail(n, key, "must be a string");
      out = *v;
    } else {
      std::optional<double> v = n->is_integer() ? std::optional<double>(double(*n->value<std::int64_t>())) : n->value_exact<double>();
      if (!v) fail(n, key, "must be a number");
      if (!(*v >= lo && *v <= hi)) {
        std::ostringstream m;
        m << "is " << *v << ", allowed range [" << lo << ", " << hi << "]";
        fail(n, key, m.str());
      }
      if constexpr (std::is_integral_v<T>) {
        if (!n->is_integer()) fail(n, key, "must be an integer");
      }
      out = T(*v);
    }
  }
  void choice(const char* key, std::string& out, const std::vector<std::string>& allowed) {
    get(key, out);
    for (const auto& a : allowed) if (a == out) return;
    std::string list;
    for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
    fail(t_ ? t_->get(key) : nullptr, key, "is '" + out + "', allowed: " + list);
  }
  bool has(const char* key) const { return t_ && t_->get(key); }
  void require(const char* key) const {
    if (!has(key)) fail(nullptr, key, "is required");
  }
  void reject_unknown() const {
    if (!t_) return;
    for (const auto& [k, v] : *t_) {
      if (used_.count(std::string(k.str()))) continue;
      std::string list;
      for (const auto& u : used_) list += (list.empty() ? "" : ", ") + u;
      fail(&v, std::string(k.str()).c_str(), "is not a known key (allowed: " + list + ")");
    }
  }
  [[noreturn]] void fail(const toml::node* n, const std::string& key, const std::string& what) const {
    int line = n ? int(n->source().begin.line) : (t_ ? int(t_->source().begin.line) : 0);
    throw ConfigError(file_ + ":" + std::to_string(line) + ": key '" + name_ + (name_.empty() ? "" : ".") + key + "' " + what);
  }

 private:
  const toml::table* t_;
  std::string name_;
  const std::string& file_;
  std::set<std::string> used_;
};

void apply_override(toml::table& root, const std::string& ov) {
  const auto eq = ov.find('=');
  if (eq == std::string::npos || eq == 0) throw ConfigError("--set " + ov + ": expected key=value, e.g. contact.mu=0.3");
  const std::string path = ov.substr(0, eq), value = ov.substr(eq + 1);
  toml::table parsed;
  try {
    parsed = toml::parse("v = " + value);
  } catch (const toml::parse_error&) {
    try { parsed = toml::parse("v = \"" + value + "\""); }  // a bare word is taken as a string
    catch (const toml::parse_error& e) { throw ConfigError("--set " + ov + ": cannot parse the value: " + std::string(e.description())); }
  }
  toml::table* t = &root;
  std::string rest = path;
  for (auto dot = rest.find('.'); dot != std::string::npos; dot = rest.find('.')) {
    const std::string part = rest.substr(0, dot);
    rest = rest.substr(dot + 1);
    if (!t->get(part)) t->insert(part, toml::table{});
    t = t->get(part)->as_table();
    if (!t) throw ConfigError("--set " + ov + ": '" + part + "' is not a table");
  }
  t->insert_or_assign(rest, *parsed.get("v"));
}

}  // namespace

RunConfig parse_config(const std::string& text, const std::string& name, const std::vector<std::string>& overrides) {
  toml::table root;
  try {
    root = toml::parse(text, name);
  } catch (const toml::parse_error& e) {
    throw ConfigError(name + ":" + std::to_string(e.source().begin.line) + ": " + std::string(e.description()));
  }
  for (const auto& ov : overrides) apply_override(root, ov);
  RunConfig c;
  c.source = name;
  std::ostringstream effective;
  effective << root;
  c.text = effective.str();

  Table top(&root, "", name);
  for (const char* section : {"units", "scene", "contact", "gravity", "run", "output"}) {
    const toml::node* n = root.get(section);
    if (n && !n->is_table()) top.fail(n, section, "must be a table");
  }
  std::string units = "reduced";
  Table tu(root["units"].as_table(), "units", name);
  tu.choice("system", units, {"reduced"});
  tu.reject_unknown();

  Table ts(root["scene"].as_table(), "scene", name);
  std::string preset = "custom";
  ts.choice("kind", c.scene_kind, {"chute", "lammps_data"});
  ts.choice("preset", preset, {"custom", "paper", "paper_large"});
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
  ts.get("seed", c.chute.seed, 0, 9.2e18);
  ts.get("data_file", c.data_file);
  if (c.chute.radius_max < c.chute.radius_min) ts.fail(root["scene"]["radius_max"].node(), "radius_max", "must be >= radius_min");
  if (c.scene_kind == "lammps_data") ts.require("data_file");
  ts.reject_unknown();

  EngineSetup& s = c.setup;
  ContactParams& p = s.params;
  Table tc(root["contact"].as_table(), "contact", name);
  tc.choice("model", s.normal_model, {"hooke", "hertz"});
  tc.get("friction", s.friction);
  tc.get("kn", p.kn, 1e-12, 1e30);
  p.kt = 2.0 / 7.0 * p.kn;
  tc.get("kt", p.kt, 0, 1e30);
  tc.get("gamma_n", p.gamma_n, 0, 1e12);
  tc.get("restitution", c.restitution, 1e-6, 1.0);
  if (c.restitution > 0) {
    if (tc.has("gamma_n")) tc.fail(root["contact"]["restitution"].node(), "restitution", "and gamma_n are exclusive: give one");
    if (s.normal_model != "hooke") tc.fail(root["contact"]["restitution"].node(), "restitution", "is only derived in closed form for model = 'hooke'");
    // gamma_n from e with the particle-particle m_eff of two mean spheres (docs/physics.md).
    const double r = 0.5 * (c.chute.radius_min + c.chute.radius_max);
    const double meff = 0.5 * sphere_mass(r, c.chute.density);
    const double l = std::log(c.restitution);
    p.gamma_n = -2.0 * l * std::sqrt(p.kn / meff / (pi * pi + l * l));
  }
  p.gamma_t = 0.5 * p.gamma_n;
  tc.get("gamma_t", p.gamma_t, 0, 1e12);
  tc.get("mu", p.mu, 0, 1e6);
  tc.get("limit_damping", p.limit_damping);
  tc.reject_unknown();

  Table tg(root["gravity"].as_table(), "gravity", name);
  tg.get("g", s.gravity.g, 0, 1e12);
  tg.get("theta", s.gravity.theta_deg, -90, 90);
  tg.reject_unknown();

  Table tr(root["run"].as_table(), "run", name);
  tr.get("dt", s.dt, 1e-15, 1e3);
  tr.get("steps", c.steps, 0, 9e18);
  tr.get("skin", s.skin, 1e-6, 1e3);
  tr.get("thermo_every", c.thermo_every, 1, 2e9);
  tr.get("check_every", s.check_every, 1, 2e9);
  tr.choice("backend", c.backend, {"default", "serial", "openmp", "cuda"});
  tr.reject_unknown();

  Table to(root["output"].as_table(), "output", name);
  to.get("file", c.output);
  to.reject_unknown();
  for (const auto& [k, v] : root) {
    const std::string key(k.str());
    if (key != "units" && key != "scene" && key != "contact" && key != "gravity" && key != "run" && key != "output")
      top.fail(&v, key, "is not a known section (allowed: units, scene, contact, gravity, run, output)");
  }
  return c;
}

RunConfig load_config(const std::string& path, const std::vector<std::string>& overrides) {
  std::ifstream in(path);
  if (!in) throw ConfigError(path + ": cannot open the configuration file");
  std::stringstream buf;
  buf << in.rdbuf();
  return parse_config(buf.str(), path, overrides);
}

std::string describe(const RunConfig& c) {
  const auto& s = c.setup;
  const auto& p = s.params;
  std::ostringstream o;
  o << "units: reduced (diameter d = 1 of a mean flowing sphere, mass m = 1, g = 1, tau = sqrt(d/g))\n"
    << "scene: " << c.scene_kind;
  if (c.scene_kind == "chute")
    o << ", Lx = " << c.chute.lx << ", Ly = " << c.chute.ly << ", N flowing = " << c.chute.n_flowing
      << ", radii [" << c.chute.radius_min << ", " << c.chute.radius_max << "], seed " << c.chute.seed
      << "\n  base: frozen spheres (diameter ratio " << c.chute.base_ratio << ") cut as a " << c.chute.base_band
      << "-radius band below the top of a poured, settled bed (docs/physics.md)";
  else
    o << " from " << c.data_file << " (type 1 flowing, 2 frozen; shear history starts at zero)";
  o << "\ncontact: " << s.normal_model << (s.friction ? " with Cundall-Strack friction" : ", frictionless")
    << "\n  kn = " << p.kn << ", kt = " << p.kt << ", gamma_n = " << p.gamma_n << (c.restitution > 0 ? " (from e)" : "")
    << ", gamma_t = " << p.gamma_t << (p.gamma_t == 0.5 * p.gamma_n ? " (= gamma_n/2, LAMMPS' default)" : "")
    << ", mu = " << p.mu << "\n  normal force " << (p.limit_damping ? "clipped at zero (never attractive)" : "may turn attractive at the end of a contact (LAMMPS default)")
    << "\n  frozen (base) partners have infinite mass: m_eff = m_i"
    << "\ngravity: g = " << s.gravity.g << " at theta = " << s.gravity.theta_deg << " deg, g (sin theta, 0, -cos theta)"
    << "\nrun: dt = " << s.dt << ", steps = " << c.steps << ", skin = " << s.skin << " (rebuild at half the skin)"
    << ", thermo every " << c.thermo_every << ", overlap check every " << s.check_every
    << "\ncoordination: z counts overlapping pairs per flowing particle; z_flowing without and z_all with base contacts"
    << "\noutput: " << c.output;
  return o.str();
}

}  // namespace repose
