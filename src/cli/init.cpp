// apogee init: a first spec in one command, a rocket on a motor file or a liquid concept,
// checked by the spec reader before it is written (docs/reference/cli.md, "init").

#include <filesystem>
#include <optional>

#include <fmt/format.h>

#include "apogee/core/error.hpp"
#include "apogee/io/atomic_file.hpp"
#include "apogee/io/spec.hpp"
#include "apogee/io/spec_template.hpp"
#include "common.hpp"
#include "subcommands.hpp"

namespace apogee::cli {
namespace {

constexpr double kDefaultIsp_s = 250;

struct InitOptions {
  std::string motor, output;
  std::optional<double> isp_s;
  bool force = false;
};

// The motor's path as the spec names it: relative to the spec's folder (the current directory
// for standard output), so the spec runs from anywhere.
std::string motor_path_in_spec(const std::string& motor, const std::string& output) {
  namespace fs = std::filesystem;
  const fs::path folder = output.empty() ? fs::current_path() : fs::absolute(output).parent_path();
  return fs::absolute(motor).lexically_relative(folder).string();
}

int run_init(const InitOptions& o) {
  if (!o.motor.empty() && o.isp_s)
    throw UsageError("give --motor FILE or --isp S, not both");
  if (!o.force && !o.output.empty() && std::filesystem::exists(o.output)) {
    throw UsageError(
        fmt::format("{}: exists; choose another name or give --force", quoted_text(o.output)));
  }
  const nlohmann::ordered_json doc =
      o.motor.empty() ? liquid_concept_spec(o.isp_s.value_or(kDefaultIsp_s))
                      : motor_rocket_spec(o.motor, motor_path_in_spec(o.motor, o.output));
  const std::string text = doc.dump(2) + "\n";
  // The spec it writes is one the reader accepts, read as the file it will be.
  (void)Spec::from_text(text, o.output.empty() ? "(the new spec)" : o.output, {}, {});
  OutputSink out(o.output);
  out.write(text);
  out.commit();
  return kExitSuccess;
}

}  // namespace

std::function<int()> setup_init(CLI::App& app) {
  auto o = std::make_shared<InitOptions>();
  app.add_option("--motor", o->motor,
                 "A RASP .eng motor file: a rocket on it, 1.35 times its diameter and as heavy "
                 "without it as the loaded motor")
      ->type_name("FILE.eng");
  app.add_option("--isp", o->isp_s,
                 fmt::format("A liquid concept of specific impulse S, s (the default, at {} s)",
                             kDefaultIsp_s))
      ->type_name("S")
      ->check(positive_number());
  add_output_option(app, o->output, "the spec");
  app.add_flag("--force", o->force, "Replace the -o file if it exists");
  return [o] { return run_init(*o); };
}

}  // namespace apogee::cli
