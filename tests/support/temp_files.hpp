#pragma once
// Scratch folders and whole-file reads for tests that run commands and read what they wrote.

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

namespace mrpp::test {

/// A fresh, empty folder under the system temp directory, removed at scope exit. The name holds
/// `area`, `name` and the process id, so parallel test processes never share one.
class TempDir {
 public:
  TempDir(const std::string& area, const std::string& name)
      : path_(std::filesystem::temp_directory_path() /
              ("mrpp_test_" + area + "_" + name + "_" + std::to_string(::getpid()))) {
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

/// The whole file as text (empty if it cannot be read).
inline std::string read_text(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

}  // namespace mrpp::test
