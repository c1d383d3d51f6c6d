#include "io/atomic_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>

namespace usvtune {
namespace {

std::string Errno() { return std::strerror(errno); }

// The temporaries a signal handler must remove: each slot points at the
// c_str() of a live AtomicFile's temp_ (stable until its destructor clears
// the slot). Atomic pointers, so that the handler never sees a torn value.
std::atomic<const char*> g_live_temps[kMaxLiveTemporaries];

void Register(const std::string& temp) {
  for (auto& slot : g_live_temps) {
    const char* expected = nullptr;
    if (slot.compare_exchange_strong(expected, temp.c_str())) return;
  }
}

void Unregister(const std::string& temp) {
  for (auto& slot : g_live_temps) {
    const char* expected = temp.c_str();
    if (slot.compare_exchange_strong(expected, nullptr)) return;
  }
}

}  // namespace

AtomicFile::AtomicFile(std::string path, Durability durability)
    : path_(std::move(path)), durability_(durability) {
  namespace fs = std::filesystem;
  const fs::path target(path_);
  if (target.filename().empty()) throw OutputError(path_ + ": not a file name");
  // `.name.tmp-<pid>-<n>`: hidden, unique per process and call; O_EXCL
  // guards against a leftover of another process. Created with 0666 so
  // that the umask, not mkstemp's 0600, sets the final permissions.
  static std::atomic<unsigned> counter{0};
  for (int attempt = 0;; ++attempt) {
    const fs::path temp =
        target.parent_path() / (std::string(".").append(target.filename().string()) + ".tmp-" +
                                std::to_string(::getpid()) + "-" + std::to_string(counter++));
    const int fd = ::open(temp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd >= 0) {
      ::close(fd);
      temp_ = temp.string();
      Register(temp_);
      break;
    }
    if (errno != EEXIST || attempt > 100)
      throw OutputError(
          path_ + ": cannot create a file in " +
          (target.parent_path().empty() ? std::string(".") : target.parent_path().string()) + ": " +
          Errno());
  }
  out_.open(temp_, std::ios::binary | std::ios::trunc);
  if (!out_) {
    Unregister(temp_);
    std::remove(temp_.c_str());
    throw OutputError(path_ + ": cannot open " + temp_ + " for writing");
  }
}

AtomicFile::~AtomicFile() {
  if (!committed_) {
    out_.close();
    std::remove(temp_.c_str());
  }
  // After the removal: a signal in between finds the name gone (ENOENT).
  Unregister(temp_);
}

void AtomicFile::Commit() {
  out_.flush();
  const bool written = out_.good();
  out_.close();
  if (!written || out_.fail()) {
    std::remove(temp_.c_str());
    committed_ = true;
    throw OutputError(path_ + ": write failed");
  }
  // Sync the content before the rename, so a crash cannot leave the new
  // name pointing at an empty file.
  if (const int fd =
          durability_ == Durability::kSync ? ::open(temp_.c_str(), O_RDONLY | O_CLOEXEC) : -1;
      fd >= 0) {
    ::fsync(fd);
    ::close(fd);
  }
  if (std::rename(temp_.c_str(), path_.c_str()) != 0) {
    const std::string why = Errno();
    std::remove(temp_.c_str());
    committed_ = true;
    throw OutputError(path_ + ": cannot rename " + temp_ + ": " + why);
  }
  committed_ = true;
}

void RemoveLiveTemporaries() noexcept {
  for (auto& slot : g_live_temps)
    if (const char* temp = slot.load()) ::unlink(temp);
}

void WriteFileAtomically(const std::string& path, const std::string& content) {
  AtomicFile f(path);
  f.stream() << content;
  f.Commit();
}

}  // namespace usvtune
