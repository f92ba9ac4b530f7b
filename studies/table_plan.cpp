#include "studies/table_plan.hpp"

#include <stdexcept>

#include "core/paths.hpp"
#include "studies/engine_transfer.hpp"

namespace gaitlab {

namespace {

std::string tripod_free_space() {
  return source_path("robots/steve/spaces/tripod_free.toml");
}

OptimiseJob table_job(const TableOptions& o, const std::string& work, const std::string& optimiser,
                      const std::string& name, const std::string& gait, std::size_t seed) {
  OptimiseJob job;
  job.optimiser = optimiser;
  job.problem = "gait-" + gait;
  job.problem_config.rollout.physics = o.physics;
  job.seed = seed;
  job.out = work + "/" + name + "-" + gait + "/seed" + std::to_string(seed);
  job.quiet = true;
  return job;
}

}  // namespace

std::size_t TablePlan::index(const std::string& name, const std::string& gait,
                             std::size_t seed) const {
  for (std::size_t k = 0; k < jobs.size(); ++k)
    if (jobs[k].name == name && jobs[k].gait == gait && jobs[k].seed == seed) return k;
  throw std::logic_error("gaitlab table: no job " + name + " " + gait + " seed " +
                         std::to_string(seed));
}

TablePlan plan_table(const TableOptions& o, const std::string& work) {
  TablePlan plan;
  plan.work = work;
  plan.ga_evaluations = 10 + 6 * o.generations;  // 4 elites are not re-evaluated
  // NSGA-II (population 10) gets exactly the GA's rollout budget; its last generation is cut to
  // what is left (driver/run.hpp), so even one GA generation leaves it a generation to run.
  plan.nsga2_generations = (plan.ga_evaluations - 10 + 9) / 10;
  for (const auto& gait : plan.gaits) plan.honest_constraints[gait] = honest_constraints(gait);
  plan.robust = o.honest && o.robust && engine_available(other_engine(o.physics.engine));
  auto add = [&](const std::string& name, const std::string& gait, std::size_t s, OptimiseJob job) {
    plan.jobs.push_back({name, gait, s, std::move(job)});
  };
  // Honest rows: speed, maximised under the honesty constraints and the thesis's trained
  // rotation and gyro as caps, which is the question of issue 12 (how fast can a walk go that
  // does not slide, roll or leave its sectors?). By NSGA-II (Deb's constraint-domination): the
  // thesis GA's uniform reset stalls within 5% of the preset's fitness under these bounds, and
  // NSGA-II on eq. (19) stalled there too, and so did population 20 on speed (seed 1: 0.053
  // m/s after 400 rollouts, where population 40 reaches 0.086 m/s in 1,240).
  if (o.honest)
    for (const auto& gait : plan.gaits)
      for (std::size_t s = o.first_seed; s < o.first_seed + o.seeds; ++s) {
        OptimiseJob job = table_job(o, work, "nsga2", "honest", gait, s);
        job.problem_config.gait_objectives = {"speed"};
        job.optimiser_config.population = o.honest_population;
        job.generations = o.honest_generations;
        job.constraints = plan.honest_constraints.at(gait);
        // Past the thesis: the tripod's honest search frees what its protocol keeps fixed.
        if (gait == "tripod") job.problem_config.space = tripod_free_space();
        // Robust: the same run scored on both engines, worst of each (studies/engine_transfer).
        if (plan.robust) {
          OptimiseJob robust = job;
          robust.out = work + "/robust-" + gait + "/seed" + std::to_string(s);
          robust.problem_config.engines = {o.physics.engine, other_engine(o.physics.engine)};
          add("robust", gait, s, std::move(robust));
        }
        add("honest", gait, s, std::move(job));
      }
  for (const auto& gait : plan.gaits)
    for (std::size_t s = o.first_seed; s < o.first_seed + o.seeds; ++s) {
      OptimiseJob ga = table_job(o, work, "ga", "ga", gait, s);
      ga.problem_config.gait_objectives = {"fitness"};
      ga.generations = o.generations;
      add("ga", gait, s, std::move(ga));
      OptimiseJob nsga2 = table_job(o, work, "nsga2", "nsga2", gait, s);
      nsga2.optimiser_config.population = 10;
      // Deb's uniform initial population (with the default walk as one member): starting
      // around the default, as the GA does, explores less and finds slower fronts here.
      nsga2.evaluations = plan.ga_evaluations;
      add("nsga2", gait, s, std::move(nsga2));
    }
  return plan;
}

OptimiseJob refine_job(const TableOptions& o, const std::string& work, const std::string& start) {
  OptimiseJob job;
  job.optimiser = "nlopt:LN_BOBYQA";
  job.problem = "gait-basic";
  job.problem_config.rollout.physics = o.physics;
  job.problem_config.gait_objectives = {"fitness"};
  job.evaluations = o.refine_evaluations;  // one NLopt run of this many rollouts
  job.start = start;
  job.out = work + "/bobyqa-basic";
  job.quiet = true;
  return job;
}

}  // namespace gaitlab
