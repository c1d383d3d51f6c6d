// One shard of a Monte Carlo verification split into a job array
// (`usvtune verify --shard i/N`, docs/scale_out.md "Slurm: a job array"):
// the runs of draw block i of N, the same contiguous blocks an MPI job's
// ranks take (ContiguousBlock, analysis/scenario_partition.h), and what
// `usvtune merge` needs to check that the shards belong together and to
// rebuild the outputs one `verify` would have written.
//
// DIR/verify_shard.json:
//   {"format": "usvtune-verify-shard-1", "config": …, "gains": …,
//    "variant": …, "samples": n, "seed": s, "config_hash": "fnv1a64:…",
//    "shard": i, "shards": N, "first": a, "end": b, "runs": [[…], …]}
// Each run is one array of its fields in a fixed order (verify_shard.cc),
// each double in the shortest form that reads back to the same bits, NaN
// and ±inf as the strings "nan", "inf", "-inf" (JSON has no such number):
// the merged results are the same doubles as one run's.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "analysis/monte_carlo.h"
#include "io/verification/verify_config_reader.h"

namespace usvtune {

inline constexpr const char* kVerifyShardFile = "verify_shard.json";

struct VerifyShard {
  std::string config;               // --config as given (verify.json records it so)
  std::string gains;                // --gains as given; empty: the config's controller
  std::string variant;              // --variant; empty: the config's observer
  long long samples = 0;            // draws of the whole campaign
  std::uint64_t seed = 0;           // uncertainty.seed
  std::string config_hash;          // VerifyConfigHash
  int shard = 0;                    // i of 0 … shards − 1
  int shards = 1;                   // N
  std::vector<MonteCarloRun> runs;  // draws ContiguousBlock(samples, shards, shard), in order
};

// "fnv1a64:<16 hex digits>" of the resolved config and uncertainty and of
// the bytes of every input file (the config, the hull, what the scenario
// reads) and of the gains file (empty: none): equal hashes, the same draws
// and the same runs. Throws ConfigError when a file cannot be read.
std::string VerifyConfigHash(const VerifyConfig& config, const std::string& gains_path);

// Writes `file` through AtomicFile; throws OutputError.
void WriteVerifyShard(const std::filesystem::path& file, const VerifyShard& shard);

// Reads and checks one shard file: every field present and of its type,
// 0 ≤ shard < shards, as many runs as its block. Throws ConfigError
// "<file>: <field>: <what was expected>".
VerifyShard ReadVerifyShard(const std::string& file);

}  // namespace usvtune
