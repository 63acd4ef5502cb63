// apogee compare: reading outputs (JSON, JSON Lines, CSV) and comparing them field by field.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include <fmt/format.h>

#include "apogee/core/error.hpp"
#include "apogee/io/compare.hpp"
#include "apogee/io/input_file.hpp"

namespace apogee {
namespace {

constexpr const char* kJson = R"({
  "meta": {"schema": "apogee.optimize", "tool_version": "0.1.0", "swept": ["vehicle.mass_ratio"]},
  "cases": [
    {"case": 0, "parameters": {"vehicle.mass_ratio": 4},
     "constant_q": {"apogee_m": 35447.388821233704, "search": {"status": "success", "on_bound": false,
                    "evaluations": 19}}},
    {"case": 1, "parameters": {"vehicle.mass_ratio": 6},
     "constant_q": {"apogee_m": 49829.746180986614, "search": {"status": "success", "on_bound": false,
                    "evaluations": 18}}}
  ]
}
)";

constexpr const char* kJsonl =
    R"({"meta":{"schema":"apogee.optimize","tool_version":"0.1.0","swept":["vehicle.mass_ratio"]}}
{"case":0,"parameters":{"vehicle.mass_ratio":4},"constant_q":{"apogee_m":35447.388821233704,"search":{"status":"success","on_bound":false,"evaluations":19}}}
{"case":1,"parameters":{"vehicle.mass_ratio":6},"constant_q":{"apogee_m":49829.746180986614,"search":{"status":"success","on_bound":false,"evaluations":18}}}
)";

constexpr const char* kCsv =
    "case,vehicle.mass_ratio,strategy,q_m_s,apogee_m,search_status\n"
    "0,4,constant_q,368.5454333960932,35447.388821233704,success\n"
    "0,4,constant_mdot,,33010.1524396652,success\n"
    "1,6,constant_q,407.78650020565505,49829.746180986614,converged (x tolerance reached)\n"
    "1,6,constant_mdot,,44763.26977604132,success\n";

std::string replace(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) {
    text.replace(at, from.size(), to);
  }
  return text;
}

// The machinery's tests compare every field (bookkeeping included); the default, which ignores
// the declared bookkeeping, has its own test (BookkeepingIsIgnoredByDefault).
CompareOptions all_fields() {
  CompareOptions o;
  o.ignore_bookkeeping = false;
  return o;
}

CompareResult compare_texts(const std::string& expected, const std::string& actual,
                            const CompareOptions& options = all_fields()) {
  return compare_outputs(parse_output(expected, "expected"), parse_output(actual, "actual"),
                         options);
}

//! The message of the SpecError parsing `text` throws (fails the test if none).
std::string parse_error(const std::string& text, const std::string& source = "out.txt") {
  try {
    parse_output(text, source);
  } catch (const SpecError& e) {
    EXPECT_EQ(e.source(), source);
    return e.what();
  }
  ADD_FAILURE() << "no SpecError for:\n" << text;
  return "";
}

CompareOptions ignoring(std::vector<std::string> keys) {
  CompareOptions o = all_fields();
  o.ignore = std::move(keys);
  return o;
}

const FieldValue* field(const OutputRecords& out, const std::string& label,
                        const std::string& key) {
  for (const auto& r : out.records) {
    if (r.label == label) {
      for (const auto& [k, v] : r.fields) {
        if (k == key) {
          return &v;
        }
      }
    }
  }
  return nullptr;
}

// ---- Reading ----------------------------------------------------------------------------------

TEST(CompareRead, JsonIsFlattenedByCaseAndPath) {
  const OutputRecords out = parse_output(kJson, "x.json");
  EXPECT_EQ(out.format, OutputFormat::kJson);
  ASSERT_EQ(out.records.size(), 3u);
  EXPECT_EQ(out.records[0].label, "meta");
  EXPECT_EQ(out.records[1].label, "0");
  EXPECT_EQ(out.records[2].label, "1");
  const FieldValue* apogee = field(out, "1", "constant_q.apogee_m");
  ASSERT_NE(apogee, nullptr);
  EXPECT_EQ(apogee->kind, FieldValue::Kind::kNumber);
  EXPECT_DOUBLE_EQ(apogee->number, 49829.746180986614);
  EXPECT_EQ(apogee->text, "49829.746180986614");
  ASSERT_NE(field(out, "meta", "meta.swept[0]"), nullptr);
  ASSERT_NE(field(out, "0", "parameters.vehicle.mass_ratio"), nullptr);
  EXPECT_EQ(field(out, "0", "constant_q.search.on_bound")->kind, FieldValue::Kind::kBool);
  EXPECT_EQ(field(out, "0", "case"), nullptr) << "the case number is the record's label";
}

TEST(CompareRead, JsonLinesFlattenLikeJson) {
  const OutputRecords a = parse_output(kJson, "x.json");
  const OutputRecords b = parse_output(kJsonl, "x.jsonl");
  EXPECT_EQ(b.format, OutputFormat::kJsonl);
  ASSERT_EQ(a.records.size(), b.records.size());
  for (std::size_t i = 0; i < a.records.size(); ++i) {
    EXPECT_EQ(a.records[i].label, b.records[i].label);
    ASSERT_EQ(a.records[i].fields.size(), b.records[i].fields.size());
    for (std::size_t j = 0; j < a.records[i].fields.size(); ++j) {
      EXPECT_EQ(a.records[i].fields[j].first, b.records[i].fields[j].first);
    }
  }
  EXPECT_TRUE(compare_texts(kJson, kJsonl).match());
}

TEST(CompareRead, CsvRowsAreKeyedByCaseAndStrategy) {
  const OutputRecords out = parse_output(kCsv, "x.csv");
  EXPECT_EQ(out.format, OutputFormat::kCsv);
  ASSERT_EQ(out.records.size(), 2u);
  const FieldValue* apogee = field(out, "1", "constant_mdot.apogee_m");
  ASSERT_NE(apogee, nullptr);
  EXPECT_DOUBLE_EQ(apogee->number, 44763.26977604132);
  const FieldValue* empty = field(out, "0", "constant_mdot.q_m_s");
  ASSERT_NE(empty, nullptr);
  EXPECT_EQ(empty->kind, FieldValue::Kind::kString);
  EXPECT_EQ(empty->text, "");
  EXPECT_NE(field(out, "0", "constant_q.vehicle.mass_ratio"), nullptr);
  EXPECT_EQ(field(out, "0", "constant_q.strategy"), nullptr) << "strategy is part of the key";
}

TEST(CompareRead, CsvRowsOfTimeSeriesAreIndexedWithinPhase) {
  const std::string csv =
      "case,strategy,phase,t_s,h_m\n"
      "0,constant_q,burn,0,0\n"
      "0,constant_q,burn,1,5\n"
      "0,constant_q,coast,2,9\n";
  const OutputRecords out = parse_output(csv, "s.csv");
  ASSERT_NE(field(out, "0", "constant_q.burn[1].h_m"), nullptr);
  EXPECT_DOUBLE_EQ(field(out, "0", "constant_q.burn[1].h_m")->number, 5.0);
  EXPECT_DOUBLE_EQ(field(out, "0", "constant_q.coast[0].t_s")->number, 2.0);
}

TEST(CompareRead, CsvQuotingFollowsRfc4180) {
  const std::string csv =
      "case,strategy,note,x\r\n"
      "0,constant_q,\"a, b\",1\r\n"
      "1,constant_q,\"say \"\"hi\"\"\",2\r\n"
      "2,constant_q,\"two\nlines\",3\r\n"
      "3,constant_q,\"\",4";  // no final line break
  const OutputRecords out = parse_output(csv, "q.csv");
  ASSERT_EQ(out.records.size(), 4u);
  EXPECT_EQ(field(out, "0", "constant_q.note")->text, "a, b");
  EXPECT_EQ(field(out, "1", "constant_q.note")->text, "say \"hi\"");
  EXPECT_EQ(field(out, "2", "constant_q.note")->text, "two\nlines");
  EXPECT_EQ(field(out, "3", "constant_q.note")->text, "");
  EXPECT_DOUBLE_EQ(field(out, "3", "constant_q.x")->number, 4.0);
  // A quoted number is the same number; a quoted comma is no separator.
  const std::string quoted =
      "case,strategy,note,x\n"
      "0,constant_q,\"a, b\",\"1\"\n"
      "1,constant_q,\"say \"\"hi\"\"\",2\n"
      "2,constant_q,\"two\nlines\",3\n"
      "3,constant_q,,4\n";
  EXPECT_TRUE(compare_texts(csv, quoted).match());
  const CompareResult r = compare_texts(csv, replace(quoted, "\"say \"\"hi\"\"\"", "\"say hi\""));
  ASSERT_EQ(r.differences.size(), 1u);
  EXPECT_EQ(r.differences[0].key, "constant_q.note");
  EXPECT_EQ(r.differences[0].expected, "\"say \\\"hi\\\"\"");
}

// ---- Comparing --------------------------------------------------------------------------------

TEST(Compare, IdenticalOutputsMatch) {
  for (const char* text : {kJson, kJsonl, kCsv}) {
    const CompareResult r = compare_texts(text, text);
    EXPECT_TRUE(r.match()) << text;
    EXPECT_EQ(r.cases_compared, 2u);
    EXPECT_GT(r.fields_compared, 0u);
  }
}

TEST(Compare, NumbersWithinRelativeToleranceMatch) {
  // 1e-12 relative: inside the default rtol 1e-9.
  EXPECT_TRUE(
      compare_texts(kJson, replace(kJson, "35447.388821233704", "35447.38882123374")).match());
  const std::string moved = replace(kJson, "35447.388821233704", "35482.83621");  // 1e-3
  const CompareResult r = compare_texts(kJson, moved);
  ASSERT_EQ(r.differences.size(), 1u);
  const Difference& d = r.differences[0];
  EXPECT_EQ(d.case_label, "0");
  EXPECT_EQ(d.key, "constant_q.apogee_m");
  EXPECT_EQ(d.expected, "35447.388821233704");
  EXPECT_EQ(d.actual, "35482.83621");
  ASSERT_TRUE(d.relative.has_value());
  EXPECT_NEAR(*d.relative, 1e-3, 1e-8);
  EXPECT_EQ(format_difference(d),
            "case 0  constant_q.apogee_m  expected 35447.388821233704  actual 35482.83621  rel "
            "1.0e-03");
  CompareOptions loose = all_fields();
  loose.rtol = 1e-2;
  EXPECT_TRUE(compare_texts(kJson, moved, loose).match());
}

TEST(Compare, AbsoluteToleranceAddsToRelative) {
  const std::string moved = replace(kJson, "\"evaluations\": 19", "\"evaluations\": 20");
  EXPECT_FALSE(compare_texts(kJson, moved).match());
  CompareOptions o = all_fields();
  o.atol = 1.0;
  EXPECT_TRUE(compare_texts(kJson, moved, o).match());
  o.atol = 0.5;
  EXPECT_FALSE(compare_texts(kJson, moved, o).match());
}

TEST(Compare, ToleranceIsRelativeToTheExpectedValue) {
  // |a - b| <= rtol |a|: 100 -> 110 is 10% of a; 110 -> 100 is 9.1% of a.
  const std::string a = "case,x\n0,100\n", b = "case,x\n0,110\n";
  CompareOptions o = all_fields();
  o.rtol = 0.095;
  EXPECT_FALSE(compare_texts(a, b, o).match());
  EXPECT_TRUE(compare_texts(b, a, o).match());
}

TEST(Compare, ZeroExpectedHasInfiniteRelativeDifference) {
  const CompareResult r = compare_texts("case,x\n0,0\n", "case,x\n0,1e-300\n");
  ASSERT_EQ(r.differences.size(), 1u);
  ASSERT_TRUE(r.differences[0].relative.has_value());
  EXPECT_TRUE(std::isinf(*r.differences[0].relative));
  EXPECT_NE(format_difference(r.differences[0]).find("rel inf"), std::string::npos);
  CompareOptions o = all_fields();
  o.atol = 1e-200;
  EXPECT_TRUE(compare_texts("case,x\n0,0\n", "case,x\n0,1e-300\n", o).match());
}

TEST(Compare, StringsAndBooleansMustMatchExactly) {
  CompareOptions loose = all_fields();
  loose.rtol = 1.0;
  CompareResult r = compare_texts(
      kJson, replace(kJson, "\"status\": \"success\"", "\"status\": \"Success\""), loose);
  ASSERT_EQ(r.differences.size(), 1u);
  EXPECT_EQ(r.differences[0].key, "constant_q.search.status");
  EXPECT_EQ(r.differences[0].expected, "\"success\"");
  EXPECT_EQ(r.differences[0].actual, "\"Success\"");
  EXPECT_FALSE(r.differences[0].relative.has_value());
  EXPECT_NE(format_difference(r.differences[0]).find("rel -"), std::string::npos);
  r = compare_texts(kJson, replace(kJson, "\"on_bound\": false", "\"on_bound\": true"), loose);
  ASSERT_EQ(r.differences.size(), 1u);
  EXPECT_EQ(r.differences[0].key, "constant_q.search.on_bound");
  // A number turned string is a difference, whatever the tolerance.
  r = compare_texts(kJson, replace(kJson, "\"evaluations\": 19", "\"evaluations\": \"19\""), loose);
  ASSERT_EQ(r.differences.size(), 1u);
}

TEST(Compare, MissingAndExtraCasesAreDifferences) {
  const std::string one_case = replace(kJson,
                                       R"(,
    {"case": 1, "parameters": {"vehicle.mass_ratio": 6},
     "constant_q": {"apogee_m": 49829.746180986614, "search": {"status": "success", "on_bound": false,
                    "evaluations": 18}}})",
                                       "");
  CompareResult r = compare_texts(kJson, one_case);
  ASSERT_EQ(r.differences.size(), 1u);
  EXPECT_EQ(r.differences[0].case_label, "1");
  EXPECT_EQ(r.differences[0].key, "(case)");
  EXPECT_EQ(r.differences[0].expected, "(present)");
  EXPECT_EQ(r.differences[0].actual, "(missing)");
  EXPECT_EQ(r.cases_compared, 1u);
  r = compare_texts(one_case, kJson);
  ASSERT_EQ(r.differences.size(), 1u);
  EXPECT_EQ(r.differences[0].case_label, "1");
  EXPECT_EQ(r.differences[0].actual, "(present)");
  // CSV: a missing row of a case is missing fields.
  const std::string csv_less = replace(kCsv, "1,6,constant_mdot,,44763.26977604132,success\n", "");
  r = compare_texts(kCsv, csv_less);
  EXPECT_EQ(r.differences.size(), 4u);  // vehicle.mass_ratio, q_m_s, apogee_m, search_status
  EXPECT_EQ(r.differences[0].actual, "(missing)");
}

TEST(Compare, MissingAndExtraFieldsAreDifferences) {
  const std::string extra = replace(kJson, "\"apogee_m\": 35447.388821233704,",
                                    "\"apogee_m\": 35447.388821233704, "
                                    "\"apogee_time_s\": 142.4,");
  CompareResult r = compare_texts(kJson, extra);
  ASSERT_EQ(r.differences.size(), 1u);
  EXPECT_EQ(r.differences[0].case_label, "0");
  EXPECT_EQ(r.differences[0].key, "constant_q.apogee_time_s");
  EXPECT_EQ(r.differences[0].expected, "(missing)");
  EXPECT_EQ(r.differences[0].actual, "142.4");
  r = compare_texts(extra, kJson);
  ASSERT_EQ(r.differences.size(), 1u);
  EXPECT_EQ(r.differences[0].expected, "142.4");
  EXPECT_EQ(r.differences[0].actual, "(missing)");
  // An extra CSV column is an extra field in every row.
  r = compare_texts("case,x\n0,1\n1,2\n", "case,x,y\n0,1,a\n1,2,b\n");
  EXPECT_EQ(r.differences.size(), 2u);
  // An array grown by one element.
  r = compare_texts(kJson,
                    replace(kJson, "[\"vehicle.mass_ratio\"]", "[\"vehicle.mass_ratio\", 1]"));
  ASSERT_EQ(r.differences.size(), 1u);
  EXPECT_EQ(r.differences[0].case_label, "meta");
  EXPECT_EQ(r.differences[0].key, "meta.swept[1]");
}

TEST(Compare, BookkeepingIsIgnoredByDefault) {
  // By default compare ignores the bookkeeping fields of the output's schema (what the code's
  // description flags, bookkeeping_fields; for CSV every schema's), not the results.
  const std::string diary =
      replace(replace(kJson, "\"evaluations\": 19", "\"evaluations\": 25"),
              "\"status\": \"success\"", "\"status\": \"converged (x tolerance reached)\"");
  EXPECT_EQ(compare_texts(kJson, diary).differences.size(), 2u);  // all fields
  EXPECT_TRUE(compare_texts(kJson, diary, CompareOptions{}).match());
  const std::string result = replace(kJson, "35447.388821233704", "35447.5");
  EXPECT_FALSE(compare_texts(kJson, result, CompareOptions{}).match());
  // The file's own list does not widen what is ignored: the code's description of the schema
  // decides (a regenerated file that declared apogee_m bookkeeping would hide every apogee).
  const std::string declared =
      replace(kJson, "\"swept\":", "\"bookkeeping\": [\"apogee_m\"], \"swept\":");
  EXPECT_FALSE(
      compare_texts(declared, replace(declared, "35447.388821233704", "35447.5"), CompareOptions{})
          .match());
  EXPECT_TRUE(compare_texts(declared,
                            replace(declared, "\"evaluations\": 19", "\"evaluations\": 25"),
                            CompareOptions{})
                  .match());
}

TEST(Compare, ToolVersionIsIgnored) {
  const std::string newer = replace(kJson, "\"0.1.0\"", "\"0.2.0\"");
  EXPECT_TRUE(compare_texts(kJson, newer).match());
  EXPECT_TRUE(is_ignored("meta.tool_version", {}));
  EXPECT_FALSE(is_ignored("meta.schema", {}));
}

TEST(Compare, IgnoreMatchesARunOfComponentsAnywhere) {
  const std::string changed = replace(replace(kJson, "\"evaluations\": 19", "\"evaluations\": 25"),
                                      "\"tool_version\"", "\"tool\": \"x\", \"tool_version\"");
  EXPECT_EQ(compare_texts(kJson, changed).differences.size(), 2u);
  CompareOptions o = all_fields();
  o.ignore = {"evaluations", "meta.tool"};  // a name anywhere; a full path
  EXPECT_TRUE(compare_texts(kJson, changed, o).match());
  o.ignore = {"constant_q.search.evaluations", "tool"};
  EXPECT_TRUE(compare_texts(kJson, changed, o).match());
  o.ignore = {"constant_q.search", "meta"};  // what lies below a path
  EXPECT_TRUE(compare_texts(kJson, changed, o).match());
  o.ignore = {"search.evaluations"};  // components at the end
  EXPECT_EQ(compare_texts(kJson, changed, o).differences.size(), 1u);
  o.ignore = {"q.search.evaluations"};  // not at a component boundary
  EXPECT_EQ(compare_texts(kJson, changed, o).differences.size(), 2u);
  // Ignoring also hides a missing or extra field.
  o.ignore = {"apogee_time_s"};
  EXPECT_TRUE(compare_texts(kJson,
                            replace(kJson, "\"apogee_m\": 35447.388821233704,",
                                    "\"apogee_m\": 35447.388821233704, \"apogee_time_s\": 1,"),
                            o)
                  .match());
  // A run of components anywhere: at the start, inside, at the end, or all of them.
  EXPECT_TRUE(key_matches("constant_q.loads.max_mach", "loads"));
  EXPECT_TRUE(key_matches("optimal.limits.unconstrained.loads.max_mach", "loads"));
  EXPECT_TRUE(key_matches("x.search.status", "search.status"));
  EXPECT_TRUE(key_matches("constant_q.limits.unconstrained.loads.max_mach", "unconstrained.loads"));
  EXPECT_FALSE(
      key_matches("constant_q.limits.unconstrained.loads", "limits.loads"));  // not consecutive
  EXPECT_FALSE(key_matches("constant_q.loads_max", "loads"));  // whole components only
  EXPECT_FALSE(key_matches("constant_q.reloads", "loads"));
  // Array indices: ignored unless the pattern gives them.
  EXPECT_TRUE(is_ignored("series.t_s[3]", ignoring({"series.t_s"})));
  EXPECT_TRUE(is_ignored("series.t_s[3]", ignoring({"t_s"})));
  EXPECT_TRUE(is_ignored("constant_q.burn[2].t_s", ignoring({"t_s"})));
  EXPECT_TRUE(is_ignored("constant_q.burn[2].t_s", ignoring({"burn.t_s"})));
  EXPECT_TRUE(key_matches("series.t_s[3]", "t_s[3]"));
  EXPECT_FALSE(key_matches("series.t_s[4]", "t_s[3]"));
  EXPECT_FALSE(is_ignored("series.t_s_end", ignoring({"series.t_s"})));
  // A key's empty component (a dotted JSON key "a.") stops nothing else from matching.
  EXPECT_TRUE(key_matches("x..loads.max_mach", "loads"));
  // Patterns that name nothing.
  for (const char* bad : {"", ".", "a..b", ".loads", "loads.", "[3]"})
    EXPECT_FALSE(key_matches("a.b.loads.max", bad)) << bad;
}

TEST(Compare, FieldToleranceLongestMatchWins) {
  // apogee_m moved by 1e-6 relative: fails at the default rtol, passes with its own tolerance.
  const std::string moved =
      replace(kJson, "\"apogee_m\": 35447.388821233704", "\"apogee_m\": 35447.42426862254");
  EXPECT_EQ(compare_texts(kJson, moved).differences.size(), 1u);
  CompareOptions o = all_fields();
  o.field_rtol = {{"apogee_m", 2e-6}};
  EXPECT_TRUE(compare_texts(kJson, moved, o).match());
  o.field_rtol = {{"constant_q", 2e-6}, {"constant_q.apogee_m", 1e-9}};  // the longer key wins
  EXPECT_EQ(compare_texts(kJson, moved, o).differences.size(), 1u);
  o.field_rtol = {{"constant_q", 1e-9}, {"constant_q.apogee_m", 2e-6}};
  EXPECT_TRUE(compare_texts(kJson, moved, o).match());
  EXPECT_DOUBLE_EQ(rtol_of("constant_mdot.apogee_m", o), o.rtol);  // no match: the default
  // Specificity counts components, wherever they match; equally specific: the last given.
  o.field_rtol = {{"loads", 1e-2}, {"loads.max_mach", 1e-3}, {"max_mach", 1e-4}};
  EXPECT_DOUBLE_EQ(rtol_of("optimal.loads.max_mach", o), 1e-3);
  EXPECT_DOUBLE_EQ(rtol_of("optimal.loads.max_thrust_N", o), 1e-2);
  EXPECT_DOUBLE_EQ(rtol_of("optimal.max_mach", o), 1e-4);
  o.field_rtol = {{"apogee_m", 1e-3}, {"apogee_m", 1e-5}};
  EXPECT_DOUBLE_EQ(rtol_of("constant_q.apogee_m", o), 1e-5);
}

// ---- Error estimates --------------------------------------------------------------------------

// An optimize case whose constant-q apogee has an error estimate `estimate`, at `apogee`.
std::string with_estimate(const std::string& apogee, const std::string& estimate) {
  return fmt::format(R"({{"meta": {{"schema": "apogee.optimize"}}, "cases": [
    {{"case": 0, "constant_q": {{"coast_altitude_m": 3414.1, "apogee_m": {},
      "apogee_error_estimate_m": {}}}}}]}})",
                     apogee, estimate);
}

TEST(CompareEstimates, AnErrorEstimateWidensItsFieldsTolerance) {
  // An apogee with an error estimate of 0.4 m is not different at 0.1 m: the tolerance is
  // max(atol + rtol |a|, 3 x 0.4 m) = 1.2 m.
  const std::string e = with_estimate("35447.3888", "0.4");
  EXPECT_TRUE(compare_texts(e, with_estimate("35447.4888", "0.4")).match());
  EXPECT_TRUE(compare_texts(e, with_estimate("35448.5887", "0.4")).match());     // 1.1999 m
  const CompareResult r = compare_texts(e, with_estimate("35448.5889", "0.4"));  // 1.2001 m
  ASSERT_EQ(r.differences.size(), 1u);
  EXPECT_EQ(r.differences[0].key, "constant_q.apogee_m");
  // The larger of the two files' estimates: 0.8 m within 3 x 0.4 m, not within 3 x 0.04 m (the
  // estimates themselves let through by a tolerance of their own).
  CompareOptions loose_estimates = all_fields();
  loose_estimates.field_rtol = {{"apogee_error_estimate_m", 10.0}};
  EXPECT_TRUE(compare_texts(with_estimate("35447.3888", "0.04"), with_estimate("35448.1888", "0.4"),
                            loose_estimates)
                  .match());
  EXPECT_TRUE(compare_texts(with_estimate("35447.3888", "0.4"), with_estimate("35448.1888", "0.04"),
                            loose_estimates)
                  .match());
  EXPECT_FALSE(
      compare_texts(with_estimate("35447.3888", "0.04"), with_estimate("35448.1888", "0.04"))
          .match());
  // A negative estimate counts by its size; a zero one widens nothing.
  EXPECT_TRUE(
      compare_texts(with_estimate("35447.3888", "-0.4"), with_estimate("35447.4888", "-0.4"))
          .match());
  EXPECT_FALSE(
      compare_texts(with_estimate("35447.3888", "0"), with_estimate("35447.3889", "0")).match());
  // Off: every number at its own tolerance.
  CompareOptions off = all_fields();
  off.use_error_estimates = false;
  EXPECT_FALSE(compare_texts(e, with_estimate("35447.4888", "0.4"), off).match());
}

TEST(CompareEstimates, AnEstimateCoversItsOwnFieldOnly) {
  // The coast altitude beside the apogee has no estimate of its own: 0.1 m is a difference.
  const std::string e = with_estimate("35447.3888", "0.4");
  const CompareResult r = compare_texts(e, replace(e, "3414.1", "3414.2"));
  ASSERT_EQ(r.differences.size(), 1u);
  EXPECT_EQ(r.differences[0].key, "constant_q.coast_altitude_m");
  EXPECT_EQ(estimated_key("constant_q.apogee_error_estimate_m"), "constant_q.apogee_m");
  EXPECT_EQ(estimated_key("constant_q.implicit_scheme.apogee_error_estimate_m"),
            "constant_q.implicit_scheme.apogee_m");
  EXPECT_EQ(estimated_key("apogee_error_estimate_m"), "apogee_m");
  EXPECT_EQ(estimated_key("constant_q.apogee_m"), "");
  EXPECT_EQ(estimated_key("x_error_estimate.apogee_m"), "") << "only the last component";
  EXPECT_EQ(estimated_key("_error_estimate_m"), "") << "no field named";
}

TEST(CompareEstimates, EstimatesMatchWithinTheirFieldsTolerance) {
  // Two estimates of one apogee agree when they differ by no more than the apogee's own
  // tolerance: 0.4 and 0.5 m at rtol 1e-9 (35 um) differ; at rtol 1e-5 (0.35 m) they match.
  const std::string e = with_estimate("35447.3888", "0.4");
  const std::string a = with_estimate("35447.3888", "0.5");
  const CompareResult r = compare_texts(e, a);
  ASSERT_EQ(r.differences.size(), 1u);
  EXPECT_EQ(r.differences[0].key, "constant_q.apogee_error_estimate_m");
  CompareOptions o = all_fields();
  o.rtol = 1e-5;
  EXPECT_TRUE(compare_texts(e, a, o).match());
  // ... with the apogee's own --tol.
  o = all_fields();
  o.field_rtol = {{"apogee_m", 1e-5}};
  EXPECT_TRUE(compare_texts(e, a, o).match());
  // An estimate at round-off (0 against 1.5e-11 m) is no difference at any useful tolerance.
  EXPECT_TRUE(compare_texts(with_estimate("35447.3888", "0"),
                            with_estimate("35447.3888", "1.4551915228366852e-11"))
                  .match());
  // CSV: the estimate column beside the apogee column of the same row.
  const std::string csv =
      "case,strategy,apogee_m,apogee_error_estimate_m\n0,constant_q,35447.3888,0.4\n"
      "0,constant_mdot,33010.15,0.37\n";
  EXPECT_TRUE(compare_texts(csv, replace(csv, "35447.3888", "35447.9")).match());
  EXPECT_FALSE(compare_texts(csv, replace(csv, "33010.15", "33011.3")).match());  // 1.15 > 1.11
}

// ---- Numbers inside strings -------------------------------------------------------------------

TEST(CompareText, NumbersInsideStringsMatchWithinTheFieldsTolerance) {
  const std::string csv =
      "case,strategy,error\n0,constant_mdot,the peak acceleration is 400 g (above 100 g)\n";
  const std::string near = replace(csv, "400 g", "400.0001 g");  // 2.5e-7
  EXPECT_FALSE(compare_texts(csv, near).match());
  CompareOptions o = all_fields();
  o.rtol = 1e-6;
  EXPECT_TRUE(compare_texts(csv, near, o).match());
  o = all_fields();
  o.field_rtol = {{"error", 1e-6}};
  EXPECT_TRUE(compare_texts(csv, near, o).match());
  // The difference shows the largest relative difference of the numbers.
  const CompareResult r = compare_texts(csv, replace(csv, "400 g", "404 g"));
  ASSERT_EQ(r.differences.size(), 1u);
  ASSERT_TRUE(r.differences[0].relative.has_value());
  EXPECT_NEAR(*r.differences[0].relative, 0.01, 1e-12);
  // Other text, or another count of numbers, is a difference whatever the tolerance.
  o.rtol = 1.0;
  EXPECT_FALSE(compare_texts(csv, replace(csv, "above", "over"), o).match());
  EXPECT_FALSE(compare_texts(csv, replace(csv, "(above 100 g)", "(above g)"), o).match());
  EXPECT_FALSE(compare_texts(csv, replace(csv, "400 g", "400 1 g"), o).match());
}

TEST(CompareText, WhatCountsAsANumber) {
  auto same_words = [](const char* a, const char* b) {
    return compare_text_numbers(a, b, 1.0, 0.0).same_words;
  };
  auto within = [](const char* a, const char* b, double rtol) {
    return compare_text_numbers(a, b, rtol, 0.0).within;
  };
  EXPECT_TRUE(within("tolerance 1e-3 reached", "tolerance 1.0000001e-3 reached", 1e-6));
  EXPECT_TRUE(within("q = -368.5 m/s", "q = -368.5001 m/s", 1e-6));
  EXPECT_FALSE(within("q = -368.5 m/s", "q = 368.5 m/s", 1.5));  // sign: |a - b| = 737 > 553
  EXPECT_TRUE(within("t = .5 s", "t = 0.5 s", 0.0));
  // Digits inside a word are the word's: a motor's name, a key, a version's later parts.
  EXPECT_FALSE(same_words("Cesaroni M1670", "Cesaroni M1671"));
  EXPECT_FALSE(same_words("series.t_s2", "series.t_s3"));
  // A '-' after a letter is a hyphen, not a sign: "x-" then the number 3.
  EXPECT_TRUE(same_words("x-3", "x-4"));
  EXPECT_FALSE(within("x-3", "x-4", 0.1));
  EXPECT_TRUE(same_words("version 0.1.0", "version 0.2.0"));  // 0.1 and 0.2, then ".0"
  EXPECT_FALSE(same_words("version 0.1.0", "version 0.1.1"));
  // Not numbers: inf, nan, a lone sign or point.
  EXPECT_FALSE(same_words("x inf", "x 1"));
  EXPECT_TRUE(within("a - b . c", "a - b . c", 0.0));
  const TextComparison zero = compare_text_numbers("gap 0 m", "gap 1e-300 m", 1.0, 0.0);
  EXPECT_TRUE(zero.same_words);
  EXPECT_FALSE(zero.within);
  EXPECT_TRUE(std::isinf(zero.relative));
  EXPECT_TRUE(compare_text_numbers("gap 0 m", "gap 1e-300 m", 0.0, 1e-200).within);
}

// ---- Kinds of output --------------------------------------------------------------------------

constexpr const char* kSimulateJson = R"({
  "meta": {"schema": "apogee.simulate", "tool_version": "0.1.0"},
  "cases": [{"case": 0, "strategy": "constant_q", "series": {"t_s": [0, 1], "h_m": [0, 5]}}]
})";

TEST(CompareKinds, OutputsOfDifferentKindsAreRefusedInOneLine) {
  try {
    compare_texts(kJson, kSimulateJson);
    FAIL() << "no SpecError";
  } catch (const SpecError& e) {
    EXPECT_EQ(std::string(e.what()),
              "actual: a simulate output, but expected is an optimize output: different kinds of "
              "output are not compared");
  }
  // CSV: the kind told by the columns.
  const std::string simulate_csv = "case,strategy,t_s,h_m,phase\n0,constant_q,0,0,burn\n";
  EXPECT_EQ(parse_output(simulate_csv, "s.csv").schema, "apogee.simulate");
  EXPECT_EQ(parse_output(kCsv, "o.csv").schema, "apogee.optimize");
  EXPECT_THROW(compare_texts(kCsv, simulate_csv), SpecError);
  EXPECT_THROW(compare_texts(simulate_csv, kCsv), SpecError);
  // A file of unknown kind compares with any (then field by field).
  EXPECT_EQ(parse_output("case,x\n0,1\n", "u.csv").schema, "");
  EXPECT_FALSE(compare_texts("case,x\n0,1\n", kCsv).match());
}

TEST(CompareKinds, CsvKindByAColumnOnlyThatOutputHas) {
  EXPECT_EQ(csv_schema({"case", "strategy", "t_s", "h_m"}), "apogee.simulate");
  EXPECT_EQ(csv_schema({"case", "strategy", "solution", "apogee_m"}), "apogee.simulate");
  EXPECT_EQ(csv_schema({"case", "strategy", "phi_percent", "apogee_m"}), "apogee.curve");
  EXPECT_EQ(csv_schema({"strategy", "status", "quantity", "mean"}), "apogee.dispersion");
  EXPECT_EQ(csv_schema({"strategy", "status", "target_apogee_m", "value"}), "apogee.size");
  EXPECT_EQ(csv_schema({"case", "strategy", "apogee_m", "search_status"}), "apogee.optimize");
  EXPECT_EQ(csv_schema({"case", "strategy", "apogee_m"}), "");
  EXPECT_EQ(output_kind_name("apogee.optimize"), "optimize");
  EXPECT_EQ(output_kind_name(""), "unknown");
}

TEST(CompareKinds, DispersionAndSizeOutputsAreReadPerStrategy) {
  const std::string dispersion =
      "strategy,status,decision,nominal_apogee_m,failed,quantity,count,mean,error\n"
      "constant_q,ok,368.5,35447.4,0,apogee_m,200,35493.5,\n"
      "constant_q,ok,368.5,35447.4,0,max_dynamic_pressure_Pa,200,79808.8,\n"
      "optimal,failed,,,,,,,the optimal program failed\n";
  const OutputRecords d = parse_output(dispersion, "d.csv");
  EXPECT_EQ(d.schema, "apogee.dispersion");
  ASSERT_EQ(d.records.size(), 2u);
  EXPECT_EQ(d.records[0].kind, OutputRecord::Kind::kStrategy);
  EXPECT_EQ(d.records[0].label, "constant_q");
  EXPECT_DOUBLE_EQ(field(d, "constant_q", "max_dynamic_pressure_Pa.mean")->number, 79808.8);
  EXPECT_EQ(field(d, "optimal", "error")->text, "the optimal program failed");
  const CompareResult r = compare_texts(dispersion, replace(dispersion, "35493.5", "35493.6"));
  ASSERT_EQ(r.differences.size(), 1u);
  EXPECT_EQ(format_difference(r.differences[0]),
            "strategy constant_q  apogee_m.mean  expected 35493.5  actual 35493.6  rel 2.8e-06");
  // A strategy missing is a missing record.
  const CompareResult gone = compare_texts(
      dispersion, replace(dispersion, "optimal,failed,,,,,,,the optimal program failed\n", ""));
  ASSERT_EQ(gone.differences.size(), 1u);
  EXPECT_EQ(format_difference(gone.differences[0]),
            "strategy optimal  (strategy)  expected (present)  actual (missing)  rel -");
  const std::string size =
      "strategy,status,solve_for,target_apogee_m,value,apogee_m,error\n"
      "constant_q,ok,vehicle.mass_ratio,40000,4.572882847614457,39999.99999999999,\n";
  EXPECT_EQ(parse_output(size, "s.csv").schema, "apogee.size");
  EXPECT_DOUBLE_EQ(field(parse_output(size, "s.csv"), "constant_q", "value")->number,
                   4.572882847614457);
  EXPECT_THROW(compare_texts(size, dispersion), SpecError);
  // JSON: the "strategies" array, one record each; the rest is the meta record.
  const std::string json = R"({"meta": {"schema": "apogee.size"}, "target_apogee_m": 40000,
    "strategies": [{"strategy": "constant_q", "status": "ok", "value": 4.57}]})";
  const OutputRecords j = parse_output(json, "s.json");
  ASSERT_EQ(j.records.size(), 2u);
  EXPECT_NE(field(j, "meta", "target_apogee_m"), nullptr);
  EXPECT_DOUBLE_EQ(field(j, "constant_q", "value")->number, 4.57);
  EXPECT_EQ(compare_texts(json, replace(json, "4.57", "4.58")).cases_compared, 1u);
}

TEST(Compare, CsvAgainstJsonIsRefused) {
  EXPECT_THROW(compare_texts(kJson, kCsv), SpecError);
  EXPECT_THROW(compare_texts(kCsv, kJsonl), SpecError);
}

// ---- Bad input --------------------------------------------------------------------------------

TEST(CompareBadInput, MalformedJsonNamesLineAndColumn) {
  const std::string msg = parse_error("{\n  \"meta\": {\n    \"a\": 1,\n  }\n}\n", "bad.json");
  EXPECT_NE(msg.find("bad.json"), std::string::npos) << msg;
  EXPECT_NE(msg.find("line 4, column 3"), std::string::npos) << msg;
  const std::string truncated = std::string(kJson).substr(0, 120);
  EXPECT_NE(parse_error(truncated).find("malformed JSON at line"), std::string::npos);
}

TEST(CompareBadInput, MalformedJsonLinesNamesTheLine) {
  const std::string bad = replace(kJsonl, "{\"case\":1,", "{\"case\":1,,");
  const std::string msg = parse_error(bad, "bad.jsonl");
  EXPECT_NE(msg.find("line 3, column 11"), std::string::npos) << msg;
  // The first line must be the meta line; each line an object.
  EXPECT_NE(parse_error("{\"case\":0}\n{\"case\":1}\n").find("meta"), std::string::npos);
  EXPECT_NE(parse_error(std::string(kJsonl) + "[1]\n").find("line 4"), std::string::npos);
}

TEST(CompareBadInput, DeepNestingIsRefusedNotRecursedInto) {
  // Found by fuzz/fuzz_compare.cpp: 20,000 nested arrays overflowed the stack of the flattener.
  const std::string deep = "{\"meta\": " + std::string(20000, '[') + std::string(20000, ']') + "}";
  EXPECT_NE(parse_error(deep).find("nested deeper than 64 levels"), std::string::npos);
  const std::string line = "{\"meta\": {}}\n{\"case\": 0, \"x\": " + std::string(100, '[') +
                           std::string(100, ']') + "}\n";
  EXPECT_NE(parse_error(line).find("nested deeper"), std::string::npos);
  // What apogee writes (the resolved spec at most 16 levels below meta) still reads.
  const std::string ok = "{\"meta\": " + std::string(60, '[') + "1" + std::string(60, ']') + "}";
  EXPECT_NO_THROW(parse_output(ok, "ok.json"));
}

TEST(CompareBadInput, NumberBeyondDoubleIsMalformedJson) {
  // Found by fuzz/fuzz_compare.cpp: nlohmann's out_of_range escaped as a crash.
  EXPECT_NE(parse_error("{\"meta\": {\"x\": -5e409}}").find("malformed JSON"), std::string::npos);
  EXPECT_NE(parse_error("{\"meta\": {}}\n{\"case\": 0, \"x\": 1e999}\n").find("malformed JSON"),
            std::string::npos);
}

TEST(CompareBadInput, DuplicateKeyNamesTheFileLineAndKey) {
  // nlohmann keeps the last of two equal keys: the first value would never be compared.
  const std::string json =
      replace(kJson, "\"evaluations\": 19}", "\"evaluations\": 19},\n \"apogee_m\": 1");
  EXPECT_EQ(parse_error(json, "dup.json"),
            "dup.json: line 7: duplicate key /cases/0/constant_q/apogee_m (each key may appear "
            "once in an object)");
  const std::string jsonl = replace(kJsonl, "{\"case\":1,", "{\"case\":1,\"case\":1,");
  EXPECT_NE(parse_error(jsonl, "dup.jsonl").find("line 3: duplicate key /case"), std::string::npos);
  const std::string meta =
      replace(kJson, "\"tool_version\": \"0.1.0\"", "\"tool\": 1, \"tool\": 2");
  EXPECT_NE(parse_error(meta).find("line 2: duplicate key /meta/tool"), std::string::npos);
}

TEST(CompareBadInput, RaggedCsvNamesTheLine) {
  const std::string msg = parse_error("case,x,y\n0,1,2\n1,2\n", "ragged.csv");
  EXPECT_NE(msg.find("ragged.csv"), std::string::npos) << msg;
  EXPECT_NE(msg.find("line 3"), std::string::npos) << msg;
  EXPECT_NE(msg.find("ragged"), std::string::npos) << msg;
  // The line counts line breaks inside quoted fields.
  EXPECT_NE(parse_error("case,x\n0,\"a\nb\"\n1,2,3\n").find("line 4"), std::string::npos);
}

TEST(CompareBadInput, BadCsvQuoting) {
  EXPECT_NE(parse_error("case,x\n0,\"abc\n").find("not closed"), std::string::npos);
  EXPECT_NE(parse_error("case,x\n0,\"ab\"c\n").find("line 2, column 7"), std::string::npos);
  EXPECT_NE(parse_error("case,x\n0,a\"b\n").find("quote in an unquoted field"), std::string::npos);
  EXPECT_NE(parse_error("case,x,x\n0,1,2\n").find("twice"), std::string::npos);
}

TEST(CompareBadInput, UnrecognisedFormat) {
  for (const char* text : {"", "   \n", "[1, 2, 3]", "{\"a\": 1}", "hello world\n", "x,y\n1,2\n",
                           "sample,constant_q_apogee_m\n0,1\n"}) {
    EXPECT_NE(parse_error(text).find("unrecognised format"), std::string::npos) << text;
  }
  EXPECT_NE(parse_error("{\"meta\": {}, \"cases\": 3}").find("/cases"), std::string::npos);
  EXPECT_NE(parse_error("{\"meta\": {}, \"strategies\": [1]}")
                .find("/strategies/0: not a strategy object"),
            std::string::npos);
}

TEST(CompareBadInput, UnreadableFileIsNamed) {
  try {
    read_output("/nonexistent/expected.json");
    FAIL() << "no SpecError";
  } catch (const SpecError& e) {
    EXPECT_EQ(e.source(), "/nonexistent/expected.json");
    EXPECT_NE(std::string(e.what()).find("no such file"), std::string::npos);
  }
  EXPECT_THROW(read_output(APOGEE_SOURCE_DIR), SpecError);  // a directory
}

TEST(CompareBadInput, NulByteAnywhereIsRefusedWithItsOffset) {
  // nlohmann's lexer stops at a NUL: a valid output followed by a NUL and anything was read as
  // the output alone.
  const std::string json = kJson;
  for (const std::string& text :
       {json + std::string(1, '\0') + "garbage", json + std::string(1, '\0') + json,
        std::string(kJsonl) + std::string(1, '\0'),
        std::string(kCsv) + std::string(1, '\0') + "0,4,x,1,2,y\n"}) {
    const std::string what = parse_error(text, "out.json");
    const std::size_t nul = text.find('\0');
    EXPECT_NE(what.find(fmt::format("out.json: a NUL byte at byte offset {}", nul)),
              std::string::npos)
        << what;
  }
  EXPECT_NE(parse_error(std::string(1, '\0')).find("byte offset 0"), std::string::npos);
}

TEST(CompareBadInput, EndlessFileIsRefusedAtTheLimit) {
  // read_output reads at most kMaxOutputFileBytes (64 MiB; tests/cli/test_inputs.sh); the same
  // reader with a 1 MiB limit here, to stay fast.
  try {
    read_input_file("/dev/zero", "an apogee output file", std::size_t{1} << 20);
    FAIL() << "no SpecError";
  } catch (const SpecError& e) {
    EXPECT_EQ(std::string(e.what()),
              "/dev/zero: larger than 1 MiB (1048576 bytes), the limit for an apogee output file");
  }
  EXPECT_EQ(kMaxOutputFileBytes, std::size_t{64} << 20);
}

TEST(CompareRead, RegressionFilesOfThePaperCaseMatchThemselves) {
  const std::string dir = std::string(APOGEE_SOURCE_DIR) + "/tests/regression/paper/";
  for (const char* name : {"expected.json", "expected.csv"}) {
    const OutputRecords out = read_output(dir + name);
    EXPECT_EQ(compare_outputs(out, out).differences.size(), 0u) << name;
    EXPECT_EQ(out.records.size(), out.format == OutputFormat::kCsv ? 3u : 4u) << name;
  }
}

}  // namespace
}  // namespace apogee
