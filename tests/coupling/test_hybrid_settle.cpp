// Gravity settling of the hybrid AM50 occupant (20 mm FE torso + URDF limbs and head) into a rigid
// seat, before any pulse (coupling::HybridOccupant::settle, docs/coupling.md "Seated settling").
// Model: one interior list (multibody::InteriorPart, W = T) gives both contact models: the FE
// torso's outer surface nodes against fixed analytic boxes (penalty, Coulomb friction), the limbs'
// capsules against the same boxes (Hunt-Crossley, stick-slip). Seat: a stepped rigid bench (the
// torso's flat base lies 35 mm above the thighs' underside in the hybrid, so the pan under the
// buttocks touches only the torso, the thigh support only the thighs), an upright back (every
// body), a floor for the feet. Posture: hips and knees flexed 90 deg, arms hanging at the sides
// (elbows 0.1 rad), the passive joint springs' neutral at the posture (muscle tone). Start: every
// contact 2 mm open (torso base 2 mm above the pan: its three lowest, smoothed, nodes 1 mm).
// Settling aid (HybridOccupant::settle): mass-proportional damping c = 30 1/s on every FE node and
// every Simbody speed (v <- exp(-c dt) v after each step) and kinetic damping (every velocity zeroed
// when the kinetic energy falls below 0.9 x its peak since the last reset), off once at rest.
// Checks:
//  - at rest before 150 ms: total kinetic energy (FE + limbs) <= 0.1 x its settling peak and every
//    Simbody body's centre-of-mass speed (limbs, head, the torso's interface patches at the hips,
//    shoulders and T1) < 10 mm/s, at 3 checks 2 ms apart with no kinetic reset among them;
//  - then 5 ms without damping: those speeds stay < 20 mm/s and the kinetic energy < 15 % of the
//    peak (an equilibrium of the skeleton on the seat, not a state held by the damping);
//  - seat reaction = weight: the vertical component of the interior's total force on the occupant
//    (FE analytic bodies + multibody contact records), mean over the undamped 5 ms, within 5 % of
//    M g (M = torso + limbs + head); the FE seat (> 20 % of M g) and the multibody contacts (> 5 %)
//    each carry a share;
//  - penetration: deepest FE surface node and deepest multibody contact < 10 mm (every 5 ms of the
//    settling, every 20 steps of the hold).
// Limits: one seat geometry, 20 mm only; the organs have not settled inside the torso by then: they
// keep creeping and sloshing in their sliding contacts (FE kinetic energy up to ~0.1 J, torso
// centre of mass ~3 cm/s), which the kinetic-energy bound allows.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>

#include "occusim/coupling/hybrid_occupant.hpp"

using namespace occusim;
using coupling::HybridOccupant;
using coupling::HybridOccupantSpec;

namespace {

multibody::InteriorPart box(const std::string& name, multibody::Vec3d size, multibody::Vec3d centre,
                            std::vector<std::string> bodies) {
  multibody::InteriorPart p;
  p.shape = multibody::InteriorPart::Shape::box;
  p.name = name;
  p.size_m = size;
  p.p_W_m = centre;
  p.bodies = std::move(bodies);
  p.law.stiffness = 1.5e6;
  p.law.exponent = 1.5;
  p.law.damping_s_per_m = 2.0;
  p.law.friction = 0.5;
  return p;
}

}  // namespace

TEST(HybridSettle, ComesToRestOnTheSeatCarryingItsWeight) {
  const auto t0 = std::chrono::steady_clock::now();
  HybridOccupantSpec spec;
  spec.element_size_m = 0.02;
  // The torso's base is the plane z = -0.040 (T = W), its back x = -0.100 (buttocks, z 0..0.14);
  // thighs horizontal: underside z = -0.075; feet (ankle 0.441 below the knee): sole z = -0.506.
  spec.occupant.interior = {
      box("seat_pan", {0.40, 0.30, 0.10}, {-0.05, 0, -0.042 - 0.05}, {"pelvis"}),
      box("thigh_support", {0.40, 0.32, 0.10}, {0.25, 0, -0.077 - 0.05}, {"thigh_l", "thigh_r"}),
      box("seat_back", {0.10, 0.50, 0.60}, {-0.102 - 0.05, 0, 0.30}, {}),
      box("floor", {0.80, 0.60, 0.05}, {0.45, 0, -0.508 - 0.025}, {"foot_l", "foot_r", "shank_l", "shank_r"})};
  const std::map<std::string, double> posture = {
      {"hip_l_flexion", M_PI / 2}, {"hip_r_flexion", M_PI / 2}, {"knee_l_flexion", M_PI / 2},
      {"knee_r_flexion", M_PI / 2}, {"elbow_l_flexion", 0.1}, {"elbow_r_flexion", 0.1}};
  spec.occupant.neutral_rad = posture;
  spec.end_time_s = 1.0;
  HybridOccupant h(spec);
  ASSERT_EQ(h.fe().analytic_bodies.size(), 2u);  // seat_pan and seat_back touch the torso
  coupling::HybridSolver solver(h.hybrid(), 1);
  coupling::HybridState s = solver.initial_state(h.initial_mb_state(posture));
  const double weight = h.total_mass_kg() * 9.80665;
  std::printf("assembly %.1f s; mass %.3f kg, weight %.1f N; FE dt %.3g us; %zu torso surface nodes\n",
              std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), h.total_mass_kg(), weight,
              1e6 * s.fe.dt, h.fe().analytic_bodies[0].slaves.size());
  {  // every contact open at t = 0
    const coupling::SeatReaction r0 = h.seat_reaction(s);
    EXPECT_EQ(r0.fe_active, 0);
    EXPECT_EQ(r0.mb_pairs, 0);
  }

  coupling::SettleOptions opt;
  opt.damping_per_s = 30;
  opt.max_time_s = 0.15;  // measured 2026-12-18: 120-130 ms (docs/coupling.md)
  opt.rest_ke_fraction = 0.1;
  opt.rest_speed_mps = 0.01;
  opt.rest_check_s = 2e-3;
  opt.rest_checks = 3;
  opt.kinetic_reset_fraction = 0.9;
  double max_pen_fe = 0, max_pen_mb = 0;
  double next = 0;
  const auto t1 = std::chrono::steady_clock::now();
  const coupling::SettleResult res = h.settle(solver, s, opt, [&](const coupling::HybridState& st, bool damping) {
    if (st.fe.t < next) return;
    next += 5e-3;
    const coupling::SeatReaction r = h.seat_reaction(st);
    max_pen_fe = std::max(max_pen_fe, r.fe_penetration_m);
    max_pen_mb = std::max(max_pen_mb, r.mb_penetration_m);
    std::printf("  t %5.1f ms  KE %.3e J  vrest %.4f vmax %.4f m/s  seat Fz: FE %7.1f N (%d nodes) + MB %7.1f N (%d pairs) = %.3f W;"
                " pen FE %.2f MB %.2f mm%s\n",
                1e3 * st.fe.t, h.kinetic_J(st), h.rest_speed_mps(st), h.max_speed_mps(st), r.fe_force_N[2], r.fe_active, r.mb_force_N[2],
                r.mb_pairs, (r.fe_force_N[2] + r.mb_force_N[2]) / weight, 1e3 * r.fe_penetration_m,
                1e3 * r.mb_penetration_m, damping ? "" : "  (damping off)");
  });
  const double wall_settle = std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count();
  std::printf("settle: at rest %d at t = %.1f ms after %ld steps (%.2f s wall, %.2f ms per step); KE %.3e J (peak %.3e J), "
              "vrest %.4f vmax %.4f m/s, damping removed %.3f J, %d kinetic resets\n",
              int(res.at_rest), 1e3 * res.t_rest_s, res.steps, wall_settle, 1e3 * wall_settle / double(res.steps),
              res.kinetic_J, res.peak_kinetic_J, res.rest_speed_mps, res.max_speed_mps, res.damping_work_J, res.kinetic_resets);
  ASSERT_TRUE(res.at_rest);
  EXPECT_LT(res.t_rest_s, opt.max_time_s);

  // 5 ms without damping: the settled state is an equilibrium.
  const double t_hold = s.fe.t + 5e-3;
  double fz_sum = 0, fe_sum = 0, mb_sum = 0, vmax = 0, kemax = 0;
  int n = 0;
  long cyc = 0;
  while (s.fe.t < t_hold) {
    solver.step(s);
    if (++cyc % 20 != 0) continue;
    const coupling::SeatReaction r = h.seat_reaction(s);
    fz_sum += r.fe_force_N[2] + r.mb_force_N[2];
    fe_sum += r.fe_force_N[2];
    mb_sum += r.mb_force_N[2];
    ++n;
    max_pen_fe = std::max(max_pen_fe, r.fe_penetration_m);
    max_pen_mb = std::max(max_pen_mb, r.mb_penetration_m);
    vmax = std::max(vmax, h.rest_speed_mps(s));
    kemax = std::max(kemax, h.kinetic_J(s));
  }
  const double fz = fz_sum / n;
  std::printf("undamped hold 5 ms: seat reaction Fz %.1f N = %.4f x weight (FE seat %.1f N, multibody %.1f N); vmax %.4f m/s, "
              "KE max %.3e J; max penetration FE %.2f mm, MB %.2f mm; balance error %.2e; test wall %.1f s\n",
              fz, fz / weight, fe_sum / n, mb_sum / n, vmax, kemax, 1e3 * max_pen_fe, 1e3 * max_pen_mb,
              s.energy.balance_error, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  EXPECT_NEAR(fz / weight, 1.0, 0.05);
  EXPECT_GT(fe_sum / n, 0.2 * weight);  // the torso sits on the pan
  EXPECT_GT(mb_sum / n, 0.05 * weight); // thighs and feet carry the legs
  EXPECT_LT(vmax, 0.02);
  EXPECT_LT(kemax, 0.15 * res.peak_kinetic_J);
  EXPECT_LT(max_pen_fe, 0.010);
  EXPECT_LT(max_pen_mb, 0.010);
}

TEST(HybridSettle, PulseAfterSettlingMustStartFromZero) {
  HybridOccupantSpec spec;
  spec.pulse_t_s = {0, 0.01};
  spec.pulse_a_mps2 = {-50, -100};
  spec.pulse_start_s = 0.05;
  try {
    HybridOccupant h(spec);
    FAIL() << "no error";
  } catch (const coupling::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("must begin at a = 0"), std::string::npos) << e.what();
  }
}
