#include "mrpp/experiment/noise_table.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <ostream>

#include "mrpp/core/error.hpp"
#include "mrpp/core/text.hpp"

namespace mrpp::experiment {

std::vector<double> parse_probability_list(const std::string& text, const std::string& what) {
  std::vector<double> out;
  std::string_view rest(text);
  auto bad = [&](std::string_view item) {
    throw ConfigError(fmt::format("{} {}: {} is not a probability (a number from 0 to 1)", what,
                                  text::quoted(text, 60), text::quoted(std::string(item), 30)));
  };
  if (rest.empty()) bad(rest);
  while (true) {
    const std::size_t comma = rest.find(',');
    const std::string_view item = rest.substr(0, comma);
    double v = 0.0;
    const auto [p, ec] = std::from_chars(item.data(), item.data() + item.size(), v);
    if (item.empty() || ec != std::errc() || p != item.data() + item.size() || !std::isfinite(v) ||
        v < 0.0 || v > 1.0)
      bad(item);
    if (std::find(out.begin(), out.end(), v) != out.end())
      throw ConfigError(fmt::format("{} {}: {} is given twice", what, text::quoted(text, 60), v));
    out.push_back(v);
    if (out.size() > 1000) throw ConfigError(fmt::format("{}: more than 1000 values", what));
    if (comma == std::string_view::npos) break;
    rest = rest.substr(comma + 1);
  }
  return out;
}

void write_noise_csv(std::ostream& out, const ExperimentSpec& spec,
                     const std::vector<TrialResult>& results,
                     const std::vector<sim::NoiseMetrics>& noise) {
  out << "map,noise,delay_p,planner,robots,seed,duration_s,throughput,collisions";
  sim::for_each_noise_field({}, [&](const char* name, auto) { out << ',' << name; });
  out << ",throughput_without_noise,throughput_loss\n";
  const std::vector<TrialSpec> trials = expand_trials(spec);
  // Names are quoted as trials.csv quotes them (RFC 4180) when they hold a comma or a quote.
  auto field = [](const std::string& s) {
    if (s.find_first_of(",\"") == std::string::npos) return s;
    std::string q = "\"";
    for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
    return q + "\"";
  };
  for (std::size_t i = 0; i < trials.size() && i < results.size() && i < noise.size(); ++i) {
    const TrialSpec& t = trials[i];
    const sim::NoiseConfig& c = spec.noise.at(t.noise);
    const sim::NoiseMetrics& n = noise[i];
    std::string row =
        fmt::format("{},{},{},{},{},{},{},{},{}", field(spec.map->name()), field(c.label()),
                    c.delay_p, t.planner, t.robots, t.seed, spec.duration_s, results[i].throughput,
                    results[i].collisions_total());
    sim::for_each_noise_field(n,
                              [&](const char*, auto value) { row += fmt::format(",{}", value); });
    const double loss = results[i].throughput_loss;
    row += fmt::format(",{},{}\n", results[i].throughput_without_noise,
                       std::isnan(loss) ? std::string("nan") : fmt::format("{}", loss));
    out << row;
  }
}

}  // namespace mrpp::experiment
