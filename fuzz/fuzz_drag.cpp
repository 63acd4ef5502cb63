// libFuzzer target: the Cd(Mach) file reader (io/drag_file.hpp) on arbitrary bytes. Only
// apogee::SpecError may escape; a table that is read must hold the inline table's rules
// (mach_table_problem finds nothing: at least 2 rows, equal lengths, finite, Mach >= 0 and
// strictly increasing, Cd >= 0) and build the model the spec builds from it.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "apogee/core/error.hpp"
#include "apogee/io/drag_file.hpp"
#include "apogee/models/drag.hpp"

namespace {
[[noreturn]] void fail(const char* what) {
  std::fprintf(stderr, "fuzz_drag: %s\n", what);
  std::abort();
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const apogee::DragFile f = apogee::parse_drag_file(text, "fuzz.csv");
    if (apogee::mach_table_problem(f.mach, f.cd))
      fail("a table that breaks the rules");
    const apogee::MachTableDragCoefficient cd(f.mach, f.cd);
    for (std::size_t i = 0; i < f.mach.size(); ++i) {
      if (cd.at(f.mach[i]) != f.cd[i])
        fail("Cd at a row differs from the row");
    }
  } catch (const apogee::SpecError&) {
    // a refused file: fine
  }
  return 0;
}
