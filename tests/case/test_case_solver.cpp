// The paper's case end to end through the library: docs/theory/derivation.md §12 table.
#include <gtest/gtest.h>

#include "apogee/io/report.hpp"
#include "apogee/io/spec.hpp"

namespace apogee {
namespace {

TEST(Smoke, PaperDefaultReproducesDerivationTable) {
  const Spec spec = Spec::paper_default();
  ASSERT_EQ(spec.case_count(), 3u);
  // q_opt and h_max of docs/theory/derivation.md §12 (an independent DOP853 at rtol 1e-12,
  // 200-point Gauss-Legendre), printed to 6 and 6 significant digits: agreement to half a unit of
  // the last digit.
  const double q_opt[] = {368.545, 407.787, 442.292};
  const double h_max[] = {35447.4, 49829.7, 61111.5};
  for (std::size_t i = 0; i < 3; ++i) {
    const CaseResult r = solve_case(spec.at(i).spec);
    EXPECT_NEAR(r.constant_q()->decision, q_opt[i], 0.5e-3);
    EXPECT_NEAR(r.constant_q()->trajectory.apogee_m, h_max[i], 0.05);
  }
}

}  // namespace
}  // namespace apogee
