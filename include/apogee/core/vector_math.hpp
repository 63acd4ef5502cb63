#pragma once
// exp and log of each element of a short array: the nodes of a quadrature, whose transcendental
// functions are most of the paper model's closed forms (docs/theory/derivation.md §3.5). Where the
// build found glibc's vector math library (libmvec, x86-64), two elements at a time by its
// SSE2 functions of the x86-64 vector ABI (indirect functions that pick SSE4 code where the
// processor has it); elsewhere one by one with std::exp and std::log. On 20 node values
// (bench/: BM_ExpEach, BM_LogEach beside BM_ExpOneByOne, BM_LogOneByOne) exp takes 0.4 and log
// 0.9 of the time of the scalar functions. glibc's libmvec page
// (sourceware.org/glibc/wiki/libmvec) states its functions were tested against 4 ulp; its
// manual's table of errors leaves them out. tests/core/test_vector_math.cpp holds them to 4 ulp of
// std::exp and std::log (measured: 3 and 1 ulp) on exp's finite range below 709 and on log's
// from the subnormals to the largest doubles, and to the scalar functions' results beyond
// (inf, 0, NaN).
//
// Usage:
//   exp_each(x.data(), y.data(), n);  // y[i] = exp(x[i]), i < n; x and y may be the same array

#include <cstddef>

namespace apogee {

//! y[i] = exp(x[i]) for i < n; x == y allowed.
void exp_each(const double* x, double* y, std::size_t n);
//! y[i] = log(x[i]) for i < n; x == y allowed.
void log_each(const double* x, double* y, std::size_t n);
//! True when exp_each and log_each use libmvec (reported by the tests and the benchmarks).
bool vector_math_uses_libmvec();

}  // namespace apogee
