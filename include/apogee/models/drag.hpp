#pragma once
// Drag coefficient: the paper's constant Cd, or a table of Cd against Mach number.

#include <optional>
#include <string>
#include <vector>

namespace apogee {

//! Drag coefficient as a function of the Mach number.
class DragCoefficient {
 public:
  virtual ~DragCoefficient() = default;
  //! Cd (-) at Mach number `mach` (>= 0).
  virtual double at(double mach) const = 0;
  virtual bool is_constant() const = 0;
  virtual std::string description() const = 0;
  //! The Mach numbers (> 0, ascending) where the slope dCd/dM jumps; none for a smooth Cd.
  virtual std::vector<double> kinks() const { return {}; }
};

//! The paper's drag coefficient: the same Cd at every speed.
class ConstantDragCoefficient final : public DragCoefficient {
 public:
  explicit ConstantDragCoefficient(double cd) : cd_(cd) {}
  double at(double /*mach*/) const override { return cd_; }
  bool is_constant() const override { return true; }
  std::string description() const override;

 private:
  double cd_;
};

//! What is wrong with a Cd(Mach) table, or nothing: at least 2 rows, equal lengths, finite
//! values, Mach >= 0 and strictly increasing, Cd >= 0. `index` receives the offending row
//! (or the shorter list's length for unequal lengths) and `in_mach` the list it is in.
std::optional<std::string> mach_table_problem(const std::vector<double>& mach,
                                              const std::vector<double>& cd,
                                              std::size_t* index = nullptr,
                                              bool* in_mach = nullptr);

//! Cd by linear interpolation in a table of (Mach, Cd) rows; outside the table Cd is held at the
//! first or last value (clamped: no extrapolation).
class MachTableDragCoefficient final : public DragCoefficient {
 public:
  //! @throw std::invalid_argument with mach_table_problem's message.
  MachTableDragCoefficient(std::vector<double> mach, std::vector<double> cd);
  double at(double mach) const override;
  bool is_constant() const override { return false; }
  std::string description() const override;
  //! The rows (Mach > 0) where the slopes of the neighbouring intervals differ (by more than
  //! 1e-9 of the larger), clamping included (slope 0 outside the table).
  std::vector<double> kinks() const override;

 private:
  std::vector<double> mach_, cd_;
};

}  // namespace apogee
