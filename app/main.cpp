// occusim: the command-line program. Subcommands:
//   demo     FE demo: an elastic block hits a rigid wall (or any FE model given with --model)
//   fit      fit a uniaxial stress-strain table (CSV) to Yeoh hyperelastic constants
//   criteria injury criteria of a channel table (CSV): filtered per SAE J211, printed and written
//   rate     ISO/TS 18571 rating of a simulated curve against a reference curve or a corridor
//   model    build the AM50 torso FE model (anatomy file or CT label map) and write its report
//   run      run a scenario file (multibody occupant, hybrid occupant or FE model) and write its outputs
// Later issues add sweep and compare.
#include <CLI/CLI.hpp>
#include <fmt/core.h>

#include <filesystem>
#include <string>

#include "fe_job.hpp"
#include "injury_cmd.hpp"
#include "run_cmd.hpp"
#include "model_cmd.hpp"
#include "occusim/fe/error.hpp"
#include "occusim/fe/hyperelastic.hpp"
#include "occusim/fe/io.hpp"
#include "occusim/injury/error.hpp"

using namespace occusim;

int main(int argc, char** argv) {
  CLI::App app{"occusim: crash occupant simulator (explicit FE torso + multibody limbs)"};
  app.require_subcommand(1);

  auto* demo = app.add_subcommand("demo", "FE demo: an elastic block hits a rigid wall; writes CSV and ParaView results");
  std::string model_path = std::string(OCCUSIM_SCENARIO_DIR) + "/fe_demo/block_wall.yaml";
  app::FeJobOptions opt;
  demo->add_option("--model", model_path, "FE model (YAML, docs/input-format.md)")->capture_default_str();
  demo->add_option("--out", opt.output_dir, "output directory")->capture_default_str();
  demo->add_option("--threads", opt.threads, "OpenMP threads (0: default)")->capture_default_str();
  demo->add_flag("--quiet", opt.quiet, "print nothing but errors");

  auto* fit = app.add_subcommand("fit", "fit a uniaxial nominal stress-strain table to Yeoh constants (C_i >= 0)");
  std::string table_path, x_col = "strain", y_col = "stress";
  double y_scale = 1.0;
  int order = 3;
  fit->add_option("table", table_path, "CSV file with a strain column (-) and a nominal stress column")->required();
  fit->add_option("--strain-column", x_col, "column of nominal strain (-)")->capture_default_str();
  fit->add_option("--stress-column", y_col, "column of nominal stress")->capture_default_str();
  fit->add_option("--stress-scale", y_scale, "Pa per stress unit of the file (1000 for kPa)")->capture_default_str();
  fit->add_option("--order", order, "Yeoh order (number of terms)")->capture_default_str();

  auto* criteria = app.add_subcommand(
      "criteria", "injury criteria of a channel table (CSV; columns in docs/injury.md), filtered per SAE J211/1");
  app::CriteriaCmdOptions copt;
  criteria->add_option("channels", copt.channels_csv, "channel CSV: time_s or time_ms and <channel>_<unit> columns")
      ->required();
  criteria->add_option("--out", copt.output_dir, "output directory for injury_table.csv")->capture_default_str();
  criteria->add_flag("--prefiltered", copt.prefiltered, "data already filtered to the classes the criteria require");
  criteria->add_flag("--ignore-unknown", copt.ignore_unknown, "skip (and list) columns outside the naming scheme");
  criteria->add_flag("--no-pad", copt.no_pad, "filter without the 10 ms reflected extension at the ends");
  criteria->add_option("--resample-hz", copt.resample_Hz, "resample (linear) to this rate first, for uneven data");
  criteria->add_flag("--quiet", copt.quiet, "print nothing but errors");

  auto* rate = app.add_subcommand("rate", "ISO/TS 18571 rating: corridor, phase, magnitude, slope and overall scores");
  app::RateCmdOptions ropt;
  rate->add_option("files", ropt.files, "REFERENCE.csv SIMULATED.csv (or SIMULATED.csv with --corridor)")
      ->required()
      ->expected(1, 2);
  rate->add_option("--corridor", ropt.corridor_csv, "corridor CSV with lower* and upper* bound columns");
  rate->add_option("--x", ropt.x_column, "abscissa column (default: time_s, time_ms or the first column)");
  rate->add_option("--y", ropt.y_column, "reference value column (default: the only other column)");
  rate->add_option("--sim-y", ropt.sim_y_column, "simulated value column (default: as --y, or the only other)");
  rate->add_option("--lower", ropt.lower_column, "corridor lower bound column");
  rate->add_option("--upper", ropt.upper_column, "corridor upper bound column");
  rate->add_option("--from", ropt.from, "start of the evaluation interval (abscissa units)");
  rate->add_option("--to", ropt.to, "end of the evaluation interval (abscissa units)");
  rate->add_option("--dx", ropt.dx, "grid step (default: the reference's samples or mean step)");
  rate->add_option("--out", ropt.output_csv, "write the scores to this CSV file");

  auto* model = app.add_subcommand("model", "build the AM50 torso FE model (anatomy file or CT label map) and write its report");
  app::ModelCmdOptions mopt;
  model->add_option("--size", mopt.size, "element size: 20mm, 10mm, 5mm or a number in mm")->capture_default_str();
  model->add_option("--anatomy", mopt.anatomy, "anatomy file (default models/am50_torso.yaml)");
  model->add_option("--label-map", mopt.label_map, "NIfTI-1 label map (.nii/.nii.gz) of a CT segmentation");
  model->add_option("--mapping", mopt.mapping, "YAML mapping of the label map's numbers to part names");
  model->add_option("--out", mopt.output_dir, "output directory")->capture_default_str();
  model->add_flag("--no-smooth", mopt.no_smooth, "skip the boundary smoothing");
  model->add_option("--organ-interfaces", mopt.organ_interfaces,
                    "sliding (default: the seed's frictionless organ contacts) or shared (every boundary shares nodes)")
      ->check(CLI::IsMember({"sliding", "shared"}));
  model->add_flag("--quiet", mopt.quiet, "print nothing but errors");

  auto* run = app.add_subcommand("run", "run a scenario (multibody occupant, hybrid occupant or FE model, told by its keys); CSV outputs in --out");
  app::RunCmdOptions runopt;
  run->add_option("scenario", runopt.scenario, "scenario YAML (scenarios/multibody/*.yaml, scenarios/hybrid/*.yaml or an FE model)")->required();
  run->add_option("--out", runopt.output_dir, "output directory")->capture_default_str();
  run->add_option("--end-time", runopt.end_time_s, "end time in s (replaces the scenario's; shortens a run; hybrid: the pulse phase)");
  run->add_option("--settle-time", runopt.settle_time_s, "hybrid scenarios: settling time in s before the pulse (replaces the scenario's)");
  run->add_option("--threads", runopt.threads, "FE: OpenMP threads (0: default)")->capture_default_str();
  run->add_flag("--quiet", runopt.quiet, "print nothing but errors");

  CLI11_PARSE(app, argc, argv);
  try {
    if (*demo) return app::run_fe_job(fe::read_model_yaml(model_path), opt);
    if (*fit) {
      const fe::Table1D t = fe::read_table_csv(table_path, x_col, y_col, 1.0, y_scale);
      const fe::YeohFit f = fe::fit_yeoh(t, order);
      fmt::print("Yeoh fit of {} ({} points), W = sum C_i (I1 - 3)^i:\n", table_path, t.x.size());
      for (size_t i = 0; i < f.c.size(); ++i) fmt::print("  C{}0 = {:.6g} Pa\n", i + 1, f.c[i]);
      fmt::print("  small-strain shear modulus 2 C10 = {:.6g} Pa\n", f.equivalent_shear);
      fmt::print("  fit error: max {:.3f} %, rms {:.3f} % (relative, over the table points)\n", 100 * f.max_rel_error,
                 100 * f.rms_rel_error);
      fmt::print("  strain    table_Pa      fit_Pa\n");
      for (size_t k = 0; k < t.x.size(); ++k)
        if (t.x[k] > 0)
          fmt::print("  {:6.3f} {:11.5g} {:11.5g}\n", t.x[k], t.y[k], fe::yeoh_uniaxial_nominal_stress(f.c, 1 + t.x[k]));
      return 0;
    }
    if (*criteria) return app::run_criteria(copt);
    if (*rate) return app::run_rate(ropt);
    if (*model) return app::run_model(mopt);
    if (*run) return app::run_scenario_cmd(runopt);
  } catch (const fe::InputError& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return 2;
  } catch (const injury::InputError& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return 2;
  } catch (const std::filesystem::filesystem_error& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return 2;
  }
  return 0;
}
