// Deferral rules checked on traces of real runs: on Clock House and on a generated farm of
// dead-end rows, FP (space-time) and PBS with 10 and 20 robots for an hour (seeds 1 and 4), and
// on Riseholme and two more generated dead-end farms FP alone (seed 1), no deferral may send
// a robot back to a node it was sent away from within 120 s and, with defer_never_deeper on (off
// by default), deeper into the dead-end row it stands in (unless its goal lies in that row). The
// trace is read on its own terms: dead-end rows are worked out here from the header's map,
// independently of the planner's code.
#include <gtest/gtest.h>

#include <fmt/format.h>

#include <map>
#include <memory>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "mrpp/io/map_file.hpp"
#include "mrpp/map/polytunnel.hpp"
#include "mrpp/sim/fleet.hpp"
#include "mrpp/sim/simulator.hpp"

namespace {

using nlohmann::json;

struct DeadEnds {
  std::map<std::string, std::pair<int, int>> row_depth;  // node -> (row, hops from its mouth)
};

// Dead-end rows: from every node with one neighbour, walk inwards while nodes have two; the node
// where the walk stops (three or more neighbours) is the row's mouth.
DeadEnds dead_ends(const json& header) {
  std::map<std::string, std::set<std::string>> nb;
  for (const json& e : header["map"]["edges"]) {
    const std::string a = e["from"], b = e["to"];
    nb[a].insert(b);
    nb[b].insert(a);
  }
  DeadEnds d;
  int row = 0;
  for (const auto& [leaf, n] : nb) {
    if (n.size() != 1) continue;
    std::vector<std::string> chain{leaf};
    std::string prev = leaf, cur = *n.begin();
    while (nb[cur].size() == 2) {
      chain.push_back(cur);
      const std::string next = *nb[cur].begin() == prev ? *nb[cur].rbegin() : *nb[cur].begin();
      prev = cur;
      cur = next;
    }
    if (nb[cur].size() < 2) continue;  // the whole map is one chain: no mouth
    for (std::size_t k = 0; k < chain.size(); ++k)
      d.row_depth[chain[k]] = {row, static_cast<int>(chain.size() - k)};
    ++row;
  }
  return d;
}

struct Checked {
  int deferrals = 0;
  std::vector<std::string> violations;
};

Checked check_trace(const std::string& trace, double memory_s, bool check_deeper) {
  Checked out;
  std::istringstream in(trace);
  std::string line;
  std::getline(in, line);
  const json header = json::parse(line);
  const DeadEnds de = dead_ends(header);
  std::map<std::string, std::string> at, goal;
  for (const json& r : header["robots"]) at[r["name"]] = r["start"];
  struct Sent {
    double t;
    std::string from;
  };
  std::map<std::string, std::vector<Sent>> sent;
  while (std::getline(in, line)) {
    const json e = json::parse(line);
    const std::string type = e["type"];
    if (type == "arrive") at[e["robot"]] = e["node"];
    if (type == "task") goal[e["robot"]] = e["goal"];
    if (type == "complete") goal.erase(e["robot"].get<std::string>());
    if (type != "plan" || !e.contains("deferrals")) continue;
    const double t = e["t"];
    for (const auto& [robot, side_json] : e["deferrals"].items()) {
      const std::string side = side_json;
      const std::string from = at[robot];
      ++out.deferrals;
      auto f = de.row_depth.find(from), s = de.row_depth.find(side);
      if (check_deeper && f != de.row_depth.end() && s != de.row_depth.end() &&
          f->second.first == s->second.first && s->second.second > f->second.second) {
        auto g = goal.find(robot);
        auto gd = g == goal.end() ? de.row_depth.end() : de.row_depth.find(g->second);
        if (gd == de.row_depth.end() || gd->second.first != f->second.first)
          out.violations.push_back(
              fmt::format("t={}: {} sent deeper, {} -> {}", t, robot, from, side));
      }
      for (const Sent& p : sent[robot]) {
        if (t - p.t <= memory_s && p.from == side)
          out.violations.push_back(
              fmt::format("t={}: {} sent back to {}, which it was sent from "
                          "at t={}",
                          t, robot, side, p.t));
      }
      sent[robot].push_back({t, from});
    }
  }
  return out;
}

TEST(DeferralTraces, NeverDeeperNorBackWithin120s) {
  mrpp::map::PolytunnelParams farm;  // as scripts/farm_family.sh's deadend-1lane-2x6-long
  farm.name = "deadend-1lane-2x6-long";
  farm.row_ends = mrpp::map::RowEnds::kDeadEnd;
  farm.headland_lanes = 1;
  farm.tunnels = 2;
  farm.rows_per_tunnel = 6;
  farm.nodes_per_row = 40;
  farm.row_length = 100;
  const std::vector<std::shared_ptr<const mrpp::map::Map>> maps{
      std::make_shared<const mrpp::map::Map>(mrpp::io::read_map(
          std::string(MRPP_DATA_DIR) + "/maps/clockhouse_transportation_rowtagged.tmap2")),
      std::make_shared<const mrpp::map::Map>(mrpp::map::generate_polytunnel(farm))};
  // More farms of the family, FP only, seed 1: Riseholme, short dead-end rows off one lane,
  // dead-end rows off two headland lanes (as scripts/farm_family.sh).
  mrpp::map::PolytunnelParams short_rows;
  short_rows.name = "deadend-1lane-8x4-short";
  short_rows.row_ends = mrpp::map::RowEnds::kDeadEnd;
  short_rows.headland_lanes = 1;
  short_rows.tunnels = 8;
  short_rows.rows_per_tunnel = 4;
  short_rows.nodes_per_row = 12;
  short_rows.row_length = 30;
  mrpp::map::PolytunnelParams two_lanes;
  two_lanes.name = "deadend-2lane-4x6";
  two_lanes.row_ends = mrpp::map::RowEnds::kDeadEnd;
  two_lanes.headland_lanes = 2;
  two_lanes.tunnels = 4;
  two_lanes.rows_per_tunnel = 6;
  const std::vector<std::shared_ptr<const mrpp::map::Map>> more_maps{
      std::make_shared<const mrpp::map::Map>(
          mrpp::io::read_map(std::string(MRPP_DATA_DIR) + "/maps/riseholme.tmap2")),
      std::make_shared<const mrpp::map::Map>(mrpp::map::generate_polytunnel(short_rows)),
      std::make_shared<const mrpp::map::Map>(mrpp::map::generate_polytunnel(two_lanes))};
  struct Run {
    std::shared_ptr<const mrpp::map::Map> map;
    std::string planner;
    int robots;
    std::uint64_t seed;
    bool rules;  // defer_root_blocker and defer_never_deeper on (off by default)
    Checked checked;
  };
  std::vector<Run> runs;
  for (const auto& m : maps)
    for (const char* planner : {"fragment-space-time", "pbs"})
      for (int robots : {10, 20})
        for (std::uint64_t seed : {1, 4})
          for (bool rules : {true, false}) runs.push_back({m, planner, robots, seed, rules, {}});
  for (const auto& m : more_maps)
    for (int robots : {10, 20})
      for (bool rules : {true, false})
        runs.push_back({m, "fragment-space-time", robots, 1, rules, {}});
  // Two at a time: each run is independent and deterministic.
  auto work = [&](std::size_t first) {
    for (std::size_t i = first; i < runs.size(); i += 2) {
      Run& r = runs[i];
      mrpp::sim::SimulationConfig c;
      c.map = r.map;
      c.fleet = mrpp::sim::uniform_fleet(r.robots, 0.8);
      c.planner = r.planner;
      c.seed = r.seed;
      if (r.rules)
        c.planner_params = {{"defer_root_blocker", "true"}, {"defer_never_deeper", "true"}};
      std::ostringstream trace;
      c.trace = &trace;
      mrpp::sim::run_simulation(c);
      r.checked = check_trace(trace.str(), 120.0, r.rules);
    }
  };
  std::thread other(work, 1);
  work(0);
  other.join();
  int deferrals = 0;
  for (const Run& r : runs) {
    SCOPED_TRACE(
        fmt::format("{} {} robots {} seed {}", r.map->name(), r.planner, r.robots, r.seed));
    deferrals += r.checked.deferrals;
    EXPECT_TRUE(r.checked.violations.empty())
        << r.checked.violations.size() << " violations, the first: " << r.checked.violations[0];
  }
  RecordProperty("deferrals", deferrals);
  EXPECT_GT(deferrals, 50) << "too few deferrals in these runs to test the rules";
}

}  // namespace
