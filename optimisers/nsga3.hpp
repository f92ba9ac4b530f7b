#pragma once
// NSGA-III (Deb & Jain, "An evolutionary many-objective optimization algorithm using
// reference-point-based nondominated sorting approach, Part I", IEEE TEC 18(4) 2014; the
// constraint handling of Part II, Jain & Deb, same issue). One generation:
// - Reference points: Das-Dennis directions on the unit simplex (core/
//   reference_directions.hpp), two layers for many objectives (defaults below).
// - Mating: N / 2 pairs, each parent the winner of a binary tournament between two uniformly
//   drawn members: a feasible one beats an infeasible one, of two infeasible ones the smaller
//   violation wins, otherwise a coin (Part II; with no constraints this is Part I's random
//   selection). SBX (eta_c 30, p_c 1) and polynomial mutation (eta_m 20, p_m 1/n), the bounded
//   forms nsga2 uses (optimisers/operators.hpp).
// - Survival from parents + offspring: non-dominated sort under Deb's constraint-domination;
//   whole fronts while they fit (S_t is them plus the front F_l that does not fit). Normalisation
//   over S_t's feasible members (Algorithm 2): ideal point z_min; each axis's extreme point
//   minimises the achievement scalarising function with weights e_i (1e-6 elsewhere); the
//   intercepts of the hyperplane through the m extreme points, or, where the plane is degenerate
//   (singular, or an intercept not finite or <= 1e-6), the largest translated value of that
//   objective over S_t's first front, then over S_t, then 1. Each member is associated with
//   the reference line at the smallest perpendicular distance; niche counts over the members
//   already chosen; the niching loop (Algorithm 4) fills the rest from F_l: a least-crowded
//   reference point (ties at random), its closest F_l member if its count is 0, else a random
//   one of its F_l members; a point with none is dropped for this generation.
// Stateless between generations (everything is recomputed from the population), so a resumed
// run continues exactly. Choices the paper leaves open:
// - The ideal point is S_t's, not the running minimum over all generations (which would be
//   state outside the population; pymoo keeps it).
// - A split front of infeasible points (all of equal violation, by constraint-domination) has
//   no meaningful objectives: its first members by index are taken.
// - Population: the smallest multiple of 4 >= the number of reference points (the paper's
//   rule), unless given (even, >= 4).
#include <cstddef>
#include <string>

#include "core/pareto.hpp"
#include "optimisers/optimiser.hpp"

namespace gaitlab {

struct Nsga3Options {
  std::size_t population = 0;  // 0: smallest multiple of 4 >= the reference points
  // Divisions p of the boundary layer and of the inner layer (0: none). divisions = 0: with a
  // population given, the largest Das-Dennis lattice of at most that many points; without, the
  // default_directions for the number of objectives (core/reference_directions.hpp; the
  // paper's for 3, 5, 8, 10 and 15 objectives).
  std::size_t divisions = 0;
  std::size_t inner_divisions = 0;  // with divisions given; ignored when divisions is 0
  double eta_c = 30.0;              // SBX distribution index, >= 0
  double p_c = 1.0;                 // SBX probability per pair, in [0, 1]
  double eta_m = 20.0;              // polynomial mutation distribution index, >= 0
  double p_m = 0.0;                 // per-gene mutation probability in [0, 1]; 0 means 1/n
  bool valid(std::string* why) const;
};

class Nsga3 : public Optimiser {
 public:
  explicit Nsga3(Nsga3Options options = {});  // InputError if !options.valid()
  const Nsga3Options& options() const { return options_; }
  std::string name() const override { return "nsga3"; }
  // The reference points for m objectives, and the population size used with them.
  std::vector<Vector> reference_points(std::size_t m) const;
  std::size_t population_for(std::size_t m) const;
  // `start` (else the problem's default_point(), if any) is the first individual; the rest are
  // uniform random.
  Population initialise(const Problem& problem, const Vector& start, const Evaluator& evaluator,
                        Rng& rng) const override;
  // `current` must hold population_for(m) individuals (InputError otherwise).
  Population evolve(const Problem& problem, const Population& current, const Evaluator& evaluator,
                    Rng& rng) const override;

 private:
  Nsga3Options options_;
};

// The survival step alone (exposed for tests): which `n` of `f` (minimised objectives, with
// feasibility) survive, against `references`. Indices into f, in the order chosen.
std::vector<std::size_t> nsga3_select(const std::vector<Fitness>& f,
                                      const std::vector<Vector>& references, std::size_t n,
                                      Rng& rng);

}  // namespace gaitlab
