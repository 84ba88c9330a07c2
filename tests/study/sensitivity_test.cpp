// Morris and Sobol (study/sensitivity.hpp) against functions whose indices
// are known in closed form: the Ishigami function's Sobol indices (Ishigami
// and Homma 1990; the variances below from Sobol' and Levitan 1999), and a
// linear function's elementary effects, which are its slopes times the
// inputs' ranges exactly.

#include "floatarm/study/sensitivity.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <numbers>
#include <stdexcept>

namespace floatarm::study {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kA = 7.0, kB = 0.1;

double ishigami(const std::vector<double>& x) {
  return std::sin(x[0]) + kA * std::sin(x[1]) * std::sin(x[1]) +
         kB * std::pow(x[2], 4) * std::sin(x[0]);
}

// The analytic partial variances on [-pi, pi]^3.
struct IshigamiTruth {
  double v1 = 0.5 * std::pow(1.0 + kB * std::pow(kPi, 4) / 5.0, 2);
  double v2 = kA * kA / 8.0;
  double v13 = kB * kB * std::pow(kPi, 8) * (1.0 / 18.0 - 1.0 / 50.0);
  double v = v1 + v2 + v13;
  double first(int i) const { return i == 0 ? v1 / v : i == 1 ? v2 / v : 0.0; }
  double total(int i) const { return i == 0 ? (v1 + v13) / v : i == 1 ? v2 / v : v13 / v; }
};

InputBox ishigami_box() { return {{-kPi, -kPi, -kPi}, {kPi, kPi, kPi}}; }

std::vector<double> evaluate(const DesignPoints& design, double (*f)(const std::vector<double>&)) {
  std::vector<double> out;
  out.reserve(design.size());
  for (const auto& x : design) out.push_back(f(x));
  return out;
}

TEST(Sensitivity, TheIshigamiTruthIsTheIssuesFigures) {
  const IshigamiTruth truth;
  EXPECT_NEAR(truth.first(0), 0.314, 5e-4);
  EXPECT_NEAR(truth.first(1), 0.442, 5e-4);
  EXPECT_NEAR(truth.total(0), 0.558, 5e-4);
  EXPECT_NEAR(truth.total(1), 0.442, 5e-4);
  EXPECT_NEAR(truth.total(2), 0.244, 5e-4);
}

TEST(Sensitivity, SobolIndicesOfIshigamiAreTheAnalyticOnesWithinTheirSamplingError) {
  SobolOptions options;
  options.base_samples = 8192;
  const DesignPoints design = saltelli_design(ishigami_box(), options);
  ASSERT_EQ(design.size(), sobol_cost(8192, 3));
  const SobolIndices indices = sobol_indices(3, options, evaluate(design, ishigami));
  const IshigamiTruth truth;
  EXPECT_NEAR(indices.variance, truth.v, 0.02 * truth.v);
  for (int i = 0; i < 3; ++i) {
    SCOPED_TRACE(::testing::Message() << "x" << i + 1);
    const SensitivityIndex& s = indices.first_order[static_cast<std::size_t>(i)];
    const SensitivityIndex& st = indices.total[static_cast<std::size_t>(i)];
    // Within four bootstrap standard errors (and the errors are small).
    EXPECT_GT(s.standard_error, 0.0);
    EXPECT_LT(s.standard_error, 0.03);
    EXPECT_LT(st.standard_error, 0.03);
    EXPECT_LE(std::abs(s.value - truth.first(i)), 4.0 * s.standard_error) << s.value;
    EXPECT_LE(std::abs(st.value - truth.total(i)), 4.0 * st.standard_error) << st.value;
    EXPECT_LE(s.low, s.value);
    EXPECT_GE(s.high, s.value);
  }
  // The interaction of x1 and x3: x3 matters only through it.
  EXPECT_GT(indices.total[2].value - indices.first_order[2].value, 0.15);
}

TEST(Sensitivity, TheSamplingErrorShrinksAsTheBaseSampleGrows) {
  SobolOptions small;
  small.base_samples = 512;
  SobolOptions large;
  large.base_samples = 8192;
  const SobolIndices a = sobol_indices(3, small, evaluate(saltelli_design(ishigami_box(), small), ishigami));
  const SobolIndices b = sobol_indices(3, large, evaluate(saltelli_design(ishigami_box(), large), ishigami));
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_LT(b.total[i].standard_error, a.total[i].standard_error) << "x" << i + 1;
  }
}

TEST(Sensitivity, TheSaltelliDesignSwapsOneColumnFromBIntoA) {
  SobolOptions options;
  options.base_samples = 16;
  const InputBox box{{0, 10, -1}, {1, 20, 1}};
  const DesignPoints d = saltelli_design(box, options);
  ASSERT_EQ(d.size(), 16u * 5u);
  for (std::size_t i = 0; i < 3; ++i) {
    for (std::size_t j = 0; j < 16; ++j) {
      const auto& a = d[j];
      const auto& b = d[16 + j];
      const auto& ab = d[(2 + i) * 16 + j];
      for (std::size_t c = 0; c < 3; ++c) EXPECT_EQ(ab[c], c == i ? b[c] : a[c]);
    }
  }
  for (const auto& x : d) {
    for (std::size_t c = 0; c < 3; ++c) {
      EXPECT_GE(x[c], box.lower[c]);
      EXPECT_LT(x[c], box.upper[c]);
    }
  }
  EXPECT_NE(d[0], std::vector<double>(box.lower)) << "the sequence's origin is skipped";
}

double linear(const std::vector<double>& x) { return 3.0 * x[0] - 2.0 * x[1] + 0.0 * x[2] + 1.0; }

TEST(Sensitivity, MorrisEffectsOfALinearFunctionAreItsSlopesTimesTheRanges) {
  const InputBox box{{0, -1, 5}, {2, 1, 6}};
  MorrisOptions options;
  options.trajectories = 12;
  options.levels = 4;
  const DesignPoints design = morris_design(box, options);
  ASSERT_EQ(design.size(), 12u * 4u);
  const MorrisIndices m = morris_indices(box, options, evaluate(design, linear));
  const double expected[] = {3.0 * 2.0, -2.0 * 2.0, 0.0};
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_NEAR(m.mu[i], expected[i], 1e-9) << "x" << i + 1;
    EXPECT_NEAR(m.mu_star[i], std::abs(expected[i]), 1e-9);
    EXPECT_NEAR(m.sigma[i], 0.0, 1e-9) << "a linear function has no interactions";
  }
}

TEST(Sensitivity, MorrisSeesTheIshigamiInteractionAndAnInputThatDoesNotMatter) {
  // Ishigami in its three inputs, plus a fourth it ignores.
  const InputBox box{{-kPi, -kPi, -kPi, 0}, {kPi, kPi, kPi, 1}};
  MorrisOptions options;
  options.trajectories = 40;
  const DesignPoints design = morris_design(box, options);
  std::vector<double> outputs;
  for (const auto& x : design) outputs.push_back(ishigami(x));
  const MorrisIndices m = morris_indices(box, options, outputs);
  EXPECT_EQ(m.mu_star[3], 0.0);
  EXPECT_EQ(m.sigma[3], 0.0);
  for (std::size_t i = 0; i < 3; ++i) EXPECT_GT(m.mu_star[i], 0.5) << "x" << i + 1;
  // x3 acts only through x1: its effects change sign, so mu is far below mu*.
  EXPECT_LT(std::abs(m.mu[2]), 0.5 * m.mu_star[2]);
  EXPECT_GT(m.sigma[2], 0.5 * m.mu_star[2]);
}

TEST(Sensitivity, TheSameSeedGivesTheSameDesignAndIndices) {
  MorrisOptions morris;
  morris.seed = 7;
  EXPECT_EQ(morris_design(ishigami_box(), morris), morris_design(ishigami_box(), morris));
  MorrisOptions other = morris;
  other.seed = 8;
  EXPECT_NE(morris_design(ishigami_box(), morris), morris_design(ishigami_box(), other));

  SobolOptions sobol;
  sobol.base_samples = 256;
  const std::vector<double> f = evaluate(saltelli_design(ishigami_box(), sobol), ishigami);
  const SobolIndices a = sobol_indices(3, sobol, f);
  const SobolIndices b = sobol_indices(3, sobol, f);
  SobolOptions reseeded = sobol;
  reseeded.seed = 99;
  const SobolIndices c = sobol_indices(3, reseeded, f);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(a.total[i].value, b.total[i].value);
    EXPECT_EQ(a.total[i].standard_error, b.total[i].standard_error);
    EXPECT_EQ(a.total[i].value, c.total[i].value) << "the estimate does not depend on the bootstrap";
    EXPECT_NE(a.total[i].standard_error, c.total[i].standard_error);
  }
}

std::string refusal(const std::function<void()>& call) {
  try {
    call();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "accepted";
}

TEST(Sensitivity, BadBoxesOptionsAndOutputsAreRefusedNamingWhat) {
  EXPECT_EQ(refusal([] { validate(InputBox{{0, 1}, {1, 1}}); }).rfind("upper[1]", 0), 0u);
  EXPECT_EQ(refusal([] { validate(InputBox{{NAN}, {1}}); }).rfind("lower[0]", 0), 0u);
  EXPECT_EQ(refusal([] { validate(InputBox{{0, 0}, {1}}); }).rfind("upper", 0), 0u);
  EXPECT_EQ(refusal([] { validate(InputBox{}); }).rfind("lower", 0), 0u);
  MorrisOptions odd;
  odd.levels = 3;
  EXPECT_EQ(refusal([&] { morris_design(ishigami_box(), odd); }).rfind("levels", 0), 0u);
  MorrisOptions one;
  one.trajectories = 1;
  EXPECT_EQ(refusal([&] { morris_design(ishigami_box(), one); }).rfind("trajectories", 0), 0u);
  EXPECT_EQ(refusal([] { morris_indices(ishigami_box(), {}, {1.0, 2.0}); }).rfind("outputs", 0), 0u);
  SobolOptions tiny;
  tiny.base_samples = 1;
  EXPECT_EQ(refusal([&] { saltelli_design(ishigami_box(), tiny); }).rfind("base_samples", 0), 0u);
  SobolOptions options;
  options.base_samples = 4;
  EXPECT_EQ(refusal([&] { sobol_indices(3, options, std::vector<double>(19)); }).rfind("outputs", 0), 0u);
  EXPECT_EQ(refusal([&] { sobol_indices(3, options, std::vector<double>(20, 1.0)); }).rfind("outputs", 0), 0u)
      << "a constant output has no variance to share";
}

}  // namespace
}  // namespace floatarm::study
