// `usvtune merge`: the shards of a verify split into a job array
// (`usvtune verify --shard i/N`, io/verification/verify_shard.h) into the
// outputs one `verify` would have written, byte for byte
// (docs/scale_out.md "Slurm: a job array").
#pragma once

#include <string>
#include <vector>

#include "apps/subcommand.h"

namespace usvtune::cli {

struct MergeFlags {
  std::vector<std::string> shards;  // shard directories (or verify_shard.json files)
  std::string out;                  // --out DIR; empty: print only
  bool no_plots = false;            // --no-plots
  bool quiet = false;               // --quiet: nothing on stdout
};

Subcommand AddMergeCommand(CLI::App& parent);

int RunMerge(const MergeFlags& flags);

}  // namespace usvtune::cli
