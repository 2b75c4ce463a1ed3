#include "occusim/multibody/outputs.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>

namespace occusim::multibody {

using namespace SimTK;

namespace {
Vec3d d3(const Vec3& a) { return {a[0], a[1], a[2]}; }
constexpr double nan = std::numeric_limits<double>::quiet_NaN();

// Load on `segment` from its mobilizer, in the segment frame. tension_sign: +1 when the segment
// lies along -z from its joint (limbs), -1 when along +z (neck, head).
SectionLoad section(const OccupantModel& m, const State& s, const char* segment, double tension_sign) {
  SectionLoad L;
  const int i = m.segment_index(segment);
  if (i < 0) {
    L.force_N = L.moment_Nm = {nan, nan, nan};
    L.axial_tension_N = nan;
    return L;
  }
  const SpatialVec r = m.segment_reaction_W(s, i);
  const Rotation R_GB = m.segment_pose_W(s, i).R();
  L.moment_Nm = d3(~R_GB * r[0]);
  L.force_N = d3(~R_GB * r[1]);
  L.axial_tension_N = tension_sign * L.force_N[2];
  return L;
}
Rotation rpy_rot(const Vec3d& a) { return Rotation(a[2], ZAxis) * Rotation(a[1], YAxis) * Rotation(a[0], XAxis); }
Vec3 v3(const Vec3d& a) { return Vec3(a[0], a[1], a[2]); }
}  // namespace

SectionLoad cut_section_load(const OccupantModel& m, const State& s, const std::string& segment,
                             const std::string& distal_child, double f) {
  SectionLoad L;
  L.force_N = L.moment_Nm = {nan, nan, nan};
  L.axial_tension_N = nan;
  const int is = m.segment_index(segment), ic = m.segment_index(distal_child);
  const UrdfModel& u = m.urdf();
  const int jl = u.link_index(segment);
  int jd = -1;
  for (std::size_t j = 0; j < u.joints.size(); ++j)
    if (u.joints[j].parent == segment && u.joints[j].child == distal_child) jd = static_cast<int>(j);
  if (is < 0 || ic < 0 || jl < 0 || jd < 0) return L;
  const UrdfLink& link = u.links[static_cast<std::size_t>(jl)];
  const Vec3 D_B = v3(u.joints[static_cast<std::size_t>(jd)].xyz_P_m);  // distal joint centre
  const double len2 = D_B.normSqr();
  if (!(len2 > 0)) return L;
  // Mass of the part distal to the cut from the linear density that reproduces the CoM.
  const Vec3 com = v3(link.com_L_m);
  const double c = std::clamp(dot(com, D_B) / len2, 1.0 / 3, 2.0 / 3);
  const double a = 4 - 6 * c, b = 12 * (c - 0.5);
  const double mu = a * (1 - f) + b * (1 - f * f) / 2;
  const double s_P = (a * (1 - f * f) / 2 + b * (1 - f * f * f) / 3) / mu;
  const double m_P = mu * link.mass_kg;
  const Vec3 r_P_B = s_P * D_B + (com - (dot(com, D_B) / len2) * D_B);
  const Vec3 C_B = f * D_B;
  const auto& I = link.inertia_kgm2;
  const Rotation R_LI = rpy_rot(link.inertial_rpy_rad);
  const Inertia I_cm = Inertia(Vec3(I[0], I[1], I[2]), Vec3(I[3], I[4], I[5])).reexpress(~R_LI);  // in B
  const Mat33 I_P_B = mu * (1 - f) * (1 - f) * I_cm.toMat33();

  const Segment& seg = m.segments()[static_cast<std::size_t>(is)];
  const MobilizedBody& mb = m.matter().getMobilizedBody(seg.mobod);
  const Transform X = m.segment_pose_W(s, is);
  const Rotation& R = X.R();
  // A segment folded into Ground is at rest.
  const Vec3 w = seg.folded ? Vec3(0) : mb.getBodyAngularVelocity(s), alpha = seg.folded ? Vec3(0) : mb.getBodyAngularAcceleration(s);
  const Vec3 a_P = seg.folded ? Vec3(0) : mb.findStationAccelerationInGround(s, r_P_B);
  const Vec3d ab = m.a_base_W_mps2(s.getTime());
  const Vec3 g_eff = v3(m.spec().gravity_W_mps2) - v3(ab);
  const SpatialVec R_D = m.segment_reaction_W(s, ic);  // on the distal body, at D
  const Vec3 C = X * C_B, r_P = X * r_P_B, r_D = m.segment_pose_W(s, ic).p();
  const Mat33 I_P = R.asMat33() * I_P_B * (~R).asMat33();
  Vec3 F = m_P * (a_P - g_eff) + R_D[1];
  Vec3 M = I_P * alpha + cross(w, I_P * w) + cross(r_P - C, m_P * (a_P - g_eff)) + cross(r_D - C, R_D[1]) + R_D[0];
  for (const auto& rec : m.contacts(s)) {
    if (rec.segment != is) continue;
    const Vec3 p = v3(rec.point_W_m), Fc = v3(rec.force_W_N);
    if (dot(X.shiftBaseStationToFrame(p), D_B) / len2 <= f) continue;  // proximal to the cut
    F -= Fc;
    M -= cross(p - C, Fc);
  }
  L.force_N = d3(~R * F);
  L.moment_Nm = d3(~R * M);
  L.axial_tension_N = -dot(~R * F, D_B) / std::sqrt(len2);  // pulling the distal part proximally
  return L;
}

Channels compute_channels(const OccupantModel& m, const State& s) {
  m.system().realize(s, Stage::Acceleration);
  Channels c;
  c.time_s = s.getTime();
  const int h = m.segment_index("head");
  if (h >= 0) {
    const Segment& seg = m.segments()[static_cast<std::size_t>(h)];
    const MobilizedBody& mb = m.matter().getMobilizedBody(seg.mobod);
    const Vec3d ab = m.a_base_W_mps2(s.getTime());
    const Vec3 a_rel = seg.folded ? Vec3(0) : mb.findStationAccelerationInGround(s, mb.getBodyMassCenterStation(s));
    const Vec3 a_W = a_rel + Vec3(ab[0], ab[1], ab[2]);
    const Rotation R = m.segment_pose_W(s, h).R();
    c.head_a_H_mps2 = d3(~R * a_W);
    c.head_w_H_radps = d3(seg.folded ? Vec3(0) : ~R * mb.getBodyAngularVelocity(s));
  } else {
    c.head_a_H_mps2 = c.head_w_H_radps = {nan, nan, nan};
  }
  c.upper_neck = section(m, s, "head", -1);
  c.lower_neck = section(m, s, "neck_lower", -1);
  c.femur_l = section(m, s, "thigh_l", +1);
  c.femur_r = section(m, s, "thigh_r", +1);
  c.tibia_l = section(m, s, "shank_l", +1);
  c.tibia_r = section(m, s, "shank_r", +1);
  c.femur_mid_l = cut_section_load(m, s, "thigh_l", "shank_l", kFemurCellFraction);
  c.femur_mid_r = cut_section_load(m, s, "thigh_r", "shank_r", kFemurCellFraction);
  c.tibia_upper_l = cut_section_load(m, s, "shank_l", "foot_l", kTibiaUpperCellFraction);
  c.tibia_upper_r = cut_section_load(m, s, "shank_r", "foot_r", kTibiaUpperCellFraction);
  c.tibia_lower_l = cut_section_load(m, s, "shank_l", "foot_l", kTibiaLowerCellFraction);
  c.tibia_lower_r = cut_section_load(m, s, "shank_r", "foot_r", kTibiaLowerCellFraction);
  return c;
}

OutputWriter::OutputWriter(const OccupantModel& m, const std::string& dir, bool load_cells) : model_(m), load_cells_(load_cells) {
  std::filesystem::create_directories(dir);
  channels_.open(dir + "/channels.csv");
  poses_.open(dir + "/poses.csv");
  joints_.open(dir + "/joints.csv");
  contacts_.open(dir + "/contacts.csv");
  if (!channels_ || !poses_ || !joints_ || !contacts_)
    throw std::runtime_error("OutputWriter: cannot write into " + dir);
  for (auto* f : {&channels_, &poses_, &joints_, &contacts_}) f->precision(9);
  channels_ << "time_s,head_ax_H_mps2,head_ay_H_mps2,head_az_H_mps2,head_wx_H_radps,head_wy_H_radps,head_wz_H_radps";
  const std::size_t n_sections = load_cells_ ? 12 : 6;
  static const char* const names[12] = {"upper_neck", "lower_neck", "femur_l", "femur_r", "tibia_l", "tibia_r", "femur_mid_l",
                                        "femur_mid_r", "tibia_upper_l", "tibia_upper_r", "tibia_lower_l", "tibia_lower_r"};
  for (std::size_t k = 0; k < n_sections; ++k) {
    const char* n = names[k];
    channels_ << "," << n << "_fx_N," << n << "_fy_N," << n << "_fz_N," << n << "_mx_Nm," << n << "_my_Nm," << n
              << "_mz_Nm," << n << "_tension_N";
  }
  channels_ << "\n";
  poses_ << "time_s";
  for (const auto& seg : m.segments())
    if (!seg.is_virtual)
      for (const char* k : {"x_W_m", "y_W_m", "z_W_m", "qw", "qx", "qy", "qz"}) poses_ << "," << seg.name << "_" << k;
  poses_ << "\n";
  joints_ << "time_s";
  for (const auto& j : m.joints()) joints_ << "," << j.name << "_rad," << j.name << "_on_stop";
  joints_ << "\n";
  contacts_ << "time_s,part,segment,px_W_m,py_W_m,pz_W_m,fx_W_N,fy_W_N,fz_W_N,normal_force_N,penetration_m\n";
}

void OutputWriter::record(const State& s) { record(s, compute_channels(model_, s), s.getTime()); }

void OutputWriter::record(const State& s, const Channels& c, double t) {
  channels_ << t;
  for (const auto& v : {c.head_a_H_mps2, c.head_w_H_radps})
    for (double x : v) channels_ << "," << x;
  const SectionLoad* const sections[12] = {&c.upper_neck,  &c.lower_neck,  &c.femur_l,       &c.femur_r,
                                           &c.tibia_l,     &c.tibia_r,     &c.femur_mid_l,   &c.femur_mid_r,
                                           &c.tibia_upper_l, &c.tibia_upper_r, &c.tibia_lower_l, &c.tibia_lower_r};
  for (std::size_t k = 0; k < (load_cells_ ? 12u : 6u); ++k) {
    const SectionLoad* L = sections[k];
    for (double x : L->force_N) channels_ << "," << x;
    for (double x : L->moment_Nm) channels_ << "," << x;
    channels_ << "," << L->axial_tension_N;
  }
  channels_ << "\n";
  poses_ << t;
  for (std::size_t i = 0; i < model_.segments().size(); ++i) {
    if (model_.segments()[i].is_virtual) continue;
    const Transform X = model_.segment_pose_W(s, static_cast<int>(i));
    const Quaternion q = X.R().convertRotationToQuaternion();
    poses_ << "," << X.p()[0] << "," << X.p()[1] << "," << X.p()[2] << "," << q[0] << "," << q[1] << "," << q[2]
           << "," << q[3];
  }
  poses_ << "\n";
  joints_ << t;
  for (std::size_t j = 0; j < model_.joints().size(); ++j) {
    const double q = model_.joint_angle_rad(s, static_cast<int>(j));
    joints_ << "," << q << "," << joint_on_stop(model_.joints()[j].law, q);
  }
  joints_ << "\n";
  for (const auto& r : model_.contacts(s)) {
    contacts_ << t << "," << model_.spec().interior[static_cast<std::size_t>(r.part)].name << ","
              << model_.segments()[static_cast<std::size_t>(r.segment)].name;
    for (const auto& v : {r.point_W_m, r.force_W_N})
      for (double x : v) contacts_ << "," << x;
    contacts_ << "," << r.normal_force_N << "," << r.penetration_m << "\n";
  }
}

}  // namespace occusim::multibody
