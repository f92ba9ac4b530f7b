// GCC 12 -Wrestrict false positive from core/problem.hpp (see tests/optimisers/test_problems.hpp).
#pragma GCC diagnostic ignored "-Wrestrict"
#include "core/constrained_problem.hpp"

#include <gtest/gtest.h>

#include <memory>

#include "core/error.hpp"

namespace gaitlab {
namespace {

// f = (x0, x1), one metric "m" = x0 + x1; rejects x0 > 0.9 (a "fall", violation 0.5).
class Plane : public Problem {
 public:
  std::string name() const override { return "plane"; }
  std::size_t dimension() const override { return 2; }
  Vector lower() const override { return {0, 0}; }
  Vector upper() const override { return {1, 1}; }
  std::vector<ObjectiveInfo> objectives() const override {
    return {{"a", Sense::minimise, "m"}, {"b", Sense::maximise, "m"}};
  }
  std::vector<std::string> metric_names() const override { return {"m"}; }
  Evaluation evaluate(const Vector& x) const override {
    Evaluation e;
    e.objectives = {x[0], x[1]};
    e.metrics = {x[0] + x[1]};
    if (x[0] > 0.9) e.feasible = false, e.reason = "fell", e.violation = 0.5;
    return e;
  }
};

TEST(ConstrainedProblem, ParsesObjectivesThenMetricsAndNamesBadInput) {
  const Plane p;
  const Constraint a = parse_constraint(p, "a<=0.25");
  EXPECT_FALSE(a.on_metric);
  EXPECT_EQ(a.index, 0u);
  EXPECT_TRUE(a.upper);
  EXPECT_EQ(a.bound, 0.25);
  const Constraint m = parse_constraint(p, "m>=-1e-3");
  EXPECT_TRUE(m.on_metric);
  EXPECT_FALSE(m.upper);
  EXPECT_EQ(constraint_text(m), "m>=-0.001");
  try {
    parse_constraint(p, "speed<=1");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(),
                 "--constraint 'speed<=1': 'speed' is neither an objective nor a metric of "
                 "'plane' (valid: a, b, m)");
  }
  // A name that is an objective and a metric too (the gait problem's fitness) is listed once.
  class Both : public Plane {
    std::vector<std::string> metric_names() const override { return {"m", "a"}; }
  };
  try {
    parse_constraint(Both{}, "speed<=1");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(),
                 "--constraint 'speed<=1': 'speed' is neither an objective nor a metric of "
                 "'plane' (valid: a, b, m)");
  }
  EXPECT_THROW(parse_constraint(p, "a<1"), InputError);
  EXPECT_THROW(parse_constraint(p, "a<=1x"), InputError);
  EXPECT_THROW(parse_constraint(p, "a<=inf"), InputError);
  EXPECT_THROW(parse_constraint(p, "<=1"), InputError);
}

TEST(ConstrainedProblem, ViolationIsTheSumOfNormalisedGapsAndFailuresRankLast) {
  const ConstrainedProblem p(std::make_shared<Plane>(), {parse_constraint(Plane(), "a<=0.5"),
                                                         parse_constraint(Plane(), "b>=0.5"),
                                                         parse_constraint(Plane(), "m<=0")});
  // Met (m = 0 at the origin is on the bound, b breaks).
  Evaluation e = p.evaluate({0.5, 0.0});
  EXPECT_FALSE(e.feasible);
  // b: gap 0.5, scale 0.5 -> 0.5; m: gap 0.5, bound 0 -> scale 1 -> 1/3.
  EXPECT_DOUBLE_EQ(e.violation, 0.5 / 1.0 + 0.5 / 1.5);
  EXPECT_EQ(e.reason, "breaks b>=0.5 (0); breaks m<=0 (0.5)");
  const ConstrainedProblem loose(std::make_shared<Plane>(), {parse_constraint(Plane(), "a<=0.5")});
  e = loose.evaluate({0.5, 0.3});
  EXPECT_TRUE(e.feasible);
  EXPECT_EQ(e.violation, 0.0);
  e = loose.evaluate({0.8, 0.3});
  EXPECT_FALSE(e.feasible);
  EXPECT_DOUBLE_EQ(e.violation, 0.3 / 0.8);
  EXPECT_FALSE(evaluation_failed(loose, e));
  // The inner problem's own failure: C + its violation, behind every constraint breaker.
  e = loose.evaluate({0.95, 0.3});
  EXPECT_FALSE(e.feasible);
  EXPECT_EQ(e.reason, "fell");
  EXPECT_DOUBLE_EQ(e.violation, 1.5);
  EXPECT_TRUE(evaluation_failed(loose, e));
  EXPECT_EQ(loose.constraints().size(), 1u);
  EXPECT_EQ(loose.name(), "plane");
}

}  // namespace
}  // namespace gaitlab

namespace gaitlab {
namespace {

// Plane as a batched problem, counting its batch calls.
class BatchedPlane : public Plane {
 public:
  bool batched() const override { return true; }
  std::vector<Evaluation> evaluate_batch(const std::vector<Vector>& batch) const override {
    ++calls;
    return Plane::evaluate_batch(batch);
  }
  mutable int calls = 0;
};

TEST(ConstrainedProblem, ABatchedInnerProblemStaysBatchedAndEachPointIsJudged) {
  auto inner = std::make_shared<BatchedPlane>();
  Plane plain;
  ConstrainedProblem batched(inner, {parse_constraint(plain, "m<=1")});
  ConstrainedProblem single(std::make_shared<Plane>(), {parse_constraint(plain, "m<=1")});
  EXPECT_TRUE(batched.batched());
  EXPECT_FALSE(single.batched());
  const std::vector<Vector> xs = {{0.2, 0.3}, {0.8, 0.7}, {0.95, 0}};
  const auto got = batched.evaluate_batch(xs);
  EXPECT_EQ(inner->calls, 1);
  ASSERT_EQ(got.size(), 3u);
  for (std::size_t i = 0; i < xs.size(); ++i) {
    const Evaluation want = single.evaluate(xs[i]);
    EXPECT_EQ(got[i].feasible, want.feasible) << i;
    EXPECT_EQ(got[i].violation, want.violation) << i;
    EXPECT_EQ(got[i].reason, want.reason) << i;
  }
  EXPECT_TRUE(got[0].feasible);
  EXPECT_FALSE(got[1].feasible);     // m = 1.5 breaks m<=1
  EXPECT_GE(got[2].violation, 1.0);  // the inner rejection ranks behind
}

}  // namespace
}  // namespace gaitlab
