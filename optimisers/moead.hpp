#pragma once
// MOEA/D (Zhang & Li, "MOEA/D: A multiobjective evolutionary algorithm based on decomposition",
// IEEE TEC 11(6) 2007), with the neighbourhood mating probability and replacement limit of
// MOEA/D-DE (Li & Zhang, IEEE TEC 13(2) 2009). Population member i is the current solution of
// subproblem i, whose weight vector is the i-th of the Das-Dennis directions
// (core/reference_directions.hpp); its neighbourhood B(i) is the T weight vectors nearest to it
// (itself included; ties by index). One generation:
// - For every subproblem i, in a random order: the mating pool is B(i) with probability delta,
//   else the whole population. Variation "sbx": two distinct random pool members, SBX (eta_c,
//   p_c), the first child; "de": y = x_i + F (x_r2 - x_r3) per gene with probability CR (one
//   gene always), r2 != r3 from the pool. Then polynomial mutation (eta_m, p_m = 1/n) and the
//   box (clamped; integers rounded).
// - The N children are evaluated as one batch (see below), then taken in the same order: each
//   updates the ideal point z, then replaces at most `replacements` members of its pool (0: no
//   limit, the 2007 paper) whose subproblem it solves at least as well: Tchebycheff
//   g = max_j w_j |f_j - z_j| (w_j = 0 counts as 1e-6) or PBI g = d1 + theta d2 (d1 the
//   distance of f - z along w, d2 across it), under Deb's constraint-domination first (a
//   feasible child beats an infeasible member, of two infeasible the smaller violation wins).
// Different from the papers on purpose, so that the population is the whole state (a resumed
// run continues exactly) and the evaluator gets whole batches (threads, ranks):
// - The children of a generation are all bred from the population at its start and evaluated
//   together; the papers breed each child after the previous one's replacements.
// - z is recomputed from the population at each generation's start, then updated by each
//   child; the papers keep it across generations (the difference: a point no subproblem kept).
// - No external archive: the run's front is the final population's non-dominated set.
// - The pool is sampled from: replacement candidates in a random order of the pool, as in
//   MOEA/D-DE.
#include <cstddef>
#include <string>

#include "optimisers/optimiser.hpp"

namespace gaitlab {

enum class Decomposition { tchebycheff, pbi };
enum class MoeadVariation { sbx, de };

struct MoeadOptions {
  // 0: default_directions for the problem's objectives; else the largest Das-Dennis lattice
  // with at most this many weights (2 objectives: exactly this many).
  std::size_t population = 0;
  std::size_t neighbours = 20;   // T, >= 2 (capped at the population)
  double delta = 0.9;            // probability of mating within the neighbourhood, in [0, 1]
  std::size_t replacements = 2;  // n_r, members one child may replace; 0: no limit
  Decomposition decomposition = Decomposition::tchebycheff;
  double theta = 5.0;  // PBI penalty, >= 0
  MoeadVariation variation = MoeadVariation::sbx;
  double eta_c = 20.0, p_c = 1.0;  // SBX
  double cr = 1.0, f = 0.5;        // DE: crossover rate in [0, 1], scale factor > 0
  double eta_m = 20.0;             // polynomial mutation distribution index, >= 0
  double p_m = 0.0;                // per-gene mutation probability; 0 means 1/n
  bool valid(std::string* why) const;
};

class Moead : public Optimiser {
 public:
  explicit Moead(MoeadOptions options = {});  // InputError if !options.valid()
  const MoeadOptions& options() const { return options_; }
  std::string name() const override { return "moead"; }
  // The weight vectors for m objectives (their count is the population size).
  std::vector<Vector> weights(std::size_t m) const;
  Population initialise(const Problem& problem, const Vector& start, const Evaluator& evaluator,
                        Rng& rng) const override;
  Population evolve(const Problem& problem, const Population& current, const Evaluator& evaluator,
                    Rng& rng) const override;

 private:
  MoeadOptions options_;
};

// The subproblem value of minimised objectives f for weight w and ideal point z (exposed for
// tests).
double decomposed(const Vector& f, const Vector& w, const Vector& z, Decomposition d, double theta);

}  // namespace gaitlab
