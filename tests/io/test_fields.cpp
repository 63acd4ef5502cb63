// Each output described once (io/fields.hpp): every field of a description says what it is and,
// when it has only a CSV column or only a JSON path, why; and every JSON leaf of every
// strategy's object comes from exactly one field of optimize's description, on cases that take
// every path of the writers (the five optimal methods' own blocks, limits, a motor, a failure).
#include <gtest/gtest.h>

#include <map>
#include <set>
#include <string>

#include "apogee/io/report.hpp"
#include "apogee/io/spec.hpp"

namespace apogee {
namespace {

using nlohmann::ordered_json;

template <class Row, std::size_t N>
void expect_described(std::span<const Field<Row>, N> fields, const char* output) {
  std::set<std::string> csv, json;
  for (const Field<Row>& f : fields) {
    const std::string doc = f.doc;
    const std::string name = f.csv ? f.csv : f.json;
    EXPECT_FALSE(doc.empty()) << output << ": " << name;
    // "JSON only: why" (or "CSV only: why"), the reason after the colon.
    auto says_why = [&](const char* only) {
      const auto at = doc.find(std::string(only) + ": ");
      return at != std::string::npos && doc.size() > at + std::string(only).size() + 4;
    };
    if (f.json && !f.csv) {
      EXPECT_TRUE(says_why("JSON only"))
          << output << ": " << name << " has no CSV column and its doc does not say why: " << doc;
    }
    if (f.csv && !f.json) {
      EXPECT_TRUE(says_why("CSV only"))
          << output << ": " << name << " has no JSON path and its doc does not say why: " << doc;
    }
    if (f.csv) {
      EXPECT_TRUE(csv.insert(f.csv).second) << output << ": two columns " << f.csv;
    }
    if (f.json && !(f.flags & kMergeBlock)) {
      EXPECT_TRUE(json.insert(f.json).second) << output << ": two fields at " << f.json;
    }
    EXPECT_TRUE((f.get != nullptr) != (f.block != nullptr)) << output << ": " << name;
    EXPECT_TRUE(!f.block || !f.csv) << output << ": a block has no CSV column: " << name;
  }
}

TEST(OutputFields, EveryFieldSaysWhatItIsAndWhyItHasOneFormOnly) {
  expect_described(optimize_fields(), "optimize");
  expect_described(series_fields(), "simulate (series)");
  expect_described(summary_fields(), "simulate (summary)");
  expect_described(curve_fields(), "curve");
  expect_described(size_fields(), "size");
}

// The leaves of a JSON value under `prefix` ("a.b", arrays as one leaf: their elements are the
// array's own).
void leaves(const ordered_json& j, const std::string& prefix, std::set<std::string>& out) {
  if (j.is_object() && !j.empty()) {
    for (const auto& [k, v] : j.items())
      leaves(v, prefix.empty() ? k : prefix + "." + k, out);
    return;
  }
  out.insert(prefix);
}

std::string resolved(std::string path, const std::string& unit) {
  if (const auto u = path.find("{unit}"); u != std::string::npos)
    path.replace(u, 6, unit);
  return path;
}

// Every leaf of the row's JSON object comes from one field: a column's path, or a JSON-only
// block's leaves.
void expect_accounted(const OptimizeRow& row) {
  const char* u = info(row.strategy).unit_suffix;
  const std::string unit = u ? u : "";
  std::set<std::string> written;
  leaves(fields_json(optimize_fields(), row, unit), "", written);
  std::multiset<std::string> from_fields;
  for (const Field<OptimizeRow>& f : optimize_fields()) {
    if (f.block) {
      const ordered_json v = f.block(row);
      if (v.is_null())
        continue;
      std::set<std::string> block;
      leaves(v, (f.flags & kMergeBlock) ? "" : resolved(f.json, unit), block);
      from_fields.insert(block.begin(), block.end());
    } else if (f.json && f.get(row).kind != Cell::Kind::kAbsent) {
      from_fields.insert(resolved(f.json, unit));
    }
  }
  for (const std::string& leaf : written)
    EXPECT_EQ(from_fields.count(leaf), 1u) << row.name << ": " << leaf;
  EXPECT_EQ(from_fields.size(), written.size()) << row.name << ": a field wrote nothing";
}

CaseResult solved(const std::string& config, const std::vector<std::string>& sets) {
  const std::string path = config.empty() ? "" : std::string(APOGEE_SOURCE_DIR) + "/" + config;
  const Spec spec = path.empty() ? Spec::paper_default(sets) : Spec::from_file(path, sets);
  CaseResult r = solve_case(spec.at(0).spec);
  fail_non_finite(r, true);
  return r;
}

TEST(OutputFields, EveryJsonLeafOfEveryStrategyComesFromOneField) {
  const std::vector<std::pair<std::string, std::vector<std::string>>> cases = {
      {"", {"vehicle.mass_ratio=4"}},                                           // closed forms
      {"", {"vehicle.mass_ratio=4", "vehicle.max_dynamic_pressure_Pa=50000"}},  // max-q
      {"", {"vehicle.mass_ratio=4", "vehicle.drag_coefficient=0"}},             // a failed strategy
      {"configs/us1976.json", {"vehicle.mass_ratio=4"}},                        // indirect
      {"configs/us1976.json", {"vehicle.mass_ratio=4", "solver.optimal_method=both"}},
      {"configs/motor_m1670.json", {"vehicle.max_acceleration_g=10"}},  // a limited motor
  };
  std::set<std::string> methods;
  for (const auto& [config, sets] : cases) {
    const CaseResult r = solved(config, sets);
    if (const OptimalProgram* o = r.optimal())
      methods.insert(method_id(o->solution));
    for (const OptimizeRow& row : rows_of(r))
      expect_accounted(row);
  }
  EXPECT_TRUE(methods.count("semi_analytic") && methods.count("semi_analytic_max_q") &&
              methods.count("indirect"));
}

}  // namespace
}  // namespace apogee
