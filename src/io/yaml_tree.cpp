#include "io/yaml_tree.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cstddef>
#include <stdexcept>
#include <unordered_map>
#include <unordered_set>

#include "mrpp/map/limits.hpp"

namespace mrpp::io::detail {

YamlNode* YamlDoc::make(YamlNode::Kind kind, int line) {
  YamlNode& n = nodes_.emplace_back();
  n.kind = kind;
  n.line = line;
  return &n;
}

std::string_view YamlDoc::keep(std::string s) {
  return strings_.emplace_back(std::move(s));
}

template <class T>
const T* YamlDoc::Arena<T>::copy(std::span<const T> from) {
  if (from.empty()) return nullptr;
  if (capacity_ - used_ < from.size()) {
    // A new block; the rest of the last one stays unused (at most one list's worth).
    constexpr std::size_t kBlock = 4096;
    capacity_ = std::max(kBlock, from.size());
    blocks_.push_back(std::make_unique<T[]>(capacity_));
    capacities_.push_back(capacity_);
    used_ = 0;
  }
  T* out = blocks_.back().get() + used_;
  std::copy(from.begin(), from.end(), out);
  used_ += from.size();
  return out;
}

template <class T>
void YamlDoc::Arena<T>::rewind(std::size_t blocks, std::size_t used) {
  blocks_.resize(blocks);
  capacities_.resize(blocks);
  used_ = used;
  capacity_ = blocks == 0 ? 0 : capacities_.back();
}

YamlDoc::Mark YamlDoc::mark() const {
  return {nodes_.size(), strings_.size(),   items_.blocks(),
          items_.used(), entries_.blocks(), entries_.used()};
}

void YamlDoc::rewind(const Mark& m) {
  nodes_.resize(m.nodes);
  strings_.resize(m.strings);
  items_.rewind(m.item_blocks, m.item_used);
  entries_.rewind(m.entry_blocks, m.entry_used);
}

void YamlDoc::set_items(YamlNode* n, std::span<const YamlNode* const> items) {
  n->children = items_.copy(items);
  n->count = static_cast<std::uint32_t>(items.size());
}

void YamlDoc::set_entries(YamlNode* n, std::span<const YamlNode::Entry> entries) {
  n->children = entries_.copy(entries);
  n->count = static_cast<std::uint32_t>(entries.size());
}

namespace {

using Kind = YamlNode::Kind;

// Thrown inside the fast reader when the text leaves the supported subset; never escapes it.
struct Unsupported {};

constexpr int kMaxDepth = 200;

bool is_plain_null(std::string_view s) {
  return s.empty() || s == "~" || s == "null" || s == "Null" || s == "NULL";
}

void append_utf8(std::string& out, std::uint32_t cp) {
  if (cp > 0x10FFFF) throw Unsupported{};
  if (cp < 0x80) {
    out += static_cast<char>(cp);
  } else if (cp < 0x800) {
    out += static_cast<char>(0xC0 | (cp >> 6));
    out += static_cast<char>(0x80 | (cp & 0x3F));
  } else if (cp < 0x10000) {
    out += static_cast<char>(0xE0 | (cp >> 12));
    out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
    out += static_cast<char>(0x80 | (cp & 0x3F));
  } else {
    out += static_cast<char>(0xF0 | (cp >> 18));
    out += static_cast<char>(0x80 | ((cp >> 12) & 0x3F));
    out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
    out += static_cast<char>(0x80 | (cp & 0x3F));
  }
}

/// Applies YAML merge keys to map `n` once it is complete: `<<: *base` (or a list of bases) adds
/// each key of the bases that `n` lacks, the first base that has it winning. The bases are
/// complete already, with their own merges applied, so each merge is worked out once however
/// often its result is merged again (no doubling per level), and `budget` bounds the entries a
/// document's merges may look at in all.
using Entry = YamlNode::Entry;

void apply_merge(std::vector<Entry>& entries, std::size_t first, std::size_t& budget) {
  const YamlNode* merge = nullptr;
  for (std::size_t i = first; i < entries.size(); ++i) {
    const auto& [k, v] = entries[i];
    if (k == "<<") {
      merge = v;
      break;
    }
  }
  if (merge == nullptr) return;
  std::vector<const YamlNode*> bases;
  if (merge->is_map()) {
    bases.push_back(merge);
  } else if (merge->is_sequence()) {
    bases.assign(merge->items().begin(), merge->items().end());
  }
  std::unordered_set<std::string_view> have;
  for (std::size_t i = first; i < entries.size(); ++i) have.insert(entries[i].first);
  for (const YamlNode* base : bases) {
    if (!base->is_map()) continue;
    for (const auto& [k, v] : base->entries()) {
      if (budget == 0) throw std::length_error("YAML merge keys (<<) expand to too many entries");
      --budget;
      if (have.insert(k).second) entries.emplace_back(k, v);
    }
  }
}

std::size_t merge_budget(std::size_t text_bytes) {
  return map::kMergeEntriesBase + map::kMergeEntriesPerByte * text_bytes;
}

class FastParser {
 public:
  FastParser(std::string_view text, YamlDoc& doc, const ItemSink& sink,
             const ReadProgress& progress)
      : doc_(doc), sink_(sink), merge_budget_(merge_budget(text.size())) {
    if (text.starts_with("\xEF\xBB\xBF")) text.remove_prefix(3);
    // Every line is checked before anything is parsed, so that text outside the subset goes
    // to yaml-cpp whatever the parse would have met first; then the lines are read again one
    // at a time as the parse goes (a table of them was a large part of the peak memory).
    LineReader check(text, &progress);
    Line scratch{};
    while (check.next(scratch)) {
    }
    lines_ = LineReader(text, &progress);
    has_line_ = lines_.next(line_);
  }

  const YamlNode* run() {
    if (!has_line_) return doc_.make(Kind::kNull, 1);
    const YamlNode* root = parse_collection_at(line_.indent);
    if (has_line_) throw Unsupported{};
    return root;
  }

 private:
  struct Line {
    std::string_view content;  // without indentation and trailing spaces; never empty
    int indent;
    int number;  // 1-based
  };

  // One logical line per non-blank, non-comment line. Tabs, directives and multi-document
  // streams are left to yaml-cpp.
  class LineReader {
   public:
    explicit LineReader(std::string_view text = {}, const ReadProgress* progress = nullptr)
        : rest_(text), progress_(progress && *progress ? progress : nullptr) {
      if (progress_) report_at_ = rest_.data() + std::min(kProgressBytes, rest_.size());
    }
    /// The next logical line into `out`; false at the end of the text.
    bool next(Line& out) {
      while (!rest_.empty()) {
        if (progress_ && rest_.data() >= report_at_) {
          (*progress_)(rest_.data());
          report_at_ = rest_.data() + std::min(kProgressBytes, rest_.size());
        }
        std::size_t end = rest_.find('\n');
        std::string_view line = rest_.substr(0, end);
        rest_ = end == std::string_view::npos ? std::string_view{} : rest_.substr(end + 1);
        ++number_;
        if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
        if (line.find('\t') != std::string_view::npos) throw Unsupported{};
        std::size_t first = line.find_first_not_of(' ');
        if (first == std::string_view::npos) continue;
        std::size_t last = line.find_last_not_of(' ');
        std::string_view content = line.substr(first, last - first + 1);
        if (content[0] == '#') continue;
        // Directives ("%YAML 1.1", but also a bare "%") are left to yaml-cpp.
        if (first == 0 && content[0] == '%') throw Unsupported{};
        if (first == 0 && (content == "---" || content.starts_with("--- ") || content == "..." ||
                           content.starts_with("... "))) {
          // A leading "---" is harmless; anything else (a second document) is not ours.
          std::string_view rest = content.substr(3);
          bool bare = rest.find_first_not_of(' ') == std::string_view::npos ||
                      rest[rest.find_first_not_of(' ')] == '#';
          if (!bare) throw Unsupported{};
          if (content[0] == '-' && !any_ && !ended_) continue;
          if (content[0] == '.') {
            ended_ = true;
            continue;
          }
          throw Unsupported{};
        }
        if (ended_) throw Unsupported{};
        any_ = true;
        out = Line{content, static_cast<int>(first), number_};
        return true;
      }
      return false;
    }

   private:
    static constexpr std::size_t kProgressBytes = std::size_t{1} << 20;
    std::string_view rest_;
    const ReadProgress* progress_ = nullptr;
    const char* report_at_ = nullptr;  // where progress_ is told next
    int number_ = 0;
    bool ended_ = false;
    bool any_ = false;  // a logical line was given
  };

  // Moves on to the next logical line.
  void advance() { has_line_ = lines_.next(line_); }

  static bool is_seq_entry(std::string_view c) {
    return c[0] == '-' && (c.size() == 1 || c[1] == ' ');
  }

  static std::string_view skip_spaces(std::string_view s) {
    std::size_t i = s.find_first_not_of(' ');
    return i == std::string_view::npos ? std::string_view{} : s.substr(i);
  }

  // True if what is left after a value is nothing or a comment. `s` starts right after the value.
  static bool only_comment_left(std::string_view s) {
    if (s.empty()) return true;
    if (s[0] != ' ') return false;
    s = skip_spaces(s);
    return s.empty() || s[0] == '#';
  }

  struct DepthGuard {
    explicit DepthGuard(int& d) : depth(d) {
      if (++depth > kMaxDepth) throw Unsupported{};
    }
    ~DepthGuard() { --depth; }
    int& depth;
  };

  // Parses a quoted scalar starting at s[0] (a quote) on one line; sets `used` to the characters
  // consumed including both quotes.
  std::string_view parse_quoted(std::string_view s, std::size_t& used) {
    const char q = s[0];
    if (q == '\'') {
      std::string decoded;
      bool escaped = false;
      std::size_t i = 1;
      for (;;) {
        std::size_t j = s.find('\'', i);
        if (j == std::string_view::npos) throw Unsupported{};  // multi-line
        if (j + 1 < s.size() && s[j + 1] == '\'') {
          decoded.append(s.substr(i, j + 1 - i));
          escaped = true;
          i = j + 2;
          continue;
        }
        used = j + 1;
        if (!escaped) return s.substr(1, j - 1);
        decoded.append(s.substr(i, j - i));
        return doc_.keep(std::move(decoded));
      }
    }
    std::string decoded;
    bool escaped = false;
    std::size_t i = 1;
    for (;;) {
      if (i >= s.size()) throw Unsupported{};
      char c = s[i];
      if (c == '"') {
        used = i + 1;
        if (!escaped) return s.substr(1, i - 1);
        return doc_.keep(std::move(decoded));
      }
      if (c != '\\') {
        decoded += c;
        ++i;
        continue;
      }
      escaped = true;
      if (i + 1 >= s.size()) throw Unsupported{};  // line continuation
      char e = s[i + 1];
      i += 2;
      switch (e) {
        case '\\':
          decoded += '\\';
          break;
        case '"':
          decoded += '"';
          break;
        case '/':
          decoded += '/';
          break;
        case ' ':
          decoded += ' ';
          break;
        case '0':
          decoded += '\0';
          break;
        case 'a':
          decoded += '\a';
          break;
        case 'b':
          decoded += '\b';
          break;
        case 'e':
          decoded += '\x1B';
          break;
        case 'f':
          decoded += '\f';
          break;
        case 'n':
          decoded += '\n';
          break;
        case 'r':
          decoded += '\r';
          break;
        case 't':
          decoded += '\t';
          break;
        case 'v':
          decoded += '\v';
          break;
        case 'x':
        case 'u':
        case 'U': {
          std::size_t digits = e == 'x' ? 2 : e == 'u' ? 4 : 8;
          if (i + digits > s.size()) throw Unsupported{};
          std::uint32_t cp = 0;
          for (std::size_t k = 0; k < digits; ++k) {
            char h = s[i + k];
            cp <<= 4;
            if (h >= '0' && h <= '9') {
              cp |= static_cast<std::uint32_t>(h - '0');
            } else if (h >= 'a' && h <= 'f') {
              cp |= static_cast<std::uint32_t>(h - 'a' + 10);
            } else if (h >= 'A' && h <= 'F') {
              cp |= static_cast<std::uint32_t>(h - 'A' + 10);
            } else {
              throw Unsupported{};
            }
          }
          i += digits;
          append_utf8(decoded, cp);
          break;
        }
        default:
          throw Unsupported{};
      }
    }
  }

  // Splits "key: rest" / "key:". Returns false if the line is not a simple mapping entry.
  bool split_key(std::string_view c, std::string_view& key, std::string_view& rest) {
    if (c[0] == '\'' || c[0] == '"') {
      std::size_t used = 0;
      key = parse_quoted(c, used);
      std::string_view after = skip_spaces(c.substr(used));
      if (after.empty() || after[0] != ':' || (after.size() > 1 && after[1] != ' ')) return false;
      rest = skip_spaces(after.substr(1));
      return true;
    }
    if (std::string_view("[]{}?!&*|>%@`#,").find(c[0]) != std::string_view::npos) return false;
    for (std::size_t i = 0; i < c.size(); ++i) {
      if (c[i] == '#' && i > 0 && c[i - 1] == ' ') return false;  // a plain scalar and a comment
      if (c[i] == ':' && (i + 1 == c.size() || c[i + 1] == ' ')) {
        std::string_view k = c.substr(0, i);
        while (!k.empty() && k.back() == ' ') k.remove_suffix(1);
        if (k.empty()) return false;
        key = is_plain_null(k) ? std::string_view{} : k;  // as yaml-cpp: a null key has no name
        rest = skip_spaces(c.substr(i + 1));
        return true;
      }
    }
    return false;
  }

  bool is_map_entry(std::string_view c) {
    std::string_view k, r;
    return split_key(c, k, r);
  }

  // The node named by an alias "*name" (s starts after the '*').
  const YamlNode* resolve_alias(std::string_view name) {
    if (!valid_anchor_name(name)) throw Unsupported{};
    auto it = anchors_.find(name);
    if (name.empty() || it == anchors_.end()) throw Unsupported{};  // yaml-cpp reports it
    return it->second.node;
  }

  static bool valid_anchor_name(std::string_view name) {
    return !name.empty() && name.find_first_of(",[]{}") == std::string_view::npos;
  }

  static std::string_view take_name(std::string_view s, std::string_view stops) {
    std::size_t i = 0;
    while (i < s.size() && s[i] != ' ' && stops.find(s[i]) == std::string_view::npos) ++i;
    return s.substr(0, i);
  }

  // An inline value that must fill the rest of the line (a trailing comment aside).
  const YamlNode* parse_inline(std::string_view s, int line) {
    if (s.empty() || s[0] == '#') return doc_.make(Kind::kNull, line);
    char c = s[0];
    if (c == '*') {
      std::string_view name = take_name(s.substr(1), "");
      if (!only_comment_left(s.substr(1 + name.size()))) throw Unsupported{};
      return resolve_alias(name);
    }
    if (c == '[' || c == '{') {
      std::size_t i = 0;
      const YamlNode* n = parse_flow(s, i, line);
      if (!only_comment_left(s.substr(i))) throw Unsupported{};
      return n;
    }
    if (c == '\'' || c == '"') {
      std::size_t used = 0;
      std::string_view v = parse_quoted(s, used);
      if (!only_comment_left(s.substr(used))) throw Unsupported{};
      YamlNode* n = doc_.make(Kind::kScalar, line);
      n->scalar = v;
      return n;
    }
    if (std::string_view("]}!&|>%@`,").find(c) != std::string_view::npos) throw Unsupported{};
    if ((c == '-' || c == '?' || c == ':') && (s.size() == 1 || s[1] == ' ')) throw Unsupported{};
    std::size_t end = s.size();
    for (std::size_t i = 0; i < s.size(); ++i) {
      if (s[i] == '#' && i > 0 && s[i - 1] == ' ') {
        end = i;
        break;
      }
      if (s[i] == ':' && (i + 1 == s.size() || s[i + 1] == ' ')) throw Unsupported{};
    }
    std::string_view v = s.substr(0, end);
    while (!v.empty() && v.back() == ' ') v.remove_suffix(1);
    YamlNode* n = doc_.make(is_plain_null(v) ? Kind::kNull : Kind::kScalar, line);
    if (n->is_scalar()) n->scalar = v;
    return n;
  }

  // A single-line flow collection or flow item starting at s[i].
  const YamlNode* parse_flow(std::string_view s, std::size_t& i, int line) {
    DepthGuard guard(depth_);
    auto skip = [&] {
      while (i < s.size() && s[i] == ' ') ++i;
    };
    // Past s[i] and the spaces after it.
    auto step = [&] {
      ++i;
      skip();
    };
    // After an item: a ',' before the next one, or the collection's closing bracket.
    auto after_item = [&](char closing) {
      skip();
      if (i < s.size() && s[i] == ',') {
        step();
      } else if (i >= s.size() || s[i] != closing) {
        throw Unsupported{};
      }
    };
    auto close = [&] {
      if (i >= s.size()) throw Unsupported{};
      ++i;
    };
    if (i >= s.size()) throw Unsupported{};
    char c = s[i];
    if (c == '[') {
      YamlNode* n = doc_.make(Kind::kSequence, line);
      const std::size_t first = item_stack_.size();
      step();
      while (i < s.size() && s[i] != ']') {
        const YamlNode* item = parse_flow(s, i, line);
        item_stack_.push_back(item);
        after_item(']');
      }
      close();
      end_items(n, first);
      return n;
    }
    if (c == '{') {
      YamlNode* n = doc_.make(Kind::kMap, line);
      const std::size_t first = entry_stack_.size();
      step();
      while (i < s.size() && s[i] != '}') {
        const YamlNode* key = parse_flow_scalar(s, i, line, true);
        if (!key->is_scalar() && !key->is_null()) throw Unsupported{};
        skip();
        if (i >= s.size() || s[i] != ':') throw Unsupported{};
        step();
        const YamlNode* value = nullptr;
        if (i < s.size() && (s[i] == ',' || s[i] == '}')) {
          value = doc_.make(Kind::kNull, line);
        } else {
          value = parse_flow(s, i, line);
        }
        entry_stack_.emplace_back(key->scalar, value);
        after_item('}');
      }
      close();
      end_entries(n, first);
      return n;
    }
    return parse_flow_scalar(s, i, line, false);
  }

  // A scalar or alias inside a flow collection. In a flow sequence "a: b" would make a one-pair
  // map; we leave that to yaml-cpp.
  const YamlNode* parse_flow_scalar(std::string_view s, std::size_t& i, int line, bool is_key) {
    if (i >= s.size()) throw Unsupported{};
    char c = s[i];
    if (c == '\'' || c == '"') {
      std::size_t used = 0;
      std::string_view v = parse_quoted(s.substr(i), used);
      i += used;
      YamlNode* n = doc_.make(Kind::kScalar, line);
      n->scalar = v;
      return n;
    }
    if (c == '*' && !is_key) {
      std::string_view name = take_name(s.substr(i + 1), ",[]{}");
      i += 1 + name.size();
      return resolve_alias(name);
    }
    if (std::string_view("[]{},!&*|>%@`#?").find(c) != std::string_view::npos) throw Unsupported{};
    if ((c == '-' || c == ':') && (i + 1 == s.size() || s[i + 1] == ' ')) throw Unsupported{};
    std::size_t start = i;
    while (i < s.size()) {
      char d = s[i];
      if (d == ',' || d == '[' || d == ']' || d == '{' || d == '}') break;
      if (d == '#' && s[i - 1] == ' ') throw Unsupported{};
      if (d == '?') throw Unsupported{};  // yaml-cpp rejects it inside flow collections
      if (d == ':' && (i + 1 == s.size() || s[i + 1] == ' ' || s[i + 1] == ',' || s[i + 1] == '}' ||
                       s[i + 1] == ']')) {
        if (!is_key) throw Unsupported{};
        break;
      }
      ++i;
    }
    // "a[b" is not ours, and neither is an empty entry such as "[a, , b]".
    if (i < s.size() && (s[i] == '[' || s[i] == '{')) throw Unsupported{};
    std::string_view v = s.substr(start, i - start);
    while (!v.empty() && v.back() == ' ') v.remove_suffix(1);
    if (v.empty()) throw Unsupported{};
    YamlNode* n = doc_.make(is_plain_null(v) ? Kind::kNull : Kind::kScalar, line);
    if (n->is_scalar()) n->scalar = v;
    return n;
  }

  // The value of a key (or sequence entry) whose inline part was empty: a nested block on the
  // next lines, an indentless sequence (PyYAML style, only for mapping values), or null.
  const YamlNode* parse_value_block(int parent_indent, bool mapping_value, int line) {
    if (has_line_) {
      const Line& next = line_;
      if (next.indent > parent_indent) return parse_collection_at(next.indent);
      if (mapping_value && next.indent == parent_indent && is_seq_entry(next.content)) {
        return parse_sequence(parent_indent);
      }
    }
    return doc_.make(Kind::kNull, line);
  }

  const YamlNode* parse_collection_at(int indent) {
    const Line& l = line_;
    if (l.indent != indent) throw Unsupported{};
    if (is_seq_entry(l.content)) return parse_sequence(indent);
    if (is_map_entry(l.content)) return parse_map(indent);
    throw Unsupported{};  // a scalar on a line of its own, or a multi-line scalar
  }

  // After an inline value on the current line: the next line may not be more indented (that
  // would be a continuation line of a multi-line scalar, or an error).
  void end_inline(int indent) {
    advance();
    if (has_line_ && line_.indent > indent) throw Unsupported{};
  }

  // "&name rest": records nothing yet, returns the name and leaves the rest in `s`.
  static std::string_view take_anchor(std::string_view& s) {
    std::string_view name = take_name(s.substr(1), "");
    if (!valid_anchor_name(name)) throw Unsupported{};
    s = skip_spaces(s.substr(1 + name.size()));
    if (!s.empty() && (s[0] == '*' || s[0] == '&')) throw Unsupported{};  // an anchored alias
    return name;
  }

  // yaml-cpp defines an anchor where it starts, we where its node ends. So: forget an earlier
  // node of the same name before the new one is read (an alias inside the node would refer to
  // the node itself, a cycle we leave to yaml-cpp), and let end_anchor keep a redefinition made
  // inside the node, which is the later one for yaml-cpp.
  struct Anchor {
    std::string_view name;
    std::uint64_t order;
  };
  Anchor begin_anchor(std::string_view& s) {
    const std::string_view name = take_anchor(s);
    anchors_.erase(name);
    return {name, anchor_order_++};
  }

  void end_anchor(const Anchor& a, const YamlNode* node) {
    auto [it, fresh] = anchors_.try_emplace(a.name, Defined{node, a.order});
    if (!fresh && it->second.order < a.order) it->second = Defined{node, a.order};
  }

  // yaml-cpp places an anchored block collection at its anchor, on the line before its content.
  static const YamlNode* at_anchor_line(const YamlNode* n, int line) {
    // Every node belongs to the document being built, so dropping the const is sound.
    if (!n->is_null()) const_cast<YamlNode*>(n)->line = line;
    return n;
  }

  const YamlNode* parse_sequence(int indent) {
    DepthGuard guard(depth_);
    YamlNode* seq = doc_.make(Kind::kSequence, line_.number);
    const std::size_t first = item_stack_.size();
    const bool streaming = std::exchange(stream_next_, false);
    if (streaming) streamed_ = true;
    while (has_line_) {
      if (streaming) {
        // One item, then offered: a taken item is freed at once, so the tree never holds
        // more than one of them.
        const YamlDoc::Mark before = doc_.mark();
        const std::uint64_t anchors_before = anchor_order_;
        const std::size_t index = item_stack_.size() - first;
        if (!parse_sequence_item(indent)) break;
        const YamlNode* item = item_stack_.back();
        if (anchor_order_ == anchors_before && sink_(item, index)) {
          doc_.rewind(before);
          item_stack_.back() = nullptr;
        }
        continue;
      }
      if (!parse_sequence_item(indent)) break;
    }
    end_items(seq, first);
    return seq;
  }

  // Reads the sequence entry on the current line onto item_stack_; false if the current line
  // is not an entry of this sequence.
  bool parse_sequence_item(int indent) {
    Line& l = line_;  // the current line: read its number before moving on
    const int number = l.number;
    if (l.indent < indent) return false;
    if (l.indent > indent) throw Unsupported{};
    if (!is_seq_entry(l.content)) return false;
    std::string_view rest = skip_spaces(l.content.substr(1));
    if (rest.empty() || rest[0] == '#') {
      advance();
      const YamlNode* item = parse_value_block(indent, false, number);
      item_stack_.push_back(item);
      return true;
    }
    if (rest[0] == '&') {
      const Anchor anchor = begin_anchor(rest);
      const YamlNode* item = nullptr;
      if (rest.empty() || rest[0] == '#') {
        advance();
        item = at_anchor_line(parse_value_block(indent, false, number), number);
      } else {
        if (is_seq_entry(rest) || is_map_entry(rest)) throw Unsupported{};
        item = parse_inline(rest, number);
        end_inline(indent);
      }
      end_anchor(anchor, item);
      item_stack_.push_back(item);
      return true;
    }
    if (is_seq_entry(rest) || is_map_entry(rest)) {
      // A compact nested collection ("- key: value"): reparse this line from the column where
      // the nested collection starts.
      l.indent += static_cast<int>(rest.data() - l.content.data());
      l.content = rest;
      const YamlNode* item = parse_collection_at(l.indent);
      item_stack_.push_back(item);
      return true;
    }
    const YamlNode* item = parse_inline(rest, number);
    item_stack_.push_back(item);
    end_inline(indent);
    return true;
  }

  const YamlNode* parse_map(int indent) {
    DepthGuard guard(depth_);
    YamlNode* map = doc_.make(Kind::kMap, line_.number);
    const std::size_t first = entry_stack_.size();
    stream_next_ = false;  // only a sequence is streamed
    while (has_line_) {
      const Line& l = line_;
      if (l.indent < indent) break;
      if (l.indent > indent || is_seq_entry(l.content)) throw Unsupported{};
      std::string_view key, rest;
      if (!split_key(l.content, key, rest)) throw Unsupported{};
      const int number = l.number;
      const YamlNode* value = nullptr;
      if (rest.empty() || rest[0] == '#') {
        advance();
        // The first "nodes" of the top-level mapping (the one yaml_get finds) is offered to
        // the sink item by item.
        stream_next_ = sink_ && !streamed_ && depth_ == 1 && key == "nodes";
        value = parse_value_block(indent, true, number);
        stream_next_ = false;
      } else if (rest[0] == '&') {
        const Anchor anchor = begin_anchor(rest);
        if (rest.empty() || rest[0] == '#') {
          advance();
          value = at_anchor_line(parse_value_block(indent, true, number), number);
        } else {
          value = parse_inline(rest, number);
          end_inline(indent);
        }
        end_anchor(anchor, value);
      } else {
        value = parse_inline(rest, number);
        end_inline(indent);
      }
      entry_stack_.emplace_back(key, value);
    }
    end_entries(map, first);
    return map;
  }

  // The children of the collection being read are on a stack shared by every level (a nested
  // collection takes its own off before its parent adds it): no vector per collection.
  void end_items(YamlNode* n, std::size_t first) {
    doc_.set_items(n, std::span(item_stack_).subspan(first));
    item_stack_.resize(first);
  }
  void end_entries(YamlNode* n, std::size_t first) {
    apply_merge(entry_stack_, first, merge_budget_);
    doc_.set_entries(n, std::span(entry_stack_).subspan(first));
    entry_stack_.resize(first);
  }

  YamlDoc& doc_;
  const ItemSink& sink_;
  bool stream_next_ = false;  // the next block sequence is the one to stream
  bool streamed_ = false;
  std::size_t merge_budget_;
  LineReader lines_;
  Line line_{};  // the current logical line, if has_line_
  bool has_line_ = false;
  std::vector<const YamlNode*> item_stack_;
  std::vector<Entry> entry_stack_;
  int depth_ = 0;
  struct Defined {
    const YamlNode* node;
    std::uint64_t order;
  };
  std::unordered_map<std::string_view, Defined> anchors_;
  std::uint64_t anchor_order_ = 0;
};

YamlNode* convert(const YAML::Node& n, YamlDoc& doc, int depth, std::size_t& budget,
                  std::size_t& merges) {
  if (depth > kMaxDepth)
    throw std::length_error("YAML nesting is too deep (or an alias refers to itself)");
  if (budget == 0) throw std::length_error("YAML aliases expand to too many nodes");
  --budget;
  const YAML::Mark mark = n.Mark();
  const int line = mark.line >= 0 ? mark.line + 1 : 0;
  switch (n.Type()) {
    case YAML::NodeType::Scalar: {
      YamlNode* out = doc.make(Kind::kScalar, line);
      out->scalar = doc.keep(n.Scalar());
      return out;
    }
    case YAML::NodeType::Sequence: {
      YamlNode* out = doc.make(Kind::kSequence, line);
      std::vector<const YamlNode*> items;
      items.reserve(n.size());
      for (const YAML::Node& item : n) {
        items.push_back(convert(item, doc, depth + 1, budget, merges));
      }
      doc.set_items(out, items);
      return out;
    }
    case YAML::NodeType::Map: {
      YamlNode* out = doc.make(Kind::kMap, line);
      std::vector<Entry> entries;
      for (const auto& kv : n) {
        // Complex (non-scalar) keys cannot name anything a map file uses; keep them unnamed.
        std::string_view key = kv.first.IsScalar() ? doc.keep(kv.first.Scalar()) : "";
        YamlNode* value = convert(kv.second, doc, depth + 1, budget, merges);
        // yaml-cpp marks an empty value where the next token starts; the key's line is the one
        // to name (and the one the fast reader gives).
        const int key_line = kv.first.Mark().line;
        if (value->is_null() && key_line >= 0) value->line = key_line + 1;
        entries.emplace_back(key, value);
      }
      apply_merge(entries, 0, merges);
      doc.set_entries(out, entries);
      return out;
    }
    default:
      return doc.make(Kind::kNull, line);
  }
}

}  // namespace

std::unique_ptr<YamlDoc> parse_yaml_fast(std::string_view text, const ItemSink& sink,
                                         const ReadProgress& progress) {
  auto doc = std::make_unique<YamlDoc>();
  try {
    FastParser parser(text, *doc, sink, progress);
    doc->set_root(parser.run());
  } catch (const Unsupported&) {
    return nullptr;
  }
  return doc;
}

std::unique_ptr<YamlDoc> parse_yaml_cpp(std::string_view text, std::size_t max_nodes) {
  auto doc = std::make_unique<YamlDoc>();
  YAML::Node root = YAML::Load(std::string(text));
  std::size_t budget = max_nodes;
  std::size_t merges = merge_budget(text.size());
  doc->set_root(convert(root, *doc, 0, budget, merges));
  return doc;
}

const YamlNode* yaml_get(const YamlNode* n, std::string_view key) {
  if (n == nullptr || !n->is_map()) return nullptr;
  for (const auto& [k, v] : n->entries()) {
    if (k == key) return v;
  }
  return nullptr;
}

}  // namespace mrpp::io::detail
