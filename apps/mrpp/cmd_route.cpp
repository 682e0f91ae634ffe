// `mrpp route [--map FILE] FROM TO [--speed V] [--by time|distance]`
#include <fmt/format.h>

#include "commands.hpp"
#include "map_loading.hpp"
#include "mrpp/core/error.hpp"
#include "mrpp/core/text.hpp"
#include "mrpp/routing/route_search.hpp"
#include "validators.hpp"

namespace mrpp::cli {

void add_route_command(CLI::App& app) {
  struct Options {
    std::string map_file, from, to, by = "distance";
    double speed = 0.8;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("route", "Shortest route between two nodes on the empty map");
  cmd->add_option("--map", opt->map_file, "map file (default: the embedded default map)");
  cmd->add_option("FROM", opt->from, "start node name")->required();
  cmd->add_option("TO", opt->to, "goal node name")->required();
  add_speed_option(cmd, opt->speed);
  cmd->add_option("--by", opt->by, "cost to minimise")
      ->capture_default_str()
      ->check(CLI::IsMember({"distance", "time"}));
  cmd->callback([opt] {
    const auto m = load_map(opt->map_file);
    const NodeId from = m->node_id(opt->from), to = m->node_id(opt->to);
    routing::RouteSearch search(*m);
    routing::SearchOptions so;
    so.metric = opt->by == "time" ? routing::CostMetric::kTime : routing::CostMetric::kDistance;
    so.speed = opt->speed;
    const auto r = search.shortest(from, to, so);
    if (!r)
      throw Error(fmt::format("no route from {} to {} on map {}", text::quoted(opt->from),
                              text::quoted(opt->to), text::quoted(m->name())));
    std::string names;
    for (NodeId n : r->nodes)
      names += fmt::format("{}{}", names.empty() ? "" : " ", text::one_line(m->node(n).name, 200));
    fmt::print("route   {}\n", names);
    fmt::print("nodes   {}\n", r->nodes.size());
    fmt::print("length  {:.2f} m\n", r->length);
    fmt::print("time    {:.2f} s at {} m/s\n", r->time, opt->speed);
  });
}

}  // namespace mrpp::cli
