#include "occusim/multibody/scenario.hpp"

#include "occusim/multibody/error.hpp"
#include "occusim/multibody/outputs.hpp"
#include "occusim/multibody/scenario_yaml.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <set>

namespace occusim::multibody {

namespace {

constexpr double deg = M_PI / 180;

}  // namespace

Scenario read_scenario(const std::string& file) {
  const YamlReader r{file};
  const YAML::Node root = r.load();
  r.keys(root, "scenario", {"title", "model", "root", "posture_deg", "passive_neutral", "gravity_mps2", "pulse",
                            "contact_defaults", "interior", "controls"});
  Scenario sc;
  sc.file = file;
  OccupantSpec& spec = sc.spec;
  if (!root["model"]) r.fail(root, "missing key 'model'");
  const YAML::Node model = root["model"];
  r.keys(model, "model", {"urdf", "joint_limits", "variant"});
  if (!model["urdf"]) r.fail(model, "model: missing key 'urdf'");
  if (!model["joint_limits"]) r.fail(model, "model: missing key 'joint_limits'");
  spec.urdf_path = r.path(model["urdf"], "model: urdf");
  spec.limits_path = r.path(model["joint_limits"], "model: joint_limits");
  std::string variant = model["variant"] ? r.str(model["variant"], "model: variant") : "full";
  if (variant == "chain") {
    spec.root = OccupantSpec::Root::welded;
    spec.locked_prefixes = {"lumbar_", "thoracic_"};
  } else if (variant != "full") {
    r.fail(model["variant"], "model: variant must be 'full' or 'chain'");
  }
  if (const YAML::Node n = root["root"]) {
    r.keys(n, "root", {"position_m", "rpy_deg", "mode"});
    if (n["position_m"]) spec.root_p_W_m = r.vec3(n["position_m"], "root: position_m");
    if (n["rpy_deg"]) {
      spec.root_rpy_W_rad = r.vec3(n["rpy_deg"], "root: rpy_deg");
      for (auto& a : spec.root_rpy_W_rad) a *= deg;
    }
    if (n["mode"]) {
      const std::string mode = r.str(n["mode"], "root: mode");
      if (mode == "free") spec.root = OccupantSpec::Root::free;
      else if (mode == "welded") spec.root = OccupantSpec::Root::welded;
      else r.fail(n["mode"], "root: mode must be 'free' or 'welded'");
    }
  }
  // Posture: joint names are checked against the URDF here, so that the error has a line.
  const UrdfModel urdf = read_urdf(spec.urdf_path);
  if (const YAML::Node n = root["posture_deg"]) {
    if (!n.IsMap()) r.fail(n, "posture_deg must be a map joint: angle");
    for (const auto& kv : n) {
      const std::string j = kv.first.as<std::string>();
      const int ji = urdf.joint_index(j);
      if (ji < 0) r.fail(kv.first, "posture_deg: unknown joint '" + j + "'");
      const double q = r.num(kv.second, "posture_deg: " + j) * deg;
      bool locked = false;
      for (const auto& p : spec.locked_prefixes) locked = locked || j.compare(0, p.size(), p) == 0;
      if (locked) spec.locked_angles_rad[j] = q;
      else sc.joint_angles_rad[j] = q;
    }
  }
  std::string neutral = root["passive_neutral"] ? r.str(root["passive_neutral"], "passive_neutral") : "zero";
  if (neutral == "posture") {
    for (const auto& [j, q] : sc.joint_angles_rad) spec.neutral_rad[j] = q;
  } else if (neutral != "zero") {
    r.fail(root["passive_neutral"], "passive_neutral must be 'posture' or 'zero'");
  }
  if (root["gravity_mps2"]) spec.gravity_W_mps2 = r.vec3(root["gravity_mps2"], "gravity_mps2");
  if (const YAML::Node n = root["pulse"]) {
    const PulseKeys pk = read_pulse_keys(r, n);
    try {
      spec.pulse = VehiclePulse::read_csv(pk.csv, pk.x_column, pk.y_column, pk.x_scale, pk.y_scale, pk.axis);
    } catch (const InputError& e) {
      r.fail(n, std::string("pulse: ") + e.what());
    }
  }
  spec.interior = read_interior(r, root, urdf);
  if (const YAML::Node c = root["controls"]) {
    r.keys(c, "controls", {"end_time_s", "integrator", "step_s", "accuracy", "output_interval_s"});
    if (c["end_time_s"]) sc.end_time_s = r.positive(c["end_time_s"], "controls: end_time_s");
    if (c["step_s"]) sc.integrator.step_s = r.positive(c["step_s"], "controls: step_s");
    if (c["accuracy"]) sc.integrator.accuracy = r.positive(c["accuracy"], "controls: accuracy");
    if (c["output_interval_s"]) sc.output_interval_s = r.positive(c["output_interval_s"], "controls: output_interval_s");
    if (c["integrator"]) {
      const std::string m = r.str(c["integrator"], "controls: integrator");
      if (m == "semi_explicit_euler") sc.integrator.method = IntegratorSettings::Method::semi_explicit_euler;
      else if (m == "rk_merson") sc.integrator.method = IntegratorSettings::Method::rk_merson;
      else if (m == "verlet") sc.integrator.method = IntegratorSettings::Method::verlet;
      else r.fail(c["integrator"], "controls: integrator must be semi_explicit_euler, rk_merson or verlet");
    }
  }
  return sc;
}

RunSummary run_scenario(const Scenario& sc, const std::string& out_dir) {
  OccupantModel model(sc.spec);
  Simulation sim(model, model.initial_state(sc.joint_angles_rad), sc.integrator);
  OutputWriter out(model, out_dir);
  RunSummary sum;
  out.record(sim.state());
  const long n = std::max(1L, std::lround(sc.end_time_s / sc.output_interval_s));
  for (long i = 1; i <= n; ++i) {
    sim.advance_to(sc.end_time_s * static_cast<double>(i) / static_cast<double>(n));
    out.record(sim.state());
    for (const auto& c : model.contacts(sim.state())) sum.max_penetration_m = std::max(sum.max_penetration_m, c.penetration_m);
  }
  sum.end_time_s = sim.time_s();
  sum.steps = sim.steps_taken();
  for (const auto& seg : model.segments()) {
    if (seg.folded) continue;  // at rest in W
    const auto& mb = model.matter().getMobilizedBody(seg.mobod);
    sum.max_speed_end_mps = std::max(sum.max_speed_end_mps, mb.findStationVelocityInGround(sim.state(), mb.getBodyMassCenterStation(sim.state())).norm());
  }
  return sum;
}

}  // namespace occusim::multibody
