// The table's analyse stage on made-up runs (no rollouts): which GA seed is the trained row,
// which honest seed is the honest row, what the NSGA-II front holds.
#include "studies/table_analysis.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "benchmarks/catalogue.hpp"

namespace gaitlab {
namespace {

// A walk's metrics in GaitProblem::metric_names() order, from the figures the table reads.
Vector metrics(const Problem& p, double speed, double lateral, double rotation, double gyro,
               double fitness, double slip = 0.05, double sector = 20.0) {
  const GaitMetrics m(p);
  Vector v(p.metric_names().size(), 0.0);
  v[m.speed] = speed;
  v[m.forward] = 5 * speed;
  v[m.lateral] = lateral;
  v[m.rotation] = rotation;
  v[m.gyro] = gyro;
  v[m.fitness] = fitness;
  v[m.slip] = slip;
  v[m.support] = 1.0;
  v[m.sector] = sector;
  return v;
}

OptimiseOutcome outcome(std::unique_ptr<Problem> p, std::vector<Vector> ms, bool has_best = true) {
  OptimiseOutcome o;
  for (auto& m : ms) {
    Individual ind;
    ind.eval.metrics = m;
    // Objectives as the problem declares them, from the metrics.
    const GaitMetrics g(*p);
    for (const auto& info : p->objectives())
      ind.eval.objectives.push_back(info.name == "speed"      ? m[g.speed]
                                    : info.name == "lateral"  ? std::abs(m[g.lateral])
                                    : info.name == "rotation" ? m[g.rotation]
                                    : info.name == "gyro"     ? m[g.gyro]
                                                              : m[g.fitness]);
    o.run.population.push_back(ind);
  }
  o.run.evaluations = 16;
  o.has_best = has_best;
  o.best = 0;
  o.best_value = has_best ? o.run.population[0].eval.objectives[0] : 0.0;
  o.problem = std::move(p);
  return o;
}

std::unique_ptr<Problem> gait(const std::vector<std::string>& objectives) {
  ProblemConfig c;
  c.gait_objectives = objectives;
  return make_problem("gait-basic", c);
}

TEST(TableAnalysis, TrainedRowIsTheMedianGaSeedAndHonestTheFastestHonestOne) {
  auto fitness = gait({"fitness"});
  std::vector<OptimiseOutcome> ga, nsga2, honest;
  for (double f : {500.0, 100.0, 300.0})
    ga.push_back(outcome(gait({"fitness"}), {metrics(*fitness, f / 5000, 0.01, 5, 20, f)}));
  for (int s = 0; s < 3; ++s) {
    const Vector a = metrics(*fitness, 0.1, 0.01, 4, 15, 400),
                 b = metrics(*fitness, 0.05, 0, 1, 5, 240);
    nsga2.push_back(outcome(gait({"speed", "lateral", "rotation", "gyro"}), {a, b, a}));
  }
  honest.push_back(outcome(gait({"speed"}), {metrics(*fitness, 0.07, 0.01, 3, 10, 300)}));
  honest.push_back(outcome(gait({"speed"}), {metrics(*fitness, 0.01, 0, 1, 1, 50)}, false));
  honest.push_back(outcome(gait({"speed"}), {metrics(*fitness, 0.09, 0.01, 3, 12, 320)}));
  TableRow untrained;
  untrained.speed_mps = 0.05;
  const GaitAnalysis a =
      analyse_gait("basic", ga, nsga2, honest, untrained, {"slip_ratio<=0.2"}, 4);
  EXPECT_EQ(a.trained_seed, 6u);  // seeds 4, 5, 6: fitness 500, 100, 300; the median is seed 6
  EXPECT_EQ(a.trained.outcome, "trained_basic");
  EXPECT_DOUBLE_EQ(a.trained.fitness, 300.0);
  EXPECT_DOUBLE_EQ(a.trained.fitness_q1, 200.0);
  EXPECT_DOUBLE_EQ(a.trained.fitness_q3, 400.0);
  // Each seed's front: two points, the repeated individual counted once.
  EXPECT_EQ(a.front.size(), 6u);
  EXPECT_EQ(a.pareto.front_size, 2u);
  EXPECT_EQ(a.pareto.fitter_seeds, 3u);  // 400 >= 300 on every seed
  // (0.1 m/s, 0.01 m, 4, 15) dominates the trained row's (0.06 m/s, 0.01 m, 5, 20).
  EXPECT_EQ(a.pareto.dominating_seeds, 3u);
  // The honest row: seed 6 (0.09 m/s) over seed 4 (0.07); seed 5 found none.
  EXPECT_EQ(a.honest.seed, 6u);
  EXPECT_EQ(a.honest.feasible_seeds, 2u);
  EXPECT_DOUBLE_EQ(a.honest_summary.speed_mps, 0.09);
  ASSERT_EQ(a.honest_summary.seed_speeds.size(), 3u);
  EXPECT_TRUE(std::isnan(a.honest_summary.seed_speeds[1]));
  EXPECT_DOUBLE_EQ(a.honest_summary.target_factor, 2.0);
  EXPECT_EQ(a.evaluations, 9u * 16u);
}

TEST(TableAnalysis, RowFlagsComeFromTheFigures) {
  auto p = gait({"fitness"});
  const GaitMetrics m(*p);
  const TableRow calm = row_from("x", metrics(*p, 0.05, 0, 1, 5, 250, 0.1, 22.5), m);
  EXPECT_FALSE(calm.slides);       // slip 0.1 is the limit, not over it
  EXPECT_FALSE(calm.left_sector);  // 22.5 deg is the sector's edge
  const TableRow wild = row_from("x", metrics(*p, 0.05, 0, 1, 5, 250, 0.11, 22.6), m);
  EXPECT_TRUE(wild.slides);
  EXPECT_TRUE(wild.left_sector);
  EXPECT_THROW(GaitMetrics(*make_problem("zdt1")), std::logic_error);
}

}  // namespace
}  // namespace gaitlab
