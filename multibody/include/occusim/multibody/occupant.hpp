// occusim::multibody — the occupant model: an immutable Simbody system built from the URDF.
// Models: the rigid-body occupant in the vehicle frame W (x forward, y left, z up; W translates with
// the vehicle, see pulse.hpp). Each URDF link is a Simbody body (mass, CoM, inertia from the URDF);
// each revolute joint is a MobilizedBody::Pin about the URDF axis (q = angle, dq/dt = u), locked
// joints are Welds at a given angle, the root link is Free (all-multibody occupant) or welded to W.
// Welded to W (limbs-and-head chain): the root and every link welded to it through locked joints
// are folded into Ground (OccupantSpec::fold_ground_welds): no Simbody body, Segment::folded, the
// segment pose a constant (segment_pose_W), its joint load its static balance (segment_reaction_W);
// every other body moves exactly as on Weld bodies (tests/multibody/test_fold.cpp).
// A chain of 2 or 3 revolutes with orthogonal axes through one point, joined by light
// intermediate links (mass < 10 g, CoM at the joint centre, isotropic inertia, no collision), is
// built as one MobilizedBody::Universal / Gimbal with the same body-fixed angle sequence, q = u =
// the URDF angles (times a sign, JointInfo::sign): Simbody documents these as exactly the
// pins-with-massless-intermediate-bodies system; the intermediate links' mass is lumped into the
// child at the joint centre (same total mass and CoM). Gimbals are used only where the middle
// angle's range stays within +-80 deg (no gimbal lock); a Universal has no singularity, so the
// shoulders are a Pin (flexion) and a Universal (abduction, rotation).
// (limbs-and-head chain on a fixed torso). Forces, all in one force subsystem of the model's own
// (body transforms fetched once per evaluation, no allocation): gravity and the vehicle pulse as one uniform field
// f = m (g - a_base) at each body's CoM, the joint resistance of joint_resistance.hpp (mobility
// forces at precomputed q / u indices), the interior contact of contact.hpp.
// Equation: Simbody's M(q) du/dt + C(q,u) = tau_joint + J^T (F_gravity + F_pulse + F_contact).
// Units SI; angles rad. Model vs state: an OccupantModel never changes after construction and can
// be shared by many simulations (sweeps); everything that evolves is in a SimTK::State (a copy of
// which is a checkpoint: the contacts' friction springs are a discrete state variable in it).
// Hybrid mounting (OccupantSpec::patch_mounts, issue 6): the URDF torso links (every link outside
// the mounted subtrees: pelvis, lumbar, abdomen, thoracic, thorax and their spine joints) are
// dropped; each PatchMount is a Free body on Ground with caller-supplied mass properties (an FE
// interface patch: origin at its centre of mass, axes = W at the reference pose, default pose
// there), and the limb/head subtree of each listed root joint hangs on it by that URDF joint
// (limits, resistance, contact shapes and segments kept), at the joint's point in the zero posture
// with the URDF root at spec.root pose. Patch bodies get no contact and, unless
// PatchMount::body_loads, no gravity or pulse of this model (in the coupling they are loaded
// through their FE nodes); they are not segments.
// Limits: tree topology only (no loops).
#pragma once
#include "occusim/multibody/contact.hpp"
#include "occusim/multibody/joint_resistance.hpp"
#include "occusim/multibody/pulse.hpp"
#include "occusim/multibody/urdf.hpp"

#include <Simbody.h>

#include <array>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace occusim::multibody {

// A caller-supplied free base body of the hybrid occupant (see the header comment).
struct PatchMount {
  std::string name;                       // e.g. the FE node set "glenoid_l" (messages)
  std::vector<std::string> root_joints;   // URDF joints whose child subtrees hang on it, e.g. "shoulder_l_flexion"
  double mass_kg = 0;
  Vec3d com_W_m{};                        // centre of mass in W at the reference pose (= body origin)
  std::array<double, 6> inertia_kgm2{};   // about the centre of mass, W axes: xx, yy, zz, xy, xz, yz
  // true: this model's gravity and pulse act on the patch body too (an all-multibody reference
  // with a rigid torso of given mass properties); false (coupling): they do not.
  bool body_loads = false;
};

struct OccupantSpec {
  std::string urdf_path;
  std::string limits_path;               // companion joint-limit YAML (models/am50_joint_limits.yaml)
  enum class Root { free, welded } root = Root::free;
  Vec3d root_p_W_m{};                    // root link pose: fixed (welded) or initial (free)
  Vec3d root_rpy_W_rad{};
  std::vector<std::string> locked_prefixes;          // joints welded (e.g. "lumbar_", "thoracic_")
  std::map<std::string, double> locked_angles_rad;   // their angle (default 0)
  std::map<std::string, double> neutral_rad;         // passive-elastic neutral angles (default 0)
  std::map<std::string, double> applied_torque_Nm;   // constant actuator torques on joints (tests, bracing)
  Vec3d gravity_W_mps2{0, 0, -9.80665};
  std::vector<InteriorPart> interior;
  VehiclePulse pulse;
  // Non-empty: hybrid occupant (header comment); root must be free; root_p_W_m / root_rpy_W_rad
  // are the pose of the (dropped) URDF root frame, which places the joint points.
  std::vector<PatchMount> patch_mounts;
  // Bodies welded to Ground (root = welded, and every locked joint below it: the torso of the
  // limbs-and-head chain) are folded into Ground: no Simbody body of their own (Segment::folded),
  // the same dynamics for every other body, less work per step. false: each is a Weld body (tests).
  bool fold_ground_welds = true;
};

struct Segment {
  std::string name;
  SimTK::MobilizedBodyIndex mobod;
  bool is_virtual = false;  // light intermediate link of a revolute chain
  double mass_kg = 0;
  // Folded into Ground (OccupantSpec::fold_ground_welds): mobod is Ground and X_BS is the fixed pose
  // of the segment (URDF link) frame in W. Otherwise X_BS is the identity: the segment frame is
  // mobod's body frame. segment_pose_W / segment_reaction_W below handle both cases.
  bool folded = false;
  SimTK::Transform X_BS;
};

struct JointInfo {
  std::string name;
  int urdf_index = -1;
  SimTK::MobilizedBodyIndex mobod;  // the mobilizer that carries this DOF
  int coord = 0;                    // which of its q (= u) this DOF is
  double sign = 1;                  // q_mobilizer = sign * joint angle
  bool locked = false;
  JointResistance law;
  double applied_torque_Nm = 0;
};

class OccupantModel {
public:
  explicit OccupantModel(const OccupantSpec& spec);
  ~OccupantModel();
  OccupantModel(const OccupantModel&) = delete;
  OccupantModel& operator=(const OccupantModel&) = delete;

  const SimTK::MultibodySystem& system() const;
  const SimTK::SimbodyMatterSubsystem& matter() const;
  const UrdfModel& urdf() const;
  const OccupantSpec& spec() const;
  const std::vector<Segment>& segments() const;
  const std::vector<JointInfo>& joints() const;  // every non-fixed URDF joint, tree order
  int segment_index(const std::string& name) const;  // -1 if absent
  int joint_index(const std::string& name) const;    // -1 if absent

  // A state at t = 0 with the root at spec.root pose, the given joint angles (others 0), zero
  // velocities, realized to Velocity. Unknown joint names or locked joints throw std::invalid_argument.
  SimTK::State initial_state(const std::map<std::string, double>& joint_angles_rad = {}) const;

  double joint_angle_rad(const SimTK::State& s, int joint) const;
  double joint_rate_radps(const SimTK::State& s, int joint) const;

  // Pose in W of a segment's frame (state realized to Position) and the load that its joint (the
  // mobilizer, or for a folded segment its weld) applies to it, at the segment frame origin, in W:
  // {moment, force}, applied mobility forces included (Simbody's convention; state realized to
  // Acceleration). A folded segment's load is its static balance: the loads of its child segments
  // minus the model's gravity, pulse and contact forces on it (force elements that the coupling
  // adds through upd_forces() cannot act on a folded segment).
  SimTK::Transform segment_pose_W(const SimTK::State& s, int segment) const;
  SimTK::SpatialVec segment_reaction_W(const SimTK::State& s, int segment) const;

  double total_mass_kg() const;  // URDF links built (hybrid: limbs and head; patch masses excluded)
  // Hybrid mounting: the patch bodies (spec.patch_mounts order; empty otherwise) and the URDF
  // links dropped (the torso).
  const std::vector<SimTK::MobilizedBodyIndex>& patch_bodies() const;
  const std::vector<std::string>& dropped_links() const;
  // Pose in W of a URDF link frame / joint point in the zero posture (every joint angle 0, the
  // root at spec.root pose), whether or not the link is built; std::invalid_argument naming an
  // unknown link / joint.
  SimTK::Transform link_pose0_W(const std::string& link) const;
  SimTK::Vec3 joint_point0_W_m(const std::string& joint) const;
  // Write access to the Simbody system for the FE coupling (adds its force elements and
  // re-realizes the topology; do it before making any State). Not for other uses. The
  // GeneralForceSubsystem is created (and added to the system) by the first upd_forces() call:
  // the model's own forces are in a force subsystem of their own.
  SimTK::MultibodySystem& upd_system();
  SimTK::SimbodyMatterSubsystem& upd_matter();
  SimTK::GeneralForceSubsystem& upd_forces();
  SimTK::Vec3 com_W_m(const SimTK::State& s) const;  // whole-body CoM (state realized to Position)
  // Kinetic + gravity potential + joint elastic energy (J), state realized to Velocity.
  double mechanical_energy_J(const SimTK::State& s) const;

  // Interior contacts at this state (realized to Velocity): the forces the model applies.
  std::vector<ContactRecord> contacts(const SimTK::State& s) const;
  Vec3d a_base_W_mps2(double t_s) const;

  struct Impl;

private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace occusim::multibody
