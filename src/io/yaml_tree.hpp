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
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "io/text_file.hpp"

namespace mrpp::io::detail {

struct YamlNode {
  enum class Kind : std::uint8_t { kNull, kScalar, kSequence, kMap };
  using Entry = std::pair<std::string_view, const YamlNode*>;
  Kind kind = Kind::kNull;
  int line = 0;             ///< 1-based line where the node starts; 0 if unknown
  std::uint32_t count = 0;  ///< number of items or entries
  std::string_view scalar;  ///< text of a kScalar (quotes and escapes removed)
  // The items (kSequence) or entries (kMap, in file order), held by the document. One pointer
  // and a count rather than two vectors: a map file has about one node per line, so the node's
  // size is a large part of the reader's peak memory (40 bytes here against 72).
  const void* children = nullptr;

  std::span<const YamlNode* const> items() const {
    if (kind != Kind::kSequence) return {};
    return {static_cast<const YamlNode* const*>(children), count};
  }
  std::span<const Entry> entries() const {
    if (kind != Kind::kMap) return {};
    return {static_cast<const Entry*>(children), count};
  }

  bool is_null() const { return kind == Kind::kNull; }
  bool is_scalar() const { return kind == Kind::kScalar; }
  bool is_sequence() const { return kind == Kind::kSequence; }
  bool is_map() const { return kind == Kind::kMap; }
};

/// Owns the nodes, their children lists and the decoded strings. Scalars of a fast-parsed
/// document may also point into the source text, which must outlive the document.
class YamlDoc {
 public:
  const YamlNode* root() const { return root_; }
  void set_root(const YamlNode* r) { root_ = r; }
  YamlNode* make(YamlNode::Kind kind, int line);
  std::string_view keep(std::string s);
  /// Gives sequence `n` the items `items` (copied into the document).
  void set_items(YamlNode* n, std::span<const YamlNode* const> items);
  /// Gives map `n` the entries `entries` (copied into the document).
  void set_entries(YamlNode* n, std::span<const YamlNode::Entry> entries);

  /// Everything made so far; rewind() frees what was made after it (nodes, lists, strings).
  struct Mark {
    std::size_t nodes, strings, item_blocks, item_used, entry_blocks, entry_used;
  };
  Mark mark() const;
  void rewind(const Mark& m);

 private:
  /// Children lists packed end to end in blocks that never move (no slack per list, no
  /// allocation per list).
  template <class T>
  class Arena {
   public:
    const T* copy(std::span<const T> from);
    std::size_t blocks() const { return blocks_.size(); }
    std::size_t used() const { return used_; }
    void rewind(std::size_t blocks, std::size_t used);

   private:
    std::vector<std::unique_ptr<T[]>> blocks_;
    std::vector<std::size_t> capacities_;
    std::size_t used_ = 0, capacity_ = 0;
  };
  // deques: growing them never moves the elements, so the pointers above stay valid.
  std::deque<YamlNode> nodes_;
  std::deque<std::string> strings_;
  Arena<const YamlNode*> items_;
  Arena<YamlNode::Entry> entries_;
  const YamlNode* root_ = nullptr;
};

/// Called by the fast reader with each item of the top-level "nodes" block sequence as soon as
/// the item is read, and its position. Returning true takes the item: the reader then frees it
/// and leaves a nullptr in its place (the caller has read out what it needs). Items that define
/// an anchor are never offered (a later alias may refer to them).
using ItemSink = std::function<bool(const YamlNode* item, std::size_t index)>;

/// Fast reader for block-style YAML (see above). Returns nullptr when the text is outside the
/// supported subset or is malformed. Throws std::length_error when merge keys expand past their
/// budget (map/limits.hpp), and what `sink` throws; never throws otherwise. `progress` is told
/// how far each of its two passes through the text has come, about every megabyte.
std::unique_ptr<YamlDoc> parse_yaml_fast(std::string_view text, const ItemSink& sink = {},
                                         const ReadProgress& progress = {});

/// Reads any YAML with yaml-cpp. Throws YAML::Exception (with its mark) on malformed text, and
/// std::length_error if aliases expand to more than `max_nodes` nodes: the cap bounds the memory
/// a "billion laughs" file can take (the Clock House map makes about 61 000).
std::unique_ptr<YamlDoc> parse_yaml_cpp(std::string_view text, std::size_t max_nodes = 5'000'000);

/// The value of `key` in map `n` (the first entry with that key); nullptr if `n` is not a map or
/// has no such key. Merge keys (`<<: *anchor`) have been applied by both readers: a mapping holds
/// the entries its bases give it.
const YamlNode* yaml_get(const YamlNode* n, std::string_view key);

}  // namespace mrpp::io::detail
