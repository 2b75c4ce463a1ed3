// The limbs-and-head chain (torso welded to the vehicle, spine locked) with its Ground-welded torso
// folded into Ground (OccupantSpec::fold_ground_welds, the default) moves as the same chain built
// of Weld bodies: joint angles, contacts and output channels agree to round-off after 0.2 s of the
// seated scenario (semi-explicit Euler, 20 000 steps, into steady interior contact).
#include "mb_test_util.hpp"
#include "occusim/multibody/outputs.hpp"
#include "occusim/multibody/scenario.hpp"

#include <gtest/gtest.h>

using namespace occusim::multibody;

TEST(Fold, ChainFoldedIntoGroundMovesAsTheChainOfWeldBodies) {
  Scenario sc = read_scenario(mbtest::src("scenarios/multibody/seated_interior.yaml"));
  sc.spec.root = OccupantSpec::Root::welded;
  sc.spec.locked_prefixes = {"lumbar_", "thoracic_"};
  OccupantModel folded(sc.spec);
  sc.spec.fold_ground_welds = false;
  OccupantModel welds(sc.spec);
  ASSERT_EQ(folded.segments().size(), welds.segments().size());
  EXPECT_EQ(folded.matter().getNumBodies() + 3, welds.matter().getNumBodies());  // pelvis, abdomen, thorax
  EXPECT_TRUE(folded.segments()[0].folded);
  EXPECT_FALSE(welds.segments()[0].folded);
  const IntegratorSettings integ{IntegratorSettings::Method::semi_explicit_euler, 1e-5, 0};
  Simulation a(folded, folded.initial_state(sc.joint_angles_rad), integ);
  Simulation b(welds, welds.initial_state(sc.joint_angles_rad), integ);
  a.advance_to(0.2);
  b.advance_to(0.2);
  double dq = 0;
  for (std::size_t j = 0; j < folded.joints().size(); ++j)
    dq = std::max(dq, std::abs(folded.joint_angle_rad(a.state(), int(j)) - welds.joint_angle_rad(b.state(), int(j))));
  std::printf("max |joint angle difference| after 0.2 s: %.3g rad\n", dq);
  EXPECT_LT(dq, 1e-9);
  for (std::size_t i = 0; i < folded.segments().size(); ++i) {
    const SimTK::Transform Xa = folded.segment_pose_W(a.state(), int(i)), Xb = welds.segment_pose_W(b.state(), int(i));
    EXPECT_LT((Xa.p() - Xb.p()).norm(), 1e-9) << folded.segments()[i].name;
  }
  const auto ca = folded.contacts(a.state()), cb = welds.contacts(b.state());
  ASSERT_EQ(ca.size(), cb.size());
  ASSERT_GE(ca.size(), 2u);  // at least the fixed pelvis and thorax ones
  for (std::size_t i = 0; i < ca.size(); ++i) {
    EXPECT_EQ(ca[i].part, cb[i].part);
    EXPECT_EQ(ca[i].segment, cb[i].segment);
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(ca[i].force_W_N[k], cb[i].force_W_N[k], 1e-5);
  }
  const Channels xa = compute_channels(folded, a.state()), xb = compute_channels(welds, b.state());
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(xa.head_a_H_mps2[k], xb.head_a_H_mps2[k], 1e-5);
    EXPECT_NEAR(xa.lower_neck.force_N[k], xb.lower_neck.force_N[k], 1e-5);
    EXPECT_NEAR(xa.femur_l.force_N[k], xb.femur_l.force_N[k], 1e-5);
    EXPECT_NEAR(xa.femur_mid_r.moment_Nm[k], xb.femur_mid_r.moment_Nm[k], 1e-5);
  }
  EXPECT_NEAR(folded.mechanical_energy_J(a.state()), welds.mechanical_energy_J(b.state()), 1e-6);
  const SimTK::Vec3 ma = folded.com_W_m(a.state()), mb = welds.com_W_m(b.state());
  EXPECT_LT((ma - mb).norm(), 1e-9);
}
