// The semi-explicit Euler step's own articulated-body forward dynamics (simulation.cpp) gives
// Simbody's accelerations (realize(Acceleration)) at the same state: the seated all-multibody
// occupant (free root, quaternion) and the limbs-and-head chain, at random speeds of +-5 rad/s
// (large gyroscopic and Coriolis terms), with interior contact. udot is read back from one step
// of h = 1e-7 s (u1 = u0 + h udot): agreement to 1e-11 relative, the read-back's resolution.
#include "mb_test_util.hpp"
#include "occusim/multibody/scenario.hpp"

#include <gtest/gtest.h>

#include <random>

using namespace occusim::multibody;

namespace {
void check(bool chain) {
  Scenario sc = read_scenario(mbtest::src("scenarios/multibody/seated_interior.yaml"));
  if (chain) {
    sc.spec.root = OccupantSpec::Root::welded;
    sc.spec.locked_prefixes = {"lumbar_", "thoracic_"};
  }
  OccupantModel model(sc.spec);
  SimTK::State s = model.initial_state(sc.joint_angles_rad);
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> speed(-5, 5);
  for (int i = 0; i < s.getNU(); ++i) s.updU()[i] = speed(rng);
  model.system().realize(s, SimTK::Stage::Acceleration);
  const SimTK::Vector ref = s.getUDot(), u0 = s.getU();
  const double h = 1e-7;
  Simulation sim(model, s, {IntegratorSettings::Method::semi_explicit_euler, h, 0});
  sim.step();
  double err = 0, mag = 0;
  for (int i = 0; i < s.getNU(); ++i) {
    err = std::max(err, std::abs((sim.state().getU()[i] - u0[i]) / h - ref[i]));
    mag = std::max(mag, std::abs(ref[i]));
  }
  std::printf("%s: max |udot - Simbody's| %.3g (max |udot| %.3g)\n", chain ? "chain" : "full", err, mag);
  EXPECT_GT(mag, 100.0);
  EXPECT_LT(err, 1e-11 * mag);
}
}  // namespace

TEST(ForwardDynamics, FullOccupantEqualsSimbody) { check(false); }
TEST(ForwardDynamics, ChainEqualsSimbody) { check(true); }
