#include "apps/merge_command.h"

#include <filesystem>
#include <iostream>
#include <map>
#include <memory>

#include "apps/cli_checks.h"
#include "apps/exit_codes.h"
#include "apps/verify_command.h"
#include "io/json_path.h"
#include "io/verification/verify_shard.h"

namespace usvtune::cli {
namespace {

namespace fs = std::filesystem;

// A shard argument: its directory's verify_shard.json, or the file itself.
std::string ShardFile(const std::string& arg) {
  return fs::is_directory(arg) ? (fs::path(arg) / kVerifyShardFile).string() : arg;
}

// The field of `s` that differs from `ref`'s, with both values; empty when
// the two belong to the same campaign.
std::string Mismatch(const VerifyShard& s, const VerifyShard& ref) {
  const auto text = [](const std::string& v) { return "\"" + v + "\""; };
  if (s.config_hash != ref.config_hash)
    return "config_hash " + s.config_hash + " differs from " + ref.config_hash;
  if (s.config != ref.config)
    return "config " + text(s.config) + " differs from " + text(ref.config);
  if (s.gains != ref.gains) return "gains " + text(s.gains) + " differs from " + text(ref.gains);
  if (s.variant != ref.variant)
    return "variant " + text(s.variant) + " differs from " + text(ref.variant);
  if (s.seed != ref.seed)
    return "seed " + std::to_string(s.seed) + " differs from " + std::to_string(ref.seed);
  if (s.samples != ref.samples)
    return "samples " + std::to_string(s.samples) + " differs from " + std::to_string(ref.samples);
  if (s.shards != ref.shards)
    return "shards " + std::to_string(s.shards) + " differs from " + std::to_string(ref.shards);
  return "";
}

// Reads and checks the shards: one campaign, every i of N once. Throws
// ConfigError naming the file and what is wrong.
std::vector<VerifyShard> ReadShards(const std::vector<std::string>& files) {
  std::vector<VerifyShard> shards;
  for (const std::string& f : files) shards.push_back(ReadVerifyShard(f));
  const VerifyShard& ref = shards.front();
  std::map<int, std::size_t> by_index;
  for (std::size_t k = 0; k < shards.size(); ++k) {
    if (const std::string why = Mismatch(shards[k], ref); !why.empty())
      throw ConfigError(files[k] + ": not a shard of the campaign of " + files[0] + ": " + why);
    const auto [it, fresh] = by_index.emplace(shards[k].shard, k);
    if (!fresh)
      throw ConfigError(files[k] + ": shard " + std::to_string(shards[k].shard) + "/" +
                        std::to_string(ref.shards) + " is given twice (also " + files[it->second] +
                        ")");
  }
  std::string missing;
  for (int i = 0; i < ref.shards; ++i)
    if (!by_index.count(i))
      missing +=
          (missing.empty() ? "" : ", ") + std::to_string(i) + "/" + std::to_string(ref.shards);
  if (!missing.empty())
    throw ConfigError(files[0] + ": shard " + missing + " missing: merge needs each of the " +
                      std::to_string(ref.shards) + " shards once");
  std::vector<VerifyShard> ordered;
  for (const auto& [i, k] : by_index) ordered.push_back(std::move(shards[k]));
  return ordered;
}

}  // namespace

Subcommand AddMergeCommand(CLI::App& parent) {
  auto flags = std::make_shared<MergeFlags>();
  CLI::App* cmd = parent.add_subcommand(
      "merge",
      "Merge the shards of `usvtune verify --shard i/N` (a job array) into the outputs one "
      "`usvtune verify` would have written, the same bytes.");
  cmd->add_option("shards", flags->shards,
                  "The N shard directories (each with its verify_shard.json), in any order")
      ->required()
      ->type_name("DIR")
      ->check(NonEmptyPath());
  cmd->add_option("-o,--out", flags->out,
                  "Output directory, replaced as a whole, as `usvtune verify --out`: verify.json, "
                  "runs.csv, report.md, worst_draw.json, figures/")
      ->type_name("DIR")
      ->check(NonEmptyPath());
  cmd->add_flag("--no-plots", flags->no_plots, "Do not run the plot script");
  cmd->add_flag("-q,--quiet", flags->quiet, "Nothing on stdout");
  cmd->footer(
      "The shards name their config and gains files as verify was given them: run merge from "
      "the same directory. Shards of different campaigns (config hash, config, gains, variant, "
      "seed, samples, N), a shard given twice or missing, or a config changed since the shards "
      "ran: exit 2, nothing written.");
  return {cmd, [flags] { return RunMerge(*flags); }};
}

int RunMerge(const MergeFlags& flags) {
  std::vector<std::string> files;
  for (const std::string& a : flags.shards) files.push_back(ShardFile(a));
  std::vector<VerifyShard> shards;
  try {
    shards = ReadShards(files);
  } catch (const ConfigError& e) {
    std::cerr << "usvtune merge: error: " << e.what() << "\n";
    return kExitUsage;
  }
  const VerifyShard& ref = shards.front();
  VerifyFlags verify;
  verify.config = ref.config;
  verify.gains = ref.gains;
  verify.variant = ref.variant;
  verify.samples = ref.samples;
  verify.out = flags.out;
  verify.no_plots = flags.no_plots;
  verify.quiet = flags.quiet;
  std::vector<NamedPath> shard_inputs;
  for (const std::string& f : files) shard_inputs.push_back({"the shard file", f});
  VerifyInputs in;
  std::string error = LoadVerifyInputs(verify, "merge", shard_inputs, &in);
  if (error.empty()) {
    try {
      const std::string hash = VerifyConfigHash(*in.config, verify.gains);
      if (hash != ref.config_hash)
        error = "usvtune merge: error: " + ref.config +
                ": its files changed since the shards ran "
                "(config hash " +
                hash + ", the shards' " + ref.config_hash + "): rerun the shards";
    } catch (const ConfigError& e) {
      error = std::string("usvtune merge: error: ") + e.what();
    }
  }
  if (error.empty() && static_cast<long long>(in.draws.size()) != ref.samples)
    error = "usvtune merge: error: " + ref.config + ": " + std::to_string(in.draws.size()) +
            " draws, the shards' " + std::to_string(ref.samples);
  if (!error.empty()) {
    std::cerr << error << "\n";
    return kExitUsage;
  }
  std::vector<MonteCarloRun> runs;
  for (const VerifyShard& s : shards) runs.insert(runs.end(), s.runs.begin(), s.runs.end());
  return ReportVerify(verify, in, runs);
}

}  // namespace usvtune::cli
