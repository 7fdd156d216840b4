// SPDX-License-Identifier: MIT
// Field evaluation throughput: batch, point, interval and gradient modes on the built-in samples.
#include <benchmark/benchmark.h>

#include <random>

#include "frep/field.hpp"
#include "frep/parts/samples.hpp"

namespace {

using namespace frep;

struct Points {
  std::vector<double> x, y, z;
};

Points random_points(const Box3& b, std::size_t n) {
  std::mt19937 gen(7);
  std::uniform_real_distribution<double> u(0, 1);
  Points p{std::vector<double>(n), std::vector<double>(n), std::vector<double>(n)};
  for (std::size_t i = 0; i < n; ++i) {
    p.x[i] = b.lo.x() + u(gen) * b.size().x();
    p.y[i] = b.lo.y() + u(gen) * b.size().y();
    p.z[i] = b.lo.z() + u(gen) * b.size().z();
  }
  return p;
}

std::shared_ptr<const field::Tape> sample_tape(const char* name) {
  return field::compile(parts::find_sample(name)->build());
}

void batch(benchmark::State& state, const char* name) {
  const auto tape = sample_tape(name);
  field::BatchEvaluator ev(tape);
  const std::size_t n = 1 << 16;
  const Points p = random_points(tape->bounds, n);
  std::vector<double> out(n);
  for (auto _ : state) {
    ev.eval(p.x, p.y, p.z, out);
    benchmark::DoNotOptimize(out.data());
  }
  state.SetItemsProcessed(std::int64_t(state.iterations() * n));
  state.counters["instructions"] = double(tape->size());
}

void interval(benchmark::State& state, const char* name) {
  const auto tape = sample_tape(name);
  field::IntervalEvaluator ev(tape);
  const Box3 b = tape->bounds;
  const Vec3 cell = b.size() / 16;
  std::size_t i = 0;
  for (auto _ : state) {
    const Vec3 lo =
        b.lo + cell.cwiseProduct(Vec3(double(i % 16), double(i / 16 % 16), double(i / 256 % 16)));
    benchmark::DoNotOptimize(ev.eval({lo, lo + cell}));
    ++i;
  }
  state.SetItemsProcessed(std::int64_t(state.iterations()));
}

void gradient(benchmark::State& state, const char* name) {
  const auto tape = sample_tape(name);
  field::GradientEvaluator ev(tape);
  const Points p = random_points(tape->bounds, 4096);
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(ev.eval(Vec3(p.x[i], p.y[i], p.z[i])));
    i = (i + 1) % 4096;
  }
  state.SetItemsProcessed(std::int64_t(state.iterations()));
}

}  // namespace

BENCHMARK_CAPTURE(batch, rivet, "rivet");
BENCHMARK_CAPTURE(batch, ball_bearing, "ball_bearing");
BENCHMARK_CAPTURE(batch, spring, "spring");
BENCHMARK_CAPTURE(interval, rivet, "rivet");
BENCHMARK_CAPTURE(interval, ball_bearing, "ball_bearing");
BENCHMARK_CAPTURE(gradient, rivet, "rivet");
BENCHMARK_CAPTURE(gradient, ball_bearing, "ball_bearing");

BENCHMARK_MAIN();
