#pragma once
// Variation and selection operators shared by the GA and NSGA-II (kept together, as pagmo keeps
// its in utils). All randomness comes from the Rng passed in; none of them evaluates anything.
#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include "core/evaluator.hpp"
#include "core/problem.hpp"
#include "core/rng.hpp"

namespace gaitlab {

// Simulated binary crossover in Deb's bounded, two-sided form (Deb & Agrawal 1995; as in Deb's
// reference nsga2 code): with probability p_c the pair is crossed; then each variable, with
// probability 0.5 and only when the parents differ by more than 1e-14, gets children spread by
// separate beta_q for the lower and upper side (so both stay inside [lower, upper]), and the
// two children swap with probability 0.5. Otherwise children copy their parents.
std::pair<Vector, Vector> sbx_crossover(const Vector& a, const Vector& b, const Vector& lower,
                                        const Vector& upper, double eta_c, double p_c, Rng& rng);

// Polynomial mutation in Deb's bounded form (Deb & Goyal 1996; nsga2 reference code): each gene,
// with probability p_m, moves by delta_q (upper - lower), delta_q drawn so the result stays in
// bounds. Genes with lower == upper are left alone.
void polynomial_mutation(Vector& x, const Vector& lower, const Vector& upper, double eta_m,
                         double p_m, Rng& rng);

// Uniform crossover: per gene a coin decides which parent the first child copies; the second
// child takes the other parent's gene.
std::pair<Vector, Vector> uniform_crossover(const Vector& a, const Vector& b, Rng& rng);

// Uniform reset mutation: each gene, with probability p, is replaced by a uniform value in
// [lower, upper]; integer genes by a uniform integer in [ceil(lower), floor(upper)].
void uniform_reset_mutation(Vector& x, const Vector& lower, const Vector& upper,
                            const std::vector<bool>& integer, double p, Rng& rng);

// Round integer genes to the nearest integer, then clamp every gene to its bounds (integer genes
// to the integral part of the box). Applied after any real-valued variation.
void repair(Vector& x, const Vector& lower, const Vector& upper, const std::vector<bool>& integer);

// A uniform random point in the box (integer genes uniform over their integers).
Vector uniform_point(const Vector& lower, const Vector& upper, const std::vector<bool>& integer,
                     Rng& rng);

// Binary crowded tournament between contestants a and b (Deb 2002 crowded-comparison operator):
// the lower rank wins, then the larger crowding distance, then a coin flip. rank and crowding are
// indexed like the population.
std::size_t crowded_tournament(std::size_t a, std::size_t b, const std::vector<std::size_t>& rank,
                               const std::vector<double>& crowding, Rng& rng);

// The contestants of Deb's mating selection, tournament without replacement (Deb's NSGA-II
// reference code, tourselect.c): two independent uniform permutations p, q of 0..n-1; for each
// block of four positions k..k+3 the tournaments (p[k], p[k+1]), (p[k+2], p[k+3]), (q[k],
// q[k+1]), (q[k+2], q[k+3]), in that order. Every index enters exactly two tournaments (once
// per permutation), never against itself, and there are n tournaments. n must be even and >= 2
// (std::invalid_argument otherwise). Deb's code needs n % 4 == 0; when n % 4 == 2 the last,
// half block holds (p[n-2], p[n-1]) then (q[n-2], q[n-1]), so the property still holds.
std::vector<std::pair<std::size_t, std::size_t>> tournament_pairs(std::size_t n, Rng& rng);

// Mating selection: the winners of the crowded tournaments over tournament_pairs(rank.size()),
// in that order. Winners 2j and 2j + 1 are the parents of the j-th pair of children, so with
// n % 4 == 0 the pairs are exactly Deb's (both parents of a pair from one permutation).
std::vector<std::size_t> mating_selection(const std::vector<std::size_t>& rank,
                                          const std::vector<double>& crowding, Rng& rng);

// Fitness-proportional (roulette-wheel) selection: index i with probability w_i / sum(w).
// Weights must be finite and >= 0 with a positive sum (std::invalid_argument otherwise).
std::size_t roulette(const std::vector<double>& weights, Rng& rng);

// Two children of a and b: sbx_crossover, then each child polynomially mutated and repaired, the
// first before the second (the RNG order nsga2 and nsga3 share).
std::pair<Vector, Vector> sbx_children(const Vector& a, const Vector& b, const Vector& lower,
                                       const Vector& upper, const std::vector<bool>& integer,
                                       double eta_c, double p_c, double eta_m, double p_m,
                                       Rng& rng);

// The SBX and polynomial-mutation settings every evolutionary optimiser takes: "" when valid,
// else the message, prefixed by `who` ("nsga2: eta_c must be finite and >= 0, got -1.000000").
std::string variation_error(const std::string& who, double eta_c, double p_c, double eta_m,
                            double p_m);

// The first population's points: `start` (else the problem's default_point(), if any) repaired
// into the box, then uniform random points up to n. InputError (naming `who`) when the start
// point has the wrong length.
std::vector<Vector> start_and_uniform(const Problem& problem, const Vector& start, std::size_t n,
                                      Rng& rng, const std::string& who);

// Evaluate points as one batch through the evaluator; individuals in the order of `points`.
Population evaluate_points(const Problem& problem, const Evaluator& evaluator,
                           std::vector<Vector> points);
// The (mu + lambda) pool: `parents`, then `children` evaluated as one batch.
Population parents_and_children(const Problem& problem, const Evaluator& evaluator,
                                const Population& parents, std::vector<Vector> children);

}  // namespace gaitlab
