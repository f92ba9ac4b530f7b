#pragma once
// Convergence of a walk in the physics step: the same walk (same controller, same control
// period) at the default physics step and at 2x and 4x finer ones, and each figure's change.
// A figure that moves when only the integrator's step changes was made by the integrator, not
// by the robot, so a table row, a trained walk or an optimiser's front is only as credible as
// this check (`gaitlab converge`, the table's convergence column).
#include <string>
#include <vector>

#include "robots/steve/rollout.hpp"

namespace gaitlab::steve {

// The figures compared, in this order; each with its tolerance (see converged()).
struct ConvergedFigure {
  const char* name;  // as RolloutResult and walk --json spell them
  const char* unit;  // m/s, m, deg, 1
  double RolloutResult::*value;
};
const std::vector<ConvergedFigure>& convergence_figures();  // speed_mps .. max_sector_deg
// A figure of a rollout by its convergence_figures() index.
double convergence_figure(const RolloutResult& r, std::size_t index);

// Tolerances (the physics-trust issue): speed, lateral and slip within 5% of the finest step's
// value; rotation, gyro and the sector excursion within 5% or 1 deg, whichever is larger.
// Figures whose finest value is near zero get an absolute floor, so a walk that barely drifts
// is not refused for a drift of a tenth of a millimetre: lateral 5% or 5 mm (1% of a 0.5 m
// walk), slip 5% or 0.01. Returns the allowed |change| of figure `index` at `finest`.
double convergence_tolerance(std::size_t index, double finest);

struct ConvergenceRun {
  int substeps = 0;
  double dt_s = 0;
  RolloutResult result;  // result.torque_reversals: the servo chatter at this step
};

struct ConvergenceReport {
  std::vector<ConvergenceRun> runs;  // default step first, then finer
  // Per figure: change of the default step's value from the finest step's, and whether it is
  // within tolerance. A walk that is feasible at one step and not at another is not converged.
  std::vector<double> change;
  std::vector<bool> within;
  bool converged = false;
  std::string worst;  // the figure furthest outside its tolerance ("" when converged)
};

// Runs `params` with `options` at options.physics.substeps x each factor (factors[0] is
// normally 1) and compares the first run with the last.
ConvergenceReport check_convergence(const Robot& robot, const WalkParams& params,
                                    const RolloutOptions& options,
                                    const std::vector<int>& factors = {1, 2, 4});

}  // namespace gaitlab::steve
