#pragma once
// Output formatting shared by every subcommand: numbers in shortest round-trip form.

#include <string>

#include <nlohmann/json.hpp>

namespace apogee {

//! The shortest decimal text that reads back to exactly `x` (fmt's "{}"), for finite x.
//! @throw PhysicsError if x is NaN or infinite: no such value is ever printed as a result.
std::string format_number(double x);
//! format_number(x) appended to `out` (no temporary string).
void append_number(std::string& out, double x);

//! Serialises JSON with stable key order (insertion order of ordered_json), numbers through
//! format_number, and `indent` spaces per level (-1: one line, as for JSON Lines).
std::string to_json_text(const nlohmann::ordered_json& value, int indent = 2);

}  // namespace apogee
