#pragma once
// Errors and exit codes: the exceptions the library throws (a bad spec, a physics or numerics
// failure, bad usage), the exit codes the CLI maps them to, and how a message quotes user text.

#include <cstddef>
#include <stdexcept>
#include <string>
#include <string_view>

namespace apogee {

//! Most characters of user text (a file name, a key, a value) a message quotes; longer text is
//! cut with "...". Messages stay short however long the input (docs/reference/errors.md).
inline constexpr std::size_t kMaxQuotedChars = 200;

//! `text` as a message quotes it: at most `max_chars` characters, cut with "..." at a UTF-8
//! character boundary.
std::string quoted_text(std::string_view text, std::size_t max_chars = kMaxQuotedChars);

//! Process exit codes (docs/reference/errors.md). The library throws; only the CLI maps to these.
enum ExitCode : int {
  kExitSuccess = 0,
  kExitDifferences = 1,  //!< `compare` found differences
  kExitBadInput = 2,     //!< bad usage, bad or unreadable spec
  kExitFailure = 3,      //!< valid input, but the physics or the numerics failed
  kExitCasesFailed = 4,  //!< some cases of a sweep failed; each is in the output, marked failed
};

//! A spec (or a --set override) that breaks a rule. The message names where and why:
//! `FILE: /json/pointer: value V: rule`, the file, pointer and value each cut by quoted_text
//! (the rule at 4 kMaxQuotedChars); the accessors keep them whole.
class SpecError : public std::runtime_error {
 public:
  SpecError(std::string source, std::string pointer, std::string value, std::string rule);
  const std::string& source() const { return source_; }
  const std::string& pointer() const { return pointer_; }
  const std::string& value() const { return value_; }
  const std::string& rule() const { return rule_; }

 private:
  std::string source_, pointer_, value_, rule_;
};

//! A valid spec for which the physics or the numerics cannot produce an answer
//! (the rocket cannot lift off, a model does not apply, an optimiser failed).
class PhysicsError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

//! Bad command-line usage not caught by CLI11 itself.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace apogee
