#pragma once
// The subcommands of the apogee CLI, one setup function each, as main() registers them.

#include <functional>

#include <CLI/CLI.hpp>

namespace apogee::cli {

//! Each subcommand registers its options on `app` and returns the function that runs it
//! (returning the process exit code).
std::function<int()> setup_simulate(CLI::App& app);
std::function<int()> setup_optimize(CLI::App& app);
std::function<int()> setup_curve(CLI::App& app);
std::function<int()> setup_compare(CLI::App& app);
std::function<int()> setup_dispersion(CLI::App& app);
std::function<int()> setup_size(CLI::App& app);
std::function<int()> setup_fields(CLI::App& app);
std::function<int()> setup_init(CLI::App& app);

}  // namespace apogee::cli
