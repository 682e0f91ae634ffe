// `mrpp map generate polytunnel [options] -o FILE.tmap2`: every PolytunnelParams field is an
// option whose default (the embedded default map's value) is shown in --help.
#include <fmt/format.h>

#include <filesystem>
#include <memory>
#include <string>

#include "commands.hpp"
#include "mrpp/core/text.hpp"
#include "mrpp/io/tmap2.hpp"
#include "mrpp/map/default_map.hpp"
#include "mrpp/map/polytunnel.hpp"

namespace mrpp::cli {

namespace {

struct PolytunnelOptions {
  map::PolytunnelParams params = map::default_polytunnel_params();
  std::string row_ends = std::string(map::to_string(params.row_ends));
  std::string output;
};

void add_polytunnel_command(CLI::App& generate) {
  auto opt = std::make_shared<PolytunnelOptions>();
  map::PolytunnelParams& p = opt->params;
  CLI::App* cmd = generate.add_subcommand(
      "polytunnel",
      "Polytunnel farm: tunnels of narrow single-track rows between headlands, plus a road to a "
      "packhouse (defaults: the embedded default map; see docs/polytunnel.md)");
  cmd->option_defaults()->always_capture_default();
  cmd->add_option("-o,--output", opt->output, "tmap2 file to write")->required();
  cmd->add_option("--name", p.name, "map name");
  cmd->add_option("--tunnels", p.tunnels, "number of tunnels (>= 1)");
  cmd->add_option("--rows-per-tunnel", p.rows_per_tunnel, "rows in each tunnel (>= 1)");
  cmd->add_option("--nodes-per-row", p.nodes_per_row,
                  "nodes along each row, both row ends included (>= 2)");
  cmd->add_option("--row-length", p.row_length, "m, first to last node of a row");
  cmd->add_option("--row-spacing", p.row_spacing,
                  "m, between neighbouring rows; also the headland node spacing");
  cmd->add_option("--tunnel-spacing", p.tunnel_spacing,
                  "m, between the last row of a tunnel and the first row of the next");
  cmd->add_option("--row-ends", opt->row_ends,
                  "open: rows join both headlands; dead-end: only the front one")
      ->check(CLI::IsMember({"open", "dead-end"}));
  cmd->add_option("--headland-lanes", p.headland_lanes,
                  "parallel lanes per headland, joined by a rung at every node (>= 1)");
  cmd->add_option("--headland-diagonals", p.headland_diagonals,
                  "with >= 2 lanes, one diagonal lane change per ladder cell (true/false)")
      ->default_str(p.headland_diagonals ? "true" : "false");
  cmd->add_option("--headland-offset", p.headland_offset,
                  "m, from a row's end node to the nearest headland lane");
  cmd->add_option("--lane-spacing", p.lane_spacing, "m, between neighbouring headland lanes");
  cmd->add_option("--road-nodes", p.road_nodes,
                  "road nodes between the front headland and the packhouse (>= 0)");
  cmd->add_option("--road-length", p.road_length,
                  "m, from the outermost front lane to the packhouse");
  cmd->add_option("--row-speed", p.row_speed, "m/s, speed limit in the rows");
  cmd->add_option("--headland-speed", p.headland_speed, "m/s, speed limit on the headlands");
  cmd->add_option("--road-speed", p.road_speed, "m/s, speed limit on the road");
  cmd->callback([opt] {
    // IsMember has already rejected anything else.
    opt->params.row_ends = map::parse_row_ends(opt->row_ends).value_or(map::RowEnds::kOpen);
    const map::Map m = map::generate_polytunnel(opt->params);
    io::write_tmap2(m, std::filesystem::path(opt->output));
    fmt::print("wrote {}: {} nodes, {} directed edges, {:.1f} m of path\n",
               text::one_line(opt->output), m.node_count(), m.edge_count(),
               m.total_undirected_length());
  });
}

}  // namespace

void add_map_generate_command(CLI::App& map_cmd) {
  CLI::App* generate = map_cmd.add_subcommand("generate", "Generate a synthetic map");
  generate->require_subcommand(1);
  add_polytunnel_command(*generate);
}

}  // namespace mrpp::cli
