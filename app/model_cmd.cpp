// `occusim model` (see model_cmd.hpp).
#include "model_cmd.hpp"

#include <fmt/core.h>
#include <sys/resource.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "occusim/fe/error.hpp"
#include "occusim/models/anatomy.hpp"
#include "occusim/models/mesher.hpp"
#include "occusim/models/nifti.hpp"
#include "occusim/models/report.hpp"

namespace occusim::app {

double parse_element_size(const std::string& text) {
  std::string t;
  for (char c : text)
    if (c != ' ') t += c;
  if (t.size() > 2 && t.substr(t.size() - 2) == "mm") t = t.substr(0, t.size() - 2);
  size_t used = 0;
  double mm = 0;
  try {
    mm = std::stod(t, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != t.size() || !std::isfinite(mm) || mm < 1.0 || mm > 100.0)
    throw fe::InputError("--size '" + text + "': expected 20mm, 10mm, 5mm or a number of mm in [1, 100]");
  return mm * 1e-3;
}

namespace {
double peak_rss_MiB() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return double(u.ru_maxrss) / 1024.0;  // Linux: KiB
}
void write_text(const std::filesystem::path& p, const std::string& s) {
  std::ofstream f(p);
  if (!f) throw fe::InputError("cannot write '" + p.string() + "'");
  f << s;
}
}  // namespace

int run_model(const ModelCmdOptions& opt) {
  const double h = parse_element_size(opt.size);
  const std::string anatomy_path = opt.anatomy.empty() ? models::default_anatomy_path() : opt.anatomy;
  if (opt.label_map.empty() != opt.mapping.empty())
    throw fe::InputError("--label-map and --mapping must be given together");
  const auto t0 = std::chrono::steady_clock::now();
  const models::Anatomy anatomy = models::read_anatomy(anatomy_path);
  models::MeshOptions mo;
  mo.smooth = !opt.no_smooth;
  if (opt.organ_interfaces == "shared") mo.organ_interfaces = models::MeshOptions::OrganInterfaces::Shared;
  models::TorsoModel tm;
  if (opt.label_map.empty()) {
    tm = models::build_torso(anatomy, h, mo);
  } else {
    std::vector<std::string> names;
    for (const auto& p : anatomy.parts) names.push_back(p.name);
    const models::LabelVolume vol = models::read_label_map(opt.label_map, opt.mapping, h, names);
    tm = models::mesh_label_volume(vol, anatomy, {}, mo);
  }
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  models::ModelReport r = models::make_report(tm, anatomy);
  r.mesh_time_s = secs;
  r.peak_memory_MiB = peak_rss_MiB();
  std::filesystem::create_directories(opt.output_dir);
  const std::filesystem::path dir(opt.output_dir);
  const std::string text = models::report_text(r);
  write_text(dir / "model_report.txt", text);
  write_text(dir / "model_report.json", models::report_json(r));
  models::write_torso_vtu(tm, (dir / "torso.vtu").string());
  models::write_membranes_vtu(tm, (dir / "membranes.vtu").string());
  if (!opt.quiet) {
    fmt::print("{}", text);
    fmt::print("\nwrote {}/model_report.txt, model_report.json, torso.vtu, membranes.vtu\n", opt.output_dir);
  }
  return r.bad_elements == 0 ? 0 : 1;
}

}  // namespace occusim::app
