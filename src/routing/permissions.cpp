#include "mrpp/routing/permissions.hpp"

#include <fmt/format.h>
#include <algorithm>
#include <cctype>
#include <unordered_map>

#include "mrpp/core/error.hpp"
#include "mrpp/core/text.hpp"
#include "mrpp/map/limits.hpp"

namespace mrpp::routing {

namespace {

// Recursive-descent evaluator: expr := term (or term)*; term := factor (and factor)*;
// factor := not factor | ( expr ) | identifier. Without a robot it only checks the syntax.
// Nesting is limited (map/limits.hpp), so no expression can exhaust the stack.
class RestrictionParser {
 public:
  RestrictionParser(std::string_view text, const RobotProfile* robot)
      : text_(text), robot_(robot) {}

  bool parse() {
    bool v = expr();
    skip_space();
    if (pos_ != text_.size()) fail("unexpected text");
    return v;
  }

 private:
  [[noreturn]] void fail(std::string_view what) {
    throw ConfigError(fmt::format("restriction expression {}: {} at character {}",
                                  text::quoted(text_), what, pos_ + 1));
  }
  struct Nesting {
    explicit Nesting(RestrictionParser& p) : parser(p) {
      if (++parser.depth_ > map::kMaxRestrictionDepth) {
        parser.fail(
            fmt::format("nested too deeply (more than {} levels)", map::kMaxRestrictionDepth));
      }
    }
    ~Nesting() { --parser.depth_; }
    RestrictionParser& parser;
  };
  void skip_space() {
    while (pos_ < text_.size() && std::isspace(static_cast<unsigned char>(text_[pos_]))) ++pos_;
  }
  std::string_view word() {
    skip_space();
    std::size_t b = pos_;
    while (pos_ < text_.size() && (std::isalnum(static_cast<unsigned char>(text_[pos_])) ||
                                   text_[pos_] == '_' || text_[pos_] == '-'))
      ++pos_;
    return text_.substr(b, pos_ - b);
  }
  bool accept(std::string_view keyword, std::string_view symbol) {
    skip_space();
    if (!symbol.empty() && text_.substr(pos_, symbol.size()) == symbol) {
      pos_ += symbol.size();
      return true;
    }
    std::size_t save = pos_;
    if (word() == keyword) return true;
    pos_ = save;
    return false;
  }
  bool expr() {
    bool v = term();
    while (accept("or", "|")) v = term() || v;
    return v;
  }
  bool term() {
    bool v = factor();
    while (accept("and", "&")) v = factor() && v;
    return v;
  }
  bool factor() {
    const Nesting nesting(*this);
    if (accept("not", "!")) return !factor();
    skip_space();
    if (pos_ < text_.size() && text_[pos_] == '(') {
      ++pos_;
      bool v = expr();
      skip_space();
      if (pos_ >= text_.size() || text_[pos_] != ')') fail("missing ')'");
      ++pos_;
      return v;
    }
    std::string_view w = word();
    if (w.empty()) fail("expected a name");
    if (w == "True" || w == "true") return true;
    if (w == "False" || w == "false") return false;
    if (robot_ == nullptr) return true;
    if (w == robot_->type) return true;
    return std::find(robot_->attributes.begin(), robot_->attributes.end(), w) !=
           robot_->attributes.end();
  }

  std::string_view text_;
  const RobotProfile* robot_;
  std::size_t pos_ = 0;
  int depth_ = 0;
};

}  // namespace

bool evaluate_restriction(std::string_view expression, const RobotProfile& robot) {
  if (expression.empty() || expression == "True") return true;
  return RestrictionParser(expression, &robot).parse();
}

void check_restriction(std::string_view expression) {
  if (expression.empty() || expression == "True") return;
  RestrictionParser(expression, nullptr).parse();
}

EdgePermissions EdgePermissions::all(const map::Map& m) {
  EdgePermissions p;
  p.allowed_.assign(m.edge_count(), 1);
  return p;
}

EdgePermissions::EdgePermissions(const map::Map& m, const RobotProfile& robot) {
  allowed_.assign(m.edge_count(), 0);
  // Maps repeat a handful of expressions thousands of times: evaluate each once.
  std::unordered_map<std::string, bool> cache;
  for (EdgeId e = 0; e < m.edge_count(); ++e) {
    const map::Edge& ed = m.edge(e);
    if (ed.envelope_width < robot.width) continue;
    auto it = cache.find(ed.restriction);
    if (it == cache.end())
      it = cache.emplace(ed.restriction, evaluate_restriction(ed.restriction, robot)).first;
    allowed_[e] = it->second ? 1 : 0;
  }
}

std::size_t EdgePermissions::allowed_count() const {
  return static_cast<std::size_t>(std::count(allowed_.begin(), allowed_.end(), 1));
}

}  // namespace mrpp::routing
