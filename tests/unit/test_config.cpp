// Bad input gets a clear error naming the file, the line and the key; good input gives the
// documented defaults; overrides from --set apply; LAMMPS data files round-trip.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>

#include "core/LammpsData.hpp"
#include "core/RunConfig.hpp"
#include "physics/Restitution.hpp"

namespace repose::test {

std::string error_of(const std::string& text, const std::vector<std::string>& ov = {}) {
  try {
    parse_config(text, "bad.toml", ov);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(Config, DefaultsAreThePapersModel) {
  const RunConfig c = parse_config("", "empty.toml");
  EXPECT_EQ(c.setup.normal_model, "hooke");
  EXPECT_TRUE(c.setup.friction);
  EXPECT_EQ(c.setup.params.kn, 2e5);
  EXPECT_DOUBLE_EQ(c.setup.params.kt, 2.0 / 7.0 * 2e5);
  EXPECT_EQ(c.setup.params.gamma_n, 50.0);
  EXPECT_EQ(c.setup.params.gamma_t, 25.0);
  EXPECT_EQ(c.setup.params.mu, 0.5);
  EXPECT_FALSE(c.setup.params.limit_damping);
  EXPECT_EQ(c.setup.dt, 1e-4);
  EXPECT_TRUE(c.setup.energy_ledger);
  EXPECT_NE(describe(c).find("energy ledger: on"), std::string::npos);
  EXPECT_NE(describe(parse_config("[run]\nenergy_ledger = false\n", "off.toml")).find("energy ledger: off"), std::string::npos);
  EXPECT_NE(describe(c).find("gamma_t = 25 (= gamma_n/2, LAMMPS' default)"), std::string::npos) << describe(c);
}

TEST(Config, ErrorsNameFileLineAndKey) {
  EXPECT_EQ(error_of("[contact]\nmu = \"high\"\n"), "bad.toml:2: key 'contact.mu' must be a number");
  EXPECT_EQ(error_of("[contact]\n\nkn = -5.0\n"), "bad.toml:3: key 'contact.kn' is -5, allowed range [1e-12, 1e+30]");
  EXPECT_NE(error_of("[contact]\nkx = 1.0\n").find("bad.toml:2: key 'contact.kx' is not a known key (allowed:"), std::string::npos);
  EXPECT_NE(error_of("[contact]\nmodel = \"jkr\"\n").find("bad.toml:2: key 'contact.model' is 'jkr', allowed: hooke, hertz"), std::string::npos);
  EXPECT_NE(error_of("[scene]\nkind = \"lammps_data\"\n").find("key 'scene.data_file' is required"), std::string::npos);
  EXPECT_NE(error_of("[contacts]\nmu = 0.1\n").find("bad.toml:1: 'contacts' is not a known section"), std::string::npos);
  EXPECT_NE(error_of("[run]\nsteps = 1.5\n").find("key 'run.steps' must be an integer"), std::string::npos);
  EXPECT_NE(error_of("[run\nsteps = 1\n").find("bad.toml:1:"), std::string::npos);
  // A value from --set has no line in the file: the error names the override instead.
  EXPECT_EQ(error_of("[contact]\nmu = 0.5\n", {"contact.mu=abc"}), "bad.toml (--set contact.mu): key 'contact.mu' must be a number");
  EXPECT_EQ(error_of("", {"contact.kn=-1.0"}), "bad.toml (--set contact.kn): key 'contact.kn' is -1, allowed range [1e-12, 1e+30]");
  EXPECT_EQ(error_of("", {"sweep.theta_start=20.0", "sweep.theta_end=22.5"}),
            "bad.toml (--set sweep.theta_end): key 'sweep.theta_end' must be below theta_start (20)");
  EXPECT_NE(error_of("[sweep]\nsteady_test = \"fit\"\n").find("bad.toml:2: key 'sweep.steady_test' is 'fit', allowed: change, relaxation"),
            std::string::npos);
  EXPECT_FALSE(parse_config("", "empty.toml").sweep.relaxation_test);
  EXPECT_TRUE(parse_config("[sweep]\nsteady_test = \"relaxation\"\n", "fit.toml").sweep.relaxation_test);
  EXPECT_NE(error_of("", {"contacts.mu=0.1"}).find("bad.toml (--set contacts): 'contacts' is not a known section"), std::string::npos);
  // A required key of a section the file does not have: the file, no line.
  EXPECT_EQ(error_of("", {"scene.kind=lammps_data"}).rfind("bad.toml: key 'scene.data_file' is required", 0), 0u)
      << error_of("", {"scene.kind=lammps_data"});
  EXPECT_NE(error_of("[contact]\nfriction = false\nmu_roll = 0.1\n").find("bad.toml:3: key 'contact.mu_roll' needs friction = true"),
            std::string::npos);
  EXPECT_NE(error_of("[parallel]\npx = 2\n").find("bad.toml:2: key 'parallel.px' is given without parallel.py"), std::string::npos);
  EXPECT_NE(error_of("[engine]\nkind = \"hybrid\"\n[run]\nenergy_ledger = false\n")
                .find("bad.toml:4: key 'run.energy_ledger' is false, but engine.kind = 'hybrid'"),
            std::string::npos);
}

// An empty file name would be found only when the run ends and cannot write its output.
TEST(Config, FileNamesAreNotEmpty) {
  EXPECT_NE(error_of("[output]\ncheckpoint = \"\"\n").find("bad.toml:2: key 'output.checkpoint' is empty; give a file name"),
            std::string::npos);
  EXPECT_NE(error_of("", {"output.file=\"\""}).find("key 'output.file' is empty"), std::string::npos);
  EXPECT_NE(error_of("[scene]\nkind = \"state\"\nstate_file = \"\"\n").find("bad.toml:3: key 'scene.state_file' is empty"),
            std::string::npos);
  EXPECT_NE(error_of("[output]\nfile = \"a.h5\"\ncheckpoint = \"a.h5\"\n")
                .find("bad.toml:3: key 'output.checkpoint' is output.file ('a.h5'); the checkpoint needs a file of its own"),
            std::string::npos);
}

TEST(Config, LoadedAndReplicatedScenes) {
  EXPECT_NE(error_of("[scene]\nkind = \"state\"\n").find("key 'scene.state_file' is required"), std::string::npos);
  EXPECT_NE(error_of("[scene]\nstate_file = \"a.h5\"\n").find("bad.toml:2: key 'scene.state_file' is only for kind = 'state'"),
            std::string::npos);
  EXPECT_NE(error_of("[scene]\nvelocity_noise = 0.1\n").find("bad.toml:2: key 'scene.velocity_noise' is for loaded scenes"),
            std::string::npos);
  EXPECT_NE(error_of("[scene]\nkind = \"gas\"\nreplicate_y = 2\n").find("bad.toml:3: key 'scene.replicate_y' is for chute scenes"),
            std::string::npos);
  EXPECT_NE(error_of("[scene]\nreplicate_x = 0\n").find("bad.toml:2: key 'scene.replicate_x' is 0, allowed range [1, 10000]"),
            std::string::npos);
  EXPECT_NE(error_of("[scene]\nkind = \"state\"\nstate_file = \"a.h5\"\n[engine]\nkind = \"hybrid\"\n")
                .find("bad.toml:5: key 'engine.kind' must be 'soft' for scene.kind = 'state'"),
            std::string::npos);
  const RunConfig c = parse_config("[scene]\nkind = \"state\"\nstate_file = \"a.h5\"\nreplicate_x = 5\nreplicate_y = 4\nvelocity_noise = 1e-3\n", "ok.toml");
  EXPECT_EQ(c.state_group, "/engine");
  const std::string d = describe(c);
  EXPECT_NE(d.find("from a.h5, group /engine (its particles, box, floor and tangential springs; forces recomputed"), std::string::npos) << d;
  EXPECT_NE(d.find("replicated 5 x 4 over the periodic plane"), std::string::npos) << d;
  EXPECT_NE(d.find("velocity noise: uniform in [-0.001, 0.001]"), std::string::npos) << d;
}

TEST(Config, OverridesAndRestitution) {
  const RunConfig c = parse_config("[contact]\nmu = 0.5\n", "x.toml", {"contact.mu=0.3", "gravity.theta=21.5"});
  EXPECT_EQ(c.setup.params.mu, 0.3);
  EXPECT_EQ(c.setup.gravity.theta_deg, 21.5);
  // gamma_n from e: the closed form must give back e for the two-sphere m_eff.
  const RunConfig r = parse_config("[contact]\nrestitution = 0.7\n", "e.toml");
  EXPECT_NEAR(hooke_restitution(r.setup.params.kn, r.setup.params.gamma_n, 0.5), 0.7, 1e-12);
  EXPECT_NE(error_of("[contact]\nrestitution = 0.7\ngamma_n = 3.0\n").find("exclusive"), std::string::npos);
}

// Hertz from the material: a pair's k_n is 4/3 E* with E* = E / (2 (1 - nu^2)), a rigid wall's
// (E* = E / (1 - nu^2)) twice that, k_t scaled alike; the keys are refused outside that use.
TEST(Config, HertzFromTheMaterial) {
  const double E = 7.0e7, nu = 0.3;
  const RunConfig c = parse_config("[contact]\nmodel = 'hertz'\nyoungs_modulus = 7.0e7\npoisson_ratio = 0.3\n", "m.toml");
  const double estar = E / (2 * (1 - nu * nu));
  EXPECT_NEAR(c.setup.params.kn / (4.0 / 3.0 * estar), 1.0, 1e-15);
  EXPECT_NEAR(c.setup.params.kt / c.setup.params.kn, 2.0 / 7.0, 1e-15);
  const ContactParams w = wall_params(c, c.setup.params);
  EXPECT_NEAR(w.kn / (4.0 / 3.0 * E / (1 - nu * nu)), 1.0, 1e-15);
  EXPECT_NEAR(w.kt / c.setup.params.kt, 2.0, 1e-15);
  EXPECT_EQ(w.gamma_n, c.setup.params.gamma_n);
  const RunConfig plain = parse_config("", "plain.toml");  // without a material, walls are the pairs'
  EXPECT_EQ(wall_params(plain, plain.setup.params).kn, plain.setup.params.kn);
  EXPECT_NE(error_of("[contact]\nyoungs_modulus = 7.0e7\npoisson_ratio = 0.3\n").find("contact.youngs_modulus"), std::string::npos);
  EXPECT_NE(error_of("[contact]\nmodel = 'hertz'\nyoungs_modulus = 7.0e7\n").find("contact.poisson_ratio"), std::string::npos);
  EXPECT_NE(error_of("[contact]\nmodel = 'hertz'\npoisson_ratio = 0.3\n").find("contact.poisson_ratio"), std::string::npos);
  EXPECT_NE(error_of("[contact]\nmodel = 'hertz'\nkn = 1e5\nyoungs_modulus = 7.0e7\npoisson_ratio = 0.3\n").find("exclusive"),
            std::string::npos);
}

// [wall]: each key replaces the pairs' value for the flat walls; k_t and gamma_t follow a wall's
// own k_n and gamma_n as the pairs' do; the event-driven engine refuses them.
TEST(Config, WallsWithTheirOwnContact) {
  const RunConfig c = parse_config("[wall]\nkn = 4.0e5\ngamma_n = 10.0\nmu = 0.2\n", "w.toml");
  const ContactParams& p = c.setup.params;
  const ContactParams w = wall_params(c, p);
  EXPECT_EQ(w.kn, 4.0e5);
  EXPECT_EQ(w.kt, 2.0 / 7.0 * 4.0e5);
  EXPECT_EQ(w.gamma_n, 10.0);
  EXPECT_EQ(w.gamma_t, 5.0);
  EXPECT_EQ(w.mu, 0.2);
  EXPECT_EQ(p.kn, 2.0e5);  // the pairs keep theirs
  EXPECT_EQ(p.mu, 0.5);
  const RunConfig k = parse_config("[wall]\nkt = 1.0e4\ngamma_t = 3.0\n", "k.toml");
  EXPECT_EQ(wall_params(k, k.setup.params).kt, 1.0e4);
  EXPECT_EQ(wall_params(k, k.setup.params).gamma_t, 3.0);
  EXPECT_EQ(wall_params(k, k.setup.params).kn, k.setup.params.kn);
  EXPECT_NE(error_of("[engine]\nkind = 'event_driven'\n[wall]\nmu = 0.1\n").find("wall.mu"), std::string::npos);
  EXPECT_NE(error_of("[wall]\nfriction = true\n").find("wall.friction"), std::string::npos);
  EXPECT_NE(error_of("[wall]\nmu = -1.0\n").find("wall.mu"), std::string::npos);
}

TEST(LammpsData, RoundTripsAndRejectsBadFiles) {
  Scene s;
  s.box.hi[0] = 7; s.box.hi[1] = 5;
  s.particles = HostParticles(3);
  for (int i = 0; i < 3; ++i) {
    for (int d = 0; d < 3; ++d) { s.particles.x(i, d) = 0.1 + i + 0.3 * d; s.particles.v(i, d) = 0.01 * (i - d); s.particles.omega(i, d) = 0.5 * d; }
    s.particles.radius(i) = 0.5 + 0.1 * i;
    s.particles.mass(i) = sphere_mass(s.particles.radius(i), 1.9);
    s.particles.gid(i) = 10 + i;
    s.particles.flag(i) = i == 0 ? Frozen : Flowing;
  }
  const std::string path = testing::TempDir() + "/roundtrip.data";
  write_lammps_data(path, s, -1, 10);
  const Scene r = read_lammps_data(path);
  ASSERT_EQ(r.particles.n, 3);
  EXPECT_EQ(r.n_base, 1);
  EXPECT_EQ(r.box.hi[0], 7.0);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(r.particles.gid(i), s.particles.gid(i));
    EXPECT_EQ(r.particles.flag(i), s.particles.flag(i));
    EXPECT_EQ(r.particles.radius(i), s.particles.radius(i));
    EXPECT_NEAR(r.particles.mass(i) / s.particles.mass(i), 1.0, 1e-15);
    for (int d = 0; d < 3; ++d) {
      EXPECT_EQ(r.particles.x(i, d), s.particles.x(i, d));
      EXPECT_EQ(r.particles.v(i, d), s.particles.v(i, d));
      EXPECT_EQ(r.particles.omega(i, d), s.particles.omega(i, d));
    }
  }
  std::ofstream(path) << "title\n\n2 atoms\n0 1 xlo xhi\n0 1 ylo yhi\n0 1 zlo zhi\n\nAtoms\n\n1 1 1.0 1.9 0 0 0\n1 1 1.0 1.9 0 0 0\n";
  try {
    read_lammps_data(path);
    ADD_FAILURE() << "duplicate id accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("roundtrip.data:11: duplicate atom id 1"), std::string::npos) << e.what();
  }
}

}  // namespace repose::test
