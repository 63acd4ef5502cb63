// apogee: the optimal burn for the highest apogee of a sounding rocket.
// The CLI is a thin layer over the library; it maps exceptions to documented exit codes.

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <functional>
#include <new>
#include <string>

#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include "apogee/core/error.hpp"
#include "apogee/io/atomic_file.hpp"
#include "apogee/version.hpp"
#include "subcommands.hpp"

namespace {

constexpr const char* kExitCodes =
    "Exit codes: 0 success; 1 `compare` found differences; 2 bad usage, a bad spec or a bad "
    "input file; 3 the physics or the numerics failed for a valid spec (with --fail-fast: the "
    "first failure), the output could not be written, or out of memory; 4 part of the run "
    "failed and the rest is written, each failure in its place with \"status\": \"failed\" and "
    "its error: a case or a strategy of a case (`optimize`, `simulate`, `curve`), a strategy "
    "or some samples (`dispersion`), a strategy without a value (`size`); 128+N killed by "
    "signal N (-o FILE is left as it was, no temporary file remains).";

//! Prints `apogee: KIND: WHAT`. The library cuts the user text it quotes (quoted_text); a
//! message from elsewhere (CLI11 echoes its arguments) is cut here, so none is unbounded.
void report(const char* kind, const char* what) {
  const std::string text = apogee::quoted_text(what, 8 * apogee::kMaxQuotedChars);
  std::fprintf(stderr, "apogee: %s: %s\n", kind, text.c_str());
}

//! The last resort when an exception cannot be caught (one leaving a destructor or a noexcept
//! function, as std::bad_alloc may while a large JSON document is freed): no temporary file is
//! left, out of memory is the documented exit 3, anything else a message and abort().
[[noreturn]] void on_terminate() noexcept {
  apogee::remove_pending_output();
  if (const std::exception_ptr error = std::current_exception()) {
    try {
      std::rethrow_exception(error);
    } catch (const std::bad_alloc&) {
      report("failed", "out of memory");
      std::_Exit(apogee::kExitFailure);
    } catch (const std::exception& e) {
      report("failed: internal error", e.what());
    } catch (...) {
      report("failed: internal error", "unknown exception");
    }
  } else {
    report("failed: internal error", "std::terminate");
  }
  std::abort();
}

//! Data on standard output are only written once flushed: a full disk (`> /dev/full`) or a
//! closed stdout (`>&-`) turns a success into exit 3 with a message. A run that has already
//! failed (exit 2 or 3) printed no data and has said why.
int checked_stdout(int code) {
  if (code == apogee::kExitBadInput || code == apogee::kExitFailure) {
    return code;
  }
  // A write that already failed (CLI11 flushes --help and --version itself) left its errno.
  const int earlier = std::ferror(stdout) != 0 ? errno : 0;
  errno = 0;
  if (std::fflush(stdout) != 0 || std::ferror(stdout) != 0) {
    const int reason = errno ? errno : earlier;
    const std::string what = fmt::format("cannot write standard output: {}",
                                         reason ? std::strerror(reason) : "I/O error");
    report("failed", what.c_str());
    return apogee::kExitFailure;
  }
  return code;
}

//! The subcommands, each with its setup; the chosen one's action lands in `run`.
void add_subcommands(CLI::App& app, std::function<int()>& run) {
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
  add("dispersion",
      "How sure the apogee is: Monte Carlo over distributions of spec leaves (--vary), each "
      "strategy's burn fixed at its nominal optimum; statistics of the apogee and the peak loads",
      apogee::cli::setup_dispersion);
  add("size",
      "How big the rocket must be: the value of one spec leaf (--solve-for) at which each "
      "strategy's optimal apogee reaches --target-apogee-m",
      apogee::cli::setup_size);
  add("compare",
      "Compare two apogee outputs (JSON, JSON Lines or CSV) field by field within a "
      "tolerance: the regression check for CI",
      apogee::cli::setup_compare);
  add("fields",
      "What an output prints: each CSV column and JSON path with its unit and meaning, from the "
      "description the writers use (docs/reference/outputs.md)",
      apogee::cli::setup_fields);
  add("init",
      "A first spec to start from: a rocket on a motor file (--motor FILE.eng) or a liquid "
      "concept (--isp S), valid and ready to run",
      apogee::cli::setup_init);
}

//! Names an unknown subcommand (CLI11 would only say that one is required); false if it did.
bool subcommand_known(const CLI::App& app, int argc, char** argv) {
  if (argc <= 1 || argv[1][0] == '-') {
    return true;
  }
  std::string valid;
  bool known = false;
  for (const CLI::App* sub : app.get_subcommands({})) {
    valid += (valid.empty() ? "" : ", ") + sub->get_name();
    known = known || sub->get_name() == argv[1];
  }
  if (!known) {
    std::fprintf(stderr, "apogee: usage error: unknown subcommand \"%s\" (valid: %s)\n",
                 apogee::quoted_text(argv[1]).c_str(), valid.c_str());
    std::fprintf(stderr, "Run 'apogee --help' for usage.\n");
  }
  return known;
}

//! Runs the chosen subcommand, each exception mapped to its documented exit code.
int run_with_exit_codes(const std::function<int()>& run) {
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
  add_subcommands(app, run);
  if (!subcommand_known(app, argc, argv)) {
    return apogee::kExitBadInput;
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
  return run_with_exit_codes(run);
}

}  // namespace

int main(int argc, char** argv) {
  // Nothing may escape: even building the option parser can throw (std::bad_alloc).
  std::set_terminate(on_terminate);
  try {
    return checked_stdout(run_cli(argc, argv));
  } catch (const std::exception& e) {
    report("failed", e.what());
  } catch (...) {
    report("failed", "unknown error");
  }
  return apogee::kExitFailure;
}
