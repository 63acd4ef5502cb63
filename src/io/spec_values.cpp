// A numeric leaf's values as written: a number, a list of numbers or a range {"from", "to",
// "step"}, and the one range expander (spec ranges, --set PATH=FROM:TO:STEP, the CLI's ranges).

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <optional>
#include <stdexcept>
#include <string_view>

#include <fmt/format.h>

#include "apogee/core/error.hpp"
#include "spec_reader.hpp"

namespace apogee {

std::optional<RangeProblem> range_problem(double from, double to, double step) {
  if (!(step > 0.0))
    return RangeProblem::kStepNotPositive;
  if (!(to >= from))
    return RangeProblem::kToBelowFrom;
  if (!((to - from) / step < static_cast<double>(kMaxValuesPerLeaf)))
    return RangeProblem::kTooManyValues;
  return std::nullopt;
}

namespace {

// A finite double's shortest decimal form (the one that reads back as it), mantissa 10^exponent
// with a whole mantissa of at most 17 digits: 0.1 is 1 10^-1, 250 is 25 10^1.
struct Decimal {
  std::int64_t mantissa = 0;
  int exponent = 0;
};

Decimal shortest_decimal(double x) {
  std::array<char, 40> text{};
  const auto written =
      std::to_chars(text.data(), text.data() + text.size(), x, std::chars_format::scientific);
  const std::string_view s(text.data(), static_cast<std::size_t>(written.ptr - text.data()));
  const auto e = s.find('e');
  Decimal d;
  int digits = 0;
  for (char c : s.substr(0, e)) {
    if (c >= '0' && c <= '9') {
      d.mantissa = d.mantissa * 10 + (c - '0');
      ++digits;
    }
  }
  if (s.front() == '-') {
    d.mantissa = -d.mantissa;
  }
  const std::string_view power = s.substr(e + 1);
  std::from_chars(power.data() + (power.front() == '+' ? 1 : 0), power.data() + power.size(),
                  d.exponent);
  d.exponent -= digits - 1;
  return d;
}

constexpr std::int64_t kExactIntegers = std::int64_t{1} << 53;  // doubles hold all |n| <= 2^53

// m 10^k as a whole number when it stays within 2^53 (k >= 0).
std::optional<std::int64_t> scaled(std::int64_t m, int k) {
  for (; k > 0; --k) {
    if (m > kExactIntegers / 10 || m < -kExactIntegers / 10)
      return std::nullopt;
    m *= 10;
  }
  return m;
}

// The values from + i step, i < count, as decimal numbers: with from and step written as short
// decimals (their shortest forms), F + i S in whole units of 10^-k, divided once by the exact
// 10^k, which is the double nearest to the decimal value (0.1:0.4:0.1 gives 0.3, not
// 0.30000000000000004). Empty when the whole numbers or 10^k would not be exact.
std::optional<std::vector<double>> decimal_grid(double from, double step, std::size_t count) {
  const Decimal f = shortest_decimal(from);
  const Decimal s = shortest_decimal(step);
  const int unit = std::min({f.exponent, s.exponent, 0});  // values in whole units of 10^unit
  if (unit < -22)
    return std::nullopt;  // 1e22 is the largest power of ten a double holds exactly
  const auto big_f = scaled(f.mantissa, f.exponent - unit);
  const auto big_s = scaled(s.mantissa, s.exponent - unit);
  if (!big_f || !big_s || *big_s <= 0 ||
      static_cast<std::uint64_t>(count - 1) >
          static_cast<std::uint64_t>((kExactIntegers - std::abs(*big_f)) / *big_s)) {
    return std::nullopt;
  }
  double divisor = 1.0;
  for (int k = 0; k < -unit; ++k)
    divisor *= 10.0;
  std::vector<double> out(count);
  for (std::size_t i = 0; i < count; ++i) {
    out[i] = static_cast<double>(*big_f + static_cast<std::int64_t>(i) * *big_s) / divisor;
  }
  return out;
}

}  // namespace

std::vector<double> expand_range(double from, double to, double step) {
  if (range_problem(from, to, step)) {
    throw std::invalid_argument(
        fmt::format("expand_range: {}:{}:{} needs step > 0, to >= from and at most {} values", from,
                    to, step, kMaxValuesPerLeaf));
  }
  // `to` is included when within 1e-9 steps; a last value past `to` (by those 1e-9 steps, or
  // rounded past the largest double to inf) is `to` itself, so no value leaves [from, to].
  const auto count = static_cast<std::size_t>(std::floor((to - from) / step + 1e-9)) + 1;
  std::vector<double> out(count);
  if (auto decimal = decimal_grid(from, step, count)) {
    out = std::move(*decimal);
  } else {
    for (std::size_t i = 0; i < count; ++i) {  // from + i step (not accumulated)
      out[i] = from + static_cast<double>(i) * step;
    }
  }
  out.back() = std::min(out.back(), to);
  return out;
}

namespace spec_reader {

double finite_number(const ordered_json& v, const std::string& source, const std::string& pointer) {
  if (!v.is_number()) {
    throw SpecError(source, pointer, show(v),
                    fmt::format("expected a number, got {}", type_name(v)));
  }
  const double x = v.get<double>();
  if (!std::isfinite(x)) {
    throw SpecError(source, pointer, show(v), "must be a finite number");
  }
  return x;
}

void check_object_keys(const ordered_json& object, const std::vector<std::string>& valid,
                       const std::string& what, const std::string& source,
                       const std::string& pointer) {
  for (const auto& [k, _] : object.items()) {
    if (std::find(valid.begin(), valid.end(), k) != valid.end())
      continue;
    const std::string near = closest_name(k, valid);
    throw SpecError(source, pointer + "/" + escape_token(k), "",
                    near.empty() ? fmt::format("unknown key {} (valid: {})", what, joined(valid))
                                 : fmt::format("unknown key {}; did you mean \"{}\"?", what, near));
  }
}

namespace {

std::vector<double> list_values(const ordered_json& v, const std::string& source,
                                const std::string& pointer) {
  if (v.empty()) {
    throw SpecError(source, pointer, "[]", "a list of values must not be empty");
  }
  if (v.size() > kMaxValuesPerLeaf) {
    throw SpecError(source, pointer, fmt::format("a list of {} values", v.size()),
                    fmt::format("a leaf may have at most {} values", kMaxValuesPerLeaf));
  }
  std::vector<double> out;
  out.reserve(v.size());
  for (std::size_t i = 0; i < v.size(); ++i) {
    out.push_back(finite_number(v[i], source, fmt::format("{}/{}", pointer, i)));
  }
  return out;
}

std::vector<double> range_values(const ordered_json& v, const std::string& source,
                                 const std::string& pointer) {
  check_object_keys(v, {"from", "to", "step"}, "in a range", source, pointer);
  for (const char* k : {"from", "to", "step"}) {
    if (!v.contains(k)) {
      throw SpecError(
          source, pointer, show(v),
          fmt::format("a range needs \"from\", \"to\" and \"step\"; \"{}\" is missing", k));
    }
  }
  const double from = finite_number(v["from"], source, pointer + "/from");
  const double to = finite_number(v["to"], source, pointer + "/to");
  const double step = finite_number(v["step"], source, pointer + "/step");
  if (const auto problem = range_problem(from, to, step)) {
    switch (*problem) {
      case RangeProblem::kStepNotPositive:
        throw SpecError(source, pointer + "/step", show(v["step"]), "a range step must be > 0");
      case RangeProblem::kToBelowFrom:
        throw SpecError(source, pointer + "/to", show(v["to"]), "a range needs to >= from");
      case RangeProblem::kTooManyValues:
        throw SpecError(source, pointer, show(v),
                        fmt::format("the range has {:.4g} values; a leaf may have at most {}",
                                    std::floor((to - from) / step) + 1, kMaxValuesPerLeaf));
    }
  }
  return expand_range(from, to, step);
}

}  // namespace

std::vector<double> leaf_values(const ordered_json& v, const std::string& source,
                                const std::string& pointer) {
  if (v.is_array())
    return list_values(v, source, pointer);
  if (v.is_object())
    return range_values(v, source, pointer);
  return {finite_number(v, source, pointer)};
}

}  // namespace spec_reader
}  // namespace apogee
