#pragma once
/// @file
/// A temporary directory for a test's files, removed with everything in it at the end of
/// its scope (header-only test support).

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

namespace grasp::testing {

class TempDir {
 public:
  /// A new directory named `prefix` and the process id under the system's temporary one.
  explicit TempDir(const std::string& prefix)
      : path_(std::filesystem::temp_directory_path() / (prefix + "_" + std::to_string(::getpid()))) {
    std::filesystem::create_directories(path_);
  }
  ~TempDir() { std::filesystem::remove_all(path_); }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  /// Writes `text` (bytes as they are) to the file `name` in it; returns its path.
  std::string Write(const std::string& name, const std::string& text) const {
    const auto p = path_ / name;
    std::ofstream(p, std::ios::binary) << text;
    return p.string();
  }
  std::string Path(const std::string& name) const { return (path_ / name).string(); }

 private:
  std::filesystem::path path_;
};

}  // namespace grasp::testing
