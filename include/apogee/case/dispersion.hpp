#pragma once
// How sure the apogee is (docs/reference/dispersion.md, docs/theory/dispersion.md): a Monte Carlo
// over distributions of spec leaves, each strategy's burn fixed at its nominal optimum, and the
// burn that maximises a percentile of the apogee instead of its nominal value.

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "apogee/case/case_solver.hpp"
#include "apogee/solvers/schedule_flight.hpp"

namespace apogee {

//! The distribution of one spec leaf: normal (a = mean, b = standard deviation), uniform
//! (a = low, b = high) or triangular (a = low, b = mode, c = high).
struct Distribution {
  enum class Kind { kNormal, kUniform, kTriangular };
  Kind kind = Kind::kNormal;
  double a = 0, b = 0, c = 0;
  double mean() const;
};
//! "normal:MEAN:SD" (SD > 0), "uniform:LO:HI" (LO < HI), "triangular:LO:MODE:HI" (LO <= MODE <=
//! HI, LO < HI), all finite; the width may be given as a percentage of the center,
//! "normal:MEAN:P%" (SD = |MEAN| P / 100), "uniform:CENTER:P%" and "triangular:MODE:P%" (the
//! half-width |CENTER| P / 100), and the center as `nominal`, the leaf's value in the spec
//! (`nominal`). The same numbers as the absolute form that writes them out, so the same
//! samples. @throw UsageError naming the text and the rule.
Distribution parse_distribution(const std::string& text,
                                const std::optional<double>& nominal = std::nullopt);
//! The text parse_distribution reads back.
std::string to_string(const Distribution& d);

//! A spec leaf (dotted path) and its distribution.
struct Variation {
  std::string path;
  Distribution distribution;
};
//! "PATH=DIST" (--vary), `nominal(PATH)` the leaf's value in the spec for a `nominal` center.
//! @throw UsageError.
Variation parse_variation(
    const std::string& text,
    const std::function<std::optional<double>(const std::string&)>& nominal = {});

//! The values of sample `index`: one generator (Boost.Random mt19937_64) seeded from (seed,
//! index) alone by SplitMix64, drawing each variation in order; so a sample's values depend on
//! neither the thread that draws it nor the shard it is in.
CaseParameters sample_values(const std::vector<Variation>& vary, std::uint64_t seed,
                             std::size_t index);

//! Mean, standard deviation (n - 1), standard error of the mean and percentiles of a set.
struct Statistics {
  std::size_t count = 0;
  double mean = 0, sd = 0, sem = 0;
  //! At kPercentiles, by linear interpolation between order statistics (Hyndman and Fan's
  //! type 7, NumPy's default).
  std::array<double, 7> percentiles{};
};
inline constexpr std::array<double, 7> kPercentiles = {1, 5, 10, 50, 90, 95, 99};
//! @throw std::invalid_argument for an empty set.
Statistics statistics_of(std::vector<double> values);
//! The p-th percentile (0 <= p <= 100) of a set, type 7. @throw std::invalid_argument if empty.
double percentile(std::vector<double> values, double p);

//! One strategy's flight of one sample.
struct SampleFlight {
  bool ok = false;
  double apogee_m = 0;
  FlightLoads loads;
  //! A flight in the launch plane's landing point (docs/theory/plane.md); NaN straight up.
  double downrange_at_apogee_m = std::nan(""), impact_range_m = std::nan("");
  std::string error;  //!< why the sample failed (a value that breaks a rule, a failed flight)
};

//! One strategy over the samples.
struct StrategyDispersion {
  Strategy strategy = Strategy::kConstantQ;
  //! Why the strategy has no nominal burn to fly (it fails, or no burn keeps within the
  //! limits, on the nominal case): then it flies no sample. Empty: it has one.
  std::string nominal_error;
  double decision = 0;  //!< the nominal optimum flown by every sample (q, mass flow, scale)
  double nominal_apogee_m = 0;
  //! The optimal program: its nominal mass-flow schedule, flown open loop by every sample
  //! (fly_schedule), and the apogee that schedule reaches on the nominal case (the nominal
  //! optimum's to the schedule's interpolation).
  std::optional<MassFlowSchedule> schedule;
  double schedule_nominal_apogee_m = 0;
  std::vector<SampleFlight> flights;  //!< one per sample, in sample order
  std::size_t failed = 0;
  std::string first_failure;  //!< "sample I: message"
  std::optional<Statistics> apogee, max_dynamic_pressure, max_acceleration;
  //! Of the flights in the launch plane only (a range safety review's): empty straight up.
  std::optional<Statistics> downrange_at_apogee, impact_range;
};

//! The case of a sample: the nominal case with the leaves of `values` replaced (in the CLI,
//! Spec::sample). @throw SpecError when a value breaks its leaf's rule (the sample fails).
using SampleCase = std::function<CaseSpec(const CaseParameters& values)>;

//! The run's settings.
struct DispersionSettings {
  std::vector<Variation> vary;
  std::size_t samples = 1000;
  std::uint64_t seed = 1;
  std::size_t first = 0;  //!< the shard: samples first .. first + count - 1
  std::optional<std::size_t> count;
  int threads = 1;
  StrategySet selection = StrategySet::all();
};

struct DispersionResult {
  std::vector<std::size_t> indices;    //!< the samples' indices
  std::vector<CaseParameters> values;  //!< their values
  std::vector<StrategyDispersion> strategies;
};

//! The nominal case's optimum of each selected strategy (the motor as it is: time scale 1; the
//! optimal program as its mass-flow schedule), then every sample flown at it (CaseSolver::fly,
//! or fly_schedule, on the sample's case). A strategy that fails on the nominal case has its
//! nominal_error and no flights; the others fly as usual. @throw UsageError when no strategy is
//! selected.
DispersionResult run_dispersion(const CaseSpec& nominal, const SampleCase& sample_case,
                                const DispersionSettings& settings);

//! The decision of `strategy` that maximises the p-th percentile of the apogee over the samples
//! of `result` (common random numbers: the same samples for every decision), by NLopt's
//! bounded search over [decision / 2, 2 decision].
struct RobustBurn {
  double percentile = 10;
  double decision = 0;
  double percentile_apogee_m = 0;          //!< at `decision`
  double nominal_percentile_apogee_m = 0;  //!< at the nominal optimum
  double nominal_apogee_m = 0;             //!< the nominal case flown at `decision`
  double nominal_cost_m = 0;               //!< nominal optimum's apogee - nominal_apogee_m
  ScalarOptimum search;
};
//! True for the strategies whose burn the tool chooses by one number (q, the mass flow), which
//! robust_burn searches; a motor's burn is given, the optimal program is no one-parameter burn.
bool robust_applies(Strategy s);
std::vector<Strategy> robust_strategies();
RobustBurn robust_burn(const CaseSpec& nominal_case, const SampleCase& sample_case,
                       const DispersionResult& result, const StrategyDispersion& strategy,
                       double percentile, int threads);

}  // namespace apogee
