// The options `kneesim run` and `kneesim sweep` share.
#include "run_options.h"

#include "kneesim/workflow/run_inputs.h"
#include "resources.h"

namespace kneesim::app {

void AddRunOptions(CLI::App* command, const std::shared_ptr<RunOptions>& options) {
  CLI::Option* activity =
      command->add_option("--activity", options->activity, "knee-bend, sit-down or stand-up (shipped reconstructions of in-vivo loads) or rig-squat (a cadaver knee rig's squat, from its statics)")
          ->capture_default_str();
  CLI::Option* loads =
      command->add_option("--loads", options->loads, "a load file instead of an activity (see README, Load files)");
  activity->excludes(loads);  // one source of loads: naming both is a contradiction
  command->add_option("--implant", options->implant,
                      "kneesim-uc-size3|4|5 (committed), generated:SIZE (built now), gc6 (../shared "
                      "Grand Challenge 6 implant), or an implant.toml")
      ->capture_default_str();
  command->add_option("--config", options->config, "model configuration file (TOML; `kneesim parameters` prints a complete one)");
  command->add_option("--set", options->sets, "override a parameter: KEY=VALUE (repeatable)");
  command->add_option("--body-weight-N", options->body_weight_N, "body weight for %BW load columns")
      ->capture_default_str();
  command->add_option("--side", options->side, "knee side of the load file: right or left")->capture_default_str();
  command->add_option("--force-on", options->force_on, "the load file's forces act on the femur or the tibia")
      ->capture_default_str();
  command->add_flag("--quiet", options->quiet, "no progress display");
  command->add_flag("--strict", options->strict,
                    "a plausibility warning (contact force off its load by 10 % and 50 N, insert 50 mm or "
                    "patella 60 mm from its start, or an implant placement check before the solve) is an error: "
                    "the run stops there, keeps what it solved, exit 8");
  command->add_flag("--no-placement-check", options->no_placement_check,
                    "skip the implant placement checks before the solve (kneesim implant-info shows them), for an "
                    "implant placed off on purpose");
}

RunRequest BuildRunRequest(const RunOptions& o) {
  RunInputs in;
  in.activity = o.activity;
  in.loads = o.loads;
  in.load_options.body_weight_N = o.body_weight_N;
  in.load_options.side = ParseKneeSide(o.side, "--side");
  in.load_options.force_acts_on = ParseForceActsOn(o.force_on, "--force-on");
  in.implant = o.implant;
  in.configuration = o.config;
  in.overrides = o.sets;
  in.strict_plausibility = o.strict;
  in.check_placement = !o.no_placement_check;
  return ::kneesim::BuildRunRequest(in, {DataDir(), SharedDir()});
}

}  // namespace kneesim::app
