// Running a sweep (sweep.hpp): a shard's cases computed on several threads, emitted in order.

#include "apogee/io/sweep.hpp"

#include <algorithm>
#include <atomic>
#include <exception>
#include <limits>
#include <thread>
#include <vector>

namespace apogee {

Shard shard_of(std::size_t count, std::size_t k, std::size_t n) {
  // floor(count j / n) without overflowing the product: (count / n) j + floor((count % n) j / n),
  // the second product in long double only when it could overflow 64 bits.
  const auto bound = [&](std::size_t j) {
    const std::size_t whole = count / n * j;
    const std::size_t rest = count % n;
    if (j == 0 || rest <= std::numeric_limits<std::size_t>::max() / j) {
      return whole + rest * j / n;
    }
    return whole + static_cast<std::size_t>(static_cast<long double>(rest) * j / n);
  };
  return {bound(k - 1), bound(k)};
}

void run_sweep(const Shard& shard, const SweepSettings& settings,
               const std::function<std::string(std::size_t)>& compute,
               const std::function<void(const std::string&)>& emit) {
  const std::size_t total = shard.last - shard.first;
  const std::size_t block = std::max<std::size_t>(1, settings.block);
  const unsigned threads = std::max(1u, settings.threads);
  std::vector<std::string> texts(std::min(block, total));
  std::vector<std::exception_ptr> errors(texts.size());
  for (std::size_t start = shard.first; start < shard.last; start += block) {
    const std::size_t size = std::min(block, shard.last - start);
    std::atomic<std::size_t> next{0};
    auto work = [&] {
      for (std::size_t j = next++; j < size; j = next++) {
        try {
          texts[j] = compute(start + j);
          errors[j] = nullptr;
        } catch (...) {
          errors[j] = std::current_exception();
        }
      }
    };
    if (threads == 1 || size == 1) {
      work();
    } else {
      std::vector<std::jthread> pool;
      const auto n = static_cast<unsigned>(std::min<std::size_t>(threads, size));
      for (unsigned t = 1; t < n; ++t) {
        pool.emplace_back(work);
      }
      work();
    }  // the jthreads join here
    for (std::size_t j = 0; j < size; ++j) {
      if (errors[j]) {
        std::rethrow_exception(errors[j]);
      }
      emit(texts[j]);
    }
    if (settings.progress) {
      settings.progress(start + size - shard.first, total);
    }
  }
}

}  // namespace apogee
