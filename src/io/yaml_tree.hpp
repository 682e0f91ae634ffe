#pragma once
// A small read-only YAML tree for the map readers, with two producers:
//  - parse_yaml_fast: a fast reader for the block-style YAML that PyYAML (and so the LCAS tools)
//    and write_tmap2 produce. yaml-cpp needs ~170 ms for the 1.3 MB Clock House map; this needs a
//    small fraction of that. It gives up (returns nullptr) on anything outside that subset or
//    malformed, and the caller then uses
//  - parse_yaml_cpp: yaml-cpp, which reads all of YAML and reports malformed text with its line.
// Both give the same tree for any text the fast reader accepts (tests check this on real maps).

#include <cstdint>
#include <deque>
#include <memory>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace mrpp::io::detail {

struct YamlNode {
  enum class Kind : std::uint8_t { kNull, kScalar, kSequence, kMap };
  Kind kind = Kind::kNull;
  int line = 0;                        ///< 1-based line where the node starts; 0 if unknown
  std::string_view scalar;             ///< text of a kScalar (quotes and escapes removed)
  std::vector<const YamlNode*> items;  ///< kSequence
  std::vector<std::pair<std::string_view, const YamlNode*>> entries;  ///< kMap, in file order

  bool is_null() const { return kind == Kind::kNull; }
  bool is_scalar() const { return kind == Kind::kScalar; }
  bool is_sequence() const { return kind == Kind::kSequence; }
  bool is_map() const { return kind == Kind::kMap; }
};

/// Owns the nodes and the decoded strings. Scalars of a fast-parsed document may also point into
/// the source text, which must outlive the document.
class YamlDoc {
 public:
  const YamlNode* root() const { return root_; }
  void set_root(const YamlNode* r) { root_ = r; }
  YamlNode* make(YamlNode::Kind kind, int line);
  std::string_view keep(std::string s);

 private:
  // deques: growing them never moves the elements, so the pointers above stay valid.
  std::deque<YamlNode> nodes_;
  std::deque<std::string> strings_;
  const YamlNode* root_ = nullptr;
};

/// Fast reader for block-style YAML (see above). Returns nullptr when the text is outside the
/// supported subset or is malformed. Throws std::length_error when merge keys expand past their
/// budget (map/limits.hpp); never throws otherwise.
std::unique_ptr<YamlDoc> parse_yaml_fast(std::string_view text);

/// Reads any YAML with yaml-cpp. Throws YAML::Exception (with its mark) on malformed text, and
/// std::length_error if aliases expand to more than `max_nodes` nodes: the cap bounds the memory
/// a "billion laughs" file can take (the Clock House map makes about 61 000).
std::unique_ptr<YamlDoc> parse_yaml_cpp(std::string_view text, std::size_t max_nodes = 5'000'000);

/// The value of `key` in map `n` (the first entry with that key); nullptr if `n` is not a map or
/// has no such key. Merge keys (`<<: *anchor`) have been applied by both readers: a mapping holds
/// the entries its bases give it.
const YamlNode* yaml_get(const YamlNode* n, std::string_view key);

}  // namespace mrpp::io::detail
