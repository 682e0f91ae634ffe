#pragma once
// The limits every map reader enforces, so that loading a file costs time and memory bounded by
// the file's size, whatever it claims. docs/map-format.md lists them for users.

#include <cstddef>

namespace mrpp::map {

/// Node coordinates, metres, must lie within +-kMaxCoordinate. Projected farm coordinates (UTM
/// northings) stay below 1e7 m; past 1e9 m the crossing-edge grid would lose all precision.
inline constexpr double kMaxCoordinate = 1e9;

/// yaml-cpp expands aliases into copies: a document may make at most this many YAML nodes plus
/// one per byte of the file (a file without aliases makes fewer than one per byte).
inline constexpr std::size_t kYamlNodesBase = 100'000;

/// YAML merge keys (`<<: *base`) may add at most this many entries to mappings, plus
/// kMergeEntriesPerByte per byte of the file.
inline constexpr std::size_t kMergeEntriesBase = 1'000'000;
inline constexpr std::size_t kMergeEntriesPerByte = 4;

/// Restriction expressions: at most this many levels of parentheses and `not`.
inline constexpr int kMaxRestrictionDepth = 100;
/// A node's restriction is copied to every edge into it: the copies may add up to at most
/// kRestrictionBytesBase plus kRestrictionBytesPerInputByte per byte of the file.
inline constexpr std::size_t kRestrictionBytesBase = 1u << 20;
inline constexpr std::size_t kRestrictionBytesPerInputByte = 16;

/// Pairs of crossing edge segments: at most kCrossingPairsPerSegment per segment on average,
/// plus kCrossingPairsBase. Farm maps have far fewer (Clock House: 0.03 per segment); more means
/// several maps stacked on top of each other, which no planner could use.
inline constexpr std::size_t kCrossingPairsPerSegment = 16;
inline constexpr std::size_t kCrossingPairsBase = 100'000;

/// MovingAI grids: at most this many cells (1024 x 1024; the largest MAPF benchmark grids have
/// under a million). A cell costs about 2 KB once built into a map.
inline constexpr std::size_t kMaxGridCells = 1u << 20;

}  // namespace mrpp::map
