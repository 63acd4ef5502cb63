#pragma once
// The rocket spec: a JSON document (docs/reference/spec.md), validated against a schema,
// standing for the cartesian product of the values of its swept leaves.

#include <cstddef>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "apogee/case/case_inputs.hpp"
#include "apogee/case/case_spec.hpp"
#include "apogee/core/units.hpp"

namespace apogee {

//! One case: its index in the sweep, its swept parameters and its inputs.
struct Case {
  std::size_t index = 0;
  CaseParameters parameters;
  //! The swept leaves that are no numbers, after `parameters` in sweep order: a list of motors
  //! (engine.thrust_curve), the path as written.
  std::vector<std::pair<std::string, std::string>> text_parameters;
  CaseSpec spec;
};

//! A validated spec. Cases are numbered 0..case_count()-1 in a stable order: the cartesian
//! product of the swept leaves taken in schema order (the order of docs/reference/spec.md's table),
//! the first swept leaf varying slowest, each leaf's values in the order written.
class Spec {
 public:
  //! Reads and validates a spec file; "-" reads standard input, named kStandardInputName
  //! (input_file.hpp) in messages and source(). At most kMaxSpecFileBytes are read.
  //! `removals` (--unset PATH: a leaf, a section or "description") are removed first, then
  //! `overrides` (--set PATH=VALUE; PATH=null removes the key) applied in order.
  //! @throw SpecError naming the file and the pointer, or the --unset/--set at fault (a key to
  //! remove that the spec does not hold).
  static Spec from_file(const std::string& path, const std::vector<std::string>& overrides = {},
                        const std::vector<std::string>& removals = {});
  //! Validates a spec given as text; `source` names it in messages.
  static Spec from_text(const std::string& text, const std::string& source,
                        const std::vector<std::string>& overrides = {},
                        const std::vector<std::string>& removals = {});
  //! The embedded default: the paper's case (section 3.3), identical to configs/paper.json.
  static Spec paper_default(const std::vector<std::string>& overrides = {},
                            const std::vector<std::string>& removals = {});
  //! The text of the embedded default.
  static const char* paper_default_text();

  std::size_t case_count() const;
  //! The case with number `index` (0-based). Cheap: no case list is stored.
  Case at(std::size_t index) const;
  //! The one case of an unswept spec with the numeric leaves in `values` replaced (a sample of
  //! a dispersion, docs/reference/dispersion.md), each value checked against its leaf's rule and
  //! the rules between values; `origin` names where the values came from in messages.
  //! @throw UsageError when the spec sweeps or a path is no numeric leaf of it (an unknown one
  //! named with the closest the schema knows); SpecError
  //! naming `origin`, the pointer, the value and the rule it breaks.
  Case sample(const CaseParameters& values, const std::string& origin) const;
  //! The value of the numeric leaf at `path` (given or defaulted), or nothing when the spec has
  //! no such leaf or sweeps it.
  std::optional<double> value(const std::string& path) const;
  //! Dotted paths of the swept leaves, in sweep order.
  std::vector<std::string> swept_paths() const;
  const std::string& source() const { return source_; }
  //! The spec after --set overrides and defaults, as a JSON document (for the output's meta).
  const nlohmann::ordered_json& resolved() const { return resolved_; }
  //! What the reader assumed that the user may not expect (e.g. air's gas properties for the
  //! exhaust): the output's meta.notes, and one line each on stderr from the CLI.
  const std::vector<std::string>& notes() const { return notes_; }
  //! The "dispersion" section: leaves by dotted path and their distributions (validated), in
  //! the order written (docs/reference/dispersion.md).
  const std::vector<std::pair<std::string, std::string>>& dispersion() const { return dispersion_; }
  //! True when the spec gives a motor (engine.thrust_curve): the thrust_curve strategy applies.
  bool has_motor() const { return models_.thrust_curve != nullptr; }
  //! True when the spec has a "launch" or "wind" section (docs/theory/plane.md): its outputs
  //! carry the launch plane's fields.
  bool flies_in_plane() const { return models_.plane; }
  //! True when engine.thrust_curve is a list of motors, swept (after the numeric leaves).
  bool sweeps_motors() const { return motors_.size() > 1; }

  //! A numeric leaf present (given or defaulted) and its values.
  struct Leaf {
    std::string path;     //!< dotted path, e.g. "vehicle.mass_ratio"
    std::string pointer;  //!< JSON pointer, e.g. "/vehicle/mass_ratio"
    std::string source;   //!< file name or the --set assignment that gave it
    std::vector<double> values;
    std::optional<double> CaseInputs::*input = nullptr;  //!< the member of a case's inputs
  };

  //! A motor of engine.thrust_curve, read from its file.
  struct MotorChoice {
    std::string given;  //!< the path as written (a swept case's parameter)
    std::shared_ptr<const ThrustCurve> curve;
    std::string name;  //!< the RASP designation or the CSV file's name
    std::string file;  //!< the file read, as messages name it
    //! A .eng header's (a CSV motor's are leaves of the spec); the inputs of its cases.
    std::optional<double> propellant_mass_kg, motor_mass_kg;
    std::optional<double> diameter_m, length_m;  //!< a .eng header's
    //! Puts the motor's curve, name, file and a .eng header's size into `models`.
    void put_into(ModelSpec& models) const;
  };

 private:
  Spec() = default;  // NOLINT(bugprone-exception-escape): members only allocate on use
  static Spec build(nlohmann::ordered_json doc, const std::string& source,
                    const std::vector<std::string>& overrides,
                    const std::vector<std::string>& removals);
  void check_cases() const;

  std::string source_;
  std::vector<Leaf> leaves_;         // every numeric leaf present (given or defaulted)
  std::vector<std::size_t> swept_;   // indices into leaves_ of leaves with > 1 value
  ModelSpec models_;                 // model choices and tables (not swept); the first motor
  std::vector<MotorChoice> motors_;  // a list of motors (> 1), swept after the numeric leaves
  nlohmann::ordered_json resolved_;
  std::vector<std::string> notes_;
  std::vector<std::pair<std::string, std::string>> dispersion_;
};

//! How the embedded paper spec is named in messages and in the output's meta.spec.
inline constexpr const char* kEmbeddedSpecName = "(embedded paper spec)";

//! Upper limit on the values of one list or range: spec leaves, --set and the CLI's ranges.
inline constexpr std::size_t kMaxValuesPerLeaf = 10'000'000;

//! What makes FROM:TO:STEP no range.
enum class RangeProblem {
  kStepNotPositive,  //!< STEP > 0 fails
  kToBelowFrom,      //!< TO >= FROM fails
  kTooManyValues,    //!< (TO - FROM) / STEP < kMaxValuesPerLeaf fails
};
//! Why FROM:TO:STEP is not a range, or empty when it is one.
std::optional<RangeProblem> range_problem(double from, double to, double step);
//! The one range expander (spec ranges {"from", "to", "step"}, --set PATH=FROM:TO:STEP and the
//! CLI's FROM:TO:STEP options): FROM + i STEP, i = 0, 1, ... (not accumulated), TO included
//! when within 1e-9 steps; at most kMaxValuesPerLeaf values. Each value is the decimal grid
//! value: when FROM and STEP are short decimals (their shortest forms; the whole numbers of
//! FROM + i STEP in units of their last decimal within 2^53), the double nearest to the decimal
//! FROM + i STEP (0.1:0.4:0.1 gives 0.1, 0.2, 0.3, 0.4); otherwise FROM + i STEP in doubles.
//! @throw std::invalid_argument when range_problem() is not empty.
std::vector<double> expand_range(double from, double to, double step);

//! The default of a numeric leaf given by its dotted path ("solver.intervals"), read from the
//! struct it belongs to (SolverSettings, ModelSpec, PaperDefaults); empty when the leaf has
//! none. Some defaults apply only with their model (docs/reference/spec.md).
std::optional<double> spec_default(const std::string& path);
//! Deepest nesting a spec may have.
inline constexpr int kMaxSpecDepth = 16;

//! Parses JSON text, rejecting duplicate keys and nesting deeper than kMaxSpecDepth.
//! @throw SpecError naming `source`, the line and column (syntax) or the pointer (duplicates).
nlohmann::ordered_json parse_json_strict(const std::string& text, const std::string& source);

//! The valid name nearest to `name` by edit distance, or "" when none is close.
std::string closest_name(const std::string& name, const std::vector<std::string>& candidates);

}  // namespace apogee
