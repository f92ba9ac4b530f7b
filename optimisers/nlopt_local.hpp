#pragma once
// Local refinement with NLopt's derivative-free algorithms ("nlopt:<ALGO>"), within the
// problem's bounds. A run is ONE NLopt run from the start point, however many generations it
// spans: each evolve() replays the run so far from the evaluated points (NLopt's LN_* algorithms
// are deterministic, so it asks for the same points, answered from the population without
// evaluating) and lets it go on for at most `evaluations_per_generation` new evaluations (fewer
// when the Evaluator's budget has less left), each through the Evaluator as a batch of one. A
// checkpoint therefore resumes the same NLopt run, bit-identically. NLopt minimises a
// scalarisation of the objectives (see NloptOptions) subject to the problem's constraints
// (Problem::constraints(), which only LN_COBYLA accepts). Integer genes (and genes with
// lower == upper) are held at their start values; only the others are refined.
#include <cstddef>
#include <string>
#include <vector>

#include "optimisers/optimiser.hpp"

namespace gaitlab {

enum class Scalarisation {
  objective,     // minimise objective `objective` (negated if maximised)
  weighted_sum,  // minimise sum_k weights[k] * (objective k, negated if maximised)
};

struct NloptOptions {
  std::string algorithm = "LN_BOBYQA";          // one of NloptLocal::algorithms()
  std::size_t evaluations_per_generation = 50;  // new evaluations per evolve() (checkpoint), >= 1
  Scalarisation scalarisation = Scalarisation::objective;
  std::size_t objective = 0;          // objective index for Scalarisation::objective
  std::vector<double> weights;        // weighted_sum: one finite weight >= 0 per objective
  double initial_step = 0.1;          // NLopt's first step, fraction of each gene's range, (0, 1]
  double xtol_rel = 1e-8;             // NLopt relative x tolerance, >= 0
  double penalty = 1e10;              // returned (+ violation) for failed evaluations, > 0
  double constraint_tolerance = 0.0;  // COBYLA constraint tolerance, >= 0
  // done() once the NLopt run stopped on its own (tolerance, or 100000 NLopt calls).
  bool stop_when_converged = true;
  bool valid(std::string* why) const;
};

class NloptLocal : public Optimiser {
 public:
  explicit NloptLocal(NloptOptions options = {});  // InputError if !options.valid()
  // The supported algorithm names: LN_BOBYQA, LN_COBYLA, LN_NELDERMEAD, LN_SBPLX.
  static std::vector<std::string> algorithms();
  const NloptOptions& options() const { return options_; }
  std::string name() const override { return "nlopt:" + options_.algorithm; }
  void check(const Problem& problem) const override;
  // Evaluates the start point only: `start`, else default_point(), else the box centre (integer
  // genes rounded). InputError when objective indices or weights do not fit the problem, the
  // problem has constraints and the algorithm is not LN_COBYLA, or no gene is free to refine.
  Population initialise(const Problem& problem, const Vector& start, const Evaluator& evaluator,
                        Rng& rng) const override;
  // Continues the NLopt run whose points `current` holds (current[0] is its start, the rest in
  // evaluation order, as the previous evolve() returned them): returns `current` followed by the
  // points this generation evaluated.
  Population evolve(const Problem& problem, const Population& current, const Evaluator& evaluator,
                    Rng& rng) const override;
  // With stop_when_converged: true when the NLopt run over `population`'s points ends on its own
  // before asking for a point it does not hold (a replay; evaluates nothing).
  bool done(const Problem& problem, const Population& population) const override;

  // The value NLopt minimises at this evaluation: the scalarised objectives, also when a
  // constraint is broken (COBYLA sees those through its constraint functions); penalty +
  // violation when the evaluation failed (core/constrained_problem.hpp evaluation_failed).
  double scalarise(const Problem& problem, const Evaluation& eval) const;
  // Index of the run's best point: feasible first by scalarise(), then by violation (Deb).
  std::size_t best(const Problem& problem, const Population& population) const;

 private:
  NloptOptions options_;
};

}  // namespace gaitlab
