// Google Benchmark programs for apogee (docs/dev/performance.md).
//   scripts/bench            # builds with -DAPOGEE_BUILD_BENCH=ON and runs everything
#include <benchmark/benchmark.h>

#include <array>
#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

#include "apogee/case/dispersion.hpp"
#include "apogee/case/general_optimum.hpp"
#include "apogee/core/vector_math.hpp"
#include "apogee/io/report.hpp"
#include "apogee/io/spec.hpp"
#include "apogee/io/sweep.hpp"
#include "apogee/paper/constant_flow.hpp"
#include "apogee/paper/implicit_scheme.hpp"
#include "apogee/solvers/motor_flight.hpp"
#include "apogee/solvers/plane_flight.hpp"

namespace {

apogee::CaseSpec paper_case(double mass_ratio) {
  return apogee::Spec::paper_default({fmt::format("vehicle.mass_ratio={}", mass_ratio)}).at(0).spec;
}

// One case's optimisation: both strategies, both methods, error estimates (what `optimize` does).
void BM_OptimizeCase(benchmark::State& state) {
  const apogee::CaseSpec spec = paper_case(static_cast<double>(state.range(0)));
  for (auto _ : state) {
    benchmark::DoNotOptimize(apogee::solve_case(spec));
  }
}
BENCHMARK(BM_OptimizeCase)->Arg(4)->Arg(6)->Arg(8)->Unit(benchmark::kMicrosecond);

apogee::CaseSpec us1976_case(double mass_ratio, const char* strategy_free = nullptr) {
  std::vector<std::string> sets = {fmt::format("vehicle.mass_ratio={}", mass_ratio)};
  if (strategy_free)
    sets.emplace_back(strategy_free);
  return apogee::Spec::from_file(APOGEE_SOURCE_DIR "/configs/us1976.json", sets).at(0).spec;
}

// One case in U.S. 1976 air with inverse-square gravity, all three strategies (the real-air
// counterpart of BM_OptimizeCase; bench/peer_scipy_us1976.py is the peer).
void BM_OptimizeCaseUs1976(benchmark::State& state) {
  const apogee::CaseSpec spec = us1976_case(static_cast<double>(state.range(0)));
  for (auto _ : state) {
    benchmark::DoNotOptimize(apogee::solve_case(spec));
  }
}
BENCHMARK(BM_OptimizeCaseUs1976)->Arg(4)->Arg(6)->Arg(8)->Unit(benchmark::kMillisecond);

// The Cd(Mach) table of tests/regression/cd_mach_nozzle (with a nozzle, launched at 1500 m,
// r = 4), all three strategies: the optimal program across the table's kinks (a jump and a Mach
// hold, docs/theory/goddard.md "Cd(Mach) tables") and the direct method beside it as its check.
void BM_OptimizeCaseCdMach(benchmark::State& state) {
  const apogee::CaseSpec spec =
      apogee::Spec::from_file(APOGEE_SOURCE_DIR "/tests/regression/cd_mach_nozzle/spec.json", {})
          .at(0)
          .spec;
  for (auto _ : state) {
    benchmark::DoNotOptimize(apogee::solve_case(spec));
  }
}
BENCHMARK(BM_OptimizeCaseCdMach)->Unit(benchmark::kMillisecond);

// Each strategy alone in U.S. 1976 air (r = 6): where the case's time goes.
void BM_StrategyUs1976(benchmark::State& state) {
  const apogee::CaseSpec spec =
      us1976_case(6, state.range(1) ? "engine.max_thrust_to_weight=3" : nullptr);
  const apogee::StrategySet only =
      apogee::StrategySet::of({state.range(0) == 0   ? apogee::Strategy::kConstantQ
                               : state.range(0) == 1 ? apogee::Strategy::kConstantMdot
                                                     : apogee::Strategy::kOptimal});
  for (auto _ : state) {
    benchmark::DoNotOptimize(apogee::solve_case(spec, {}, only));
  }
}
BENCHMARK(BM_StrategyUs1976)
    ->ArgNames({"strategy", "bounded"})
    ->ArgsProduct({{0, 1, 2}, {0}})
    ->Args({2, 1})
    ->Unit(benchmark::kMillisecond);

void BM_ConstantQ(benchmark::State& state) {
  const apogee::CaseSpec spec = paper_case(4);
  const apogee::PaperModel model = spec.paper_model();
  for (auto _ : state) {
    benchmark::DoNotOptimize(apogee::optimize_constant_q(model, spec.solver));
  }
}
BENCHMARK(BM_ConstantQ)->Unit(benchmark::kMicrosecond);

void BM_ConstantFlow(benchmark::State& state) {
  const apogee::CaseSpec spec = paper_case(4);
  const apogee::PaperModel model = spec.paper_model();
  for (auto _ : state) {
    benchmark::DoNotOptimize(apogee::optimize_constant_flow(model, spec.solver));
  }
}
BENCHMARK(BM_ConstantFlow)->Unit(benchmark::kMicrosecond);

// Cost against the intervals N of the implicit scheme (expect linear).
void BM_OptimizeCaseIntervals(benchmark::State& state) {
  apogee::CaseSpec spec = paper_case(4);
  spec.solver.intervals = static_cast<int>(state.range(0));
  for (auto _ : state) {
    benchmark::DoNotOptimize(apogee::solve_case(spec));
  }
  state.SetComplexityN(state.range(0));
}
BENCHMARK(BM_OptimizeCaseIntervals)
    ->RangeMultiplier(4)
    ->Range(100, 25600)
    ->Complexity(benchmark::oN)
    ->Unit(benchmark::kMicrosecond);

// One implicit-scheme trajectory (the inner loop of the constant-flow search).
void BM_ImplicitTrajectory(benchmark::State& state) {
  const apogee::PaperModel model = paper_case(4).paper_model();
  const apogee::ConstantFlowProgram program(model, 6.2);
  const int n = static_cast<int>(state.range(0));
  for (auto _ : state) {
    benchmark::DoNotOptimize(apogee::integrate_implicit(model, program, n));
  }
  state.SetComplexityN(state.range(0));
}
BENCHMARK(BM_ImplicitTrajectory)
    ->RangeMultiplier(10)
    ->Range(100, 100000)
    ->Complexity(benchmark::oN);

// exp and log of a quadrature's 20 node values: exp_each and log_each (libmvec where the build
// has it, core/vector_math.hpp) beside std::exp and std::log one by one.
std::array<double, 20> node_arguments(double lo, double hi) {
  std::array<double, 20> x{};
  for (std::size_t i = 0; i < x.size(); ++i)
    x[i] = lo + (hi - lo) * static_cast<double>(i) / 19.0;
  return x;
}
template <bool kEach, bool kExp>
void BM_NodeFunctions(benchmark::State& state) {
  const std::array<double, 20> x = kExp ? node_arguments(-30.0, 0.0) : node_arguments(0.5, 40.0);
  std::array<double, 20> y{};
  for (auto _ : state) {
    benchmark::DoNotOptimize(x.data());
    if constexpr (kEach) {
      kExp ? apogee::exp_each(x.data(), y.data(), x.size())
           : apogee::log_each(x.data(), y.data(), x.size());
    } else {
      for (std::size_t i = 0; i < x.size(); ++i)
        y[i] = kExp ? std::exp(x[i]) : std::log(x[i]);
    }
    benchmark::DoNotOptimize(y.data());
    benchmark::ClobberMemory();
  }
  state.SetLabel(apogee::vector_math_uses_libmvec() ? "libmvec" : "scalar");
}
BENCHMARK(BM_NodeFunctions<true, true>)->Name("BM_ExpEach");
BENCHMARK(BM_NodeFunctions<false, true>)->Name("BM_ExpOneByOne");
BENCHMARK(BM_NodeFunctions<true, false>)->Name("BM_LogEach");
BENCHMARK(BM_NodeFunctions<false, false>)->Name("BM_LogOneByOne");

// A sweep through the same path as `apogee optimize --format csv` (spec expansion, threads,
// ordered emission), against its size (expect linear; the memory is one block).
void BM_Sweep(benchmark::State& state) {
  const auto cases = static_cast<double>(state.range(0));
  const apogee::Spec spec =
      apogee::Spec::paper_default({fmt::format("vehicle.mass_ratio=2:10:{}", 8.0 / (cases - 1))});
  apogee::SweepSettings settings;
  settings.threads = static_cast<unsigned>(state.range(1));
  std::size_t bytes = 0;
  for (auto _ : state) {
    apogee::run_sweep(
        {0, spec.case_count()}, settings,
        [&](std::size_t i) {
          const apogee::Case c = spec.at(i);
          return apogee::optimum_csv_rows(c, apogee::solve_case(c.spec));
        },
        [&](const std::string& text) { bytes += text.size(); });
  }
  benchmark::DoNotOptimize(bytes);
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations()) *
                          static_cast<int64_t>(spec.case_count()));
  state.SetComplexityN(state.range(0));
}
BENCHMARK(BM_Sweep)
    ->ArgsProduct({{1000, 4000, 16000}, {1, 2}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// A dispersion (docs/reference/dispersion.md): configs/paper_tolerances.json (the paper's
// rocket at r = 6, a normal Cd and a uniform dry mass), 10,000 samples of each strategy (arg 0:
// constant q and constant flow, 1: the optimal program's schedule open loop), on arg 1 threads;
// items are sample flights.
void BM_Dispersion(benchmark::State& state) {
  const apogee::Spec spec =
      apogee::Spec::from_file(APOGEE_SOURCE_DIR "/configs/paper_tolerances.json");
  apogee::DispersionSettings settings;
  for (const auto& [path, dist] : spec.dispersion())
    settings.vary.push_back({path, apogee::parse_distribution(dist)});
  settings.samples = 10000;
  settings.threads = static_cast<int>(state.range(1));
  settings.selection = state.range(0) ? apogee::StrategySet::of({apogee::Strategy::kOptimal})
                                      : apogee::StrategySet::of({apogee::Strategy::kConstantQ,
                                                                 apogee::Strategy::kConstantMdot});
  const apogee::SampleCase sample = [&spec](const apogee::CaseParameters& v) {
    return spec.sample(v, "bench").spec;
  };
  const apogee::CaseSpec nominal = spec.at(0).spec;
  std::size_t flights = 0;
  for (auto _ : state) {
    const apogee::DispersionResult r = apogee::run_dispersion(nominal, sample, settings);
    flights += r.strategies.size() * r.indices.size();
  }
  state.SetItemsProcessed(static_cast<int64_t>(flights));
}
BENCHMARK(BM_Dispersion)
    ->ArgNames({"optimal", "threads"})
    ->ArgsProduct({{0, 1}, {1, 2}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// One flight of the M1670 rocket of docs/theory/plane.md (8 kg without the motor, 98 mm):
// arg 0 straight up by the vertical integrator (fly_motor, to the apogee), arg 1 from an 85
// degree, 2 m rail in 5 m/s of wind as a rigid body in the launch plane (fly_plane, to the
// apogee and the fall to the ground).
apogee::Spec plane_rocket(bool in_plane) {
  std::vector<std::string> sets = {"vehicle.dry_mass_kg=8", "vehicle.diameter_m=0.098"};
  if (in_plane) {
    sets.insert(sets.end(),
                {"launch.elevation_deg=85", "launch.rail_length_m=2", "wind.speed_m_s=5",
                 "vehicle.normal_force_slope_per_rad=10", "vehicle.static_margin_cal=1.85",
                 "vehicle.pitch_damping_m2=5.1", "vehicle.pitch_inertia_kg_m2=7.6"});
  }
  return apogee::Spec::from_file(APOGEE_SOURCE_DIR "/configs/motor_m1670.json", sets);
}

void BM_MotorFlight(benchmark::State& state) {
  const bool in_plane = state.range(0) != 0;
  const apogee::CaseSpec c = plane_rocket(in_plane).at(0).spec;
  const apogee::AdaptiveSettings settings = apogee::adaptive_settings(c);
  const apogee::FlightModel vertical = apogee::flight_model(c);
  const apogee::PlaneModel plane = apogee::plane_model(c);
  const apogee::PlaneBurn burn{apogee::PlaneBurn::Law::kMotor, 1.0, &*c.motor};
  for (auto _ : state) {
    if (in_plane)
      benchmark::DoNotOptimize(apogee::fly_plane(plane, burn, settings));
    else
      benchmark::DoNotOptimize(apogee::fly_motor(vertical, *c.motor, 1.0, settings));
  }
}
BENCHMARK(BM_MotorFlight)->ArgName("plane")->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

// The landing point's dispersion of that rocket in the plane: 10,000 samples of a normal wind
// (0 +- 3 m/s) and elevation (85 +- 1 degrees), the motor as it is, on arg 0 threads.
void BM_DispersionLanding(benchmark::State& state) {
  const apogee::Spec spec = plane_rocket(true);
  apogee::DispersionSettings settings;
  settings.vary = {{"wind.speed_m_s", apogee::parse_distribution("normal:0:3")},
                   {"launch.elevation_deg", apogee::parse_distribution("normal:85:1")}};
  settings.samples = 10000;
  settings.threads = static_cast<int>(state.range(0));
  settings.selection = apogee::StrategySet::of({apogee::Strategy::kThrustCurve});
  const apogee::SampleCase sample = [&spec](const apogee::CaseParameters& v) {
    return spec.sample(v, "bench").spec;
  };
  const apogee::CaseSpec nominal = spec.at(0).spec;
  for (auto _ : state)
    benchmark::DoNotOptimize(apogee::run_dispersion(nominal, sample, settings));
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations()) * settings.samples);
}
BENCHMARK(BM_DispersionLanding)
    ->ArgName("threads")
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
