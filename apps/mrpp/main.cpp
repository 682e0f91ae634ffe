// mrpp: multi-robot route planning on farm topological maps.
#include <cstdio>
#include <exception>
#include <string>

#include "commands.hpp"
#include "mrpp/core/error.hpp"
#include "mrpp/core/text.hpp"
#include "mrpp/core/version.hpp"
#include "mrpp/io/files.hpp"

namespace {

/// One line on stderr, whatever the message holds: messages quote what comes from files, and
/// this is the last guard against a newline, a terminal escape or a megabyte-long name.
void say(const std::string& message) {
  std::fprintf(stderr, "mrpp: %s\n", mrpp::text::one_line(message, 2000).c_str());
}

int run(int argc, char** argv) {
  // An interrupted run leaves no temporary file or staging folder behind.
  mrpp::files::install_signal_cleanup();
  CLI::App app{"mrpp: multi-robot route planning on the topological maps of farms"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("mrpp ") + mrpp::kVersion);
  mrpp::cli::add_map_command(app);
  mrpp::cli::add_route_command(app);
  mrpp::cli::add_simulate_command(app);
  mrpp::cli::add_planners_command(app);
  mrpp::cli::add_experiment_command(app);
  mrpp::cli::add_trial_command(app);
  mrpp::cli::add_aggregate_command(app);
  mrpp::cli::add_view_command(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    // One line, exit 2, as for every other bad input.
    say(e.what());
    return 2;
  } catch (const mrpp::Error& e) {
    say(e.what());
    return 2;
  } catch (const std::exception& e) {
    say(std::string("internal error: ") + e.what());
    return 3;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  // Nothing may escape main: even building the command table could throw.
  try {
    return run(argc, argv);
  } catch (...) {
    std::fprintf(stderr, "mrpp: internal error\n");
    return 3;
  }
}
