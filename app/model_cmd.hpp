// `occusim model`: builds the AM50 torso FE model from the anatomy file (or a labelled CT
// segmentation: NIfTI-1 label map + mapping file) at a chosen element size and writes the model
// report (model_report.txt, model_report.json) and ParaView files (torso.vtu coloured by part,
// membranes.vtu). See docs/torso-model.md.
#pragma once
#include <string>

namespace occusim::app {

struct ModelCmdOptions {
  std::string size = "10mm";     // 20mm | 10mm | 5mm | a number in mm
  std::string anatomy;           // default: models/am50_torso.yaml
  std::string label_map, mapping;  // CT route (both or neither)
  std::string output_dir = "out/model";
  bool no_smooth = false;
  std::string organ_interfaces = "sliding";  // sliding | shared (models::MeshOptions)
  bool quiet = false;
};

// Element size in metres from "20mm", "10", "7.5 mm"; throws fe::InputError on bad text.
double parse_element_size(const std::string& text);

int run_model(const ModelCmdOptions& opt);

}  // namespace occusim::app
