// apogee curve: apogee against the offset phi from the optimum (Eqs. 30-31; Figs. 2 and 4).

#include <cstdio>

#include <fmt/format.h>

#include "apogee/case/case_solver.hpp"
#include "apogee/core/error.hpp"
#include "apogee/io/atomic_file.hpp"
#include "apogee/io/curve_output.hpp"
#include "apogee/io/json_writer.hpp"
#include "apogee/io/optimize_output.hpp"
#include "apogee/io/output_meta.hpp"
#include "common.hpp"
#include "subcommands.hpp"

namespace apogee::cli {
namespace {

struct CurveOptions {
  SpecOptions spec;
  Strategy strategy = Strategy::kConstantQ;
  std::string phi = "-50:50:1";
  FormatChoice format{std::nullopt, Format::kCsv};
  std::string output;
  std::size_t max_cases = kDefaultMaxCases;
  bool fail_fast = false;
};

int run_curve(const CurveOptions& o) {
  const std::vector<double> phis = parse_range(o.phi, "--phi");
  const Spec spec = load_spec(o.spec);
  check_case_count(spec, o.max_cases);
  const Format format = o.format.resolve(o.output);
  OutputSink out(o.output);
  std::optional<JsonCasesWriter> json;  // streamed: one case in memory at a time
  std::optional<CurveTable> table;
  if (format == Format::kJson)
    json.emplace(out, meta_json(spec, kCurveSchema));
  else if (format == Format::kTable)
    table.emplace(spec);
  else
    out.write(curve_csv_header(spec));
  FailureLog failures;
  for (std::size_t i = 0; i < spec.case_count(); ++i) {
    const Case c = spec.at(i);
    Curve curve;
    try {
      curve = make_case_solver(c.spec)->curve(o.strategy, phis);
    } catch (...) {
      const std::string message = failures.record_current(i, o.fail_fast);
      if (json)
        json->add(failed_case_json(c, message));
      else if (table)
        table->add_failed(c, o.strategy, message);
      else
        out.write(curve_failed_csv_rows(c, o.strategy, message));
      continue;
    }
    if (json)
      json->add(curve_json(c, o.strategy, curve));
    else if (table)
      table->add(c, o.strategy, curve);
    else
      out.write(curve_csv_rows(c, o.strategy, curve));
  }
  if (json)
    json->finish();
  else if (table)
    out.write(table->text());
  out.commit();
  return failures.exit_code(spec.case_count());
}

}  // namespace

std::function<int()> setup_curve(CLI::App& app) {
  auto o = std::make_shared<CurveOptions>();
  add_spec_options(app, o->spec);
  add_strategy_option(app, o->strategy, {Strategy::kConstantQ, Strategy::kConstantMdot},
                      "The burn family: Eq. 30 for constant q, Eq. 31 for constant flow");
  app.add_option("--phi", o->phi,
                 fmt::format("Offsets phi in percent, FROM:TO:STEP (default {})", o->phi))
      ->type_name("FROM:TO:STEP");
  add_format_option(app, o->format, {Format::kCsv, Format::kJson, Format::kTable});
  add_max_cases_option(app, o->max_cases);
  add_fail_fast_option(app, o->fail_fast);
  add_output_option(app, o->output, "the curve");
  return [o] { return run_curve(*o); };
}

}  // namespace apogee::cli
