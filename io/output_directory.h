// An output directory that a command writes as a whole (`bench`, `verify`
// and `analyze --out DIR`): it is built in a staging directory beside DIR
// and swapped in at the end, so that DIR is at every instant the previous
// complete run or the new one, never half written (a stop, a write error or
// a kill leaves it as it was).
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

namespace usvtune {

// DIR without a trailing separator, so that its name and its parent are
// those of the directory itself ("out/" → "out").
std::filesystem::path OutputDirectoryPath(const std::string& out);

// Why DIR cannot be replaced as a whole, or nullopt. Replacing deletes what
// DIR held, so only a directory that `command` wrote (it holds `marker`,
// e.g. "bench.json") or an empty one is replaced; anything else, the
// working directory or one of its parents included, is refused rather than
// deleted. `given` is DIR as the user typed it, for the message.
std::optional<std::string> CheckReplaceableDirectory(const std::string& given,
                                                     const std::filesystem::path& dir,
                                                     std::string_view marker,
                                                     std::string_view command);

// The staging directory of one run: DIR.tmp-PID beside DIR (the same file
// system, for the rename). The constructor creates DIR's parent and the
// staging directory, after removing the DIR.tmp-PID siblings whose process
// is gone (what a killed run left); the destructor removes whatever is left
// at path(): the unfinished run, or after SwapIntoPlace the previous one.
// Throws OutputError (io/atomic_file.h).
class StagedDirectory {
 public:
  explicit StagedDirectory(std::filesystem::path dir);
  ~StagedDirectory();
  StagedDirectory(const StagedDirectory&) = delete;
  StagedDirectory& operator=(const StagedDirectory&) = delete;

  const std::filesystem::path& path() const { return staging_; }

  // Puts the staging directory in place of DIR: one atomic exchange when
  // DIR exists (renameat2 RENAME_EXCHANGE); file systems without it fall
  // back to moving the old DIR aside first. Throws OutputError.
  void SwapIntoPlace();

 private:
  std::filesystem::path dir_, staging_;
};

}  // namespace usvtune
