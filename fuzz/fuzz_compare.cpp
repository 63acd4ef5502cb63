// libFuzzer target: the readers of `apogee compare` (JSON, JSON Lines, CSV) and the comparison
// itself on arbitrary bytes, plus the JSON and CSV writers they must read back.
//
// - The input is read as one apogee output, which must be compared equal to itself.
// - If it holds a NUL byte (never valid in an output), the bytes before and after the first NUL
//   are two outputs, compared with each other under a few tolerances and ignore lists.
// - A JSON document that nlohmann accepts must read back identical through to_json_text.
// - Each line, quoted by csv_field, must read back as the same CSV cell.
// Only apogee::SpecError may escape the library calls; anything else (another exception, a
// crash, a sanitizer report, a hang, a broken invariant) is a bug.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "apogee/core/error.hpp"
#include "apogee/io/compare.hpp"
#include "apogee/io/csv.hpp"
#include "apogee/io/json_writer.hpp"

namespace {

[[noreturn]] void fail(const char* what, const std::string& detail = {}) {
  std::fprintf(stderr, "fuzz_compare: %s %s\n", what, detail.c_str());
  std::abort();
}

//! Compares every record with itself: must match, every field counted.
void check_self_compare(const apogee::OutputRecords& r) {
  const apogee::CompareResult same = apogee::compare_outputs(r, r);
  if (!same.match()) {
    fail("an output differs from itself:", apogee::format_difference(same.differences.front()));
  }
}

void compare_pair(const apogee::OutputRecords& a, const apogee::OutputRecords& b) {
  apogee::CompareOptions loose;
  loose.rtol = 1e-3;
  loose.atol = 1e-6;
  loose.ignore = {"apogee_m", "constant_q.search", "meta", "t_s", ""};
  for (const apogee::CompareOptions& options : {apogee::CompareOptions{}, loose}) {
    try {
      const apogee::CompareResult result = apogee::compare_outputs(a, b, options);
      for (const apogee::Difference& d : result.differences) {
        (void)apogee::format_difference(d);
        (void)apogee::is_ignored(d.key, options);
      }
    } catch (const apogee::SpecError&) {  // CSV against JSON
    }
  }
}

bool has_non_finite(const nlohmann::ordered_json& v) {
  if (v.is_number_float()) {
    return !std::isfinite(v.get<double>());
  }
  if (v.is_structured()) {
    for (const auto& e : v) {
      if (has_non_finite(e)) {
        return true;
      }
    }
  }
  return false;
}

//! to_json_text must write what nlohmann reads back as the same document.
void check_json_writer(std::string_view text) {
  // to_json_text only writes the tool's own documents (a few levels deep; specs are refused
  // beyond 16) and recurses once per level, as does has_non_finite: skip deeper input.
  constexpr int kMaxDepth = 64;
  int depth = 0, deepest = 0;
  const nlohmann::ordered_json::parser_callback_t track =
      [&](int /*depth*/, nlohmann::ordered_json::parse_event_t event, nlohmann::ordered_json&) {
        using E = nlohmann::ordered_json::parse_event_t;
        if (event == E::object_start || event == E::array_start) {
          deepest = std::max(deepest, ++depth);
        } else if (event == E::object_end || event == E::array_end) {
          --depth;
        }
        return true;
      };
  nlohmann::ordered_json doc;
  try {
    doc = nlohmann::ordered_json::parse(text, track);
  } catch (const nlohmann::ordered_json::exception&) {
    return;
  }
  if (deepest > kMaxDepth || doc.is_discarded() || has_non_finite(doc)) {
    return;  // to_json_text refuses non-finite numbers by design (PhysicsError)
  }
  for (int indent : {-1, 2}) {
    const std::string written = apogee::to_json_text(doc, indent);
    nlohmann::ordered_json back;
    try {
      back = nlohmann::ordered_json::parse(written);
    } catch (const nlohmann::ordered_json::exception& e) {
      fail("to_json_text wrote unreadable JSON:", e.what());
    }
    if (back != doc) {
      fail("to_json_text does not read back:", written.substr(0, 200));
    }
  }
}

//! csv_field(s) in a one-column CSV output must read back as the cell s.
void check_csv_field(std::string_view text) {
  const std::string cell(text.substr(0, text.find('\n')));
  if (cell.find('\0') != std::string::npos) {
    return;  // NUL is refused by the reader, and never written
  }
  const std::string csv = "case,x\n0," + apogee::csv_field(cell) + "\n";
  apogee::OutputRecords r;
  try {
    r = apogee::parse_output(csv, "fuzz.csv");
  } catch (const apogee::SpecError& e) {
    fail("csv_field wrote an unreadable cell:", e.what());
  }
  if (r.records.size() != 1 || r.records[0].fields.size() != 1 ||
      r.records[0].fields[0].second.text != cell) {
    fail("csv_field does not read back:", csv);
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  const std::size_t nul = text.find('\0');
  if (nul == std::string::npos) {
    try {
      const apogee::OutputRecords r = apogee::parse_output(text, "fuzz");
      check_self_compare(r);
      compare_pair(r, r);
    } catch (const apogee::SpecError&) {
    }
    check_json_writer(text);
    check_csv_field(text);
    return 0;
  }
  apogee::OutputRecords a, b;
  try {
    a = apogee::parse_output(std::string_view(text).substr(0, nul), "expected");
    b = apogee::parse_output(std::string_view(text).substr(nul + 1), "actual");
  } catch (const apogee::SpecError&) {
    return 0;
  }
  compare_pair(a, b);
  compare_pair(b, a);
  return 0;
}
