// Guards against an output that would replace one of the command's inputs:
// `simulate -c p.json -o p.json`, `identify --log exp.csv -o exp.csv`, or
// the same file spelled `./p.json`, through `..` or through a symlink.
// Every command checks its outputs against every file it reads (config,
// log, params_file, input_csv, gains, reference file) before doing any
// work, and against each other.
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <span>
#include <string>
#include <string_view>

namespace usvtune {

// A path and what it is for the user ("--out", "the config file",
// "vessel.params_file"), to compose the message.
struct NamedPath {
  std::string role;
  std::string path;
};

// True when `a` and `b` name the same file: the same inode when both
// exist (hard links and symlinks included), else the same normalized
// absolute path with symlinks in the existing prefix resolved.
bool SameFile(const std::string& a, const std::string& b);

// True when `path` lies inside the directory `dir` (or is it).
bool InsideDirectory(const std::string& path, const std::string& dir);

// The first clash, as a message, or nullopt:
//   "--out p.json is the config file (p.json): it would be overwritten"
//   "--out and --summary name the same file: x"
// Empty output paths are skipped (the option was not given).
std::optional<std::string> FindOutputClash(std::span<const NamedPath> outputs,
                                           std::span<const NamedPath> inputs);

// For an output directory that is replaced as a whole (bench --out DIR):
// the first input that lies inside it, as a message, or nullopt.
std::optional<std::string> FindInputInsideOutputDirectory(const NamedPath& dir,
                                                          std::span<const NamedPath> inputs);

// JSON text is UTF-8 (RFC 8259 §8.1), and a file name need not be: a path
// that an output records (the config path, a resolved input_csv) is checked
// before the work, so that a run is not lost to a write that must fail.
bool IsValidUtf8(std::string_view s);

// `s` for a message: every byte of an ill-formed sequence as \xHH.
std::string ShowBytes(std::string_view s);

// The first of `texts` that is not valid UTF-8, as `<role> "<ShowBytes>"`,
// or nullopt.
std::optional<std::string> FindNonUtf8(std::span<const NamedPath> texts);

// The same for every key and string of `doc`: `<role>: <json path>
// "<ShowBytes>"`, e.g. `the resolved config: controller.input_csv "/d/\xFF/u.csv"`.
std::optional<std::string> FindNonUtf8(const nlohmann::json& doc, const std::string& role);
std::optional<std::string> FindNonUtf8(const nlohmann::ordered_json& doc, const std::string& role);

}  // namespace usvtune
