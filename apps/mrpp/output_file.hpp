#pragma once
// Writing a result file all at once: to a temporary beside it, renamed into place only when
// complete, so a failed run leaves no partial output.

#include <filesystem>
#include <fstream>
#include <functional>
#include <string>

#include "mrpp/core/error.hpp"

namespace mrpp::cli {

class AtomicOutput {
 public:
  explicit AtomicOutput(std::filesystem::path target)
      : target_(std::move(target)), temp_(target_.string() + ".partial") {
    out_.open(temp_, std::ios::binary | std::ios::trunc);
    if (!out_) throw Error(target_.string() + ": cannot open for writing");
  }
  ~AtomicOutput() {
    if (!committed_) {
      out_.close();
      std::error_code ec;
      std::filesystem::remove(temp_, ec);
    }
  }
  AtomicOutput(const AtomicOutput&) = delete;
  AtomicOutput& operator=(const AtomicOutput&) = delete;

  std::ostream& stream() { return out_; }
  void commit() {
    out_.close();
    if (!out_) throw Error(target_.string() + ": write failed");
    std::filesystem::rename(temp_, target_);
    committed_ = true;
  }

 private:
  std::filesystem::path target_, temp_;
  std::ofstream out_;
  bool committed_ = false;
};

}  // namespace mrpp::cli
