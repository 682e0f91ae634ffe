#include "mrpp/sim/noise.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "mrpp/core/error.hpp"

namespace mrpp::sim {

namespace {

void check(double v, double lo, double hi, const char* flag) {
  if (!std::isfinite(v) || v < lo || v > hi)
    throw ConfigError(fmt::format("{} must be a number from {} to {}, got {}", flag, lo, hi, v));
}

std::uint64_t mix(std::uint64_t z) {
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

}  // namespace

std::string NoiseConfig::label() const {
  std::string s;
  auto add = [&](const char* name, double v) {
    s += fmt::format("{}{}={}", s.empty() ? "" : ",", name, v);
  };
  if (delay_p > 0.0) {
    add("delay-p", delay_p);
    if (delay_pause_s > 0.0) {
      add("pause", delay_pause_s);
    } else {
      add("factor", delay_factor);
    }
  }
  if (speed_noise > 0.0) add("speed-noise", speed_noise);
  if (dwell_s > 0.0) add("dwell", dwell_s);
  if (dwell_random_s > 0.0) add("dwell-random", dwell_random_s);
  if (breakdown_rate > 0.0) {
    add("breakdowns", breakdown_rate);
    add("repair", repair_mean_s);
    if (permanent_share > 0.0) add("permanent", permanent_share);
  }
  for (const auto& [robot, t] : fail_at)
    s += fmt::format("{}fail:{}@{}", s.empty() ? "" : ",", robot, t);
  return s.empty() ? "none" : s;
}

void validate_noise(const NoiseConfig& c) {
  for (const NoiseSetting& n : kNoiseSettings) check(c.*n.member, n.lo, n.hi, n.flag);
  for (const auto& [robot, t] : c.fail_at)
    check(t, 0.0, 1e9, ("failure time of robot '" + robot + "'").c_str());
}

std::string noise_cli_args(const NoiseConfig& c) {
  if (!c.enabled()) return {};
  std::string args;
  for (const NoiseSetting& n : kNoiseSettings) args += fmt::format(" {} {}", n.flag, c.*n.member);
  return args;
}

nlohmann::ordered_json noise_json(const NoiseMetrics& m) {
  nlohmann::ordered_json j;
  for_each_noise_field(m, [&](const char* name, auto value) { j[name] = value; });
  return j;
}

namespace detail {

double NoiseModel::Stream::uniform() {
  state += 0x9E3779B97F4A7C15ULL;
  return static_cast<double>(mix(state) >> 11) * 0x1.0p-53;
}

double NoiseModel::exponential(Stream& s, double mean) {
  return -mean * std::log1p(-s.uniform());
}

NoiseModel::NoiseModel(const NoiseConfig& c, std::uint64_t seed, std::size_t robots) : cfg_(c) {
  // Streams of their own, never the task stream: turning noise on leaves the tasks as they were.
  auto stream = [&](std::size_t r, std::uint64_t kind) {
    return Stream{mix(seed ^ mix(0x6E6F697365ULL + kind * 0x100000001B3ULL + r))};
  };
  for (std::size_t r = 0; r < robots; ++r) {
    travel_.push_back(stream(r, 1));
    dwell_.push_back(stream(r, 2));
    breakdown_.push_back(stream(r, 3));
  }
  next_breakdown_.assign(robots, kNever);
  scheduled_failure_.assign(robots, kNever);
  for (std::size_t r = 0; r < robots; ++r) repaired(r, 0.0);
}

NoiseModel::Traversal NoiseModel::traversal(std::size_t r, double nominal) {
  Traversal out;
  out.time = nominal;
  if (!cfg_.delays()) return out;
  Stream& s = travel_[r];
  if (cfg_.speed_noise > 0.0) {
    // Box-Muller: one normal from two uniforms.
    const double u1 = s.uniform(), u2 = s.uniform();
    const double z = std::sqrt(-2.0 * std::log1p(-u1)) * std::cos(2.0 * M_PI * u2);
    out.speed_factor = std::clamp(1.0 + cfg_.speed_noise * z, 0.25, 1.0);
    out.time = nominal / out.speed_factor;
  }
  if (cfg_.delay_p > 0.0 && s.uniform() < cfg_.delay_p) {
    out.delayed = true;
    if (cfg_.delay_pause_s > 0.0) {
      out.time += cfg_.delay_pause_s;
    } else {
      out.time *= 1.0 + (cfg_.delay_factor - 1.0) * s.uniform();
    }
  }
  return out;
}

double NoiseModel::dwell(std::size_t r) {
  if (cfg_.dwell_s <= 0.0 && cfg_.dwell_random_s <= 0.0) return 0.0;
  double d = cfg_.dwell_s;
  if (cfg_.dwell_random_s > 0.0) d += cfg_.dwell_random_s * dwell_[r].uniform();
  return d;
}

double NoiseModel::break_down(std::size_t r, double t) {
  if (scheduled_failure_[r] <= t) {
    scheduled_failure_[r] = kNever;
    next_breakdown_[r] = kNever;
    return kNever;
  }
  next_breakdown_[r] = kNever;
  Stream& s = breakdown_[r];
  if (s.uniform() < cfg_.permanent_share) return kNever;
  return t + exponential(s, cfg_.repair_mean_s);
}

void NoiseModel::repaired(std::size_t r, double t) {
  if (cfg_.breakdown_rate <= 0.0) return;
  next_breakdown_[r] = t + exponential(breakdown_[r], 3600.0 / cfg_.breakdown_rate);
}

}  // namespace detail

}  // namespace mrpp::sim
