// Numbers in messages (message_text.hpp): a value that may not be finite written as words.

#include "apogee/core/message_text.hpp"

#include <cmath>

#include <fmt/format.h>

namespace apogee {

std::string value_text(double x) {
  if (std::isnan(x))
    return "not a number";
  if (std::isinf(x))
    return x > 0 ? "+infinite" : "-infinite";
  return fmt::format("{}", x);
}

std::string quantity_text(double x, const char* unit) {
  return std::isfinite(x) ? fmt::format("{} {}", x, unit) : value_text(x);
}

}  // namespace apogee
