// Map loading times: the 743-node Clock House tmap2 (target: under 50 ms, file to built map) and
// the MovingAI warehouse grid.

#include <benchmark/benchmark.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "mrpp/io/movingai.hpp"
#include "mrpp/io/tmap2.hpp"

namespace {

std::filesystem::path map_file(const char* name) {
  return std::filesystem::path(MRPP_DATA_DIR) / "maps" / name;
}

std::string slurp(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

void BM_read_tmap2_clockhouse(benchmark::State& state) {
  const auto file = map_file("clockhouse_transportation_rowtagged.tmap2");
  for (auto _ : state) benchmark::DoNotOptimize(mrpp::io::read_tmap2(file));
}
BENCHMARK(BM_read_tmap2_clockhouse)->Unit(benchmark::kMillisecond);

// The same through yaml-cpp alone, for comparison.
void BM_read_tmap2_clockhouse_yaml_cpp(benchmark::State& state) {
  const auto file = map_file("clockhouse_transportation_rowtagged.tmap2");
  mrpp::io::Tmap2Options options;
  options.fast_reader = false;
  for (auto _ : state) benchmark::DoNotOptimize(mrpp::io::read_tmap2(file, options));
}
BENCHMARK(BM_read_tmap2_clockhouse_yaml_cpp)->Unit(benchmark::kMillisecond);

void BM_read_tmap2_riseholme(benchmark::State& state) {
  const auto file = map_file("riseholme.tmap2");
  for (auto _ : state) benchmark::DoNotOptimize(mrpp::io::read_tmap2(file));
}
BENCHMARK(BM_read_tmap2_riseholme)->Unit(benchmark::kMillisecond);

void BM_write_tmap2_clockhouse(benchmark::State& state) {
  const auto m = mrpp::io::read_tmap2(map_file("clockhouse_transportation_rowtagged.tmap2"));
  for (auto _ : state) {
    std::ostringstream out;
    mrpp::io::write_tmap2(m, out);
    benchmark::DoNotOptimize(out.str().size());
  }
}
BENCHMARK(BM_write_tmap2_clockhouse)->Unit(benchmark::kMillisecond);

void BM_read_movingai_warehouse(benchmark::State& state) {
  const auto file = map_file("warehouse-10-20-10-2-1.map");
  for (auto _ : state) benchmark::DoNotOptimize(mrpp::io::read_movingai_map(file));
}
BENCHMARK(BM_read_movingai_warehouse)->Unit(benchmark::kMillisecond);

// Parsing alone (text already in memory) for the warehouse grid, to separate it from the file
// read.
void BM_parse_movingai_warehouse(benchmark::State& state) {
  const std::string text = slurp(map_file("warehouse-10-20-10-2-1.map"));
  for (auto _ : state) {
    benchmark::DoNotOptimize(mrpp::io::parse_movingai_map(text, "warehouse-10-20-10-2-1.map"));
  }
}
BENCHMARK(BM_parse_movingai_warehouse)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
