// The figures: scripts/plot_figures.py run on summary.json and trials.csv.

#include <unistd.h>

#include <string>

#include "experiment/aggregate_internal.hpp"
#include "mrpp/core/error.hpp"
#include "mrpp/core/text.hpp"
#include "mrpp/io/files.hpp"

namespace mrpp::experiment {

using namespace detail;  // NOLINT(google-build-using-namespace): this area's own helpers

// ---- figures -------------------------------------------------------------------------------

fs::path find_plot_script() {
  constexpr const char* kScript = "plot_figures.py";
  std::vector<fs::path> candidates;
  fs::path exe_dir;
  try {
    exe_dir = files::running_executable().parent_path();
  } catch (const files::FileError&) {
    // Only the source tree's copy is left to try.
  }
  if (!exe_dir.empty()) {
    candidates.push_back(exe_dir / kScript);
    candidates.push_back(exe_dir / "scripts" / kScript);
    candidates.push_back(exe_dir / ".." / "share" / "mrpp" / "scripts" / kScript);
  }
#ifdef MRPP_SCRIPTS_DIR
  candidates.push_back(fs::path(MRPP_SCRIPTS_DIR) / kScript);
#endif
  for (const auto& c : candidates) {
    std::error_code ec;
    if (fs::is_regular_file(c, ec)) return c.lexically_normal();
  }
  std::vector<std::string> names;
  names.reserve(candidates.size());
  for (const auto& c : candidates) names.push_back(c.lexically_normal().string());
  throw Error(
      fmt::format("draw figures: {} not found (looked in: {})", kScript, fmt::join(names, ", ")));
}

void draw_figures(const fs::path& summary_json, const fs::path& trials_csv, const fs::path& out_dir,
                  const fs::path& python) {
  std::error_code ec;
  if (!fs::exists(python, ec) || access(python.c_str(), X_OK) != 0) {
    throw Error(fmt::format(
        "draw figures: {} not found; install python3 and python3-matplotlib (apt-get install -y "
        "python3-matplotlib), or skip the figures (mrpp aggregate --no-plots)",
        python.string()));
  }
  const fs::path script = find_plot_script();
  files::ProcessOptions run;
  run.merge_stderr = true;
  files::ProcessResult r;
  try {
    r = files::run_process({python.string(), script.string(), summary_json.string(),
                            trials_csv.string(), out_dir.string()},
                           run);
  } catch (const files::FileError& e) {
    throw Error(fmt::format("draw figures: {}", e.what()));
  }
  const std::string& output = r.out;
  const int code = r.signal != 0 ? 128 + r.signal : r.exit_code;
  // plot_figures.py exits 3 when matplotlib cannot be imported.
  if (code == 3) {
    throw Error(fmt::format(
        "draw figures: matplotlib is not installed for {} (apt-get install -y python3-matplotlib), "
        "or skip the figures (mrpp aggregate --no-plots)",
        python.string()));
  }
  if (code != 0) {
    const std::string why = last_line(output);
    throw Error(fmt::format("draw figures: {} failed (exit {}){}{}", script.string(), code,
                            why.empty() ? "" : ": ", text::one_line(why, 300)));
  }
  for (std::string_view f : kFigureFiles) {
    if (!fs::is_regular_file(out_dir / f, ec) || fs::file_size(out_dir / f, ec) == 0) {
      throw Error(fmt::format("draw figures: {} did not write {}", script.string(),
                              (out_dir / f).string()));
    }
  }
}

}  // namespace mrpp::experiment
