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

namespace {

/// One simulation of `trial` under `noise` (not necessarily the trial's own level), unpaired:
/// throughput_without_noise and throughput_loss are left for pair_with_noise_off.
TrialResult simulate_trial(const ExperimentSpec& spec, const TrialSpec& trial,
                           const sim::NoiseConfig& noise, sim::NoiseMetrics* noise_out) {
  sim::SimulationConfig c;
  c.noise = noise;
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
  if (noise_out) *noise_out = r.noise;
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
  t.delay_time_s = r.noise.delay_time_s;
  t.tasks_lost = r.noise.tasks_lost;
  t.late_wait_s = r.noise.late_wait_s;
  t.throughput_without_noise = t.throughput;
  return t;
}

/// Sets the loss of a trial against the throughput of the same trial without noise.
void pair_with_noise_off(TrialResult& t, int throughput_without_noise) {
  t.throughput_without_noise = throughput_without_noise;
  t.throughput_loss = throughput_without_noise > 0
                          ? 1.0 - static_cast<double>(t.throughput) / throughput_without_noise
                          : std::numeric_limits<double>::quiet_NaN();
}

/// Index of the grid's noise-off level, if it has one.
std::optional<std::size_t> noise_off_level(const ExperimentSpec& spec) {
  for (std::size_t n = 0; n < spec.noise.size(); ++n) {
    if (!spec.noise[n].enabled()) return n;
  }
  return std::nullopt;
}

}  // namespace

TrialResult run_trial(const ExperimentSpec& spec, const TrialSpec& trial,
                      sim::NoiseMetrics* noise) {
  const sim::NoiseConfig& level = spec.noise.at(trial.noise);
  TrialResult t = simulate_trial(spec, trial, level, noise);
  // The loss needs the same seed without noise: a second simulation (same task stream).
  if (level.enabled()) pair_with_noise_off(t, simulate_trial(spec, trial, {}, nullptr).throughput);
  return t;
}

std::vector<TrialResult> run_experiment(const ExperimentSpec& spec, const TrialProgressFn& progress,
                                        std::vector<sim::NoiseMetrics>* noise) {
  validate_spec(spec);
  const std::vector<TrialSpec> trials = expand_trials(spec);
  // Noisy trials are paired with the same (planner, robots, seed) without noise: the grid's own
  // noise-off level when it has one, else extra runs (jobs past trials.size()), one per cell.
  const std::optional<std::size_t> off = noise_off_level(spec);
  const bool any_noise = std::any_of(spec.noise.begin(), spec.noise.end(),
                                     [](const sim::NoiseConfig& n) { return n.enabled(); });
  const std::size_t cells = spec.planners.size() * spec.robots.size() * spec.seeds.size();
  const std::size_t twins = any_noise && !off ? cells : 0;
  const std::size_t total = trials.size() + twins;
  std::vector<TrialResult> results(trials.size()), twin_results(twins);
  std::vector<sim::NoiseMetrics> noise_results(trials.size());
  std::atomic<std::size_t> next{0};
  std::size_t done = 0;
  std::mutex mu;
  std::exception_ptr error;
  auto worker = [&] {
    while (true) {
      const std::size_t i = next.fetch_add(1);
      if (i >= total) return;
      {
        std::lock_guard lock(mu);
        if (error) return;
      }
      try {
        if (i < trials.size()) {
          results[i] =
              simulate_trial(spec, trials[i], spec.noise[trials[i].noise], &noise_results[i]);
        } else {  // cell k of the first level: its trial without noise
          twin_results[i - trials.size()] =
              simulate_trial(spec, trials[i - trials.size()], {}, nullptr);
        }
      } catch (...) {
        std::lock_guard lock(mu);
        if (!error) error = std::current_exception();
        return;
      }
      std::lock_guard lock(mu);
      ++done;
      if (progress) progress(done, total);
    }
  };
  const int n = std::max(1, std::min<int>(spec.jobs, static_cast<int>(total)));
  std::vector<std::thread> pool;
  pool.reserve(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) pool.emplace_back(worker);
  for (std::thread& t : pool) t.join();
  if (error) std::rethrow_exception(error);
  // expand_trials puts the noise level outermost, so cell k of level L is trial L * cells + k.
  for (std::size_t i = 0; i < trials.size(); ++i) {
    if (!spec.noise[trials[i].noise].enabled()) continue;
    const std::size_t cell = i % cells;
    pair_with_noise_off(
        results[i], off ? results[*off * cells + cell].throughput : twin_results[cell].throughput);
  }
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
