#pragma once
// Helpers shared by the files of the aggregation (aggregate.cpp, summary_md.cpp, summary_json.cpp,
// figures.cpp); not installed.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <nlohmann/json.hpp>

#include "mrpp/experiment/aggregate.hpp"
#include "mrpp/experiment/planner_names.hpp"

namespace mrpp::experiment::detail {

namespace fs = std::filesystem;
using nlohmann::json;

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// ---- helpers -------------------------------------------------------------------------------

/// Sort key: map, paper order of the planner, planner name, fleet size.
struct GroupKey {
  std::string map;
  std::string planner;
  int robots = 0;
  bool operator<(const GroupKey& o) const {
    if (map != o.map) return map < o.map;
    if (planner != o.planner) return paper_order_less(planner, o.planner);
    return robots < o.robots;
  }
};

inline bool trial_order_less(const TrialResult& a, const TrialResult& b) {
  const GroupKey ka{a.map, a.planner, a.robots};
  const GroupKey kb{b.map, b.planner, b.robots};
  if (ka < kb) return true;
  if (kb < ka) return false;
  return a.seed < b.seed;
}

inline json number_or_null(double v) {
  if (std::isnan(v) || std::isinf(v)) return nullptr;
  return v;
}

inline json stat_json(const Stat& s) {
  return json{{"n", s.n},
              {"mean", number_or_null(s.mean)},
              {"sd", number_or_null(s.sd)},
              {"ci95", s.ci95 ? number_or_null(*s.ci95) : json(nullptr)},
              {"min", number_or_null(s.min)},
              {"max", number_or_null(s.max)},
              {"median", number_or_null(s.median)}};
}

inline constexpr std::string_view kDash = "—";

/// "95.7 ± 2.1", "95.7 ± —" (n = 1), "—" (no value).
inline std::string mean_ci(const Stat& s, int decimals) {
  if (s.n == 0 || std::isnan(s.mean)) return std::string(kDash);
  if (!s.ci95) return fmt::format("{:.{}f} ± {}", s.mean, decimals, kDash);
  return fmt::format("{:.{}f} ± {:.{}f}", s.mean, decimals, *s.ci95, decimals);
}

inline std::string fixed_or_dash(double v, int decimals) {
  if (std::isnan(v)) return std::string(kDash);
  return fmt::format("{:.{}f}", v, decimals);
}

/// "5–10", "5, 7, 9": a compact list of fleet sizes.
inline std::string int_list(const std::vector<int>& v) {
  if (v.empty()) return std::string(kDash);
  bool contiguous = true;
  for (std::size_t i = 1; i < v.size(); ++i) contiguous = contiguous && v[i] == v[i - 1] + 1;
  if (contiguous && v.size() > 2) return fmt::format("{}–{}", v.front(), v.back());
  return fmt::format("{}", fmt::join(v, ", "));
}

inline std::string seed_list(const std::vector<std::uint64_t>& v) {
  constexpr std::size_t kShown = 12;
  if (v.size() <= kShown) return fmt::format("{}", fmt::join(v, ", "));
  return fmt::format("{}, … {}", fmt::join(v.begin(), v.begin() + 6, ", "), v.back());
}

inline std::string trial_label(const TrialResult& t) {
  return fmt::format("`{}` ({}) on `{}`, {} robots, seed {}", t.planner, display_name(t.planner),
                     t.map, t.robots, t.seed);
}

template <typename T>
inline std::vector<T> sorted_unique(std::vector<T> v) {
  std::sort(v.begin(), v.end());
  v.erase(std::unique(v.begin(), v.end()), v.end());
  return v;
}

/// The last non-empty line of `text`.
inline std::string last_line(const std::string& text) {
  std::istringstream in(text);
  std::string line;
  std::string last;
  while (std::getline(in, line)) {
    if (line.find_first_not_of(" \t\r") != std::string::npos) last = line;
  }
  return last;
}

}  // namespace mrpp::experiment::detail
