// Mapping set-up and per-call cost against CFD surface size (two patches, 10^3 .. 10^6
// points in all) for the seed's beam transfer (60 x 40 QUAD4 grid per patch, 11 beam
// nodes) and the point mappings (121 structural points on a plate).
#include <benchmark/benchmark.h>

#include <cmath>

#include "partita/interface/beam_transfer.hpp"
#include "partita/interface/rbf_mapping.hpp"

namespace {

using namespace partita::interface;

std::vector<Patch> wing(long total_points) {
  const int n = static_cast<int>(std::sqrt(static_cast<double>(total_points) / 2.0));
  std::vector<Patch> out;
  for (double side : {1.0, -1.0}) {
    Patch p{side > 0 ? "upper" : "lower", n, n, {}};
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const double eta = static_cast<double>(j) / (n - 1), xi = static_cast<double>(i) / (n - 1);
        const double c = 0.5 - 0.1 * eta;
        p.points.emplace_back(0.04 * eta + c * xi, eta, side * 0.01 * c * std::sin(M_PI * xi));
      }
    out.push_back(p);
  }
  return out;
}

BeamAxis axis() {
  BeamAxis a;
  a.root = {0.2, 0, 0};
  for (int k = 0; k <= 10; ++k) a.stations.push_back(0.1 * k);
  return a;
}

void BeamSetup(benchmark::State& state) {
  const auto patches = wing(state.range(0));
  for (auto _ : state) BeamTransfer t(patches, {Side::Upper, Side::Lower}, axis(), {});
  state.counters["points"] = static_cast<double>(2 * patches[0].points.size());
}

void BeamCall(benchmark::State& state) {
  const auto patches = wing(state.range(0));
  BeamTransfer t(patches, {Side::Upper, Side::Lower}, axis(), {});
  std::vector<Eigen::VectorXd> p{Eigen::VectorXd::Random(patches[0].ni * patches[0].nj),
                                 Eigen::VectorXd::Random(patches[1].ni * patches[1].nj)};
  Eigen::VectorXd u = Eigen::VectorXd::Random(66);
  for (auto _ : state) {
    benchmark::DoNotOptimize(t.loads(p));
    benchmark::DoNotOptimize(t.displacements(u));
  }
  state.counters["points"] = static_cast<double>(2 * patches[0].points.size());
}

std::vector<Eigen::Vector3d> plate() {
  std::vector<Eigen::Vector3d> xs;
  for (int i = 0; i < 11; ++i)
    for (int j = 0; j < 11; ++j) xs.emplace_back(0.5 * i / 10, 1.0 * j / 10, 0.0);
  return xs;
}

std::vector<Eigen::Vector3d> all_points(const std::vector<Patch>& patches) {
  std::vector<Eigen::Vector3d> xa;
  for (const auto& p : patches) xa.insert(xa.end(), p.points.begin(), p.points.end());
  return xa;
}

void RbfSetup(benchmark::State& state) {
  const auto xa = all_points(wing(state.range(0)));
  const auto kernel = static_cast<Kernel>(state.range(1));
  for (auto _ : state) PointMapping m(plate(), xa, kernel, 0.3);
  state.counters["points"] = static_cast<double>(xa.size());
}

void RbfCall(benchmark::State& state) {
  const auto xa = all_points(wing(state.range(0)));
  const PointMapping m(plate(), xa, static_cast<Kernel>(state.range(1)), 0.3);
  const Eigen::VectorXd us = Eigen::VectorXd::Random(3 * 121), fa = Eigen::VectorXd::Random(3 * static_cast<long>(xa.size()));
  for (auto _ : state) {
    benchmark::DoNotOptimize(m.displacements(us));
    benchmark::DoNotOptimize(m.loads(fa));
  }
  state.counters["points"] = static_cast<double>(xa.size());
}

BENCHMARK(BeamSetup)->ArgName("points")->Arg(1000)->Arg(10000)->Arg(100000)->Arg(1000000)->Unit(benchmark::kMillisecond);
BENCHMARK(BeamCall)->ArgName("points")->Arg(1000)->Arg(10000)->Arg(100000)->Arg(1000000)->Unit(benchmark::kMillisecond);
// kernel: 0 nearest neighbour, 1 thin-plate spline, 2 Wendland C2
BENCHMARK(RbfSetup)->ArgNames({"points", "kernel"})->ArgsProduct({{1000, 10000, 100000, 1000000}, {0, 1, 2}})
    ->Unit(benchmark::kMillisecond);
BENCHMARK(RbfCall)->ArgNames({"points", "kernel"})->ArgsProduct({{1000, 10000, 100000, 1000000}, {0, 1, 2}})
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
