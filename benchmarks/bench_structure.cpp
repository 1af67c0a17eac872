// Cost per coupled time step of the structure solvers on a uniform cantilever with a tip
// load, at 10, 100 and 1000 elements: modal Newmark (10 retained modes) and direct
// SUNDIALS IDA on the full system (Rayleigh damping b = 2e-4 in both). The modal
// analysis (dense generalized eigenproblem) is measured on its own.
#include <benchmark/benchmark.h>

#include <map>
#include <memory>

#include "partita/structure/direct.hpp"
#include "partita/structure/modal.hpp"

namespace {

using namespace partita::structure;

const LinearStructure& beam(int elements) {
  static std::map<int, LinearStructure> cache;
  auto it = cache.find(elements);
  if (it == cache.end()) {
    BeamProperties b;
    b.length = 0.762;
    b.elements = elements;
    b.EI = {{0.0}, {250.0}};
    b.GJ = {{0.0}, {120.0}};
    b.mass = {{0.0}, {1.9}};
    b.inertia = {{0.0}, {0.01}};
    b.offset = {{0.0}, {0.02}};
    it = cache.emplace(elements, build_beam(b)).first;
  }
  return it->second;
}

const ModalModel& modes(int elements) {
  static std::map<int, ModalModel> cache;
  auto it = cache.find(elements);
  if (it == cache.end()) {
    Damping d;
    d.rayleigh_stiffness = 2e-4;
    it = cache.emplace(elements, modal_analysis(beam(elements), 10, d)).first;
  }
  return it->second;
}

Eigen::VectorXd tip_load(const LinearStructure& s) {
  Eigen::VectorXd F = Eigen::VectorXd::Zero(6 * s.point_count());
  F(6 * s.tip_point + 2) = 1.0;
  return F;
}

void ModalAnalysis(benchmark::State& state) {
  const auto& s = beam(static_cast<int>(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(modal_analysis(s, 10, {}));
}
BENCHMARK(ModalAnalysis)->ArgName("elements")->Arg(10)->Arg(100)->Arg(1000)->Unit(benchmark::kMillisecond)->Iterations(1);

void ModalStep(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const auto& m = modes(n);
  const Eigen::VectorXd F = tip_load(beam(n));
  ModalIntegrator integ(m, {});
  integ.initialize(Eigen::VectorXd::Zero(10), Eigen::VectorXd::Zero(10), integ.modal_load(F));
  for (auto _ : state) {
    integ.step(integ.modal_load(F), 1e-3);  // project the loads, advance, map back
    benchmark::DoNotOptimize(integ.point_displacements());
  }
}
BENCHMARK(ModalStep)->ArgName("elements")->Arg(10)->Arg(100)->Arg(1000)->Unit(benchmark::kMicrosecond);

void DirectStep(benchmark::State& state) {
  const auto& s = beam(static_cast<int>(state.range(0)));
  DirectOptions o;
  o.rayleigh_stiffness = 2e-4;
  DirectIntegrator integ(s, o);
  const Eigen::VectorXd F = tip_load(s);
  integ.initialize(Eigen::VectorXd::Zero(s.dofs()), Eigen::VectorXd::Zero(s.dofs()), F, 0.0);
  long internal = 0, steps = 0;
  for (auto _ : state) {
    integ.step(F, 1e-3);
    benchmark::DoNotOptimize(integ.point_displacements());
    internal += integ.last_step_internal_steps();
    ++steps;
  }
  state.counters["ida_steps_per_step"] = static_cast<double>(internal) / static_cast<double>(steps);
}
BENCHMARK(DirectStep)->ArgName("elements")->Arg(10)->Arg(100)->Arg(1000)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
