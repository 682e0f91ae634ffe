// mrpp view TRACE [-o FILE]: writes the replay viewer, one self-contained HTML page that plays a
// simulation trace back in a browser (docs/viewer.md).
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include "commands.hpp"
#include "mrpp/core/text.hpp"
#include "mrpp/io/files.hpp"
#include "mrpp/viewer/replay.hpp"

namespace mrpp::cli {

void add_view_command(CLI::App& app) {
  struct Options {
    std::string trace;
    std::string out;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand(
      "view",
      "Write a replay of a simulation trace (mrpp-trace/1) as one self-contained HTML page: "
      "the map, the robots moving, plans, incidents and running metrics");
  cmd->add_option("trace", opt->trace, "Trace file (JSON Lines, as written by simulate --trace)")
      ->required();
  cmd->add_option("-o,--output", opt->out,
                  "Output HTML file (default: TRACE with extension .html; '-': standard output)");
  cmd->callback([opt]() {
    const std::filesystem::path trace(opt->trace);
    std::filesystem::path out(opt->out);
    if (out.empty()) out = std::filesystem::path(trace).replace_extension(".html");
    viewer::write_replay_html(trace, out);
    if (!files::is_stdout(out)) std::printf("%s\n", text::one_line(out.string()).c_str());
  });
}

}  // namespace mrpp::cli
