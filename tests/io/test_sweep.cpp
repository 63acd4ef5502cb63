// run_sweep: cases computed on several threads, emitted in case order (also the workload of
// `scripts/test --tsan`, which runs the tests matching 'sweeps|Sweep' under ThreadSanitizer).
#include <gtest/gtest.h>

#include <atomic>
#include <stdexcept>
#include <string>

#include "apogee/io/sweep.hpp"

namespace apogee {
namespace {

std::string run(const Shard& shard, unsigned threads, std::size_t block) {
  SweepSettings settings;
  settings.threads = threads;
  settings.block = block;
  std::string out;
  run_sweep(
      shard, settings, [](std::size_t i) { return std::to_string(i) + ","; },
      [&out](const std::string& text) { out += text; });
  return out;
}

TEST(Sweep, EmitsInCaseOrderWhateverTheThreadCountAndBlock) {
  const Shard shard{3, 250};
  const std::string expected = run(shard, 1, 1024);
  for (const unsigned threads : {2U, 3U, 8U}) {
    for (const std::size_t block : {std::size_t{1}, std::size_t{7}, std::size_t{1024}}) {
      EXPECT_EQ(run(shard, threads, block), expected) << threads << " threads, block " << block;
    }
  }
}

TEST(Sweep, RethrowsTheLowestFailingCaseAfterEmittingTheCasesBeforeIt) {
  SweepSettings settings;
  settings.threads = 4;
  settings.block = 16;
  std::string out;
  std::atomic<int> computed{0};
  auto compute = [&computed](std::size_t i) {
    ++computed;
    if (i == 37 || i == 41) {
      throw std::runtime_error("case " + std::to_string(i));
    }
    return std::to_string(i) + ",";
  };
  try {
    run_sweep({0, 100}, settings, compute, [&out](const std::string& text) { out += text; });
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "case 37");
  }
  EXPECT_EQ(out, run({0, 37}, 1, 1024));
  EXPECT_LE(computed.load(), 48);  // stopped at the block of the failure
}

TEST(Sweep, ProgressIsReportedPerBlockInOrder) {
  SweepSettings settings;
  settings.threads = 3;
  settings.block = 10;
  std::string calls;
  settings.progress = [&calls](std::size_t done, std::size_t total) {
    calls += std::to_string(done) + "/" + std::to_string(total) + " ";
  };
  run_sweep(
      {5, 30}, settings, [](std::size_t) { return std::string("x"); }, [](const std::string&) {});
  EXPECT_EQ(calls, "10/25 20/25 25/25 ");
}

TEST(Sweep, ShardsCoverEveryCaseOnce) {
  for (const std::size_t n : {1U, 2U, 3U, 7U}) {
    std::size_t next = 0;
    for (std::size_t k = 1; k <= n; ++k) {
      const Shard s = shard_of(66, k, n);
      EXPECT_EQ(s.first, next);
      next = s.last;
    }
    EXPECT_EQ(next, 66U);
  }
}

}  // namespace
}  // namespace apogee
