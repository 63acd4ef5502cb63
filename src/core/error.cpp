#include "apogee/core/error.hpp"

#include <utility>

#include <fmt/format.h>

namespace apogee {

SpecError::SpecError(std::string source, std::string pointer, std::string value, std::string rule)
    : std::runtime_error(pointer.empty()
                             ? fmt::format("{}: {}", source, rule)
                             : (value.empty() ? fmt::format("{}: {}: {}", source, pointer, rule)
                                              : fmt::format("{}: {}: value {}: {}", source, pointer,
                                                            value, rule))),
      source_(std::move(source)),
      pointer_(std::move(pointer)),
      value_(std::move(value)),
      rule_(std::move(rule)) {}

}  // namespace apogee
