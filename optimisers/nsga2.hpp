#pragma once
// NSGA-II (Deb, Pratap, Agarwal, Meyarivan, IEEE TEC 6(2) 2002) for any number of objectives: fast
// non-dominated sort, crowding distance, binary crowded tournament without replacement, SBX and
// polynomial mutation, Deb's constraint-domination for infeasible points, (mu + lambda) elitist
// survival.
//
// One generation against the paper and Deb's reference code (nsga2 v1.1.x, C; "code" below),
// point by point. Same as the code:
// - Mating selection (operators.hpp tournament_pairs): two random permutations of the
//   population, consecutive pairs compete, so every individual enters exactly two tournaments;
//   the winners of tournaments 2j and 2j + 1 are crossed, giving children 2j and 2j + 1 (the
//   code's blocks of four: two pairs from each permutation).
// - SBX (operators.hpp): crossed with probability p_c per pair; each variable with probability
//   0.5 and only if the parents differ by more than 1e-14; bounded two-sided spread (separate
//   beta_q for the lower and the upper child, one u for both); children clamped to the box; the
//   two children's values swap with probability 0.5 per variable. Uncrossed: copies.
// - Polynomial mutation: the code's bounded form (delta1, delta2 from the distances to the
//   bounds), per gene with probability p_m (default 1/n), result clamped.
//   (The paper names SBX and polynomial mutation with eta_c, eta_m but gives no formulas;
//   these are the code's bounded forms.)
// - Survival: parents then children pooled (parents first), whole fronts in rank order while
//   they fit; the front that does not fit gives its members of largest crowding distance, that
//   crowding computed on the whole split front.
// - Initial population uniform in the box (but see around_start and the start point).
// Different on purpose:
// - Tournament: lower rank wins, then larger crowding, then a coin (the paper's crowded-
//   comparison operator, and pagmo's); the code compares the two by (constraint-)dominance
//   instead of rank. The two differ only for mutually non-dominated contestants of different
//   fronts.
// - Population size: the code (and pagmo) need a multiple of 4; here any even size >= 4. With
//   N % 4 == 2 the last half block has one tournament from each permutation and their winners
//   mate, so every individual still enters exactly two tournaments.
// - Crowding (core/pareto.hpp): both ends of every objective get +infinity (the paper; the code
//   we read gives it only to each objective's smallest value: the same for two objectives
//   without ties); ties in an objective sort by index, and an objective of zero range on the front
//   is skipped (the code breaks ties by a randomised quicksort and still marks an end infinite
//   there).
// - Ties in crowding within the split front keep pool order (parents before children) via a
//   stable sort; the code's randomised quicksort breaks them at random. Deterministic here.
// - The survivors' crowding is recomputed on the survivors at the start of the next generation
//   (as pagmo does); the code keeps the value from the split front of the pool. Ranks agree.
// - RNG order: each child is mutated right after its crossover and all tournaments are drawn
//   before any crossover; the code mutates the whole child population afterwards. Same
//   distribution, different streams.
// - Integer genes are rounded and clamped after variation (repair); genes with lower == upper
//   are never mutated (the code divides by zero there).
#include <cstddef>
#include <string>

#include "optimisers/optimiser.hpp"

namespace gaitlab {

struct Nsga2Options {
  std::size_t population = 100;  // even and >= 4 (Deb's code: a multiple of 4; see above)
  double eta_c = 20.0;           // SBX distribution index, >= 0
  double p_c = 0.9;              // SBX probability per pair, in [0, 1]
  double eta_m = 20.0;           // polynomial mutation distribution index, >= 0
  double p_m = 0.0;              // per-gene mutation probability in [0, 1]; 0 means 1/n
  // Initial population: false, the start point plus uniform samples of the box (Deb 2002);
  // true, the start point plus copies of it with every gene polynomially mutated (eta_m), a
  // cloud around a known-good design, as the thesis GA starts from its mutated default walk.
  bool around_start = false;
  bool valid(std::string* why) const;
};

class Nsga2 : public Optimiser {
 public:
  explicit Nsga2(Nsga2Options options = {});  // InputError if !options.valid()
  const Nsga2Options& options() const { return options_; }
  std::string name() const override { return "nsga2"; }
  // `start` (else the problem's default_point(), if any) is the first individual; the rest are
  // uniform random.
  Population initialise(const Problem& problem, const Vector& start, const Evaluator& evaluator,
                        Rng& rng) const override;
  // `current` must hold options().population individuals (InputError otherwise). Returns the
  // survivors front by front (index order within a front; the split front in
  // decreasing crowding distance).
  Population evolve(const Problem& problem, const Population& current, const Evaluator& evaluator,
                    Rng& rng) const override;

 private:
  Nsga2Options options_;
};

}  // namespace gaitlab
