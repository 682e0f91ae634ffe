#pragma once
// Running the mrpp command in tests: no shell (files::run_process), standard output and standard
// error apart, and a time limit that only guards against a hang.

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <string>
#include <vector>

#include "mrpp/io/files.hpp"

namespace mrpp::test {

struct CliResult {
  int exit_code = -1;
  int signal = 0;
  std::string out, err;
  double wall_s = 0.0;
};

/// `mrpp args...`, killed after `guard_s` seconds (a hang, reported as signal 9).
inline CliResult run_mrpp(const std::vector<std::string>& args, double guard_s = 300.0) {
  std::vector<std::string> argv{MRPP_BINARY};
  argv.insert(argv.end(), args.begin(), args.end());
  files::ProcessOptions options;
  options.timeout_s = guard_s;
  const auto start = std::chrono::steady_clock::now();
  const files::ProcessResult r = files::run_process(argv, options);
  CliResult out{r.exit_code, r.signal, r.out, r.err, 0.0};
  out.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

/// Exit status 2 and exactly one printable line on stderr that contains `needle`.
inline ::testing::AssertionResult fails_cleanly(const CliResult& r, const std::string& needle) {
  auto fail = [&](const std::string& why) {
    return ::testing::AssertionFailure() << why << "\n  exit " << r.exit_code << " signal "
                                         << r.signal << "\n  stderr: " << r.err.substr(0, 2000);
  };
  if (r.exit_code != 2) return fail("exit status is not 2");
  if (r.err.empty() || r.err.back() != '\n') return fail("stderr does not end in a newline");
  if (std::count(r.err.begin(), r.err.end(), '\n') != 1) return fail("stderr is not one line");
  if (r.err.size() > 2100) return fail("the message is not cut short");
  for (char c : r.err.substr(0, r.err.size() - 1)) {
    const auto u = static_cast<unsigned char>(c);
    if (u < 0x20 || u == 0x7F) return fail("stderr holds a control character");
  }
  if (r.err.find(needle) == std::string::npos) return fail("stderr does not name '" + needle + "'");
  return ::testing::AssertionSuccess();
}

}  // namespace mrpp::test
