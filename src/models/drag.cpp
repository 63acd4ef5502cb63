// Drag coefficients (drag.hpp): the paper's constant Cd and a Cd(Mach) table, its checks, its
// value between rows and its kinks.

#include "apogee/models/drag.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

namespace apogee {

std::string ConstantDragCoefficient::description() const {
  return fmt::format("constant drag coefficient (the paper): {}", cd_);
}

std::optional<std::string> mach_table_problem(const std::vector<double>& mach,
                                              const std::vector<double>& cd, std::size_t* index,
                                              bool* in_mach) {
  auto fail = [&](std::size_t i, bool m, std::string why) {
    if (index)
      *index = i;
    if (in_mach)
      *in_mach = m;
    return std::optional<std::string>(std::move(why));
  };
  if (mach.size() != cd.size()) {
    return fail(std::min(mach.size(), cd.size()), mach.size() < cd.size(),
                fmt::format("the Mach and Cd lists must have equal lengths (got {} and {})",
                            mach.size(), cd.size()));
  }
  if (mach.size() < 2) {
    return fail(0, true, "a Cd table needs at least 2 rows");
  }
  for (std::size_t i = 0; i < mach.size(); ++i) {
    if (!std::isfinite(mach[i]) || mach[i] < 0.0) {
      return fail(i, true, "Mach numbers must be finite and >= 0");
    }
    if (i > 0 && !(mach[i] > mach[i - 1])) {
      return fail(i, true, "Mach numbers must be strictly increasing");
    }
    if (!std::isfinite(cd[i]) || cd[i] < 0.0) {
      return fail(i, false, "drag coefficients must be finite and >= 0");
    }
  }
  return std::nullopt;
}

MachTableDragCoefficient::MachTableDragCoefficient(std::vector<double> mach, std::vector<double> cd)
    : mach_(std::move(mach)), cd_(std::move(cd)) {
  if (auto problem = mach_table_problem(mach_, cd_)) {
    throw std::invalid_argument("MachTableDragCoefficient: " + *problem);
  }
}

double MachTableDragCoefficient::at(double mach) const {
  if (!(mach > mach_.front())) {
    return cd_.front();  // clamped below the table (and for NaN)
  }
  if (mach >= mach_.back()) {
    return cd_.back();  // clamped above the table
  }
  const auto hi = std::upper_bound(mach_.begin(), mach_.end(), mach) - mach_.begin();
  const auto lo = hi - 1;
  const double w = (mach - mach_[lo]) / (mach_[hi] - mach_[lo]);
  return cd_[lo] + w * (cd_[hi] - cd_[lo]);  // exact when the rows are equal
}

std::vector<double> MachTableDragCoefficient::kinks() const {
  const std::size_t n = mach_.size();
  auto slope = [&](std::size_t i) {  // of interval i: [mach_[i-1], mach_[i]]; 0 when clamped
    return i == 0 || i == n ? 0.0 : (cd_[i] - cd_[i - 1]) / (mach_[i] - mach_[i - 1]);
  };
  // Slopes equal to 1e-9 (collinear rows, up to the round-off of the differences) are one.
  std::vector<double> out;
  for (std::size_t i = 0; i < n; ++i) {
    const double a = slope(i), b = slope(i + 1);
    if (mach_[i] > 0.0 && std::abs(a - b) > 1e-9 * std::max(std::abs(a), std::abs(b)))
      out.push_back(mach_[i]);
  }
  return out;
}

std::string MachTableDragCoefficient::description() const {
  return fmt::format("Cd(Mach) table of {} rows, Mach {} to {}, linear, clamped at the ends",
                     mach_.size(), mach_.front(), mach_.back());
}

}  // namespace apogee
