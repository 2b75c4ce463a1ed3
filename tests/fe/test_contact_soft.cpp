// Soft-material stiffness floor of the penalty contact (contact.hpp, ContactInterface::soft_scale):
// k >= soft_scale m_min / dt^2.
// Set-up: an 18 mm single-hexahedron soft block (E = 20 kPa, nu = 0.3, rho = 1000: the modulus of a
// hollow organ) resting on a fixed stiff plate (5 x 5 elements of 20 mm, 20 mm thick, E = 1 GPa,
// rho = 8000 so that the block's nodes carry the smaller mass), its four bottom corners inside one
// plate face (no plate node under the block, no feature edge nearby), under a 200 m/s^2 (~20 g)
// body load, settled with mass-proportional velocity damping.
// Analytic static penetration with the floor (each bottom node carries M a / 4 = 2 m_node a, and
// k = 0.1 m_node / dt^2): g = 20 a dt^2, independent of the masses; tolerance 1 % (the damping
// leaves a residual oscillation far below that after 60 ms, the block's slowest period ~20 ms).
// Without the floor the stiffness is the block's own K A^2 / V, capped at 0.125 m / dt_e^2 with
// the block's element dt_e ~ 3.5 ms: ~10 N/m, so a bottom node goes 40 mm deep (analytic) and the
// run stops with the penetration error. The floor leaves the stable time step unchanged.
// A soft scale above 0.125 (the stability limit) is an input error.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "fe_test_util.hpp"
#include "occusim/fe/error.hpp"
#include "occusim/fe/solver.hpp"

using namespace occusim::fe;
using namespace occusim::fe::testing;

namespace {
constexpr double kAccel = 200.0;   // m/s^2, downwards
constexpr double kPlateTop = 0.02;  // m

Model block_on_plate(double soft_scale) {
  ModelBuilder b;
  const int stiff = b.add_material(elastic(1e9, 0.3, 8000, "plate"));
  const int soft = b.add_material(elastic(20e3, 0.3, 1000, "organ"));
  const int plate = b.add_part(part_of(stiff, "plate")), block = b.add_part(part_of(soft, "block"));
  add_block(b, plate, 5, 5, 1, 0.1, 0.1, kPlateTop);
  add_block(b, block, 1, 1, 1, 0.018, 0.018, 0.018, 0.0, 1, 1000, 0.041, 0.041, kPlateTop);
  FixedBC fix; fix.node_set = b.add_part_node_set("plate_nodes", {plate});
  b.model().fixed.push_back(fix);
  b.model().gravity_mps2 = {0, 0, -kAccel};
  ContactInterface ci; ci.name = "rest"; ci.kind = ContactInterface::Kind::Sliding;
  ci.parts_a = {block}; ci.parts_b = {plate}; ci.soft_scale = soft_scale;
  b.model().contacts.push_back(ci);
  b.model().controls.end_time_s = 1.0;
  return b.build();
}

// Steps to t_end with v <- exp(-c dt) v after every cycle; returns the state.
State settle(const Model& m, double t_end, double c_per_s) {
  Solver solver(m, 1);
  State s = solver.initial_state();
  while (s.t < t_end) {
    solver.step(s);
    const double f = std::exp(-c_per_s * s.dt);
    for (double& vi : s.v) vi *= f;
  }
  return s;
}
}  // namespace

TEST(ContactSoftFloor, StaticPenetrationMatchesFloorStiffness) {
  const Model m = block_on_plate(0.1);
  const State s = settle(m, 0.06, 300.0);
  const double g_expected = 20.0 * kAccel * s.dt * s.dt;
  for (int64_t id : {1001, 1002, 1003, 1004}) {  // the block's bottom corners
    const int32_t n = m.find_node(id);
    ASSERT_GE(n, 0);
    const double g = kPlateTop - s.x[size_t(n) * 3 + 2];
    EXPECT_NEAR(g, g_expected, 0.01 * g_expected) << "node " << id << ", dt " << s.dt;
  }
  // the contact carries the block's weight
  EXPECT_NEAR(s.contact[0].force_N[2], -1000 * std::pow(0.018, 3) * kAccel, 0.01 * 1000 * std::pow(0.018, 3) * kAccel);
}

TEST(ContactSoftFloor, WithoutFloorTheSoftBlockSinksThrough) {
  const Model m = block_on_plate(0.0);
  EXPECT_THROW(settle(m, 0.06, 300.0), SimulationError);
}

TEST(ContactSoftFloor, StableStepUnchanged) {
  const Model with = block_on_plate(0.1), without = block_on_plate(0.0);
  Solver a(with, 1), b(without, 1);
  EXPECT_EQ(a.initial_state().dt, b.initial_state().dt);
}

TEST(ContactSoftFloor, ScaleAboveStabilityLimitIsAnInputError) {
  try {
    block_on_plate(0.2);
    FAIL() << "expected an input error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("contact 'rest'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("soft scale"), std::string::npos) << e.what();
  }
}
