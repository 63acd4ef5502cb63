// apogee fields: what each output prints, from the descriptions the writers use (a reference for
// scripts; docs/reference/outputs.md holds the same tables).

#include <fmt/format.h>

#include "apogee/io/report.hpp"
#include "common.hpp"
#include "subcommands.hpp"

namespace apogee::cli {
namespace {

struct FieldsOptions {
  std::string output = "optimize";
};

// The outputs, each with its descriptions in the order the writers use them.
std::string markdown_of(const std::string& output) {
  if (output == "optimize")
    return fields_markdown(optimize_fields());
  if (output == "simulate")
    return fields_markdown(series_fields()) +
           "\nThen the columns of the model's flight, only those it has:\n\n" +
           fields_markdown(series_extra_fields());
  if (output == "simulate-summary")
    return fields_markdown(summary_fields());
  if (output == "curve")
    return fields_markdown(curve_fields());
  if (output == "dispersion")
    return fields_markdown(dispersion_strategy_fields()) + "\nStatistics of each quantity:\n\n" +
           fields_markdown(dispersion_statistics_fields());
  if (output == "dispersion-samples")
    return fields_markdown(dispersion_sample_fields());
  return fields_markdown(size_fields());  // the validator allows nothing else
}

}  // namespace

std::function<int()> setup_fields(CLI::App& app) {
  auto o = std::make_shared<FieldsOptions>();
  app.add_option("output", o->output,
                 "The output: optimize (default; one row a strategy), simulate (one row a "
                 "sample), simulate-summary, curve, dispersion, dispersion-samples or size")
      ->check(CLI::IsMember({"optimize", "simulate", "simulate-summary", "curve", "dispersion",
                             "dispersion-samples", "size"}));
  return [o] {
    fmt::print("{}", markdown_of(o->output));
    return kExitSuccess;
  };
}

}  // namespace apogee::cli
