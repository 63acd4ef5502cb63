#pragma once
// Numbers in messages: a double that may not be finite is written as what it is ("not a
// number", "+infinite", "-infinite"), never as fmt's "nan" or "inf", so that a message says
// what went wrong rather than printing a NaN (docs/reference/errors.md: no message prints NaN).

#include <string>

namespace apogee {

//! x as fmt's "{}" writes it (shortest round trip) when finite, else "not a number",
//! "+infinite" or "-infinite".
std::string value_text(double x);
//! "x unit" when x is finite, else value_text(x) alone (no unit after "not a number").
std::string quantity_text(double x, const char* unit);

}  // namespace apogee
