// The wind of a flight in the launch plane: a constant or a table, linear between its rows.

#include "apogee/models/wind.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

namespace apogee {

std::optional<std::string> wind_table_problem(const std::vector<double>& altitude_m,
                                              const std::vector<double>& speed_m_s,
                                              std::size_t* row) {
  auto at = [&](std::size_t i, std::string what) -> std::optional<std::string> {
    if (row)
      *row = i;
    return what;
  };
  if (altitude_m.size() != speed_m_s.size()) {
    return at(std::min(altitude_m.size(), speed_m_s.size()),
              fmt::format("a wind table's lists have equal lengths ({} altitudes, {} speeds)",
                          altitude_m.size(), speed_m_s.size()));
  }
  if (altitude_m.size() < 2)
    return at(0, "a wind table has at least 2 rows");
  for (std::size_t i = 0; i < altitude_m.size(); ++i) {
    if (!std::isfinite(altitude_m[i]) || !std::isfinite(speed_m_s[i]))
      return at(i, "a wind table's values are finite numbers");
    if (i > 0 && !(altitude_m[i] > altitude_m[i - 1]))
      return at(i, "a wind table's altitudes are strictly increasing");
  }
  return std::nullopt;
}

Wind::Wind(double speed_m_s) : altitude_m_{0.0}, speed_m_s_{speed_m_s} {}

Wind::Wind(std::vector<double> altitude_m, std::vector<double> speed_m_s)
    : altitude_m_(std::move(altitude_m)), speed_m_s_(std::move(speed_m_s)) {
  if (auto problem = wind_table_problem(altitude_m_, speed_m_s_))
    throw std::invalid_argument(*problem);
}

double Wind::speed(double z_m) const {
  if (speed_m_s_.empty())
    return 0.0;
  if (!(z_m > altitude_m_.front()))
    return speed_m_s_.front();  // held below the table (and a constant)
  if (z_m >= altitude_m_.back())
    return speed_m_s_.back();  // held above it
  const auto hi =
      std::upper_bound(altitude_m_.begin(), altitude_m_.end(), z_m) - altitude_m_.begin();
  const auto lo = hi - 1;
  const double w = (z_m - altitude_m_[lo]) / (altitude_m_[hi] - altitude_m_[lo]);
  return speed_m_s_[lo] + w * (speed_m_s_[hi] - speed_m_s_[lo]);
}

bool Wind::calm() const {
  return std::all_of(speed_m_s_.begin(), speed_m_s_.end(), [](double w) { return w == 0.0; });
}

std::string Wind::description() const {
  if (calm())
    return "calm air";
  if (speed_m_s_.size() == 1) {
    return fmt::format("a constant wind of {} m/s {}", std::abs(speed_m_s_[0]),
                       speed_m_s_[0] > 0.0 ? "downrange" : "uprange");
  }
  return fmt::format(
      "a wind table of {} rows from {} m to {} m above the site (positive downrange), linear, "
      "held beyond",
      speed_m_s_.size(), altitude_m_.front(), altitude_m_.back());
}

}  // namespace apogee
