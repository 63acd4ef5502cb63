// What `apogee dispersion` prints, described once: a strategy's fields (kStrategyFields), the
// statistics of a quantity (kStatisticsFields) and a sample's flight (kSampleFields).

#include "apogee/io/dispersion_output.hpp"

#include <algorithm>
#include <optional>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "apogee/core/units.hpp"
#include "apogee/io/csv.hpp"
#include "apogee/io/json_writer.hpp"
#include "apogee/io/output_meta.hpp"

namespace apogee {

using nlohmann::ordered_json;

namespace {

bool failed(const StrategyDispersion& d) {
  return !d.nominal_error.empty();
}

// ---- a strategy --------------------------------------------------------------------------

using StrategyFields = Field<StrategyDispersion>;

ordered_json decision_json(const StrategyDispersion& d) {
  if (failed(d))
    return nullptr;
  if (d.schedule)
    return {{"schedule",
             {{"impulse_propellant_kg", d.schedule->impulse_kg},
              {"rows", d.schedule->t_s.size()},
              {"burn_time_s", d.schedule->t_s.back()}}},
            {"schedule_nominal_apogee_m", d.schedule_nominal_apogee_m}};
  return {{info(d.strategy).decision_key, d.decision}};
}

// The error last: the CSV writes it after the quantity's statistics.
const StrategyFields kStrategyFields[] = {
    {.csv = "strategy",
     .json = "strategy",
     .doc = "the strategy",
     .get = [](const StrategyDispersion& d) { return Cell::of_text(strategy_id(d.strategy)); }},
    {.csv = "status",
     .json = "status",
     .doc = "ok, or failed: no nominal burn to fly (error says why)",
     .get = [](const StrategyDispersion& d) { return Cell::of_text(failed(d) ? "failed" : "ok"); }},
    {.csv = "decision",
     .json = nullptr,
     .unit = "the strategy's",
     .doc = "CSV only: the nominal burn's q (m/s), mass flow (kg/s) or time scale (JSON: under "
            "its own key)",
     .get =
         [](const StrategyDispersion& d) {
           return failed(d) || d.schedule ? Cell::absent() : Cell::of(d.decision);
         }},
    {.csv = nullptr,
     .json = "decision",
     .doc = "JSON only: the nominal burn by its own key (q_m_s, mass_flow_kg_s, time_scale), or "
            "the optimal program's schedule flown open loop",
     .block = decision_json,
     .flags = kMergeBlock},
    {.csv = "nominal_apogee_m",
     .json = "nominal_apogee_m",
     .unit = "m",
     .doc = "the nominal case's optimum (the motor as it is)",
     .get =
         [](const StrategyDispersion& d) {
           return failed(d) ? Cell::absent() : Cell::of(d.nominal_apogee_m);
         }},
    {.csv = nullptr,
     .json = "samples",
     .doc = "JSON only: samples flown (count in CSV)",
     .get =
         [](const StrategyDispersion& d) {
           return failed(d) ? Cell::absent()
                            : Cell::of_count(static_cast<long long>(d.flights.size()));
         }},
    {.csv = "failed",
     .json = "failed",
     .doc = "samples whose flight failed",
     .get =
         [](const StrategyDispersion& d) {
           return failed(d) ? Cell::absent() : Cell::of_count(static_cast<long long>(d.failed));
         }},
    {.csv = nullptr,
     .json = "first_failure",
     .doc = "JSON only: the first failed sample and why (stderr says it too)",
     .get =
         [](const StrategyDispersion& d) {
           if (failed(d))
             return Cell::absent();
           return d.first_failure.empty() ? Cell::null() : Cell::of_text(d.first_failure);
         }},
    {.csv = "error",
     .json = "error",
     .doc = "why the strategy has no nominal burn",
     .get =
         [](const StrategyDispersion& d) {
           return failed(d) ? Cell::of_text(d.nominal_error) : Cell::absent();
         }},
};

// ---- the statistics of a quantity ------------------------------------------------------------

using StatisticsFields = Field<Statistics>;

template <std::size_t k>
Cell percentile_cell(const Statistics& s) {
  return Cell::of(s.percentiles[k]);
}

const StatisticsFields kStatisticsFields[] = {
    {.csv = "count",
     .json = "count",
     .doc = "samples that flew",
     .get = [](const Statistics& s) { return Cell::of_count(static_cast<long long>(s.count)); }},
    {.csv = "mean",
     .json = "mean",
     .doc = "mean",
     .get = [](const Statistics& s) { return Cell::of(s.mean); }},
    {.csv = "sd",
     .json = "sd",
     .doc = "standard deviation (n - 1)",
     .get = [](const Statistics& s) { return Cell::of(s.sd); }},
    {.csv = "sem",
     .json = "sem",
     .doc = "standard error of the mean",
     .get = [](const Statistics& s) { return Cell::of(s.sem); }},
    {.csv = "p1", .json = "p1", .doc = "1st percentile (type 7)", .get = percentile_cell<0>},
    {.csv = "p5", .json = "p5", .doc = "5th percentile", .get = percentile_cell<1>},
    {.csv = "p10", .json = "p10", .doc = "10th percentile", .get = percentile_cell<2>},
    {.csv = "p50", .json = "p50", .doc = "median", .get = percentile_cell<3>},
    {.csv = "p90", .json = "p90", .doc = "90th percentile", .get = percentile_cell<4>},
    {.csv = "p95", .json = "p95", .doc = "95th percentile", .get = percentile_cell<5>},
    {.csv = "p99", .json = "p99", .doc = "99th percentile", .get = percentile_cell<6>},
};
static_assert(kPercentiles.size() == 7, "one field a percentile");

struct Quantity {
  const char* name = nullptr;  // its key, with its unit
  const std::optional<Statistics> StrategyDispersion::*stats = nullptr;
  bool plane = false;  // the launch plane's: written only where it has statistics
};
constexpr Quantity kQuantities[] = {
    {"apogee_m", &StrategyDispersion::apogee},
    {"max_dynamic_pressure_Pa", &StrategyDispersion::max_dynamic_pressure},
    {"max_acceleration_m_s2", &StrategyDispersion::max_acceleration},
    {"downrange_at_apogee_m", &StrategyDispersion::downrange_at_apogee, true},
    {"impact_range_m", &StrategyDispersion::impact_range, true},
};

// Whether the strategy's output has a row of `q` (the launch plane's only where flown there).
bool written(const StrategyDispersion& d, const Quantity& q) {
  return !q.plane || (d.*q.stats).has_value();
}

// ---- a sample's flight -----------------------------------------------------------------------

const Field<SampleFlight> kSampleFields[] = {
    {.csv = "apogee_m",
     .json = "apogee_m",
     .unit = "m",
     .doc = "the sample's apogee",
     .get = [](const SampleFlight& f) { return f.ok ? Cell::of(f.apogee_m) : Cell::absent(); }},
    {.csv = "max_dynamic_pressure_Pa",
     .json = "max_dynamic_pressure_Pa",
     .unit = "Pa",
     .doc = "its peak dynamic pressure",
     .get =
         [](const SampleFlight& f) {
           return f.ok ? Cell::nullable(f.loads.dynamic_pressure_Pa.value) : Cell::absent();
         }},
    {.csv = "max_acceleration_m_s2",
     .json = "max_acceleration_m_s2",
     .unit = "m/s^2",
     .doc = "its peak sensed acceleration",
     .get =
         [](const SampleFlight& f) {
           return f.ok ? Cell::nullable(f.loads.acceleration_m_s2.value) : Cell::absent();
         }},
    {.csv = nullptr,
     .json = "status",
     .doc = "JSON only: failed (the CSV's error says so)",
     .get = [](const SampleFlight& f) { return f.ok ? Cell::absent() : Cell::of_text("failed"); }},
    {.csv = "error",
     .json = "error",
     .doc = "why the sample's flight failed",
     .get = [](const SampleFlight& f) { return f.ok ? Cell::absent() : Cell::of_text(f.error); }},
};

ordered_json robust_json(const StrategyDispersion& d, const RobustBurn& robust) {
  return {{"percentile", robust.percentile},
          {info(d.strategy).decision_key, robust.decision},
          {"percentile_apogee_m", robust.percentile_apogee_m},
          {"nominal_decision_percentile_apogee_m", robust.nominal_percentile_apogee_m},
          {"nominal_apogee_m", robust.nominal_apogee_m},
          {"nominal_apogee_cost_m", robust.nominal_cost_m},
          {"search_evaluations", robust.search.evaluations}};
}

}  // namespace

std::span<const Field<StrategyDispersion>> dispersion_strategy_fields() {
  return kStrategyFields;
}
std::span<const Field<Statistics>> dispersion_statistics_fields() {
  return kStatisticsFields;
}
std::span<const Field<SampleFlight>> dispersion_sample_fields() {
  return kSampleFields;
}

ordered_json dispersion_json(const Spec& spec, const DispersionRun& run,
                             const DispersionResult& r) {
  ordered_json meta = meta_json(spec, kDispersionSchema);
  const DispersionSettings& s = run.settings;
  meta["samples"] = s.samples;
  meta["seed"] = s.seed;
  meta["first_sample"] = r.indices.empty() ? s.first : r.indices.front();
  meta["sample_count"] = r.indices.size();
  ordered_json vary = ordered_json::array();
  for (const Variation& v : s.vary)
    vary.push_back({{"path", v.path}, {"distribution", to_string(v.distribution)}});
  meta["vary"] = vary;
  meta["burn"] =
      "each strategy's decision fixed at the nominal case's optimum (the motor as it is), flown "
      "on every sample's case";
  ordered_json strategies = ordered_json::array();
  for (const StrategyDispersion& d : r.strategies) {
    ordered_json j = fields_json(std::span(kStrategyFields), d, "");
    if (!failed(d)) {
      for (const Quantity& q : kQuantities) {
        if (!written(d, q))
          continue;
        const auto& stats = d.*q.stats;
        j[q.name] =
            stats ? fields_json(std::span(kStatisticsFields), *stats, "") : ordered_json(nullptr);
      }
    }
    for (const auto& [strategy, robust] : run.robust) {
      if (strategy == d.strategy)
        j["robust"] = robust_json(d, robust);
    }
    strategies.push_back(std::move(j));
  }
  return {{"meta", meta}, {"strategies", strategies}};
}

std::string dispersion_csv(const DispersionResult& r) {
  // The strategy's fields, the quantity and its statistics, then the strategy's error (last).
  const auto strategy = std::span(kStrategyFields).first(std::size(kStrategyFields) - 1);
  const auto error = std::span(kStrategyFields).last(1);
  const auto stats = std::span(kStatisticsFields);
  std::string out = fields_csv_header(strategy).substr(1) + ",quantity" + fields_csv_header(stats) +
                    fields_csv_header(error) + "\n";
  for (const StrategyDispersion& d : r.strategies) {
    std::string head;
    append_fields_csv(head, strategy, d);
    head.erase(0, 1);  // the leading comma
    std::string tail;
    append_fields_csv(tail, error, d);
    if (failed(d)) {
      out += head;
      out.append(stats.size() + 1, ',');
      out += tail;
      out += '\n';
      continue;
    }
    for (const Quantity& q : kQuantities) {
      if (!written(d, q))
        continue;
      out += head;
      out += ',';
      out += q.name;
      if (const auto& st = d.*q.stats)
        append_fields_csv(out, stats, *st);
      else
        out += std::string(stats.size(), ',');
      out += tail;
      out += '\n';
    }
  }
  return out;
}

namespace {

// The table's cells of a quantity's statistics: mean, sd, p5, p50 (with `median`) and p95, in
// metres; "-" without statistics.
void append_statistics(std::vector<std::string>& row, const std::optional<Statistics>& x,
                       bool median) {
  const std::size_t p5 = 1, p50 = 3, p95 = 5;  // indices in kPercentiles
  static_assert(kPercentiles[p5] == 5 && kPercentiles[p50] == 50 && kPercentiles[p95] == 95);
  auto cell = [&](double v) { return x ? cell_text(Cell::of(v), 1, 0) : std::string("-"); };
  const Statistics s = x.value_or(Statistics{});
  row.push_back(cell(s.mean));
  row.push_back(cell(s.sd));
  row.push_back(cell(s.percentiles[p5]));
  if (median)
    row.push_back(cell(s.percentiles[p50]));
  row.push_back(cell(s.percentiles[p95]));
}

}  // namespace

// A flight in the launch plane's table adds the landing point: the impact range's mean, sd and
// its 5th and 95th percentiles (the range safety's question), where a strategy has them.
std::string dispersion_table(const DispersionResult& r) {
  const bool plane = std::any_of(r.strategies.begin(), r.strategies.end(),
                                 [](const StrategyDispersion& d) { return d.impact_range; });
  std::vector<std::string> headings = {
      "strategy", "decision", "nominal apogee m", "mean m", "sd m", "p5 m", "p50 m", "p95 m"};
  if (plane)
    headings.insert(headings.end(),
                    {"impact mean m", "impact sd m", "impact p5 m", "impact p95 m"});
  headings.insert(headings.end(), {"failed", "note"});
  const std::size_t stats_end = headings.size() - 1;  // the numeric columns end before "note"
  TextTable t(headings);
  for (std::size_t c = 1; c < stats_end; ++c)
    t.set_numeric(c, true);
  for (const StrategyDispersion& d : r.strategies) {
    const StrategyInfo& s = info(d.strategy);
    if (failed(d)) {
      std::vector<std::string> row(headings.size(), "-");
      row.front() = s.title;
      row.back() = "failed: " + d.nominal_error.substr(0, 100);
      t.add(std::move(row));
      continue;
    }
    const std::string decision =
        d.schedule ? "schedule"
                   : fmt::format("{:.4g} {}", d.decision, s.decision_unit ? s.decision_unit : "");
    std::vector<std::string> row = {s.title, decision,
                                    cell_text(Cell::of(d.nominal_apogee_m), 1, 0)};
    append_statistics(row, d.apogee, true);
    if (plane)
      append_statistics(row, d.impact_range, false);
    row.push_back(fmt::format("{} of {}", d.failed, d.flights.size()));
    row.push_back(d.first_failure.empty() ? "-" : d.first_failure.substr(0, 100));
    t.add(std::move(row));
  }
  return t.text();
}

std::string samples_jsonl(const DispersionResult& r) {
  std::string out;
  for (std::size_t k = 0; k < r.indices.size(); ++k) {
    ordered_json j;
    j["sample"] = r.indices[k];
    ordered_json values;
    for (const auto& [path, value] : r.values[k])
      values[path] = value;
    j["values"] = values;
    for (const StrategyDispersion& d : r.strategies) {
      if (!failed(d))
        j[strategy_id(d.strategy)] = fields_json(std::span(kSampleFields), d.flights[k], "");
    }
    out += to_json_text(j, -1) + '\n';
  }
  return out;
}

std::string samples_csv(const DispersionResult& r) {
  std::string out = "sample";
  if (!r.values.empty()) {
    for (const auto& [path, value] : r.values.front()) {
      out += ',';
      append_csv_field(out, path);
    }
  }
  for (const StrategyDispersion& d : r.strategies) {
    if (failed(d))
      continue;
    for (const Field<SampleFlight>& f : kSampleFields) {
      if (f.csv)
        out += fmt::format(",{}_{}", strategy_id(d.strategy), f.csv);
    }
  }
  out += '\n';
  for (std::size_t k = 0; k < r.indices.size(); ++k) {
    out += std::to_string(r.indices[k]);
    for (const auto& [path, value] : r.values[k]) {
      out += ',';
      append_number(out, value);
    }
    for (const StrategyDispersion& d : r.strategies) {
      if (!failed(d))
        append_fields_csv(out, std::span(kSampleFields), d.flights[k]);
    }
    out += '\n';
  }
  return out;
}

}  // namespace apogee
