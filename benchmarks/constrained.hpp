#pragma once
// Constrained benchmark problems with known Pareto fronts, so constraint-domination is tested
// where the answer is known:
//   c1-dtlz1, c2-dtlz2: Jain & Deb, "An evolutionary many-objective optimization algorithm using
//     reference-point based nondominated sorting approach, Part II", IEEE TEC 18(4) 2014 (any M).
//   bnh, osy: Binh & Korn 1997 and Osyczka & Kundu 1995, as given in Deb, "Multi-objective
//     optimization using evolutionary algorithms", Wiley 2001 (2 objectives).
// Each constraint function g_j is reported as metric "gj" (Problem::metric_names), feasible when
// g_j <= 0 (pymoo's sign convention; BNH's and OSY's divided by their constants as pymoo does),
// and declared as Constraint{"gj", on_metric, j - 1, upper, 0}. evaluate() judges by them
// through core/constrained_problem.hpp, so feasible and violation are exactly what
// `--constraint g1<=0 ...` on the raw values would give.
#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "benchmarks/problems.hpp"

namespace gaitlab {

// The names make_constrained accepts, in benchmark_names() order.
std::vector<std::string> constrained_names();
// `key` lower-case, one of constrained_names(). objectives = 0: 3 for the C-DTLZ problems, 2 for
// bnh/osy (which accept only 2). InputError otherwise.
std::unique_ptr<BenchmarkProblem> make_constrained(const std::string& key, std::size_t objectives);

}  // namespace gaitlab
