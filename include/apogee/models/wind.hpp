#pragma once
// The wind of a flight in the launch plane (docs/theory/plane.md, section 2): horizontal, positive
// when it blows downrange, a constant or a table of rows (altitude above the launch site, speed)
// linear between the rows and held beyond the first and the last.

#include <optional>
#include <string>
#include <vector>

namespace apogee {

//! What is wrong with a wind table, or nothing: at least 2 rows, equal lengths, finite values,
//! altitudes strictly increasing. `row` receives the offending row (0-based).
std::optional<std::string> wind_table_problem(const std::vector<double>& altitude_m,
                                              const std::vector<double>& speed_m_s,
                                              std::size_t* row = nullptr);

class Wind {
 public:
  //! Calm air.
  Wind() = default;
  //! A constant wind of `speed_m_s` at every altitude.
  explicit Wind(double speed_m_s);
  //! A table. @throw std::invalid_argument with wind_table_problem's message.
  Wind(std::vector<double> altitude_m, std::vector<double> speed_m_s);

  //! W(z) at z above the launch site (m/s).
  double speed(double z_m) const;
  //! True when the wind is zero at every altitude.
  bool calm() const;
  //! "calm air", "a constant wind of 5 m/s downrange", "a wind table of 4 rows, ...".
  std::string description() const;

 private:
  std::vector<double> altitude_m_, speed_m_s_;  // one row: a constant
};

}  // namespace apogee
