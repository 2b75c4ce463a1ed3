// Penalty contact at the folds of a master surface (contact.cpp: the convex-corner test and the
// range extension, which stops at concave edges). Node-to-segment contact takes the shallowest
// penetrated segment; with segments extended beyond their edges (kEdgeTolerance, 5 % of the
// half-size), the gap used to jump at folds that are too shallow to be feature edges (< 30 deg):
// a spring switched on with a finite gap puts 1/2 k dg^2 of energy into the model each time.
//
// Set-up: a master slab of two 20 mm hexahedra, A (x in [-h, 0]) with a flat top z = 0 and B
// (x in [0, h]) whose top is folded by 20 deg at x = 0: down (convex fold, z = -x tan 20) or up
// (concave, z = +x tan 20). The slave is a 1 mm cube whose lowest corner node P is swept along
// x through the fold 0.05 mm below A's plane (z = -0.05 mm); the contact stiffness is the slave
// node's stability cap for both segments (the 1 mm cube's node is far softer than the 20 mm
// segments' K A^2 / V), so the normal force is k times the gap.
// Exact gap along the sweep (signed distance to the solid, P inside):
//  * convex: the solid is the intersection of the half-spaces below A and B; P is inside until
//    B's plane passes it (x = 0.05 mm / tan 20 = 0.137 mm), then outside: the force must fall
//    continuously to zero there and stay zero (before: A's extension kept the full force until
//    x = 0.5 mm, a step of the whole force at 0.137 mm and at 0.5 mm);
//  * concave: the union; the gap is A's for x < 0 and B's for x > 0, equal at the edge up to the
//    cos 20 of the two normals (6 %) (before: A's extension held until x = 0.5 mm, then B's gap,
//    4.4 times larger: a step of 3.4 times the force).
// Asserted: between samples 2 µm apart, the force's magnitude k |g| (the spring energy 1/2 k g^2)
// changes by less than 10 % of its largest value (its direction turns by the fold angle where the
// node changes segment: inherent to node-to-segment contact, and no energy source);
// convex: no force once P is outside the solid (x > 0.15 mm), the force of A (k g) for x < 0;
// concave: B's force k g_B at x = 0.3 mm (inside A's former extension).
#include <gtest/gtest.h>

#include <cmath>

#include "fe_test_util.hpp"
#include "occusim/fe/contact.hpp"
#include "occusim/fe/solver.hpp"

using namespace occusim::fe;
using namespace occusim::fe::testing;

namespace {
constexpr double h = 0.02, s = 0.001, z_p = -5e-5;
const double tan20 = std::tan(20.0 * M_PI / 180.0);

struct Rig {
  Model m;
  int p_node = -1;  // index of the swept slave corner
  std::vector<int32_t> slave;
};

Rig make_rig(bool convex) {
  ModelBuilder b;
  const int mat = b.add_material(elastic(1e6, 0.3, 1000));
  const int master = b.add_part(part_of(mat, "master")), slave = b.add_part(part_of(mat, "slave"));
  const double zt = (convex ? -1 : 1) * h * tan20;  // B's top at x = h
  // master nodes 1..12: x in {-h, 0, h}, y in {0, h}, bottom z = -h and top
  int64_t id = 1;
  for (int top = 0; top < 2; ++top)
    for (int j = 0; j < 2; ++j)
      for (int i = 0; i < 3; ++i) b.add_node(id++, (i - 1) * h, j * h, top ? (i == 2 ? zt : 0.0) : -h);
  auto n = [](int i, int j, int top) { return int64_t(1 + i + 3 * j + 6 * top); };
  for (int i = 0; i < 2; ++i)
    b.add_hex(i + 1, master, {n(i, 0, 0), n(i + 1, 0, 0), n(i + 1, 1, 0), n(i, 1, 0), n(i, 0, 1), n(i + 1, 0, 1), n(i + 1, 1, 1), n(i, 1, 1)});
  add_block(b, slave, 1, 1, 1, s, s, s, 0.0, 1, 100, 0.0, 0.5 * h, 0.0);  // moved by the sweep
  ContactInterface ci; ci.name = "fold"; ci.parts_a = {slave}; ci.parts_b = {master}; ci.penalty_scale = 10;
  b.model().contacts.push_back(ci);
  Rig r{b.build(), -1, {}};
  // the swept corner: lowest, on the side that faces the fold's second segment (its node normal
  // must face both segments): x max for the concave fold, x min for the convex one
  for (int32_t k = 0; k < r.m.num_nodes(); ++k) {
    if (r.m.node_id[size_t(k)] <= 100) continue;
    r.slave.push_back(k);
    const double x = r.m.X[size_t(k) * 3], y = r.m.X[size_t(k) * 3 + 1], z = r.m.X[size_t(k) * 3 + 2];
    if (z == 0.0 && y == 0.5 * h && (convex ? x == 0.0 : x > 0.5 * s)) r.p_node = k;
  }
  return r;
}

// Normal force on P (z component, > 0 pushes it out) with P at (x, h/2, z_p); the slave cube
// moves rigidly with it.
struct Sample { double fz, fx; };
Sample force_at(Rig& r, State& st, double x) {
  std::vector<double> pos = r.m.X, f(pos.size(), 0.0), v(pos.size(), 0.0);
  const double dx = x - r.m.X[size_t(r.p_node) * 3], dz = z_p - r.m.X[size_t(r.p_node) * 3 + 2];
  for (int32_t k : r.slave) { pos[size_t(k) * 3] += dx; pos[size_t(k) * 3 + 2] += dz; }
  for (auto& c : st.contact) std::fill(c.track.begin(), c.track.end(), -1);
  contact_forces(r.m, pos.data(), v.data(), 1e-7, st.contact, f.data());
  return {f[size_t(r.p_node) * 3 + 2], f[size_t(r.p_node) * 3]};
}

struct Sweep { std::vector<double> x; std::vector<Sample> f; double fmax = 0, max_step = 0; };
Sweep sweep(bool convex) {
  Rig r = make_rig(convex);
  if (r.p_node < 0) {
    ADD_FAILURE() << "swept corner node not found";
    return {};
  }
  Solver solver(r.m, 1);
  State st = solver.initial_state();
  Sweep sw;
  for (double x = -1e-3; x <= 1e-3 + 1e-12; x += 2e-6) {
    sw.x.push_back(x);
    sw.f.push_back(force_at(r, st, x));
    sw.fmax = std::max(sw.fmax, std::hypot(sw.f.back().fz, sw.f.back().fx));
  }
  for (size_t i = 1; i < sw.f.size(); ++i)
    sw.max_step = std::max(sw.max_step, std::fabs(std::hypot(sw.f[i].fz, sw.f[i].fx) - std::hypot(sw.f[i - 1].fz, sw.f[i - 1].fx)));
  EXPECT_GT(sw.fmax, 0.0);
  EXPECT_LT(sw.max_step, 0.1 * sw.fmax) << "force discontinuous at the " << (convex ? "convex" : "concave") << " fold";
  ::testing::Test::RecordProperty("max_step_over_fmax", std::to_string(sw.max_step / sw.fmax));
  return sw;
}
}  // namespace

TEST(ContactEdges, ConvexFoldForceFallsToZeroWhereTheNodeLeavesTheSolid) {
  const Sweep sw = sweep(true);
  ASSERT_GT(sw.fmax, 0.0);
  const double f_a = sw.f.front().fz;  // x = -1 mm: on A, gap -0.05 mm
  EXPECT_GT(f_a, 0.0);
  EXPECT_NEAR(std::fabs(sw.f.front().fx), 0.0, 1e-9 * f_a);
  for (size_t i = 0; i < sw.x.size(); ++i) {
    if (sw.x[i] < -0.01e-3) {  // B's gap is the shallower one from x = -0.0088 mm
      EXPECT_NEAR(sw.f[i].fz, f_a, 1e-9 * f_a) << "x = " << sw.x[i];  // A's spring, k g
    }
    if (sw.x[i] > 0.15e-3) {
      EXPECT_EQ(std::hypot(sw.f[i].fz, sw.f[i].fx), 0.0) << "outside the solid, x = " << sw.x[i];
    }
  }
}

TEST(ContactEdges, ConcaveFoldHandsTheNodeOverWithoutAGapJump) {
  const Sweep sw = sweep(false);
  ASSERT_GT(sw.fmax, 0.0);
  const double f_a = sw.f.front().fz, k = f_a / -z_p;  // on A: f = -k g
  // x = 0.3 mm, inside A's former extension: B's gap, (z_p - x tan 20) cos 20, along B's normal
  size_t i = 0;
  while (sw.x[i] < 0.3e-3 - 1e-9) ++i;
  const double c = std::cos(20.0 * M_PI / 180.0), g_b = (z_p - sw.x[i] * tan20) * c;
  EXPECT_NEAR(std::hypot(sw.f[i].fz, sw.f[i].fx), -k * g_b, 1e-6 * k * -g_b);
  EXPECT_NEAR(sw.f[i].fx / sw.f[i].fz, -tan20, 1e-6);
}
