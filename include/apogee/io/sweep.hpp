#pragma once
// Running a sweep: the cases of a spec computed on several threads, emitted in case order.

#include <cstddef>
#include <functional>
#include <string>

namespace apogee {

//! A contiguous slice [first, last) of the case numbers, the K-th of N (1-based K).
struct Shard {
  std::size_t first = 0;
  std::size_t last = 0;
};
//! The K-th of N nearly equal contiguous slices of `count` cases: [floor((K-1) n/N), floor(K n/N)).
Shard shard_of(std::size_t count, std::size_t k, std::size_t n);

//! Settings of a sweep run.
struct SweepSettings {
  unsigned threads = 1;      //!< worker threads (>= 1)
  std::size_t block = 1024;  //!< cases computed between two in-order writes (memory bound)
  //! Called after each block with (cases done, cases in the slice); may be empty.
  std::function<void(std::size_t, std::size_t)> progress;
};

//! Computes `compute(i)` for every i of the shard on `threads` threads and passes the texts to
//! `emit` in increasing i, whatever the thread count: the output is deterministic and memory
//! stays bounded by one block. If `compute` throws, the exception of the lowest failing case is
//! rethrown after the texts of the cases before it have been emitted.
void run_sweep(const Shard& shard, const SweepSettings& settings,
               const std::function<std::string(std::size_t)>& compute,
               const std::function<void(const std::string&)>& emit);

}  // namespace apogee
