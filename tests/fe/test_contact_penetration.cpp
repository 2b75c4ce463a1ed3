// Penetration check of the contact stage (contact.hpp, issue 3): a node that goes deeper behind
// a segment than the segment's element thickness stops the run with a SimulationError naming the
// interface, the node and the time, and the state stays at the last good cycle.
// Set-up (E = 1 GPa, so that a cycle moves the cube by under 1 mm): a 40 mm cube (2 x 2 x 2 elements of 20 mm) dropped at 50 m/s onto a 100 x 100 x 20 mm
// plate (one element of 20 mm through the thickness) through a frictionless sliding interface
// with a tiny penalty scale (1e-6): the contact barely decelerates the cube, so a node crosses
// the 20 mm element thickness after (1 mm gap + 20 mm) / 50 m/s = 0.42 ms (analytic, uniform
// motion; tolerance: one stable time step, at which it is detected, + 1 % for the slight
// deceleration by the soft contact).
// Control: the same drop at 1 m/s with the default stiff penalty runs to its end without error.
// Beyond the search depth: a 1 mm cube pushed quasi-statically (one contact call per 0.1 mm, the
// tracking kept) 0 to 19 mm into a 20 mm plate element: the force on its lowest node stays
// k |g| (one spring, k constant to 1e-9) past the search depth (10 mm, half the element's
// thickness), where the search drops the node and the stage follows it on its tracked segment
// (before: the force fell to zero there, and the node fell through freely).
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "fe_test_util.hpp"
#include "occusim/fe/contact.hpp"
#include "occusim/fe/error.hpp"
#include "occusim/fe/solver.hpp"

using namespace occusim::fe;
using namespace occusim::fe::testing;

namespace {
Model drop(double speed, double penalty_scale, double end_time) {
  ModelBuilder b;
  const int mat = b.add_material(elastic(1e9, 0.3, 1000));  // stiff: a short stable step (~15 us)
  const int plate = b.add_part(part_of(mat, "plate")), cube = b.add_part(part_of(mat, "cube"));
  add_block(b, plate, 5, 5, 1, 0.1, 0.1, 0.02);
  // cube centred over the plate, 1 mm above it (node ids offset by 1000)
  add_block(b, cube, 2, 2, 2, 0.04, 0.04, 0.04, 0.0, 1, 1000, 0.03, 0.03, 0.021);
  InitialVelocity iv; iv.node_set = b.add_part_node_set("cube_nodes", {cube}); iv.v_mps = {0, 0, -speed};
  b.model().initial_velocity.push_back(iv);
  ContactInterface ci; ci.name = "drop"; ci.kind = ContactInterface::Kind::Sliding;
  ci.parts_a = {cube}; ci.parts_b = {plate}; ci.penalty_scale = penalty_scale;
  b.model().contacts.push_back(ci);
  b.model().controls.end_time_s = end_time;
  return b.build();
}
}  // namespace

TEST(ContactPenetration, DeepPenetrationNamesInterfaceNodeAndTime) {
  const Model m = drop(50.0, 1e-6, 1e-3);
  Solver solver(m, 1);
  State s = solver.initial_state();
  const double dt0 = s.dt;
  State last_seen;
  try {
    solver.run(s, [&](const Model&, const State& st) { last_seen = st; return true; });
    FAIL() << "expected a penetration error";
  } catch (const SimulationError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("contact 'drop'"), std::string::npos) << msg;
    EXPECT_NE(msg.find("node "), std::string::npos) << msg;
    EXPECT_NE(msg.find("t = "), std::string::npos) << msg;
    EXPECT_EQ(e.part, "drop");
    EXPECT_NEAR(e.time_s, 0.021 / 50.0, dt0 + 0.01 * 0.021 / 50.0);  // within one cycle (+1 %)
    // the node named (user id) is a bottom node of the cube (entering the plate) or a top node of
    // the plate (entering the cube)
    const size_t at = msg.find("node ");
    ASSERT_NE(at, std::string::npos);
    const int32_t n = m.find_node(std::stol(msg.substr(at + 5)));
    ASSERT_GE(n, 0) << msg;
    const double z0 = m.X[size_t(n) * 3 + 2];
    EXPECT_TRUE(std::fabs(z0 - 0.021) < 1e-9 || std::fabs(z0 - 0.02) < 1e-9) << msg;
  }
  // nothing of the failed cycle was committed: the state is the last one the observer saw
  EXPECT_EQ(s.cycle, last_seen.cycle);
  EXPECT_EQ(s.x, last_seen.x);
  EXPECT_EQ(s.v, last_seen.v);
}

TEST(ContactPenetration, StiffContactRunsWithoutError) {
  const Model m = drop(1.0, 10.0, 4e-3);
  Solver solver(m, 1);
  State s = solver.initial_state();
  EXPECT_NO_THROW(EXPECT_TRUE(solver.run(s)));
  EXPECT_GT(s.t, 4e-3 * (1 - 1e-9));
}

TEST(ContactPenetration, ForceContinuesPastTheSearchDepth) {
  ModelBuilder b;
  const int mat = b.add_material(elastic(1e6, 0.3, 1000));
  const int plate = b.add_part(part_of(mat, "plate")), cube = b.add_part(part_of(mat, "cube"));
  add_block(b, plate, 1, 1, 1, 0.02, 0.02, 0.02);                           // top face z = 0.02
  add_block(b, cube, 1, 1, 1, 0.001, 0.001, 0.001, 0.0, 1, 100, 0.0095, 0.0095, 0.02);  // resting on it
  ContactInterface ci; ci.name = "push"; ci.parts_a = {cube}; ci.parts_b = {plate};
  b.model().contacts.push_back(ci);
  const Model m = b.build();
  Solver solver(m, 1);
  State st = solver.initial_state();
  int32_t p_node = -1;  // the cube's lowest node nearest the plate's centre
  for (int32_t k = 0; k < m.num_nodes(); ++k)
    if (m.node_id[size_t(k)] > 100 && m.X[size_t(k) * 3 + 2] == 0.02 && m.X[size_t(k) * 3] > 0.01 &&
        m.X[size_t(k) * 3 + 1] > 0.01)
      p_node = k;
  ASSERT_GE(p_node, 0);
  std::vector<double> v(m.X.size(), 0.0);
  double k_first = 0;
  int beyond = 0;
  for (int i = 1; i <= 190; ++i) {
    const double depth = 1e-4 * i;
    std::vector<double> pos = m.X, f(pos.size(), 0.0);
    for (int32_t k = 0; k < m.num_nodes(); ++k)
      if (m.node_id[size_t(k)] > 100) pos[size_t(k) * 3 + 2] -= depth;
    ASSERT_NO_THROW(contact_forces(m, pos.data(), v.data(), 1e-6, st.contact, f.data()));
    const double fz = f[size_t(p_node) * 3 + 2], k_now = fz / depth;
    if (i == 1) k_first = k_now;
    ASSERT_GT(k_first, 0.0);
    EXPECT_NEAR(k_now, k_first, 1e-9 * k_first) << "depth " << depth * 1e3 << " mm";
    if (depth > 0.0105) ++beyond;
  }
  EXPECT_GT(beyond, 80);  // samples past the search depth
}
