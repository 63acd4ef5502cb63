// What `apogee simulate` prints, described once: a sample's columns (kSeriesFields), a
// solution's summary (kSummaryFields), and the events table read off the series.

#include "apogee/io/simulate_output.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "apogee/core/units.hpp"
#include "apogee/io/csv.hpp"
#include "apogee/io/json_writer.hpp"
#include "apogee/io/optimize_output.hpp"
#include "apogee/io/output_meta.hpp"

namespace apogee {

using nlohmann::ordered_json;

namespace {

template <std::vector<double> TimeSeries::*column>
Cell state(const SeriesPoint& p) {
  return Cell::of((p.series->*column)[p.k]);
}

const Field<SeriesPoint> kSeriesFields[] = {
    {.csv = "t_s",
     .json = "t_s",
     .unit = "s",
     .doc = "time from ignition",
     .get = state<&TimeSeries::t_s>},
    {.csv = "mass_kg",
     .json = "mass_kg",
     .unit = "kg",
     .doc = "mass",
     .get = state<&TimeSeries::mass_kg>},
    {.csv = "mass_flow_kg_s",
     .json = "mass_flow_kg_s",
     .unit = "kg/s",
     .doc = "mass flow",
     .get = state<&TimeSeries::mass_flow_kg_s>},
    {.csv = "thrust_N",
     .json = "thrust_N",
     .unit = "N",
     .doc = "thrust",
     .get = state<&TimeSeries::thrust_N>},
    {.csv = "v_m_s",
     .json = "v_m_s",
     .unit = "m/s",
     .doc = "velocity",
     .get = state<&TimeSeries::v_m_s>},
    {.csv = "h_m",
     .json = "h_m",
     .unit = "m",
     .doc = "altitude above the launch site",
     .get = state<&TimeSeries::h_m>},
    {.csv = "a_m_s2",
     .json = "a_m_s2",
     .unit = "m/s^2",
     .doc = "sensed axial acceleration (T - D) / m (g on the pad)",
     .get = state<&TimeSeries::a_m_s2>},
    {.csv = "mach",
     .json = "mach",
     .doc = "Mach number (empty: no speed of sound)",
     .get = [](const SeriesPoint& p) { return Cell::nullable(p.series->mach[p.k]); }},
    {.csv = "dynamic_pressure_Pa",
     .json = "dynamic_pressure_Pa",
     .unit = "Pa",
     .doc = "dynamic pressure 1/2 rho v^2",
     .get = state<&TimeSeries::dynamic_pressure_Pa>},
    {.csv = "drag_N",
     .json = "drag_N",
     .unit = "N",
     .doc = "drag force",
     .get = state<&TimeSeries::drag_N>},
    {.csv = "phase",
     .json = "phase",
     .doc = "pad, burn (or the optimal program's phase), coast",
     .get = [](const SeriesPoint& p) { return Cell::of_text(p.series->phase[p.k]); }},
};

template <double Trajectory::*member>
Cell trajectory(const SummaryRow& r) {
  return Cell::of(r.trajectory->*member);
}

template <std::optional<double> Simulation::*member>
Cell flown(const SummaryRow& r) {
  return Cell::maybe(r.sim->*member);
}

const Field<SummaryRow> kSummaryFields[] = {
    {.csv = "solution",
     .json = nullptr,
     .doc = "which solution (the series' own first); CSV only: JSON names it by its key in summary",
     .get = [](const SummaryRow& r) { return Cell::of_text(*r.solution); }},
    {.csv = "q_m_s",
     .json = nullptr,
     .unit = "m/s",
     .doc = "the q flown; CSV only: JSON states it once, in the case",
     .get = flown<&Simulation::q_m_s>},
    {.csv = "mass_flow_kg_s",
     .json = nullptr,
     .unit = "kg/s",
     .doc = "the mass flow flown; CSV only: JSON states it once, in the case",
     .get = flown<&Simulation::mass_flow_kg_s>},
    {.csv = "time_scale",
     .json = nullptr,
     .doc = "the motor's time scale; CSV only: JSON states it once, in the case",
     .get = flown<&Simulation::time_scale>},
    {.csv = "burnout_velocity_m_s",
     .json = "burnout_velocity_m_s",
     .unit = "m/s",
     .doc = "velocity at burnout",
     .get = trajectory<&Trajectory::burnout_velocity_m_s>},
    {.csv = "burn_time_s",
     .json = "burn_time_s",
     .unit = "s",
     .doc = "duration of the burn",
     .get = trajectory<&Trajectory::burn_time_s>},
    {.csv = "burnout_altitude_m",
     .json = "burnout_altitude_m",
     .unit = "m",
     .doc = "altitude at burnout, above the launch site",
     .get = trajectory<&Trajectory::burnout_altitude_m>},
    {.csv = "coast_altitude_m",
     .json = "coast_altitude_m",
     .unit = "m",
     .doc = "altitude gained in the coast",
     .get = trajectory<&Trajectory::coast_altitude_m>},
    {.csv = "apogee_m",
     .json = "apogee_m",
     .unit = "m",
     .doc = "apogee above the launch site",
     .get = trajectory<&Trajectory::apogee_m>},
    {.csv = "apogee_time_s",
     .json = "apogee_time_s",
     .unit = "s",
     .doc = "time of the apogee",
     .get = [](const SummaryRow& r) { return Cell::of(r.trajectory->apogee_time_s()); }},
};

// The columns a model's flight adds after the common ones (TimeSeries::extras, written under
// their own names in CSV and JSON): a flight has only those of its model.
const Field<SeriesPoint> kSeriesExtraFields[] = {
    {.csv = "v_closed_form_m_s",
     .json = "v_closed_form_m_s",
     .unit = "m/s",
     .doc = "constant q, paper's model: the closed-form velocity (Eqs. 5-9) at the implicit "
            "scheme's nodes"},
    {.csv = "h_closed_form_m",
     .json = "h_closed_form_m",
     .unit = "m",
     .doc = "constant q, paper's model: the closed-form altitude"},
    {.csv = "v_approximate_m_s",
     .json = "v_approximate_m_s",
     .unit = "m/s",
     .doc = "constant flow, paper's model: the approximate solution's velocity (Eqs. 10-13; "
            "empty where it does not apply)"},
    {.csv = "h_approximate_m",
     .json = "h_approximate_m",
     .unit = "m",
     .doc = "constant flow, paper's model: the approximate solution's altitude"},
    {.csv = "impulse_propellant_kg",
     .json = "impulse_propellant_kg",
     .unit = "kg",
     .doc = "optimal: the propellant burnt in the impulse at t = 0"},
    {.csv = "x_m",
     .json = "x_m",
     .unit = "m",
     .doc = "launch plane: distance downrange, the way the rail leans (docs/theory/plane.md)"},
    {.csv = "vx_m_s", .json = "vx_m_s", .unit = "m/s", .doc = "launch plane: velocity downrange"},
    {.csv = "vz_m_s", .json = "vz_m_s", .unit = "m/s", .doc = "launch plane: vertical velocity"},
    {.csv = "pitch_deg",
     .json = "pitch_deg",
     .unit = "deg",
     .doc = "launch plane: the body axis above the horizontal (empty in the ballistic fall)"},
    {.csv = "angle_of_attack_deg",
     .json = "angle_of_attack_deg",
     .unit = "deg",
     .doc = "launch plane: the body axis to the air-relative velocity, signed (empty in the "
            "fall)"},
};

constexpr const char* kStatusColumns = ",status,error";

std::string prefix(const Case& c, Strategy strategy) {
  return csv_case_prefix(c) + "," + strategy_id(strategy);
}

}  // namespace

std::span<const Field<SeriesPoint>> series_fields() {
  return kSeriesFields;
}
std::span<const Field<SeriesPoint>> series_extra_fields() {
  return kSeriesExtraFields;
}
std::span<const Field<SummaryRow>> summary_fields() {
  return kSummaryFields;
}

void SimulateCsv::set_extras(const Simulation& first) {
  extras_.clear();
  for (const auto& e : first.series.extras)
    extras_.push_back(e.name);
}

std::string SimulateCsv::header() const {
  std::string h = "case" + swept_csv_names(spec_) + ",strategy";
  if (summary_)
    return h + fields_csv_header(summary_fields()) + kStatusColumns + "\n";
  h += fields_csv_header(series_fields());
  for (const std::string& e : extras_) {
    h += ',';
    append_csv_field(h, e);
  }
  return h + kStatusColumns + "\n";
}

std::string SimulateCsv::rows(const Case& c, Strategy strategy, const Simulation& sim) const {
  const std::string head = prefix(c, strategy);
  std::string out;
  if (summary_) {
    for (const auto& [solution, t] : sim.summaries) {
      out += head;
      append_fields_csv(out, summary_fields(), SummaryRow{&sim, &solution, &t});
      out += ",ok,\n";
    }
    return out;
  }
  const TimeSeries& s = sim.series;
  for (std::size_t k = 0; k < s.size(); ++k) {
    out += head;
    append_fields_csv(out, series_fields(), SeriesPoint{&s, k});
    for (const auto& e : s.extras) {
      out += ',';
      append_cell_csv(out, Cell::nullable(e.values[k]));
    }
    out += ",ok,\n";
  }
  return out;
}

std::string SimulateCsv::failed(const Case& c, Strategy strategy, const std::string& error) const {
  // Every column empty but the case, its parameters, the strategy, status and error.
  const std::size_t columns =
      summary_ ? summary_fields().size() : series_fields().size() + extras_.size();
  return prefix(c, strategy) + std::string(columns, ',') + ",failed," + csv_field(error) + "\n";
}

ordered_json simulation_json(const Case& c, Strategy strategy, const Simulation& sim,
                             bool summary) {
  ordered_json j = case_head_json(c, "ok");
  j["derived"] = derived_json(c.spec, sim.models);
  j["strategy"] = strategy_id(strategy);
  if (sim.q_m_s)
    j["q_m_s"] = *sim.q_m_s;
  if (sim.mass_flow_kg_s)
    j["mass_flow_kg_s"] = *sim.mass_flow_kg_s;
  if (sim.time_scale)
    j["time_scale"] = *sim.time_scale;
  if (sim.optimal)
    j[strategy_id(Strategy::kOptimal)] = optimal_json(*sim.optimal);
  ordered_json summaries = ordered_json::object();
  for (const auto& [solution, t] : sim.summaries)
    summaries[solution] = fields_json(summary_fields(), SummaryRow{&sim, &solution, &t}, "");
  j["summary"] = std::move(summaries);
  if (summary)
    return j;
  const TimeSeries& s = sim.series;
  ordered_json series;
  for (const Field<SeriesPoint>& f : series_fields()) {
    ordered_json column = ordered_json::array();
    for (std::size_t k = 0; k < s.size(); ++k)
      column.push_back(cell_json(f.get(SeriesPoint{&s, k})));
    series[f.json] = std::move(column);
  }
  for (const auto& e : s.extras) {
    ordered_json column = ordered_json::array();
    for (double x : e.values)
      column.push_back(cell_json(Cell::nullable(x)));
    series[e.name] = std::move(column);
  }
  j["series"] = std::move(series);
  return j;
}

// ---- the events table ------------------------------------------------------------------------

namespace {

// An event of a flight: its name and the series' row where it occurs.
struct Event {
  const char* name;
  std::size_t k;
};

std::size_t peak_row(const std::vector<double>& y) {
  std::size_t best = 0;
  for (std::size_t k = 1; k < y.size(); ++k) {
    if (std::isfinite(y[k]) && !(y[k] <= y[best]))
      best = k;
  }
  return best;
}

std::vector<Event> events_of(const TimeSeries& s) {
  std::vector<Event> out;
  const auto first_flight =
      std::find_if(s.phase.begin(), s.phase.end(), [](const std::string& p) { return p != "pad"; });
  if (first_flight != s.phase.begin() && first_flight != s.phase.end())
    out.push_back({"lift-off", static_cast<std::size_t>(first_flight - s.phase.begin())});
  const auto coast = std::find(s.phase.begin(), s.phase.end(), "coast");
  if (coast != s.phase.begin() && coast != s.phase.end())
    out.push_back({"burnout", static_cast<std::size_t>(coast - s.phase.begin()) - 1});
  out.push_back({"max acceleration", peak_row(s.a_m_s2)});
  out.push_back({"max-q", peak_row(s.dynamic_pressure_Pa)});
  out.push_back({"apogee", peak_row(s.h_m)});
  std::stable_sort(out.begin(), out.end(),
                   [](const Event& a, const Event& b) { return a.k < b.k; });
  return out;
}

std::vector<std::string> event_headings(const Spec& spec) {
  std::vector<std::string> h = {"case"};
  for (const std::string& p : spec.swept_paths())
    h.push_back(p);
  for (const char* name : {"strategy", "event", "t s", "altitude m", "velocity m/s", "Mach",
                           "q kPa", "accel g", "note"})
    h.emplace_back(name);
  return h;
}

}  // namespace

SimulateTable::SimulateTable(const Spec& spec)
    : swept_(spec.swept_paths().size()), table_(event_headings(spec)) {
  for (std::size_t c = 0; c < swept_ + 1; ++c)
    table_.set_numeric(c, true);
  table_.set_numeric(swept_, !spec.sweeps_motors());  // the motor's file: text
  for (std::size_t c = swept_ + 3; c < swept_ + 9; ++c)
    table_.set_numeric(c, true);
}

std::vector<std::string> SimulateTable::prefix(const Case& c, Strategy strategy) const {
  std::vector<std::string> cells = {std::to_string(c.index)};
  for (std::string& p : parameter_cells(c))
    cells.push_back(std::move(p));
  cells.emplace_back(info(strategy).title);
  return cells;
}

void SimulateTable::add(const Case& c, Strategy strategy, const Simulation& sim) {
  const TimeSeries& s = sim.series;
  if (s.size() == 0)
    return;
  for (const Event& e : events_of(s)) {
    std::vector<std::string> cells = prefix(c, strategy);
    cells.emplace_back(e.name);
    cells.push_back(cell_text(Cell::of(s.t_s[e.k]), 1, 2));
    cells.push_back(cell_text(Cell::of(s.h_m[e.k]), 1, 0));
    cells.push_back(cell_text(Cell::of(s.v_m_s[e.k]), 1, 1));
    cells.push_back(cell_text(Cell::nullable(s.mach[e.k]), 1, 2));
    cells.push_back(cell_text(Cell::of(s.dynamic_pressure_Pa[e.k]), 1e-3, 1));
    cells.push_back(cell_text(Cell::of(s.a_m_s2[e.k]), 1.0 / units::kStandardGravity, 2));
    table_.add(std::move(cells));
  }
}

void SimulateTable::add_failed(const Case& c, Strategy strategy, const std::string& error) {
  std::vector<std::string> cells = prefix(c, strategy);
  cells.resize(swept_ + 9, "-");
  cells.back() = "failed: " + error.substr(0, 100);
  table_.add(std::move(cells));
}

std::string SimulateTable::text() const {
  return table_.text();
}

}  // namespace apogee
