// OccupantModel: URDF -> Simbody system (Pin / Universal / Gimbal mobilizers), one force subsystem with
// gravity, pulse, joint resistance and interior contact (analytic capsule-box, FCL otherwise).
#include "occusim/multibody/occupant.hpp"

#include "occusim/multibody/error.hpp"

#include <fcl/fcl.h>
#include <simbody/internal/ForceSubsystemGuts.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace occusim::multibody {

using namespace SimTK;

double contact_normal_force_N(const ContactLaw& law, double d, double rate) {
  if (d <= 0) return 0;
  return std::max(0.0, law.stiffness * std::pow(d, law.exponent) * (1 + law.damping_s_per_m * rate));
}

namespace {

Rotation rpy_rotation(const Vec3d& rpy) {
  // URDF: fixed-axis roll (x), pitch (y), yaw (z): R = Rz(yaw) Ry(pitch) Rx(roll).
  return Rotation(rpy[2], ZAxis) * Rotation(rpy[1], YAxis) * Rotation(rpy[0], XAxis);
}
Vec3 v(const Vec3d& a) { return Vec3(a[0], a[1], a[2]); }
Vec3d d3(const Vec3& a) { return {a[0], a[1], a[2]}; }

fcl::Transform3d to_fcl(const Transform& X) {
  fcl::Transform3d T = fcl::Transform3d::Identity();
  Eigen::Matrix3d R;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) R(i, j) = X.R()[i][j];
  T.linear() = R;
  T.translation() = Eigen::Vector3d(X.p()[0], X.p()[1], X.p()[2]);
  return T;
}

struct BodyShape {
  UrdfCollision::Shape kind = UrdfCollision::Shape::sphere;
  double radius_m = 0, half_length_m = 0;  // sphere / capsule: radius and half core length
  int segment = -1;
  MobilizedBodyIndex mobod;
  int body = -1;  // index into Impl::bodies
  std::shared_ptr<fcl::CollisionGeometryd> geom;
  Transform X_BS;
  double bound_radius_m = 0;  // sphere around the shape centre
  bool fixed = false;         // on a body fixed in W (welded to Ground): constant contacts
  std::vector<int> parts;     // the interior parts it may touch (InteriorPart::bodies)
};
// Culling margin (m): a pair is skipped only when the exact test says the shapes are more than this
// apart, so that round-off in the cull can never drop a pair the narrow phase would keep.
constexpr double kCullMargin_m = 1e-9;

struct PartShape {
  InteriorPart::Shape shape = InteriorPart::Shape::box;
  std::shared_ptr<fcl::CollisionGeometryd> geom;
  Transform X_WS;
  fcl::Transform3d tf;
  Vec3 half_W;      // box: half sizes; capsule/cylinder: {radius, half length, 0}; sphere: {radius}
  double R_WS[9] = {}, p_WS[3] = {}, h[3] = {};  // the same as plain doubles (hot loops)
  double aabb_c[3] = {}, aabb_h[3] = {};          // axis-aligned box in W around the part (broad phase)
};
// A mobilized body (not Ground): its mass and CoM station, for the pulse force.
struct BodyInfo {
  MobilizedBodyIndex mobod;
  const MobilizedBody* mb = nullptr;  // cached handle (set after realizeTopology)
  double mass_kg = 0;
  Vec3 com_B;          // folded into Ground: the centre of mass in W
  bool folded = false; // a segment folded into Ground (no body, no applied force)
};
// One free DOF for the joint-resistance force: global q / u indices.
struct Dof {
  int q = 0, u = 0;
  double sign = 1;
  JointResistance law;
  double applied_Nm = 0;
};

// Conservative overlap test of a sphere (centre c_W, radius r) with an interior part: the exact
// distance from c to the part's solid is compared with r (the sphere bounds the segment shape).
bool may_touch(const PartShape& P, const double* c_W, double r) {
  const double d[3] = {c_W[0] - P.p_WS[0], c_W[1] - P.p_WS[1], c_W[2] - P.p_WS[2]};
  double c[3];  // in the part frame: R_WS^T (c_W - p_WS)
  for (int k = 0; k < 3; ++k) c[k] = P.R_WS[k] * d[0] + P.R_WS[3 + k] * d[1] + P.R_WS[6 + k] * d[2];
  switch (P.shape) {
    case InteriorPart::Shape::box: {
      double d2 = 0;
      for (int k = 0; k < 3; ++k) {
        const double e = std::abs(c[k]) - P.half_W[k];
        if (e > 0) d2 += e * e;
      }
      return d2 <= r * r;
    }
    case InteriorPart::Shape::capsule: {
      const double z = std::clamp(c[2], -P.half_W[1], P.half_W[1]);
      const double R = P.half_W[0] + r;
      return c[0] * c[0] + c[1] * c[1] + (c[2] - z) * (c[2] - z) <= R * R;
    }
    case InteriorPart::Shape::cylinder: {
      const double rho = std::sqrt(c[0] * c[0] + c[1] * c[1]);
      const double er = std::max(0.0, rho - P.half_W[0]), ez = std::max(0.0, std::abs(c[2]) - P.half_W[1]);
      return er * er + ez * ez <= r * r;
    }
    case InteriorPart::Shape::sphere: {
      const double R = P.half_W[0] + r;
      return c[0] * c[0] + c[1] * c[1] + c[2] * c[2] <= R * R;
    }
  }
  return true;
}

// Broad phase: false when the sphere (c_W, r) is certainly off the part's W-aligned bounding box
// (then may_touch() is false too).
inline bool near_aabb(const PartShape& P, const double* c_W, double r) {
  const double e = r + kCullMargin_m;
  return std::abs(c_W[0] - P.aabb_c[0]) <= P.aabb_h[0] + e && std::abs(c_W[1] - P.aabb_c[1]) <= P.aabb_h[1] + e &&
         std::abs(c_W[2] - P.aabb_c[2]) <= P.aabb_h[2] + e;
}

// Box signed distance of a point (plain doubles, part frame).
inline double box_sdf_fast(const double* p, const double* h) {
  const double e0 = std::abs(p[0]) - h[0], e1 = std::abs(p[1]) - h[1], e2 = std::abs(p[2]) - h[2];
  const double emax = std::max(e0, std::max(e1, e2));
  if (emax <= 0) return emax;
  const double o0 = std::max(e0, 0.0), o1 = std::max(e1, 0.0), o2 = std::max(e2, 0.0);
  return std::sqrt(o0 * o0 + o1 * o1 + o2 * o2);
}

// Box signed distance (part frame, half sizes h) and its outward unit gradient.
double box_sdf(const Vec3& p, const Vec3& h, Vec3* grad) {
  Vec3 e;
  for (int k = 0; k < 3; ++k) e[k] = std::abs(p[k]) - h[k];
  const double emax = std::max(e[0], std::max(e[1], e[2]));
  if (emax <= 0) {  // inside: nearest face
    const int k = e[0] == emax ? 0 : (e[1] == emax ? 1 : 2);
    if (grad) *grad = Vec3(0), (*grad)[k] = p[k] >= 0 ? 1 : -1;
    return emax;
  }
  Vec3 o;
  for (int k = 0; k < 3; ++k) o[k] = e[k] > 0 ? (p[k] >= 0 ? e[k] : -e[k]) : 0.0;
  const double d = o.norm();
  if (grad) *grad = o / d;
  return d;
}

// Does the segment A + t AB, t in [0, 1], meet the box |x_k| <= h_k + e (part frame)? Slab clipping.
// The box grown by e in every axis contains every point within e of the box, so false means the
// segment stays farther than e from the box: no capsule of radius <= e around it can touch it.
inline bool segment_hits_box(const double* A, const double* AB, const double* h, double e) {
  double t0 = 0, t1 = 1;
  for (int k = 0; k < 3; ++k) {
    const double H = h[k] + e;
    if (AB[k] == 0) {
      if (std::abs(A[k]) > H) return false;
      continue;
    }
    double ta = (-H - A[k]) / AB[k], tb = (H - A[k]) / AB[k];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 > t1) return false;
  }
  return true;
}

// Exact narrow phase of a capsule (core segment a-b, radius r; a == b: sphere) against a box (half
// sizes h), all in the box frame. f(t) = sdf(a + t (b - a)) is convex; its minimum f* gives the
// penetration depth r - f* (the same quantity as FCL's deepest-penetration result). The contact
// point is the centre of pressure of a Hunt-Crossley line load along the core: the centroid of
// max(0, r - f(t))^1.5 over 16 points and t*, so that a capsule lying on a face is pushed at its
// middle and rests without rocking, and a tilted one continuously nearer its deep end. It lies
// half-way between the capsule surface and the box surface along the box normal there.
// Returns false without contact.
bool capsule_box(const Vec3& a, const Vec3& b, double r, const Vec3& h, double& depth, Vec3& point, Vec3& n_out) {
  const Vec3 ab = b - a;
  const double A[3] = {a[0], a[1], a[2]}, AB[3] = {ab[0], ab[1], ab[2]}, H[3] = {h[0], h[1], h[2]};
  if (!segment_hits_box(A, AB, H, r + kCullMargin_m)) return false;  // exact: the capsule is off the box
  auto f = [&](double t) {
    const double q[3] = {A[0] + t * AB[0], A[1] + t * AB[1], A[2] + t * AB[2]};
    return box_sdf_fast(q, H);
  };
  double t_min = 0, f_min = f(0);
  if (ab.normSqr() > 0) {
    // Cheap rejection: f is 1-Lipschitz in space, so min f >= min of 5 samples - |ab| / 8.
    double f_s = f_min;
    for (double t : {0.25, 0.5, 0.75, 1.0}) f_s = std::min(f_s, f(t));
    if (f_s - 0.125 * std::sqrt(ab.normSqr()) >= r) return false;
    double lo = 0, hi = 1;
    const double g = 0.5 * (std::sqrt(5.0) - 1);
    double c = hi - g * (hi - lo), d = lo + g * (hi - lo), fc = f(c), fd = f(d);
    for (int it = 0; it < 36; ++it) {  // t to 3e-8: depth to 1e-8 m
      if (fc < fd) {
        hi = d, d = c, fd = fc, c = hi - g * (hi - lo), fc = f(c);
      } else {
        lo = c, c = d, fc = fd, d = lo + g * (hi - lo), fd = f(d);
      }
    }
    t_min = 0.5 * (lo + hi);
    f_min = f(t_min);
    for (double t : {0.0, 1.0})
      if (f(t) < f_min) f_min = f(t), t_min = t;
  }
  if (!(f_min < r)) return false;
  depth = r - f_min;
  double t_c = t_min;
  if (ab.normSqr() > 0) {
    double w_sum = std::pow(depth, 1.5), wt_sum = w_sum * t_min;
    for (int i = 0; i < 16; ++i) {
      const double t = (i + 0.5) / 16, e = r - f(t);
      if (e <= 0) continue;
      const double w = e * std::sqrt(e);
      w_sum += w;
      wt_sum += w * t;
    }
    t_c = wt_sum / w_sum;
  }
  const Vec3 pc = a + t_c * ab;
  const double fc = box_sdf(pc, h, &n_out);
  point = pc - 0.5 * (r + fc) * n_out;
  return true;
}

}  // namespace

// The force subsystem of the occupant's own forces (OccupantForceGuts below).
class OccupantForceSubsystem : public ForceSubsystem {
public:
  OccupantForceSubsystem(MultibodySystem& system, const OccupantModel::Impl* m);
};

struct OccupantModel::Impl {
  OccupantSpec spec;
  UrdfModel urdf;
  std::vector<JointResistance> laws;  // per urdf joint
  MultibodySystem system;
  SimbodyMatterSubsystem matter{system};
  OccupantForceSubsystem forces{system, this};            // gravity, pulse, joints, contact
  std::unique_ptr<GeneralForceSubsystem> general_forces;  // for the coupling's force elements (upd_forces())
  std::vector<Segment> segments;
  std::vector<JointInfo> joints;
  std::vector<BodyInfo> bodies;
  std::vector<int> seg_parent;  // per segment: the segment it hangs on (-1: Ground or a patch body)
  double folded_mass = 0;       // segments folded into Ground: total mass and first mass moment (W)
  Vec3 folded_mc{0};
  std::vector<BodyShape> body_shapes;
  std::vector<PartShape> parts;
  std::vector<ContactRecord> fixed_recs;  // constant contacts of the shapes fixed in W (contacts())
  std::vector<Dof> dofs;  // free DOFs with their global indices (after realizeTopology)
  double total_mass = 0;
  std::vector<MobilizedBodyIndex> patch_bodies;  // hybrid mounting (spec.patch_mounts order)
  std::vector<std::string> dropped;              // URDF links not built (hybrid: the torso)
  std::map<std::string, Transform> X_W_link0;    // every URDF link frame in the zero posture

  // Per-thread scratch of the force evaluation (the model is shared by simulations on many threads).
  struct Scratch {
    std::vector<Transform> X_WB;  // per body (Impl::bodies)
    std::vector<ContactRecord> recs;
  };
  static Scratch& scratch() {
    thread_local Scratch s;
    return s;
  }

  void body_transforms(const State& s, std::vector<Transform>& X) const {
    X.resize(bodies.size());
    for (std::size_t i = 0; i < bodies.size(); ++i)
      if (!bodies[i].folded) X[i] = bodies[i].mb->getBodyTransform(s);
      else X[i] = Transform();  // Ground
  }

  // Stick-spring state of every (shape, part) pair: 3 stretch components per pair, then t_prev.
  mutable DiscreteVariableIndex stick_var;
  int n_pairs() const { return static_cast<int>(body_shapes.size() * parts.size()); }
  const Vector& stick_state(const State& s) const { return Value<Vector>::downcast(forces.getDiscreteVariable(s, stick_var)); }

  // Contacts at this state; X_WB from body_transforms(). With stick_new, the stick-spring state
  // after this evaluation is written there (the auto-update value). Shapes on bodies fixed in W
  // (welded to Ground, e.g. the torso of the limbs-and-head chain) against parts fixed in W are a
  // constant contact set: evaluated once at construction (fixed_recs, same law: velocity 0, stick
  // stretch 0 for ever) and copied here. Records are ordered by part, then by shape.
  void contacts(const State& s, const std::vector<Transform>& X_WB, std::vector<ContactRecord>& out,
                Vector* stick_new = nullptr) const {
    out.clear();
    if (parts.empty()) return;
    const Vector& stick = stick_state(s);
    const int n_stick = 3 * n_pairs() + 1;
    const double h = std::max(0.0, s.getTime() - stick[n_stick - 1]);
    if (stick_new) {
      double* z = &(*stick_new)[0];
      std::fill(z, z + n_stick - 1, 0.0);  // pairs without contact: stretch reset to 0
      z[n_stick - 1] = s.getTime();
    }
    for (std::size_t ib = 0; ib < body_shapes.size(); ++ib) {
      const BodyShape& B = body_shapes[ib];
      if (B.fixed || B.parts.empty()) continue;
      const Transform& X_WBody = X_WB[static_cast<std::size_t>(B.body)];
      const Vec3 p_WS = X_WBody.shiftFrameStationToBase(B.X_BS.p());  // = (X_WBody * X_BS).p()
      const double c_W[3] = {p_WS[0], p_WS[1], p_WS[2]};
      ShapePose pose(X_WBody, p_WS);
      for (const int ip : B.parts) {
        const PartShape& P = parts[static_cast<std::size_t>(ip)];
        if (!near_aabb(P, c_W, B.bound_radius_m) || !may_touch(P, c_W, B.bound_radius_m)) continue;
        pair_contact(s, static_cast<int>(ib), ip, pose, stick, h, stick_new, out);
      }
    }
    out.insert(out.end(), fixed_recs.begin(), fixed_recs.end());
    // By part, then by shape (the (shape, part) pair is unique): insertion sort of a few records.
    for (std::size_t i = 1; i < out.size(); ++i)
      for (std::size_t j = i; j > 0 && before(out[j], out[j - 1]); --j) std::swap(out[j], out[j - 1]);
  }
  static bool before(const ContactRecord& a, const ContactRecord& b) {
    return a.part < b.part || (a.part == b.part && a.shape < b.shape);
  }

  // Narrow phase and force law of one (shape ib, part ip) pair whose bounding volumes overlap; a
  // contact is appended to out (and its stick stretch written to stick_new).
  // Pose of one segment shape in W, its parts computed when first needed.
  struct ShapePose {
    ShapePose(const Transform& X, const Vec3& p) : X_WBody(X), p_WS(p) {}
    const Transform& X_WBody;
    Vec3 p_WS;                  // shape centre
    bool has_axis = false, has_tf = false;
    Vec3 z_WS;                  // shape z axis (capsule core)
    fcl::Transform3d tf_S;      // whole pose for FCL
  };

  void pair_contact(const State& s, int ib, int ip, ShapePose& pose, const Vector& stick, double h,
                    Vector* stick_new, std::vector<ContactRecord>& out) const {
    const BodyShape& B = body_shapes[static_cast<std::size_t>(ib)];
    const PartShape& P = parts[static_cast<std::size_t>(ip)];
    const Transform& X_WBody = pose.X_WBody;
    double depth = 0;
    Vec3 n, p_W;
    if (P.shape == InteriorPart::Shape::box && B.kind != UrdfCollision::Shape::box) {
      // Capsule / sphere on a box: exact and analytic (no GJK/MPR iteration).
      if (!pose.has_axis) {
        pose.z_WS = (X_WBody.R() * B.X_BS.R().col(2)).asVec3();  // = (X_WBody * X_BS).R().col(2)
        pose.has_axis = true;
      }
      const Vec3 ax_W = pose.z_WS * B.half_length_m;
      const Vec3 a = P.X_WS.shiftBaseStationToFrame(pose.p_WS - ax_W);
      const Vec3 b = P.X_WS.shiftBaseStationToFrame(pose.p_WS + ax_W);
      Vec3 pt, n_out;
      if (!capsule_box(a, b, B.radius_m, P.half_W, depth, pt, n_out) || !(depth > 0)) return;
      p_W = P.X_WS.shiftFrameStationToBase(pt);
      n = -(P.X_WS.R() * n_out);  // from the segment into the part
    } else {
      if (!pose.has_tf) {
        pose.tf_S = to_fcl(X_WBody * B.X_BS);
        pose.has_tf = true;
      }
      const fcl::Transform3d& tf_S = pose.tf_S;
      fcl::CollisionRequestd req(1, true);
      req.gjk_solver_type = fcl::GST_LIBCCD;
      fcl::CollisionResultd res;
      fcl::collide(B.geom.get(), tf_S, P.geom.get(), P.tf, req, res);
      if (!res.isCollision()) return;
      const fcl::Contactd& ct = res.getContact(0);
      depth = ct.penetration_depth;
      if (!(depth > 0)) return;
      n = Vec3(ct.normal[0], ct.normal[1], ct.normal[2]);
      const double nn = n.norm();
      if (!(nn > 0)) return;
      n /= nn;
      p_W = Vec3(ct.pos[0], ct.pos[1], ct.pos[2]);
    }
    const MobilizedBody& mb = *bodies[static_cast<std::size_t>(B.body)].mb;
    const Vec3 vel = mb.findStationVelocityInGround(s, X_WBody.shiftBaseStationToFrame(p_W));
    const double rate = dot(vel, n);
    const ContactLaw& law = spec.interior[static_cast<std::size_t>(ip)].law;
    const double fn = contact_normal_force_N(law, depth, rate);
    const Vec3 vt = vel - rate * n;
    // Elastic stick / Coulomb slip (contact.hpp).
    const int pair = 3 * (ib * static_cast<int>(parts.size()) + ip);
    Vec3 st(stick[pair], stick[pair + 1], stick[pair + 2]);
    st = st - dot(st, n) * n + h * vt;
    Vec3 ft = -law.stick_stiffness_N_per_m * st - law.stick_damping_Ns_per_m * vt;
    const double ft_norm = ft.norm(), limit = law.friction * fn;
    if (ft_norm > limit) {
      ft *= limit / ft_norm;
      st = -ft / law.stick_stiffness_N_per_m;
    }
    if (stick_new)
      for (int k = 0; k < 3; ++k) (*stick_new)[pair + k] = st[k];
    ContactRecord rec;
    rec.part = ip;
    rec.segment = B.segment;
    rec.shape = ib;
    rec.point_W_m = d3(p_W);
    rec.normal_W = d3(n);
    rec.force_W_N = d3(-fn * n + ft);
    rec.normal_force_N = fn;
    rec.penetration_m = depth;
    out.push_back(rec);
  }

  // The constant contacts of the shapes fixed in W (see contacts()), from a state realized to
  // Velocity (fixed bodies: the same pose in every state, velocity 0).
  void compute_fixed_contacts(const State& s) {
    fixed_recs.clear();
    std::vector<Transform> X;
    body_transforms(s, X);
    const Vector& stick = stick_state(s);  // 0: a fixed pair never stretches its stick spring
    for (std::size_t ib = 0; ib < body_shapes.size(); ++ib) {
      const BodyShape& B = body_shapes[ib];
      if (!B.fixed) continue;
      const Transform& X_WBody = X[static_cast<std::size_t>(B.body)];
      const Vec3 p_WS = X_WBody.shiftFrameStationToBase(B.X_BS.p());
      const double c_W[3] = {p_WS[0], p_WS[1], p_WS[2]};
      ShapePose pose(X_WBody, p_WS);
      for (const int ip : B.parts)
        if (may_touch(parts[static_cast<std::size_t>(ip)], c_W, B.bound_radius_m))
          pair_contact(s, static_cast<int>(ib), ip, pose, stick, 0.0, nullptr, fixed_recs);
    }
  }
};

namespace {

// All model forces in one force subsystem of our own: joint resistance (mobility forces), gravity and
// the vehicle pulse, interior contact (body forces), added straight into the system's force arrays
// at Dynamics stage. (A Force::Custom in a GeneralForceSubsystem computed the same, but through
// the subsystem's task machinery: thread-local force arrays zeroed, filled and added back on every
// evaluation, about 1 us per step with Debian's Simbody.) Body transforms are fetched once per
// evaluation and nothing is allocated in the steady state.
template <class T>
T* data(Vector_<T>& v) {
  if (v.size() == 0) return nullptr;
  if (!v.hasContiguousData()) throw std::logic_error("OccupantModel: a force or state vector is not contiguous");
  return &v[0];
}
template <class T>
const T* data(const Vector_<T>& v) {
  if (v.size() == 0) return nullptr;
  if (!v.hasContiguousData()) throw std::logic_error("OccupantModel: a force or state vector is not contiguous");
  return &v[0];
}

class OccupantForceGuts : public ForceSubsystem::Guts {
public:
  explicit OccupantForceGuts(const OccupantModel::Impl* m) : ForceSubsystem::Guts("OccupantForces", "1"), m_(m) {}
  OccupantForceGuts* cloneImpl() const override { return new OccupantForceGuts(*this); }
  int realizeSubsystemTopologyImpl(State& s) const override {
    realizeTopology(s);
    return 0;
  }
  int realizeSubsystemDynamicsImpl(const State& s) const override {
    const MultibodySystem& mbs = MultibodySystem::downcast(getSystem());
    calcForce(s, mbs.updRigidBodyForces(s, Stage::Dynamics), mbs.updMobilityForces(s, Stage::Dynamics));
    return 0;
  }
  void calcForce(const State& s, Vector_<SpatialVec>& bodyForces_v, Vector& mobility_v) const {
    // Plain pointers into the (contiguous) state and force arrays: Debian's Simbody (no NDEBUG)
    // checks every Vector element access in an out-of-line call.
    const double* q = data(s.getQ());
    const double* u = data(s.getU());
    double* mobility = data(mobility_v);
    SpatialVec* bodyForces = data(bodyForces_v);
    for (const Dof& d : m_->dofs)
      mobility[d.u] += d.sign * (joint_torque_Nm(d.law, d.sign * q[d.q], d.sign * u[d.u]) + d.applied_Nm);
    // Gravity and the pulse are one uniform field g - a_base (a Force::Gravity element would cost a
    // second pass over the bodies and its own cache).
    const Vec3 g_eff = v(m_->spec.gravity_W_mps2) - v(m_->spec.pulse.a_base_W_mps2(s.getTime()));
    auto& scr = OccupantModel::Impl::scratch();
    m_->body_transforms(s, scr.X_WB);
    if (g_eff.normSqr() != 0) {
      for (std::size_t i = 0; i < m_->bodies.size(); ++i) {
        const BodyInfo& b = m_->bodies[i];
        if (b.folded) continue;
        const Vec3 f = b.mass_kg * g_eff;
        bodyForces[b.mobod] += SpatialVec(cross(scr.X_WB[i].R() * b.com_B, f), f);
      }
    }
    if (m_->parts.empty()) return;
    Vector& stick_new = Value<Vector>::updDowncast(m_->forces.updDiscreteVarUpdateValue(s, m_->stick_var));
    m_->contacts(s, scr.X_WB, scr.recs, &stick_new);
    m_->forces.markDiscreteVarUpdateValueRealized(s, m_->stick_var);
    for (const auto& r : scr.recs) {
      const BodyShape& B = m_->body_shapes[static_cast<std::size_t>(r.shape)];
      const Vec3 F = v(r.force_W_N);
      const Vec3 arm = v(r.point_W_m) - scr.X_WB[static_cast<std::size_t>(B.body)].p();
      bodyForces[B.mobod] += SpatialVec(cross(arm, F), F);
    }
  }
  // Joint elastic energy + gravity potential -m g . p_com (zero at the origin of W); the pulse is
  // not conservative and has no potential.
  void realizeTopology(State& s) const {
    if (m_->parts.empty()) return;
    Vector z(3 * m_->n_pairs() + 1, 0.0);
    m_->stick_var = m_->forces.allocateAutoUpdateDiscreteVariable(s, Stage::Dynamics, new Value<Vector>(z), Stage::Dynamics);
  }
  Real calcPotentialEnergy(const State& s) const override {
    const Vector& q = s.getQ();
    double E = 0;
    for (const Dof& d : m_->dofs) E += joint_elastic_energy_J(d.law, d.sign * q[d.q]);
    const Vec3 g = v(m_->spec.gravity_W_mps2);
    for (const BodyInfo& b : m_->bodies) E -= b.mass_kg * dot(g, b.mb->getBodyTransform(s) * b.com_B);
    return E;
  }

private:
  const OccupantModel::Impl* m_;
};

}  // namespace

OccupantForceSubsystem::OccupantForceSubsystem(MultibodySystem& system, const OccupantModel::Impl* m) {
  adoptSubsystemGuts(new OccupantForceGuts(m));
  system.addForceSubsystem(*this);
}

namespace {

std::shared_ptr<fcl::CollisionGeometryd> make_part_geom(const InteriorPart& p, double& bound) {
  switch (p.shape) {
    case InteriorPart::Shape::box:
      bound = 0.5 * std::sqrt(p.size_m[0] * p.size_m[0] + p.size_m[1] * p.size_m[1] + p.size_m[2] * p.size_m[2]);
      return std::make_shared<fcl::Boxd>(p.size_m[0], p.size_m[1], p.size_m[2]);
    case InteriorPart::Shape::capsule:
      bound = p.size_m[0] + 0.5 * p.size_m[1];
      return std::make_shared<fcl::Capsuled>(p.size_m[0], p.size_m[1]);
    case InteriorPart::Shape::cylinder:
      bound = std::hypot(p.size_m[0], 0.5 * p.size_m[1]);
      return std::make_shared<fcl::Cylinderd>(p.size_m[0], p.size_m[1]);
    case InteriorPart::Shape::sphere:
      bound = p.size_m[0];
      return std::make_shared<fcl::Sphered>(p.size_m[0]);
  }
  return nullptr;
}

}  // namespace

OccupantModel::OccupantModel(const OccupantSpec& spec) : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.spec = spec;
  m.urdf = read_urdf(spec.urdf_path);
  m.laws = read_joint_limits(spec.limits_path, m.urdf);

  auto locked = [&](const std::string& name) {
    for (const auto& p : spec.locked_prefixes)
      if (name.compare(0, p.size(), p) == 0) return true;
    return false;
  };
  for (const auto& [name, q] : spec.locked_angles_rad)
    if (m.urdf.joint_index(name) < 0 || !locked(name))
      throw std::invalid_argument("locked_angles_rad: '" + name + "' is not a locked joint of the model");
  for (const auto& [name, q] : spec.neutral_rad)
    if (m.urdf.joint_index(name) < 0) throw std::invalid_argument("neutral_rad: unknown joint '" + name + "'");
  for (const auto& [name, tau] : spec.applied_torque_Nm)
    if (m.urdf.joint_index(name) < 0 || locked(name))
      throw std::invalid_argument("applied_torque_Nm: '" + name + "' is not a free joint of the model");

  std::map<std::string, MobilizedBodyIndex> mobod_of;
  // Links folded into Ground (fold_ground_welds): their fixed pose in W.
  std::map<std::string, Transform> folded_X;
  const bool fold = spec.fold_ground_welds && spec.root == OccupantSpec::Root::welded && spec.patch_mounts.empty();
  std::map<std::string, int> segment_of;
  std::map<std::string, int> n_children;
  for (const auto& J : m.urdf.joints) n_children[J.parent]++;
  auto link = [&](const std::string& name) -> const UrdfLink& {
    return m.urdf.links[static_cast<std::size_t>(m.urdf.link_index(name))];
  };
  // Mass properties of a link about its own origin, in its frame.
  auto mass_props = [&](const UrdfLink& L) {
    const Rotation R_LI = rpy_rotation(L.inertial_rpy_rad);
    const auto& I = L.inertia_kgm2;
    const Inertia I_I(Vec3(I[0], I[1], I[2]), Vec3(I[3], I[4], I[5]));  // moments, products (xy xz yz)
    const Inertia I_com_L = I_I.reexpress(~R_LI);
    const Vec3 com = v(L.com_L_m);
    return MassProperties(L.mass_kg, com, I_com_L.shiftFromMassCenter(com, L.mass_kg));
  };
  // A light intermediate link of a revolute chain that can be lumped into the chain's child at the
  // joint centre without changing the mass distribution: CoM at its origin, isotropic inertia.
  auto lumpable = [&](const UrdfLink& L) {
    if (!L.collisions.empty() || !(L.mass_kg < 0.01) || L.name.find("_v") == std::string::npos) return false;
    if (n_children[L.name] != 1) return false;
    const auto& I = L.inertia_kgm2;
    return L.com_L_m == Vec3d{0, 0, 0} && I[3] == 0 && I[4] == 0 && I[5] == 0 && I[0] == I[1] && I[1] == I[2];
  };
  // parent: the URDF link it hangs on ("" for the root or a patch body). X_folded: the pose in W of
  // a link folded into Ground (then idx is Ground and com is in the link frame).
  auto add_body = [&](const UrdfLink& L, MobilizedBodyIndex idx, bool virt, double mass, const Vec3& com,
                      const std::string& parent, const Transform* X_folded = nullptr) {
    mobod_of[L.name] = idx;
    segment_of[L.name] = static_cast<int>(m.segments.size());
    m.seg_parent.push_back(parent.empty() || !segment_of.count(parent) ? -1 : segment_of.at(parent));
    Segment seg;
    seg.name = L.name;
    seg.mobod = idx;
    seg.is_virtual = virt;
    seg.mass_kg = L.mass_kg;
    BodyInfo b{idx, nullptr, mass, com, false};
    if (X_folded) {
      folded_X[L.name] = *X_folded;
      seg.folded = b.folded = true;
      seg.X_BS = *X_folded;
      b.com_B = *X_folded * com;
      m.folded_mass += mass;
      m.folded_mc += mass * b.com_B;
    }
    m.segments.push_back(seg);
    m.bodies.push_back(b);
  };
  auto add_joint = [&](std::size_t ji, MobilizedBodyIndex idx, int coord, double sign, bool is_locked) {
    const UrdfJoint& J = m.urdf.joints[ji];
    JointInfo info;
    info.name = J.name;
    info.urdf_index = static_cast<int>(ji);
    info.mobod = idx;
    info.coord = coord;
    info.sign = sign;
    info.locked = is_locked;
    info.law = m.laws[ji];
    const auto nit = spec.neutral_rad.find(J.name);
    if (nit != spec.neutral_rad.end()) info.law.neutral_rad = nit->second;
    const auto ait = spec.applied_torque_Nm.find(J.name);
    if (ait != spec.applied_torque_Nm.end()) info.applied_torque_Nm = ait->second;
    m.joints.push_back(info);
  };
  auto locked_angle = [&](const UrdfJoint& J) {
    const auto it = spec.locked_angles_rad.find(J.name);
    return it == spec.locked_angles_rad.end() ? 0.0 : it->second;
  };

  const UrdfLink& root = link(m.urdf.root);
  const Transform X_root(rpy_rotation(spec.root_rpy_W_rad), v(spec.root_p_W_m));
  const auto& joints = m.urdf.joints;
  // Zero-posture link poses (joints are listed parent first).
  m.X_W_link0[root.name] = X_root;
  for (const UrdfJoint& J : joints)
    m.X_W_link0[J.child] = m.X_W_link0.at(J.parent) * Transform(rpy_rotation(J.rpy_P_rad), v(J.xyz_P_m));

  // Hybrid mounting: which URDF joints hang on which patch, which links are built.
  const bool hybrid = !spec.patch_mounts.empty();
  std::vector<int> mount_of_joint(joints.size(), -1);
  std::map<std::string, int> kept;  // links of the mounted subtrees
  if (hybrid) {
    if (spec.root != OccupantSpec::Root::free)
      throw std::invalid_argument("patch_mounts: the hybrid occupant needs root = free (the root pose places the joints)");
    for (std::size_t p = 0; p < spec.patch_mounts.size(); ++p) {
      const PatchMount& P = spec.patch_mounts[p];
      const std::string who = "patch mount '" + P.name + "'";
      if (P.root_joints.empty()) throw std::invalid_argument(who + ": no root joint listed");
      if (!(P.mass_kg > 0) || !std::isfinite(P.mass_kg)) throw std::invalid_argument(who + ": mass must be > 0 kg");
      for (const auto& jn : P.root_joints) {
        const int j = m.urdf.joint_index(jn);
        if (j < 0) throw std::invalid_argument(who + ": the URDF '" + spec.urdf_path + "' has no joint '" + jn + "'");
        if (mount_of_joint[static_cast<std::size_t>(j)] >= 0)
          throw std::invalid_argument(who + ": joint '" + jn + "' is already mounted on patch '" +
                                      spec.patch_mounts[static_cast<std::size_t>(mount_of_joint[static_cast<std::size_t>(j)])].name + "'");
        mount_of_joint[static_cast<std::size_t>(j)] = static_cast<int>(p);
      }
    }
    for (std::size_t ji = 0; ji < joints.size(); ++ji) {
      const UrdfJoint& J = joints[ji];
      if (mount_of_joint[ji] >= 0 && kept.count(J.parent))
        throw std::invalid_argument("patch mount '" + spec.patch_mounts[static_cast<std::size_t>(mount_of_joint[ji])].name +
                                    "': joint '" + J.name + "' lies inside another mounted subtree (link '" + J.parent + "')");
      if (mount_of_joint[ji] >= 0) kept[J.child] = mount_of_joint[ji];
      else if (kept.count(J.parent)) kept[J.child] = kept.at(J.parent);
    }
    for (const auto& L : m.urdf.links)
      if (!kept.count(L.name)) m.dropped.push_back(L.name);
    for (const PatchMount& P : spec.patch_mounts) {
      const auto& I = P.inertia_kgm2;
      const MassProperties mp(P.mass_kg, Vec3(0), Inertia(Vec3(I[0], I[1], I[2]), Vec3(I[3], I[4], I[5])));
      MobilizedBody::Free mob(m.matter.Ground(), Transform(), Body::Rigid(mp), Transform());
      mob.setDefaultTranslation(v(P.com_W_m));
      m.patch_bodies.push_back(mob.getMobilizedBodyIndex());
    }
  }
  if (!hybrid) {
    const MassProperties mp = mass_props(root);
    m.total_mass += root.mass_kg;
    MobilizedBodyIndex idx;
    if (fold) {
      add_body(root, GroundIndex, false, mp.getMass(), mp.getMassCenter(), "", &X_root);
    } else {
      if (spec.root == OccupantSpec::Root::free)
        idx = MobilizedBody::Free(m.matter.Ground(), Transform(), Body::Rigid(mp), Transform()).getMobilizedBodyIndex();
      else
        idx = MobilizedBody::Weld(m.matter.Ground(), X_root, Body::Rigid(mp), Transform()).getMobilizedBodyIndex();
      add_body(root, idx, false, mp.getMass(), mp.getMassCenter(), "");
    }
  }

  for (std::size_t ji = 0; ji < joints.size(); ++ji) {
    const UrdfJoint& J = joints[ji];
    if (hybrid && !kept.count(J.child)) continue;  // a dropped torso joint
    const int mount = hybrid ? mount_of_joint[ji] : -1;
    MobilizedBody& parent =
        m.matter.updMobilizedBody(mount >= 0 ? m.patch_bodies[static_cast<std::size_t>(mount)] : mobod_of.at(J.parent));
    // On a patch body (origin at the patch centre of mass, axes W): the URDF joint frame in the
    // zero posture, expressed there.
    // On a parent folded into Ground: the joint frame in W.
    const auto pf = folded_X.find(J.parent);
    const Transform X_PJ =
        mount >= 0 ? Transform(Rotation(), -v(spec.patch_mounts[static_cast<std::size_t>(mount)].com_W_m)) *
                         m.X_W_link0.at(J.parent) * Transform(rpy_rotation(J.rpy_P_rad), v(J.xyz_P_m))
        : pf != folded_X.end() ? pf->second * Transform(rpy_rotation(J.rpy_P_rad), v(J.xyz_P_m))
                               : Transform(rpy_rotation(J.rpy_P_rad), v(J.xyz_P_m));
    const bool on_folded = pf != folded_X.end();
    const std::string parent_link = mount >= 0 ? std::string() : J.parent;

    // A 2- or 3-revolute group through one point with lumpable intermediate links?
    std::vector<std::size_t> grp{ji};
    while (grp.size() < 3) {
      const UrdfJoint& Jl = joints[grp.back()];
      const std::size_t nj = grp.back() + 1;
      if (Jl.type != UrdfJoint::Type::revolute || !lumpable(link(Jl.child)) || nj >= joints.size()) break;
      const UrdfJoint& N = joints[nj];
      if (N.parent != Jl.child || N.type != UrdfJoint::Type::revolute || N.xyz_P_m != Vec3d{0, 0, 0} ||
          N.rpy_P_rad != Vec3d{0, 0, 0})
        break;
      grp.push_back(nj);
    }
    bool group = grp.size() >= 2 && joints[grp.back()].type == UrdfJoint::Type::revolute &&
                 !lumpable(link(joints[grp.back()].child));
    int n_locked = 0;
    for (std::size_t g : grp) n_locked += locked(joints[g].name) ? 1 : 0;
    group = group && (n_locked == 0 || n_locked == static_cast<int>(grp.size()));
    for (std::size_t i = 0; group && i < grp.size(); ++i)
      for (std::size_t k = i + 1; k < grp.size(); ++k)
        if (std::abs(dot(v(joints[grp[i]].axis), v(joints[grp[k]].axis))) > 1e-9) group = false;
    // A Gimbal (3 angles) locks when its middle angle reaches +-90 deg: only where the range keeps it
    // within +-80 deg. A Universal (2 angles) has no such singularity: its two axes stay orthogonal
    // (the second is body-fixed, perpendicular to the first), so its velocity Jacobian always has
    // rank 2, at any angles.
    if (group && n_locked == 0 && grp.size() == 3) {
      const UrdfJoint& mid = joints[grp[1]];
      if (!(mid.lower_rad > -80 * Pi / 180 && mid.upper_rad < 80 * Pi / 180)) group = false;
    }

    if (group) {
      const UrdfLink& C = link(joints[grp.back()].child);
      MassProperties mp = mass_props(C);
      double mass = mp.getMass();
      Vec3 mcom = mass * mp.getMassCenter();
      Inertia I_o = mp.getInertia();
      m.total_mass += C.mass_kg;
      for (std::size_t g = 0; g + 1 < grp.size(); ++g) {  // lump the intermediate links at the joint centre
        const UrdfLink& Vl = link(joints[grp[g]].child);
        const MassProperties vp = mass_props(Vl);
        mass += vp.getMass();
        I_o += vp.getInertia();
        m.total_mass += Vl.mass_kg;
      }
      const Body body = Body::Rigid(MassProperties(mass, mcom / mass, I_o));
      const Vec3 a1 = v(joints[grp[0]].axis), a2 = v(joints[grp[1]].axis);
      const Vec3 a3 = grp.size() == 3 ? v(joints[grp[2]].axis) : cross(a1, a2);
      const double s3 = grp.size() == 3 ? (dot(cross(a1, a2), a3) > 0 ? 1.0 : -1.0) : 1.0;
      Mat33 R;
      for (int i = 0; i < 3; ++i) {
        R(i, 0) = a1[i];
        R(i, 1) = a2[i];
        R(i, 2) = s3 * a3[i];
      }
      const Rotation R_JF(R, true);  // columns orthonormal by construction
      MobilizedBodyIndex idx;
      bool folded_here = false;
      if (n_locked > 0) {
        Transform X_PF = X_PJ;
        for (std::size_t g : grp) X_PF = X_PF * Transform(Rotation(locked_angle(joints[g]), UnitVec3(v(joints[g].axis))), Vec3(0));
        if (on_folded) {
          add_body(C, GroundIndex, false, mass, mcom / mass, parent_link, &X_PF);
          folded_here = true;
          idx = GroundIndex;
        } else {
          idx = MobilizedBody::Weld(parent, X_PF, body, Transform()).getMobilizedBodyIndex();
        }
      } else if (grp.size() == 3) {
        idx = MobilizedBody::Gimbal(parent, X_PJ * Transform(R_JF, Vec3(0)), body, Transform(R_JF, Vec3(0)))
                  .getMobilizedBodyIndex();
      } else {
        idx = MobilizedBody::Universal(parent, X_PJ * Transform(R_JF, Vec3(0)), body, Transform(R_JF, Vec3(0)))
                  .getMobilizedBodyIndex();
      }
      if (!folded_here) add_body(C, idx, false, mass, mcom / mass, parent_link);
      for (std::size_t g = 0; g < grp.size(); ++g)
        add_joint(grp[g], idx, static_cast<int>(g), g == 2 ? s3 : 1.0, n_locked > 0);
      ji = grp.back();
      continue;
    }

    const UrdfLink& L = link(J.child);
    const MassProperties mp = mass_props(L);
    m.total_mass += L.mass_kg;
    const Body body = Body::Rigid(mp);
    MobilizedBodyIndex idx;
    const bool is_locked = J.type == UrdfJoint::Type::fixed || locked(J.name);
    const bool virt = L.name.find("_v") != std::string::npos && L.mass_kg < 0.01 && L.collisions.empty();
    if (is_locked) {
      Transform X_PF = X_PJ;
      if (J.type != UrdfJoint::Type::fixed) X_PF = X_PJ * Transform(Rotation(locked_angle(J), UnitVec3(v(J.axis))), Vec3(0));
      if (on_folded) {
        add_body(L, GroundIndex, virt, mp.getMass(), mp.getMassCenter(), parent_link, &X_PF);
        if (J.type != UrdfJoint::Type::fixed) add_joint(ji, GroundIndex, 0, 1.0, true);
        continue;
      }
      idx = MobilizedBody::Weld(parent, X_PF, body, Transform()).getMobilizedBodyIndex();
    } else {
      // Pin rotates about the common z axis of F and M: align z with the URDF axis.
      const Rotation R_JA(UnitVec3(v(J.axis)), ZAxis);
      idx = MobilizedBody::Pin(parent, X_PJ * Transform(R_JA, Vec3(0)), body, Transform(R_JA, Vec3(0)))
                .getMobilizedBodyIndex();
    }
    add_body(L, idx, virt, mp.getMass(), mp.getMassCenter(), parent_link);
    if (J.type != UrdfJoint::Type::fixed) add_joint(ji, idx, 0, 1.0, is_locked);
  }

  // Patch bodies loaded by this model's gravity and pulse (after the segments: body_shapes index
  // the first bodies by segment).
  for (std::size_t p = 0; p < m.patch_bodies.size(); ++p)
    if (spec.patch_mounts[p].body_loads) m.bodies.push_back({m.patch_bodies[p], nullptr, spec.patch_mounts[p].mass_kg, Vec3(0), false});

  // Collision shapes of the segments (URDF <collision>, cylinders read as capsules).
  for (std::size_t si = 0; si < m.segments.size(); ++si) {
    const UrdfLink& L = link(m.segments[si].name);
    for (const auto& c : L.collisions) {
      BodyShape b;
      b.segment = static_cast<int>(si);
      b.body = static_cast<int>(si);  // segments and bodies are built in the same order
      b.mobod = m.segments[si].mobod;
      b.X_BS = m.segments[si].X_BS * Transform(rpy_rotation(c.rpy_L_rad), v(c.xyz_L_m));
      b.kind = c.shape;
      b.radius_m = c.size_m[0];
      b.half_length_m = c.shape == UrdfCollision::Shape::capsule ? 0.5 * c.size_m[1] : 0.0;
      switch (c.shape) {
        case UrdfCollision::Shape::sphere:
          b.geom = std::make_shared<fcl::Sphered>(c.size_m[0]);
          b.bound_radius_m = c.size_m[0];
          break;
        case UrdfCollision::Shape::capsule:
          b.geom = std::make_shared<fcl::Capsuled>(c.size_m[0], c.size_m[1]);
          b.bound_radius_m = c.size_m[0] + 0.5 * c.size_m[1];
          break;
        case UrdfCollision::Shape::box:
          b.geom = std::make_shared<fcl::Boxd>(c.size_m[0], c.size_m[1], c.size_m[2]);
          b.bound_radius_m = 0.5 * std::sqrt(c.size_m[0] * c.size_m[0] + c.size_m[1] * c.size_m[1] +
                                             c.size_m[2] * c.size_m[2]);
          break;
      }
      m.body_shapes.push_back(b);
    }
  }
  for (const auto& p : spec.interior) {
    PartShape P;
    P.shape = p.shape;
    double bound = 0;
    P.geom = make_part_geom(p, bound);
    P.X_WS = Transform(rpy_rotation(p.rpy_W_rad), v(p.p_W_m));
    P.tf = to_fcl(P.X_WS);
    P.geom->computeLocalAABB();
    if (p.shape == InteriorPart::Shape::box) P.half_W = 0.5 * v(p.size_m);
    else P.half_W = Vec3(p.size_m[0], 0.5 * p.size_m[1], 0);
    for (int i = 0; i < 3; ++i) {
      P.p_WS[i] = P.X_WS.p()[i];
      P.h[i] = P.half_W[i];
      for (int j = 0; j < 3; ++j) P.R_WS[3 * i + j] = P.X_WS.R()[i][j];
    }
    // Axis-aligned bounding box in W (conservative: capsule and cylinder as a core plus a sphere).
    for (int i = 0; i < 3; ++i) {
      const auto& R = P.X_WS.R();
      P.aabb_c[i] = P.p_WS[i];
      switch (p.shape) {
        case InteriorPart::Shape::box:
          P.aabb_h[i] = std::abs(R[i][0]) * P.h[0] + std::abs(R[i][1]) * P.h[1] + std::abs(R[i][2]) * P.h[2];
          break;
        case InteriorPart::Shape::capsule:
        case InteriorPart::Shape::cylinder:
          P.aabb_h[i] = std::abs(R[i][2]) * P.h[1] + P.h[0];
          break;
        case InteriorPart::Shape::sphere:
          P.aabb_h[i] = P.h[0];
          break;
      }
      P.aabb_h[i] = P.aabb_h[i] * (1 + 1e-12) + kCullMargin_m;  // round-off of the sums above
    }
    for (const auto& name : p.bodies)
      if (m.urdf.link_index(name) < 0)
        throw InputError(p.file, p.line, "interior part '" + p.name + "': unknown segment '" + name + "'");
    for (auto& b : m.body_shapes) {
      bool ok = p.bodies.empty();
      for (const auto& name : p.bodies) ok = ok || m.segments[static_cast<std::size_t>(b.segment)].name == name;
      if (ok) b.parts.push_back(static_cast<int>(m.parts.size()));
    }
    m.parts.push_back(std::move(P));
  }

  m.system.realizeTopology();
  // Global q / u indices of the free DOFs (fixed once the model stage is realized: no
  // model-stage options are ever changed).
  const State& s0 = m.system.getDefaultState();
  for (BodyInfo& b : m.bodies) b.mb = &m.matter.getMobilizedBody(b.mobod);  // folded: Ground
  for (const JointInfo& j : m.joints) {
    if (j.locked) continue;
    const MobilizedBody& mb = m.matter.getMobilizedBody(j.mobod);
    m.dofs.push_back({int(mb.getFirstQIndex(s0)) + j.coord, int(mb.getFirstUIndex(s0)) + j.coord, j.sign, j.law,
                      j.applied_torque_Nm});
  }
  // Bodies fixed in W: a chain of Welds down to Ground (parents come first). Their shapes touch the
  // (fixed) interior in a constant way: those contacts are evaluated once, here.
  std::vector<char> fixed(static_cast<std::size_t>(m.matter.getNumBodies()), 0);
  fixed[0] = 1;
  for (MobilizedBodyIndex b(1); b < m.matter.getNumBodies(); ++b) {
    const MobilizedBody& mb = m.matter.getMobilizedBody(b);
    fixed[b] = MobilizedBody::Weld::isInstanceOf(mb) && fixed[mb.getParentMobilizedBody().getMobilizedBodyIndex()];
  }
  for (BodyShape& b : m.body_shapes) b.fixed = fixed[b.mobod] != 0;
  if (!m.parts.empty()) {
    State s = s0;
    m.system.realize(s, Stage::Velocity);
    m.compute_fixed_contacts(s);
  }
}

OccupantModel::~OccupantModel() = default;

const MultibodySystem& OccupantModel::system() const { return impl_->system; }
const SimbodyMatterSubsystem& OccupantModel::matter() const { return impl_->matter; }
const UrdfModel& OccupantModel::urdf() const { return impl_->urdf; }
const OccupantSpec& OccupantModel::spec() const { return impl_->spec; }
const std::vector<Segment>& OccupantModel::segments() const { return impl_->segments; }
const std::vector<JointInfo>& OccupantModel::joints() const { return impl_->joints; }
int OccupantModel::segment_index(const std::string& n) const {
  for (std::size_t i = 0; i < impl_->segments.size(); ++i)
    if (impl_->segments[i].name == n) return static_cast<int>(i);
  return -1;
}
int OccupantModel::joint_index(const std::string& n) const {
  for (std::size_t i = 0; i < impl_->joints.size(); ++i)
    if (impl_->joints[i].name == n) return static_cast<int>(i);
  return -1;
}

State OccupantModel::initial_state(const std::map<std::string, double>& q0) const {
  State s = impl_->system.getDefaultState();
  const auto& root = impl_->matter.getMobilizedBody(impl_->segments[0].mobod);
  if (impl_->spec.root == OccupantSpec::Root::free && impl_->patch_bodies.empty())
    root.setQToFitTransform(s, Transform(rpy_rotation(impl_->spec.root_rpy_W_rad), v(impl_->spec.root_p_W_m)));
  for (const auto& [name, q] : q0) {
    const int j = joint_index(name);
    if (j < 0) throw std::invalid_argument("initial joint angle for unknown joint '" + name + "'");
    const JointInfo& J = impl_->joints[static_cast<std::size_t>(j)];
    if (J.locked) throw std::invalid_argument("initial joint angle for locked joint '" + name + "'");
    impl_->matter.getMobilizedBody(J.mobod).setOneQ(s, MobilizerQIndex(J.coord), J.sign * q);
  }
  impl_->system.realize(s, Stage::Velocity);
  return s;
}

double OccupantModel::joint_angle_rad(const State& s, int j) const {
  const JointInfo& J = impl_->joints[static_cast<std::size_t>(j)];
  if (J.locked) {
    const auto it = impl_->spec.locked_angles_rad.find(J.name);
    return it == impl_->spec.locked_angles_rad.end() ? 0.0 : it->second;
  }
  return J.sign * impl_->matter.getMobilizedBody(J.mobod).getOneQ(s, MobilizerQIndex(J.coord));
}
double OccupantModel::joint_rate_radps(const State& s, int j) const {
  const JointInfo& J = impl_->joints[static_cast<std::size_t>(j)];
  return J.locked ? 0.0 : J.sign * impl_->matter.getMobilizedBody(J.mobod).getOneU(s, MobilizerUIndex(J.coord));
}
double OccupantModel::total_mass_kg() const { return impl_->total_mass; }
Vec3 OccupantModel::com_W_m(const State& s) const {
  const Impl& m = *impl_;
  if (m.folded_mass == 0) return m.matter.calcSystemMassCenterLocationInGround(s);
  const double M = m.matter.getNumBodies() > 1 ? m.matter.calcSystemMass(s) : 0.0;  // the bodies that move
  const Vec3 mc = M > 0 ? M * m.matter.calcSystemMassCenterLocationInGround(s) : Vec3(0);
  return (mc + m.folded_mc) / (M + m.folded_mass);
}
Transform OccupantModel::segment_pose_W(const State& s, int i) const {
  const Segment& seg = impl_->segments.at(static_cast<std::size_t>(i));
  return seg.folded ? seg.X_BS : impl_->matter.getMobilizedBody(seg.mobod).getBodyTransform(s);
}
SpatialVec OccupantModel::segment_reaction_W(const State& s, int i) const {
  const Impl& m = *impl_;
  const Segment& seg = m.segments.at(static_cast<std::size_t>(i));
  if (!seg.folded) return m.matter.getMobilizedBody(seg.mobod).findMobilizerReactionOnBodyAtMInGround(s);
  // Static balance of the folded segment (at rest in W): R = sum of the child loads (shifted to this
  // origin) - the applied forces (gravity and pulse at the centre of mass, fixed contacts).
  const Vec3 o = seg.X_BS.p();
  SpatialVec R(Vec3(0), Vec3(0));
  for (std::size_t c = 0; c < m.segments.size(); ++c) {
    if (m.seg_parent[c] != i) continue;
    const SpatialVec Rc = segment_reaction_W(s, static_cast<int>(c));
    const Vec3 pc = segment_pose_W(s, static_cast<int>(c)).p();
    R[0] += Rc[0] + cross(pc - o, Rc[1]);
    R[1] += Rc[1];
  }
  const BodyInfo& b = m.bodies[static_cast<std::size_t>(i)];
  const Vec3 f = b.mass_kg * (v(m.spec.gravity_W_mps2) - v(m.spec.pulse.a_base_W_mps2(s.getTime())));
  R[0] -= cross(b.com_B - o, f);
  R[1] -= f;
  for (const ContactRecord& r : m.fixed_recs) {
    if (r.segment != i) continue;
    const Vec3 F = v(r.force_W_N);
    R[0] -= cross(v(r.point_W_m) - o, F);
    R[1] -= F;
  }
  return R;
}
double OccupantModel::mechanical_energy_J(const State& s) const {
  return impl_->system.calcKineticEnergy(s) + impl_->system.calcPotentialEnergy(s);
}
std::vector<ContactRecord> OccupantModel::contacts(const State& s) const {
  std::vector<ContactRecord> out;
  std::vector<Transform> X;
  impl_->body_transforms(s, X);
  impl_->contacts(s, X, out);
  return out;
}
const std::vector<MobilizedBodyIndex>& OccupantModel::patch_bodies() const { return impl_->patch_bodies; }
const std::vector<std::string>& OccupantModel::dropped_links() const { return impl_->dropped; }
Transform OccupantModel::link_pose0_W(const std::string& link) const {
  const auto it = impl_->X_W_link0.find(link);
  if (it == impl_->X_W_link0.end()) throw std::invalid_argument("the URDF '" + impl_->spec.urdf_path + "' has no link '" + link + "'");
  return it->second;
}
Vec3 OccupantModel::joint_point0_W_m(const std::string& joint) const {
  const int j = impl_->urdf.joint_index(joint);
  if (j < 0) throw std::invalid_argument("the URDF '" + impl_->spec.urdf_path + "' has no joint '" + joint + "'");
  const UrdfJoint& J = impl_->urdf.joints[static_cast<std::size_t>(j)];
  return impl_->X_W_link0.at(J.parent) * v(J.xyz_P_m);
}
MultibodySystem& OccupantModel::upd_system() { return impl_->system; }
SimbodyMatterSubsystem& OccupantModel::upd_matter() { return impl_->matter; }
GeneralForceSubsystem& OccupantModel::upd_forces() {
  // Created on first use (the coupling adds its force elements there and re-realizes the topology):
  // an empty GeneralForceSubsystem would still cost its per-evaluation task set-up.
  if (!impl_->general_forces) impl_->general_forces = std::make_unique<GeneralForceSubsystem>(impl_->system);
  return *impl_->general_forces;
}
Vec3d OccupantModel::a_base_W_mps2(double t) const { return impl_->spec.pulse.a_base_W_mps2(t); }

}  // namespace occusim::multibody
