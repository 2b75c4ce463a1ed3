// Anatomy reader, shapes and rasteriser (models/anatomy.hpp) on small inline anatomy files.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "occusim/fe/error.hpp"
#include "occusim/models/anatomy.hpp"

using namespace occusim::models;

namespace {
constexpr double kPi = 3.14159265358979323846;

std::string write_tmp(const std::string& name, const std::string& text) {
  const auto dir = std::filesystem::temp_directory_path() / "occusim_test_anatomy";
  std::filesystem::create_directories(dir);
  const auto p = dir / name;
  std::ofstream(p) << text;
  return p.string();
}

// A box of flesh holding a sphere "ball" (organ) and a thin plate; lines numbered for the tests.
const char* kHeader = R"(target_mass_kg: 1.0
materials:
  soft: {model: linear_elastic, density: 1000, youngs: 1.0e5, poisson: 0.45}
thresholds:
  none: {index: none}
parts:
  - name: flesh
    kind: tissue
    material: soft
    threshold: none
    priority: 10
    shapes:
      - box: {centre: [0, 0, 0], radii: [0.1, 0.1, 0.1]}
)";

std::string ball(const std::string& name, double x, double r, int priority = 30) {
  return "  - name: " + name + "\n    kind: organ\n    material: soft\n    threshold: none\n    inside: flesh\n" +
         "    priority: " + std::to_string(priority) + "\n    shapes:\n      - ellipsoid: {centre: [" + std::to_string(x) +
         ", 0, 0], radii: [" + std::to_string(r) + ", " + std::to_string(r) + ", " + std::to_string(r) + "]}\n";
}

template <class F>
std::string error_of(F f) {
  try {
    f();
  } catch (const occusim::fe::InputError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(Shapes, PrimitivesContainTheirPoints) {
  Shape t;
  t.kind = Shape::Kind::Tube;
  t.points = {{0, 0, 0}, {1, 0, 0}};
  t.point_radius = {0.1, 0.2};
  t.finish();
  EXPECT_TRUE(t.contains({0.5, 0.14, 0}));   // radius 0.15 at the middle
  EXPECT_FALSE(t.contains({0.5, 0.16, 0}));
  Shape l;
  l.kind = Shape::Kind::Loft;
  l.sections = {{0, 0, 1, 2, 2}, {1, 0, 1, 2, 2}};
  l.layer_m = 0.1;
  l.finish();
  EXPECT_TRUE(l.contains({0.95, 0, 0.5}));   // in the outer 0.1 layer
  EXPECT_FALSE(l.contains({0.5, 0, 0.5}));   // inside the layer
  EXPECT_FALSE(l.contains({1.05, 0, 0.5}));  // outside
  Shape c;
  c.kind = Shape::Kind::Column;
  c.z_top = 1;
  c.z_bottom = 0;
  c.count = 2;
  c.gap_fraction = 0.2;
  c.col_cx = {0, 0};
  c.col_rx = {0.1, 0.1};
  c.col_ry = {0.1, 0.1};
  c.finish();
  EXPECT_TRUE(c.contains({0, 0, 0.75}));     // body of segment 1 (1.0 .. 0.6)
  EXPECT_FALSE(c.contains({0, 0, 0.55}));    // its disc gap (0.6 .. 0.5)
  c.select_gap = true;
  EXPECT_TRUE(c.contains({0, 0, 0.55}));
}

TEST(Rasterise, SampledVolumeOfASphereIsAnalytic) {
  const std::string path = write_tmp("sphere.yaml", std::string(kHeader) + ball("ball", 0.0, 0.05));
  const Anatomy a = read_anatomy(path);
  // 2.5 mm samples: the staircase error of a sphere of radius 50 mm is well below 1 %.
  for (double h : {0.02, 0.01}) {
    const Rasterised r = rasterise(a, h);
    const double v_ball = 4.0 / 3.0 * kPi * std::pow(0.05, 3);
    EXPECT_NEAR(r.sampled_volume_m3[2] / v_ball, 1.0, 0.01) << "h = " << h;
    EXPECT_NEAR(r.sampled_volume_m3[1] + r.sampled_volume_m3[2], 0.008, 0.008 * 0.01);
    int64_t n_ball = 0;
    for (auto l : r.volume.labels) n_ball += l == 2;
    // majority rule: the voxel volume of a sphere of R = 2.5 h (5 h) errs by up to ~0.3 h / R:
    // 15 % at h = 20 mm, 8 % at 10 mm
    EXPECT_NEAR(double(n_ball) * h * h * h / v_ball, 1.0, h > 0.015 ? 0.15 : 0.08) << "h = " << h;
  }
}

TEST(Rasterise, HigherPriorityCutsAndEqualPriorityOverlapIsAnError) {
  // two balls overlapping by a lens: with a priority difference it is an intended cut
  const std::string ok = write_tmp("cut.yaml", std::string(kHeader) + ball("a", -0.02, 0.04, 30) + ball("b", 0.02, 0.04, 31));
  const Rasterised r = rasterise(read_anatomy(ok), 0.01);
  const double v = 4.0 / 3.0 * kPi * std::pow(0.04, 3);
  // lens of two spheres radius R at distance d: pi (4R + d)(2R - d)^2 / 12
  const double lens = kPi * (4 * 0.04 + 0.04) * std::pow(2 * 0.04 - 0.04, 2) / 12;
  EXPECT_NEAR(r.sampled_volume_m3[3] / v, 1.0, 0.01);              // b (priority 31) is whole
  EXPECT_NEAR(r.sampled_volume_m3[2] / (v - lens), 1.0, 0.02);     // a loses the lens
  // equal priority: error naming the file and the line of part a (line 14 of the file)
  const std::string bad = write_tmp("overlap.yaml", std::string(kHeader) + ball("a", -0.02, 0.04) + ball("b", 0.02, 0.04));
  const std::string msg = error_of([&] { rasterise(read_anatomy(bad), 0.01); });
  EXPECT_NE(msg.find("overlap.yaml:14: part 'a' overlaps part 'b' (line 22)"), std::string::npos) << msg;
}

TEST(Rasterise, PartOutsideItsContainerIsAnError) {
  const std::string bad = write_tmp("outside.yaml", std::string(kHeader) + ball("ball", 0.09, 0.05));
  const std::string msg = error_of([&] { rasterise(read_anatomy(bad), 0.01); });
  EXPECT_NE(msg.find("outside.yaml:14: part 'ball' lies"), std::string::npos) << msg;
  EXPECT_NE(msg.find("outside its container 'flesh'"), std::string::npos) << msg;
}

TEST(Rasterise, ThinPartKeepsItsMassAndGetsVoxels) {
  // a 5 mm plate (two sample layers of 2.5 mm) in 10 mm voxels: the majority rule alone would drop it
  const std::string plate = std::string(kHeader) +
                            "  - name: plate\n    kind: bone\n    material: soft\n    threshold: none\n    inside: flesh\n"
                            "    priority: 50\n    thin: true\n    shapes:\n      - box: {centre: [0, 0, 0.0], radii: [0.05, 0.05, 0.0025]}\n";
  const Rasterised r = rasterise(read_anatomy(write_tmp("plate.yaml", plate)), 0.01);
  // exact up to the samples on the plate's edges (2 % of its area)
  EXPECT_NEAR(r.sampled_volume_m3[2], 0.1 * 0.1 * 0.005, 0.1 * 0.1 * 0.005 * 0.02);
  int64_t n = 0;
  for (auto l : r.volume.labels) n += l == 2;
  EXPECT_GE(n, 100);  // at least one voxel layer under the 100 x 100 mm plate
}

TEST(AnatomyFile, ErrorsNameFileAndLine) {
  // missing required part
  const std::string req = write_tmp("req.yaml", std::string("required_parts: [flesh, liver]\n") + kHeader);
  std::string msg = error_of([&] { read_anatomy(req); });
  EXPECT_NE(msg.find("req.yaml:1: required part 'liver' is not defined"), std::string::npos) << msg;
  // unknown key in a part (line 8 of the header: "kind: tissue" -> "knd")
  std::string text = kHeader;
  text.replace(text.find("kind: tissue"), 4, "knd");
  msg = error_of([&] { read_anatomy(write_tmp("key.yaml", text)); });
  EXPECT_NE(msg.find("key.yaml:8: unknown key 'knd' in part"), std::string::npos) << msg;
  // unknown material
  text = std::string(kHeader) + ball("ball", 0, 0.05);
  text.replace(text.rfind("material: soft"), 14, "material: bone");
  msg = error_of([&] { read_anatomy(write_tmp("mat.yaml", text)); });
  EXPECT_NE(msg.find("mat.yaml:16: part 'ball': unknown material 'bone'"), std::string::npos) << msg;
  // a child whose priority is not above its container's
  msg = error_of([&] { read_anatomy(write_tmp("prio.yaml", std::string(kHeader) + ball("ball", 0, 0.05, 5))); });
  EXPECT_NE(msg.find("prio.yaml:14: part 'ball' (priority 5) must have a higher priority"), std::string::npos) << msg;
  // organ contact floor outside [0, 0.125] (line 1), read when valid
  msg = error_of([&] { read_anatomy(write_tmp("oc.yaml", std::string("organ_contact: {soft_scale: 0.5}\n") + kHeader)); });
  EXPECT_NE(msg.find("oc.yaml:1: organ_contact: soft_scale must be in [0, 0.125]"), std::string::npos) << msg;
  EXPECT_EQ(read_anatomy(write_tmp("oc2.yaml", std::string("organ_contact: {soft_scale: 1.0e-4, damping_ratio: 0.1}\n") + kHeader))
                .organ_contact.soft_scale, 1e-4);
  // YAML syntax error and missing file
  msg = error_of([&] { read_anatomy(write_tmp("syntax.yaml", "parts: [a, b\n")); });
  EXPECT_NE(msg.find("syntax.yaml:"), std::string::npos) << msg;
  msg = error_of([&] { read_anatomy("/nonexistent/anatomy.yaml"); });
  EXPECT_NE(msg.find("cannot open anatomy file"), std::string::npos) << msg;
}
