// Hybrid occupant scenarios: reader and driver (hybrid_job.hpp, docs/input-format.md).
#include "hybrid_job.hpp"

#include <fmt/core.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>

#include "occusim/fe/error.hpp"
#include "occusim/fe/output.hpp"
#include "occusim/models/anatomy.hpp"
#include "occusim/multibody/error.hpp"
#include "occusim/multibody/joint_resistance.hpp"
#include "occusim/multibody/outputs.hpp"
#include "occusim/multibody/scenario_yaml.hpp"
#include "occusim/multibody/urdf.hpp"

namespace occusim::app {

namespace {

constexpr double kDeg = M_PI / 180;

using Reader = multibody::YamlReader;

std::string models_dir() {
  const std::string a = models::default_anatomy_path();
  const auto k = a.find_last_of('/');
  return k == std::string::npos ? std::string(".") : a.substr(0, k);
}

}  // namespace

HybridScenario read_hybrid_scenario(const std::string& file) {
  const Reader r{file};
  const YAML::Node root = r.load();
  r.keys(root, "hybrid scenario", {"title", "model", "posture_deg", "passive_neutral", "gravity_mps2", "pulse",
                                   "contact_defaults", "interior", "torso_contact", "settling", "controls"});
  HybridScenario sc;
  sc.file = file;
  coupling::HybridOccupantSpec& spec = sc.spec;
  if (root["title"]) sc.title = r.str(root["title"], "title");
  if (!root["model"] || !root["model"]["hybrid"]) r.fail(root, "missing key 'model: {hybrid: ...}'");
  r.keys(root["model"], "model", {"hybrid"});
  const YAML::Node hy = root["model"]["hybrid"];
  r.keys(hy, "model: hybrid",
         {"element_size_mm", "organ_interfaces", "min_sliding_interior", "organ_contact", "anatomy", "urdf", "joint_limits"});
  if (!hy["element_size_mm"]) r.fail(hy, "model: hybrid: missing key 'element_size_mm' (20, 10 or 5)");
  const double h_mm = r.num(hy["element_size_mm"], "model: hybrid: element_size_mm");
  if (h_mm != 20 && h_mm != 10 && h_mm != 5)
    r.fail(hy["element_size_mm"], "model: hybrid: element_size_mm must be 20, 10 or 5 (the torso mesh sizes), not " +
                                      hy["element_size_mm"].as<std::string>());
  spec.element_size_m = h_mm * 1e-3;
  if (const YAML::Node oi = hy["organ_interfaces"]) {
    const std::string v = oi.as<std::string>();
    if (v == "shared") spec.mesh.organ_interfaces = models::MeshOptions::OrganInterfaces::Shared;
    else if (v != "sliding") r.fail(oi, "model: hybrid: organ_interfaces must be 'sliding' or 'shared', not '" + v + "'");
  }
  if (const YAML::Node n = hy["min_sliding_interior"]) {
    spec.mesh.min_sliding_interior = r.nonneg(n, "model: hybrid: min_sliding_interior");
    if (spec.mesh.min_sliding_interior > 1) r.fail(n, "model: hybrid: min_sliding_interior must be in [0, 1]");
  }
  if (const YAML::Node oc = hy["organ_contact"]) {
    r.keys(oc, "model: hybrid: organ_contact", {"soft_scale", "damping_ratio"});
    if (oc["soft_scale"]) {
      spec.mesh.organ_soft_scale = r.nonneg(oc["soft_scale"], "model: hybrid: organ_contact: soft_scale");
      if (spec.mesh.organ_soft_scale > 0.125) r.fail(oc["soft_scale"], "model: hybrid: organ_contact: soft_scale must be in [0, 0.125]");
    }
    if (oc["damping_ratio"]) {
      spec.mesh.organ_damping_ratio = r.nonneg(oc["damping_ratio"], "model: hybrid: organ_contact: damping_ratio");
      if (spec.mesh.organ_damping_ratio > 1) r.fail(oc["damping_ratio"], "model: hybrid: organ_contact: damping_ratio must be in [0, 1]");
    }
  }
  if (hy["anatomy"]) spec.anatomy_path = r.path(hy["anatomy"], "model: hybrid: anatomy");
  if (hy["urdf"]) spec.urdf_path = r.path(hy["urdf"], "model: hybrid: urdf");
  if (hy["joint_limits"]) spec.limits_path = r.path(hy["joint_limits"], "model: hybrid: joint_limits");
  for (const auto& p : {spec.anatomy_path, spec.urdf_path, spec.limits_path})
    if (!p.empty() && !std::filesystem::exists(p)) r.fail(hy, "model: hybrid: file '" + p + "' does not exist");
  const std::string urdf_path = spec.urdf_path.empty() ? models_dir() + "/am50_occupant.urdf" : spec.urdf_path;
  const multibody::UrdfModel urdf = multibody::read_urdf(urdf_path);
  if (const YAML::Node n = root["posture_deg"]) {
    if (!n.IsMap()) r.fail(n, "posture_deg must be a map joint: angle");
    for (const auto& kv : n) {
      const std::string j = kv.first.as<std::string>();
      if (urdf.joint_index(j) < 0) r.fail(kv.first, "posture_deg: unknown joint '" + j + "'");
      sc.posture_rad[j] = r.num(kv.second, "posture_deg: " + j) * kDeg;
    }
  }
  const std::string neutral = root["passive_neutral"] ? r.str(root["passive_neutral"], "passive_neutral") : "zero";
  if (neutral == "posture") spec.occupant.neutral_rad = sc.posture_rad;
  else if (neutral != "zero") r.fail(root["passive_neutral"], "passive_neutral must be 'posture' or 'zero'");
  if (root["gravity_mps2"]) {
    const multibody::Vec3d g = r.vec3(root["gravity_mps2"], "gravity_mps2");
    spec.gravity_W_mps2 = {g[0], g[1], g[2]};
  }
  if (const YAML::Node n = root["pulse"]) {
    const multibody::PulseKeys pk = multibody::read_pulse_keys(r, n);
    try {  // the multibody reader validates the file (format, columns, increasing times)
      sc.pulse = multibody::VehiclePulse::read_csv(pk.csv, pk.x_column, pk.y_column, pk.x_scale, pk.y_scale, pk.axis);
    } catch (const multibody::InputError& e) {
      r.fail(n, std::string("pulse: ") + e.what());
    }
    spec.pulse_t_s = sc.pulse.times_s();  // the same breakpoints for the FE table
    spec.pulse_a_mps2 = sc.pulse.accel_mps2();
    spec.pulse_axis_W = {pk.axis[0], pk.axis[1], pk.axis[2]};
    if (!spec.pulse_a_mps2.empty() && spec.pulse_a_mps2.front() != 0)
      r.fail(n, "pulse: the pulse must start at zero acceleration (it starts after the settling)");
  }
  spec.occupant.interior = multibody::read_interior(r, root, urdf);
  if (const YAML::Node n = root["torso_contact"]) {
    r.keys(n, "torso_contact", {"penalty_scale", "damping_ratio"});
    if (n["penalty_scale"]) spec.torso_contact.penalty_scale = r.positive(n["penalty_scale"], "torso_contact: penalty_scale");
    if (n["damping_ratio"]) spec.torso_contact.damping_ratio = r.nonneg(n["damping_ratio"], "torso_contact: damping_ratio");
  }
  coupling::SettleOptions& so = sc.settle;
  so.max_time_s = 0.1;
  if (const YAML::Node n = root["settling"]) {
    r.keys(n, "settling", {"time_s", "damping_per_s", "kinetic_reset_fraction", "rest_ke_fraction", "rest_speed_mps",
                           "rest_check_s", "rest_checks"});
    if (n["time_s"]) so.max_time_s = r.nonneg(n["time_s"], "settling: time_s");
    if (n["damping_per_s"]) so.damping_per_s = r.nonneg(n["damping_per_s"], "settling: damping_per_s");
    if (n["kinetic_reset_fraction"]) {
      so.kinetic_reset_fraction = r.nonneg(n["kinetic_reset_fraction"], "settling: kinetic_reset_fraction");
      if (so.kinetic_reset_fraction >= 1)
        r.fail(n["kinetic_reset_fraction"], "settling: kinetic_reset_fraction must be < 1 (0: off)");
    }
    if (n["rest_ke_fraction"]) so.rest_ke_fraction = r.positive(n["rest_ke_fraction"], "settling: rest_ke_fraction");
    if (n["rest_speed_mps"]) so.rest_speed_mps = r.positive(n["rest_speed_mps"], "settling: rest_speed_mps");
    if (n["rest_check_s"]) so.rest_check_s = r.positive(n["rest_check_s"], "settling: rest_check_s");
    if (n["rest_checks"]) so.rest_checks = int(r.positive(n["rest_checks"], "settling: rest_checks"));
  }
  if (const YAML::Node c = root["controls"]) {
    r.keys(c, "controls", {"end_time_s", "output_interval_s", "field_interval_s"});
    if (c["end_time_s"]) sc.end_time_s = r.positive(c["end_time_s"], "controls: end_time_s");
    if (c["output_interval_s"]) sc.output_interval_s = r.positive(c["output_interval_s"], "controls: output_interval_s");
    if (c["field_interval_s"]) sc.field_interval_s = r.nonneg(c["field_interval_s"], "controls: field_interval_s");
  }
  return sc;
}

namespace {

// channels.csv (the six joint sections; head acceleration inertial), poses.csv, joints.csv,
// contacts.csv of the limbs, rows at pulse time (hybrid_job.hpp).
class LimbOutputs {
 public:
  LimbOutputs(const multibody::OccupantModel& m, const std::string& dir) : m_(m), w_(m, dir, false) {}
  // t: pulse time; a_base: the vehicle acceleration then (W). Returns the channels written.
  multibody::Channels record(const SimTK::State& state, double t, const multibody::Vec3d& a_base) {
    SimTK::State s = state;  // realized to Acceleration on a copy
    multibody::Channels c = multibody::compute_channels(m_, s);
    const int h = m_.segment_index("head");
    if (h >= 0) {  // inertial head acceleration: the hybrid's multibody model has no pulse of its own
      const SimTK::Rotation& R = m_.matter().getMobilizedBody(m_.segments()[size_t(h)].mobod).getBodyRotation(s);
      const SimTK::Vec3 d = ~R * SimTK::Vec3(a_base[0], a_base[1], a_base[2]);
      for (int k = 0; k < 3; ++k) c.head_a_H_mps2[size_t(k)] += d[k];
    }
    w_.record(s, c, t);
    return c;
  }

 private:
  const multibody::OccupantModel& m_;
  multibody::OutputWriter w_;
};

// Runs f with s.fe.t shifted to the pulse time (outputs label rows with s.fe.t).
template <class F>
void at_pulse_time(coupling::HybridState& s, double t0, F&& f) {
  const double t = s.fe.t;
  s.fe.t = t - t0;
  f();
  s.fe.t = t;
}

}  // namespace

int run_hybrid_job(const HybridScenario& sc, const HybridJobOptions& opt) {
  const auto w0 = std::chrono::steady_clock::now();
  auto wall = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count(); };
  const double T_s = sc.settle.max_time_s;
  coupling::HybridOccupantSpec spec = sc.spec;
  spec.pulse_start_s = T_s;
  spec.end_time_s = T_s + sc.end_time_s;
  std::unique_ptr<coupling::HybridOccupant> hp;
  try {
    hp = std::make_unique<coupling::HybridOccupant>(spec);
  } catch (const coupling::InputError& e) {
    fmt::print(stderr, "error: {}: {}\n", sc.file, e.what());
    return 2;
  } catch (const std::invalid_argument& e) {
    fmt::print(stderr, "error: {}: {}\n", sc.file, e.what());
    return 2;
  }
  coupling::HybridOccupant& h = *hp;
  std::filesystem::create_directories(opt.output_dir);
  coupling::HybridSolver solver(h.hybrid(), opt.threads);
  coupling::HybridState s;
  try {
    s = solver.initial_state(h.initial_mb_state(sc.posture_rad));
  } catch (const std::exception& e) {
    fmt::print(stderr, "error: {}: initial state: {}\n", sc.file, e.what());
    return 2;
  }
  const double M = h.total_mass_kg();
  const double g = std::sqrt(spec.gravity_W_mps2[0] * spec.gravity_W_mps2[0] + spec.gravity_W_mps2[1] * spec.gravity_W_mps2[1] +
                             spec.gravity_W_mps2[2] * spec.gravity_W_mps2[2]);
  const double weight = M * g;
  if (!opt.quiet)
    fmt::print("hybrid scenario {}: {:.0f} mm torso ({} nodes, {} hexes), {} Simbody bodies, mass {:.3f} kg; FE dt {:.3g} us; "
               "{} FE interior bodies; settling {} s, pulse {} s -> {}\n",
               sc.file, 1e3 * spec.element_size_m, h.fe().num_nodes(), h.fe().num_elements(),
               h.occupant().matter().getNumBodies(), M, 1e6 * s.fe.dt, h.fe().analytic_bodies.size(), T_s, sc.end_time_s,
               opt.output_dir);

  // Settling.
  std::ofstream st(opt.output_dir + "/settle.csv");
  if (!st) {
    fmt::print(stderr, "error: cannot write {}/settle.csv\n", opt.output_dir);
    return 2;
  }
  st.precision(9);
  st << "time_s,kinetic_J,rest_speed_mps,max_speed_mps,seat_fe_fz_N,seat_mb_fz_N,seat_fz_over_weight,fe_penetration_m,"
        "mb_penetration_m,damping\n";
  double next_row = 0;
  coupling::SeatReaction last_r;
  auto settle_row = [&](const coupling::HybridState& x, bool damping) {
    if (x.fe.t < next_row * (1 - 1e-12)) return;
    next_row += sc.output_interval_s;
    last_r = h.seat_reaction(x);
    st << x.fe.t - T_s << "," << h.kinetic_J(x) << "," << h.rest_speed_mps(x) << "," << h.max_speed_mps(x) << ","
       << last_r.fe_force_N[2] << "," << last_r.mb_force_N[2] << ","
       << (weight > 0 ? (last_r.fe_force_N[2] + last_r.mb_force_N[2]) / weight : 0.0) << "," << last_r.fe_penetration_m << ","
       << last_r.mb_penetration_m << "," << (damping ? 1 : 0) << "\n";
  };
  settle_row(s, true);
  fe::OutputWriter fe_out(h.fe(), opt.output_dir);
  coupling::SettleResult res;
  try {
    res = h.settle(solver, s, sc.settle, settle_row);
    while (s.fe.t < T_s * (1 - 1e-12)) {  // undamped until the pulse starts
      solver.step(s);
      settle_row(s, false);
    }
  } catch (const fe::SimulationError& e) {
    at_pulse_time(s, T_s, [&] { fe_out.write_failure(h.fe(), s.fe, e.what()); });
    fmt::print(stderr, "error: during the settling: {}\n", e.what());
    return 1;
  }
  const coupling::SeatReaction r0 = h.seat_reaction(s);
  const double fz0 = r0.fe_force_N[2] + r0.mb_force_N[2];
  const std::string rest_msg =
      res.at_rest ? fmt::format("at rest at t = {:.1f} ms ({} kinetic-damping resets)", 1e3 * res.t_rest_s, res.kinetic_resets)
                  : fmt::format("NOT at rest after {:.1f} ms (rest speed {:.4f} m/s, kinetic energy {:.3e} J of peak {:.3e} J)",
                                1e3 * res.t_rest_s, res.rest_speed_mps, res.kinetic_J, res.peak_kinetic_J);
  if (!opt.quiet || !res.at_rest)
    fmt::print("settling: {}; at the pulse start: seat reaction {:.1f} N = {:.3f} x weight {:.1f} N (FE seat {:.1f} N, "
               "multibody {:.1f} N), penetration FE {:.2f} mm, multibody {:.2f} mm; {:.1f} s wall\n",
               rest_msg, fz0, fz0 / weight, weight, r0.fe_force_N[2], r0.mb_force_N[2], 1e3 * r0.fe_penetration_m,
               1e3 * r0.mb_penetration_m, wall());
  if (!res.at_rest && T_s > 0) fmt::print(stderr, "warning: the occupant was not at rest when the pulse started\n");

  // Pulse phase.
  LimbOutputs limbs(h.occupant(), opt.output_dir);
  coupling::InterfaceCsv ifc(h.hybrid(), opt.output_dir + "/interfaces.csv");
  double peak_head_g = 0, peak_head_t = 0, peak_neck_tension = 0, peak_neck_compression = 0, peak_if = 0;
  std::string peak_if_name;
  auto record = [&] {
    const double tp = s.fe.t - T_s;
    const multibody::Channels c = limbs.record(s.mb, tp, sc.pulse.a_base_W_mps2(tp));
    const auto& a = c.head_a_H_mps2;
    const double ag = std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]) / 9.80665;
    if (ag > peak_head_g) { peak_head_g = ag; peak_head_t = tp; }
    peak_neck_tension = std::max(peak_neck_tension, c.upper_neck.axial_tension_N);
    peak_neck_compression = std::min(peak_neck_compression, c.upper_neck.axial_tension_N);
    for (size_t k = 0; k < s.interface.size(); ++k) {
      const auto& f = s.interface[k].force_N;
      const double fm = std::sqrt(f[0] * f[0] + f[1] * f[1] + f[2] * f[2]);
      if (fm > peak_if) { peak_if = fm; peak_if_name = h.hybrid().interfaces()[k].name; }
    }
    at_pulse_time(s, T_s, [&] { ifc.write(s); fe_out.write_history_row(h.fe(), s.fe); });
  };
  record();
  at_pulse_time(s, T_s, [&] { fe_out.write_field(h.fe(), s.fe); });
  double next_out = T_s + sc.output_interval_s;
  double next_field = sc.field_interval_s > 0 ? T_s + sc.field_interval_s : 1e300;
  const double t_end = T_s + sc.end_time_s;
  const double progress_dt = sc.end_time_s / 10;
  double next_progress = T_s + progress_dt;
  const auto wp = std::chrono::steady_clock::now();
  const int64_t c0 = s.fe.cycle;
  try {
    while (s.fe.t < t_end * (1 - 1e-12)) {
      solver.step(s);
      const bool last = s.fe.t >= t_end * (1 - 1e-12);
      if (s.fe.t >= next_out * (1 - 1e-12) || last) {
        record();
        while (next_out <= s.fe.t * (1 + 1e-12)) next_out += sc.output_interval_s;
      }
      if (s.fe.t >= next_field * (1 - 1e-12) || last) {
        at_pulse_time(s, T_s, [&] { fe_out.write_field(h.fe(), s.fe); });
        while (next_field <= s.fe.t * (1 + 1e-12)) next_field += sc.field_interval_s;
      }
      if (!opt.quiet && s.fe.t >= next_progress) {
        next_progress += progress_dt;
        fmt::print("t = {:.2f} ms  cycle {}  head {:.1f} g  FE KE {:.4g} J  limbs KE {:.4g} J  balance {:+.2e}\n",
                   1e3 * (s.fe.t - T_s), s.fe.cycle, peak_head_g, s.fe.energy.kinetic, s.energy.mb_kinetic,
                   s.energy.balance_error);
      }
    }
  } catch (const fe::SimulationError& e) {
    at_pulse_time(s, T_s, [&] { fe_out.write_failure(h.fe(), s.fe, e.what()); });
    fmt::print(stderr, "error: {}\nlast good state (pulse time {:.6e} s) written to {}/last_good.vtu\n", e.what(),
               s.fe.t - T_s, opt.output_dir);
    return 1;
  }
  const double wall_pulse = std::chrono::duration<double>(std::chrono::steady_clock::now() - wp).count();
  const coupling::SeatReaction r1 = h.seat_reaction(s);
  const std::string summary = fmt::format(
      "hybrid scenario: {}\n"
      "model: {:.0f} mm torso, {} FE nodes, {} hexahedra, {} Simbody bodies, mass {:.4f} kg (weight {:.2f} N)\n"
      "settling: {} s; {}; steps {}; damping removed {:.4g} J\n"
      "seat reaction at the pulse start: {:.2f} N = {:.4f} x weight (FE seat {:.2f} N, multibody {:.2f} N); "
      "penetration FE {:.3f} mm, multibody {:.3f} mm\n"
      "pulse phase: {:.4g} ms in {} cycles, {:.1f} s wall ({:.3g} s per simulated ms)\n"
      "peak head CG acceleration {:.2f} g at {:.2f} ms; upper neck tension max {:.1f} N, compression max {:.1f} N; "
      "largest interface force {:.1f} N ({})\n"
      "at the end: penetration FE {:.3f} mm, multibody {:.3f} mm; energy balance error {:+.3e}\n",
      sc.file, 1e3 * spec.element_size_m, h.fe().num_nodes(), h.fe().num_elements(), h.occupant().matter().getNumBodies(), M,
      weight, T_s, rest_msg, res.steps, res.damping_work_J, fz0, fz0 / weight, r0.fe_force_N[2], r0.mb_force_N[2],
      1e3 * r0.fe_penetration_m, 1e3 * r0.mb_penetration_m, 1e3 * (s.fe.t - T_s), s.fe.cycle - c0, wall_pulse,
      wall_pulse / std::max(1e-12, 1e3 * (s.fe.t - T_s)), peak_head_g, 1e3 * peak_head_t, peak_neck_tension,
      -peak_neck_compression, peak_if, peak_if_name, 1e3 * r1.fe_penetration_m, 1e3 * r1.mb_penetration_m,
      s.energy.balance_error);
  std::ofstream(opt.output_dir + "/summary.txt") << summary;
  if (!opt.quiet) {
    fmt::print("{}", summary);
    fmt::print("done: {:.1f} s wall; wrote settle.csv, channels.csv, poses.csv, joints.csv, contacts.csv, interfaces.csv, "
               "energies.csv, analytic_bodies.csv, results.pvd ({} frames), summary.txt\n",
               wall(), fe_out.frames_written());
  }
  return 0;
}

}  // namespace occusim::app
