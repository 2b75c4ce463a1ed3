// Model report and ParaView output of a meshed torso (see report.hpp).
#include "occusim/models/report.hpp"

#include <fmt/core.h>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>

#include "occusim/fe/error.hpp"

namespace occusim::models {

namespace {
using V3 = std::array<double, 3>;
V3 pos(const fe::Model& m, int32_t n) { return {m.X[size_t(3 * n)], m.X[size_t(3 * n + 1)], m.X[size_t(3 * n + 2)]}; }
double median(std::vector<double> v) {
  if (v.empty()) return 0;
  const size_t k = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + long(k), v.end());
  return v[k];
}
std::string jstr(const std::string& s) {
  std::string o = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') o += '\\';
    if (c == '\n') {
      o += "\\n";
      continue;
    }
    o += c;
  }
  return o + "\"";
}
std::string jnum(double v) { return std::isfinite(v) ? fmt::format("{:.9g}", v) : "null"; }
}  // namespace

std::vector<double> element_stable_dt(const fe::Model& m) {
  static const int faces[6][4] = {{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4}, {1, 2, 6, 5}, {2, 3, 7, 6}, {3, 0, 4, 7}};
  std::vector<double> dt(size_t(m.num_elements()));
  for (int32_t e = 0; e < m.num_elements(); ++e) {
    double amax = 0;
    for (const auto& f : faces) {
      const V3 a = pos(m, m.conn[size_t(8 * e + f[0])]), b = pos(m, m.conn[size_t(8 * e + f[1])]),
               c = pos(m, m.conn[size_t(8 * e + f[2])]), d = pos(m, m.conn[size_t(8 * e + f[3])]);
      const V3 d1{c[0] - a[0], c[1] - a[1], c[2] - a[2]}, d2{d[0] - b[0], d[1] - b[1], d[2] - b[2]};
      const V3 cr{d1[1] * d2[2] - d1[2] * d2[1], d1[2] * d2[0] - d1[0] * d2[2], d1[0] * d2[1] - d1[1] * d2[0]};
      amax = std::max(amax, 0.5 * std::sqrt(cr[0] * cr[0] + cr[1] * cr[1] + cr[2] * cr[2]));
    }
    const fe::Material& mat = m.materials[size_t(m.parts[size_t(m.element_part[size_t(e)])].material)];
    const double c = std::sqrt(mat.wave_modulus0 / mat.density);
    dt[size_t(e)] = amax > 0 ? (m.V0[size_t(e)] / amax) / c : 0.0;
  }
  return dt;
}

ModelReport make_report(const TorsoModel& tm, const Anatomy& an, const QualityLimits& lim) {
  const fe::Model& m = tm.model;
  ModelReport r;
  r.anatomy_file = an.file;
  r.element_size_m = tm.element_size_m;
  r.elements = m.num_elements();
  r.nodes = m.num_nodes();
  r.contacts = int64_t(m.contacts.size());
  r.target_mass_kg = an.target_mass_kg;
  r.target_mass_source = an.target_mass_source;
  r.limits = lim;
  r.smoothed_corners = tm.smoothed_corners;
  r.rejected_moves = tm.rejected_moves;
  const std::vector<double> dt = element_stable_dt(m);
  r.dt_min_s = 1e30;
  for (size_t p = 0; p < tm.parts.size(); ++p) {
    const MeshPart& mp = tm.parts[p];
    const fe::Part& fp = m.parts[size_t(mp.fe_part)];
    PartReport pr;
    pr.name = mp.name;
    pr.kind = mp.kind;
    pr.material = mp.material_key;
    pr.threshold_key = mp.threshold.key;
    pr.threshold_index = mp.threshold.index;
    pr.threshold_unit = mp.threshold.unit;
    pr.threshold_value = mp.threshold.value;
    pr.elements = fp.num_elements;
    pr.sampled_volume_m3 = mp.sampled_volume_m3;
    pr.reference_volume_m3 = mp.reference_volume_m3;
    pr.density_kgpm3 = mp.density_kgpm3;
    pr.report_pressure = mp.report_pressure;
    pr.interior_fraction = mp.interior_fraction;
    pr.sliding_glued = mp.sliding_glued;
    std::vector<double> pdt;
    pdt.reserve(size_t(fp.num_elements));
    pr.dt_min_s = 1e30;
    for (int32_t e = fp.first_element; e < fp.first_element + fp.num_elements; ++e) {
      pr.volume_m3 += m.V0[size_t(e)];
      pdt.push_back(dt[size_t(e)]);
      pr.dt_min_s = std::min(pr.dt_min_s, dt[size_t(e)]);
      const HexQuality& q = tm.quality[size_t(e)];
      pr.jacobian_min = std::min(pr.jacobian_min, q.jacobian);
      pr.aspect_max = std::max(pr.aspect_max, q.aspect);
      pr.warpage_max_deg = std::max(pr.warpage_max_deg, q.warpage_deg);
      pr.skew_max_deg = std::max(pr.skew_max_deg, q.skew_deg);
      if (!within(q, lim)) pr.bad_elements++;
    }
    pr.mass_kg = pr.volume_m3 * m.materials[size_t(fp.material)].density;
    pr.dt_median_s = median(pdt);
    r.total_mass_kg += pr.mass_kg;
    pr.modulus_factor = mp.modulus_factor;
    if (mp.cortex_fe_part >= 0) {
      const fe::Part& cp = m.parts[size_t(mp.cortex_fe_part)];
      const fe::Material& cm = m.materials[size_t(cp.material)];
      const double c = std::sqrt(cm.youngs / (cm.density * (1 - cm.poisson * cm.poisson)));
      pr.cortex_shells = cp.num_shells;
      pr.cortex_thickness_m = cp.shell_thickness_m;
      pr.cortex_modulus_factor = mp.cortex_modulus_factor;
      pr.cortex_dt_min_s = 1e30;
      for (int32_t sh = cp.first_shell; sh < cp.first_shell + cp.num_shells; ++sh) {
        double lmax = 0;
        for (int a = 0; a < 4; ++a) {
          const int32_t n0 = m.shell_conn[size_t(4 * sh + a)], n1 = m.shell_conn[size_t(4 * sh + (a + 1) % 4)];
          lmax = std::max(lmax, std::hypot(m.X[size_t(3 * n1)] - m.X[size_t(3 * n0)], m.X[size_t(3 * n1 + 1)] - m.X[size_t(3 * n0 + 1)],
                                           m.X[size_t(3 * n1 + 2)] - m.X[size_t(3 * n0 + 2)]));
        }
        pr.cortex_mass_kg += m.shell_area0[size_t(sh)] * cp.shell_thickness_m * cm.density;
        pr.cortex_dt_min_s = std::min(pr.cortex_dt_min_s, m.shell_area0[size_t(sh)] / lmax / c);
      }
      r.total_mass_kg += pr.cortex_mass_kg;
      r.shells += pr.cortex_shells;
      if (pr.cortex_dt_min_s < r.dt_min_s) {
        r.dt_min_s = pr.cortex_dt_min_s;
        r.dt_min_part = pr.name + "_cortex";
      }
    }
    if (pr.dt_min_s < r.dt_min_s) {
      r.dt_min_s = pr.dt_min_s;
      r.dt_min_part = pr.name;
    }
    r.bad_elements += pr.bad_elements;
    r.jacobian_min = std::min(r.jacobian_min, pr.jacobian_min);
    r.aspect_max = std::max(r.aspect_max, pr.aspect_max);
    r.warpage_max_deg = std::max(r.warpage_max_deg, pr.warpage_max_deg);
    r.skew_max_deg = std::max(r.skew_max_deg, pr.skew_max_deg);
    r.parts.push_back(pr);
  }
  r.dt_median_s = median(dt);
  for (const auto& mm : tm.membranes) {
    r.membranes.push_back({mm.name, mm.material_key, mm.threshold.key, int64_t(mm.quads.size()), mm.area_m2,
                           mm.thickness_m, mm.mass_kg, mm.fe_part >= 0});
    r.total_mass_kg += mm.mass_kg;
    r.shells += int64_t(mm.fe_part >= 0 ? mm.quads.size() : 0);
  }
  for (const auto& name : tm.patches) {
    const int s = m.find_node_set(name);
    ModelReport::Patch pa;
    pa.name = name;
    if (s >= 0) {
      const auto& ns = m.node_sets[size_t(s)].nodes;
      pa.nodes = int64_t(ns.size());
      for (int32_t n : ns) {
        pa.cx += m.X[size_t(3 * n)] / double(ns.size());
        pa.cy += m.X[size_t(3 * n + 1)] / double(ns.size());
        pa.cz += m.X[size_t(3 * n + 2)] / double(ns.size());
      }
    }
    r.patches.push_back(pa);
  }
  r.missing_patches = tm.missing_patches;
  return r;
}

std::string report_text(const ModelReport& r) {
  std::string s;
  auto out = [&](const std::string& t) { s += t; };
  out(fmt::format("occusim torso model report\nanatomy: {}\nelement size: {:.1f} mm\n", r.anatomy_file,
                  1000 * r.element_size_m));
  out(fmt::format("hexahedra: {}  shells (membranes + cortex): {}  nodes: {}  sliding contact interfaces: {}\n", r.elements,
                  r.shells, r.nodes, r.contacts));
  out(fmt::format("total mass: {:.3f} kg (target {:.2f} kg, {:+.1f} %; {})\n", r.total_mass_kg, r.target_mass_kg,
                  100 * (r.total_mass_kg / r.target_mass_kg - 1), r.target_mass_source));
  out(fmt::format("stable time step (no safety factor): min {:.3g} us ({}), median {:.3g} us\n", 1e6 * r.dt_min_s,
                  r.dt_min_part, 1e6 * r.dt_median_s));
  out(fmt::format("quality (limits: Jacobian >= {}, aspect <= {}, warpage <= {} deg, skew <= {} deg): min Jacobian "
                  "{:.3f}, max aspect {:.2f}, max warpage {:.1f} deg, max skew {:.1f} deg; {} elements outside\n",
                  r.limits.min_jacobian, r.limits.max_aspect, r.limits.max_warpage_deg, r.limits.max_skew_deg,
                  r.jacobian_min, r.aspect_max, r.warpage_max_deg, r.skew_max_deg, r.bad_elements));
  out(fmt::format("smoothing: {} boundary corners moved, {} moves rejected\n", r.smoothed_corners, r.rejected_moves));
  if (r.mesh_time_s > 0)
    out(fmt::format("mesh generation: {:.2f} s, peak memory {:.0f} MiB\n", r.mesh_time_s, r.peak_memory_MiB));
  out("\npart                      kind    material          elements  volume_cm3  ref_cm3   mass_kg  dt_min_us "
      "dt_med_us  minJac  maxAR  maxWarp maxSkew  threshold\n");
  for (const auto& p : r.parts) {
    const std::string thr = p.threshold_index == "none" ? std::string("none")
                                                        : fmt::format("{} {:g} {}", p.threshold_index,
                                                                      p.threshold_value, p.threshold_unit);
    out(fmt::format("{:<25} {:<7} {:<17} {:>8} {:>11.1f} {:>8} {:>9.4f} {:>9.3g} {:>9.3g} {:>7.3f} {:>6.2f} {:>7.1f} "
                    "{:>7.1f}  {}\n",
                    p.name, p.kind, p.material, p.elements, 1e6 * p.volume_m3,
                    p.reference_volume_m3 > 0 ? fmt::format("{:.0f}", 1e6 * p.reference_volume_m3) : std::string("-"),
                    p.mass_kg, 1e6 * p.dt_min_s, 1e6 * p.dt_median_s, p.jacobian_min, p.aspect_max, p.warpage_max_deg,
                    p.skew_max_deg, thr));
  }
  std::string glued;
  for (const auto& p : r.parts)
    if (p.sliding_glued) glued += (glued.empty() ? "" : ", ") + fmt::format("{} ({:.0f} % interior)", p.name, 100 * p.interior_fraction);
  if (!glued.empty())
    out("\nparts too thin to slide at this size (shared nodes with every part they touch, no sliding contact): " + glued + "\n");
  out("\ncortical shells (membrane shells on the bone parts' outer voxel faces, sharing the cancellous core's nodes; "
      "mass included in the total) and section-equivalent modulus factors\n");
  for (const auto& p : r.parts) {
    if (p.cortex_shells == 0 && p.modulus_factor == 1) continue;
    out(fmt::format("  {:<24} core factor {:.4f}", p.name, p.modulus_factor));
    if (p.cortex_shells > 0)
      out(fmt::format("  cortex shells {:>6}  thickness {:.2f} mm  mass {:.4f} kg  factor {:.4f}  dt_min {:.3g} us",
                      p.cortex_shells, 1000 * p.cortex_thickness_m, p.cortex_mass_kg, p.cortex_modulus_factor,
                      1e6 * p.cortex_dt_min_s));
    out("\n");
  }
  out("\nmembranes (membrane shells on the voxel faces between their part sets; mass included in the total)\n");
  for (const auto& m : r.membranes)
    out(fmt::format("  {:<12} {:<16} quads {:>7}  area {:.4f} m^2  thickness {:.1f} mm  mass {:.3f} kg  {}\n", m.name,
                    m.material, m.quads, m.area_m2, 1000 * m.thickness_m, m.mass_kg,
                    m.in_fe_model ? "in the FE model" : "NOT in the FE model"));
  out("\ninterface patches (node sets)\n");
  for (const auto& p : r.patches)
    out(fmt::format("  {:<22} nodes {:>4}  centroid ({:.4f}, {:.4f}, {:.4f}) m\n", p.name, p.nodes, p.cx, p.cy, p.cz));
  for (const auto& p : r.missing_patches) out(fmt::format("  MISSING: {}\n", p));
  return s;
}

std::string report_json(const ModelReport& r) {
  std::string s = "{\n";
  s += fmt::format("  \"anatomy_file\": {},\n  \"element_size_m\": {},\n  \"elements\": {},\n  \"shells\": {},\n  \"nodes\": {},\n",
                   jstr(r.anatomy_file), jnum(r.element_size_m), r.elements, r.shells, r.nodes);
  s += fmt::format("  \"sliding_contacts\": {},\n  \"total_mass_kg\": {},\n  \"target_mass_kg\": {},\n", r.contacts,
                   jnum(r.total_mass_kg), jnum(r.target_mass_kg));
  s += fmt::format("  \"target_mass_source\": {},\n  \"dt_min_s\": {},\n  \"dt_min_part\": {},\n  \"dt_median_s\": {},\n",
                   jstr(r.target_mass_source), jnum(r.dt_min_s), jstr(r.dt_min_part), jnum(r.dt_median_s));
  s += fmt::format("  \"quality_limits\": {{\"min_jacobian\": {}, \"max_aspect\": {}, \"max_warpage_deg\": {}, "
                   "\"max_skew_deg\": {}}},\n",
                   jnum(r.limits.min_jacobian), jnum(r.limits.max_aspect), jnum(r.limits.max_warpage_deg),
                   jnum(r.limits.max_skew_deg));
  s += fmt::format("  \"quality\": {{\"min_jacobian\": {}, \"max_aspect\": {}, \"max_warpage_deg\": {}, \"max_skew_deg\": "
                   "{}, \"elements_outside_limits\": {}}},\n",
                   jnum(r.jacobian_min), jnum(r.aspect_max), jnum(r.warpage_max_deg), jnum(r.skew_max_deg),
                   r.bad_elements);
  s += fmt::format("  \"mesh_time_s\": {},\n  \"peak_memory_MiB\": {},\n", jnum(r.mesh_time_s), jnum(r.peak_memory_MiB));
  s += "  \"parts\": [\n";
  for (size_t i = 0; i < r.parts.size(); ++i) {
    const auto& p = r.parts[i];
    s += fmt::format(
        "    {{\"name\": {}, \"kind\": {}, \"material\": {}, \"elements\": {}, \"volume_m3\": {}, \"sampled_volume_m3\": "
        "{}, \"reference_volume_m3\": {}, \"density_kgpm3\": {}, \"mass_kg\": {}, \"dt_min_s\": {}, \"dt_median_s\": {}, "
        "\"min_jacobian\": {}, \"max_aspect\": {}, \"max_warpage_deg\": {}, \"max_skew_deg\": {}, "
        "\"elements_outside_limits\": {}, \"threshold\": {{\"key\": {}, \"index\": {}, \"value\": {}, \"unit\": {}}}, "
        "\"reports_pressure\": {}, \"interior_fraction\": {}, \"sliding_glued\": {}, \"modulus_factor\": {}, "
        "\"cortex_shells\": {}, \"cortex_thickness_m\": {}, "
        "\"cortex_mass_kg\": {}, \"cortex_modulus_factor\": {}, \"cortex_dt_min_s\": {}}}{}\n",
        jstr(p.name), jstr(p.kind), jstr(p.material), p.elements, jnum(p.volume_m3), jnum(p.sampled_volume_m3),
        jnum(p.reference_volume_m3), jnum(p.density_kgpm3), jnum(p.mass_kg), jnum(p.dt_min_s), jnum(p.dt_median_s),
        jnum(p.jacobian_min), jnum(p.aspect_max), jnum(p.warpage_max_deg), jnum(p.skew_max_deg), p.bad_elements,
        jstr(p.threshold_key), jstr(p.threshold_index), jnum(p.threshold_value), jstr(p.threshold_unit),
        p.report_pressure ? "true" : "false", jnum(p.interior_fraction), p.sliding_glued ? "true" : "false",
        jnum(p.modulus_factor), p.cortex_shells, jnum(p.cortex_thickness_m),
        jnum(p.cortex_mass_kg), jnum(p.cortex_modulus_factor), jnum(p.cortex_dt_min_s), i + 1 < r.parts.size() ? "," : "");
  }
  s += "  ],\n  \"membranes\": [\n";
  for (size_t i = 0; i < r.membranes.size(); ++i) {
    const auto& m = r.membranes[i];
    s += fmt::format("    {{\"name\": {}, \"material\": {}, \"threshold\": {}, \"quads\": {}, \"area_m2\": {}, "
                     "\"thickness_m\": {}, \"mass_kg\": {}, \"in_fe_model\": {}}}{}\n",
                     jstr(m.name), jstr(m.material), jstr(m.threshold_key), m.quads, jnum(m.area_m2),
                     jnum(m.thickness_m), jnum(m.mass_kg), m.in_fe_model ? "true" : "false", i + 1 < r.membranes.size() ? "," : "");
  }
  s += "  ],\n  \"interface_patches\": [\n";
  for (size_t i = 0; i < r.patches.size(); ++i) {
    const auto& p = r.patches[i];
    s += fmt::format("    {{\"name\": {}, \"nodes\": {}, \"centroid_m\": [{}, {}, {}]}}{}\n", jstr(p.name), p.nodes,
                     jnum(p.cx), jnum(p.cy), jnum(p.cz), i + 1 < r.patches.size() ? "," : "");
  }
  s += "  ],\n  \"missing_patches\": [";
  for (size_t i = 0; i < r.missing_patches.size(); ++i) s += (i ? ", " : "") + jstr(r.missing_patches[i]);
  s += "]\n}\n";
  return s;
}

namespace {
void write_file(const std::string& path, const std::string& text) {
  std::ofstream f(path, std::ios::binary);
  if (!f) throw fe::InputError("cannot write '" + path + "'");
  f << text;
  if (!f) throw fe::InputError("error writing '" + path + "'");
}
}  // namespace

void write_torso_vtu(const TorsoModel& tm, const std::string& path) {
  const fe::Model& m = tm.model;
  fmt::memory_buffer b;
  auto out = std::back_inserter(b);
  fmt::format_to(out,
                 "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"0.1\" "
                 "byte_order=\"LittleEndian\">\n<UnstructuredGrid>\n<Piece NumberOfPoints=\"{}\" NumberOfCells=\"{}\">\n",
                 m.num_nodes(), m.num_elements());
  fmt::format_to(out, "<Points><DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n");
  for (int32_t n = 0; n < m.num_nodes(); ++n)
    fmt::format_to(out, "{:.6g} {:.6g} {:.6g}\n", m.X[size_t(3 * n)], m.X[size_t(3 * n + 1)], m.X[size_t(3 * n + 2)]);
  fmt::format_to(out, "</DataArray></Points>\n<Cells>\n<DataArray type=\"Int32\" Name=\"connectivity\" format=\"ascii\">\n");
  for (int32_t e = 0; e < m.num_elements(); ++e) {
    for (int a = 0; a < 8; ++a) fmt::format_to(out, "{} ", m.conn[size_t(8 * e + a)]);
    fmt::format_to(out, "\n");
  }
  fmt::format_to(out, "</DataArray>\n<DataArray type=\"Int32\" Name=\"offsets\" format=\"ascii\">\n");
  for (int32_t e = 0; e < m.num_elements(); ++e) fmt::format_to(out, "{}\n", 8 * (e + 1));
  fmt::format_to(out, "</DataArray>\n<DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">\n");
  for (int32_t e = 0; e < m.num_elements(); ++e) fmt::format_to(out, "12\n");
  fmt::format_to(out, "</DataArray>\n</Cells>\n<CellData Scalars=\"part_id\">\n");
  fmt::format_to(out, "<DataArray type=\"Int32\" Name=\"part_id\" format=\"ascii\">\n");
  for (int32_t e = 0; e < m.num_elements(); ++e) fmt::format_to(out, "{}\n", m.element_part[size_t(e)]);
  fmt::format_to(out, "</DataArray>\n<DataArray type=\"Float64\" Name=\"jacobian\" format=\"ascii\">\n");
  for (int32_t e = 0; e < m.num_elements(); ++e) fmt::format_to(out, "{:.4f}\n", tm.quality[size_t(e)].jacobian);
  fmt::format_to(out, "</DataArray>\n</CellData>\n</Piece>\n</UnstructuredGrid>\n</VTKFile>\n");
  write_file(path, fmt::to_string(b));
}

void write_membranes_vtu(const TorsoModel& tm, const std::string& path) {
  const fe::Model& m = tm.model;
  int64_t nq = 0;
  for (const auto& mm : tm.membranes) nq += int64_t(mm.quads.size());
  fmt::memory_buffer b;
  auto out = std::back_inserter(b);
  fmt::format_to(out,
                 "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"0.1\" "
                 "byte_order=\"LittleEndian\">\n<UnstructuredGrid>\n<Piece NumberOfPoints=\"{}\" NumberOfCells=\"{}\">\n",
                 m.num_nodes(), nq);
  fmt::format_to(out, "<Points><DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n");
  for (int32_t n = 0; n < m.num_nodes(); ++n)
    fmt::format_to(out, "{:.6g} {:.6g} {:.6g}\n", m.X[size_t(3 * n)], m.X[size_t(3 * n + 1)], m.X[size_t(3 * n + 2)]);
  fmt::format_to(out, "</DataArray></Points>\n<Cells>\n<DataArray type=\"Int32\" Name=\"connectivity\" format=\"ascii\">\n");
  for (const auto& mm : tm.membranes)
    for (const auto& q : mm.quads)
      fmt::format_to(out, "{} {} {} {}\n", m.node_index(q[0]), m.node_index(q[1]), m.node_index(q[2]),
                     m.node_index(q[3]));
  fmt::format_to(out, "</DataArray>\n<DataArray type=\"Int32\" Name=\"offsets\" format=\"ascii\">\n");
  for (int64_t e = 0; e < nq; ++e) fmt::format_to(out, "{}\n", 4 * (e + 1));
  fmt::format_to(out, "</DataArray>\n<DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">\n");
  for (int64_t e = 0; e < nq; ++e) fmt::format_to(out, "9\n");
  fmt::format_to(out, "</DataArray>\n</Cells>\n<CellData Scalars=\"membrane_id\">\n");
  fmt::format_to(out, "<DataArray type=\"Int32\" Name=\"membrane_id\" format=\"ascii\">\n");
  for (size_t k = 0; k < tm.membranes.size(); ++k)
    for (size_t q = 0; q < tm.membranes[k].quads.size(); ++q) fmt::format_to(out, "{}\n", k);
  fmt::format_to(out, "</DataArray>\n</CellData>\n</Piece>\n</UnstructuredGrid>\n</VTKFile>\n");
  write_file(path, fmt::to_string(b));
}

}  // namespace occusim::models
