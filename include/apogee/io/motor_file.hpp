#pragma once
// Motor files (docs/reference/motors.md): a RASP .eng file, the format of the public motor
// collections read by OpenRocket and RocketPy, or a two-column CSV, read into a thrust curve
// and, for .eng, the motor's masses. Every rule broken is a SpecError naming the file and the
// line (exit 2).
//
// RASP .eng: lines starting with ';' are comments; the first other line is the header
//   name diameter_mm length_mm delays propellant_kg total_kg maker
// then one "time_s thrust_N" row per line. One motor per file.
// CSV: the header line "time_s,thrust_N", then one "time,thrust" row per line; the masses come
// from the spec (engine.propellant_mass_kg and engine.motor_mass_kg). Blank lines are skipped,
// and in a CSV lines starting with '#'. Both: a UTF-8 byte-order mark at the start is skipped
// (an Excel export), a NUL byte is refused with its line and byte offset, and the motor's name
// (the .eng header's first field, a CSV's file name), which the outputs print, must be UTF-8.

#include <cstddef>
#include <optional>
#include <string>

#include "apogee/models/motor.hpp"

namespace apogee {

//! Largest motor file read, in bytes (1 MiB; a motor file is a few kilobytes).
inline constexpr std::size_t kMaxMotorFileBytes = std::size_t{1} << 20;

//! A motor file's content: the curve, and the masses when the file gives them (.eng).
struct MotorFile {
  std::string name;   //!< the RASP designation, or the file's name for a CSV
  std::string maker;  //!< the RASP maker; empty for a CSV
  ThrustCurve curve;
  std::optional<double> propellant_mass_kg, total_mass_kg;  //!< .eng only
  std::optional<double> diameter_m, length_m;               //!< .eng only (its header's mm)
  bool is_eng() const { return propellant_mass_kg.has_value(); }
};

//! Reads the motor file `text`, in the format of `format_name` ("eng" or "csv"); `shown` names
//! the file in messages ("shown:LINE: rule"). @throw SpecError on a broken rule.
MotorFile parse_motor_file(const std::string& text, const std::string& format_name,
                           const std::string& shown);

//! The format of the motor file at `path` by its extension, .eng or .csv in any case: "eng" or
//! "csv"; empty for any other name.
std::optional<std::string> motor_file_format(const std::string& path);

}  // namespace apogee
