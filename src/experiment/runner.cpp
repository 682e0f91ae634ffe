#include "mrpp/experiment/runner.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>
#include <optional>
#include <thread>

#include "mrpp/core/error.hpp"
#include "mrpp/core/text.hpp"
#include "mrpp/planners/registry.hpp"
#include "mrpp/planning/planner.hpp"
#include "mrpp/sim/simulator.hpp"

namespace mrpp::experiment {

std::vector<TrialSpec> expand_trials(const ExperimentSpec& spec) {
  std::vector<TrialSpec> out;
  for (std::size_t n = 0; n < spec.noise.size(); ++n) {
    for (const std::string& p : spec.planners) {
      for (int r : spec.robots) {
        for (std::uint64_t s : spec.seeds) out.push_back({p, r, s, n});
      }
    }
  }
  return out;
}

void validate_spec(const ExperimentSpec& spec) {
  if (!spec.map) throw ConfigError("experiment: no map");
  if (spec.planners.empty()) throw ConfigError("experiment: no planners given");
  for (const std::string& p : spec.planners) (void)planners::planner_info(p);
  if (spec.robots.empty()) throw ConfigError("experiment: no fleet sizes given");
  if (spec.seeds.empty()) throw ConfigError("experiment: no seeds given");
  // Everything that would only fail once the trials are written is checked now, before any runs.
  auto first_repeat = [](auto values) -> std::optional<typename decltype(values)::value_type> {
    std::sort(values.begin(), values.end());
    const auto it = std::adjacent_find(values.begin(), values.end());
    if (it == values.end()) return std::nullopt;
    return *it;
  };
  if (const auto r = first_repeat(spec.robots))
    throw ConfigError(fmt::format("experiment: fleet size {} is given twice", *r));
  if (const auto s = first_repeat(spec.seeds))
    throw ConfigError(fmt::format("experiment: seed {} is given twice", *s));
  if (const auto p = first_repeat(spec.planners))
    throw ConfigError(fmt::format("experiment: planner {} is given twice", *p));
  if (spec.map->name().find_first_of("\r\n") != std::string::npos) {
    throw ConfigError(
        fmt::format("experiment: the map's name {} holds a line break, which "
                    "trials.csv cannot hold; rename the map",
                    text::quoted(spec.map->name())));
  }
  for (int r : spec.robots) {
    if (r < 1) throw ConfigError(fmt::format("experiment: fleet size {} must be at least 1", r));
    if (static_cast<std::size_t>(r) * 2 > spec.map->node_count())
      throw ConfigError(fmt::format("experiment: {} robots do not fit map '{}' with {} nodes", r,
                                    spec.map->name(), spec.map->node_count()));
  }
  if (!(spec.duration_s > 0.0)) throw ConfigError("experiment: duration must be positive");
  if (!(spec.speed > 0.0)) throw ConfigError("experiment: speed must be positive");
  if (spec.jobs < 1) throw ConfigError("experiment: --jobs must be at least 1");
  if (spec.noise.empty()) throw ConfigError("experiment: no noise level given");
  std::vector<std::string> labels;
  for (const sim::NoiseConfig& n : spec.noise) {
    sim::validate_noise(n);
    labels.push_back(n.label());
  }
  if (const auto l = first_repeat(labels))
    throw ConfigError(fmt::format("experiment: noise level {} is given twice", *l));
}

TrialResult run_trial(const ExperimentSpec& spec, const TrialSpec& trial,
                      sim::NoiseMetrics* noise) {
  sim::SimulationConfig c;
  c.noise = spec.noise.at(trial.noise);
  c.map = spec.map;
  c.fleet = sim::uniform_fleet(trial.robots, spec.speed);
  c.planner = trial.planner;
  c.duration = spec.duration_s;
  c.seed = trial.seed;
  const sim::SimulationResult r = sim::run_simulation(c);
  const metrics::RunMetrics& m = r.metrics;
  TrialResult t;
  t.map = spec.map->name();
  if (c.noise.enabled()) {  // one grid cell per noise level (not `+= "@" + ...`: GCC 12 -Wrestrict)
    t.map += '@';
    t.map += c.noise.label();
  }
  if (noise) *noise = r.noise;
  t.planner = trial.planner;
  t.robots = trial.robots;
  t.seed = trial.seed;
  t.duration_s = spec.duration_s;
  t.throughput = m.throughput;
  const bool any = m.throughput > 0;
  t.poe_task = any ? m.poe_task : std::numeric_limits<double>::quiet_NaN();
  t.poe_avg = any ? m.poe_avg : std::numeric_limits<double>::quiet_NaN();
  t.collisions_node = m.collisions_node;
  t.collisions_edge = m.collisions_edge;
  t.collisions_crossing = m.collisions_crossing;
  t.deadlocks_detected = m.deadlocks_detected;
  t.deadlocks_resolved = m.deadlocks_resolved;
  t.longest_stuck_s = m.longest_stuck_s;
  t.robots_stuck_at_end = m.robots_stuck_at_end;
  t.longest_task_s = m.longest_task_s;
  t.longest_task_x_optimal = m.longest_task_x_optimal;
  t.oldest_open_task_s = m.oldest_open_task_s;
  t.tasks_open_over_600s = m.tasks_open_over_600s;
  t.task_p95_s = m.task_p95_s;
  t.plan_us_p50 = m.plan_us_p50;
  t.plan_us_p95 = m.plan_us_p95;
  t.wall_s = r.wall_s;
  return t;
}

std::vector<TrialResult> run_experiment(const ExperimentSpec& spec, const TrialProgressFn& progress,
                                        std::vector<sim::NoiseMetrics>* noise) {
  validate_spec(spec);
  const std::vector<TrialSpec> trials = expand_trials(spec);
  std::vector<TrialResult> results(trials.size());
  std::vector<sim::NoiseMetrics> noise_results(trials.size());
  std::atomic<std::size_t> next{0};
  std::size_t done = 0;
  std::mutex mu;
  std::exception_ptr error;
  auto worker = [&] {
    while (true) {
      const std::size_t i = next.fetch_add(1);
      if (i >= trials.size()) return;
      {
        std::lock_guard lock(mu);
        if (error) return;
      }
      try {
        results[i] = run_trial(spec, trials[i], &noise_results[i]);
      } catch (...) {
        std::lock_guard lock(mu);
        if (!error) error = std::current_exception();
        return;
      }
      std::lock_guard lock(mu);
      ++done;
      if (progress) progress(done, trials.size());
    }
  };
  const int n = std::max(1, std::min<int>(spec.jobs, static_cast<int>(trials.size())));
  std::vector<std::thread> pool;
  pool.reserve(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) pool.emplace_back(worker);
  for (std::thread& t : pool) t.join();
  if (error) std::rethrow_exception(error);
  if (noise) *noise = std::move(noise_results);
  return results;
}

namespace {
std::string shell_quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}
}  // namespace

std::vector<std::string> trial_commands(const ExperimentSpec& spec,
                                        const std::filesystem::path& mrpp_binary,
                                        const std::filesystem::path& out_dir) {
  const auto bin = std::filesystem::absolute(mrpp_binary).lexically_normal();
  const auto dir = std::filesystem::absolute(out_dir).lexically_normal() / "trials";
  std::string map_arg;
  if (!spec.map_file.empty())
    map_arg = " --map " +
              shell_quote(std::filesystem::absolute(spec.map_file).lexically_normal().string());
  std::vector<std::string> out;
  for (const TrialSpec& t : expand_trials(spec)) {
    const sim::NoiseConfig& noise = spec.noise.at(t.noise);
    const std::string level = noise.enabled() ? fmt::format("-noise{}", t.noise) : "";
    const std::string file = fmt::format("{}-{}-{}{}.json", t.planner, t.robots, t.seed, level);
    out.push_back(fmt::format(
        "{} trial{} --planner {} --robots {} --seed {} --duration {} "
        "--speed {}{} --out {}",
        shell_quote(bin.string()), map_arg, t.planner, t.robots, t.seed, spec.duration_s,
        spec.speed, sim::noise_cli_args(noise), shell_quote((dir / file).string())));
  }
  return out;
}

}  // namespace mrpp::experiment
