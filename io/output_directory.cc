#include "io/output_directory.h"

#include <fcntl.h>
#include <signal.h>
#include <stdio.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <system_error>

#include "io/atomic_file.h"
#include "io/output_paths.h"

namespace usvtune {

namespace fs = std::filesystem;

fs::path OutputDirectoryPath(const std::string& out) {
  fs::path dir = fs::path(out).lexically_normal();
  if (dir.filename().empty() && dir.has_parent_path()) dir = dir.parent_path();
  return dir;
}

std::optional<std::string> CheckReplaceableDirectory(const std::string& given, const fs::path& dir,
                                                     std::string_view marker,
                                                     std::string_view command) {
  std::error_code ec;
  const std::string where = "--out " + given;
  if (dir.empty() || dir == "." || dir == ".." || dir.filename() == "..")
    return where + ": give a directory by its name (it is replaced as a whole)";
  const fs::path cwd = fs::current_path(ec);
  if (!ec && InsideDirectory(cwd.string(), dir.string()))
    return where + " contains the working directory; it is replaced as a whole";
  const fs::file_status st = fs::status(dir, ec);
  if (!fs::exists(st)) return std::nullopt;
  const std::string kind = std::string(command) + " output directory";
  if (!fs::is_directory(st))
    return where + " exists and is not a directory (expected a " + kind + ")";
  if (fs::exists(dir / marker, ec) || fs::is_empty(dir, ec)) return std::nullopt;
  return where + " exists and is not a " + kind + " (no " + std::string(marker) + "); " +
         std::string(command) +
         " replaces DIR as a whole, so give a new or empty directory or remove this one";
}

namespace {

// Removes the DIR.tmp-PID siblings of `dir` whose process is gone, and our
// own PID's (a previous run of this process, or a reused PID). A live PID's
// directory is another run's work in progress and stays.
void RemoveAbandonedStaging(const fs::path& dir) {
  const std::string prefix = dir.filename().string() + ".tmp-";
  const fs::path parent = dir.parent_path().empty() ? fs::path(".") : dir.parent_path();
  std::error_code ec;
  for (fs::directory_iterator it(parent, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.size() <= prefix.size() || name.compare(0, prefix.size(), prefix) != 0) continue;
    const std::string digits = name.substr(prefix.size());
    if (digits.find_first_not_of("0123456789") != std::string::npos || digits.size() > 9) continue;
    const pid_t pid = static_cast<pid_t>(std::stol(digits));
    if (pid == ::getpid() || (::kill(pid, 0) != 0 && errno == ESRCH)) {
      std::error_code rm;
      fs::remove_all(it->path(), rm);
    }
  }
}

}  // namespace

StagedDirectory::StagedDirectory(fs::path dir) : dir_(std::move(dir)) {
  std::error_code ec;
  if (dir_.has_parent_path()) fs::create_directories(dir_.parent_path(), ec);
  RemoveAbandonedStaging(dir_);
  const fs::path staging =
      dir_.parent_path() / (dir_.filename().string() + ".tmp-" + std::to_string(::getpid()));
  if (!fs::create_directory(staging, ec))
    throw OutputError(staging.string() +
                      ": cannot create: " + (ec ? ec.message() : std::string("it exists")));
  staging_ = staging;
}

StagedDirectory::~StagedDirectory() {
  std::error_code ec;
  if (!staging_.empty()) fs::remove_all(staging_, ec);
}

void StagedDirectory::SwapIntoPlace() {
  std::error_code ec;
  if (!fs::exists(fs::symlink_status(dir_, ec))) {
    if (::rename(staging_.c_str(), dir_.c_str()) != 0)
      throw OutputError(dir_.string() +
                        ": cannot move the new run into place: " + std::strerror(errno));
    staging_.clear();
    return;
  }
  // The old run then lies at staging_, for the destructor to remove.
  if (::renameat2(AT_FDCWD, staging_.c_str(), AT_FDCWD, dir_.c_str(), RENAME_EXCHANGE) == 0) return;
  const fs::path aside =
      dir_.parent_path() / (dir_.filename().string() + ".old-" + std::to_string(::getpid()));
  if (::rename(dir_.c_str(), aside.c_str()) != 0)
    throw OutputError(dir_.string() +
                      ": cannot move the previous run aside: " + std::strerror(errno));
  if (::rename(staging_.c_str(), dir_.c_str()) != 0) {
    const std::string why = std::strerror(errno);
    ::rename(aside.c_str(), dir_.c_str());
    throw OutputError(dir_.string() + ": cannot move the new run into place: " + why);
  }
  staging_ = aside;
}

}  // namespace usvtune
