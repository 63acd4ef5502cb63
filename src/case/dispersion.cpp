// The Monte Carlo dispersion of a case (dispersion.hpp): distributions and their parsing, the
// samples, their flights and statistics, and the robust burn of a percentile.

#include "apogee/case/dispersion.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <exception>
#include <mutex>
#include <stdexcept>
#include <thread>

#include <fmt/format.h>
#include <boost/random/mersenne_twister.hpp>
#include <boost/random/normal_distribution.hpp>
#include <boost/random/triangle_distribution.hpp>
#include <boost/random/uniform_real_distribution.hpp>

#include "apogee/case/general_optimum.hpp"
#include "apogee/core/error.hpp"
#include "apogee/core/numbers.hpp"
#include "apogee/core/scalar_search.hpp"

namespace apogee {

double Distribution::mean() const {
  switch (kind) {
    case Kind::kNormal:
      return a;
    case Kind::kUniform:
      return 0.5 * (a + b);
    case Kind::kTriangular:
      return (a + b + c) / 3.0;
  }
  return a;
}

namespace {

// One parameter of a distribution's text: a finite number, `nominal` (the leaf's value in the
// spec) or, where `percent_of` is given, P% of it.
struct Parameter {
  double value;
  bool percent;
};

// "a:b:c" into its parameters. @throw UsageError naming the text and the parameter.
std::vector<Parameter> parameters_of(const std::string& text, const std::string& all,
                                     const std::optional<double>& nominal) {
  std::vector<Parameter> out;
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t colon = std::min(text.find(':', start), text.size());
    std::string field = text.substr(start, colon - start);
    const bool percent = !field.empty() && field.back() == '%';
    if (percent)
      field.pop_back();
    std::optional<double> x = parse_decimal(field);
    if (field == "nominal" && !percent) {
      if (!nominal)
        throw UsageError(
            fmt::format("distribution '{:.100}': 'nominal' needs the leaf's value in "
                        "the spec (give one)",
                        all));
      x = nominal;
    }
    if (!x) {
      throw UsageError(
          fmt::format("distribution '{:.100}': '{:.40}' is no finite number (nor nominal, nor P%)",
                      all, text.substr(start, colon - start)));
    }
    out.push_back({*x, percent});
    start = colon + 1;
  }
  return out;
}

// |center| P / 100: a width given as a percentage of the center.
double percent_of(double center, double p) {
  return std::abs(center * p) / 100.0;
}

}  // namespace

Distribution parse_distribution(const std::string& text, const std::optional<double>& nominal) {
  const std::size_t colon = text.find(':');
  const std::string kind = text.substr(0, colon);
  const std::vector<Parameter> p = colon == std::string::npos
                                       ? std::vector<Parameter>{}
                                       : parameters_of(text.substr(colon + 1), text, nominal);
  auto need = [&](std::size_t n, const char* form) {
    if (p.size() != n) {
      throw UsageError(
          fmt::format("distribution '{:.100}': {} takes {} numbers ({})", text, kind, n, form));
    }
  };
  auto no_percent = [&](std::size_t i) {
    if (p[i].percent)
      throw UsageError(
          fmt::format("distribution '{:.100}': only the width may be a percentage "
                      "(of the center before it)",
                      text));
  };
  // The symmetric forms with a width in percent of their center: C:P%.
  const bool relative = p.size() == 2 && p[1].percent;
  if (!p.empty())
    no_percent(0);
  Distribution d;
  if (kind == "normal") {
    need(2, "normal:MEAN:SD or normal:MEAN:P%");
    d = {Distribution::Kind::kNormal, p[0].value,
         relative ? percent_of(p[0].value, p[1].value) : p[1].value, 0.0};
    if (!(d.b > 0.0))
      throw UsageError(fmt::format("distribution '{:.100}': SD must be > 0", text));
  } else if (kind == "uniform") {
    if (relative) {
      const double w = percent_of(p[0].value, p[1].value);
      d = {Distribution::Kind::kUniform, p[0].value - w, p[0].value + w, 0.0};
    } else {
      need(2, "uniform:LO:HI or uniform:CENTER:P%");
      no_percent(1);
      d = {Distribution::Kind::kUniform, p[0].value, p[1].value, 0.0};
    }
    if (!(d.a < d.b))
      throw UsageError(fmt::format("distribution '{:.100}': LO < HI fails", text));
  } else if (kind == "triangular") {
    if (relative) {
      const double w = percent_of(p[0].value, p[1].value);
      d = {Distribution::Kind::kTriangular, p[0].value - w, p[0].value, p[0].value + w};
    } else {
      need(3, "triangular:LO:MODE:HI or triangular:MODE:P%");
      no_percent(1);
      no_percent(2);
      d = {Distribution::Kind::kTriangular, p[0].value, p[1].value, p[2].value};
    }
    if (!(d.a <= d.b && d.b <= d.c && d.a < d.c))
      throw UsageError(
          fmt::format("distribution '{:.100}': LO <= MODE <= HI, LO < HI fails", text));
  } else {
    throw UsageError(fmt::format(
        "distribution '{:.100}': unknown kind '{:.40}' (normal:MEAN:SD, uniform:LO:HI or "
        "triangular:LO:MODE:HI; a width may be P% of the center, the center nominal)",
        text, kind));
  }
  return d;
}

std::string to_string(const Distribution& d) {
  switch (d.kind) {
    case Distribution::Kind::kNormal:
      return fmt::format("normal:{}:{}", d.a, d.b);
    case Distribution::Kind::kUniform:
      return fmt::format("uniform:{}:{}", d.a, d.b);
    case Distribution::Kind::kTriangular:
      return fmt::format("triangular:{}:{}:{}", d.a, d.b, d.c);
  }
  return "?";
}

Variation parse_variation(const std::string& text,
                          const std::function<std::optional<double>(const std::string&)>& nominal) {
  const std::size_t eq = text.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw UsageError(
        fmt::format("--vary '{:.100}': expected PATH=DISTRIBUTION, e.g. "
                    "vehicle.drag_coefficient=normal:0.9:0.05",
                    text));
  }
  // The message names the option and the leaf: with several --vary options, the one at fault.
  std::string path = text.substr(0, eq);
  try {
    return {path, parse_distribution(text.substr(eq + 1), nominal ? nominal(path) : std::nullopt)};
  } catch (const UsageError& e) {
    throw UsageError(fmt::format("--vary {:.100}: {}", path, e.what()));
  }
}

namespace {

// SplitMix64 (Steele, Lea and Flood 2014): a well-mixed 64-bit seed from (seed, index).
std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30U)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27U)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31U);
}

}  // namespace

CaseParameters sample_values(const std::vector<Variation>& vary, std::uint64_t seed,
                             std::size_t index) {
  boost::random::mt19937_64 rng(splitmix64(splitmix64(seed) ^ static_cast<std::uint64_t>(index)));
  CaseParameters out;
  out.reserve(vary.size());
  for (const Variation& v : vary) {
    const Distribution& d = v.distribution;
    double x = 0.0;
    switch (d.kind) {
      case Distribution::Kind::kNormal:
        x = boost::random::normal_distribution<double>(d.a, d.b)(rng);
        break;
      case Distribution::Kind::kUniform:
        x = boost::random::uniform_real_distribution<double>(d.a, d.b)(rng);
        break;
      case Distribution::Kind::kTriangular:
        x = boost::random::triangle_distribution<double>(d.a, d.b, d.c)(rng);
        break;
    }
    out.emplace_back(v.path, x);
  }
  return out;
}

namespace {

// The p-th percentile of sorted, non-empty values (type 7).
double percentile_of_sorted(const std::vector<double>& values, double p) {
  const double h = (static_cast<double>(values.size()) - 1.0) * p / 100.0;
  const auto lo = static_cast<std::size_t>(std::floor(h));
  const std::size_t hi = std::min(lo + 1, values.size() - 1);
  return values[lo] + (h - static_cast<double>(lo)) * (values[hi] - values[lo]);
}

}  // namespace

double percentile(std::vector<double> values, double p) {
  if (values.empty())
    throw std::invalid_argument("percentile of an empty set");
  std::sort(values.begin(), values.end());
  return percentile_of_sorted(values, p);
}

Statistics statistics_of(std::vector<double> values) {
  if (values.empty())
    throw std::invalid_argument("statistics of an empty set");
  Statistics s;
  s.count = values.size();
  double sum = 0.0;
  for (double x : values)
    sum += x;
  s.mean = sum / static_cast<double>(s.count);
  double ss = 0.0;  // two-pass: no cancellation
  for (double x : values)
    ss += (x - s.mean) * (x - s.mean);
  s.sd = s.count > 1 ? std::sqrt(ss / static_cast<double>(s.count - 1)) : 0.0;
  s.sem = s.sd / std::sqrt(static_cast<double>(s.count));
  std::sort(values.begin(), values.end());
  for (std::size_t k = 0; k < kPercentiles.size(); ++k)
    s.percentiles[k] = percentile_of_sorted(values, kPercentiles[k]);
  return s;
}

namespace {

// Runs f(i) for i in [0, n) on `threads` workers; the first exception other than a sample's own
// failure ends the run (rethrown here).
template <class F>
void parallel_for(std::size_t n, int threads, F&& f) {
  std::atomic<std::size_t> next{0};
  std::exception_ptr error;
  std::mutex error_mutex;
  std::atomic<bool> stop{false};
  auto work = [&] {
    for (std::size_t i = next++; i < n && !stop; i = next++) {
      try {
        f(i);
      } catch (...) {
        const std::lock_guard<std::mutex> lock(error_mutex);
        if (!error)
          error = std::current_exception();
        stop = true;
      }
    }
  };
  std::vector<std::thread> pool;
  const int extra = std::max(0, std::min<int>(threads, static_cast<int>(n)) - 1);
  pool.reserve(static_cast<std::size_t>(extra));
  for (int t = 0; t < extra; ++t)
    pool.emplace_back(work);
  work();
  for (std::thread& t : pool)
    t.join();
  if (error)
    std::rethrow_exception(error);
}

// The optimal program's schedule flown on a case, with its loads (the schedule's rows, samples
// of the flight, are kinks of the thrust: its flow is linear between them).
FamilyFlight fly_on(const CaseSpec& c, const MassFlowSchedule& schedule) {
  const FlightModel model = flight_model(c);
  std::vector<FlightSample> samples;
  FamilyFlight f;
  f.trajectory = fly_schedule(model, schedule, adaptive_settings(c), &samples);
  TimeSeries series = series_of(model, samples);
  series.kinks.time_s = schedule.t_s;
  f.loads = loads_of(series);
  return f;
}

// The mass-flow schedule of a case's optimal program: its series' burn rows (every phase but
// the impulse, the pad and the coast) and the impulse's propellant.
MassFlowSchedule optimal_schedule(const CaseSpec& c) {
  const Simulation sim = make_case_solver(c)->simulate(Strategy::kOptimal, std::nullopt, 2);
  const TimeSeries& s = sim.series;
  MassFlowSchedule out;
  for (const TimeSeries::Extra& e : s.extras) {
    if (e.name == "impulse_propellant_kg") {
      for (double m : e.values)
        out.impulse_kg = std::max(out.impulse_kg, std::isfinite(m) ? m : 0.0);
    }
  }
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s.phase[i] == "impulse" || s.phase[i] == "coast" || s.phase[i] == "pad")
      continue;
    out.t_s.push_back(s.t_s[i]);
    out.mass_flow_kg_s.push_back(s.mass_flow_kg_s[i]);
  }
  return out;
}

// A sample's case, or why its values break a rule (the sample fails).
struct CaseOrError {
  std::optional<CaseSpec> spec;
  std::string error;
};
CaseOrError case_of(const SampleCase& sample_case, const CaseParameters& values) {
  try {
    return {sample_case(values), {}};
  } catch (const SpecError& e) {
    return {std::nullopt, e.what()};
  }
}

// One strategy's flight of one sample's case: failed with the reason where the case is none or
// the flight fails.
SampleFlight fly_sample(const CaseOrError& c, const StrategyDispersion& d, double decision) {
  SampleFlight f;
  if (!c.spec) {
    f.error = c.error;
    return f;
  }
  try {
    const FamilyFlight flight = d.schedule ? fly_on(*c.spec, *d.schedule)
                                           : make_case_solver(*c.spec)->fly(d.strategy, decision);
    if (!std::isfinite(flight.trajectory.apogee_m))
      throw PhysicsError("the apogee is not finite");
    f.ok = true;
    f.apogee_m = flight.trajectory.apogee_m;
    f.loads = flight.loads;
    if (flight.plane) {
      f.downrange_at_apogee_m = flight.plane->downrange_at_apogee_m;
      f.impact_range_m = flight.plane->impact_range_m;
    }
  } catch (const PhysicsError& e) {
    f.error = e.what();
  }
  return f;
}

// The p-th percentile of the flights' apogees, a failed flight reaching nothing (0 m).
double percentile_apogee(const std::vector<SampleFlight>& flights, double p) {
  std::vector<double> apogees;
  apogees.reserve(flights.size());
  for (const SampleFlight& f : flights)
    apogees.push_back(f.ok ? f.apogee_m : 0.0);
  return percentile(std::move(apogees), p);
}

// The statistics of the successful flights' quantity; empty when none has it.
template <class Get>
std::optional<Statistics> statistics_over(const std::vector<SampleFlight>& flights, Get get) {
  std::vector<double> values;
  for (const SampleFlight& f : flights) {
    if (f.ok && std::isfinite(get(f)))
      values.push_back(get(f));
  }
  if (values.empty())
    return std::nullopt;
  return statistics_of(std::move(values));
}

// The nominal burn of one strategy: its decision, or its schedule for the optimal program.
StrategyDispersion nominal_burn(const CaseSpec& nominal, const StrategyOutcome& o) {
  StrategyDispersion d;
  d.strategy = o.strategy;
  if (o.status() != StrategyStatus::kOk) {
    d.nominal_error = fmt::format("{} on the nominal case: {}",
                                  o.status() == StrategyStatus::kFailed ? "fails" : "is infeasible",
                                  o.error());  // "fails on the nominal case: why"
    return d;
  }
  d.nominal_apogee_m = o.apogee_m();
  if (const auto* s = o.as<StrategyOptimum>())
    d.decision = s->decision;
  if (o.as<MotorResult>())
    d.decision = 1.0;  // the motor as it is
  if (o.as<OptimalProgram>()) {
    try {
      d.schedule = optimal_schedule(nominal);
      d.schedule_nominal_apogee_m = fly_on(nominal, *d.schedule).trajectory.apogee_m;
    } catch (const PhysicsError& e) {
      d.schedule.reset();
      d.nominal_error = fmt::format(
          "has no schedule to fly: its program's schedule fails on the "
          "nominal case: {}",
          e.what());
    }
  }
  return d;
}

// The nominal burn of each selected strategy.
std::vector<StrategyDispersion> nominal_optima(const CaseSpec& nominal,
                                               const StrategySet& selection) {
  const CaseResult r = solve_case(nominal, {}, selection);
  std::vector<StrategyDispersion> out;
  for (const StrategyOutcome* o : r.computed())
    out.push_back(nominal_burn(nominal, *o));
  if (out.empty())
    throw UsageError("a dispersion needs a strategy");
  return out;
}

}  // namespace

DispersionResult run_dispersion(const CaseSpec& nominal, const SampleCase& sample_case,
                                const DispersionSettings& settings) {
  DispersionResult r;
  r.strategies = nominal_optima(nominal, settings.selection);
  const std::size_t first = std::min(settings.first, settings.samples);
  const std::size_t n =
      std::min(settings.count.value_or(settings.samples), settings.samples - first);
  r.indices.resize(n);
  r.values.resize(n);
  for (StrategyDispersion& s : r.strategies)
    s.flights.resize(n);
  parallel_for(n, settings.threads, [&](std::size_t k) {
    const std::size_t index = first + k;
    r.indices[k] = index;
    r.values[k] = sample_values(settings.vary, settings.seed, index);
    const CaseOrError c = case_of(sample_case, r.values[k]);  // once for every strategy
    for (StrategyDispersion& s : r.strategies) {
      if (s.nominal_error.empty())
        s.flights[k] = fly_sample(c, s, s.decision);
    }
  });
  for (StrategyDispersion& s : r.strategies) {
    if (!s.nominal_error.empty()) {
      s.flights.clear();
      continue;
    }
    for (std::size_t k = 0; k < n; ++k) {
      if (s.flights[k].ok)
        continue;
      if (s.failed++ == 0)
        s.first_failure = fmt::format("sample {}: {}", r.indices[k], s.flights[k].error);
    }
    s.apogee = statistics_over(s.flights, [](const SampleFlight& f) { return f.apogee_m; });
    s.max_dynamic_pressure = statistics_over(
        s.flights, [](const SampleFlight& f) { return f.loads.dynamic_pressure_Pa.value; });
    s.max_acceleration = statistics_over(
        s.flights, [](const SampleFlight& f) { return f.loads.acceleration_m_s2.value; });
    s.downrange_at_apogee =
        statistics_over(s.flights, [](const SampleFlight& f) { return f.downrange_at_apogee_m; });
    s.impact_range =
        statistics_over(s.flights, [](const SampleFlight& f) { return f.impact_range_m; });
  }
  return r;
}

bool robust_applies(Strategy s) {
  const DecisionKind d = info(s).decision;
  return d == DecisionKind::kQ || d == DecisionKind::kMassFlow;
}

std::vector<Strategy> robust_strategies() {
  std::vector<Strategy> out = all_strategies();
  std::erase_if(out, [](Strategy s) { return !robust_applies(s); });
  return out;
}

RobustBurn robust_burn(const CaseSpec& nominal_case, const SampleCase& sample_case,
                       const DispersionResult& result, const StrategyDispersion& strategy, double p,
                       int threads) {
  if (!robust_applies(strategy.strategy)) {
    throw UsageError(
        fmt::format("--robust applies to {} (a motor's burn is given; the optimal program is no "
                    "one-parameter burn)",
                    cli_names(robust_strategies())));
  }
  // The samples' cases, built once for every decision the search tries.
  std::vector<CaseOrError> cases(result.values.size());
  parallel_for(cases.size(), threads,
               [&](std::size_t k) { cases[k] = case_of(sample_case, result.values[k]); });
  auto percentile_at = [&](double decision) {
    std::vector<SampleFlight> flights(cases.size());
    parallel_for(flights.size(), threads,
                 [&](std::size_t k) { flights[k] = fly_sample(cases[k], strategy, decision); });
    return percentile_apogee(flights, p);
  };
  RobustBurn r;
  r.percentile = p;
  r.search = maximize_bounded(percentile_at, 0.5 * strategy.decision, 2.0 * strategy.decision,
                              strategy.decision, SearchSettings{1e-6, 200});
  r.decision = r.search.x;
  r.percentile_apogee_m = r.search.f;
  r.nominal_percentile_apogee_m = percentile_apogee(strategy.flights, p);  // already flown
  r.nominal_apogee_m =
      make_case_solver(nominal_case)->fly(strategy.strategy, r.decision).trajectory.apogee_m;
  r.nominal_cost_m = strategy.nominal_apogee_m - r.nominal_apogee_m;
  return r;
}

}  // namespace apogee
