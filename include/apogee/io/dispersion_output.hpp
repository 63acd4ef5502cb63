#pragma once
// What `apogee dispersion` prints (docs/theory/dispersion.md): per strategy its nominal burn, its
// sample and failure counts and the statistics of the apogee and the peak loads (one
// description of a strategy's quantity row, kDispersionFields), as JSON, CSV or a table; and
// the samples themselves (JSON Lines or CSV).

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "apogee/case/dispersion.hpp"
#include "apogee/io/fields.hpp"
#include "apogee/io/spec.hpp"

namespace apogee {

//! The dispersion's settings as the output's meta states them.
struct DispersionRun {
  const DispersionSettings& settings;
  std::vector<std::pair<Strategy, RobustBurn>> robust;  //!< --robust, per strategy
};

//! The descriptions: a strategy's fields, the statistics of a quantity, a sample's flight.
std::span<const Field<StrategyDispersion>> dispersion_strategy_fields();
std::span<const Field<Statistics>> dispersion_statistics_fields();
std::span<const Field<SampleFlight>> dispersion_sample_fields();

//! {"meta": ..., "strategies": [...]}: per strategy its status, decision, nominal apogee,
//! sample and failure counts, and the statistics of the apogee and the peak loads.
nlohmann::ordered_json dispersion_json(const Spec& spec, const DispersionRun& run,
                                       const DispersionResult& r);
//! One row per strategy and quantity; a strategy that failed on the nominal case, one row with
//! its status and error.
std::string dispersion_csv(const DispersionResult& r);
//! A table for people: per strategy the nominal apogee and the apogee's mean, SD and
//! percentiles, the failed samples, and the error of a failed strategy.
std::string dispersion_table(const DispersionResult& r);
//! The samples, one per line (JSON Lines) or row (CSV, with a header): index, the varied
//! values, and per strategy the apogee, the peak loads and the error of a failed sample.
std::string samples_jsonl(const DispersionResult& r);
std::string samples_csv(const DispersionResult& r);

}  // namespace apogee
