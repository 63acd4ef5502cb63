// libFuzzer target: the motor-file reader (RASP .eng and time_s,thrust_N CSV) on arbitrary
// bytes. The first byte picks the format (even: .eng, odd: CSV), the rest is the file.
// Only apogee::SpecError may escape; a curve that is read must hold the reader's rules: at
// least 2 rows, times from 0 strictly increasing, thrust finite and >= 0, a positive finite
// impulse equal to impulse() at the last row, and for .eng the masses 0 < propellant < total.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "apogee/core/error.hpp"
#include "apogee/io/motor_file.hpp"

namespace {
[[noreturn]] void fail(const char* what) {
  std::fprintf(stderr, "fuzz_motor: %s\n", what);
  std::abort();
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0)
    return 0;
  const std::string format = data[0] % 2 == 0 ? "eng" : "csv";
  const std::string text(reinterpret_cast<const char*>(data + 1), size - 1);
  try {
    const apogee::MotorFile m = apogee::parse_motor_file(text, format, "fuzz." + format);
    const auto& t = m.curve.times();
    const auto& f = m.curve.thrusts();
    if (t.size() < 2 || t.size() != f.size() || t.front() != 0.0)
      fail("a curve without 2 rows from t = 0");
    for (std::size_t i = 0; i < t.size(); ++i) {
      if (!(f[i] >= 0.0) || !std::isfinite(f[i]) || (i > 0 && !(t[i] > t[i - 1])))
        fail("a row breaks the rules");
      if (m.curve.thrust(t[i]) != f[i])
        fail("thrust() differs from a row");
    }
    const double I = m.curve.total_impulse_Ns();
    if (!(I > 0.0) || !std::isfinite(I) || m.curve.impulse(t.back()) != I)
      fail("a bad total impulse");
    if (m.is_eng() && !(*m.propellant_mass_kg > 0.0 && *m.total_mass_kg > *m.propellant_mass_kg))
      fail("bad masses");
  } catch (const apogee::SpecError&) {
    // a refused file: fine
  }
  return 0;
}
