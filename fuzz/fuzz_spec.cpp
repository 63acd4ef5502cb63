// libFuzzer target: the spec reader and validator on arbitrary bytes.
// Every input must either give a valid Spec or throw SpecError; anything else (another
// exception, a crash, a sanitizer report, a hang) is a bug.
#include <cstddef>
#include <cstdint>
#include <string>

#include "apogee/core/error.hpp"
#include "apogee/io/spec.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const apogee::Spec spec = apogee::Spec::from_text(text, "fuzz.json");
    // Expand a few cases: the decoding of the sweep must hold for any valid spec.
    const std::size_t n = spec.case_count();
    for (std::size_t i : {std::size_t{0}, n / 2, n - 1}) {
      const apogee::Case c = spec.at(i);
      (void)c.spec.paper_model();
    }
  } catch (const apogee::SpecError&) {
  }
  return 0;
}
