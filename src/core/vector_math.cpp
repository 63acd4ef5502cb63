// exp and log of each element of a short array (vector_math.hpp): glibc's libmvec two at a time
// where the build found it, else std::exp and std::log one by one.

#include "apogee/core/vector_math.hpp"

#include <cmath>
#include <cstddef>

#ifndef APOGEE_HAVE_LIBMVEC
#define APOGEE_HAVE_LIBMVEC 0
#endif

#if APOGEE_HAVE_LIBMVEC
#include <emmintrin.h>

// glibc's libmvec, the x86-64 vector ABI's two-lane (SSE2, "b") variants; each is an indirect
// function that picks the SSE4 or the SSE2 code for the processor it runs on.
extern "C" __m128d _ZGVbN2v_exp(__m128d x);  // NOLINT(bugprone-reserved-identifier)
extern "C" __m128d _ZGVbN2v_log(__m128d x);  // NOLINT(bugprone-reserved-identifier)
#endif

namespace apogee {
namespace {

#if APOGEE_HAVE_LIBMVEC
using Pair = __m128d (*)(__m128d);
constexpr Pair kExpPair = _ZGVbN2v_exp;
constexpr Pair kLogPair = _ZGVbN2v_log;
// y = f(x) on the elements [0, n - n % 2), two at a time; returns where the rest begins.
std::size_t pairs(Pair f, const double* x, double* y, std::size_t n) {
  std::size_t i = 0;
  for (; i + 2 <= n; i += 2)
    _mm_storeu_pd(y + i, f(_mm_loadu_pd(x + i)));
  return i;
}
#else
using Pair = std::nullptr_t;
constexpr Pair kExpPair = nullptr;
constexpr Pair kLogPair = nullptr;
std::size_t pairs(Pair /*f*/, const double* /*x*/, double* /*y*/, std::size_t /*n*/) {
  return 0;
}
#endif

}  // namespace

void exp_each(const double* x, double* y, std::size_t n) {
  for (std::size_t i = pairs(kExpPair, x, y, n); i < n; ++i)
    y[i] = std::exp(x[i]);
}

void log_each(const double* x, double* y, std::size_t n) {
  for (std::size_t i = pairs(kLogPair, x, y, n); i < n; ++i)
    y[i] = std::log(x[i]);
}

bool vector_math_uses_libmvec() {
  return APOGEE_HAVE_LIBMVEC != 0;
}

}  // namespace apogee
