// apogee simulate: the time series of one burn and its coast, the same columns for every
// strategy and model (docs/reference/outputs.md, "simulate").

#include <cstdio>
#include <optional>
#include <utility>
#include <vector>

#include <fmt/format.h>

#include "apogee/case/case_solver.hpp"
#include "apogee/core/error.hpp"
#include "apogee/io/atomic_file.hpp"
#include "apogee/io/json_writer.hpp"
#include "apogee/io/optimize_output.hpp"
#include "apogee/io/output_meta.hpp"
#include "apogee/io/simulate_output.hpp"
#include "common.hpp"
#include "subcommands.hpp"

namespace apogee::cli {
namespace {

constexpr int kDefaultCoastPoints = 50;

struct SimulateOptions {
  SpecOptions spec;
  Strategy strategy = Strategy::kConstantQ;
  std::optional<double> q, mass_flow, time_scale;
  FormatChoice format{std::nullopt, Format::kCsv};
  std::string output;
  int coast_points = kDefaultCoastPoints;
  bool summary_only = false;
  std::size_t max_cases = kDefaultMaxCases;
  bool fail_fast = false;
};

int run_simulate(const SimulateOptions& o) {
  if (o.q && o.strategy != Strategy::kConstantQ) {
    throw UsageError(
        fmt::format("--q applies to --strategy {} only", info(Strategy::kConstantQ).cli_name));
  }
  if (o.mass_flow && o.strategy != Strategy::kConstantMdot) {
    throw UsageError(fmt::format("--mass-flow applies to --strategy {} only",
                                 info(Strategy::kConstantMdot).cli_name));
  }
  if (o.time_scale && o.strategy != Strategy::kThrustCurve) {
    throw UsageError(fmt::format("--time-scale applies to --strategy {} only",
                                 info(Strategy::kThrustCurve).cli_name));
  }
  const Spec spec = load_spec(o.spec);
  check_motor_strategy(spec, o.strategy == Strategy::kThrustCurve);
  check_case_count(spec, o.max_cases);
  const std::optional<double> decision = o.q ? o.q : (o.mass_flow ? o.mass_flow : o.time_scale);
  const Format format = o.format.resolve(o.output);
  OutputSink out(o.output);
  std::optional<JsonCasesWriter> json;  // streamed: one case in memory at a time
  if (format == Format::kJson)
    json.emplace(out, meta_json(spec, kSimulateSchema));
  std::optional<SimulateTable> table;
  if (format == Format::kTable)
    table.emplace(spec);
  // CSV: the header needs a simulated case (its series' extra columns); failed cases before the
  // first success wait for it.
  SimulateCsv csv(spec, o.summary_only);
  bool header_written = false;
  std::vector<std::pair<Case, std::string>> waiting;
  auto write_header = [&](const Simulation* first) {
    if (first)
      csv.set_extras(*first);
    out.write(csv.header());
    header_written = true;
    for (const auto& [c, message] : waiting)
      out.write(csv.failed(c, o.strategy, message));
    waiting.clear();
  };
  FailureLog failures;
  for (std::size_t i = 0; i < spec.case_count(); ++i) {
    const Case c = spec.at(i);
    Simulation sim;
    try {
      sim = make_case_solver(c.spec)->simulate(o.strategy, decision, o.coast_points);
    } catch (...) {
      const std::string message = failures.record_current(i, o.fail_fast);
      if (json)
        json->add(failed_case_json(c, message));
      else if (table)
        table->add_failed(c, o.strategy, message);
      else if (!header_written)
        waiting.emplace_back(c, message);
      else
        out.write(csv.failed(c, o.strategy, message));
      continue;
    }
    if (json) {
      json->add(simulation_json(c, o.strategy, sim, o.summary_only));
    } else if (table) {
      table->add(c, o.strategy, sim);
    } else {
      if (!header_written)
        write_header(&sim);
      out.write(csv.rows(c, o.strategy, sim));
    }
  }
  if (json)
    json->finish();
  else if (table)
    out.write(table->text());
  else if (!header_written)
    write_header(nullptr);  // every case failed: the columns without model extras
  out.commit();
  return failures.exit_code(spec.case_count());
}

}  // namespace

std::function<int()> setup_simulate(CLI::App& app) {
  auto o = std::make_shared<SimulateOptions>();
  add_spec_options(app, o->spec);
  add_strategy_option(app, o->strategy, all_strategies(), "The burn to fly");
  app.add_option("--q", o->q, "q of the constant q burn, m/s (default: each case's optimum)")
      ->check(positive_number())
      ->type_name("M_S");
  app.add_option("--mass-flow", o->mass_flow,
                 "Constant mass flow, kg/s (default: each case's numerical optimum)")
      ->check(positive_number())
      ->type_name("KG_S");
  app.add_option("--time-scale", o->time_scale,
                 "Time scale s of the motor's thrust curve, flown as T(t / s) / s (the same "
                 "impulse burnt s times slower); default 1, the motor as it is")
      ->check(positive_number())
      ->type_name("S");
  add_format_option(app, o->format, {Format::kCsv, Format::kJson, Format::kTable});
  add_output_option(app, o->output, "the flights");
  app.add_option("--coast-points", o->coast_points,
                 fmt::format("Rows for the coast where it is in closed form (the paper's model; "
                             "other models print the integrator's steps); default {}",
                             kDefaultCoastPoints))
      ->check(CLI::Range(1, 1000000))
      ->type_name("N");
  add_max_cases_option(app, o->max_cases);
  add_fail_fast_option(app, o->fail_fast);
  app.add_flag("--summary", o->summary_only,
               "Print only the summary (burn time, burnout velocity and altitude, coast, apogee), "
               "one row per solution (CSV, JSON; the table always shows the flight's events)");
  return [o] { return run_simulate(*o); };
}

}  // namespace apogee::cli
