#include "sim/trace_writer.hpp"

#include <fmt/format.h>
#include <cmath>

namespace mrpp::sim::detail {

void TraceWriter::header(const map::Map& m, const std::vector<char>& edge_in_trace,
                         std::string_view planner, std::uint64_t seed, double duration,
                         const std::vector<RobotSpec>& fleet, const std::vector<NodeId>& starts,
                         const std::string& extra_fields) {
  if (!out_) return;
  std::string s = fmt::format(R"({{"type":"header","format":"mrpp-trace/1","planner":{},"seed":{},)"
                              R"("duration":{},"map":{{"name":{},"nodes":[)",
                              json_string(planner), seed, duration, json_string(m.name()));
  for (NodeId n = 0; n < m.node_count(); ++n) {
    const map::Node& nd = m.node(n);
    s += fmt::format(R"({}{{"name":{},"x":{},"y":{}}})", n ? "," : "", json_string(nd.name), nd.x,
                     nd.y);
  }
  s += R"(],"edges":[)";
  bool first = true;
  for (EdgeId e = 0; e < m.edge_count(); ++e) {
    if (!edge_in_trace[e]) continue;
    const map::Edge& ed = m.edge(e);
    // Envelope and restriction only where they restrict: a mixed fleet's trace stays
    // self-contained without bloating the common case.
    std::string extra;
    if (std::isfinite(ed.envelope_width))
      extra += fmt::format(R"(,"envelope_width":{})", ed.envelope_width);
    if (ed.restriction != "True") extra += R"(,"restriction":)" + json_string(ed.restriction);
    s += fmt::format(R"({}{{"from":{},"to":{},"length":{},"max_speed":{}{}}})", first ? "" : ",",
                     json_string(m.node(ed.from).name), json_string(m.node(ed.to).name), ed.length,
                     ed.max_speed, extra);
    first = false;
  }
  s += R"(]},"robots":[)";
  for (std::size_t i = 0; i < fleet.size(); ++i) {
    const RobotSpec& r = fleet[i];
    std::string attributes;
    for (const std::string& a : r.profile.attributes)
      attributes += fmt::format("{}{}", attributes.empty() ? "" : ",", json_string(a));
    s += fmt::format(
        R"({}{{"name":{},"speed":{},"width":{},"type":{},"attributes":[{}],"start":{}}})",
        i ? "," : "", json_string(r.name), r.profile.speed, r.profile.width,
        json_string(r.profile.type), attributes, json_string(m.node(starts[i]).name));
  }
  s += "]";
  s += extra_fields;
  s += "}\n";
  *out_ << s;
}

void TraceWriter::task(double t, std::string_view robot, std::string_view goal,
                       std::string_view start, double optimal) {
  if (!out_) return;
  *out_ << fmt::format(R"({{"type":"task","t":{},"robot":{},"goal":{},"start":{},"optimal":{}}})"
                       "\n",
                       t, json_string(robot), json_string(goal), json_string(start), optimal);
}

void TraceWriter::depart(double t, std::string_view robot, std::string_view from,
                         std::string_view to) {
  if (!out_) return;
  *out_ << fmt::format(R"({{"type":"depart","t":{},"robot":{},"from":{},"to":{}}})"
                       "\n",
                       t, json_string(robot), json_string(from), json_string(to));
}

void TraceWriter::arrive(double t, std::string_view robot, std::string_view node) {
  if (!out_) return;
  *out_ << fmt::format(R"({{"type":"arrive","t":{},"robot":{},"node":{}}})"
                       "\n",
                       t, json_string(robot), json_string(node));
}

void TraceWriter::complete(double t, std::string_view robot, std::string_view goal, double executed,
                           double optimal) {
  if (!out_) return;
  *out_ << fmt::format(
      R"({{"type":"complete","t":{},"robot":{},"goal":{},"executed":{},"optimal":{}}})"
      "\n",
      t, json_string(robot), json_string(goal), executed, optimal);
}

void TraceWriter::collision(double t, std::string_view kind, std::string_view a,
                            std::string_view b) {
  if (!out_) return;
  *out_ << fmt::format(R"({{"type":"collision","t":{},"kind":{},"robots":[{},{}]}})"
                       "\n",
                       t, json_string(kind), json_string(a), json_string(b));
}

void TraceWriter::plan(double t, const std::string& fields) {
  if (!out_) return;
  *out_ << fmt::format(R"({{"type":"plan","t":{}{}}})"
                       "\n",
                       t, fields);
}

void TraceWriter::summary(const std::string& json_object) {
  if (!out_) return;
  *out_ << json_object << "\n";
}

void TraceWriter::delay(double t, std::string_view robot, std::string_view from,
                        std::string_view to, double nominal, double actual,
                        std::string_view cause) {
  if (!out_) return;
  *out_ << fmt::format(
      R"({{"type":"delay","t":{},"robot":{},"from":{},"to":{},"nominal":{},"actual":{},)"
      R"("cause":{}}})"
      "\n",
      t, json_string(robot), json_string(from), json_string(to), nominal, actual,
      json_string(cause));
}

void TraceWriter::dwell(double t, std::string_view robot, std::string_view node, double until) {
  if (!out_) return;
  *out_ << fmt::format(R"({{"type":"dwell","t":{},"robot":{},"node":{},"until":{}}})"
                       "\n",
                       t, json_string(robot), json_string(node), until);
}

void TraceWriter::breakdown(double t, std::string_view robot, std::string_view node, double until,
                            std::string_view lost_goal) {
  if (!out_) return;
  const std::string until_field = until < 0.0 ? "" : fmt::format(R"(,"until":{})", until);
  *out_ << fmt::format(
      R"({{"type":"breakdown","t":{},"robot":{},"node":{},"permanent":{}{},"task_lost":{}}})"
      "\n",
      t, json_string(robot), json_string(node), until < 0.0 ? "true" : "false", until_field,
      lost_goal.empty() ? std::string("null") : json_string(lost_goal));
}

void TraceWriter::repair(double t, std::string_view robot, std::string_view node) {
  if (!out_) return;
  *out_ << fmt::format(R"({{"type":"repair","t":{},"robot":{},"node":{}}})"
                       "\n",
                       t, json_string(robot), json_string(node));
}

}  // namespace mrpp::sim::detail
