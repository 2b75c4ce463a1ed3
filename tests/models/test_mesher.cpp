// Hexahedral mesher (models/mesher.hpp) on small inline label volumes: node sharing vs sliding,
// contacts, membranes, mass correction, smoothing quality, bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>

#include "occusim/fe/error.hpp"
#include "occusim/models/mesher.hpp"

using namespace occusim::models;

namespace {
constexpr double kPi = 3.14159265358979323846;

// Writes an anatomy file `name` into the tests' temporary folder; returns its path.
std::string write_anatomy(const std::string& name, const std::string& text) {
  const auto dir = std::filesystem::temp_directory_path() / "occusim_test_mesher";
  std::filesystem::create_directories(dir);
  const auto p = (dir / name).string();
  std::ofstream(p) << text;
  return p;
}

// Anatomy with two organs (a, b), two tissues (t, u) and a membrane between a and b.
Anatomy make_anatomy() {
  const auto p = write_anatomy("parts.yaml", R"(target_mass_kg: 1.0
materials:
  soft: {model: linear_elastic, density: 1000, youngs: 1.0e5, poisson: 0.45}
  organ: {model: table_hyperelastic, density: 1050, poisson: 0.4995, strain: [0, 0.1, 0.2], stress_kPa: [0, 5, 12]}
thresholds:
  none: {index: none}
  organ: {index: max_principal_strain, value: 0.3, unit: "1"}
shared_nodes:
  - [a, c]
interface_patches:
  - {name: joint, part: u, point: [0.02, 0.005, 0.005], radius_m: 0.001}
membranes:
  - {name: wrap, material: soft, threshold: none, thickness_m: 0.001, side_a: [a], side_b: [b]}
parts:
  - {name: t, kind: tissue, material: soft, threshold: none, priority: 10, shapes: [box: {centre: [0, 0, 0], radii: [1, 1, 1]}]}
  - {name: u, kind: bone, material: soft, threshold: none, priority: 10, shapes: [box: {centre: [3, 0, 0], radii: [1, 1, 1]}]}
  - {name: a, kind: organ, material: organ, threshold: organ, priority: 10, shapes: [box: {centre: [6, 0, 0], radii: [1, 1, 1]}]}
  - {name: b, kind: organ, material: organ, threshold: organ, priority: 10, shapes: [box: {centre: [9, 0, 0], radii: [1, 1, 1]}]}
  - {name: c, kind: organ, material: organ, threshold: organ, priority: 10, shapes: [box: {centre: [12, 0, 0], radii: [1, 1, 1]}]}
)");
  return read_anatomy(p);
}

LabelVolume two_voxels(const std::string& left, const std::string& right) {
  LabelVolume v;
  v.dims = {2, 1, 1};
  v.spacing_m = {0.01, 0.01, 0.01};
  v.origin_m = {0.005, 0.005, 0.005};
  v.part_names = {"", left, right};
  v.labels = {1, 2};
  return v;
}
}  // namespace

TEST(Mesher, TissuesShareNodesOrgansSlide) {
  const Anatomy an = make_anatomy();
  MeshOptions o;
  o.smooth = false;
  // tissue-bone: shared face -> 12 nodes, no contact
  TorsoModel m = mesh_label_volume(two_voxels("t", "u"), an, {}, o);
  EXPECT_EQ(m.model.num_nodes(), 12);
  EXPECT_TRUE(m.model.contacts.empty());
  // patch: u's nodes within 1 mm + h sqrt(3)/2 = 9.66 mm of (20, 5, 5) mm: the 4 nodes of the
  // far face x = 20 mm
  ASSERT_EQ(m.patches.size(), 1u);
  EXPECT_EQ(m.model.node_sets[size_t(m.model.find_node_set("joint"))].nodes.size(), 4u);
  EXPECT_TRUE(m.missing_patches.empty());
  // two organs not listed in shared_nodes: duplicated face nodes (16) and one frictionless
  // single-surface interface over the organs; the membrane lies on the face with a's nodes
  m = mesh_label_volume(two_voxels("a", "b"), an, {}, o);
  EXPECT_EQ(m.model.num_nodes(), 16);
  ASSERT_EQ(m.model.contacts.size(), 1u);
  EXPECT_EQ(m.model.contacts[0].kind, occusim::fe::ContactInterface::Kind::SingleSurface);
  EXPECT_EQ(m.model.contacts[0].parts_a.size(), 2u);
  ASSERT_EQ(m.sliding_pairs.size(), 1u);
  // organ against tissue: a Sliding interface, organ on side a
  {
    const TorsoModel mt = mesh_label_volume(two_voxels("t", "a"), an, {}, o);
    ASSERT_EQ(mt.model.contacts.size(), 1u);
    EXPECT_EQ(mt.model.contacts[0].kind, occusim::fe::ContactInterface::Kind::Sliding);
    EXPECT_EQ(mt.model.contacts[0].parts_a, std::vector<int>{mt.model.find_part("a")});
    EXPECT_EQ(mt.model.contacts[0].parts_b, std::vector<int>{mt.model.find_part("t")});
    EXPECT_EQ(mt.model.num_nodes(), 16);
  }
  EXPECT_EQ(m.model.contacts[0].mu_static, 0.0);
  EXPECT_EQ(m.model.contacts[0].mu_dynamic, 0.0);
  ASSERT_EQ(m.membranes.size(), 1u);
  ASSERT_EQ(m.membranes[0].quads.size(), 1u);
  EXPECT_NEAR(m.membranes[0].area_m2, 1e-4, 1e-12);
  EXPECT_EQ(m.model.num_shells(), 1);
  const int pa = m.model.find_part("a");
  std::set<int32_t> nodes_a;
  for (int32_t e = 0; e < m.model.num_elements(); ++e)
    if (m.model.element_part[size_t(e)] == pa)
      for (int k = 0; k < 8; ++k) nodes_a.insert(m.model.conn[size_t(8 * e + k)]);
  for (int64_t id : m.membranes[0].quads[0]) EXPECT_TRUE(nodes_a.count(m.model.node_index(id)));
  // membrane normal from a (x < 0.01) to b: +x
  const auto& q = m.membranes[0].quads[0];
  auto X = [&](int64_t id, int d) { return m.model.X[size_t(3 * m.model.node_index(id) + d)]; };
  const double ux = X(q[1], 0) - X(q[0], 0), uy = X(q[1], 1) - X(q[0], 1), uz = X(q[1], 2) - X(q[0], 2);
  const double wx = X(q[3], 0) - X(q[0], 0), wy = X(q[3], 1) - X(q[0], 1), wz = X(q[3], 2) - X(q[0], 2);
  EXPECT_GT(uy * wz - uz * wy, 0.0);
  (void)ux;
  (void)wx;
  EXPECT_EQ(m.missing_patches.size(), 1u);  // no part u in this volume: reported
  // organs listed in shared_nodes share the face
  m = mesh_label_volume(two_voxels("a", "c"), an, {}, o);
  EXPECT_EQ(m.model.num_nodes(), 12);
  EXPECT_TRUE(m.model.contacts.empty());
}

TEST(Mesher, MaterialsThresholdsAndMassCorrection) {
  const Anatomy an = make_anatomy();
  MeshOptions o;
  o.smooth = false;
  // CT route (no sampled volume): density = material density; mass = rho V
  TorsoModel m = mesh_label_volume(two_voxels("t", "a"), an, {}, o);
  ASSERT_EQ(m.parts.size(), 2u);
  EXPECT_NEAR(m.parts[0].mass_kg, 1000 * 1e-6, 1e-12);
  EXPECT_NEAR(m.parts[1].mass_kg, 1050 * 1e-6, 1e-12);
  EXPECT_EQ(m.parts[1].threshold.index, "max_principal_strain");
  EXPECT_EQ(m.parts[1].threshold.value, 0.3);
  const auto& mat = m.model.materials[size_t(m.model.parts[size_t(m.parts[1].fe_part)].material)];
  EXPECT_EQ(mat.kind, occusim::fe::MaterialKind::TableHyperelastic);
  // K = E0 / (3 (1 - 2 nu)), E0 = 5 kPa / 0.1
  EXPECT_NEAR(mat.bulk, 50e3 / (3 * (1 - 2 * 0.4995)), 1e-6);
  // anatomy route: sampled volumes rescale the densities so that mass = sampled volume x rho
  m = mesh_label_volume(two_voxels("t", "a"), an, {0.0, 0.4e-6, 2.0e-6}, o);
  EXPECT_NEAR(m.parts[0].mass_kg, 1000 * 0.4e-6, 1e-12);
  EXPECT_NEAR(m.parts[1].mass_kg, 1050 * 2.0e-6, 1e-12);
  EXPECT_NEAR(m.total_mass_kg(), 1000 * 0.4e-6 + 1050 * 2.0e-6 + m.membranes[0].mass_kg, 1e-12);
}

TEST(Mesher, SmoothedSphereKeepsQualityAndVolume) {
  // ball of organ a (R = 6 voxels) in tissue t; smoothing must keep every element within the
  // seed's limits and the ball's volume within 3 % of the staircase volume
  const Anatomy an = make_anatomy();
  LabelVolume v;
  const int n = 16;
  const double h = 0.01, R = 0.06;
  v.dims = {n, n, n};
  v.spacing_m = {h, h, h};
  v.origin_m = {-0.075, -0.075, -0.075};
  v.part_names = {"", "t", "a"};
  v.labels.assign(size_t(n * n * n), 1);
  int64_t nball = 0;
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const auto c = v.centre_m(i, j, k);
        if (c[0] * c[0] + c[1] * c[1] + c[2] * c[2] <= R * R) {
          v.labels[size_t(v.index(i, j, k))] = 2;
          ++nball;
        }
      }
  const TorsoModel m = mesh_label_volume(v, an, {}, MeshOptions{});
  EXPECT_GT(m.smoothed_corners, 100);
  for (const auto& q : m.quality) ASSERT_TRUE(within(q, QualityLimits{}));
  EXPECT_NEAR(m.parts[1].mesh_volume_m3 / (double(nball) * h * h * h), 1.0, 0.03);
  // smoothing moves the staircase towards the sphere: the area of the membrane-free boundary
  // is not checked; the ball's volume moves toward 4/3 pi R^3 (within 10 %)
  EXPECT_NEAR(m.parts[1].mesh_volume_m3 / (4.0 / 3.0 * kPi * R * R * R), 1.0, 0.10);
}

TEST(Mesher, BadInputIsAnError) {
  const Anatomy an = make_anatomy();
  LabelVolume v = two_voxels("t", "kidney");
  try {
    mesh_label_volume(v, an, {}, {});
    FAIL() << "no error";
  } catch (const occusim::fe::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("part 'kidney' (label 2) is not a part of the anatomy file"), std::string::npos)
        << e.what();
  }
  v.labels = {0, 0};
  EXPECT_THROW(mesh_label_volume(v, an, {}, {}), occusim::fe::InputError);
  v.labels = {1, 1};  // a label index beyond part_names
  v.labels[1] = 7;
  EXPECT_THROW(mesh_label_volume(v, an, {}, {}), occusim::fe::InputError);
  v.labels = {1};
  EXPECT_THROW(mesh_label_volume(v, an, {}, {}), occusim::fe::InputError);
}

// Cortical shells and section-equivalent moduli on a 2 x 1 x 1 bone bar next to a tissue voxel:
// the bone voxel (label 1) has 5 outer faces (the 6th touches the tissue, which gets a shell too:
// the bone's surface) -> 6 membrane shells on the bone's own nodes (shared with the core), outward
// normals; masses split by the cortical volume fraction; moduli / alpha^2 (core) and alpha^1.5
// (cortex) with alpha = mesh volume / sampled volume.
TEST(Mesher, CortexShellsShareTheCoreNodesAndSplitTheMass) {
  const auto p = write_anatomy("cortex.yaml", R"(target_mass_kg: 1.0
materials:
  soft: {model: linear_elastic, density: 1000, youngs: 1.0e5, poisson: 0.45}
  core: {model: elastic_plastic, density: 1000, youngs: 4.0e7, poisson: 0.45, yield: 1.8e6}
  shell: {model: elastic_plastic, density: 2000, youngs: 1.0e10, poisson: 0.3, yield: 6.0e7}
thresholds:
  none: {index: none}
parts:
  - {name: t, kind: tissue, material: soft, threshold: none, priority: 10, shapes: [box: {centre: [0, 0, 0], radii: [1, 1, 1]}]}
  - {name: bone, kind: bone, material: core, threshold: none, priority: 20, section: bending,
     cortex: {material: shell, thickness_m: 0.001, volume_fraction: 0.25, source: test},
     shapes: [box: {centre: [3, 0, 0], radii: [1, 1, 1]}]}
)");
  const Anatomy an = read_anatomy(p);
  MeshOptions o;
  o.smooth = false;
  const LabelVolume v = two_voxels("bone", "t");
  const double h = 0.01, V = h * h * h;
  // sampled volume of the bone a quarter of its voxel: alpha = 4
  const TorsoModel m = mesh_label_volume(v, an, {0.0, 0.25 * V, V}, o);
  const MeshPart& b = m.parts[0];
  ASSERT_EQ(b.name, "bone");
  ASSERT_GE(b.cortex_fe_part, 0);
  EXPECT_EQ(b.cortex_quads.size(), 6u);
  const auto& fp = m.model.parts[size_t(b.cortex_fe_part)];
  EXPECT_EQ(fp.num_shells, 6);
  EXPECT_TRUE(fp.shell_membrane);
  EXPECT_DOUBLE_EQ(fp.shell_thickness_m, 0.001);
  EXPECT_EQ(m.model.num_nodes(), 12);  // the shells add no node: cortex and core share nodes
  // masses: cortex 25 % of sampled volume x 2000, core 75 % x 1000
  EXPECT_NEAR(b.cortex_mass_kg, 0.25 * 0.25 * V * 2000, 1e-12);
  EXPECT_NEAR(b.mass_kg, 0.75 * 0.25 * V * 1000, 1e-12);
  EXPECT_NEAR(m.total_mass_kg(), b.mass_kg + b.cortex_mass_kg + V * 1000, 1e-12);
  double nodal = 0;
  for (double mi : m.model.mass) nodal += mi;
  EXPECT_NEAR(nodal, m.total_mass_kg(), 1e-9 * m.total_mass_kg());
  // section-equivalent moduli
  EXPECT_NEAR(b.modulus_factor, 1.0 / 16.0, 1e-12);
  EXPECT_NEAR(b.cortex_modulus_factor, 1.0 / 8.0, 1e-12);
  EXPECT_NEAR(m.model.materials[size_t(m.model.parts[size_t(b.fe_part)].material)].youngs, 4.0e7 / 16, 1e-3);
  EXPECT_NEAR(m.model.materials[size_t(fp.material)].youngs, 1.0e10 / 8, 1.0);
  // outward normals: (x3 - x1) x (x4 - x2) points away from the bone voxel's centre (5, 5, 5) mm
  for (int32_t s = fp.first_shell; s < fp.first_shell + fp.num_shells; ++s) {
    double X[4][3], c[3] = {0, 0, 0};
    for (int a = 0; a < 4; ++a)
      for (int d = 0; d < 3; ++d) {
        X[a][d] = m.model.X[size_t(3 * m.model.shell_conn[size_t(4 * s + a)] + d)];
        c[d] += 0.25 * X[a][d];
      }
    const double d13[3] = {X[2][0] - X[0][0], X[2][1] - X[0][1], X[2][2] - X[0][2]};
    const double d24[3] = {X[3][0] - X[1][0], X[3][1] - X[1][1], X[3][2] - X[1][2]};
    const double n[3] = {d13[1] * d24[2] - d13[2] * d24[1], d13[2] * d24[0] - d13[0] * d24[2], d13[0] * d24[1] - d13[1] * d24[0]};
    const double out = n[0] * (c[0] - 0.005) + n[1] * (c[1] - 0.005) + n[2] * (c[2] - 0.005);
    EXPECT_GT(out, 0) << "shell " << s;
  }
  // quasi-static variant: a material without a relaxed modulus is unchanged
  o.quasi_static = true;
  const TorsoModel mq = mesh_label_volume(v, an, {0.0, 0.25 * V, V}, o);
  EXPECT_EQ(mq.model.materials[size_t(mq.model.parts[1].material)].youngs, 1.0e5);
}

// Quasi-static variant (MeshOptions::quasi_static): a soft tissue with a relaxed modulus and a
// drained Poisson ratio gets both; the impact model keeps youngs and poisson. A drained ratio
// outside [0, 0.5) is an error naming the file and line.
TEST(Mesher, QuasiStaticVariantUsesTheRelaxedModulusAndTheDrainedPoissonRatio) {
  auto anatomy = [&](const std::string& drained) {
    return write_anatomy("drained.yaml", "target_mass_kg: 1.0\nmaterials:\n"
                        "  soft: {model: linear_elastic, density: 1000, youngs: 1.0e5, poisson: 0.45,\n"
                        "         quasi_static_youngs: 2.0e4, quasi_static_poisson: " + drained + ", quasi_static_source: test}\n"
                        "  core: {model: linear_elastic, density: 1000, youngs: 4.0e7, poisson: 0.45}\n"
                        "thresholds:\n  none: {index: none}\nparts:\n"
                        "  - {name: t, kind: tissue, material: soft, threshold: none, priority: 10, shapes: [box: {centre: [0, 0, 0], radii: [1, 1, 1]}]}\n"
                        "  - {name: bone, kind: bone, material: core, threshold: none, priority: 20, shapes: [box: {centre: [3, 0, 0], radii: [1, 1, 1]}]}\n");
  };
  const Anatomy an = read_anatomy(anatomy("0.2"));
  const LabelVolume v = two_voxels("bone", "t");
  const double V = 1e-6;
  MeshOptions o;
  o.smooth = false;
  for (const bool qs : {false, true}) {
    o.quasi_static = qs;
    const TorsoModel m = mesh_label_volume(v, an, {0.0, V, V}, o);
    const int t = m.model.find_part("t"), bone = m.model.find_part("bone");
    const auto& soft = m.model.materials[size_t(m.model.parts[size_t(t)].material)];
    EXPECT_EQ(soft.youngs, qs ? 2.0e4 : 1.0e5);
    EXPECT_EQ(soft.poisson, qs ? 0.2 : 0.45);
    const auto& core = m.model.materials[size_t(m.model.parts[size_t(bone)].material)];
    EXPECT_EQ(core.poisson, 0.45);  // no drained value: unchanged in both
  }
  std::string msg;
  try {
    read_anatomy(anatomy("0.5"));
  } catch (const std::exception& e) {
    msg = e.what();
  }
  EXPECT_NE(msg.find("drained.yaml:4: material 'soft': quasi_static_poisson must be in [0, 0.5)"), std::string::npos) << msg;
  // a curve material: its bulk modulus K = E0 / (3 (1 - 2 nu)) takes the drained ratio too
  MaterialSpec gel;
  gel.model = "table_hyperelastic";
  gel.density = 1000;
  gel.poisson = 0.4995;
  gel.quasi_static_poisson = 0.3;
  gel.strain = {0.0, 0.1};
  gel.stress_Pa = {0.0, 1.0e4};
  EXPECT_NEAR(make_material(gel, "gel", 1.0, false).bulk, 1e5 / (3 * (1 - 2 * 0.4995)), 1e-6);
  EXPECT_NEAR(make_material(gel, "gel", 1.0, true).bulk, 1e5 / (3 * (1 - 2 * 0.3)), 1e-6);
}

// A membrane layer (`shell:`, the skin): a 3 x 3 x 1 block whose outer ring of 8 voxels is the
// layer and whose centre is its container. All 9 voxels become the container's hexahedra; the
// layer is 12 membrane shells (the block's lateral faces, not its top and bottom) of the given
// thickness on the container's nodes, normals outwards, carrying the layer's sampled volume x
// density (density scaled by sampled volume / (area x thickness)). `shell:` without
// outer_layer is an error naming the file and line.
TEST(Mesher, MembraneLayerIsShellsOnTheContainersLateralFaces) {
  auto anatomy = [&](const std::string& outer) {
    return write_anatomy("layer.yaml", "target_mass_kg: 1.0\nmaterials:\n"
                        "  soft: {model: linear_elastic, density: 1000, youngs: 1.0e5, poisson: 0.45}\n"
                        "  skin: {model: linear_elastic, density: 900, youngs: 3.0e6, poisson: 0.45}\n"
                        "thresholds:\n  none: {index: none}\nparts:\n"
                        "  - {name: flesh, kind: tissue, material: soft, threshold: none, priority: 10, shapes: [box: {centre: [0, 0, 0], radii: [1, 1, 1]}]}\n"
                        "  - {name: skin, kind: tissue, material: skin, threshold: none, inside: flesh, priority: 20," +
                            outer + "\n     shell: {thickness_m: 0.002}, shapes: [box: {centre: [0, 0, 0], radii: [1, 1, 1]}]}\n");
  };
  const Anatomy an = read_anatomy(anatomy(" outer_layer: true,"));
  LabelVolume v;
  v.dims = {3, 3, 1};
  v.spacing_m = {0.01, 0.01, 0.01};
  v.origin_m = {0.005, 0.005, 0.005};
  v.part_names = {"", "flesh", "skin"};
  v.labels = {2, 2, 2, 2, 1, 2, 2, 2, 2};
  MeshOptions o;
  o.smooth = false;
  const double Vskin = 8 * 0.002 * 1e-4;  // sampled layer volume passed to the mesher, m^3
  const TorsoModel m = mesh_label_volume(v, an, {0.0, 9e-6 - Vskin, Vskin}, o);
  ASSERT_EQ(m.parts.size(), 1u);
  EXPECT_EQ(m.parts[0].name, "flesh");
  EXPECT_EQ(m.parts[0].elements, 9);
  EXPECT_EQ(m.model.num_elements(), 9);
  const MeshMembrane* skin = nullptr;
  for (const auto& mm : m.membranes)
    if (mm.name == "skin") skin = &mm;
  ASSERT_NE(skin, nullptr);
  EXPECT_EQ(skin->quads.size(), 12u);
  EXPECT_NEAR(skin->area_m2, 12e-4, 1e-15);
  EXPECT_NEAR(skin->mass_kg, 900 * Vskin, 1e-12);
  EXPECT_EQ(skin->material.youngs, 3.0e6);
  const auto& sp = m.model.parts[size_t(skin->fe_part)];
  EXPECT_TRUE(sp.shell_membrane);
  EXPECT_DOUBLE_EQ(sp.shell_thickness_m, 0.002);
  std::set<int32_t> hex_nodes(m.model.conn.begin(), m.model.conn.end());
  for (int32_t s = sp.first_shell; s < sp.first_shell + sp.num_shells; ++s) {
    double X[4][3], c[3] = {0, 0, 0};
    for (int a = 0; a < 4; ++a) {
      const int32_t n = m.model.shell_conn[size_t(4 * s + a)];
      EXPECT_TRUE(hex_nodes.count(n));
      for (int d = 0; d < 3; ++d) {
        X[a][d] = m.model.X[size_t(3 * n + d)];
        c[d] += 0.25 * X[a][d];
      }
    }
    EXPECT_NEAR(c[2], 0.005, 1e-12) << "a lateral face";
    const double d13[3] = {X[2][0] - X[0][0], X[2][1] - X[0][1], X[2][2] - X[0][2]};
    const double d24[3] = {X[3][0] - X[1][0], X[3][1] - X[1][1], X[3][2] - X[1][2]};
    const double n[3] = {d13[1] * d24[2] - d13[2] * d24[1], d13[2] * d24[0] - d13[0] * d24[2], d13[0] * d24[1] - d13[1] * d24[0]};
    EXPECT_GT(n[0] * (c[0] - 0.015) + n[1] * (c[1] - 0.015), 0) << "outward normal, shell " << s;
  }
  std::string msg;
  try {
    read_anatomy(anatomy(""));
  } catch (const std::exception& e) {
    msg = e.what();
  }
  EXPECT_NE(msg.find("layer.yaml:10: part 'skin': shell needs outer_layer: true"), std::string::npos) << msg;
}
