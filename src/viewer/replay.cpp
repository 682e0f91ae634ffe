// The replay viewer: validates a trace and embeds it into the page template
// (src/viewer/replay_template.html, compiled in by cmake/embed_text.cmake).

#include "mrpp/viewer/replay.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <unordered_set>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "mrpp/core/error.hpp"
#include "mrpp/core/text.hpp"
#include "mrpp/io/files.hpp"

namespace mrpp::viewer {

namespace detail {
/// The page template, generated at build time from src/viewer/replay_template.html.
const std::string& replay_template();
}  // namespace detail

namespace {

using nlohmann::json;

constexpr std::string_view kTitleMarker = "@@MRPP_TITLE@@";
constexpr std::string_view kTraceMarker = "@@MRPP_TRACE@@";

/// Checks one trace line by line; every failure is a one-line mrpp::Error naming the line.
/// Every field the page reads is checked for its type here (the page, in turn, never turns data
/// into markup); a field the page starts to show must be checked here too.
class TraceChecker {
 public:
  explicit TraceChecker(std::string source) : source_(std::move(source)) {}

  void check(std::size_t line_no, std::string_view line) {
    line_ = line_no;
    json j;
    try {
      j = json::parse(line);
    } catch (const json::parse_error& e) {
      // nlohmann's message reads "[json.exception...] parse error at line 1, column C: why".
      std::string why = e.what();
      if (auto pos = why.find("column "); pos != std::string::npos) {
        if (auto colon = why.find(": ", pos); colon != std::string::npos)
          why = why.substr(colon + 2);
      }
      fail(fmt::format("invalid JSON at column {}: {}", e.byte, text::one_line(why, 120)));
    } catch (const json::exception& e) {
      // A number too large for a double (1e400) is out_of_range, not a parse error.
      std::string why = e.what();
      if (auto pos = why.find("] "); pos != std::string::npos) why = why.substr(pos + 2);
      fail(fmt::format("invalid JSON: {}", text::one_line(why, 120)));
    }
    if (!j.is_object()) fail("expected a JSON object");
    if (line_no == 1) {
      header(j);
    } else {
      event(j);
    }
  }

 private:
  [[noreturn]] void fail(const std::string& what) const {
    throw Error(fmt::format("{}: line {}: {}", source_, line_, what));
  }

  static bool is_name(const json& j) {
    return j.is_string() && !j.get_ref<const std::string&>().empty();
  }

  const std::string& string_field(const json& j, const char* key, const std::string& where) const {
    auto it = j.find(key);
    if (it == j.end() || !it->is_string())
      fail(fmt::format("{}: missing string \"{}\"", where, key));
    return it->get_ref<const std::string&>();
  }
  double number_field(const json& j, const char* key, const std::string& where) const {
    auto it = j.find(key);
    if (it == j.end() || !it->is_number() || !std::isfinite(it->get<double>())) {
      fail(fmt::format("{}: missing number \"{}\"", where, key));
    }
    return it->get<double>();
  }
  void optional_number(const json& j, const char* key, const std::string& where) const {
    if (j.contains(key)) number_field(j, key, where);
  }
  void optional_string(const json& j, const char* key, const std::string& where) const {
    if (j.contains(key)) string_field(j, key, where);
  }
  void node_name(const json& name, const std::string& where) const {
    if (!name.is_string())
      fail(fmt::format("{}: expected a node name, got {}", where, dumped(name)));
    if (!nodes_.contains(name.get_ref<const std::string&>())) {
      fail(fmt::format("{}: unknown node {}", where,
                       text::quoted(name.get_ref<const std::string&>())));
    }
  }
  void robot_name(const json& name, const std::string& where) const {
    if (!name.is_string() || !robots_.contains(name.get_ref<const std::string&>())) {
      fail(fmt::format("{}: unknown robot {}", where, dumped(name)));
    }
  }
  void known_node(const json& j, const char* key, const std::string& where) const {
    const std::string& name = string_field(j, key, where);
    if (!nodes_.contains(name)) fail(fmt::format("{}: unknown node {}", where, text::quoted(name)));
  }
  void known_robot(const json& j, const std::string& where) const {
    const std::string& name = string_field(j, "robot", where);
    if (!robots_.contains(name))
      fail(fmt::format("{}: unknown robot {}", where, text::quoted(name)));
  }
  void node_list(const json& list, const std::string& where) const {
    if (!list.is_array()) fail(where + ": expected a list of nodes");
    for (const json& n : list) node_name(n, where);
  }
  void robot_list(const json& e, const std::string& where) const {
    auto list = e.find("robots");
    if (list == e.end() || !list->is_array()) fail(where + ": missing array \"robots\"");
    for (const json& name : *list) robot_name(name, where);
  }
  static std::string dumped(const json& j) { return text::one_line(j.dump(), 60); }

  void header(const json& h) {
    if (h.value("type", json()) != "header") {
      fail(
          "the first line must be the header "
          "({\"type\":\"header\",\"format\":\"mrpp-trace/1\",...})");
    }
    auto format = h.find("format");
    if (format == h.end() || !format->is_string()) fail("header: missing string \"format\"");
    if (*format != kTraceFormat) {
      fail(fmt::format("header: unsupported format {} (this viewer reads {})",
                       text::quoted(format->get_ref<const std::string&>()), kTraceFormat));
    }
    optional_number(h, "duration", "header");
    optional_number(h, "seed", "header");
    optional_string(h, "planner", "header");
    if (h.contains("noise")) {
      const json& n = h["noise"];
      if (!n.is_object() || !std::all_of(n.begin(), n.end(), [](const json& v) {
            return v.is_number() && std::isfinite(v.get<double>());
          }))
        fail("header: \"noise\" must be an object of numbers");
    }
    auto map = h.find("map");
    if (map == h.end() || !map->is_object()) fail("header: missing object \"map\"");
    auto nodes = map->find("nodes");
    auto edges = map->find("edges");
    optional_string(*map, "name", "header: map");
    if (nodes == map->end() || !nodes->is_array()) fail("header: missing array \"map.nodes\"");
    if (edges == map->end() || !edges->is_array()) fail("header: missing array \"map.edges\"");
    for (std::size_t i = 0; i < nodes->size(); ++i) {
      const json& n = (*nodes)[i];
      const std::string where = fmt::format("map.nodes[{}]", i);
      if (!n.is_object()) fail(where + ": expected an object");
      if (!is_name(n.value("name", json()))) fail(where + ": missing node name");
      const std::string& name = n["name"].get_ref<const std::string&>();
      number_field(n, "x", where);
      number_field(n, "y", where);
      if (!nodes_.insert(name).second) {
        fail(fmt::format("{}: duplicate node name {}", where, text::quoted(name)));
      }
    }
    for (std::size_t i = 0; i < edges->size(); ++i) {
      const json& e = (*edges)[i];
      const std::string where = fmt::format("map.edges[{}]", i);
      if (!e.is_object()) fail(where + ": expected an object");
      known_node(e, "from", where);
      known_node(e, "to", where);
      optional_number(e, "length", where);
      optional_number(e, "max_speed", where);
      optional_number(e, "envelope_width", where);
      optional_string(e, "restriction", where);
    }
    auto robots = h.find("robots");
    if (robots == h.end() || !robots->is_array()) fail("header: missing array \"robots\"");
    for (std::size_t i = 0; i < robots->size(); ++i) {
      const json& r = (*robots)[i];
      const std::string where = fmt::format("robots[{}]", i);
      if (!r.is_object()) fail(where + ": expected an object");
      if (!is_name(r.value("name", json()))) fail(where + ": missing robot name");
      known_node(r, "start", where);
      optional_number(r, "speed", where);
      optional_number(r, "width", where);
      optional_string(r, "type", where);
      if (r.contains("attributes")) {
        const json& a = r["attributes"];
        if (!a.is_array() ||
            !std::all_of(a.begin(), a.end(), [](const json& x) { return x.is_string(); })) {
          fail(where + ": \"attributes\" must be a list of names");
        }
      }
      const std::string& name = r["name"].get_ref<const std::string&>();
      if (!robots_.insert(name).second) {
        fail(fmt::format("{}: duplicate robot name {}", where, text::quoted(name)));
      }
    }
  }

  void event(const json& e) {
    auto type_it = e.find("type");
    if (type_it == e.end() || !type_it->is_string()) fail("missing string \"type\"");
    const std::string& type = type_it->get_ref<const std::string&>();
    if (seen_summary_) fail("an event after the summary line");
    if (type == "header") fail("a second header");
    if (type == "summary") {
      seen_summary_ = true;
      summary(e);
      return;
    }
    const std::string where = type;
    const double t = number_field(e, "t", where);
    if (t < last_t_) {
      fail(fmt::format("{}: time {} is before the previous event's {} (times never decrease)",
                       where, t, last_t_));
    }
    last_t_ = t;
    if (type == "depart") {
      known_robot(e, where);
      known_node(e, "from", where);
      known_node(e, "to", where);
    } else if (type == "arrive") {
      known_robot(e, where);
      known_node(e, "node", where);
    } else if (type == "task") {
      known_robot(e, where);
      known_node(e, "goal", where);
      if (e.contains("start")) known_node(e, "start", where);
      optional_number(e, "optimal", where);
    } else if (type == "complete") {
      known_robot(e, where);
      known_node(e, "goal", where);
      number_field(e, "executed", where);
      number_field(e, "optimal", where);
    } else if (type == "defer") {
      known_robot(e, where);
      known_node(e, "to", where);
    } else if (type == "collision" || type == "deadlock") {
      robot_list(e, where);
      optional_string(e, "kind", where);
    } else if (type == "plan") {
      plan(e);
    } else if (type == "delay" || type == "dwell" || type == "breakdown" || type == "repair") {
      noise_event(e, type);
    }
  }

  // Execution noise (docs/trace-format.md): every field the viewer shows, with its type.
  void noise_event(const json& e, const std::string& type) const {
    known_robot(e, type);
    if (type == "delay") {
      known_node(e, "from", type);
      known_node(e, "to", type);
      number_field(e, "nominal", type);
      number_field(e, "actual", type);
      optional_string(e, "cause", type);
      return;
    }
    known_node(e, "node", type);
    if (type == "dwell") number_field(e, "until", type);
    if (type == "breakdown") {
      if (!e.contains("permanent") || !e["permanent"].is_boolean())
        fail("breakdown: \"permanent\" must be true or false");
      optional_number(e, "until", type);
      if (e.contains("task_lost") && !e["task_lost"].is_null()) known_node(e, "task_lost", type);
    }
  }

  void plan(const json& e) const {
    optional_number(e, "wall_us", "plan");
    if (e.contains("fragments")) {
      const json& f = e["fragments"];
      if (!f.is_object()) fail("plan: \"fragments\" must map robot names to lists of nodes");
      for (const auto& [robot, list] : f.items()) {
        robot_name(json(robot), "plan: fragments");
        if (!list.is_array()) {
          fail(fmt::format("plan: fragments of {} must be a list", text::quoted(robot)));
        }
        node_list(list, "plan: fragments of " + text::quoted(robot));
      }
    }
    if (e.contains("critical")) node_list(e["critical"], "plan: \"critical\"");
    if (e.contains("deadlocks")) {
      const json& d = e["deadlocks"];
      if (!d.is_array()) fail("plan: \"deadlocks\" must be a list of {kind, robots}");
      for (const json& item : d) {
        if (!item.is_object()) fail("plan: \"deadlocks\" must be a list of {kind, robots}");
        optional_string(item, "kind", "plan: deadlocks");
        robot_list(item, "plan: deadlocks");
      }
    }
    // Corridor Planner grants and queues: lists of {corridor, direction, robots}.
    for (const char* key : {"grants", "queues"}) {
      if (!e.contains(key)) continue;
      const std::string where = fmt::format("plan: {}", key);
      const json& g = e[key];
      if (!g.is_array()) fail(where + " must be a list of {corridor, direction, robots}");
      for (const json& item : g) {
        if (!item.is_object()) fail(where + " must be a list of {corridor, direction, robots}");
        string_field(item, "corridor", where);
        optional_number(item, "direction", where);
        robot_list(item, where);
      }
    }
    if (e.contains("deferrals")) {
      const json& d = e["deferrals"];
      if (!d.is_object()) fail("plan: \"deferrals\" must map robot names to nodes");
      for (const auto& [robot, to] : d.items()) {
        robot_name(json(robot), "plan: deferrals");
        node_name(to, "plan: deferrals of " + text::quoted(robot));
      }
    }
  }

  // The summary's fields and their types. Fields not listed are kept but never shown.
  enum class Shape { kNumber, kNumberObject, kNumberList };
  void summary(const json& s) const {
    static constexpr std::pair<const char*, Shape> kFields[] = {
        {"throughput", Shape::kNumber},
        {"poe_task", Shape::kNumber},
        {"poe_avg", Shape::kNumber},
        {"plan_calls", Shape::kNumber},
        {"plan_wall_us_p50", Shape::kNumber},
        {"plan_wall_us_max", Shape::kNumber},
        {"waiting_share", Shape::kNumber},
        {"longest_stuck_s", Shape::kNumber},
        {"robots_stuck_at_end", Shape::kNumber},
        {"longest_task_s", Shape::kNumber},
        {"longest_task_x_optimal", Shape::kNumber},
        {"oldest_open_task_s", Shape::kNumber},
        {"tasks_open_over_600s", Shape::kNumber},
        {"task_p95_s", Shape::kNumber},
        {"collisions", Shape::kNumberObject},
        {"deadlocks", Shape::kNumberObject},
        {"tasks_per_robot", Shape::kNumberList},
        {"noise", Shape::kNumberObject},
    };
    // null stands for an undefined number (a POE without tasks).
    auto number = [](const json& v) {
      return v.is_null() || (v.is_number() && std::isfinite(v.get<double>()));
    };
    for (const auto& [key, shape] : kFields) {
      auto it = s.find(key);
      if (it == s.end()) continue;
      bool ok = false;
      switch (shape) {
        case Shape::kNumber:
          ok = number(*it);
          break;
        case Shape::kNumberObject:
          ok = it->is_object() && std::all_of(it->begin(), it->end(), number);
          break;
        case Shape::kNumberList:
          ok = it->is_array() && std::all_of(it->begin(), it->end(), number);
          break;
      }
      if (!ok) {
        fail(fmt::format("summary: \"{}\" must be {}, got {}", key,
                         shape == Shape::kNumber         ? "a number"
                         : shape == Shape::kNumberObject ? "an object of numbers"
                                                         : "a list of numbers",
                         dumped(*it)));
      }
    }
  }

  std::string source_;
  std::size_t line_ = 0;
  std::unordered_set<std::string> nodes_;
  std::unordered_set<std::string> robots_;
  double last_t_ = -std::numeric_limits<double>::infinity();
  bool seen_summary_ = false;
};

/// Escapes text for an HTML element's content or an attribute value.
std::string html_escape(std::string_view s) {
  std::string out;
  out.reserve(s.size());
  for (char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&#39;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

}  // namespace

std::string render_replay_html(std::string_view trace_jsonl, const std::string& source_name) {
  if (trace_jsonl.starts_with("\xEF\xBB\xBF")) trace_jsonl.remove_prefix(3);  // UTF-8 BOM
  TraceChecker checker(source_name);
  // The lines as they are, but with every '<' written as \u003c: in valid JSON a '<' can only be
  // inside a string, where the escape means the same, and without '<' the data can never close
  // (</script>) or confuse (<!--) the <script> element that holds it.
  std::string data;
  data.reserve(trace_jsonl.size() + trace_jsonl.size() / 64);
  std::size_t line_no = 0;
  std::size_t pos = 0;
  while (pos < trace_jsonl.size()) {
    auto end = trace_jsonl.find('\n', pos);
    if (end == std::string_view::npos) end = trace_jsonl.size();
    std::string_view line = trace_jsonl.substr(pos, end - pos);
    pos = end + 1;
    ++line_no;
    if (line.ends_with('\r')) line.remove_suffix(1);
    if (line.find_first_not_of(" \t") == std::string_view::npos) {
      throw Error(fmt::format("{}: line {}: blank line", source_name, line_no));
    }
    checker.check(line_no, line);
    for (char c : line) {
      if (c == '<') {
        data += "\\u003c";
      } else {
        data += c;
      }
    }
    data += '\n';
  }
  if (line_no == 0) throw Error(fmt::format("{}: line 1: empty trace (no header)", source_name));

  // Both markers are found in the template before either is filled in, so neither the name nor
  // the data can be mistaken for a marker.
  const std::string& page_template = detail::replay_template();
  const auto title_at = page_template.find(kTitleMarker);
  const auto trace_at = page_template.find(kTraceMarker);
  if (title_at == std::string::npos || trace_at == std::string::npos || title_at > trace_at) {
    throw Error("replay template: markers missing");  // a build problem, not bad input
  }
  std::string page;
  page.reserve(page_template.size() + data.size() + source_name.size());
  page.append(page_template, 0, title_at);
  page += html_escape(text::to_valid_utf8(source_name));
  page.append(page_template, title_at + kTitleMarker.size(),
              trace_at - title_at - kTitleMarker.size());
  page += data;
  page.append(page_template, trace_at + kTraceMarker.size());
  return page;
}

void write_replay_html(const std::filesystem::path& trace, const std::filesystem::path& out) {
  files::check_distinct({{"TRACE", trace}}, {{"-o", out}});
  files::OutputFile page_file(out, "the replay page");  // refuses a bad output before the work
  const std::string text = files::read_file(trace, "trace");
  page_file.stream() << render_replay_html(text, trace.string());
  page_file.commit();
}

}  // namespace mrpp::viewer
