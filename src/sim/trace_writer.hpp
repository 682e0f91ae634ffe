#pragma once
// Writes the mrpp-trace/1 JSON Lines format (docs/trace-format.md). Numbers are printed in their
// shortest round-trip form, so the same run gives the same bytes.

#include <ostream>
#include <string>
#include <string_view>
#include <vector>

#include "mrpp/core/text.hpp"
#include "mrpp/map/map.hpp"
#include "mrpp/sim/fleet.hpp"

namespace mrpp::sim::detail {

using text::json_string;

class TraceWriter {
 public:
  explicit TraceWriter(std::ostream* out) : out_(out) {}
  bool enabled() const { return out_ != nullptr; }

  void header(const map::Map& m, const std::vector<char>& edge_in_trace, std::string_view planner,
              std::uint64_t seed, double duration, const std::vector<RobotSpec>& fleet,
              const std::vector<NodeId>& starts, const std::string& extra_fields = {});
  void task(double t, std::string_view robot, std::string_view goal, std::string_view start,
            double optimal);
  void depart(double t, std::string_view robot, std::string_view from, std::string_view to);
  void arrive(double t, std::string_view robot, std::string_view node);
  void complete(double t, std::string_view robot, std::string_view goal, double executed,
                double optimal);
  void collision(double t, std::string_view kind, std::string_view a, std::string_view b);
  /// A plan event; `fields` is the already-formatted tail (`,"k":v...`), may be empty.
  void plan(double t, const std::string& fields);
  void summary(const std::string& json_object);

  // Execution noise (docs/trace-format.md): a traversal slower than nominal, a service stop at a
  // reached goal, a breakdown (until < 0: permanent; lost_goal empty: no task was open), a repair.
  void delay(double t, std::string_view robot, std::string_view from, std::string_view to,
             double nominal, double actual, std::string_view cause);
  void dwell(double t, std::string_view robot, std::string_view node, double until);
  void breakdown(double t, std::string_view robot, std::string_view node, double until,
                 std::string_view lost_goal);
  void repair(double t, std::string_view robot, std::string_view node);

 private:
  std::ostream* out_;
};

}  // namespace mrpp::sim::detail
