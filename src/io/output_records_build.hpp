#pragma once
// What the readers of an apogee output (output_records.cpp: JSON and JSON Lines;
// output_records_csv.cpp: CSV) share while they build its records. Not part of the API
// (include/apogee/io/output_records.hpp is).

#include <string>
#include <string_view>
#include <unordered_map>
#include <utility>
#include <vector>

#include "apogee/io/output_records.hpp"

namespace apogee::records {

using Fields = std::vector<std::pair<std::string, FieldValue>>;

inline constexpr const char* kNotAnOutput =
    "unrecognised format: not an apogee output (a JSON object with \"meta\" and \"cases\" or "
    "\"strategies\", JSON Lines starting with {\"meta\": ...}, or CSV with a header holding a "
    "\"case\" or \"strategy\" column)";

//! Appends (key, value), renaming a key already present (dotted JSON keys can collide with
//! nested ones) so that no field is lost.
void add_field(Fields& fields, std::unordered_map<std::string, int>& seen, std::string key,
               FieldValue value);
//! Appends a record, giving a label already present a distinct suffix.
void add_record(OutputRecords& out, std::unordered_map<std::string, int>& seen, OutputRecord r);

//! The records of a CSV output (output_records_csv.cpp). @throw SpecError naming `source`.
OutputRecords parse_csv_output(std::string_view text, const std::string& source);

}  // namespace apogee::records
