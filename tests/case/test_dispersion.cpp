// Dispersion (case/dispersion.hpp): the Monte Carlo mean and spread against quadratures of the
// apogee over the distribution, the standard error's 1/sqrt(N), the same samples for any thread
// count and shard, and percentiles against hand values.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include <Eigen/Eigenvalues>
#include <boost/math/constants/constants.hpp>
#include <boost/math/quadrature/gauss.hpp>

#include "apogee/case/dispersion.hpp"
#include "apogee/core/error.hpp"
#include "apogee/io/spec.hpp"

namespace apogee {
namespace {

Spec paper_spec(double r) {
  return Spec::paper_default({"vehicle.mass_ratio=" + std::to_string(r)});
}

DispersionSettings cd_settings(std::size_t n, double sd = 0.05) {
  DispersionSettings s;
  s.vary = {parse_variation("vehicle.drag_coefficient=normal:0.9:" + std::to_string(sd))};
  s.samples = n;
  s.seed = 7;
  s.threads = 2;
  s.selection = StrategySet::of({Strategy::kConstantQ});
  return s;
}

// E[f(X)] for X ~ N(mu, sigma^2) by the n-point Gauss-Hermite rule (probabilists' weight
// exp(-x^2 / 2)), its nodes and weights from the Jacobi matrix of the Hermite recurrence
// (Golub and Welsch 1969: off-diagonal sqrt(k); node = eigenvalue, weight = the first component
// of its unit eigenvector, squared). Exact for polynomials of degree 2n - 1.
template <class F>
double gauss_hermite_expectation(F&& f, double mu, double sigma, int n) {
  Eigen::MatrixXd jacobi = Eigen::MatrixXd::Zero(n, n);
  for (int k = 1; k < n; ++k)
    jacobi(k, k - 1) = jacobi(k - 1, k) = std::sqrt(static_cast<double>(k));
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(jacobi);
  double sum = 0;
  for (int i = 0; i < n; ++i)
    sum += std::pow(eigen.eigenvectors()(0, i), 2) * f(mu + sigma * eigen.eigenvalues()(i));
  return sum;
}

DispersionResult run(const Spec& spec, const DispersionSettings& s) {
  const SampleCase sample = [&spec](const CaseParameters& v) {
    return spec.sample(v, "test").spec;
  };
  return run_dispersion(sample({{"vehicle.drag_coefficient", 0.9}}), sample, s);
}

TEST(Dispersion, MeanAndSpreadAgainstAQuadratureOverTheNormalCd) {
  // The paper's case at r = 6, constant q at its nominal optimum q*, Cd ~ N(0.9, 0.05^2). The
  // reference: E[h] and E[h^2] of the closed-form apogee h(Cd) = constant_q_trajectory(model(Cd),
  // q*) under the normal density by a 20-point Gauss-Hermite rule (h is smooth in Cd: the rule
  // is exact to round-off), checked against a 30-point Gauss-Legendre rule on mu +- 8 sigma
  // (Boost.Math; the tails beyond carry 1e-15 of the mass). The Monte Carlo mean must be within
  // 3 standard errors of E[h] (a 0.3 % chance of a false alarm, the seed fixed), its standard
  // deviation within 5 % of the quadrature's (the sample SD's own relative error is
  // 1 / sqrt(2 N) = 1.1 %).
  const Spec spec = paper_spec(6);
  const DispersionResult r = run(spec, cd_settings(4000));
  const StrategyDispersion& d = r.strategies.at(0);
  ASSERT_EQ(d.strategy, Strategy::kConstantQ);
  ASSERT_EQ(d.failed, 0u);
  const double q = d.decision, mu = 0.9, sigma = 0.05;
  auto h = [&](double cd) {
    const CaseSpec c = spec.sample({{"vehicle.drag_coefficient", cd}}, "test").spec;
    return constant_q_trajectory(c.paper_model(), q).apogee_m;
  };
  const double m1 = gauss_hermite_expectation(h, mu, sigma, 20);
  const double m2 = gauss_hermite_expectation([&](double x) { return h(x) * h(x); }, mu, sigma, 20);
  const double sd = std::sqrt(m2 - m1 * m1);
  const double root_2pi = std::sqrt(2.0 * boost::math::constants::pi<double>());
  auto pdf = [&](double x) {
    return std::exp(-0.5 * std::pow((x - mu) / sigma, 2)) / (sigma * root_2pi);
  };
  using Rule = boost::math::quadrature::gauss<double, 30>;
  const double m1_legendre =
      Rule::integrate([&](double x) { return h(x) * pdf(x); }, mu - 8 * sigma, mu + 8 * sigma);
  std::printf("E[h] %.6f m (Gauss-Legendre %.6f; MC %.3f +- %.3f), SD %.3f m (MC %.3f)\n", m1,
              m1_legendre, d.apogee->mean, d.apogee->sem, sd, d.apogee->sd);
  EXPECT_NEAR(m1_legendre, m1, 1e-9 * m1);
  EXPECT_LT(std::abs(d.apogee->mean - m1), 3 * d.apogee->sem);
  EXPECT_NEAR(d.apogee->sd, sd, 0.05 * sd);
  EXPECT_NEAR(d.nominal_apogee_m, h(0.9), 1e-9 * h(0.9));
}

TEST(Dispersion, StandardErrorFallsAsOneOverRootN) {
  // 16 times the samples, a quarter of the standard error: sem = sd / sqrt(N), and the sample SD
  // of either run is within a few per cent of the true one (1 / sqrt(2 N)), so the ratio is
  // 4 within 10 %.
  const Spec spec = paper_spec(6);
  const double sem_1k = run(spec, cd_settings(1000)).strategies[0].apogee->sem;
  const double sem_16k = run(spec, cd_settings(16000)).strategies[0].apogee->sem;
  std::printf("sem at N = 1000: %.4f m, at 16000: %.4f m, ratio %.3f\n", sem_1k, sem_16k,
              sem_1k / sem_16k);
  EXPECT_NEAR(sem_1k / sem_16k, 4.0, 0.4);
}

TEST(Dispersion, TheSamplesDoNotDependOnThreadsOrShards) {
  // Sample i draws from (seed, i) alone: one thread, three threads and two shards fly the same
  // values to the same apogees, bit for bit.
  const Spec spec = paper_spec(4);
  DispersionSettings s = cd_settings(200);
  s.selection = StrategySet::of({Strategy::kConstantQ, Strategy::kConstantMdot});
  s.vary.push_back(parse_variation("vehicle.dry_mass_kg=uniform:190:210"));
  s.threads = 1;
  const DispersionResult one = run(spec, s);
  s.threads = 3;
  const DispersionResult three = run(spec, s);
  s.first = 0;
  s.count = 77;
  const DispersionResult a = run(spec, s);
  s.first = 77;
  s.count = 123;
  const DispersionResult b = run(spec, s);
  ASSERT_EQ(one.values.size(), 200u);
  for (std::size_t k = 0; k < 200; ++k) {
    const DispersionResult& shard = k < 77 ? a : b;
    const std::size_t j = k < 77 ? k : k - 77;
    EXPECT_EQ(shard.indices[j], k);
    for (std::size_t v = 0; v < 2; ++v) {
      EXPECT_EQ(one.values[k][v].second, three.values[k][v].second);
      EXPECT_EQ(one.values[k][v].second, shard.values[j][v].second);
    }
    for (std::size_t st = 0; st < 2; ++st) {
      EXPECT_EQ(one.strategies[st].flights[k].apogee_m, three.strategies[st].flights[k].apogee_m);
      EXPECT_EQ(one.strategies[st].flights[k].apogee_m, shard.strategies[st].flights[j].apogee_m);
    }
  }
}

TEST(Dispersion, PercentilesAndMomentsOfKnownSets) {
  // Type 7 (NumPy's default) on 1..10: p = 1 + 9 p / 100; the sample SD of 1..10 is
  // sqrt(55 / 6).
  std::vector<double> x;
  for (int i = 10; i >= 1; --i)
    x.push_back(i);
  const Statistics s = statistics_of(x);
  EXPECT_DOUBLE_EQ(s.mean, 5.5);
  EXPECT_NEAR(s.sd, std::sqrt(55.0 / 6.0), 1e-14);
  EXPECT_NEAR(s.sem, std::sqrt(55.0 / 6.0) / std::sqrt(10.0), 1e-14);
  for (std::size_t k = 0; k < kPercentiles.size(); ++k)
    EXPECT_NEAR(s.percentiles[k], 1.0 + 9.0 * kPercentiles[k] / 100.0, 1e-12) << kPercentiles[k];
  EXPECT_THROW(statistics_of({}), std::invalid_argument);
}

TEST(Dispersion, DrawsFollowTheirDistributions) {
  // 20000 draws of each kind: the mean within 4 standard errors of the distribution's, and
  // the uniform and triangular draws inside their supports.
  const std::vector<Variation> vary = {parse_variation("a=uniform:2:5"),
                                       parse_variation("b=triangular:1:2:6"),
                                       parse_variation("c=normal:-3:0.5")};
  const double means[] = {3.5, 3.0, -3.0};
  const double sds[] = {3.0 / std::sqrt(12.0), std::sqrt((1 + 4 + 36 - 2 - 6 - 12) / 18.0), 0.5};
  std::vector<std::vector<double>> draws(3);
  for (std::size_t i = 0; i < 20000; ++i) {
    const CaseParameters v = sample_values(vary, 11, i);
    for (std::size_t k = 0; k < 3; ++k)
      draws[k].push_back(v[k].second);
  }
  for (std::size_t k = 0; k < 3; ++k) {
    const Statistics s = statistics_of(draws[k]);
    EXPECT_LT(std::abs(s.mean - means[k]), 4 * sds[k] / std::sqrt(20000.0)) << k;
    EXPECT_NEAR(s.sd, sds[k], 0.03 * sds[k]) << k;
  }
  for (double x : draws[0])
    EXPECT_TRUE(x >= 2 && x <= 5);
  for (double x : draws[1])
    EXPECT_TRUE(x >= 1 && x <= 6);
}

TEST(Dispersion, BadDistributionsAreRefusedWithTheRule) {
  for (const char* bad : {"normal:0.9", "normal:0.9:0", "normal:0.9:-1", "uniform:2:1",
                          "triangular:1:3:2", "lognormal:1:2", "normal:a:1", "normal:nan:1",
                          "uniform:1:2:3", "normal:0x1:1", "normal:1:inf", "normal: 1:1"}) {
    EXPECT_THROW(parse_distribution(bad), UsageError) << bad;
  }
  EXPECT_THROW(parse_variation("normal:0.9:0.1"), UsageError);
  EXPECT_EQ(to_string(parse_distribution("triangular:1:2:3")), "triangular:1:2:3");
}

TEST(Dispersion, WidthsInPercentAndTheNominalCenterDrawTheAbsoluteFormsSamples) {
  // normal:0.55:10% is SD 0.055 to the bit (the same text a person would write), so its samples
  // are those of normal:0.55:0.055; every relative form equals the absolute form that writes out
  // its numbers (to_string), and draws the same samples from the same seed.
  const Distribution rel = parse_distribution("normal:0.55:10%");
  const Distribution abs = parse_distribution("normal:0.55:0.055");
  EXPECT_EQ(rel.b, abs.b);
  EXPECT_EQ(to_string(rel), "normal:0.55:0.055");
  EXPECT_EQ(parse_distribution("normal:nominal:10%", 0.55).b, abs.b);
  const Distribution tri = parse_distribution("triangular:nominal:10%", 0.5);
  EXPECT_EQ(tri.b, 0.5);
  EXPECT_NEAR(tri.a, 0.45, 1e-16);
  EXPECT_NEAR(tri.c, 0.55, 1e-16);
  const Distribution uni = parse_distribution("uniform:-200:5%");  // |center| P / 100
  EXPECT_EQ(uni.a, -210.0);
  EXPECT_EQ(uni.b, -190.0);
  for (const std::string& text :
       {std::string("normal:0.55:10%"), std::string("triangular:0.5:10%"),
        std::string("uniform:200:5%"), std::string("normal:nominal:2.5%")}) {
    const Variation relative =
        parse_variation("x=" + text, [](const std::string&) { return std::optional<double>(0.9); });
    const Variation absolute = parse_variation("x=" + to_string(relative.distribution));
    for (std::size_t i = 0; i < 50; ++i)
      EXPECT_EQ(sample_values({relative}, 7, i)[0].second,
                sample_values({absolute}, 7, i)[0].second)
          << text;
  }
  // A percentage is a width only; `nominal` needs the spec's value; 0 % is no spread.
  for (const char* bad : {"normal:10%:0.1", "triangular:0.1:10%:0.3", "normal:0.9:0%",
                          "uniform:1:2%:3", "normal:0.9:x%"})
    EXPECT_THROW(parse_distribution(bad), UsageError) << bad;
  EXPECT_THROW(parse_distribution("normal:nominal:10%"), UsageError);
}

TEST(Dispersion, AValueThatBreaksARuleFailsItsSampleOnly) {
  // Cd ~ N(0.9, 0.6^2) draws negative drag coefficients (Cd >= 0) in 7 % of the samples: those
  // fail with the rule, the others stand.
  const DispersionResult r = run(paper_spec(6), cd_settings(500, 0.6));
  const StrategyDispersion& d = r.strategies[0];
  EXPECT_GT(d.failed, 10u);
  EXPECT_LT(d.failed, 80u);
  EXPECT_NE(d.first_failure.find("drag_coefficient"), std::string::npos) << d.first_failure;
  EXPECT_EQ(d.apogee->count, 500 - d.failed);
}

TEST(Dispersion, TheRobustBurnRaisesItsPercentileAndCostsNominalApogee) {
  // P10 over the same samples: the robust decision's P10 is at least the nominal decision's
  // (the search interval holds the nominal one), and flown on the nominal case it reaches at most
  // the nominal optimum (which maximises the nominal apogee).
  const Spec spec = paper_spec(6);
  const DispersionSettings s = cd_settings(400);
  const SampleCase sample = [&spec](const CaseParameters& v) {
    return spec.sample(v, "test").spec;
  };
  const CaseSpec nominal = sample({{"vehicle.drag_coefficient", 0.9}});
  const DispersionResult r = run_dispersion(nominal, sample, s);
  const RobustBurn b = robust_burn(nominal, sample, r, r.strategies[0], 10.0, 2);
  std::printf("P10: nominal q %.3f -> %.3f m; robust q %.3f -> %.3f m, nominal cost %.4f m\n",
              r.strategies[0].decision, b.nominal_percentile_apogee_m, b.decision,
              b.percentile_apogee_m, b.nominal_cost_m);
  EXPECT_GE(b.percentile_apogee_m, b.nominal_percentile_apogee_m - 1e-9);
  EXPECT_GE(b.nominal_cost_m, -1e-6);
  // An independent reference: P10 of the closed-form apogees of the same samples, scanned over
  // a grid of q in [q*/2, 2 q*] (the search's interval). The search's P10 is at least the
  // grid's best (a grid point is a candidate the search must not lose to), and its decision is
  // within two grid steps of the grid's best.
  std::vector<PaperModel> models;
  for (const CaseParameters& v : r.values)
    models.push_back(sample(v).paper_model());
  auto p10_at = [&](double q) {
    std::vector<double> h;
    for (const PaperModel& m : models)
      h.push_back(constant_q_trajectory(m, q).apogee_m);
    return percentile(h, 10.0);
  };
  const double q_nominal = r.strategies[0].decision;
  const int steps = 300;
  const double step = 1.5 * q_nominal / steps;
  double best_q = 0, best_p10 = -1;
  for (int i = 0; i <= steps; ++i) {
    const double q = 0.5 * q_nominal + i * step, p = p10_at(q);
    if (p > best_p10)
      std::tie(best_q, best_p10) = std::pair{q, p};
  }
  std::printf("grid: best q %.3f -> P10 %.3f m\n", best_q, best_p10);
  EXPECT_GE(b.percentile_apogee_m, best_p10 - 1e-9 * best_p10);
  EXPECT_NEAR(b.decision, best_q, 2 * step);
  EXPECT_NEAR(p10_at(b.decision), b.percentile_apogee_m, 1e-9 * b.percentile_apogee_m);
  EXPECT_NEAR(b.nominal_percentile_apogee_m,
              percentile(
                  [&] {
                    std::vector<double> a;
                    for (const SampleFlight& f : r.strategies[0].flights)
                      a.push_back(f.apogee_m);
                    return a;
                  }(),
                  10.0),
              1e-9);
}

}  // namespace
}  // namespace apogee
