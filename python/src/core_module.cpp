// mrpp._core: the thin pybind11 layer under the Python package `mrpp` (python/mrpp/). It binds
// the library's public API and nothing else; the package shapes it into Python (records, keyword
// arguments, docstrings). Results with many or growing fields (metrics, trial records, map info)
// cross as the library's own JSON text, so a field added in C++ reaches Python without an edit
// here. Simulations and experiments run with the GIL released.
#include <pybind11/functional.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <fmt/format.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "mrpp/core/error.hpp"
#include "mrpp/core/number_list.hpp"
#include "mrpp/core/version.hpp"
#include "mrpp/experiment/runner.hpp"
#include "mrpp/experiment/trials.hpp"
#include "mrpp/io/files.hpp"
#include "mrpp/io/map_file.hpp"
#include "mrpp/io/tmap2.hpp"
#include "mrpp/map/default_map.hpp"
#include "mrpp/map/map_stats.hpp"
#include "mrpp/map/polytunnel.hpp"
#include "mrpp/metrics/metrics.hpp"
#include "mrpp/planners/registry.hpp"
#include "mrpp/planning/planner.hpp"
#include "mrpp/routing/route_search.hpp"
#include "mrpp/sim/coordinator.hpp"
#include "mrpp/sim/noise.hpp"
#include "mrpp/sim/simulator.hpp"

namespace py = pybind11;

namespace mrpp::python {

namespace {

/// A loaded map, shared read-only by every simulation that uses it.
struct MapHandle {
  std::shared_ptr<const map::Map> map;
  std::string source;  ///< the file it came from; empty for the default or a generated map
};

std::shared_ptr<MapHandle> wrap(map::Map m, std::string source = {}) {
  return std::make_shared<MapHandle>(
      MapHandle{std::make_shared<const map::Map>(std::move(m)), std::move(source)});
}

void require_positive(double v, const char* what, const char* unit) {
  if (!(v > 0.0) || !std::isfinite(v))
    throw ConfigError(fmt::format("{} must be a positive number of {}, got {}", what, unit, v));
}

// ---- maps ------------------------------------------------------------------------------------

py::tuple node_record(const map::Node& n) {
  return py::make_tuple(n.name, n.x, n.y, py::tuple(py::cast(n.tags)));
}

py::list node_records(const MapHandle& h) {
  py::list out;
  for (const map::Node& n : h.map->nodes()) out.append(node_record(n));
  return out;
}

py::list edge_records(const MapHandle& h) {
  const map::Map& m = *h.map;
  py::list out;
  for (const map::Edge& e : m.edges()) {
    out.append(py::make_tuple(m.node(e.from).name, m.node(e.to).name, e.length, e.max_speed,
                              e.envelope_width, e.action, e.restriction));
  }
  return out;
}

/// Packed columns for numpy.frombuffer: node x,y (float64 pairs), edge from,to node indices
/// (int64 pairs), edge length and max_speed (float64).
py::dict map_columns(const MapHandle& h) {
  const map::Map& m = *h.map;
  std::vector<double> xy, length, speed;
  std::vector<std::int64_t> index;
  xy.reserve(2 * m.node_count());
  for (const map::Node& n : m.nodes()) {
    xy.push_back(n.x);
    xy.push_back(n.y);
  }
  for (const map::Edge& e : m.edges()) {
    index.push_back(e.from);
    index.push_back(e.to);
    length.push_back(e.length);
    speed.push_back(e.max_speed);
  }
  auto bytes = [](const auto& v) {
    return py::bytes(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(v[0]));
  };
  py::dict d;
  d["xy"] = bytes(xy);
  d["edge_index"] = bytes(index);
  d["length"] = bytes(length);
  d["max_speed"] = bytes(speed);
  return d;
}

std::optional<py::tuple> shortest_route(const MapHandle& h, const std::string& from,
                                        const std::string& to, std::optional<double> speed,
                                        const std::string& by) {
  const map::Map& m = *h.map;
  if (by != "distance" && by != "time")
    throw ConfigError(fmt::format("by must be 'distance' or 'time', got '{}'", by));
  if (speed) require_positive(*speed, "speed", "m/s");
  const NodeId a = m.node_id(from), b = m.node_id(to);
  routing::SearchOptions so;
  so.metric = by == "time" ? routing::CostMetric::kTime : routing::CostMetric::kDistance;
  // No robot speed: only the edges' limits bound the travel time.
  so.speed = speed.value_or(std::numeric_limits<double>::infinity());
  routing::RouteSearch search(m);
  const auto r = search.shortest(a, b, so);
  if (!r) return std::nullopt;
  std::vector<std::string> names;
  names.reserve(r->nodes.size());
  for (NodeId n : r->nodes) names.push_back(m.node(n).name);
  return py::make_tuple(names, r->length, r->time);
}

// ---- the polytunnel generator ----------------------------------------------------------------

// Every PolytunnelParams field by its CLI name (flags with underscores), read and written
// through Python objects. The package checks the Python types; ranges are the library's.
struct PolytunnelField {
  const char* name;
  py::object (*get)(const map::PolytunnelParams&);
  void (*set)(map::PolytunnelParams&, py::handle);
};

std::size_t count_value(py::handle v, const char* name) {
  const auto n = v.cast<long long>();
  if (n < 0)
    throw MapError("polytunnel generator",
                   fmt::format("{} must not be negative (got {})", name, n));
  return static_cast<std::size_t>(n);
}

#define MRPP_COUNT_FIELD(f)                                                                       \
  PolytunnelField {                                                                               \
#f, [](const map::PolytunnelParams& p)                                                        \
             -> py::object { return py::int_(p.f); },                                             \
                                                   [](map::PolytunnelParams & p,                  \
                                                      py::handle v) { p.f = count_value(v, #f); } \
  }
#define MRPP_VALUE_FIELD(f, T)                                                                \
  PolytunnelField {                                                                           \
#f, [](const map::PolytunnelParams& p)                                                    \
             -> py::object { return py::cast(p.f); }, [](map::PolytunnelParams & p,           \
                                                         py::handle v) { p.f = v.cast<T>(); } \
  }

const std::vector<PolytunnelField>& polytunnel_fields() {
  static const std::vector<PolytunnelField> fields{
      MRPP_VALUE_FIELD(name, std::string),
      MRPP_COUNT_FIELD(tunnels),
      MRPP_COUNT_FIELD(rows_per_tunnel),
      MRPP_COUNT_FIELD(nodes_per_row),
      MRPP_VALUE_FIELD(row_length, double),
      MRPP_VALUE_FIELD(row_spacing, double),
      MRPP_VALUE_FIELD(tunnel_spacing, double),
      PolytunnelField{"row_ends",
                      [](const map::PolytunnelParams& p) -> py::object {
                        return py::str(std::string(map::to_string(p.row_ends)));
                      },
                      [](map::PolytunnelParams& p, py::handle v) {
                        const auto text = v.cast<std::string>();
                        const auto ends = map::parse_row_ends(text);
                        if (!ends)
                          throw MapError(
                              "polytunnel generator",
                              fmt::format("row_ends must be 'open' or 'dead-end', got '{}'", text));
                        p.row_ends = *ends;
                      }},
      MRPP_COUNT_FIELD(headland_lanes),
      MRPP_VALUE_FIELD(headland_diagonals, bool),
      MRPP_VALUE_FIELD(headland_offset, double),
      MRPP_VALUE_FIELD(lane_spacing, double),
      MRPP_COUNT_FIELD(road_nodes),
      MRPP_VALUE_FIELD(road_length, double),
      MRPP_VALUE_FIELD(row_speed, double),
      MRPP_VALUE_FIELD(headland_speed, double),
      MRPP_VALUE_FIELD(road_speed, double),
  };
  return fields;
}

#undef MRPP_COUNT_FIELD
#undef MRPP_VALUE_FIELD

py::dict polytunnel_defaults() {
  const map::PolytunnelParams p = map::default_polytunnel_params();
  py::dict d;
  for (const PolytunnelField& f : polytunnel_fields()) d[f.name] = f.get(p);
  return d;
}

std::shared_ptr<MapHandle> generate_polytunnel(const py::dict& given) {
  map::PolytunnelParams p = map::default_polytunnel_params();
  for (auto [key, value] : given) {
    const auto name = key.cast<std::string>();
    const PolytunnelField* field = nullptr;
    for (const PolytunnelField& f : polytunnel_fields()) {
      if (name == f.name) field = &f;
    }
    if (!field) throw ConfigError(fmt::format("polytunnel generator: no parameter '{}'", name));
    field->set(p, value);
  }
  map::Map m = [&] {
    py::gil_scoped_release unlocked;
    return map::generate_polytunnel(p);
  }();
  return wrap(std::move(m));
}

// ---- planners --------------------------------------------------------------------------------

const char* type_name(planning::ParamType t) {
  switch (t) {
    case planning::ParamType::kInt:
      return "int";
    case planning::ParamType::kDouble:
      return "float";
    case planning::ParamType::kBool:
      return "bool";
    case planning::ParamType::kChoice:
      return "choice";
  }
  return "choice";
}

py::list planners() {
  py::list out;
  for (const planning::PlannerInfo& p : planners::planner_registry()) {
    py::list params;
    for (const planning::ParamSpec& s : p.params) {
      params.append(
          py::make_tuple(s.name, type_name(s.type), s.default_value, s.choices, s.description));
    }
    out.append(py::make_tuple(p.name, p.label, p.description, params));
  }
  return out;
}

// ---- simulation ------------------------------------------------------------------------------

/// Who the robots are: `robots` identical ones, or a fleet as YAML/JSON text or a fleet file.
struct FleetChoice {
  int robots = 0;
  double speed = 0.8, width = 0.0;
  std::optional<std::string> text;
  std::optional<std::filesystem::path> file;
  std::string source = "fleet";
};

std::vector<sim::RobotSpec> make_fleet(const FleetChoice& f) {
  if (f.file) return sim::read_fleet_file(*f.file);
  if (f.text) return sim::parse_fleet(*f.text, f.source);
  require_positive(f.speed, "speed", "m/s");
  if (!(f.width >= 0.0) || !std::isfinite(f.width))
    throw ConfigError(
        fmt::format("width must be a non-negative number of metres, got {}", f.width));
  if (f.robots < 1) throw ConfigError(fmt::format("robots must be at least 1, got {}", f.robots));
  return sim::uniform_fleet(f.robots, f.speed, f.width);
}

/// (metrics as the JSON text of `mrpp simulate --metrics-json`, the trace's bytes or None).
py::tuple simulate(const MapHandle& map, const std::string& planner, const FleetChoice& fleet,
                   double duration, std::uint64_t seed, double replan_interval,
                   const std::map<std::string, std::string>& params, bool want_trace,
                   bool trace_timing, const sim::NoiseConfig& noise) {
  sim::validate_noise(noise);
  sim::SimulationConfig c;
  c.noise = noise;
  c.map = map.map;
  c.fleet = make_fleet(fleet);
  c.planner = planner;
  c.planner_params = params;
  c.duration = duration;
  c.seed = seed;
  c.replan_interval = replan_interval;
  c.trace_timing = trace_timing;
  std::ostringstream trace;
  if (want_trace) c.trace = &trace;
  std::string metrics;
  {
    py::gil_scoped_release unlocked;
    const sim::SimulationResult r = sim::run_simulation(c);
    auto j = metrics::summary_json(r.metrics, true);
    if (noise.enabled()) {  // what the noise cost, as the trace summary's "noise" object
      j["noise"] = sim::noise_json(r.noise);
      j["noise"]["label"] = noise.label();
    }
    metrics = j.dump(2);
  }
  if (!want_trace) return py::make_tuple(metrics, py::none());
  return py::make_tuple(metrics, py::bytes(std::move(trace).str()));
}

// ---- the step API ----------------------------------------------------------------------------

/// A sim::Coordinator addressed by names. Every call runs under the handle's mutex with the GIL
/// released (never waiting for the mutex while holding the GIL), so threads may share one.
class CoordinatorHandle {
 public:
  CoordinatorHandle(std::shared_ptr<MapHandle> map, const std::string& planner,
                    const FleetChoice& fleet, const std::map<std::string, std::string>& params)
      : map_(std::move(map)), coord_(map_->map, make_fleet(fleet), planner, params) {}

  std::vector<std::string> robots() const {
    std::vector<std::string> out;
    for (const auto& r : coord_.fleet()) out.push_back(r.name);
    return out;
  }
  std::string planner() const { return std::string(coord_.planner().name()); }

  void update_at_node(const std::string& robot, const std::string& node, double time) {
    locked([&] { coord_.update_at_node(coord_.robot_id(robot), m().node_id(node), time); });
  }
  void update_on_edge(const std::string& robot, const std::string& from, const std::string& to,
                      double time, std::optional<double> remaining,
                      std::optional<double> remaining_length) {
    locked([&] {
      const RobotId r = coord_.robot_id(robot);
      const auto e = m().find_edge(m().node_id(from), m().node_id(to));
      if (!e)
        throw UnknownNameError(fmt::format("robot '{}': map '{}' has no edge '{}' -> '{}'", robot,
                                           m().name(), from, to));
      coord_.update_on_edge(r, *e, time, remaining, remaining_length);
    });
  }
  void set_goal(const std::string& robot, const std::string& node, double time) {
    locked([&] { coord_.set_goal(coord_.robot_id(robot), m().node_id(node), time); });
  }
  void clear_goal(const std::string& robot) {
    locked([&] { coord_.clear_goal(coord_.robot_id(robot)); });
  }

  /// (released {robot: [node, ...]}, critical, [(kind, robots, resolution)], deferrals
  /// {robot: node}, prioritised, the plan event's trace fields).
  py::tuple plan(double time) {
    planning::Plan plan;
    std::string fields;
    locked([&] {
      plan = coord_.plan(time);
      fields = coord_.trace_fields(plan);
    });
    const auto& fleet = coord_.fleet();
    auto node_names = [&](const std::vector<NodeId>& nodes) {
      py::list out;
      for (NodeId n : nodes) out.append(py::str(m().node(n).name));
      return out;
    };
    auto robot_names = [&](const std::vector<RobotId>& ids) {
      py::list out;
      for (RobotId r : ids) out.append(py::str(fleet.at(r).name));
      return out;
    };
    py::dict released;
    for (std::size_t i = 0; i < plan.paths.size(); ++i)
      released[py::str(fleet[i].name)] = node_names(plan.paths[i]);
    py::list deadlocks;
    for (const auto& d : plan.deadlocks)
      deadlocks.append(py::make_tuple(std::string(planning::to_string(d.kind)),
                                      robot_names(d.robots),
                                      d.resolution == planning::DeadlockResolution::kNone
                                          ? std::string()
                                          : std::string(planning::to_string(d.resolution))));
    py::dict deferrals;
    for (const auto& [r, n] : plan.deferrals)
      deferrals[py::str(fleet.at(r).name)] = py::str(m().node(n).name);
    return py::make_tuple(released, node_names(plan.critical), deadlocks, deferrals,
                          robot_names(plan.prioritised), fields);
  }

  /// (at, leaving or None, goal or None, task_start_time, optimal_length, planned_for_task,
  ///  waiting_since or None, arrival or None)
  py::tuple state(const std::string& robot) {
    sim::RobotState s;
    locked([&] { s = coord_.state(coord_.robot_id(robot)); });
    auto name = [&](NodeId n) -> py::object {
      if (n == kNoNode) return py::none();
      return py::str(m().node(n).name);
    };
    return py::make_tuple(name(s.at), name(s.leaving), name(s.goal), s.task_start_time,
                          s.optimal_length, s.planned_for_task, s.idle_since,
                          s.moving() ? py::object(py::float_(s.progress.arrival)) : py::none());
  }

 private:
  const map::Map& m() const { return *map_->map; }
  template <typename F>
  void locked(F&& f) {
    py::gil_scoped_release unlocked;
    std::lock_guard<std::mutex> guard(mutex_);
    f();
  }

  std::shared_ptr<MapHandle> map_;
  std::mutex mutex_;
  sim::Coordinator coord_;
};

// ---- experiments -----------------------------------------------------------------------------

/// The trials as a JSON array of the per-trial objects (`mrpp trial` files), in grid order.
std::string experiment(const std::shared_ptr<MapHandle>& map, std::vector<std::string> planners,
                       std::vector<int> robots, std::vector<std::uint64_t> seeds, double duration,
                       double speed, int jobs,
                       const std::optional<std::function<void(std::size_t, std::size_t)>>& progress,
                       std::vector<sim::NoiseConfig> noise) {
  experiment::ExperimentSpec spec;
  if (!noise.empty()) spec.noise = std::move(noise);
  spec.map = map->map;
  spec.map_file = map->source;
  spec.planners = std::move(planners);
  spec.robots = std::move(robots);
  spec.seeds = std::move(seeds);
  spec.duration_s = duration;
  spec.speed = speed;
  spec.jobs = jobs;
  experiment::validate_spec(spec);

  // The callback runs Python: it takes the GIL, and its first exception is kept (not thrown
  // through the library's worker threads) and raised once the trials are done.
  std::optional<py::error_already_set> callback_error;
  experiment::TrialProgressFn report;
  if (progress) {
    report = [&](std::size_t done, std::size_t total) {
      py::gil_scoped_acquire locked;
      if (callback_error) return;
      try {
        (*progress)(done, total);
      } catch (py::error_already_set& e) {
        callback_error.emplace(std::move(e));
      }
    };
  }
  std::vector<experiment::TrialResult> results;
  {
    py::gil_scoped_release unlocked;
    results = experiment::run_experiment(spec, report);
  }
  if (callback_error) throw std::move(*callback_error);
  nlohmann::json out = nlohmann::json::array();
  for (const auto& t : results) {
    nlohmann::json j;
    experiment::to_json(j, t);
    out.push_back(std::move(j));
  }
  return out.dump();
}

std::vector<std::string> trial_columns() {
  return {experiment::kTrialColumns.begin(), experiment::kTrialColumns.end()};
}

/// The trial record's table (experiment::kTrialFields) as JSON text: a list of
/// {name, type, aggregation, description, group_name}.
std::string trial_fields() {
  static constexpr const char* kTypes[] = {"text",   "count", "seed",
                                           "number", "ratio", "signed_ratio"};
  static constexpr const char* kHow[] = {"key", "mean_ci", "mean", "sum", "max", "trials_above_0"};
  nlohmann::json out = nlohmann::json::array();
  for (const auto& f : experiment::kTrialFields) {
    out.push_back({{"name", f.name},
                   {"type", kTypes[static_cast<int>(f.type)]},
                   {"aggregation", kHow[static_cast<int>(f.aggregation)]},
                   {"description", f.description},
                   {"group_name", f.group_name}});
  }
  return out.dump();
}

}  // namespace

}  // namespace mrpp::python

PYBIND11_MODULE(_core, m) {
  using namespace mrpp::python;
  namespace mp = mrpp::python;
  m.doc() = "The C++ core of the mrpp package: use `import mrpp`, not this module.";
  m.attr("__version__") = mrpp::kVersion;

  // mirror include/mrpp/core/error.hpp. Translators are tried newest first, so the subclasses
  // are registered after their base.
  auto& error = py::register_exception<mrpp::Error>(m, "Error");
  py::register_exception<mrpp::MapError>(m, "MapError", error.ptr());
  py::register_exception<mrpp::ConfigError>(m, "ConfigError", error.ptr());
  py::register_exception<mrpp::UnknownNameError>(m, "UnknownNameError", error.ptr());
  py::register_exception<mrpp::files::FileError>(m, "FileError", error.ptr());

  py::class_<MapHandle, std::shared_ptr<MapHandle>>(m, "MapHandle", "A loaded map (read-only).")
      .def_property_readonly("name", [](const MapHandle& h) { return h.map->name(); })
      .def_property_readonly("source", [](const MapHandle& h) { return h.source; })
      .def("node_count", [](const MapHandle& h) { return h.map->node_count(); })
      .def("edge_count", [](const MapHandle& h) { return h.map->edge_count(); })
      .def("nodes", &node_records, "Every node as (name, x, y, tags).")
      .def("edges", &edge_records,
           "Every directed edge as (from, to, length, max_speed, envelope_width, action, "
           "restriction).")
      .def(
          "node",
          [](const MapHandle& h, const std::string& name) {
            return node_record(h.map->node(h.map->node_id(name)));
          },
          py::arg("name"))
      .def("columns", &map_columns, "Packed node and edge columns for numpy.frombuffer.")
      .def(
          "info_json",
          [](const MapHandle& h) {
            return nlohmann::json(mrpp::map::compute_stats(*h.map)).dump(2);
          },
          "`mrpp map info --json` as text.")
      .def("shortest_route", &mp::shortest_route, py::arg("from_node"), py::arg("to_node"),
           py::arg("speed"), py::arg("by"))
      .def(
          "write_tmap2",
          [](const MapHandle& h, const std::filesystem::path& path) {
            py::gil_scoped_release unlocked;
            mrpp::io::write_tmap2(*h.map, path);
          },
          py::arg("path"));

  m.def(
      "load_map",
      [](const std::filesystem::path& path, double default_max_speed) {
        mrpp::io::Tmap2Options o;
        o.default_max_speed = default_max_speed;
        mrpp::map::Map map = [&] {
          py::gil_scoped_release unlocked;
          return mrpp::io::read_map(path, o);
        }();
        return wrap(std::move(map), path.string());
      },
      py::arg("path"), py::arg("default_max_speed"));
  m.def(
      "default_map",
      [] {
        // The library shares one default map; the handle shares it without a copy.
        static const auto shared =
            std::make_shared<MapHandle>(MapHandle{mrpp::map::default_map(), {}});
        return shared;
      },
      "The embedded default map.");
  m.def("polytunnel_defaults", &polytunnel_defaults,
        "Every polytunnel generator parameter with its default (the default map's value).");
  m.def("generate_polytunnel", &mp::generate_polytunnel, py::arg("params"));
  m.def("planners", &mp::planners,
        "Registered planners as (name, label, description, [(name, type, default, choices, "
        "description)]).");

  py::class_<FleetChoice>(m, "FleetChoice", "Who the robots of a simulation are.")
      .def(py::init<>())
      .def_readwrite("robots", &FleetChoice::robots)
      .def_readwrite("speed", &FleetChoice::speed)
      .def_readwrite("width", &FleetChoice::width)
      .def_readwrite("text", &FleetChoice::text)
      .def_readwrite("file", &FleetChoice::file)
      .def_readwrite("source", &FleetChoice::source);
  py::class_<mrpp::sim::NoiseConfig>(m, "NoiseConfig", "Execution noise (sim::NoiseConfig).")
      .def(py::init<>())
      .def_readwrite("delay_p", &mrpp::sim::NoiseConfig::delay_p)
      .def_readwrite("delay_factor", &mrpp::sim::NoiseConfig::delay_factor)
      .def_readwrite("delay_pause_s", &mrpp::sim::NoiseConfig::delay_pause_s)
      .def_readwrite("speed_noise", &mrpp::sim::NoiseConfig::speed_noise)
      .def_readwrite("dwell_s", &mrpp::sim::NoiseConfig::dwell_s)
      .def_readwrite("dwell_random_s", &mrpp::sim::NoiseConfig::dwell_random_s)
      .def_readwrite("breakdown_rate", &mrpp::sim::NoiseConfig::breakdown_rate)
      .def_readwrite("repair_mean_s", &mrpp::sim::NoiseConfig::repair_mean_s)
      .def_readwrite("permanent_share", &mrpp::sim::NoiseConfig::permanent_share)
      .def_readwrite("fail_at", &mrpp::sim::NoiseConfig::fail_at)
      .def("label", &mrpp::sim::NoiseConfig::label)
      .def("validate", [](const mrpp::sim::NoiseConfig& c) { mrpp::sim::validate_noise(c); });
  m.def("simulate", &mp::simulate, py::arg("map"), py::arg("planner"), py::arg("fleet"),
        py::arg("duration"), py::arg("seed"), py::arg("replan_interval"), py::arg("params"),
        py::arg("want_trace"), py::arg("trace_timing"), py::arg("noise"));
  py::class_<CoordinatorHandle>(m, "Coordinator", "The step API's core (sim::Coordinator).")
      .def(py::init<std::shared_ptr<MapHandle>, const std::string&, const FleetChoice&,
                    const std::map<std::string, std::string>&>(),
           py::arg("map"), py::arg("planner"), py::arg("fleet"), py::arg("params"))
      .def("robots", &CoordinatorHandle::robots)
      .def("planner", &CoordinatorHandle::planner)
      .def("update_at_node", &CoordinatorHandle::update_at_node, py::arg("robot"), py::arg("node"),
           py::arg("time"))
      .def("update_on_edge", &CoordinatorHandle::update_on_edge, py::arg("robot"),
           py::arg("from_node"), py::arg("to_node"), py::arg("time"), py::arg("remaining"),
           py::arg("remaining_length"))
      .def("set_goal", &CoordinatorHandle::set_goal, py::arg("robot"), py::arg("node"),
           py::arg("time"))
      .def("clear_goal", &CoordinatorHandle::clear_goal, py::arg("robot"))
      .def("plan", &CoordinatorHandle::plan, py::arg("time"))
      .def("state", &CoordinatorHandle::state, py::arg("robot"));
  m.def("experiment", &mp::experiment, py::arg("map"), py::arg("planners"), py::arg("robots"),
        py::arg("seeds"), py::arg("duration"), py::arg("speed"), py::arg("jobs"),
        py::arg("progress"), py::arg("noise"));
  m.def("trial_columns", &trial_columns, "The trials.csv columns, in order.");
  m.def("trial_fields", &trial_fields, "The trial record's fields as JSON text.");
  m.def("parse_number_list", &mrpp::text::parse_number_list, py::arg("text"), py::arg("what"),
        py::arg("min") = std::numeric_limits<std::int64_t>::min(),
        py::arg("max") = std::numeric_limits<std::int64_t>::max(),
        "'5-10', '5,7,9' or '3' as a list of numbers from min to max.");
}
