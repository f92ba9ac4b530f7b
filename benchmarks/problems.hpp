#pragma once
// Standard multi-objective test problems with known Pareto fronts, used to validate the optimisers
// and the indicators before they meet the robot:
//   ZDT1-4, ZDT6: Zitzler, Deb, Thiele, "Comparison of multiobjective evolutionary algorithms:
//     empirical results", Evolutionary Computation 8(2), 2000 (ZDT5 is binary and left out).
//   DTLZ1-7: Deb, Thiele, Laumanns, Zitzler, "Scalable test problems for evolutionary
//     multiobjective optimization", in Evolutionary Multiobjective Optimization, Springer 2005.
//   WFG1-9 (benchmarks/wfg.hpp) and the constrained c1-dtlz1, c2-dtlz2, bnh, osy
//     (benchmarks/constrained.hpp), made here by name too.
// All objectives are minimised and dimensionless (unit "-").
#include <cstddef>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "core/problem.hpp"

namespace gaitlab {

class BenchmarkProblem : public Problem {
 public:
  // About `points` samples of the analytic Pareto front, mutually non-dominated. ZDT: exactly
  // `points`, uniformly spaced in f1 (ZDT3: over its disconnected pieces). DTLZ1-4: the largest
  // Das-Dennis simplex lattice with at most `points` points (never fewer than M), scaled to the
  // plane (DTLZ1) or projected onto the unit sphere (DTLZ2-4). DTLZ5/6: exactly `points` along
  // the degenerate curve. DTLZ7: a grid of about `points` over the disconnected regions. WFG and
  // the constrained problems: at most (OSY: about) `points` (benchmarks/wfg.cpp, constrained.cpp
  // say how).
  virtual std::vector<Vector> true_front(std::size_t points) const = 0;
  // Hypervolume reference point used when the user gives none: 1.1 in every objective; DTLZ7,
  // whose last objective reaches 2M on the front, uses 2M + 0.1 there; WFG 2m + 1 in objective
  // m; bnh and osy the nadir of their front + 10% of its range.
  virtual Vector default_reference() const { return Vector(objectives().size(), 1.1); }
  Vector reference_point() const override { return default_reference(); }  // all minimised
};

// `name` is case-insensitive ("zdt1", "DTLZ2", "WFG4") and may be "NAME:M" (split_problem_spec;
// then `objectives` must be 0 or M). objectives = 0 takes the default (2 for
// ZDT, bnh and osy, 3 for DTLZ, WFG, C-DTLZ); ZDT, bnh and osy accept only 2, the others any
// M >= 2. position and distance are WFG's k and l (0: k = 2(M - 1), l = 20); nonzero for any
// other problem is an InputError, as are unknown names and bad counts.
std::unique_ptr<BenchmarkProblem> make_benchmark(const std::string& name,
                                                 std::size_t objectives = 0,
                                                 std::size_t position = 0,
                                                 std::size_t distance = 0);
std::vector<std::string> benchmark_names();

// A problem as every command names it: "NAME", or "NAME:M" for a scalable benchmark with M >= 2
// objectives ("dtlz2:5", "wfg4:3"), the one way to give M. Returns the name and M (0: none
// given); InputError when M is not a whole number >= 2.
std::pair<std::string, std::size_t> split_problem_spec(const std::string& spec);

}  // namespace gaitlab
