// An output file that appears complete or not at all: the content goes to
// a temporary file in the same directory (so that the final rename stays on
// one file system and is atomic), which Commit() renames over the target.
// Destroying an uncommitted AtomicFile deletes the temporary, so a run
// that fails half-way leaves neither a partial nor an empty output.
#pragma once

#include <fstream>
#include <stdexcept>
#include <string>

namespace usvtune {

class OutputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class AtomicFile {
 public:
  // Creates the temporary next to `path`; throws OutputError when the
  // directory is missing or not writable.
  // kSync (the default) fsyncs the content before the rename, so that a
  // crash cannot leave the name on an empty file. kNoSync keeps the
  // all-or-nothing rename but leaves the flush to the kernel: for bulk
  // outputs (the bench's per-run logs, ~170 MB) whose syncing would take
  // longer than computing them.
  enum class Durability { kSync, kNoSync };

  explicit AtomicFile(std::string path, Durability durability = Durability::kSync);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  std::ostream& stream() { return out_; }
  const std::string& path() const { return path_; }
  const std::string& temp_path() const { return temp_; }

  // Flushes, syncs and renames onto the target; throws OutputError on any
  // write failure (the temporary is then removed).
  void Commit();

 private:
  std::string path_, temp_;
  std::ofstream out_;
  bool committed_ = false;
  Durability durability_;
  int slot_ = -1;  // in the table RemoveLiveTemporaries() reads; -1 if none
};

// Removes every temporary of a live, uncommitted AtomicFile in this process.
// Async-signal-safe (unlink(2) on a fixed table): a handler for SIGINT or
// SIGTERM calls it before _exit(), so that a killed run leaves no
// `.name.tmp-PID-N` behind. Holds up to kMaxLiveTemporaries at once; more
// still work but are not removed by a signal.
void RemoveLiveTemporaries() noexcept;
inline constexpr int kMaxLiveTemporaries = 256;

// Convenience: the whole content at once.
void WriteFileAtomically(const std::string& path, const std::string& content);

}  // namespace usvtune
