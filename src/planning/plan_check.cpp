#include "mrpp/planning/plan_check.hpp"

#include <fmt/format.h>

namespace mrpp::planning {

std::vector<std::string> plan_violations(const PlanningContext& ctx, const Plan& plan) {
  const map::Map& m = *ctx.map;
  std::vector<std::string> out;
  auto rname = [&](RobotId id) { return *ctx.robots[id].name; };
  if (plan.paths.size() != ctx.robots.size()) {
    out.push_back(fmt::format("{} paths for {} robots", plan.paths.size(), ctx.robots.size()));
    return out;
  }
  std::vector<RobotId> held(m.node_count(), kNoRobot), used(m.node_count(), kNoRobot);
  for (const RobotView& r : ctx.robots) {
    for (NodeId n : {r.at, r.leaving}) {
      if (n != kNoNode) held[n] = r.id;
    }
  }
  for (RobotId id = 0; id < plan.paths.size(); ++id) {
    const std::vector<NodeId>& p = plan.paths[id];
    if (p.size() < 2) continue;  // waits
    const RobotView& r = ctx.robots[id];
    if (p.front() != r.at)
      out.push_back(fmt::format("robot '{}': path starts at '{}', not at '{}'", rname(id),
                                m.node(p.front()).name, m.node(r.at).name));
    for (std::size_t k = 0; k < p.size(); ++k) {
      const NodeId v = p[k];
      if (k > 0) {
        const auto e = m.find_edge(p[k - 1], v);
        if (!e || (r.permissions && !r.permissions->allows(*e)))
          out.push_back(fmt::format("robot '{}': no allowed edge '{}' -> '{}'", rname(id),
                                    m.node(p[k - 1]).name, m.node(v).name));
      }
      if (held[v] != kNoRobot && held[v] != id)
        out.push_back(fmt::format("robot '{}': path enters '{}', held by robot '{}'", rname(id),
                                  m.node(v).name, rname(held[v])));
      if (used[v] == id) {
        out.push_back(fmt::format("robot '{}': path visits '{}' twice", rname(id), m.node(v).name));
      } else if (used[v] != kNoRobot) {
        out.push_back(fmt::format("robots '{}' and '{}': paths share node '{}'", rname(used[v]),
                                  rname(id), m.node(v).name));
      }
      used[v] = id;
    }
  }
  return out;
}

}  // namespace mrpp::planning
