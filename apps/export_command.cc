#include "apps/export_command.h"

#include <cmath>
#include <iostream>
#include <memory>

#include "apps/cli_checks.h"
#include "apps/exit_codes.h"
#include "apps/stop_signals.h"
#include "io/atomic_file.h"
#include "io/config_reader.h"
#include "io/export/export_format.h"
#include "io/hull_params_file.h"

namespace usvtune::cli {
Subcommand AddExportCommand(CLI::App& parent) {
  auto flags = std::make_shared<ExportFlags>();
  CLI::App* cmd = parent.add_subcommand(
      "export",
      "Write the designed discrete controller (A_d, B_d, L, gains, limits, Ts per channel; "
      "SPEC §14) of a tuned variant or a config, as the runtime's JSON controller file, a C "
      "header for runtime/usvtune_runtime.h, a ROS 2 parameter file or a MATLAB script.");
  AddControllerSourceOptions(cmd, &flags->source);
  cmd->add_option("-f,--format", flags->format, "json | c-header | ros2-yaml | matlab")
      ->required()
      ->type_name("FORMAT");
  cmd->add_option("-o,--out", flags->out, "The file to write")
      ->required()
      ->type_name("FILE")
      ->check(NonEmptyPath());
  cmd->add_option("--node-name", flags->node_name,
                  "ros2-yaml: the node the parameters belong to (default usvtune_controller)")
      ->type_name("NAME");
  cmd->add_option("--hull", flags->hull,
                  "A hull.json of `usvtune identify`: also write its VRX/Gazebo coefficients "
                  "and Fossen M, D block (needs --rigid-mass and --rigid-inertia)")
      ->type_name("FILE")
      ->check(NonEmptyPath());
  cmd->add_option("--rigid-mass", flags->rigid_mass,
                  "With --hull: the rigid-body mass of the simulator's link [kg]; VRX's added "
                  "mass is m11 - it, m22 - it")
      ->type_name("KG");
  cmd->add_option("--rigid-inertia", flags->rigid_inertia,
                  "With --hull: the link's yaw inertia I_z [kg m^2]; nDotR = m33 - it")
      ->type_name("KG_M2");
  cmd->add_flag("-q,--quiet", flags->quiet, "Do not print what was written");
  cmd->footer(
      "Exit status 2 and nothing written on a bad input: a gains file that is not a tune "
      "results file, a variant it does not hold, an unknown format, a missing --out. The "
      "output is written atomically.");
  return {cmd, [flags] { return RunExport(*flags); }};
}

int RunExport(const ExportFlags& flags) {
  const char* kPrefix = "usvtune export: error: ";
  const StopSignals signals(StopSignals::Mode::kExitNow);
  std::string text;
  try {
    CheckExportFormat(flags.format, flags.node_name);
    if (flags.hull.empty() && (flags.rigid_mass || flags.rigid_inertia))
      throw ConfigError("--rigid-mass, --rigid-inertia: only with --hull");
    const ControllerSource src = LoadControllerSource(flags.source);
    ExportInfo info{src.source, src.variant, std::nullopt, flags.hull};
    std::vector<NamedPath> inputs = src.input_files;
    if (!flags.hull.empty()) {
      if (!flags.rigid_mass || !flags.rigid_inertia)
        throw ConfigError("--hull " + flags.hull +
                          ": give --rigid-mass and --rigid-inertia, the link's own mass and "
                          "yaw inertia, which the added-mass coefficients are relative to");
      for (const double x : {*flags.rigid_mass, *flags.rigid_inertia})
        if (!std::isfinite(x) || x < 0.0)
          throw ConfigError("--rigid-mass, --rigid-inertia: must be finite and >= 0");
      info.hull =
          HullExport{ReadHullParamsFile(flags.hull), *flags.rigid_mass, *flags.rigid_inertia};
      inputs.push_back({"the --hull file", flags.hull});
    }
    const NamedPath outputs[] = {{"--out", flags.out}};
    if (const auto clash = FindOutputClash(outputs, inputs)) throw ConfigError(*clash);
    text = ExportText(src.params, info, flags.format, flags.node_name);
  } catch (const ConfigError& e) {
    std::cerr << kPrefix << e.what() << "\n";
    return kExitUsage;
  }
  try {
    WriteFileAtomically(flags.out, text);
  } catch (const OutputError& e) {
    std::cerr << kPrefix << e.what() << "\n";
    return kExitFailure;
  }
  if (!flags.quiet) std::cout << "wrote " << flags.out << " (" << flags.format << ")\n";
  return kExitOk;
}

}  // namespace usvtune::cli
