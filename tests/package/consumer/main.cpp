// Uses the installed library as a downstream project would: the paper's case at mass ratio 4,
// solved by the one case pipeline and written by the JSON writer. Exit 0 when the optimum is
// the paper's (q_opt = 368.545 m/s, apogee 35 447.4 m: docs/theory/derivation.md §12).
#include <cmath>
#include <cstdio>

#include "apogee/case/case_solver.hpp"
#include "apogee/io/report.hpp"
#include "apogee/io/spec.hpp"

int main() {
  const apogee::Spec spec = apogee::Spec::paper_default({"vehicle.mass_ratio=4"});
  const apogee::Case c = spec.at(0);
  const apogee::CaseResult r = apogee::solve_case(c.spec);
  const auto j = apogee::optimum_json(c, r);
  const double q = j["constant_q"]["q_m_s"].get<double>();
  const double h = j["constant_q"]["apogee_m"].get<double>();
  std::printf("q_opt %.3f m/s, apogee %.1f m\n", q, h);
  return std::abs(q - 368.545) < 5e-4 && std::abs(h - 35447.4) < 0.05 ? 0 : 1;
}
