// The fields `compare` ignores by default (bookkeeping_fields, src/io/output_meta.cpp) pinned per
// schema: a field added to a list, which would hide its differences in every comparison, fails
// here and needs a deliberate edit of this test; and every pinned regression output carries the
// code's list in its meta.bookkeeping, so that a regenerated file cannot bring another unnoticed
// (docs/reference/compare.md).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "apogee/io/optimize_output.hpp"
#include "apogee/io/output_meta.hpp"

namespace apogee {
namespace {

using Names = std::vector<std::string>;

// What meta says of itself, in every schema: how the run was made, not what it found.
const Names kMeta = {"meta.tool_version", "meta.spec", "meta.solver", "meta.resolved_spec.solver",
                     "meta.bookkeeping"};

// Optimize's (and simulate's, whose `optimal` is optimize's): the searches' status words and
// counts, the direct method run as a check, the optimal methods' iterations and residuals.
Names optimize_names() {
  Names n = kMeta;
  for (const char* f : {"search.status",
                        "search_status",
                        "search.nlopt_code",
                        "search_nlopt_code",
                        "search.evaluations",
                        "search_evaluations",
                        "direct_check",
                        "root_evaluations",
                        "evaluations",
                        "nlopt_code",
                        "optimizer",
                        "newton.iterations",
                        "newton.flights",
                        "newton.status",
                        "surface_residual_max",
                        "mach_hold_residual_max",
                        "legendre_clebsch_min",
                        "arc_switching_max",
                        "full_thrust_switching_min",
                        "coast_switching_max",
                        "hamiltonian_max",
                        "apogee_costate",
                        "stationarity_root.relative_gap_q",
                        "stationarity_root.apogee_gap_m"})
    n.emplace_back(f);
  return n;
}

TEST(Bookkeeping, TheListOfEachSchemaIsPinned) {
  EXPECT_EQ(bookkeeping_fields(kOptimizeSchema), optimize_names());
  EXPECT_EQ(bookkeeping_fields(kSimulateSchema), optimize_names());
  for (const char* schema : {kCurveSchema, kDispersionSchema, kSizeSchema, "apogee.unknown"})
    EXPECT_EQ(bookkeeping_fields(schema), kMeta) << schema;
  // optimize's own part is its output description's (the fields flagged kBookkeeping).
  const Names all = optimize_names();
  EXPECT_EQ(optimize_bookkeeping(),
            Names(all.begin() + static_cast<std::ptrdiff_t>(kMeta.size()), all.end()));
}

TEST(Bookkeeping, EveryRegressionFileCarriesTheCodesList) {
  const std::filesystem::path root = std::filesystem::path(APOGEE_SOURCE_DIR) / "tests/regression";
  int files = 0;
  for (const auto& dir : std::filesystem::directory_iterator(root)) {
    if (!dir.is_directory())
      continue;
    for (const char* name : {"expected.json", "expected.jsonl"}) {
      const std::filesystem::path path = dir.path() / name;
      if (!std::filesystem::exists(path))
        continue;
      std::ifstream in(path);
      std::string first;  // JSON Lines: the meta line is the first
      const nlohmann::json doc = std::string(name) == "expected.jsonl"
                                     ? (std::getline(in, first), nlohmann::json::parse(first))
                                     : nlohmann::json::parse(in);
      const nlohmann::json& meta = doc.at("meta");
      EXPECT_EQ(meta.at("bookkeeping").get<Names>(),
                bookkeeping_fields(meta.at("schema").get<std::string>()))
          << path;
      ++files;
    }
  }
  EXPECT_GE(files, 16);  // 8 cases, each in JSON and JSON Lines
}

}  // namespace
}  // namespace apogee
