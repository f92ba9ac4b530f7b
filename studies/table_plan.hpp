#pragma once
// `gaitlab table`, stage 1 (plan): the optimisation jobs of the table as values, from its
// options alone. Nothing here runs or writes anything.
#include <cstddef>
#include <map>
#include <string>
#include <vector>

#include "driver/optimise_job.hpp"
#include "studies/thesis_table.hpp"

namespace gaitlab {

// One optimisation run of the table: `name` (ga, nsga2, honest) on gait `gait` with seed `seed`,
// into work/<name>-<gait>/seed<seed>.
struct TableJob {
  std::string name, gait;
  std::size_t seed = 0;
  OptimiseJob job;
};

struct TablePlan {
  std::vector<std::string> gaits{"basic", "tripod"};
  std::size_t ga_evaluations = 0;     // rollouts per GA run: 10 + 6 per generation (4 elites)
  std::size_t nsga2_generations = 0;  // NSGA-II generations on the GA's budget (last one cut)
  std::map<std::string, std::vector<std::string>> honest_constraints;  // per gait
  bool robust = false;  // robust jobs planned (TableOptions::robust and both engines built)
  // The honest runs first (the longest, so none starts last), then per gait GA and NSGA-II per
  // seed: the order the batch starts them in.
  std::vector<TableJob> jobs;
  std::string work;  // the run folders' parent

  // The job `name` on `gait` with seed `seed`; std::logic_error when the plan has none.
  std::size_t index(const std::string& name, const std::string& gait, std::size_t seed) const;
};

// The table's jobs in `work` (TableOptions::valid() must hold).
TablePlan plan_table(const TableOptions& options, const std::string& work);

// The BOBYQA refinement of the trained basic walk (its start, a parameter file), in `work`.
OptimiseJob refine_job(const TableOptions& options, const std::string& work,
                       const std::string& start);

}  // namespace gaitlab
