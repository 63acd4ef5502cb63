// The writers of `apogee optimize`: each case's JSON object, its CSV rows and those of a case that
// failed as a whole, all from the description (optimize_fields.cpp), after the check that no
// field of a result is a number that is not finite.

#include "apogee/io/optimize_output.hpp"

#include <cmath>

#include <fmt/format.h>

#include "apogee/io/output_meta.hpp"
#include "optimize_parts.hpp"

namespace apogee {

using nlohmann::ordered_json;
using Row = OptimizeRow;

namespace {

bool all_finite(const ordered_json& j) {
  if (j.is_number_float())
    return std::isfinite(j.get<double>());
  if (j.is_structured()) {
    for (const auto& e : j)
      if (!all_finite(e))
        return false;
  }
  return true;
}

// The first field of the row whose number is not finite, or nullptr.
const char* non_finite_field(const Row& row, bool json_blocks) {
  for (const Field<Row>& f : optimize_fields()) {
    if (f.block) {
      if (json_blocks && !all_finite(f.block(row)))
        return f.json;
      continue;
    }
    const Cell c = f.get(row);
    if (c.kind == Cell::Kind::kNumber && !std::isfinite(c.number))
      return f.json ? f.json : f.csv;
  }
  return nullptr;
}

}  // namespace

std::size_t fail_non_finite(CaseResult& r, bool json_blocks) {
  std::size_t turned = 0;
  auto check = [&](std::optional<StrategyOutcome>& outcome, double h_opt) {
    if (!outcome || outcome->status() == StrategyStatus::kFailed)
      return;
    for (const Row& row : rows_of(*outcome, h_opt, r.launch_altitude_m)) {
      if (const char* field = non_finite_field(row, json_blocks)) {
        outcome->value =
            fmt::format("the result is not a finite number: {} of {}", field, row.name);
        ++turned;
        return;
      }
    }
  };
  // The optimal program first: the others' fractions divide by its apogee.
  check(r.outcomes[static_cast<std::size_t>(Strategy::kOptimal)], optimize_parts::kNotComputed);
  const double h_opt = optimize_parts::optimal_apogee_of(r);
  for (auto& outcome : r.outcomes)
    check(outcome, h_opt);
  return turned;
}

ordered_json optimum_json(const Case& c, const CaseResult& r) {
  ordered_json j = case_head_json(c, r.failed() ? "failed" : "ok");
  j["derived"] = derived_json(c.spec, r.models);
  const std::vector<Row> rows = rows_of(r);
  for (const Row& row : rows) {
    if (!row.best)
      j[row.name] = optimize_parts::row_json(row);
  }
  return j;
}

ordered_json optimal_json(const OptimalProgram& o) {
  return optimize_parts::row_json(optimize_parts::program_row(o));
}

ordered_json failed_case_json(const Case& c, const std::string& error) {
  ordered_json j = case_head_json(c, "failed");
  j["error"] = error;
  return j;
}

namespace {

// The fields a run's CSV leaves out: the launch plane's unless its spec flies in the plane.
unsigned left_out(const ModelSpec& models) {
  return models.plane ? 0U : static_cast<unsigned>(kPlaneOnly);
}

}  // namespace

std::string optimum_csv_header(const Spec& spec) {
  return "case" + swept_csv_names(spec) + ",strategy" +
         fields_csv_header(optimize_fields(), spec.flies_in_plane() ? 0U : kPlaneOnly) + "\n";
}

std::string optimum_csv_rows(const Case& c, const CaseResult& r) {
  const std::string prefix = csv_case_prefix(c);
  std::string out;
  out.reserve(1024);
  for (const Row& row : rows_of(r)) {
    out += prefix;
    out += ',';
    out += row.name;
    append_fields_csv(out, optimize_fields(), row, left_out(c.spec.models));
    out += '\n';
  }
  return out;
}

std::string failed_case_csv_rows(const Case& c, const StrategySet& selection,
                                 const std::string& error) {
  std::string out;
  for (const Strategy s : selection.list()) {
    if (info(s).needs_motor && !c.spec.motor)
      continue;
    Row row;
    row.strategy = s;
    row.name = info(s).json_name;
    row.status = StrategyStatus::kFailed;
    row.error = error;
    out += csv_case_prefix(c) + "," + row.name;
    append_fields_csv(out, optimize_fields(), row, left_out(c.spec.models));
    out += '\n';
  }
  return out;
}

}  // namespace apogee
