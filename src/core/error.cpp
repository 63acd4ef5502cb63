// Errors (error.hpp): user text cut for messages, and the SpecError message naming the file,
// the JSON pointer, the value and the rule.

#include "apogee/core/error.hpp"

#include <string_view>
#include <utility>

#include <fmt/format.h>

namespace apogee {

std::string quoted_text(std::string_view text, std::size_t max_chars) {
  if (text.size() <= max_chars) {
    return std::string(text);
  }
  std::size_t cut = max_chars > 3 ? max_chars - 3 : 0;
  while (cut > 0 && (static_cast<unsigned char>(text[cut]) & 0xC0U) == 0x80U) {
    --cut;  // not inside a UTF-8 sequence
  }
  return fmt::format("{}...", text.substr(0, cut));
}

namespace {

std::string spec_message(const std::string& source, const std::string& pointer,
                         const std::string& value, const std::string& rule) {
  const std::string where = quoted_text(source);
  const std::string why = quoted_text(rule, 4 * kMaxQuotedChars);
  if (pointer.empty())
    return fmt::format("{}: {}", where, why);
  if (value.empty())
    return fmt::format("{}: {}: {}", where, quoted_text(pointer), why);
  return fmt::format("{}: {}: value {}: {}", where, quoted_text(pointer), quoted_text(value), why);
}

}  // namespace

SpecError::SpecError(std::string source, std::string pointer, std::string value, std::string rule)
    : std::runtime_error(spec_message(source, pointer, value, rule)),
      source_(std::move(source)),
      pointer_(std::move(pointer)),
      value_(std::move(value)),
      rule_(std::move(rule)) {}

}  // namespace apogee
