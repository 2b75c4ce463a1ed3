// Model report of a meshed torso (`occusim model`): mass per part and total (solids +
// membrane shells), element counts,
// stable time step per part (min, median), element quality against the seed's limits, contacts,
// membranes, interface patches; as text and JSON; ParaView (.vtu) files of the mesh.
// Stable time step of an element: dt_e = L_e / c, L_e = V / A_max (volume over the largest face
// area, as LS-DYNA for solids), c = sqrt(M0 / rho) with M0 = the material's small-strain
// dilatational modulus K + 4/3 G (fe::Material::wave_modulus0) and rho the part's density.
// Cortical shells: dt = L / c, L = area / longest side, c = sqrt(E / (rho (1 - nu^2))) (fe/shell.hpp);
// they join the part's and the model's dt min. No safety factor (the solver applies
// Controls::dt_safety).
#pragma once
#include <string>
#include <vector>

#include "occusim/models/mesher.hpp"

namespace occusim::models {

struct PartReport {
  std::string name, kind, material, threshold_key, threshold_index, threshold_unit;
  double threshold_value = 0;
  int64_t elements = 0;
  double volume_m3 = 0, sampled_volume_m3 = 0, reference_volume_m3 = 0, mass_kg = 0, density_kgpm3 = 0;
  double dt_min_s = 0, dt_median_s = 0;
  double jacobian_min = 1, aspect_max = 1, warpage_max_deg = 0, skew_max_deg = 0;
  int64_t bad_elements = 0;  // outside the seed's limits
  bool report_pressure = false;
  double interior_fraction = 0;  // MeshPart
  bool sliding_glued = false;    // too thin to slide at this size: shares nodes with all it touches (MeshOptions)
  // cortical shells (0: none); mass_kg above is the core's, the part's is mass_kg + cortex_mass_kg
  int64_t cortex_shells = 0;
  double cortex_mass_kg = 0, cortex_thickness_m = 0, cortex_dt_min_s = 0, modulus_factor = 1, cortex_modulus_factor = 1;
};

struct ModelReport {
  std::string anatomy_file;
  double element_size_m = 0;
  int64_t elements = 0, shells = 0, nodes = 0, contacts = 0;  // elements: hexahedra
  double total_mass_kg = 0, target_mass_kg = 0;
  std::string target_mass_source;
  double dt_min_s = 0, dt_median_s = 0;
  std::string dt_min_part;
  QualityLimits limits;
  int64_t bad_elements = 0;
  double jacobian_min = 1, aspect_max = 1, warpage_max_deg = 0, skew_max_deg = 0;
  int64_t smoothed_corners = 0, rejected_moves = 0;
  double mesh_time_s = 0, peak_memory_MiB = 0;  // filled by the caller (0: not measured)
  std::vector<PartReport> parts;
  struct Membrane {
    std::string name, material, threshold_key;
    int64_t quads = 0;
    double area_m2 = 0, thickness_m = 0, mass_kg = 0;
    bool in_fe_model = false;
  };
  std::vector<Membrane> membranes;
  struct Patch { std::string name; int64_t nodes = 0; double cx = 0, cy = 0, cz = 0; };
  std::vector<Patch> patches;
  std::vector<std::string> missing_patches;
};

// Per-element stable time step (s), indexed like the model's elements.
std::vector<double> element_stable_dt(const fe::Model& m);

ModelReport make_report(const TorsoModel& tm, const Anatomy& anatomy, const QualityLimits& limits = {});
std::string report_text(const ModelReport& r);
std::string report_json(const ModelReport& r);
// torso.vtu: hexahedra with cell data part_id (fe part index), jacobian; membranes.vtu: quads
// with cell data membrane_id. Throws fe::InputError when a file cannot be written.
void write_torso_vtu(const TorsoModel& tm, const std::string& path);
void write_membranes_vtu(const TorsoModel& tm, const std::string& path);

}  // namespace occusim::models
