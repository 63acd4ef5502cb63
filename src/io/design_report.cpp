#include "apogee/io/design_report.hpp"

#include <cmath>

#include <fmt/format.h>

#include "apogee/io/json_writer.hpp"
#include "apogee/io/report.hpp"

namespace apogee {

namespace {

using nlohmann::ordered_json;

// The decision's key with its unit.
const char* decision_key(Strategy s) {
  switch (s) {
    case Strategy::kConstantQ:
      return "q_m_s";
    case Strategy::kConstantMdot:
      return "mass_flow_kg_s";
    case Strategy::kThrustCurve:
      return "time_scale";
    case Strategy::kOptimal:
      break;
  }
  return "decision";
}

ordered_json statistics_json(const std::optional<Statistics>& s) {
  if (!s)
    return nullptr;
  ordered_json j = {{"count", s->count}, {"mean", s->mean}, {"sd", s->sd}, {"sem", s->sem}};
  for (std::size_t k = 0; k < kPercentiles.size(); ++k)
    j[fmt::format("p{}", kPercentiles[k])] = s->percentiles[k];
  return j;
}

struct Quantity {
  const char* name;
  const std::optional<Statistics> StrategyDispersion::*stats;
};
constexpr Quantity kQuantities[] = {
    {"apogee_m", &StrategyDispersion::apogee},
    {"max_dynamic_pressure_Pa", &StrategyDispersion::max_dynamic_pressure},
    {"max_acceleration_m_s2", &StrategyDispersion::max_acceleration},
};

}  // namespace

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
    ordered_json j;
    j["strategy"] = strategy_id(d.strategy);
    if (d.schedule) {
      j["schedule"] = {{"impulse_propellant_kg", d.schedule->impulse_kg},
                       {"rows", d.schedule->t_s.size()},
                       {"burn_time_s", d.schedule->t_s.back()}};
      j["schedule_nominal_apogee_m"] = d.schedule_nominal_apogee_m;
    } else {
      j[decision_key(d.strategy)] = d.decision;
    }
    j["nominal_apogee_m"] = d.nominal_apogee_m;
    j["samples"] = d.flights.size();
    j["failed"] = d.failed;
    j["first_failure"] =
        d.first_failure.empty() ? ordered_json(nullptr) : ordered_json(d.first_failure);
    for (const Quantity& q : kQuantities)
      j[q.name] = statistics_json(d.*q.stats);
    for (const auto& [strategy, robust] : run.robust) {
      if (strategy != d.strategy)
        continue;
      j["robust"] = {{"percentile", robust.percentile},
                     {decision_key(d.strategy), robust.decision},
                     {"percentile_apogee_m", robust.percentile_apogee_m},
                     {"nominal_decision_percentile_apogee_m", robust.nominal_percentile_apogee_m},
                     {"nominal_apogee_m", robust.nominal_apogee_m},
                     {"nominal_apogee_cost_m", robust.nominal_cost_m},
                     {"search_evaluations", robust.search.evaluations}};
    }
    strategies.push_back(std::move(j));
  }
  return {{"meta", meta}, {"strategies", strategies}};
}

std::string dispersion_csv(const DispersionResult& r) {
  std::string out = "strategy,quantity,decision,nominal_apogee_m,count,failed,mean,sd,sem";
  for (double p : kPercentiles)
    out += fmt::format(",p{}", p);
  out += '\n';
  for (const StrategyDispersion& d : r.strategies) {
    for (const Quantity& q : kQuantities) {
      const auto& s = d.*q.stats;
      out += fmt::format("{},{},{},{},{},{}", strategy_id(d.strategy), q.name,
                         format_number(d.decision), format_number(d.nominal_apogee_m),
                         s ? s->count : 0, d.failed);
      for (double x : {s ? s->mean : NAN, s ? s->sd : NAN, s ? s->sem : NAN})
        out += "," + number_or_empty(x);
      for (std::size_t k = 0; k < kPercentiles.size(); ++k)
        out += "," + (s ? format_number(s->percentiles[k]) : std::string());
      out += '\n';
    }
  }
  return out;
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
      const SampleFlight& f = d.flights[k];
      j[strategy_id(d.strategy)] =
          f.ok ? ordered_json{{"apogee_m", f.apogee_m},
                              {"max_dynamic_pressure_Pa",
                               number_or_null(f.loads.dynamic_pressure_Pa.value)},
                              {"max_acceleration_m_s2",
                               number_or_null(f.loads.acceleration_m_s2.value)}}
               : ordered_json{{"status", "failed"}, {"error", f.error}};
    }
    out += to_json_text(j, -1) + '\n';
  }
  return out;
}

std::string samples_csv(const DispersionResult& r) {
  std::string out = "sample";
  if (!r.values.empty()) {
    for (const auto& [path, value] : r.values.front())
      out += "," + path;
  }
  for (const StrategyDispersion& d : r.strategies) {
    const char* id = strategy_id(d.strategy);
    out += fmt::format(
        ",{0}_apogee_m,{0}_max_dynamic_pressure_Pa,{0}_max_acceleration_m_s2,{0}_error", id);
  }
  out += '\n';
  for (std::size_t k = 0; k < r.indices.size(); ++k) {
    out += std::to_string(r.indices[k]);
    for (const auto& [path, value] : r.values[k])
      out += "," + format_number(value);
    for (const StrategyDispersion& d : r.strategies) {
      const SampleFlight& f = d.flights[k];
      if (f.ok) {
        out += fmt::format(",{},{},{},", number_or_empty(f.apogee_m),
                           number_or_empty(f.loads.dynamic_pressure_Pa.value),
                           number_or_empty(f.loads.acceleration_m_s2.value));
      } else {
        out += ",,,," + csv_field(f.error);
      }
    }
    out += '\n';
  }
  return out;
}

ordered_json sizing_json(const Spec& spec, const std::string& path, double target_m,
                         const std::vector<SizingResult>& results) {
  ordered_json strategies = ordered_json::array();
  for (const SizingResult& s : results) {
    strategies.push_back({{"strategy", strategy_id(s.strategy)},
                          {"value", s.value},
                          {"apogee_m", s.apogee_m},
                          {"apogee_grows_with_value", s.apogee_grows},
                          {"value_on_bound", s.on_bound},
                          {"optima_computed", s.evaluations}});
  }
  return {{"meta", meta_json(spec, kSizeSchema)},
          {"solve_for", path},
          {"target_apogee_m", target_m},
          {"strategies", strategies}};
}

std::string sizing_csv(const std::string& path, double target_m,
                       const std::vector<SizingResult>& results) {
  std::string out =
      "strategy,solve_for,target_apogee_m,value,apogee_m,apogee_grows_with_value,"
      "value_on_bound\n";
  for (const SizingResult& s : results) {
    out += fmt::format("{},{},{},{},{},{},{}\n", strategy_id(s.strategy), path,
                       format_number(target_m), format_number(s.value), format_number(s.apogee_m),
                       s.apogee_grows, s.on_bound);
  }
  return out;
}

}  // namespace apogee
