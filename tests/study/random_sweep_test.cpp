// The random axis of a sweep (random_sampler.hpp, point_random.hpp): the
// generator against SplitMix64's published sequence, reproducibility (point i
// depends on (seed, i) only), the draws' ranges and distributions (targets
// uniform by area in the annulus, log-uniform mass ratios), how it combines
// with the other axes, the point limit, every refusal naming its field, and a
// study validated on random points.

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "floatarm/core/kinematics.hpp"
#include "floatarm/core/paper_system.hpp"
#include "floatarm/study/aggregates.hpp"
#include "floatarm/study/point_random.hpp"
#include "floatarm/study/sweep_grid.hpp"
#include "random_models.hpp"
#include "study_fixtures.hpp"

namespace floatarm::study {
namespace {

using core::Vec3;
using testing::field_of;

SweepSpec random_sweep(std::uint64_t count, std::uint64_t seed) {
  SweepSpec spec;
  spec.base = testing::short_scenario();
  RandomSampler random;
  random.count = count;
  random.seed = seed;
  random.mass_ratios = RandomRange{1.0, 100.0, true};
  random.targets = WorkspaceTargets{};
  random.joint_offsets = RandomRange{-0.3, 0.3, false};
  spec.axes.random = random;
  return spec;
}

// The paper arm's first joint at its default start, by the link poses (not by
// the sampler's own base-pose-and-origin route).
Vec3 paper_shoulder() {
  const core::RobotModel model(core::paper_model_spec());
  return core::link_world_poses(model, core::paper_initial_configuration(model))[1].position;
}

bool same_point(const SweepPoint& a, const SweepPoint& b) {
  if (!testing::same_bits(a.mass_ratio, b.mass_ratio)) return false;
  for (int k = 0; k < 3; ++k) {
    if (!testing::same_bits(a.target_m[k], b.target_m[k])) return false;
  }
  if (a.joint_offsets.size() != b.joint_offsets.size()) return false;
  for (std::size_t j = 0; j < a.joint_offsets.size(); ++j) {
    if (!testing::same_bits(a.joint_offsets[j], b.joint_offsets[j])) return false;
  }
  return true;
}

TEST(PointRandom, SplitMix64IsThePublishedSequence) {
  // Vigna's splitmix64.c from state 1234567 (Rosetta Code, "Pseudo-random numbers/Splitmix64").
  SplitMix64 random(1234567);
  EXPECT_EQ(random.next(), 6457827717110365317ULL);
  EXPECT_EQ(random.next(), 3203168211198807973ULL);
  EXPECT_EQ(random.next(), 9817491932198370423ULL);
  EXPECT_EQ(random.next(), 4593380528125082431ULL);
  EXPECT_EQ(random.next(), 16408922859458223821ULL);
}

TEST(PointRandom, AUnitNumberIsTheTop53BitsOverTwoToThe53) {
  SplitMix64 random(1234567);
  EXPECT_EQ(random.next_unit(), static_cast<double>(6457827717110365317ULL >> 11) / 9007199254740992.0);
  SplitMix64 many(42);
  for (int i = 0; i < 10000; ++i) {
    const double u = many.next_unit();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
  }
}

TEST(PointRandom, StreamsOfPointsSeedsAndQuantitiesDiffer) {
  const auto first = [](std::uint64_t seed, std::uint64_t index, RandomStream stream) {
    return point_random(seed, index, stream).next();
  };
  EXPECT_EQ(first(7, 3, RandomStream::Target), first(7, 3, RandomStream::Target));
  EXPECT_NE(first(7, 3, RandomStream::Target), first(7, 4, RandomStream::Target));
  EXPECT_NE(first(7, 3, RandomStream::Target), first(8, 3, RandomStream::Target));
  EXPECT_NE(first(7, 3, RandomStream::Target), first(7, 3, RandomStream::MassRatio));
  EXPECT_NE(first(0, 0, RandomStream::Target), first(0, 1, RandomStream::Target));
}

TEST(RandomSweep, TheSameSeedGivesTheSamePointsAndPointIDoesNotDependOnTheCount) {
  const SweepGrid a(random_sweep(40, 7));
  const SweepGrid b(random_sweep(40, 7));
  const SweepGrid shorter(random_sweep(9, 7));
  ASSERT_EQ(a.size(), 40u);
  ASSERT_EQ(shorter.size(), 9u);
  for (std::uint64_t i = 0; i < a.size(); ++i) EXPECT_TRUE(same_point(a.point(i), b.point(i))) << i;
  for (std::uint64_t i = 0; i < shorter.size(); ++i) EXPECT_TRUE(same_point(a.point(i), shorter.point(i))) << i;
  // Nor on the order they are built in.
  const SweepGrid fresh(random_sweep(40, 7));
  EXPECT_TRUE(same_point(fresh.point(31), a.point(31)));
  EXPECT_TRUE(same_point(fresh.point(2), a.point(2)));
}

TEST(RandomSweep, DifferentSeedsGiveDifferentPoints) {
  const SweepGrid a(random_sweep(50, 7));
  const SweepGrid b(random_sweep(50, 8));
  int same_targets = 0, same_mass_ratios = 0;
  for (std::uint64_t i = 0; i < 50; ++i) {
    same_targets += a.point(i).target_m == b.point(i).target_m;
    same_mass_ratios += a.point(i).mass_ratio == b.point(i).mass_ratio;
  }
  EXPECT_EQ(same_targets, 0);
  EXPECT_EQ(same_mass_ratios, 0);
  // And the points of one seed differ from one another.
  EXPECT_NE(a.point(0).target_m, a.point(1).target_m);
}

TEST(RandomSweep, AQuantityAddedLeavesTheOthersDraws) {
  SweepSpec targets_only = random_sweep(20, 11);
  targets_only.axes.random->mass_ratios.reset();
  targets_only.axes.random->joint_offsets.reset();
  const SweepGrid all(random_sweep(20, 11));
  const SweepGrid some(targets_only);
  for (std::uint64_t i = 0; i < 20; ++i) {
    EXPECT_EQ(all.point(i).target_m, some.point(i).target_m);
    EXPECT_TRUE(some.point(i).joint_offsets.empty());
    EXPECT_DOUBLE_EQ(some.point(i).mass_ratio, core::kPaperMassRatio);  // the base model's
  }
}

TEST(RandomSweep, TargetsAreInTheWorkspaceAnnulusAndUniformByArea) {
  const std::uint64_t n = 4000;
  const SweepGrid grid(random_sweep(n, 3));
  const Vec3 centre = paper_shoulder();
  // The paper's arm: l1 = l2 = 2 m, so 0 <= r <= 4 m; the default margin 5 % of 4 m.
  const double r_min = 0.2, r_max = 3.8;
  const double r_mid = 2.0;
  std::uint64_t inside_mid = 0, inside_mid_area = 0, upper = 0, right = 0;
  for (std::uint64_t i = 0; i < n; ++i) {
    const Vec3 t = grid.point(i).target_m;
    ASSERT_EQ(t.z(), 0.0);
    const Vec3 d = t - centre;
    const double r = d.norm();
    ASSERT_GE(r, r_min - 1e-12) << i;
    ASSERT_LE(r, r_max + 1e-12) << i;
    inside_mid += r < r_mid;
    inside_mid_area += r * r < 0.5 * (r_min * r_min + r_max * r_max);  // half the area
    upper += d.y() > 0.0;
    right += d.x() > 0.0;
  }
  const auto share = [n](std::uint64_t k) { return static_cast<double>(k) / static_cast<double>(n); };
  // Binomial standard error at n = 4000 is at most 0.008; these allow 5 of it.
  EXPECT_NEAR(share(inside_mid_area), 0.5, 0.04);
  // Uniform by area: P(r < 2) = (2² − 0.2²) / (3.8² − 0.2²) = 0.275 (uniform in r would give 0.5).
  EXPECT_NEAR(share(inside_mid), (4.0 - 0.04) / (14.44 - 0.04), 0.04);
  EXPECT_NEAR(share(upper), 0.5, 0.04);
  EXPECT_NEAR(share(right), 0.5, 0.04);
}

TEST(RandomSweep, ExplicitRadiiAndAMarginSetTheAnnulus) {
  SweepSpec spec = random_sweep(500, 5);
  spec.axes.random->targets = ShellTargets{1.0, 1.5};
  const Vec3 centre = paper_shoulder();
  const SweepGrid shell(spec);
  for (std::uint64_t i = 0; i < shell.size(); ++i) {
    const double r = (shell.point(i).target_m - centre).norm();
    ASSERT_GE(r, 1.0 - 1e-12);
    ASSERT_LE(r, 1.5 + 1e-12);
  }
  spec.axes.random->targets = WorkspaceTargets{0.25};  // 1 m of the 4 m reach off each edge
  const SweepGrid margin(spec);
  for (std::uint64_t i = 0; i < margin.size(); ++i) {
    const double r = (margin.point(i).target_m - centre).norm();
    ASSERT_GE(r, 1.0 - 1e-12);
    ASSERT_LE(r, 3.0 + 1e-12);
  }
}

TEST(RandomSweep, ASpatialShellIsUniformByVolumeAndTheWorkspaceIsRefused) {
  std::mt19937_64 rng(5);
  SweepSpec spec;
  spec.base = testing::short_scenario();
  spec.base.model = floatarm::testing::random_spatial_spec(rng, 3, 10.0);
  spec.base.target_m = Vec3(0.5, 0.5, 0.5);
  RandomSampler random;
  random.count = 3000;
  random.seed = 9;
  random.targets = ShellTargets{0.5, 1.5};
  spec.axes.random = random;
  const SweepGrid grid(spec);
  const core::RobotModel model(spec.base.model);
  const Vec3 centre = core::link_world_poses(model, core::default_initial_configuration(model))[1].position;
  std::uint64_t inner_half = 0, above = 0;
  for (std::uint64_t i = 0; i < grid.size(); ++i) {
    const Vec3 d = grid.point(i).target_m - centre;
    const double r = d.norm();
    ASSERT_GE(r, 0.5 - 1e-12);
    ASSERT_LE(r, 1.5 + 1e-12);
    inner_half += r * r * r < 0.5 * (0.125 + 3.375);  // half the shell's volume
    above += d.z() > 0.0;
  }
  EXPECT_NEAR(static_cast<double>(inner_half) / 3000.0, 0.5, 0.05);
  EXPECT_NEAR(static_cast<double>(above) / 3000.0, 0.5, 0.05);

  spec.axes.random->targets = WorkspaceTargets{};
  EXPECT_EQ(field_of([&] { SweepGrid g(spec); }), "axes.random.targets");
}

TEST(RandomSweep, MassRatiosAreInRangeAndLogUniform) {
  const std::uint64_t n = 4000;
  const SweepGrid grid(random_sweep(n, 21));
  double sum = 0.0, sum_log = 0.0;
  for (std::uint64_t i = 0; i < n; ++i) {
    const double m = grid.point(i).mass_ratio;
    ASSERT_GE(m, 1.0);
    ASSERT_LE(m, 100.0);
    sum += m;
    sum_log += std::log(m);
    // The point's scenario has that mass ratio.
    if (i < 5) {
      EXPECT_NEAR(core::RobotModel(grid.scenario(i).model).mass_ratio(), m, 1e-12 * m);
    }
  }
  // ln R_M uniform on [0, ln 100]: mean ln 10 (sd 1.33, standard error 0.021).
  EXPECT_NEAR(sum_log / static_cast<double>(n), std::log(10.0), 0.1);
  // Mean of a log-uniform on [a, b]: (b − a) / ln(b / a) = 21.5 (sd 25, standard error 0.4);
  // a uniform one would give 50.5.
  EXPECT_NEAR(sum / static_cast<double>(n), 99.0 / std::log(100.0), 2.0);

  SweepSpec uniform = random_sweep(n, 21);
  uniform.axes.random->mass_ratios = RandomRange{2.0, 8.0, false};
  const SweepGrid flat(uniform);
  double flat_sum = 0.0;
  for (std::uint64_t i = 0; i < n; ++i) {
    ASSERT_GE(flat.point(i).mass_ratio, 2.0);
    ASSERT_LE(flat.point(i).mass_ratio, 8.0);
    flat_sum += flat.point(i).mass_ratio;
  }
  EXPECT_NEAR(flat_sum / static_cast<double>(n), 5.0, 0.15);  // sd 1.73, standard error 0.03
}

TEST(RandomSweep, JointOffsetsAreAddedToTheStart) {
  const SweepGrid grid(random_sweep(200, 4));
  const core::RobotModel model(core::paper_model_spec());
  const core::VecX start = core::paper_initial_configuration(model);
  double largest = 0.0;
  for (std::uint64_t i = 0; i < grid.size(); ++i) {
    const SweepPoint p = grid.point(i);
    ASSERT_EQ(p.joint_offsets.size(), 2u);
    const core::VecX q0 = grid.scenario(p).q0;
    ASSERT_EQ(q0.size(), start.size());
    for (int k = 0; k < 3; ++k) EXPECT_EQ(q0(k), start(k));  // the base stays where it starts
    for (int j = 0; j < 2; ++j) {
      const double offset = q0(3 + j) - start(3 + j);
      ASSERT_GE(offset, -0.3 - 1e-12);
      ASSERT_LE(offset, 0.3 + 1e-12);
      EXPECT_NEAR(offset, p.joint_offsets[static_cast<std::size_t>(j)], 1e-15);
      largest = std::max(largest, std::abs(offset));
    }
  }
  EXPECT_GT(largest, 0.25);  // they spread over the range, not a constant
}

TEST(RandomSweep, CombinesWithSchedulesAndAMassRatioAxis) {
  SweepSpec spec = random_sweep(5, 2);
  spec.axes.random->mass_ratios.reset();
  spec.axes.mass_ratios = ValueList{3.0, 25.0};
  spec.axes.schedules = std::vector<core::UpdateSchedule>{core::HeuristicUpdates{}, core::NoUpdates{}};
  const SweepGrid grid(spec);
  ASSERT_EQ(grid.size(), 2u * 5 * 2);
  ASSERT_EQ(grid.axes().size(), 3u);
  EXPECT_EQ(grid.axes()[1].kind, AxisKind::Random);
  EXPECT_EQ(grid.axes()[1].name, "random");
  // The last axis varies fastest: points 0 and 1 are random point 0 with each schedule,
  // and every mass ratio meets the same random targets (a paired design).
  EXPECT_EQ(grid.point(0).target_m, grid.point(1).target_m);
  EXPECT_NE(grid.point(0).schedule_index, grid.point(1).schedule_index);
  EXPECT_EQ(grid.point(2).target_m, grid.point(10 + 2).target_m);
  EXPECT_EQ(grid.point(2).mass_ratio, 3.0);
  EXPECT_EQ(grid.point(12).mass_ratio, 25.0);
  EXPECT_NE(grid.point(0).target_m, grid.point(2).target_m);

  // Zip: every axis has count values.
  SweepSpec zip = random_sweep(2, 2);
  zip.combination = Combination::Zip;
  zip.axes.schedules = std::vector<core::UpdateSchedule>{core::HeuristicUpdates{}, core::NoUpdates{}};
  EXPECT_EQ(SweepGrid(zip).size(), 2u);
  zip.axes.random->count = 3;
  EXPECT_EQ(field_of([&] { SweepGrid g(zip); }), "axes");
}

TEST(RandomSweep, TheCountIsCountedWithoutDrawingAndTheLimitHolds) {
  SweepSpec spec = random_sweep(60000, 1);
  spec.axes.schedules = std::vector<core::UpdateSchedule>{core::HeuristicUpdates{}, core::NoUpdates{}};
  spec.max_points = 120000;
  EXPECT_EQ(point_count(spec), 120000u);
  spec.max_points = 119999;  // the random axis counts count values, times the schedules
  try {
    point_count(spec);
    ADD_FAILURE() << "accepted";
  } catch (const core::SpecError& e) {
    EXPECT_EQ(e.field(), "axes");
    EXPECT_EQ(e.kind(), core::SpecError::Kind::OverLimit);
  }
  EXPECT_EQ(field_of([&] { SweepGrid g(random_sweep(kDefaultMaxPoints + 1, 1)); }), "axes");
  SweepSpec big = random_sweep(std::uint64_t{1} << 40, 1);
  big.max_points = std::uint64_t{1} << 41;
  EXPECT_EQ(point_count(big), std::uint64_t{1} << 40);  // immediate: nothing is drawn
}

TEST(RandomSweep, EveryRefusalNamesItsField) {
  const auto field = [](const std::function<void(SweepSpec&)>& change) {
    SweepSpec spec = random_sweep(10, 1);
    change(spec);
    return field_of([&] { point_count(spec); });
  };
  const double nan = std::nan("");
  EXPECT_EQ(field([](SweepSpec&) {}), "");
  EXPECT_EQ(field([](SweepSpec& s) { s.axes.random->count = 0; }), "axes.random.count");
  EXPECT_EQ(field([](SweepSpec& s) { s.axes.random->mass_ratios = RandomRange{10, 5, false}; }),
            "axes.random.mass_ratios.from");
  EXPECT_EQ(field([](SweepSpec& s) { s.axes.random->mass_ratios = RandomRange{0, 5, true}; }),
            "axes.random.mass_ratios.from");
  EXPECT_EQ(field([](SweepSpec& s) { s.axes.random->mass_ratios = RandomRange{0, 5, false}; }),
            "axes.random.mass_ratios.from");
  EXPECT_EQ(field([&](SweepSpec& s) { s.axes.random->mass_ratios = RandomRange{nan, 5, false}; }),
            "axes.random.mass_ratios.from");
  EXPECT_EQ(field([&](SweepSpec& s) { s.axes.random->mass_ratios = RandomRange{1, nan, false}; }),
            "axes.random.mass_ratios.to");
  EXPECT_EQ(field([](SweepSpec& s) { s.axes.random->joint_offsets = RandomRange{0.1, 0.2, true}; }),
            "axes.random.joint_offsets.log");
  EXPECT_EQ(field([](SweepSpec& s) { s.axes.random->joint_offsets = RandomRange{0.3, -0.3, false}; }),
            "axes.random.joint_offsets.from");
  EXPECT_EQ(field([](SweepSpec& s) { s.axes.random->targets = WorkspaceTargets{0.5}; }),
            "axes.random.targets.margin_fraction");
  EXPECT_EQ(field([](SweepSpec& s) { s.axes.random->targets = WorkspaceTargets{-0.1}; }),
            "axes.random.targets.margin_fraction");
  EXPECT_EQ(field([](SweepSpec& s) { s.axes.random->targets = ShellTargets{2.0, 1.0}; }),
            "axes.random.targets.r_min_m");
  EXPECT_EQ(field([](SweepSpec& s) { s.axes.random->targets = ShellTargets{-1.0, 1.0}; }),
            "axes.random.targets.r_min_m");
  EXPECT_EQ(field([](SweepSpec& s) { s.axes.random->targets = ShellTargets{0.0, 0.0}; }),
            "axes.random.targets.r_max_m");
  EXPECT_EQ(field([&](SweepSpec& s) { s.axes.random->targets = ShellTargets{0.0, nan}; }),
            "axes.random.targets.r_max_m");
  EXPECT_EQ(field([](SweepSpec& s) { s.axes.mass_ratios = ValueList{3.0}; }), "axes.random.mass_ratios");
  EXPECT_EQ(field([](SweepSpec& s) { s.axes.targets = TargetList{Vec3(1, 1, 0)}; }), "axes.random.targets");
  // "workspace" is the two-link annulus: a three-link arm must give its radii.
  EXPECT_EQ(field([](SweepSpec& s) {
              core::LinkSpec third = s.base.model.links.back();
              third.name = "link3";
              third.origin.position = Vec3(third.length_m, 0, 0);
              s.base.model.links.push_back(third);
            }),
            "axes.random.targets");
}

TEST(RandomSweep, AggregatesLeaveTheRandomAxisOutAndHaveNoTables) {
  SweepSpec spec = random_sweep(3, 1);
  spec.axes.schedules = std::vector<core::UpdateSchedule>{core::HeuristicUpdates{}, core::NoUpdates{}};
  const SweepGrid grid(spec);
  std::vector<PointResult> results;
  for (std::uint64_t i = 0; i < grid.size(); ++i) {
    PointResult r;
    r.point = grid.point(i);
    r.failed = true;
    r.error = "not run";
    results.push_back(r);
  }
  const SweepAggregates a = aggregate(grid, results);
  EXPECT_EQ(a.overall.points, 6u);
  ASSERT_EQ(a.axes.size(), 1u);
  EXPECT_EQ(a.axes[0].axis, "schedules");
  EXPECT_TRUE(a.tables.empty());
}

TEST(RandomSweep, AStudyValidatedOnRandomPointsRuns) {
  StudySpec spec;
  spec.training = testing::tiny_sweep();
  SweepSpec validation = random_sweep(3, 7);
  validation.axes.random->mass_ratios = RandomRange{2.0, 30.0, true};
  validation.axes.random->joint_offsets = RandomRange{-0.1, 0.1, false};
  spec.validation = validation;
  spec.coefficients = {{Coefficient::A0, 40.0, 70.0, 55.0}, {Coefficient::A1, 0.0, 35.0, 35.0}};
  spec.optimizer.stopping.max_evaluations = 4;
  const StudyResult result = run_study(spec, StudyOptions{});
  ASSERT_TRUE(result.paper_validation.has_value());
  ASSERT_TRUE(result.fitted_validation.has_value());
  EXPECT_FALSE(result.paper_validation->failed) << result.paper_validation->message;
  EXPECT_EQ(result.paper_validation->value.components.points, 3u);
  EXPECT_EQ(result.fitted_validation->value.components.points, 3u);
  ASSERT_EQ(result.paper_validation->value.point_mass_ratios.size(), 3u);
  for (double m : result.paper_validation->value.point_mass_ratios) {
    EXPECT_GE(m, 2.0);
    EXPECT_LE(m, 30.0);
  }
  // A bad random member of the validation sweep is named under "validation".
  spec.validation->axes.random->mass_ratios = RandomRange{0.0, 30.0, true};
  EXPECT_EQ(field_of([&] { run_study(spec, StudyOptions{}); }), "validation.axes.random.mass_ratios.from");
}

}  // namespace
}  // namespace floatarm::study
