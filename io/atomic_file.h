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
  explicit AtomicFile(std::string path);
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
};

// Convenience: the whole content at once.
void WriteFileAtomically(const std::string& path, const std::string& content);

}  // namespace usvtune
