// apogee: the optimal burn for the highest apogee of a sounding rocket.
// The CLI is a thin layer over the library; it maps exceptions to documented exit codes.

#include <cstdio>
#include <exception>
#include <functional>
#include <string>

#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include "apogee/core/error.hpp"
#include "apogee/version.hpp"
#include "subcommands.hpp"

namespace {

constexpr const char* kExitCodes =
    "Exit codes: 0 success; 1 `compare` found differences; 2 bad usage or bad spec; "
    "3 the physics or the numerics failed for a valid spec; 4 `optimize`: some cases failed "
    "(every case is in the output, the failed ones with \"status\": \"failed\").";

void report(const char* kind, const char* what) {
  std::fprintf(stderr, "apogee: %s: %s\n", kind, what);
}

//! The CLI; main() only adds a last guard around it.
int run_cli(int argc, char** argv) {
  CLI::App app{
      "apogee: how to burn the propellant of a sounding rocket for the highest apogee "
      "(Lee, \"Optimal Conditions for Maximizing Altitude of Sounding Rocket\", "
      "KSPE 2012, and beyond).",
      "apogee"};
  app.footer(kExitCodes);
  app.set_version_flag("--version", apogee::kToolVersion);
  app.require_subcommand(1);
  std::function<int()> run;
  auto add = [&](const char* name, const char* description, auto setup) {
    CLI::App* sub = app.add_subcommand(name, description);
    sub->footer(kExitCodes);
    auto fn = setup(*sub);
    sub->callback([&run, fn] { run = fn; });
  };
  add("optimize",
      "Optimal burnout velocity and apogee for each case: constant q and constant mass flow "
      "(NLopt search and, in the paper's model, the Eq. 19 root) and the optimal program",
      apogee::cli::setup_optimize);
  add("simulate",
      "Time series of one flight, burn and coast, the same columns for every strategy and "
      "model (the paper's closed form or approximate solution as extra columns)",
      apogee::cli::setup_simulate);
  add("curve",
      "Apogee against the offset phi from the optimum (Eqs. 30-31, the paper's "
      "Figs. 2 and 4)",
      apogee::cli::setup_curve);
  add("compare",
      "Compare two apogee outputs (JSON, JSON Lines or CSV) field by field within a "
      "tolerance: the regression check for CI",
      apogee::cli::setup_compare);
  // Name an unknown subcommand (CLI11 would only say that one is required).
  if (argc > 1 && argv[1][0] != '-') {
    std::string valid;
    bool known = false;
    for (const CLI::App* sub : app.get_subcommands({})) {
      valid += (valid.empty() ? "" : ", ") + sub->get_name();
      known = known || sub->get_name() == argv[1];
    }
    if (!known) {
      std::fprintf(stderr, "apogee: usage error: unknown subcommand \"%s\" (valid: %s)\n", argv[1],
                   valid.c_str());
      std::fprintf(stderr, "Run 'apogee --help' for usage.\n");
      return apogee::kExitBadInput;
    }
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    report("usage error", e.what());
    std::fprintf(stderr, "Run 'apogee --help' for usage.\n");
    return apogee::kExitBadInput;
  }
  try {
    return run ? run() : apogee::kExitBadInput;
  } catch (const apogee::SpecError& e) {
    report("error", e.what());
    return apogee::kExitBadInput;
  } catch (const apogee::UsageError& e) {
    report("usage error", e.what());
    return apogee::kExitBadInput;
  } catch (const apogee::PhysicsError& e) {
    report("failed", e.what());
    return apogee::kExitFailure;
  } catch (const std::bad_alloc&) {
    report("failed", "out of memory");
    return apogee::kExitFailure;
  } catch (const std::exception& e) {
    report("failed", e.what());
    return apogee::kExitFailure;
  }
}

}  // namespace

int main(int argc, char** argv) {
  // Nothing may escape: even building the option parser can throw (std::bad_alloc).
  try {
    return run_cli(argc, argv);
  } catch (const std::exception& e) {
    report("failed", e.what());
  } catch (...) {
    report("failed", "unknown error");
  }
  return apogee::kExitFailure;
}
