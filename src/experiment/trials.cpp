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

/// A record written before the noise fields existed: the run's values without noise.
void fill_noise_off(TrialResult& t) {
  t.throughput_without_noise = t.throughput;
  t.throughput_loss = 0.0;
  t.delay_time_s = 0.0;
  t.tasks_lost = 0;
  t.late_wait_s = 0.0;
}

/// Reads the first f.size() fields (kColumnCount, or kTrialFieldsBeforeNoise for an old file).
TrialResult trial_from_fields(const std::vector<std::string>& f) {
  TrialResult t;
  for (std::size_t i = 0; i < f.size(); ++i) {
    const TrialField& c = kTrialFields[i];
    switch (c.type) {
      case FieldType::kText:
        t.*c.text = f[i];
        break;
      case FieldType::kCount:
        t.*c.count = parse_int(f[i], c.name);
        break;
      case FieldType::kSeed:
        t.*c.seed = parse_u64(f[i], c.name);
        break;
      case FieldType::kNumber:
      case FieldType::kRatio:
      case FieldType::kSignedRatio:
        t.*c.number = parse_double(f[i], c.name);
        break;
    }
  }
  if (f.size() < kColumnCount) fill_noise_off(t);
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

double TrialField::value(const TrialResult& t) const {
  switch (type) {
    case FieldType::kText:
      return std::numeric_limits<double>::quiet_NaN();
    case FieldType::kCount:
      return t.*count;
    case FieldType::kSeed:
      return static_cast<double>(t.*seed);
    case FieldType::kNumber:
    case FieldType::kRatio:
    case FieldType::kSignedRatio:
      return t.*number;
  }
  return std::numeric_limits<double>::quiet_NaN();
}

bool TrialField::integer_aggregate() const {
  if (aggregation == Aggregation::kTrialsAbove0) return true;
  return type == FieldType::kCount &&
         (aggregation == Aggregation::kSum || aggregation == Aggregation::kMax);
}

const TrialField* find_trial_field(std::string_view name) {
  for (const TrialField& f : kTrialFields) {
    if (f.name == name) return &f;
  }
  return nullptr;
}

void validate_trial(const TrialResult& t, const std::string& where) {
  auto fail = [&](std::string_view what) { throw Error(fmt::format("{}: {}", where, what)); };
  if (t.map.empty()) fail("map must not be empty");
  if (t.planner.empty()) fail("planner must not be empty");
  // Beyond the types: a trial has robots and lasts some time.
  if (t.robots < 1) fail(fmt::format("robots must be >= 1, got {}", t.robots));
  if (!std::isfinite(t.duration_s) || t.duration_s <= 0.0) {
    fail(fmt::format("duration_s must be a positive number of seconds, got {}", t.duration_s));
  }
  for (const TrialField& f : kTrialFields) {
    switch (f.type) {
      case FieldType::kText:
        if ((t.*f.text).empty()) fail(fmt::format("{} must not be empty", f.name));
        break;
      case FieldType::kCount:
        if (t.*f.count < 0) fail(fmt::format("{} must be >= 0, got {}", f.name, t.*f.count));
        break;
      case FieldType::kSeed:
        break;
      case FieldType::kNumber:
        if (!std::isfinite(t.*f.number) || t.*f.number < 0.0)
          fail(fmt::format("{} must be a non-negative number, got {}", f.name, t.*f.number));
        break;
      case FieldType::kRatio:
        if (!std::isnan(t.*f.number) && (!std::isfinite(t.*f.number) || t.*f.number < 0.0))
          fail(fmt::format("{} must be a non-negative number or nan, got {}", f.name, t.*f.number));
        break;
      case FieldType::kSignedRatio:
        if (std::isinf(t.*f.number))
          fail(fmt::format("{} must be a finite number or nan, got {}", f.name, t.*f.number));
        break;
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
    for (std::size_t i = 0; i < kColumnCount; ++i) {
      const TrialField& f = kTrialFields[i];
      if (i > 0) out << ',';
      switch (f.type) {
        case FieldType::kText:
          out << csv_field(t.*f.text);
          break;
        case FieldType::kCount:
          out << t.*f.count;
          break;
        case FieldType::kSeed:
          out << t.*f.seed;
          break;
        case FieldType::kNumber:
        case FieldType::kRatio:
        case FieldType::kSignedRatio:
          out << format_double(t.*f.number);
          break;
      }
    }
    out << '\n';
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
  std::size_t columns = kColumnCount;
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
      // The header of today, or that of before the noise fields (its prefix).
      columns = fields.size();
      bool ok = columns == kColumnCount || columns == kTrialFieldsBeforeNoise;
      for (std::size_t i = 0; ok && i < columns; ++i) ok = fields[i] == kTrialColumns[i];
      if (!ok) {
        throw Error(
            fmt::format("{}: header must be exactly '{}'", where, fmt::join(kTrialColumns, ",")));
      }
      header_seen = true;
      continue;
    }
    if (fields.size() != columns) {
      throw Error(fmt::format("{}: expected {} columns, found {}", where, columns, fields.size()));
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

namespace {

nlohmann::json field_json(const TrialField& f, const TrialResult& t) {
  switch (f.type) {
    case FieldType::kText:
      return t.*f.text;
    case FieldType::kCount:
      return t.*f.count;
    case FieldType::kSeed:
      return t.*f.seed;
    case FieldType::kNumber:
      return t.*f.number;
    case FieldType::kRatio:
    case FieldType::kSignedRatio:
      return json_poe(t.*f.number);
  }
  return nullptr;
}

}  // namespace

void to_json(nlohmann::json& j, const TrialResult& t) {
  j = nlohmann::json{{"format", kTrialJsonFormat}, {"version", kTrialJsonVersion}};
  for (const TrialField& f : kTrialFields) j[std::string(f.name)] = field_json(f, t);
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
    if (version != kTrialJsonVersion && version != kTrialJsonVersion - 1) {
      throw Error(fmt::format("unsupported version {} (this mrpp reads versions {} and {})",
                              version, kTrialJsonVersion - 1, kTrialJsonVersion));
    }
    // Version 2 has no noise fields: those trials read as runs without noise.
    const std::size_t present =
        version == kTrialJsonVersion ? kColumnCount : kTrialFieldsBeforeNoise;
    for (std::size_t i = 0; i < present; ++i) {
      const TrialField& f = kTrialFields[i];
      const std::string key(f.name);
      switch (f.type) {
        case FieldType::kText:
          t.*f.text = json_string(j, key.c_str());
          break;
        case FieldType::kCount:
          t.*f.count = json_int(j, key.c_str());
          break;
        case FieldType::kSeed:
          t.*f.seed = json_u64(j, key.c_str());
          break;
        case FieldType::kNumber:
        case FieldType::kRatio:
        case FieldType::kSignedRatio:
          t.*f.number = json_double(j, key.c_str(), f.type != FieldType::kNumber);
          break;
      }
    }
    if (present < kColumnCount) fill_noise_off(t);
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
