// bench_io: parse throughput of the model readers on the largest public benchmark files
// (shared/benchmarks, skipped when absent), and the writer for comparison.
//   bench_io
// Reports bytes/s (MB/s of file text) per file; reading the file from disk is not timed.
#include <dtplan/io/cassandra.hpp>
#include <dtplan/io/detail_text.hpp>
#include <dtplan/io/pomdpx.hpp>

#include <benchmark/benchmark.h>

#include <filesystem>
#include <sstream>
#include <string>

namespace {

std::string benchmark_text(const std::string& relative) {
  const std::filesystem::path dir = DTPLAN_BENCHMARK_DATA;
  const auto path = dir / relative;
  if (dir.empty() || !std::filesystem::exists(path)) return {};
  return dtplan::io_detail::read_whole_file(path);
}

void parse_cassandra_file(benchmark::State& state, const std::string& relative) {
  const std::string text = benchmark_text(relative);
  if (text.empty()) {
    state.SkipWithError("benchmark file absent");
    return;
  }
  std::size_t nnz = 0;
  for (auto _ : state) {
    auto m = dtplan::parse_cassandra(text, relative);
    nnz = std::visit([](const auto& x) { return x.num_transitions(); }, m.model);
    benchmark::DoNotOptimize(nnz);
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * text.size()));
  state.counters["MB"] = static_cast<double>(text.size()) / 1e6;
  state.counters["T_nnz"] = static_cast<double>(nnz);
}

void parse_pomdpx_file(benchmark::State& state, const std::string& relative) {
  const std::string text = benchmark_text(relative);
  if (text.empty()) {
    state.SkipWithError("benchmark file absent");
    return;
  }
  for (auto _ : state) {
    auto m = dtplan::parse_pomdpx(text, relative);
    benchmark::DoNotOptimize(m.num_transitions());
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * text.size()));
  state.counters["MB"] = static_cast<double>(text.size()) / 1e6;
}

/// Baseline measured in the same run: one pass over the text counting lines (memory bandwidth bound).
void count_lines(benchmark::State& state, const std::string& relative) {
  const std::string text = benchmark_text(relative);
  if (text.empty()) {
    state.SkipWithError("benchmark file absent");
    return;
  }
  for (auto _ : state) {
    std::size_t lines = 0;
    for (char c : text) lines += c == '\n';
    benchmark::DoNotOptimize(lines);
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * text.size()));
}

void write_cassandra_file(benchmark::State& state, const std::string& relative) {
  const std::string text = benchmark_text(relative);
  if (text.empty()) {
    state.SkipWithError("benchmark file absent");
    return;
  }
  const auto m = std::get<dtplan::sparse_pomdp>(dtplan::parse_cassandra(text, relative).model);
  std::size_t bytes = 0;
  for (auto _ : state) {
    std::ostringstream out;
    dtplan::write_pomdp(m, out);
    bytes = out.str().size();
    benchmark::DoNotOptimize(bytes);
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * bytes));
}

const char* rocksample78 = "pomdp/rocksample-zmdp/RockSample_7_8.pomdp";
const char* fourth = "pomdp/pomdpfiles-jl/fourth.POMDP";
const char* aloha30 = "pomdp/pomdpfiles-jl/aloha.30.POMDP";

BENCHMARK_CAPTURE(count_lines, RockSample_7_8, rocksample78)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(parse_cassandra_file, RockSample_7_8, rocksample78)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(parse_cassandra_file, fourth, fourth)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(parse_cassandra_file, aloha_30, aloha30)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(parse_pomdpx_file, RockSample_7_8, "pomdp/sarsop-pomdpx/RockSample_7_8.pomdpx")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(parse_pomdpx_file, TagAvoid, "pomdp/sarsop-pomdpx/TagAvoid.pomdpx")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(write_cassandra_file, RockSample_7_8, rocksample78)->Unit(benchmark::kMillisecond);

}  // namespace
