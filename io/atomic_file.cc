#include "io/atomic_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <climits>
#include <cstdio>
#include <cstring>
#include <filesystem>

namespace usvtune {
namespace {

std::string Errno() { return std::strerror(errno); }

// The temporaries a signal handler must remove. Each slot owns a copy of
// the name, so that a handler running while another thread destroys its
// AtomicFile never reads freed memory; `state` says whether the copy is
// complete (the handler reads only kLive slots). A slot freed and claimed
// again during the handler's read could still hand it a mixed name: that
// names no file, and unlink() of it does nothing.
enum SlotState : int { kFree = 0, kWriting = 1, kLive = 2 };
struct TempSlot {
  std::atomic<int> state{kFree};
  char name[PATH_MAX];
};
TempSlot g_live_temps[kMaxLiveTemporaries];

// The slot index, or -1 when the table is full or the name too long (the
// file is then still removed by the destructor, only not by a signal).
int Register(const std::string& temp) {
  if (temp.size() >= PATH_MAX) return -1;
  for (int i = 0; i < kMaxLiveTemporaries; ++i) {
    int expected = kFree;
    if (g_live_temps[i].state.compare_exchange_strong(expected, kWriting)) {
      std::memcpy(g_live_temps[i].name, temp.c_str(), temp.size() + 1);
      g_live_temps[i].state.store(kLive, std::memory_order_release);
      return i;
    }
  }
  return -1;
}

void Unregister(int slot) {
  if (slot >= 0) g_live_temps[slot].state.store(kFree, std::memory_order_release);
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
  // The name is registered before the file exists: a signal between the
  // two then unlinks a name not yet created, where the other order would
  // leave a file no handler knows of. (An EEXIST name holds our pid: it is a
  // leftover of a dead process, so a signal unlinking it loses nothing.)
  static std::atomic<unsigned> counter{0};
  for (int attempt = 0;; ++attempt) {
    const fs::path temp =
        target.parent_path() / (std::string(".").append(target.filename().string()) + ".tmp-" +
                                std::to_string(::getpid()) + "-" + std::to_string(counter++));
    slot_ = Register(temp.string());
    const int fd = ::open(temp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd >= 0) {
      ::close(fd);
      temp_ = temp.string();
      break;
    }
    const int open_errno = errno;
    Unregister(slot_);
    slot_ = -1;
    errno = open_errno;
    if (errno != EEXIST || attempt > 100)
      throw OutputError(
          path_ + ": cannot create a file in " +
          (target.parent_path().empty() ? std::string(".") : target.parent_path().string()) + ": " +
          Errno());
  }
  out_.open(temp_, std::ios::binary | std::ios::trunc);
  if (!out_) {
    Unregister(slot_);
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
  Unregister(slot_);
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
  for (TempSlot& slot : g_live_temps)
    if (slot.state.load(std::memory_order_acquire) == kLive) ::unlink(slot.name);
}

void WriteFileAtomically(const std::string& path, const std::string& content) {
  AtomicFile f(path);
  f.stream() << content;
  f.Commit();
}

}  // namespace usvtune
