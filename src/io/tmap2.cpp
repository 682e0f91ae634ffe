#include "mrpp/io/tmap2.hpp"

#include <fmt/chrono.h>
#include <fmt/format.h>
#include <yaml-cpp/depthguard.h>
#include <yaml-cpp/exceptions.h>

#include <charconv>
#include <cmath>
#include <ctime>
#include <deque>
#include <iterator>
#include <limits>
#include <optional>
#include <ostream>
#include <stdexcept>
#include <system_error>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include "io/text_file.hpp"
#include "io/yaml_tree.hpp"
#include "mrpp/core/error.hpp"
#include "mrpp/core/text.hpp"
#include "mrpp/io/files.hpp"
#include "mrpp/map/limits.hpp"
#include "mrpp/routing/permissions.hpp"

namespace mrpp::io {

namespace {

using detail::yaml_get;
using detail::YamlNode;

// Names and values from the file, quoted and cut short for one-line messages.
std::string q(std::string_view s) {
  return text::quoted(s);
}

// ---------------------------------------------------------------------------------------------
// Reading

std::string_view trim(std::string_view s) {
  const auto first = s.find_first_not_of(" \t\r\n");
  if (first == std::string_view::npos) return {};
  const auto last = s.find_last_not_of(" \t\r\n");
  return s.substr(first, last - first + 1);
}

// A YAML float (1.1 and 1.2 spellings: "+1.5", "1e-3", ".inf", "-.Inf", ".nan"), whole text only.
std::optional<double> to_double(std::string_view s) {
  s = trim(s);
  bool negative = false;
  if (!s.empty() && (s[0] == '+' || s[0] == '-')) {
    negative = s[0] == '-';
    s.remove_prefix(1);
    if (!s.empty() && (s[0] == '+' || s[0] == '-')) return std::nullopt;
  }
  if (s == ".inf" || s == ".Inf" || s == ".INF") {
    return negative ? -std::numeric_limits<double>::infinity()
                    : std::numeric_limits<double>::infinity();
  }
  if (s == ".nan" || s == ".NaN" || s == ".NAN") return std::numeric_limits<double>::quiet_NaN();
  double v = 0.0;
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (s.empty() || ec != std::errc() || ptr != s.data() + s.size()) return std::nullopt;
  return negative ? -v : v;
}

// A restriction expression as written in the file: '' and null mean no restriction, and YAML
// booleans are spelled the way the expression language spells them.
std::string normalise_restriction(std::string_view s) {
  s = trim(s);
  if (s.empty() || s == "true" || s == "TRUE" || s == "True") return "True";
  if (s == "false" || s == "FALSE" || s == "False") return "False";
  return std::string(s);
}

// The conjunction of two restriction expressions, without noise for the common "True".
std::string conjoin(const std::string& a, const std::string& b) {
  if (a == "True") return b;
  if (b == "True" || a == b) return a;
  return "(" + a + ") and (" + b + ")";
}

struct PendingEdge {
  // Copies, not views into the text or the YAML tree: both are freed before the map is built.
  std::string id;  // edge_id as written, or FROM_TO
  std::string to;
  int line = 0;
  map::EdgeSpec spec;
};

struct PendingNode {
  std::string name;
  double x = 0.0, y = 0.0;
  int line = 0;
  std::vector<std::string> tags;
  std::string restriction = "True";
  std::vector<PendingEdge> edges;
};

class Tmap2Reader {
 public:
  Tmap2Reader(const std::string& source, const Tmap2Options& options, std::size_t text_bytes)
      : source_(source),
        options_(options),
        restriction_budget_(map::kRestrictionBytesPerInputByte * text_bytes +
                            map::kRestrictionBytesBase) {}

  /// What the map is built from, read out of the YAML tree so that the tree (and the text) can
  /// be freed first: at the peak they were most of the reader's memory.
  struct Collected {
    std::string name;
    std::vector<PendingNode> nodes;
    std::unordered_map<std::string_view, std::size_t> index;  // keys: the nodes' names
  };

  /// The sink for the fast YAML reader: reads each node entry out as soon as it is parsed, so
  /// that the tree never holds the whole nodes list. An entry that is not a valid node is left
  /// in the tree and read again by collect(), which then reports it in file order.
  bool take(const YamlNode* item, std::size_t i) {
    try {
      PendingNode n = read_node(item, i);
      if (streamed_.size() <= i) streamed_.resize(i + 1);
      streamed_[i] = std::move(n);
      return true;
    } catch (...) {
      return false;
    }
  }
  void forget_taken() { streamed_.clear(); }

  Collected collect(const YamlNode* root) {
    if (root == nullptr || root->is_null()) fail(0, "the file is empty (expected a tmap2 map)");
    if (!root->is_map()) {
      fail(root->line, "not a tmap2 map: the top level is not a mapping");
    }
    const YamlNode* list = yaml_get(root, "nodes");
    if (list == nullptr) fail(root->line, "no 'nodes' list (is this a tmap2 file?)");
    if (!list->is_null() && !list->is_sequence()) fail(list->line, "'nodes' is not a list");
    if (list->is_null() || list->items().empty()) fail(list->line, "the map has no nodes");

    Collected c;
    // The entries take() read out are already in place; the others are read here.
    std::vector<PendingNode>& nodes = c.nodes;
    nodes = std::move(streamed_);
    nodes.resize(list->items().size());  // never resized again: the index keys stay valid
    std::unordered_map<std::string_view, std::size_t>& index = c.index;
    index.reserve(list->items().size());
    for (std::size_t i = 0; i < list->items().size(); ++i) {
      const YamlNode* item = list->items()[i];
      if (item != nullptr) nodes[i] = read_node(item, i);
      const PendingNode& n = nodes[i];
      const auto [it, fresh] = index.emplace(n.name, i);
      if (!fresh) {
        fail(n.line, fmt::format("duplicate node name {} (first defined at line {})", q(n.name),
                                 nodes[it->second].line));
      }
    }

    c.name = map_name(root);
    return c;
  }

  /// Builds the map, emptying `c` as it goes: each node's edges are freed once the builder has
  /// them, and the rest before the builder derives the map (the records were as large as the
  /// map itself at the peak).
  map::Map build(Collected& c) const {
    std::vector<PendingNode>& nodes = c.nodes;
    const std::unordered_map<std::string_view, std::size_t>& index = c.index;
    map::MapBuilder builder(source_);
    // A map without a name is named after its file, whose path need not be UTF-8.
    builder.set_name(c.name.empty() ? text::to_valid_utf8(source_) : std::move(c.name));
    builder.set_default_max_speed(options_.default_max_speed);

    // Checked here rather than left to MapBuilder so that the message can give the line. The
    // builder takes edges before the nodes they name, so the names can be moved into it after.
    std::unordered_set<std::uint64_t> seen;
    std::size_t restriction_bytes = 0;
    for (std::size_t from = 0; from < nodes.size(); ++from) {
      PendingNode& n = nodes[from];
      for (PendingEdge& e : n.edges) {
        const auto target = index.find(e.to);
        if (target == index.end()) {
          fail(e.line, fmt::format("edge {} from node {} goes to unknown node {}", q(e.id),
                                   q(n.name), q(e.to)));
        }
        const std::size_t to = target->second;
        if (to == from)
          fail(e.line, fmt::format("edge {} of node {} is a self-loop", q(e.id), q(n.name)));
        if (!seen.insert((static_cast<std::uint64_t>(from) << 32) | to).second) {
          fail(e.line, fmt::format("edge {}: node {} has two edges to node {}", q(e.id), q(n.name),
                                   q(e.to)));
        }
        const PendingNode& t = nodes[to];
        // A node restriction keeps robots off the node, that is off every edge into it. The
        // joined expression is one level deeper, so it is checked too; and since a node's
        // expression is copied to each edge into it, their total size is bounded.
        e.spec.restriction = conjoin(e.spec.restriction, t.restriction);
        check_restriction(e.spec.restriction, e.line, fmt::format("edge {}", q(e.id)));
        restriction_bytes += e.spec.restriction.size();
        if (restriction_bytes > restriction_budget_) {
          fail(e.line, fmt::format("the restrictions of the edges add up to more than {} bytes "
                                   "(node restrictions are copied to every edge into the node)",
                                   restriction_budget_));
        }
        builder.add_edge(n.name, std::move(e.to), std::move(e.spec));
      }
      std::vector<PendingEdge>().swap(n.edges);
    }
    c.index = decltype(c.index)();  // its keys view the names moved out below
    for (PendingNode& n : nodes) {
      builder.add_node(std::move(n.name), n.x, n.y, std::move(n.tags));
    }
    c = {};
    return std::move(builder).build();
  }

 private:
  [[noreturn]] void fail(int line, const std::string& what) const {
    if (line > 0) throw MapError(source_, fmt::format("line {}: {}", line, what));
    throw MapError(source_, what);
  }

  static int line_of(const YamlNode* n, int fallback) {
    return n != nullptr && n->line > 0 ? n->line : fallback;
  }

  std::string map_name(const YamlNode* root) const {
    for (const char* key : {"name", "pointset", "metric_map"}) {
      const YamlNode* n = yaml_get(root, key);
      if (n != nullptr && n->is_scalar() && !trim(n->scalar).empty()) {
        return std::string(trim(n->scalar));
      }
    }
    return {};
  }

  // A finite or infinite number; `what` names it in messages ("node 'a': pose.position.x").
  double number(const YamlNode* n, int line, const std::string& what) const {
    if (n == nullptr || n->is_null()) fail(line, what + " is missing");
    if (!n->is_scalar()) fail(line_of(n, line), what + " is not a number (it is a list or map)");
    const std::optional<double> v = to_double(n->scalar);
    if (!v) fail(line_of(n, line), fmt::format("{} is not a number: {}", what, q(n->scalar)));
    if (std::isnan(*v)) fail(line_of(n, line), what + " is not a number: NaN");
    return *v;
  }

  std::string restriction(const YamlNode* n, int line, const std::string& what) const {
    if (n == nullptr || n->is_null()) return "True";
    const YamlNode* expression = n;
    if (n->is_map()) {
      // Older maps: {robot_type: '', task_name: '', transition: ''}. Only robot_type limits which
      // robots may plan over the element; the other keys are runtime matters.
      expression = yaml_get(n, "robot_type");
      if (expression == nullptr || expression->is_null()) return "True";
    }
    if (!expression->is_scalar()) {
      fail(line_of(n, line), what + ": restriction is not an expression string");
    }
    std::string r = normalise_restriction(expression->scalar);
    check_restriction(r, line_of(expression, line), what);
    return r;
  }

  // Every expression is parsed here, at load, so that a map that loads also plans; an expression
  // met before is not parsed again (maps repeat a handful of them thousands of times).
  void check_restriction(const std::string& r, int line, const std::string& what) const {
    if (r == "True" || checked_restrictions_.contains(r)) return;
    try {
      routing::check_restriction(r);
    } catch (const ConfigError& e) {
      fail(line, fmt::format("{}: {}", what, e.what()));
    }
    checked_restrictions_.insert(r);
  }

  PendingNode read_node(const YamlNode* item, std::size_t i) const {
    PendingNode out;
    out.line = line_of(item, 0);
    if (item == nullptr || !item->is_map()) {
      fail(out.line, fmt::format("nodes entry #{} is not a mapping", i + 1));
    }
    // Items are {meta, node}; accept a bare node too.
    const YamlNode* node = yaml_get(item, "node");
    if (node == nullptr) node = item;
    if (!node->is_map())
      fail(line_of(node, out.line), fmt::format("nodes entry #{}: 'node' is not a mapping", i + 1));

    const YamlNode* name = yaml_get(node, "name");
    if (name == nullptr || !name->is_scalar() || trim(name->scalar).empty()) {
      fail(out.line, fmt::format("nodes entry #{} has no node name", i + 1));
    }
    out.name = name->scalar;
    const std::string what = fmt::format("node {}", q(out.name));

    const YamlNode* position = yaml_get(yaml_get(node, "pose"), "position");
    if (position == nullptr || position->is_null()) fail(out.line, what + " has no pose.position");
    if (!position->is_map()) {
      fail(line_of(position, out.line), what + ": pose.position is not a mapping with x and y");
    }
    out.x = number(yaml_get(position, "x"), position->line, what + ": pose.position.x");
    out.y = number(yaml_get(position, "y"), position->line, what + ": pose.position.y");
    if (!std::isfinite(out.x) || !std::isfinite(out.y)) {
      fail(position->line, what + ": pose.position is not finite");
    }
    if (std::abs(out.x) > map::kMaxCoordinate || std::abs(out.y) > map::kMaxCoordinate) {
      fail(position->line, fmt::format("{}: pose.position ({}, {}) is out of range: coordinates "
                                       "must be within +-{} m",
                                       what, out.x, out.y, map::kMaxCoordinate));
    }

    if (const YamlNode* tags = yaml_get(yaml_get(item, "meta"), "tag")) {
      if (tags->is_scalar()) {
        out.tags.emplace_back(tags->scalar);
      } else if (tags->is_sequence()) {
        for (const YamlNode* t : tags->items()) {
          if (!t->is_scalar())
            fail(line_of(t, out.line), what + ": meta.tag is not a list of names");
          out.tags.emplace_back(t->scalar);
        }
      } else if (!tags->is_null()) {
        fail(line_of(tags, out.line), what + ": meta.tag is not a list of names");
      }
    }
    out.restriction = restriction_of(node, out.line, what);

    const YamlNode* edges = yaml_get(node, "edges");
    if (edges != nullptr && !edges->is_null()) {
      if (!edges->is_sequence()) fail(line_of(edges, out.line), what + ": 'edges' is not a list");
      out.edges.reserve(edges->items().size());
      for (std::size_t k = 0; k < edges->items().size(); ++k) {
        out.edges.push_back(read_edge(edges->items()[k], out, k));
      }
    }
    return out;
  }

  // restrictions_planning wins over the older restrictions.
  std::string restriction_of(const YamlNode* element, int line, const std::string& what) const {
    const YamlNode* r = yaml_get(element, "restrictions_planning");
    if (r == nullptr || r->is_null()) r = yaml_get(element, "restrictions");
    return restriction(r, line, what);
  }

  PendingEdge read_edge(const YamlNode* e, const PendingNode& from, std::size_t k) const {
    PendingEdge out;
    out.line = line_of(e, from.line);
    if (!e->is_map()) {
      fail(out.line, fmt::format("node {}: edge #{} is not a mapping", q(from.name), k + 1));
    }
    const YamlNode* id = yaml_get(e, "edge_id");
    const YamlNode* to = yaml_get(e, "node");
    if (to == nullptr || !to->is_scalar() || trim(to->scalar).empty()) {
      if (id != nullptr && id->is_scalar()) {
        fail(out.line,
             fmt::format("edge {} of node {} has no target 'node'", q(id->scalar), q(from.name)));
      }
      fail(out.line, fmt::format("node {}: edge #{} has no target 'node'", q(from.name), k + 1));
    }
    out.to = to->scalar;
    if (id != nullptr && id->is_scalar() && !id->scalar.empty()) {
      out.id = id->scalar;
    } else {
      out.id = fmt::format("{}_{}", from.name, out.to);
    }
    const std::string what = fmt::format("edge {}", q(out.id));

    if (const YamlNode* action = yaml_get(e, "action"); action != nullptr && !action->is_null()) {
      if (!action->is_scalar()) fail(line_of(action, out.line), what + ": 'action' is not a name");
      if (!trim(action->scalar).empty()) out.spec.action = std::string(trim(action->scalar));
    }
    out.spec.restriction = restriction_of(e, out.line, what);

    const YamlNode* props = yaml_get(e, "properties");
    if (props != nullptr && !props->is_null() && !props->is_map()) {
      fail(line_of(props, out.line), what + ": 'properties' is not a mapping");
    }
    // Speed limit: properties.max_speed, else config top_vel, else the map default.
    const YamlNode* speed = yaml_get(props, "max_speed");
    std::string speed_what = what + ": properties.max_speed";
    if (speed == nullptr || speed->is_null()) {
      speed = config_top_vel(yaml_get(e, "config"));
      speed_what = what + ": config top_vel";
    }
    if (speed != nullptr && !speed->is_null()) {
      const double v = number(speed, out.line, speed_what);
      if (!(v > 0.0) || !std::isfinite(v)) {
        fail(line_of(speed, out.line),
             fmt::format("{} must be a positive, finite speed in m/s, got {}", speed_what,
                         q(speed->scalar)));
      }
      out.spec.max_speed = v;
    }
    const YamlNode* width = yaml_get(props, "envelope_width");
    std::string width_what = what + ": properties.envelope_width";
    if (width == nullptr || width->is_null()) {
      width = yaml_get(props, "width");
      width_what = what + ": properties.width";
    }
    if (width != nullptr && !width->is_null()) {
      const double w = number(width, out.line, width_what);
      if (!(w > 0.0)) {
        fail(line_of(width, out.line),
             fmt::format("{} must be positive (metres), got {}", width_what, q(width->scalar)));
      }
      out.spec.envelope_width = w;
    }
    if (const YamlNode* length = yaml_get(props, "length");
        length != nullptr && !length->is_null()) {
      const double l = number(length, out.line, what + ": properties.length");
      if (!(l > 0.0) || !std::isfinite(l)) {
        fail(line_of(length, out.line),
             fmt::format("{}: properties.length must be a positive, finite length in metres, got "
                         "{}",
                         what, q(length->scalar)));
      }
      out.spec.length = l;
    }
    return out;
  }

  // `top_vel` from an edge's config, which is a map ({top_vel: 0.55, ...}) in older maps and a
  // list of {namespace, name, value} items (or of one-key maps) in newer ones.
  static const YamlNode* config_top_vel(const YamlNode* config) {
    if (config == nullptr) return nullptr;
    if (config->is_map()) return yaml_get(config, "top_vel");
    if (config->is_sequence()) {
      for (const YamlNode* item : config->items()) {
        if (const YamlNode* v = yaml_get(item, "top_vel")) return v;
        const YamlNode* name = yaml_get(item, "name");
        if (name != nullptr && name->is_scalar() && trim(name->scalar) == "top_vel") {
          return yaml_get(item, "value");
        }
      }
    }
    return nullptr;
  }

  std::vector<PendingNode> streamed_;  // entries take() read out, by position
  const std::string& source_;
  const Tmap2Options& options_;
  std::size_t restriction_budget_;
  // Restriction expressions already parsed (a map repeats a handful of them many times).
  mutable std::unordered_set<std::string> checked_restrictions_;
};

// ---------------------------------------------------------------------------------------------
// Writing

// Shortest text that reads back to exactly `v`, always spelled as a YAML float.
std::string yaml_double(double v) {
  if (std::isinf(v)) return v > 0 ? ".inf" : "-.inf";
  if (std::isnan(v)) return ".nan";
  char buf[64];
  const auto [ptr, ec] = std::to_chars(buf, buf + sizeof buf, v);
  std::string s(buf, ec == std::errc() ? ptr : buf);
  // PyYAML (YAML 1.1) reads "1e+20" and "3" as a string and an int; "1.0e+20" and "3.0" are floats.
  const auto e = s.find('e');
  if (s.find('.') == std::string::npos) s.insert(e == std::string::npos ? s.size() : e, ".0");
  return s;
}

// A string as a YAML scalar that every YAML reader takes as that string (never a number, boolean
// or null): single-quoted, or double-quoted with escapes if it holds control characters.
std::string yaml_string(std::string_view s) {
  bool control = false;
  for (char c : s) control = control || static_cast<unsigned char>(c) < 0x20 || c == 0x7F;
  if (control) return text::yaml_double_quoted(s);
  std::string out;
  out.reserve(s.size() + 2);
  out += '\'';
  for (char c : s) {
    if (c == '\'') out += '\'';
    out += c;
  }
  out += '\'';
  return out;
}

std::string tmap2_text(const map::Map& m) {
  const std::string name = yaml_string(m.name());
  std::string out;
  out.reserve(m.node_count() * 1500 + m.edge_count() * 700);
  auto w = [&out](fmt::string_view f, auto&&... args) {
    fmt::format_to(std::back_inserter(out), fmt::runtime(f), std::forward<decltype(args)>(args)...);
  };
  w("meta:\n  last_updated: {:%Y-%m-%d_%H-%M-%S}\n", fmt::gmtime(std::time(nullptr)));
  w("metric_map: {}\nname: {}\nnodes:\n", name, name);
  for (NodeId id = 0; id < m.node_count(); ++id) {
    const map::Node& n = m.node(id);
    const std::string node_name = yaml_string(n.name);
    w("- meta:\n    map: {}\n    node: {}\n    pointset: {}\n", name, node_name, name);
    if (n.tags.empty()) {
      out += "    tag: []\n";
    } else {
      out += "    tag:\n";
      for (const std::string& t : n.tags) w("    - {}\n", yaml_string(t));
    }
    out += "  node:\n";
    const auto out_edges = m.out_edges(id);
    if (out_edges.empty()) out += "    edges: []\n";
    if (!out_edges.empty()) out += "    edges:\n";
    for (const EdgeId eid : out_edges) {
      const map::Edge& e = m.edge(eid);
      const map::Node& to = m.node(e.to);
      w("    - action: {}\n"
        "      action_type: move_base_msgs/MoveBaseGoal\n"
        "      config: []\n"
        "      edge_id: {}\n"
        "      fail_policy: fail\n"
        "      goal:\n"
        "        target_pose:\n"
        "          header:\n"
        "            frame_id: $node.parent_frame\n"
        "          pose: $node.pose\n"
        "      node: {}\n"
        "      properties:\n"
        "        max_speed: {}\n",
        yaml_string(e.action), yaml_string(n.name + "_" + to.name), yaml_string(to.name),
        yaml_double(e.max_speed));
      if (std::isfinite(e.envelope_width)) {
        w("        envelope_width: {}\n", yaml_double(e.envelope_width));
      }
      w("        length: {}\n"
        "      recovery_behaviours_config: ''\n"
        "      restrictions_planning: {}\n"
        "      restrictions_runtime: 'True'\n",
        yaml_double(e.length), yaml_string(e.restriction));
    }
    w("    localise_by_topic: ''\n"
      "    name: {}\n"
      "    parent_frame: map\n"
      "    pose:\n"
      "      orientation:\n"
      "        w: 1.0\n"
      "        x: 0.0\n"
      "        y: 0.0\n"
      "        z: 0.0\n"
      "      position:\n"
      "        x: {}\n"
      "        y: {}\n"
      "        z: 0.0\n"
      "    properties:\n"
      "      xy_goal_tolerance: 0.3\n"
      "      yaw_goal_tolerance: 0.1\n"
      "    restrictions_planning: 'True'\n"
      "    restrictions_runtime: 'True'\n"
      "    verts:\n",
      node_name, yaml_double(n.x), yaml_double(n.y));
    // The node's influence zone: the regular octagon of radius 0.75 m the LCAS tools draw.
    static constexpr std::pair<const char*, const char*> kOctagon[] = {
        {"0.69", "0.287"},   {"0.287", "0.69"},   {"-0.287", "0.69"}, {"-0.69", "0.287"},
        {"-0.69", "-0.287"}, {"-0.287", "-0.69"}, {"0.287", "-0.69"}, {"0.69", "-0.287"}};
    for (const auto& [x, y] : kOctagon) w("    - x: {}\n      y: {}\n", x, y);
  }
  w("pointset: {}\n", name);
  out +=
      "transformation:\n"
      "  child: topo_map\n"
      "  parent: map\n"
      "  rotation:\n"
      "    w: 1.0\n"
      "    x: 0.0\n"
      "    y: 0.0\n"
      "    z: 0.0\n"
      "  translation:\n"
      "    x: 0.0\n"
      "    y: 0.0\n"
      "    z: 0.0\n";
  return out;
}

}  // namespace

namespace {

// `file`, if given, holds yaml_text: the pages each pass has gone through are given back as it
// goes, and the whole text is freed once the map's contents are read out.
map::Map parse_tmap2_text(std::string_view yaml_text, const std::string& source_name,
                          const Tmap2Options& options, detail::FileText* file) {
  if (!(options.default_max_speed > 0.0) || !std::isfinite(options.default_max_speed)) {
    throw ConfigError(
        fmt::format("default max speed must be a positive, finite speed in m/s, got {}",
                    options.default_max_speed));
  }
  detail::ReadProgress progress;
  if (file != nullptr) progress = [file](const char* p) { file->release_before(p); };
  detail::check_text(yaml_text, source_name, progress);
  Tmap2Reader reader(source_name, options, yaml_text.size());
  const detail::ItemSink sink = [&reader](const YamlNode* item, std::size_t i) {
    return reader.take(item, i);
  };
  std::unique_ptr<detail::YamlDoc> doc;
  try {
    if (options.fast_reader) doc = detail::parse_yaml_fast(yaml_text, sink, progress);
  } catch (const std::length_error& e) {
    throw MapError(source_name, e.what());
  }
  if (!doc) {
    reader.forget_taken();
    try {
      doc = detail::parse_yaml_cpp(yaml_text, map::kYamlNodesBase + yaml_text.size());
    } catch (const YAML::DeepRecursion& e) {
      // Its own message ("bad file") would mislead.
      throw MapError(source_name,
                     fmt::format("line {}: YAML nesting is too deep", e.mark.line + 1));
    } catch (const YAML::Exception& e) {
      const std::string what = fmt::format("malformed YAML: {}", e.msg);
      if (e.mark.line >= 0) {
        throw MapError(source_name, fmt::format("line {}: {}", e.mark.line + 1, what));
      }
      throw MapError(source_name, what);
    } catch (const std::length_error& e) {
      throw MapError(source_name, e.what());
    }
  }
  Tmap2Reader::Collected collected = reader.collect(doc->root());
  doc.reset();
  if (file != nullptr) file->close();
  return reader.build(collected);
}

}  // namespace

map::Map parse_tmap2(std::string_view yaml_text, const std::string& source_name,
                     const Tmap2Options& options) {
  return parse_tmap2_text(yaml_text, source_name, options, nullptr);
}

map::Map read_tmap2(const std::filesystem::path& file, const Tmap2Options& options) {
  detail::FileText text(file);
  return parse_tmap2_text(text.text(), file.string(), options, &text);
}

void write_tmap2(const map::Map& m, std::ostream& out) {
  const std::string text = tmap2_text(m);
  out.write(text.data(), static_cast<std::streamsize>(text.size()));
  out.flush();
  if (!out) throw MapError(m.name(), "cannot write the map: the output stream failed");
}

void write_tmap2(const map::Map& m, const std::filesystem::path& file) {
  const std::string text = tmap2_text(m);
  try {
    files::write_file(file, text, "map file");
  } catch (const files::FileError& e) {
    throw MapError(file.string(), e.reason());
  }
}

}  // namespace mrpp::io
