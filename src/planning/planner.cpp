#include "mrpp/planning/planner.hpp"

#include <fmt/format.h>
#include <algorithm>
#include <cmath>

#include "mrpp/core/error.hpp"

namespace mrpp::planning {

namespace {

bool in_range(const ParamSpec& s, double v) {
  return (!s.min || v >= *s.min) && (!s.max || v <= *s.max);
}

std::string range_text(const ParamSpec& s) {
  std::string out;
  if (s.min) out += fmt::format(" at least {}", *s.min);
  if (s.max) out += fmt::format("{} at most {}", s.min ? " and" : "", *s.max);
  return out;
}

}  // namespace

std::string param_text(int v) {
  return std::to_string(v);
}
std::string param_text(double v) {
  return fmt::format("{}", v);
}
std::string param_text(bool v) {
  return v ? "true" : "false";
}

ParamValues::ParamValues(std::span<const ParamSpec> specs,
                         const std::map<std::string, std::string>& given,
                         std::string_view planner) {
  for (const ParamSpec& s : specs) values_[s.name] = s.default_value;
  for (const auto& given_param : given) {
    // Named references, not a structured binding: clang 14 (clang-tidy) cannot capture one.
    const std::string& name = given_param.first;
    const std::string& value = given_param.second;
    auto spec =
        std::find_if(specs.begin(), specs.end(), [&](const auto& s) { return s.name == name; });
    if (spec == specs.end()) {
      std::string known;
      for (const ParamSpec& s : specs) known += (known.empty() ? "" : ", ") + s.name;
      throw ConfigError(fmt::format("planner '{}' has no parameter '{}' (it has: {})", planner,
                                    name, known.empty() ? "none" : known));
    }
    // Check the text parses as the declared type now, so a bad value fails before the run.
    try {
      std::size_t used = 0;
      switch (spec->type) {
        case ParamType::kInt: {
          const int v = std::stoi(value, &used);
          if (used != value.size()) throw std::invalid_argument("trailing text");
          if (!in_range(*spec, v)) throw std::invalid_argument("out of range");
          break;
        }
        case ParamType::kDouble: {
          const double v = std::stod(value, &used);
          if (used != value.size() || !std::isfinite(v)) throw std::invalid_argument("not finite");
          if (!in_range(*spec, v)) throw std::invalid_argument("out of range");
          break;
        }
        case ParamType::kBool:
          if (value != "true" && value != "false") throw std::invalid_argument("not a bool");
          break;
        case ParamType::kChoice:
          if (std::find(spec->choices.begin(), spec->choices.end(), value) == spec->choices.end())
            throw std::invalid_argument("not a choice");
          break;
      }
    } catch (const std::exception&) {
      std::string want = spec->type == ParamType::kInt      ? "an integer"
                         : spec->type == ParamType::kDouble ? "a number"
                         : spec->type == ParamType::kBool   ? "true or false"
                                                            : "one of: ";
      want += range_text(*spec);
      if (spec->type == ParamType::kChoice) {
        for (std::size_t i = 0; i < spec->choices.size(); ++i)
          want += (i ? ", " : "") + spec->choices[i];
      }
      throw ConfigError(fmt::format("planner '{}': parameter '{}' must be {}, got '{}'", planner,
                                    name, want, value));
    }
    values_[name] = value;
  }
}

const std::string& ParamValues::raw(const std::string& name) const {
  auto it = values_.find(name);
  if (it == values_.end()) throw std::logic_error("undeclared planner parameter " + name);
  return it->second;
}
int ParamValues::get_int(const std::string& name) const {
  return std::stoi(raw(name));
}
double ParamValues::get_double(const std::string& name) const {
  return std::stod(raw(name));
}
bool ParamValues::get_bool(const std::string& name) const {
  return raw(name) == "true";
}
const std::string& ParamValues::get_choice(const std::string& name) const {
  return raw(name);
}

}  // namespace mrpp::planning
