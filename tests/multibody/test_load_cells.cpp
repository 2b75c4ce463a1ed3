// Femur mid-shaft and upper / lower tibia load cells (outputs.hpp, cut_section_load): the force and
// moment through a cut equal the analytic statics of the part distal to the cut, (1) for a welded
// standing occupant under gravity, from the URDF alone; (2) for a welded seated leg under a 10 g
// uniform pulse field (frames rotated, load not along the axis). Tolerance 1e-6 N / 1e-6 N m
// (round-off of the Simbody reactions).
#include "mb_test_util.hpp"
#include "occusim/multibody/outputs.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

using namespace occusim::multibody;

namespace {
using SimTK::Vec3;
Vec3 v(const Vec3d& a) { return Vec3(a[0], a[1], a[2]); }

struct Lump {
  double m;
  Vec3 r_W;
};
// Mass of the segment part distal to the cut at fraction f (the documented linear density that
// reproduces the segment's CoM), and that part's CoM in the segment frame.
Lump distal_part(const UrdfLink& L, const Vec3& D_B, double f) {
  const Vec3 com = v(L.com_L_m);
  const double c = std::clamp(SimTK::dot(com, D_B) / D_B.normSqr(), 1.0 / 3, 2.0 / 3);
  const double a = 4 - 6 * c, b = 12 * (c - 0.5);
  const double mu = a * (1 - f) + b * (1 - f * f) / 2;
  const double sP = (a * (1 - f * f) / 2 + b * (1 - f * f * f) / 3) / mu;
  return {mu * L.mass_kg, sP * D_B + (com - SimTK::dot(com, D_B) / D_B.normSqr() * D_B)};
}

OccupantSpec welded_spec() {
  OccupantSpec spec;
  spec.urdf_path = mbtest::am50_urdf();
  spec.limits_path = mbtest::am50_limits();
  spec.root = OccupantSpec::Root::welded;
  spec.locked_prefixes = {""};  // every joint welded: a static structure
  return spec;
}

// Expected load on the distal part through the cut (in W): F = -sum m g, M_C = -sum (r - C) x m g.
void expect_statics(const SectionLoad& L, const std::vector<Lump>& parts, const Vec3& C, const Vec3& g_eff,
                    const SimTK::Rotation& R_WB, const char* what) {
  Vec3 F(0), M(0);
  for (const Lump& p : parts) {
    F -= p.m * g_eff;
    M -= SimTK::cross(p.r_W - C, p.m * g_eff);
  }
  const Vec3 F_B = ~R_WB * F, M_B = ~R_WB * M;
  std::printf("%-14s F = (%9.3f %9.3f %9.3f) N (expected %9.3f %9.3f %9.3f), M = (%7.3f %7.3f %7.3f) N m (expected %7.3f %7.3f %7.3f), tension %.3f N\n",
              what, L.force_N[0], L.force_N[1], L.force_N[2], F_B[0], F_B[1], F_B[2], L.moment_Nm[0], L.moment_Nm[1],
              L.moment_Nm[2], M_B[0], M_B[1], M_B[2], L.axial_tension_N);
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(L.force_N[k], F_B[k], 1e-6) << what << " F" << k;
    EXPECT_NEAR(L.moment_Nm[k], M_B[k], 1e-6) << what << " M" << k;
  }
}
}  // namespace

TEST(LoadCells, StandingUnderGravityEqualsTheWeightBelowTheCut) {
  OccupantModel model(welded_spec());
  const SimTK::State s = model.initial_state();
  model.system().realize(s, SimTK::Stage::Acceleration);
  const Channels c = compute_channels(model, s);
  const UrdfModel& u = model.urdf();
  auto link = [&](const char* n) -> const UrdfLink& { return u.links[static_cast<std::size_t>(u.link_index(n))]; };
  auto joint = [&](const char* n) { return v(u.joints[static_cast<std::size_t>(u.joint_index(n))].xyz_P_m); };
  // Zero angles: every frame parallel to W; positions from the URDF offsets.
  const Vec3 hip = joint("hip_l_flexion");
  const Vec3 Dk = joint("knee_l_flexion"), Da = joint("ankle_l_dorsiflexion");
  const Vec3 knee = hip + Dk, ankle = knee + Da;
  const Vec3 g(0, 0, -9.80665);
  // Zero angles: the segment frames are W's (checked), so the expected loads need no rotation.
  // (Every segment is folded into Ground here: its pose is segment_pose_W, not a body's.)
  const SimTK::Rotation R_thigh = model.segment_pose_W(s, model.segment_index("thigh_l")).R();
  const SimTK::Rotation R_shank = model.segment_pose_W(s, model.segment_index("shank_l")).R();
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      ASSERT_NEAR(R_thigh[i][j], i == j ? 1.0 : 0.0, 1e-12);
      ASSERT_NEAR(R_shank[i][j], i == j ? 1.0 : 0.0, 1e-12);
    }
  const Lump shank{link("shank_l").mass_kg, knee + v(link("shank_l").com_L_m)};
  const Lump foot{link("foot_l").mass_kg, ankle + v(link("foot_l").com_L_m)};

  Lump t = distal_part(link("thigh_l"), Dk, kFemurCellFraction);
  t.r_W += hip;
  expect_statics(c.femur_mid_l, {t, shank, foot}, hip + kFemurCellFraction * Dk, g, R_thigh, "femur mid");
  for (double f : {kTibiaUpperCellFraction, kTibiaLowerCellFraction}) {
    Lump p = distal_part(link("shank_l"), Da, f);
    p.r_W += knee;
    expect_statics(f == kTibiaUpperCellFraction ? c.tibia_upper_l : c.tibia_lower_l, {p, foot}, knee + f * Da, g,
                   R_shank, f == kTibiaUpperCellFraction ? "tibia upper" : "tibia lower");
  }
  // Tension = the weight below the cut; the cell carries less than the joint above it.
  EXPECT_NEAR(c.femur_mid_l.axial_tension_N, (t.m + shank.m + foot.m) * 9.80665, 1e-6);
  EXPECT_GT(c.femur_mid_l.axial_tension_N, c.tibia_upper_l.axial_tension_N);
  EXPECT_GT(c.tibia_upper_l.axial_tension_N, c.tibia_lower_l.axial_tension_N);
  EXPECT_LT(c.femur_mid_l.axial_tension_N, c.femur_l.axial_tension_N);
  EXPECT_GT(c.femur_mid_l.axial_tension_N, c.tibia_l.axial_tension_N);
  EXPECT_NEAR(c.femur_mid_r.axial_tension_N, c.femur_mid_l.axial_tension_N, 1e-9);  // symmetric
}

TEST(LoadCells, SeatedLegUnderAPulseFieldEqualsTheAnalyticStatics) {
  OccupantSpec spec = welded_spec();
  spec.gravity_W_mps2 = {0, 0, 0};
  spec.locked_angles_rad = {{"hip_r_flexion", 70 * M_PI / 180}, {"knee_r_flexion", 60 * M_PI / 180},
                            {"ankle_r_dorsiflexion", -30 * M_PI / 180}, {"hip_r_adduction", 10 * M_PI / 180}};
  spec.pulse = VehiclePulse({0, 1}, {-98.0665, -98.0665}, {1, 0, 0});  // 10 g deceleration: g_eff = +98 m/s^2 x
  OccupantModel model(spec);
  const SimTK::State s = model.initial_state();
  model.system().realize(s, SimTK::Stage::Acceleration);
  const Channels c = compute_channels(model, s);
  const UrdfModel& u = model.urdf();
  auto link = [&](const char* n) -> const UrdfLink& { return u.links[static_cast<std::size_t>(u.link_index(n))]; };
  auto X = [&](const char* n) {
    return model.segment_pose_W(s, model.segment_index(n));
  };
  const Vec3 Dk = v(u.joints[static_cast<std::size_t>(u.joint_index("knee_r_flexion"))].xyz_P_m);
  const Vec3 Da = v(u.joints[static_cast<std::size_t>(u.joint_index("ankle_r_dorsiflexion"))].xyz_P_m);
  const Vec3 g_eff(98.0665, 0, 0);
  const Lump shank{link("shank_r").mass_kg, X("shank_r") * v(link("shank_r").com_L_m)};
  const Lump foot{link("foot_r").mass_kg, X("foot_r") * v(link("foot_r").com_L_m)};
  Lump t = distal_part(link("thigh_r"), Dk, kFemurCellFraction);
  t.r_W = X("thigh_r") * t.r_W;
  expect_statics(c.femur_mid_r, {t, shank, foot}, X("thigh_r") * (kFemurCellFraction * Dk), g_eff, X("thigh_r").R(),
                 "femur mid");
  Lump p = distal_part(link("shank_r"), Da, kTibiaLowerCellFraction);
  p.r_W = X("shank_r") * p.r_W;
  expect_statics(c.tibia_lower_r, {p, foot}, X("shank_r") * (kTibiaLowerCellFraction * Da), g_eff, X("shank_r").R(),
                 "tibia lower");
  // The rotated frames matter: the load is not along the femur axis.
  EXPECT_GT(std::abs(c.femur_mid_r.force_N[0]), 50.0);
}

// The static structure folded into Ground (the default: no Simbody body at all) and built of Weld
// bodies give the same section loads (the folded segments' loads are their static balance).
TEST(LoadCells, FoldedAndWeldBodiesGiveTheSameLoads) {
  OccupantSpec spec = welded_spec();
  spec.locked_angles_rad = {{"hip_r_flexion", 70 * M_PI / 180}, {"knee_r_flexion", 60 * M_PI / 180},
                            {"ankle_r_dorsiflexion", -30 * M_PI / 180}, {"hip_r_adduction", 10 * M_PI / 180}};
  spec.pulse = VehiclePulse({0, 1}, {-98.0665, -98.0665}, {1, 0, 0});
  OccupantModel folded(spec);
  spec.fold_ground_welds = false;
  OccupantModel welds(spec);
  EXPECT_EQ(folded.matter().getNumBodies(), 1);
  EXPECT_EQ(welds.matter().getNumBodies(), 1 + static_cast<int>(welds.segments().size()));
  const Channels a = compute_channels(folded, folded.initial_state());
  const Channels b = compute_channels(welds, welds.initial_state());
  const SectionLoad* la[] = {&a.upper_neck, &a.lower_neck, &a.femur_l, &a.femur_r, &a.tibia_l, &a.tibia_r,
                             &a.femur_mid_l, &a.femur_mid_r, &a.tibia_upper_l, &a.tibia_upper_r, &a.tibia_lower_l, &a.tibia_lower_r};
  const SectionLoad* lb[] = {&b.upper_neck, &b.lower_neck, &b.femur_l, &b.femur_r, &b.tibia_l, &b.tibia_r,
                             &b.femur_mid_l, &b.femur_mid_r, &b.tibia_upper_l, &b.tibia_upper_r, &b.tibia_lower_l, &b.tibia_lower_r};
  for (int i = 0; i < 12; ++i)
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(la[i]->force_N[k], lb[i]->force_N[k], 1e-9) << i;
      EXPECT_NEAR(la[i]->moment_Nm[k], lb[i]->moment_Nm[k], 1e-9) << i;
    }
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(a.head_a_H_mps2[k], b.head_a_H_mps2[k], 1e-9);
  const SimTK::Vec3 ca = folded.com_W_m(folded.initial_state()), cb = welds.com_W_m(welds.initial_state());
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(ca[k], cb[k], 1e-12);
  EXPECT_NEAR(folded.mechanical_energy_J(folded.initial_state()), welds.mechanical_energy_J(welds.initial_state()), 1e-9);
}
