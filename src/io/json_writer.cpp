// The JSON text of an output (json_writer.hpp): numbers in shortest round-trip form, and a
// number that is not finite refused with where it is.

#include "apogee/io/json_writer.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <string>

#include <fmt/compile.h>
#include <fmt/format.h>

#include "apogee/core/error.hpp"

namespace apogee {

namespace {

// A result that is not a finite number, with where it is in the document (a JSON pointer,
// filled in as the exception leaves each level of write()).
struct NonFiniteResult : PhysicsError {
  explicit NonFiniteResult(double x)
      : PhysicsError(fmt::format("a result is {}", std::isnan(x) ? "not a number" : "infinite")),
        value(x) {}
  double value;
  std::string pointer;
};

}  // namespace

void append_number(std::string& out, double x) {
  if (!std::isfinite(x)) {
    throw NonFiniteResult(x);
  }
  // Shortest round-trip digits (Dragonbox); the compiled format skips parsing "{}" per number.
  char digits[32];  // the longest shortest form, -2.2250738585072014e-308, has 24 characters
  out.append(digits, fmt::format_to(digits, FMT_COMPILE("{}"), x));
}

std::string format_number(double x) {
  std::string s;
  append_number(s, x);
  return s;
}

namespace {

void write(const nlohmann::ordered_json& v, int indent, int level, std::string& out) {
  using V = nlohmann::ordered_json::value_t;
  const std::string pad =
      indent < 0 ? "" : std::string(static_cast<std::size_t>(indent * (level + 1)), ' ');
  const std::string close_pad =
      indent < 0 ? "" : std::string(static_cast<std::size_t>(indent * level), ' ');
  const char* newline = indent < 0 ? "" : "\n";
  const char* colon = indent < 0 ? ":" : ": ";
  switch (v.type()) {
    case V::object: {
      if (v.empty()) {
        out += "{}";
        return;
      }
      out += "{";
      out += newline;
      bool first = true;
      for (const auto& [key, value] : v.items()) {
        if (!first) {
          out += ",";
          out += newline;
        }
        first = false;
        out += pad;
        out += nlohmann::ordered_json(key).dump();
        out += colon;
        try {
          write(value, indent, level + 1, out);
        } catch (NonFiniteResult& e) {
          e.pointer.insert(0, "/" + key);
          throw;
        }
      }
      out += newline;
      out += close_pad;
      out += "}";
      return;
    }
    case V::array: {
      if (v.empty()) {
        out += "[]";
        return;
      }
      // Arrays of numbers (and nulls) stay on one line: time series are long.
      const bool flat = std::all_of(v.begin(), v.end(),
                                    [](const auto& e) { return e.is_number() || e.is_null(); });
      out += "[";
      bool first = true;
      std::size_t index = 0;
      for (const auto& e : v) {
        if (!first) {
          out += flat ? (indent < 0 ? "," : ", ") : ",";
        }
        first = false;
        if (!flat) {
          out += newline;
          out += pad;
        }
        try {
          write(e, indent, level + 1, out);
        } catch (NonFiniteResult& x) {
          x.pointer.insert(0, "/" + std::to_string(index));
          throw;
        }
        ++index;
      }
      if (!flat) {
        out += newline;
        out += close_pad;
      }
      out += "]";
      return;
    }
    case V::number_float:
      out += format_number(v.get<double>());
      return;
    default:
      out += v.dump();
      return;
  }
}

}  // namespace

std::string to_json_text(const nlohmann::ordered_json& value, int indent) {
  std::string out;
  try {
    write(value, indent, 0, out);
  } catch (const NonFiniteResult& e) {
    throw PhysicsError(
        fmt::format("the result {} is {} (a computation overflowed or failed "
                    "without an error of its own)",
                    e.pointer, std::isnan(e.value) ? "not a number" : "infinite"));
  }
  return out;
}

}  // namespace apogee
