#pragma once
// What `apogee simulate` prints (docs/reference/outputs.md): the time series of one flight (one
// description of a sample's columns, kSeriesFields), the summaries of its solutions, and the
// events a person reads first (burnout, max-q, apogee) as a plain-text table.

#include <string>

#include <nlohmann/json.hpp>

#include "apogee/case/case_solver.hpp"
#include "apogee/io/fields.hpp"
#include "apogee/io/spec.hpp"

namespace apogee {

//! One sample of a simulated flight: row k of its series.
struct SeriesPoint {
  const TimeSeries* series;
  std::size_t k;
};
//! The description of a sample's columns (the series' extras follow them, by name).
std::span<const Field<SeriesPoint>> series_fields();
//! The description of every extra column a model's flight adds (TimeSeries::extras, by name;
//! no getter: the writers take them from the series).
std::span<const Field<SeriesPoint>> series_extra_fields();

//! One solution's summary row of `simulate --summary`.
struct SummaryRow {
  const Simulation* sim;
  const std::string* solution;
  const Trajectory* trajectory;
};
std::span<const Field<SummaryRow>> summary_fields();

//! `apogee simulate` as CSV: the header (the series' extra columns from the first case that
//! flies: `set_extras`), the rows of one case (one per sample; with `summary`, one per solution)
//! and the rows of a failed case (the strategy, status "failed" and the error).
class SimulateCsv {
 public:
  SimulateCsv(const Spec& spec, bool summary) : spec_(spec), summary_(summary) {}
  //! The extra columns' names from a simulated case (before header()).
  void set_extras(const Simulation& first);
  std::string header() const;
  std::string rows(const Case& c, Strategy strategy, const Simulation& sim) const;
  std::string failed(const Case& c, Strategy strategy, const std::string& error) const;

 private:
  const Spec& spec_;
  bool summary_;
  std::vector<std::string> extras_;
};

//! One case of `apogee simulate` as JSON (the series omitted with `summary`).
nlohmann::ordered_json simulation_json(const Case& c, Strategy strategy, const Simulation& sim,
                                       bool summary);

//! The plain-text table of `simulate` (--format table): per case the flight's events (lift-off,
//! burnout, max-q, peak acceleration, apogee) with time, altitude, velocity, Mach, q and
//! acceleration, read off its series.
class SimulateTable {
 public:
  explicit SimulateTable(const Spec& spec);
  void add(const Case& c, Strategy strategy, const Simulation& sim);
  void add_failed(const Case& c, Strategy strategy, const std::string& error);
  std::string text() const;

 private:
  std::vector<std::string> prefix(const Case& c, Strategy strategy) const;
  std::size_t swept_ = 0;
  TextTable table_;
};

}  // namespace apogee
