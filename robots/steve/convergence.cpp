#include "robots/steve/convergence.hpp"

#include <algorithm>
#include <cmath>

#include "core/error.hpp"

namespace gaitlab::steve {

const std::vector<ConvergedFigure>& convergence_figures() {
  static const std::vector<ConvergedFigure> figures = {
      {"speed_mps", "m/s", &RolloutResult::speed_mps},
      {"lateral_m", "m", &RolloutResult::lateral_m},
      {"rotation_deg", "deg", &RolloutResult::rotation_deg},
      {"gyro_deg", "deg", &RolloutResult::gyro_deg},
      {"slip_ratio", "1", &RolloutResult::slip_ratio},
      {"max_sector_deg", "deg", &RolloutResult::max_sector_deg}};
  return figures;
}

double convergence_figure(const RolloutResult& r, std::size_t index) {
  return r.*convergence_figures().at(index).value;
}

double convergence_tolerance(std::size_t index, double finest) {
  const double relative = 0.05 * std::abs(finest);
  switch (index) {
    case 0:
      return relative;
    case 1:
      return std::max(relative, 0.005);
    case 4:
      return std::max(relative, 0.01);
    default:  // rotation, gyro, sector: degrees
      return std::max(relative, 1.0);
  }
}

ConvergenceReport check_convergence(const Robot& robot, const WalkParams& params,
                                    const RolloutOptions& options,
                                    const std::vector<int>& factors) {
  if (factors.size() < 2) throw InputError("convergence: at least two physics steps to compare");
  // Every step is checked before any walk runs.
  std::vector<RolloutOptions> steps;
  for (int f : factors) {
    if (f < 1 || f > PhysicsOptions::kMaxSubsteps)
      throw InputError("convergence: factors must be in 1.." +
                       std::to_string(PhysicsOptions::kMaxSubsteps) + ", got " + std::to_string(f));
    RolloutOptions o = options;
    o.physics.substeps = options.physics.substeps * f;
    std::string why;
    if (!o.valid(&why)) throw InputError("convergence at " + std::to_string(f) + "x: " + why);
    steps.push_back(std::move(o));
  }
  ConvergenceReport out;
  for (const auto& o : steps) {
    ConvergenceRun run;
    run.substeps = o.physics.substeps;
    run.dt_s = o.physics.control_period / o.physics.substeps;
    run.result = run_walk(robot, params, o);
    out.runs.push_back(std::move(run));
  }
  const RolloutResult& base = out.runs.front().result;
  const RolloutResult& fine = out.runs.back().result;
  const std::size_t n = convergence_figures().size();
  out.converged = base.feasible && fine.feasible;
  if (!out.converged)
    out.worst = base.feasible ? "feasible only at the default step" : "infeasible";
  const bool feasible = out.converged;
  double worst = 1.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double a = convergence_figure(base, i), b = convergence_figure(fine, i);
    out.change.push_back(a - b);
    const double ratio = std::abs(a - b) / convergence_tolerance(i, b);
    out.within.push_back(ratio <= 1.0);
    if (ratio > 1.0) out.converged = false;
    if (feasible && ratio > worst) {
      worst = ratio;
      out.worst = convergence_figures()[i].name;
    }
  }
  return out;
}

}  // namespace gaitlab::steve
