#include "io/output_paths.h"

#include <filesystem>

namespace usvtune {
namespace {

namespace fs = std::filesystem;

// absolute() first: weakly_canonical leaves a relative path whose first
// component does not exist relative.
fs::path Normalized(const std::string& p) {
  std::error_code ec;
  fs::path abs = fs::absolute(p, ec);
  if (ec) return fs::path(p).lexically_normal();
  fs::path canon = fs::weakly_canonical(abs, ec);
  return ec ? abs.lexically_normal() : canon;
}

}  // namespace

bool SameFile(const std::string& a, const std::string& b) {
  std::error_code ec;
  if (fs::exists(a, ec) && fs::exists(b, ec)) {
    const bool same = fs::equivalent(a, b, ec);
    if (!ec) return same;
  }
  return Normalized(a) == Normalized(b);
}

bool InsideDirectory(const std::string& path, const std::string& dir) {
  const fs::path p = Normalized(path), d = Normalized(dir);
  auto pi = p.begin();
  for (auto di = d.begin(); di != d.end(); ++di, ++pi) {
    if (di->empty()) continue;  // a trailing separator
    if (pi == p.end() || *pi != *di) return false;
  }
  return true;
}

std::optional<std::string> FindOutputClash(std::span<const NamedPath> outputs,
                                           std::span<const NamedPath> inputs) {
  for (std::size_t i = 0; i < outputs.size(); ++i) {
    const NamedPath& out = outputs[i];
    if (out.path.empty()) continue;
    for (const NamedPath& in : inputs)
      if (!in.path.empty() && SameFile(out.path, in.path))
        return out.role + " " + out.path + " is " + in.role + " (" + in.path +
               "): it would be overwritten";
    for (std::size_t j = i + 1; j < outputs.size(); ++j)
      if (!outputs[j].path.empty() && SameFile(out.path, outputs[j].path))
        return out.role + " and " + outputs[j].role + " name the same file: " + out.path;
  }
  return std::nullopt;
}

std::optional<std::string> FindInputInsideOutputDirectory(const NamedPath& dir,
                                                          std::span<const NamedPath> inputs) {
  if (dir.path.empty()) return std::nullopt;
  for (const NamedPath& in : inputs)
    if (!in.path.empty() && InsideDirectory(in.path, dir.path))
      return in.role + " (" + in.path + ") lies inside " + dir.role + " " + dir.path +
             ", which is replaced as a whole";
  return std::nullopt;
}

}  // namespace usvtune
