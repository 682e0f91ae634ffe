// Admission order of the Corridor Planner (mrpp/planners/corridor_admission_order.hpp).

#include "mrpp/planners/corridor_admission_order.hpp"

#include <limits>

namespace mrpp::planners {

std::size_t next_to_admit(const planning::PlanningContext& ctx, std::span<const RobotId> waiting,
                          const std::vector<char>& admitted, const std::vector<RobotId>& blocker,
                          const AdmissionWay& way, double age_limit_s) {
  std::size_t best = waiting.size();
  std::size_t best_cost = std::numeric_limits<std::size_t>::max();
  for (std::size_t i = 0; i < waiting.size(); ++i) {
    const RobotId id = waiting[i];
    if (admitted[id]) continue;
    const planning::RobotView& r = ctx.robots[id];
    // Waiting in age order: the first one not yet admitted is the oldest. Held too long, it goes.
    if (best == waiting.size() && (age_limit_s <= 0 || ctx.time - r.task_start_time >= age_limit_s))
      return i;
    std::size_t cost = 0;
    const std::span<const NodeId> w = way(r);
    for (std::size_t k = 1; k < w.size() && cost < best_cost; ++k) {
      const RobotId b = w[k] < blocker.size() ? blocker[w[k]] : kNoRobot;
      if (b != kNoRobot && b != id && !admitted[b]) ++cost;
    }
    if (cost < best_cost) {
      best = i;
      best_cost = cost;
      if (cost == 0) break;  // the oldest that can go alone
    }
  }
  return best;
}

}  // namespace mrpp::planners
