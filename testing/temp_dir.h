// A private scratch directory for a test's files: made fresh (mkdtemp, so
// parallel tests and repeated runs never share one) and removed with all it
// holds when the object goes, also when the test fails or throws. The
// helpers' one definition of the scratch directory: TempDir for the unit
// tests, and the CLI fixture's (cli_test_util.h) holds one.
#pragma once

#include <stdlib.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <system_error>

namespace usvtune::testing {

class TempDir {
 public:
  // The directory is <temp>/<prefix>XXXXXX; path() is empty if it could
  // not be made (the test then fails on its first file).
  explicit TempDir(const std::string& prefix = "usvtune_test_") {
    std::string tmpl = (std::filesystem::temp_directory_path() / (prefix + "XXXXXX")).string();
    path_ = ::mkdtemp(tmpl.data()) ? std::filesystem::path(tmpl) : std::filesystem::path();
  }
  ~TempDir() {
    std::error_code ec;
    if (!path_.empty()) std::filesystem::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::filesystem::path& path() const { return path_; }
  // Writes `text` to path()/name byte for byte, creating its folders.
  std::filesystem::path Write(const std::string& name, const std::string& text) const {
    std::filesystem::create_directories((path_ / name).parent_path());
    std::ofstream(path_ / name, std::ios::binary) << text;
    return path_ / name;
  }

 private:
  std::filesystem::path path_;
};

}  // namespace usvtune::testing
