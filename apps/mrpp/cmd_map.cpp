// `mrpp map info [FILE] [--json]` and the `map generate` family.
#include <fmt/format.h>

#include <iostream>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "map_loading.hpp"
#include "mrpp/core/text.hpp"
#include "mrpp/map/map_stats.hpp"

namespace mrpp::cli {

namespace {

void print_stats(const map::MapStats& s) {
  std::string hist;
  for (auto [d, c] : s.degree_histogram)
    hist += fmt::format("{}{}:{}", hist.empty() ? "" : " ", d, c);
  fmt::print("map                  {}\n", text::one_line(s.name, 200));
  fmt::print("nodes                {}\n", s.nodes);
  fmt::print("directed edges       {} ({} two-way pairs)\n", s.directed_edges, s.two_way_pairs);
  fmt::print("length               {:.1f} m directed, {:.1f} m undirected\n", s.directed_length_m,
             s.undirected_length_m);
  fmt::print("degree histogram     {}\n", hist);
  fmt::print("degree <= 2          {:.1f} % of nodes\n", 100.0 * s.share_degree_le2);
  fmt::print("articulation points  {}\n", s.articulation_points);
  fmt::print("corridors            {} (longest {:.1f} m, {} nodes; {} with a dead end)\n",
             s.corridors, s.longest_corridor_m, s.longest_corridor_nodes, s.dead_end_corridors);
  fmt::print("crossing-edge pairs  {}\n", s.crossing_pairs);
  fmt::print("components           {}\n", s.weak_components);
  fmt::print("edge speed limits    {:.2f} to {:.2f} m/s\n", s.min_max_speed, s.max_max_speed);
}

}  // namespace

void add_map_command(CLI::App& app) {
  CLI::App* map_cmd = app.add_subcommand("map", "Inspect and generate maps");
  map_cmd->require_subcommand(1);

  struct InfoOptions {
    std::string file;
    bool json = false;
  };
  auto opt = std::make_shared<InfoOptions>();
  CLI::App* info = map_cmd->add_subcommand(
      "info", "Statistics of a map (tmap2 or MovingAI .map; no FILE: the embedded default map)");
  info->add_option("FILE", opt->file, "map file");
  info->add_flag("--json", opt->json, "print JSON for programs");
  info->callback([opt] {
    const auto m = load_map(opt->file);
    const map::MapStats s = map::compute_stats(*m);
    if (opt->json) {
      std::cout << nlohmann::json(s).dump(2) << "\n";
    } else {
      print_stats(s);
    }
  });
  add_map_generate_command(*map_cmd);
}

}  // namespace mrpp::cli
