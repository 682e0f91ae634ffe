#include "mrpp/experiment/trials.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <istream>
#include <limits>
#include <map>
#include <ostream>
#include <sstream>
#include <tuple>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <nlohmann/json.hpp>

#include "mrpp/core/error.hpp"
#include "mrpp/core/text.hpp"
#include "mrpp/io/files.hpp"

namespace mrpp::experiment {
namespace {

constexpr std::size_t kColumnCount = kTrialColumns.size();

// ---- CSV fields ----------------------------------------------------------------------------

bool needs_quotes(std::string_view s) {
  if (s.empty()) return false;
  if (s.front() == ' ' || s.back() == ' ') return true;
  return s.find_first_of(",\"") != std::string_view::npos;
}

std::string csv_field(std::string_view s) {
  if (!needs_quotes(s)) return std::string(s);
  std::string out = "\"";
  for (char c : s) {
    if (c == '"') out += '"';
    out += c;
  }
  out += '"';
  return out;
}

std::string format_double(double v) {
  if (std::isnan(v)) return "nan";
  return fmt::format("{}", v);
}

/// Splits one CSV line (no line break inside) into fields; throws a bare message on bad quoting.
std::vector<std::string> split_csv_line(std::string_view line) {
  std::vector<std::string> fields;
  std::string field;
  std::size_t i = 0;
  while (true) {
    field.clear();
    if (i < line.size() && line[i] == '"') {
      ++i;
      while (true) {
        if (i >= line.size()) throw Error("unterminated quoted field");
        if (line[i] == '"') {
          if (i + 1 < line.size() && line[i + 1] == '"') {
            field += '"';
            i += 2;
            continue;
          }
          ++i;
          break;
        }
        field += line[i++];
      }
      if (i < line.size() && line[i] != ',') throw Error("text after a closing quote");
    } else {
      while (i < line.size() && line[i] != ',') {
        if (line[i] == '"') throw Error("quote inside an unquoted field");
        field += line[i++];
      }
    }
    fields.push_back(field);
    if (i >= line.size()) break;
    ++i;  // the comma
  }
  return fields;
}

// ---- numbers -------------------------------------------------------------------------------

template <typename T>
bool parse_whole(std::string_view s, T& value) {
  if (s.empty()) return false;
  const char* end = s.data() + s.size();
  auto [ptr, ec] = std::from_chars(s.data(), end, value);
  return ec == std::errc() && ptr == end;
}

int parse_int(std::string_view s, std::string_view column) {
  long long v = 0;
  if (!parse_whole(s, v) || v < std::numeric_limits<int>::min() ||
      v > std::numeric_limits<int>::max()) {
    throw Error(fmt::format("column '{}': {} is not an integer", column, text::quoted(s)));
  }
  return static_cast<int>(v);
}

std::uint64_t parse_u64(std::string_view s, std::string_view column) {
  std::uint64_t v = 0;
  if (!parse_whole(s, v)) {
    throw Error(fmt::format("column '{}': {} is not an unsigned integer", column, text::quoted(s)));
  }
  return v;
}

double parse_double(std::string_view s, std::string_view column) {
  double v = 0.0;
  // from_chars also takes "nan"/"inf" spellings; only plain "nan" is ours (validate rejects inf).
  if (s == "nan") return std::numeric_limits<double>::quiet_NaN();
  if (!parse_whole(s, v) || std::isnan(v)) {
    throw Error(fmt::format("column '{}': {} is not a number", column, text::quoted(s)));
  }
  return v;
}

TrialResult trial_from_fields(const std::vector<std::string>& f) {
  TrialResult t;
  std::size_t c = 0;
  auto next = [&]() -> std::pair<std::string_view, std::string_view> {
    const std::size_t k = c++;
    return {f[k], kTrialColumns[k]};
  };
  auto text = [&] { return std::string(next().first); };
  auto integer = [&] {
    auto [s, name] = next();
    return parse_int(s, name);
  };
  auto real = [&] {
    auto [s, name] = next();
    return parse_double(s, name);
  };
  t.map = text();
  t.planner = text();
  t.robots = integer();
  {
    auto [s, name] = next();
    t.seed = parse_u64(s, name);
  }
  t.duration_s = real();
  t.throughput = integer();
  t.poe_task = real();
  t.poe_avg = real();
  t.collisions_node = integer();
  t.collisions_edge = integer();
  t.collisions_crossing = integer();
  t.deadlocks_detected = integer();
  t.deadlocks_resolved = integer();
  t.longest_stuck_s = real();
  t.robots_stuck_at_end = integer();
  t.plan_us_p50 = real();
  t.plan_us_p95 = real();
  t.wall_s = real();
  return t;
}

// ---- JSON ----------------------------------------------------------------------------------

const nlohmann::json& member(const nlohmann::json& j, const char* key) {
  auto it = j.find(key);
  if (it == j.end()) throw Error(fmt::format("missing key \"{}\"", key));
  return *it;
}

std::string json_string(const nlohmann::json& j, const char* key) {
  const auto& v = member(j, key);
  if (!v.is_string()) throw Error(fmt::format("key \"{}\" must be a string", key));
  return v.get<std::string>();
}

int json_int(const nlohmann::json& j, const char* key) {
  const auto& v = member(j, key);
  if (v.is_number_unsigned()) {
    const auto u = v.get<std::uint64_t>();
    if (u <= static_cast<std::uint64_t>(std::numeric_limits<int>::max())) {
      return static_cast<int>(u);
    }
  } else if (v.is_number_integer()) {
    const auto i = v.get<std::int64_t>();
    if (i >= std::numeric_limits<int>::min() && i <= std::numeric_limits<int>::max()) {
      return static_cast<int>(i);
    }
  }
  throw Error(fmt::format("key \"{}\" must be an integer", key));
}

std::uint64_t json_u64(const nlohmann::json& j, const char* key) {
  const auto& v = member(j, key);
  if (v.is_number_unsigned()) return v.get<std::uint64_t>();
  if (v.is_number_integer() && v.get<std::int64_t>() >= 0) {
    return static_cast<std::uint64_t>(v.get<std::int64_t>());
  }
  throw Error(fmt::format("key \"{}\" must be an unsigned integer", key));
}

double json_double(const nlohmann::json& j, const char* key, bool null_is_nan) {
  const auto& v = member(j, key);
  if (v.is_number()) return v.get<double>();
  if (null_is_nan && v.is_null()) return std::numeric_limits<double>::quiet_NaN();
  throw Error(fmt::format("key \"{}\" must be a number{}", key, null_is_nan ? " or null" : ""));
}

nlohmann::json json_poe(double v) {
  if (std::isnan(v)) return nullptr;
  return v;
}

bool is_trial_json(const nlohmann::json& j) {
  if (!j.is_object()) return false;
  auto it = j.find("format");
  return it != j.end() && it->is_string() && it->get<std::string>() == kTrialJsonFormat;
}

// ---- files ---------------------------------------------------------------------------------

nlohmann::json parse_json_file(const std::filesystem::path& p) {
  const std::string text = files::read_file(p, "trial file");
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {  // also numbers out of range (1e400)
    throw Error(fmt::format("{}: not valid JSON: {}", p.string(), text::one_line(e.what(), 200)));
  }
}

bool is_hidden(const std::filesystem::path& p) {
  const std::string name = p.filename().string();
  return !name.empty() && name.front() == '.';
}

std::filesystem::path canonical_or_self(const std::filesystem::path& p) {
  std::error_code ec;
  auto c = std::filesystem::weakly_canonical(p, ec);
  return ec ? p : c;
}

}  // namespace

void validate_trial(const TrialResult& t, const std::string& where) {
  auto fail = [&](std::string_view what) { throw Error(fmt::format("{}: {}", where, what)); };
  if (t.map.empty()) fail("map must not be empty");
  if (t.planner.empty()) fail("planner must not be empty");
  if (t.robots < 1) fail(fmt::format("robots must be >= 1, got {}", t.robots));
  if (!std::isfinite(t.duration_s) || t.duration_s <= 0.0) {
    fail(fmt::format("duration_s must be a positive number of seconds, got {}", t.duration_s));
  }
  const std::pair<std::string_view, int> counts[] = {
      {"throughput", t.throughput},
      {"collisions_node", t.collisions_node},
      {"collisions_edge", t.collisions_edge},
      {"collisions_crossing", t.collisions_crossing},
      {"deadlocks_detected", t.deadlocks_detected},
      {"deadlocks_resolved", t.deadlocks_resolved},
      {"robots_stuck_at_end", t.robots_stuck_at_end},
  };
  for (const auto& [name, v] : counts) {
    if (v < 0) fail(fmt::format("{} must be >= 0, got {}", name, v));
  }
  const std::pair<std::string_view, double> poes[] = {{"poe_task", t.poe_task},
                                                      {"poe_avg", t.poe_avg}};
  for (const auto& [name, v] : poes) {
    if (!std::isnan(v) && (!std::isfinite(v) || v < 0.0)) {
      fail(fmt::format("{} must be a non-negative number or nan, got {}", name, v));
    }
  }
  const std::pair<std::string_view, double> times[] = {{"longest_stuck_s", t.longest_stuck_s},
                                                       {"plan_us_p50", t.plan_us_p50},
                                                       {"plan_us_p95", t.plan_us_p95},
                                                       {"wall_s", t.wall_s}};
  for (const auto& [name, v] : times) {
    if (!std::isfinite(v) || v < 0.0) {
      fail(fmt::format("{} must be a non-negative number, got {}", name, v));
    }
  }
}

void write_trials_csv(std::ostream& out, const std::vector<TrialResult>& trials) {
  for (std::size_t i = 0; i < kColumnCount; ++i) {
    if (i > 0) out << ',';
    out << kTrialColumns[i];
  }
  out << '\n';
  for (const auto& t : trials) {
    for (const std::string* s : {&t.map, &t.planner}) {
      if (s->find_first_of("\r\n") != std::string::npos) {
        throw Error(fmt::format("trials.csv: name {} holds a line break", text::quoted(*s)));
      }
    }
    out << csv_field(t.map) << ',' << csv_field(t.planner) << ',' << t.robots << ',' << t.seed
        << ',' << format_double(t.duration_s) << ',' << t.throughput << ','
        << format_double(t.poe_task) << ',' << format_double(t.poe_avg) << ',' << t.collisions_node
        << ',' << t.collisions_edge << ',' << t.collisions_crossing << ',' << t.deadlocks_detected
        << ',' << t.deadlocks_resolved << ',' << format_double(t.longest_stuck_s) << ','
        << t.robots_stuck_at_end << ',' << format_double(t.plan_us_p50) << ','
        << format_double(t.plan_us_p95) << ',' << format_double(t.wall_s) << '\n';
  }
}

namespace {

/// read_trials_csv, keeping each row's line number.
std::vector<std::pair<TrialResult, int>> read_csv_rows(std::istream& in,
                                                       const std::string& source) {
  std::vector<std::pair<TrialResult, int>> trials;
  std::string line;
  int line_no = 0;
  bool header_seen = false;
  while (std::getline(in, line)) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    const std::string where = fmt::format("{}: line {}", source, line_no);
    std::vector<std::string> fields;
    try {
      fields = split_csv_line(line);
    } catch (const Error& e) {
      throw Error(fmt::format("{}: {}", where, e.what()));
    }
    if (!header_seen) {
      // A UTF-8 byte order mark is tolerated on the header.
      if (!fields.empty() && fields[0].rfind("\xEF\xBB\xBF", 0) == 0) fields[0].erase(0, 3);
      bool ok = fields.size() == kColumnCount;
      for (std::size_t i = 0; ok && i < kColumnCount; ++i) ok = fields[i] == kTrialColumns[i];
      if (!ok) {
        throw Error(
            fmt::format("{}: header must be exactly '{}'", where, fmt::join(kTrialColumns, ",")));
      }
      header_seen = true;
      continue;
    }
    if (fields.size() != kColumnCount) {
      throw Error(
          fmt::format("{}: expected {} columns, found {}", where, kColumnCount, fields.size()));
    }
    TrialResult t;
    try {
      t = trial_from_fields(fields);
    } catch (const Error& e) {
      throw Error(fmt::format("{}: {}", where, e.what()));
    }
    validate_trial(t, where);
    trials.emplace_back(std::move(t), line_no);
  }
  if (in.bad()) throw Error(fmt::format("{}: read error", source));
  if (!header_seen) throw Error(fmt::format("{}: empty file (no header row)", source));
  return trials;
}

}  // namespace

std::vector<TrialResult> read_trials_csv(std::istream& in, const std::string& source) {
  std::vector<TrialResult> trials;
  for (auto& row : read_csv_rows(in, source)) trials.push_back(std::move(row.first));
  return trials;
}

void to_json(nlohmann::json& j, const TrialResult& t) {
  j = nlohmann::json{
      {"format", kTrialJsonFormat},
      {"version", kTrialJsonVersion},
      {"map", t.map},
      {"planner", t.planner},
      {"robots", t.robots},
      {"seed", t.seed},
      {"duration_s", t.duration_s},
      {"throughput", t.throughput},
      {"poe_task", json_poe(t.poe_task)},
      {"poe_avg", json_poe(t.poe_avg)},
      {"collisions_node", t.collisions_node},
      {"collisions_edge", t.collisions_edge},
      {"collisions_crossing", t.collisions_crossing},
      {"deadlocks_detected", t.deadlocks_detected},
      {"deadlocks_resolved", t.deadlocks_resolved},
      {"longest_stuck_s", t.longest_stuck_s},
      {"robots_stuck_at_end", t.robots_stuck_at_end},
      {"plan_us_p50", t.plan_us_p50},
      {"plan_us_p95", t.plan_us_p95},
      {"wall_s", t.wall_s},
  };
}

void from_json(const nlohmann::json& j, TrialResult& t) {
  t = trial_from_json(j, "trial JSON");
}

TrialResult trial_from_json(const nlohmann::json& j, const std::string& source) {
  TrialResult t;
  try {
    if (!j.is_object()) throw Error("a trial must be a JSON object");
    const auto& format = member(j, "format");
    if (!format.is_string() || format.get<std::string>() != kTrialJsonFormat) {
      throw Error(fmt::format("key \"format\" must be \"{}\"", kTrialJsonFormat));
    }
    const int version = json_int(j, "version");
    if (version != kTrialJsonVersion) {
      throw Error(fmt::format("unsupported version {} (this mrpp reads version {})", version,
                              kTrialJsonVersion));
    }
    t.map = json_string(j, "map");
    t.planner = json_string(j, "planner");
    t.robots = json_int(j, "robots");
    t.seed = json_u64(j, "seed");
    t.duration_s = json_double(j, "duration_s", false);
    t.throughput = json_int(j, "throughput");
    t.poe_task = json_double(j, "poe_task", true);
    t.poe_avg = json_double(j, "poe_avg", true);
    t.collisions_node = json_int(j, "collisions_node");
    t.collisions_edge = json_int(j, "collisions_edge");
    t.collisions_crossing = json_int(j, "collisions_crossing");
    t.deadlocks_detected = json_int(j, "deadlocks_detected");
    t.deadlocks_resolved = json_int(j, "deadlocks_resolved");
    t.longest_stuck_s = json_double(j, "longest_stuck_s", false);
    t.robots_stuck_at_end = json_int(j, "robots_stuck_at_end");
    t.plan_us_p50 = json_double(j, "plan_us_p50", false);
    t.plan_us_p95 = json_double(j, "plan_us_p95", false);
    t.wall_s = json_double(j, "wall_s", false);
  } catch (const Error& e) {
    throw Error(fmt::format("{}: {}", source, e.what()));
  }
  validate_trial(t, source);
  return t;
}

std::vector<SourcedTrial> collect_trials(const std::vector<std::filesystem::path>& inputs,
                                         const std::vector<std::filesystem::path>& skip,
                                         CollectReport* report) {
  namespace fs = std::filesystem;
  std::vector<fs::path> skipped;
  skipped.reserve(skip.size());
  for (const auto& s : skip) skipped.push_back(canonical_or_self(s));
  auto is_skipped = [&](const fs::path& p) {
    return std::find(skipped.begin(), skipped.end(), canonical_or_self(p)) != skipped.end();
  };

  // Candidate files, each with whether it is CSV.
  std::vector<std::pair<fs::path, bool>> files;
  for (const auto& input : inputs) {
    std::error_code ec;
    const auto status = fs::status(input, ec);
    if (ec || !fs::exists(status))
      throw Error(fmt::format("{}: no such file or directory", input.string()));
    if (fs::is_directory(status)) {
      std::vector<std::pair<fs::path, bool>> found;
      fs::recursive_directory_iterator it(input, ec), end;
      if (ec) throw Error(fmt::format("{}: cannot list: {}", input.string(), ec.message()));
      for (; it != end; it.increment(ec)) {
        if (ec) throw Error(fmt::format("{}: cannot list: {}", input.string(), ec.message()));
        const fs::path& p = it->path();
        if (is_hidden(p)) {
          if (it->is_directory()) it.disable_recursion_pending();
          continue;
        }
        if (!it->is_regular_file()) continue;
        if (p.filename() == "trials.csv") {
          found.emplace_back(p, true);
        } else if (p.extension() == ".json") {
          found.emplace_back(p, false);
        }
      }
      std::sort(found.begin(), found.end());
      files.insert(files.end(), found.begin(), found.end());
    } else {
      files.emplace_back(input, input.extension() == ".csv");
    }
  }

  std::vector<SourcedTrial> trials;
  using Key = std::tuple<std::string, std::string, int, std::uint64_t>;
  std::map<Key, std::string> seen;
  auto add = [&](TrialResult t, std::string origin) {
    Key key{t.map, t.planner, t.robots, t.seed};
    auto [it, inserted] = seen.emplace(std::move(key), origin);
    if (!inserted) {
      throw Error(
          fmt::format("duplicate trial (map {}, planner {}, robots {}, seed {}): in {} and in {}",
                      text::one_line(t.map, 60), text::one_line(t.planner, 60), t.robots, t.seed,
                      it->second, origin));
    }
    trials.push_back({std::move(t), std::move(origin)});
  };

  for (const auto& [path, is_csv] : files) {
    if (is_skipped(path)) continue;
    const std::string name = path.string();
    if (is_csv) {
      std::istringstream in(files::read_file(path, "trials file"));
      for (auto& [t, line] : read_csv_rows(in, name)) {
        add(std::move(t), fmt::format("{} line {}", name, line));
      }
      if (report) report->files_read.push_back(path);
    } else {
      const auto j = parse_json_file(path);
      if (!is_trial_json(j)) {
        // An explicitly named file must be a trial; found files may be anything.
        if (std::find(inputs.begin(), inputs.end(), path) != inputs.end()) {
          throw Error(
              fmt::format("{}: not a trial file (no \"format\": \"{}\")", name, kTrialJsonFormat));
        }
        if (report) report->files_ignored.push_back(path);
        continue;
      }
      add(trial_from_json(j, name), name);
      if (report) report->files_read.push_back(path);
    }
  }
  return trials;
}

}  // namespace mrpp::experiment
