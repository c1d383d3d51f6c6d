#include "apps/controller_source.h"

#include "apps/cli_checks.h"

namespace usvtune::cli {

void AddControllerSourceOptions(CLI::App* cmd, ControllerSourceFlags* f) {
  cmd->add_option("-g,--gains", f->gains,
                  "Results file of `usvtune tune --out`: the variant's tuned gains on its "
                  "best_config (or on --config)")
      ->type_name("FILE")
      ->check(NonEmptyPath());
  cmd->add_option("-c,--config", f->config,
                  "JSON scenario config whose ADRC is used (with --gains: the scenario the "
                  "gains are applied to)")
      ->type_name("FILE")
      ->check(NonEmptyPath());
  cmd->add_option("--variant", f->variant,
                  "The variant of the --gains file (LESO, GESO, HESO, NLESO, NGESO, NHESO); "
                  "default: the file's best")
      ->type_name("NAME");
  cmd->add_option("--set", f->sets,
                  "Override one config value before validation, as for simulate "
                  "(--set controller.observer_form=predictive); repeatable")
      ->type_name("PATH=VALUE")
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
}

}  // namespace usvtune::cli
