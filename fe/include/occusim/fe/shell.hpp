// Belytschko-Tsay 4-node shell (Belytschko, Lin & Tsay 1984; Hallquist, LS-DYNA Theory Manual,
// "Belytschko-Tsay shell") and its membrane-only variant.
//
// Kinematics. Co-rotational frame per element, rebuilt every cycle from the current nodes:
//   e3 = (x3 - x1) x (x4 - x2) / |.|,  e1 = (x2 - x1) projected on the plane, normalised,
//   e2 = e3 x e1.
// Mindlin plate in that frame, fibre along e3: v(z) = v_mid + omega x (z e3), so with the local
// nodal velocities v^_I and angular velocities theta^_I (one in-plane point, the centroid,
// shape-function gradients B1_I = dN_I/dx^, B2_I = dN_I/dy^ of the current projected quad):
//   d_xx(z)  = B1 v^x + z B1 theta^y,       d_yy(z) = B2 v^y - z B2 theta^x,
//   2d_xy(z) = B2 v^x + B1 v^y + z (B2 theta^y - B1 theta^x),
//   2d_zx    = B1 v^z + theta^y/4 (sum),    2d_yz  = B2 v^z - theta^x/4 (sum)   (constant in z).
// Stress (local frame, so rigid rotations leave it unchanged): plane stress (sigma_zz = 0),
// at N through-thickness points z = zeta t/2 (Gauss or Lobatto, 1..10, default 5), updated
// incrementally: sigma_xx += E/(1-nu^2)(de_xx + nu de_yy), sigma_xy += G dgamma_xy, transverse
// shear sigma_zx += k G dgamma_zx with the shear factor k = 5/6. Materials: LinearElastic, and
// ElasticPlastic with J2 plasticity in plane stress (closed-form-diagonal return of Simo &
// Taylor 1986 with the tabulated hardening sigma_y(eps_p), transverse shears in the yield
// function; effective plastic strain per point in State::shell_eps_p; no erosion on shells).
// Resultants N = int sigma dz, M = int z sigma dz, Q = int sigma_zx dz give the nodal forces
// and moments by virtual power: f^_xI = A (B1 N_xx + B2 N_xy), f^_zI = A (B1 Q_x + B2 Q_y),
// m^_xI = -A (B2 M_yy + B1 M_xy + Q_y / 4), m^_yI = A (B1 M_xx + B2 M_xy + Q_x / 4)
// (resisting; the force on the node is minus these, rotated back to the world frame).
// Hourglass (Belytschko-Tsay): gamma_I = h_I - (h.x^) B1_I - (h.y^) B2_I, h = (1,-1,1,-1);
// rates q_M = gamma.v^x, gamma.v^y, q_w = gamma.v^z, q_B = gamma.theta^x, gamma.theta^y;
// stiffness form in the local frame: dQ = r q dt with r_M = c E t A B.B / 8,
// r_w = c k G t^3 B.B / 12, r_B = c E t^3 A B.B / 192, c = Part::hourglass_coef.
// Membrane-only parts (Part::shell_membrane): one point at z = 0, membrane terms and membrane
// hourglass only; their nodes carry no rotational dofs.
//
// Mass: rho t A0 / 4 per node. Rotational inertia per node, scaled (as LS-DYNA does) so that the
// rotational dofs never control the time step: sum over its shells of (rho t A0 / 4)(A0 + t^2/4).
// Why: the transverse-shear coupling of v_z and theta has the eigenvalue
// k G t A (sum B1^2 / m + sum (1/4)^2 / I); with I = m (A + t^2/4) the rotational part is at most
// 1/4 of the translational one, so omega^2 <= 5 k G / (rho h^2) < (2 c / h)^2 for any nu, and the
// bending part stays below it for any t / h. The price: rotary inertia ~ 12 A / t^2 times the
// physical rho t^3 / 12, which shifts bending frequencies by O(A / L^2) (static results unaffected).
// Stable time step: dt = L / c, L = A / (longest side), c = sqrt(E / (rho (1 - nu^2))).
// Mass scaling (Controls::mass_scaling_dt_s > 0), the hexahedra's rule: a shell whose dt is below
// the target dt_t (before the safety factor) gets the mass that lifts its dt to dt_t (dt ~
// sqrt(mass)): m_add += m_e ((dt_t / dt_e)^2 - 1) with m_e = rho t A0 + m_add so far (one step from
// rest: m_add = rho t A0 ((dt_t / dt_e)^2 - 1)); 1/4 of it per node, and the node's rotational
// inertia grows by (m_add / 4)(A0 + t^2/4), the same ratio as the mass, so the rotations still
// never control the step.
// Sign conventions: tension positive; the normal e3 follows the node order (counter-clockwise
// seen from +e3). Limits: constant thickness (no thickness update), flat one-point element
// (warping ignored beyond the projection), no drilling stiffness (m_z = 0), no erosion.
#pragma once
#include <cstdint>
#include <limits>
#include <vector>

#include "occusim/fe/model.hpp"

namespace occusim::fe {

// Reference mid-surface area of a 4-node shell at nodes X (m), 1/2 |(x3 - x1) x (x4 - x2)| (m^2):
// the area Model::shell_area0 holds and the shell's mass rho t A uses. n (if given) receives
// (x3 - x1) x (x4 - x2), the diagonals' normal times twice the area.
double shell_quad_area_m2(const double X[4][3], double* n = nullptr);

// Through-thickness rule on [-1, 1]: nip points and weights (summing to 2). Gauss-Legendre for
// nip = 1..10, Gauss-Lobatto (end points included) for nip = 2..10. Throws InputError otherwise.
void shell_thickness_rule(int nip, bool lobatto, double* zeta, double* weight);

namespace shell {

// Per-thread sums of a shell pass.
struct Acc {
  double e_int = 0;   // internal energy increment, J
  double e_hg = 0;    // hourglass energy increment, J
  double dt_min = std::numeric_limits<double>::infinity();
  int32_t dt_shell = -1;
  int32_t fail_shell = -1;  // lowest failing shell index (NaN stress or inverted/degenerate)
  int fail_kind = 0;        // 1: non-positive area, 2: NaN
  bool mass_changed = false;  // mass scaling added mass to some shell this pass
  char pad[40];             // keep threads' accumulators on separate cache lines
};

struct PassInput {
  const double* x;        // 3N positions at t^{n+1}
  const double* v;        // 3N velocities at t^{n+1/2}
  const double* w;        // 3R angular velocities at t^{n+1/2}
  double dt;              // s
  const double* stress;   // State::shell_stress at t^n
  double* stress_next;    // ... at t^{n+1}
  const double* hg;       // State::shell_hg at t^n
  double* hg_next;
  double* f;              // 3N: forces are added
  double* moment;         // 3R: overwritten with the internal moments
  const double* eps_p;    // State::shell_eps_p at t^n (elastic-plastic parts; may be null otherwise)
  double* eps_p_next;
  // Mass scaling (null / 0 when off): added mass per shell, kg (in/out; the shells' entries of
  // State::added_mass_element), and the target element dt before the safety factor, s.
  double* added_mass = nullptr;
  double ms_target_dt = 0;
  // Per part (threads x 2 * parts, may be null): [2p] stress-work and [2p + 1] hourglass energy
  // increments of this pass, J; zeroed by pass(), each thread fills its own row.
  double* part_acc = nullptr;
};

// Runs all shell parts (colour by colour, OpenMP, deterministic order); acc has one entry per
// thread. Returns the totals. Does not throw.
Acc pass(const Model& m, int threads, const PassInput& in, std::vector<Acc>& acc);

// Mass scaling: adds each shell's added mass (added_mass[s], kg), 1/4 per node, to node_mass (N),
// and its rotational inertia (added_mass[s] / 4)(A0 + t^2/4) to rot_inertia (R); either may be null.
void add_scaled_mass(const Model& m, const double* added_mass, double* node_mass, double* rot_inertia);

// Follower pressure loads at time t on positions x: forces added to f (3N).
void pressure_forces(const Model& m, const double* x, double t, double* f);

// Von Mises stress (plane stress with transverse shear) at a point's 5 local components.
double von_mises(const double* s5);

// Output measures of shell s in state st (ParaView, histories): the stress of its through-
// thickness point with the largest von Mises stress, rotated to the world frame (6 components
// xx, yy, zz, xy, yz, zx, Pa), and the maximum principal nominal strain of the mid-surface
// (in-plane stretch of the current quad against the reference one; bending strains excluded).
void output_measures(const Model& m, const std::vector<double>& x, const std::vector<double>& shell_stress, int32_t s,
                     double* stress6_W, double* max_principal_strain);

}  // namespace shell
}  // namespace occusim::fe
