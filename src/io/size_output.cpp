// What `apogee size` prints, described once (kSizeFields).

#include "apogee/io/size_output.hpp"

#include <fmt/format.h>

#include "apogee/io/output_meta.hpp"

namespace apogee {

using nlohmann::ordered_json;

namespace {

template <class Get>
Cell answer(const SizeRow& r, Get get) {
  return r.result->ok() ? get(*r.result) : Cell::absent();
}

const Field<SizeRow> kSizeFields[] = {
    {.csv = "strategy", .json = "strategy", .doc = "the strategy",
     .get = [](const SizeRow& r) { return Cell::of_text(strategy_id(r.result->strategy)); }},
    {.csv = "status", .json = "status", .doc = "ok, or failed: no value (error says why)",
     .get = [](const SizeRow& r) { return Cell::of_text(r.result->ok() ? "ok" : "failed"); }},
    {.csv = "solve_for", .json = nullptr, .doc = "CSV only: the leaf sized (JSON: solve_for)",
     .get = [](const SizeRow& r) { return Cell::of_text(r.question->path); }},
    {.csv = "target_apogee_m", .json = nullptr, .unit = "m",
     .doc = "CSV only: the target (JSON: target_apogee_m)",
     .get = [](const SizeRow& r) { return Cell::of(r.question->target_m); }},
    {.csv = "value", .json = "value", .unit = "the leaf's",
     .doc = "the leaf's value at which the strategy's apogee is the target",
     .get = [](const SizeRow& r) {
       return answer(r, [](const SizingResult& s) { return Cell::of(s.value); });
     }},
    {.csv = "apogee_m", .json = "apogee_m", .unit = "m",
     .doc = "the apogee flown at that value (the target within apogee_tolerance_m)",
     .get = [](const SizeRow& r) {
       return answer(r, [](const SizingResult& s) { return Cell::of(s.apogee_m); });
     }},
    {.csv = "apogee_tolerance_m", .json = "apogee_tolerance_m", .unit = "m",
     .doc = "how close the apogee at the value is checked to be to the target",
     .get = [](const SizeRow& r) {
       return answer(r, [&](const SizingResult&) {
         return Cell::of(kSizingTolerance * r.question->target_m);
       });
     }},
    {.csv = "apogee_grows_with_value", .json = "apogee_grows_with_value",
     .doc = "true: the value is the smallest that reaches the target; false: the largest",
     .get = [](const SizeRow& r) {
       return answer(r, [](const SizingResult& s) { return Cell::of_flag(s.apogee_grows); });
     }},
    {.csv = nullptr, .json = "optima_computed", .doc = "JSON only: apogees computed (bookkeeping)",
     .get = [](const SizeRow& r) { return Cell::of_count(r.result->evaluations); },
     .flags = kBookkeeping},
    {.csv = "error", .json = "error", .doc = "why the strategy has no value",
     .get = [](const SizeRow& r) {
       return r.result->ok() ? Cell::absent() : Cell::of_text(r.result->error);
     }},
};

}  // namespace

std::span<const Field<SizeRow>> size_fields() { return kSizeFields; }

ordered_json sizing_json(const Spec& spec, const SizeQuestion& q,
                         const std::vector<SizingResult>& results) {
  ordered_json strategies = ordered_json::array();
  for (const SizingResult& s : results)
    strategies.push_back(fields_json(size_fields(), SizeRow{&q, &s}, ""));
  return {{"meta", meta_json(spec, kSizeSchema)},
          {"solve_for", q.path},
          {"target_apogee_m", q.target_m},
          {"strategies", strategies}};
}

std::string sizing_csv(const SizeQuestion& q, const std::vector<SizingResult>& results) {
  std::string out = fields_csv_header(size_fields()).substr(1) + "\n";
  for (const SizingResult& s : results) {
    std::string row;
    append_fields_csv(row, size_fields(), SizeRow{&q, &s});
    out += row.substr(1) + "\n";
  }
  return out;
}

std::string sizing_table(const SizeQuestion& q, const std::vector<SizingResult>& results) {
  TextTable t({"strategy", q.path, "apogee m", "note"});
  t.set_numeric(1, true);
  t.set_numeric(2, true);
  for (const SizingResult& s : results) {
    if (!s.ok()) {
      t.add({info(s.strategy).title, "-", "-", "failed: " + s.error.substr(0, 120)});
      continue;
    }
    t.add({info(s.strategy).title, fmt::format("{:.6g}", s.value), fmt::format("{:.0f}", s.apogee_m),
           s.apogee_grows ? "the smallest value that reaches the target"
                          : "the largest value that reaches the target"});
  }
  return fmt::format("{} for a {:.6g} m apogee:\n", q.path, q.target_m) + t.text();
}

}  // namespace apogee
