// Loading a tmap2 costs time and memory in proportion to the file's size, whatever the file
// claims (docs/map-format.md, "Limits"). For each file: wall time per byte (time/B, "9.5n" = 9.5
// ns), the peak of heap memory in use while loading per byte of file (peak_B/B), and the same for
// the hostile files of the review, which must be refused as fast.
//
//   build/bench_load --benchmark_min_time=0.2
//
// BM_load_file/<farm>: the generated farms again, read from a file (read_tmap2) instead of from
// text in memory (parse_tmap2).
//
// Files: the two real maps, generated polytunnel farms of 1 to 64 tunnels (so a size ladder:
// the ns/B of a linear loader stays flat), and the bombs: a deeply nested restriction, merge keys
// doubling over 40 levels, 40 stacked copies of one row, 120 copies of the default farm (98 MB).

#include <benchmark/benchmark.h>
#include <fmt/format.h>

#include <atomic>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <new>
#include <sstream>
#include <string>

#include "mrpp/core/error.hpp"
#include "mrpp/io/tmap2.hpp"
#include "mrpp/map/default_map.hpp"
#include "mrpp/map/polytunnel.hpp"
#include "support/hostile_maps.hpp"

// ---- heap accounting: bytes in use now and the peak since reset ------------------------------
namespace {
std::atomic<std::size_t> g_in_use{0}, g_peak{0};
void note_alloc(std::size_t n) {
  const std::size_t now = g_in_use.fetch_add(n) + n;
  std::size_t peak = g_peak.load();
  while (now > peak && !g_peak.compare_exchange_weak(peak, now)) {
  }
}
}  // namespace

// Each block carries its size in front, so delete can count it.
void* operator new(std::size_t n) {
  auto* p = static_cast<std::size_t*>(std::malloc(n + sizeof(std::max_align_t)));
  if (p == nullptr) throw std::bad_alloc();
  *p = n;
  note_alloc(n);
  return reinterpret_cast<char*>(p) + sizeof(std::max_align_t);
}
void operator delete(void* q) noexcept {
  if (q == nullptr) return;
  auto* p = reinterpret_cast<std::size_t*>(static_cast<char*>(q) - sizeof(std::max_align_t));
  g_in_use.fetch_sub(*p);
  std::free(p);
}
void operator delete(void* q, std::size_t) noexcept {
  operator delete(q);
}

namespace {

std::string slurp(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

std::string farm_text(std::size_t tunnels) {
  mrpp::map::PolytunnelParams p = mrpp::map::default_polytunnel_params();
  p.tunnels = tunnels;
  std::ostringstream out;
  mrpp::io::write_tmap2(mrpp::map::generate_polytunnel(p), out);
  return out.str();
}

/// Copies of the default farm's text with renamed nodes, all at the same place.
std::string stacked_farms(int copies) {
  std::ostringstream out;
  mrpp::io::write_tmap2(*mrpp::map::default_map(), out);
  const std::string one = out.str();
  const std::size_t nodes_at = one.find("nodes:\n") + 7, tail_at = one.find("\npointset:");
  const std::string body = one.substr(nodes_at, tail_at - nodes_at);
  std::string text = "nodes:\n";
  for (int k = 0; k < copies; ++k) {
    std::string b = body;
    // Node names are quoted 'x'; prefix every quoted name with the copy number.
    for (std::size_t at = 0; (at = b.find("'t", at)) != std::string::npos; at += 4) {
      b.insert(at + 1, fmt::format("c{}-", k));
    }
    text += b + "\n";
  }
  return text;
}

// Bytes per second, file size, seconds per byte and peak heap per byte of one benchmark.
void report_load(benchmark::State& state, std::size_t text_bytes, std::size_t peak) {
  const double bytes = static_cast<double>(text_bytes);
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * text_bytes));
  state.counters["file_MB"] = bytes / 1e6;
  // Seconds of wall time per byte of file (printed as e.g. "9.5n": 9.5 ns per byte).
  state.counters["time/B"] = benchmark::Counter(
      bytes, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  state.counters["peak_B/B"] = static_cast<double>(peak) / bytes;
}

void load(benchmark::State& state, const std::string& text, bool expect_refusal) {
  std::size_t peak = 0;
  for (auto _ : state) {
    const std::size_t base = g_in_use.load();
    g_peak.store(base);
    try {
      benchmark::DoNotOptimize(mrpp::io::parse_tmap2(text, "bench.tmap2"));
      if (expect_refusal) state.SkipWithError("a bomb was accepted");
    } catch (const mrpp::MapError&) {
      if (!expect_refusal) state.SkipWithError("a map was refused");
    }
    peak = std::max(peak, g_peak.load() - base);
  }
  report_load(state, text.size(), peak);
}

// The same text read from a file (read_tmap2: the file is mapped and each pass gives back the
// pages behind it). peak_B/B counts the heap only; the file's pages are not heap, and the peak
// resident memory of a whole load is measured with /usr/bin/time (docs/map-format.md).
void load_file(benchmark::State& state, const std::string& name, const std::string& text) {
  const std::filesystem::path file =
      std::filesystem::temp_directory_path() / fmt::format("mrpp_bench_load_{}.tmap2", name);
  {
    std::ofstream out(file, std::ios::binary);
    out << text;
  }
  std::size_t peak = 0;
  for (auto _ : state) {
    const std::size_t base = g_in_use.load();
    g_peak.store(base);
    try {
      benchmark::DoNotOptimize(mrpp::io::read_tmap2(file));
    } catch (const mrpp::MapError&) {
      state.SkipWithError("a map was refused");
    }
    peak = std::max(peak, g_peak.load() - base);
  }
  std::filesystem::remove(file);
  report_load(state, text.size(), peak);
}

void register_all() {
  const std::filesystem::path maps = std::filesystem::path(MRPP_DATA_DIR) / "maps";
  struct File {
    std::string name, text;
    bool bomb;
  };
  static std::vector<File> files;
  files.push_back({"riseholme", slurp(maps / "riseholme.tmap2"), false});
  files.push_back({"clockhouse", slurp(maps / "clockhouse_transportation_rowtagged.tmap2"), false});
  for (std::size_t t : {1, 4, 16, 64})
    files.push_back({fmt::format("farm_{}_tunnels", t), farm_text(t), false});
  files.push_back({"bomb_nested_restriction", mrpp::test::nested_restriction_map(200'000), true});
  files.push_back(
      {"bomb_merge_chain_40", mrpp::test::merge_chain_map(40), false});  // loads: memoised, tiny
  files.push_back({"bomb_stacked_rows_40", mrpp::test::stacked_rows_map(40, 200), true});
  files.push_back({"bomb_stacked_farms_120", stacked_farms(120), true});
  for (const File& f : files) {
    benchmark::RegisterBenchmark(("BM_load/" + f.name).c_str(), [&f](benchmark::State& s) {
      load(s, f.text, f.bomb);
    })->Unit(benchmark::kMillisecond);
  }
  for (const File& f : files) {
    if (f.bomb || f.name.rfind("farm_", 0) != 0) continue;
    benchmark::RegisterBenchmark(("BM_load_file/" + f.name).c_str(), [&f](benchmark::State& s) {
      load_file(s, f.name, f.text);
    })->Unit(benchmark::kMillisecond);
  }
}

}  // namespace

int main(int argc, char** argv) {
  register_all();
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
