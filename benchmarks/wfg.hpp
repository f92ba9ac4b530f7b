#pragma once
// WFG1-WFG9: Huband, Hingston, Barone, While, "A review of multiobjective test problems and a
// scalable test problem toolkit", IEEE TEC 10(5), 2006 (Table XIV and its transformations,
// as the authors' toolkit and pymoo compute them, with their clamping to [0, 1]; b_flat
// is written piecewise and s_linear treats |y - A| <= 1e-15 as 0, so that rounding residues at
// the optimum do not reach WFG1's b_poly(., 0.02), which turns 1e-16 into 0.48).
// M >= 2 objectives, k position and l distance variables, z_i in [0, 2i] (i = 1..k+l);
// f_m = x_M + 2m h_m(x_1..x_{M-1}), all minimised and dimensionless.
#include <cstddef>
#include <memory>

#include "benchmarks/problems.hpp"

namespace gaitlab {

// k must be a positive multiple of M - 1, l >= 1 (WFG2 and WFG3: even, >= 2); 0 takes the
// default k = 2(M - 1), l = 20 (the usual choice of the NSGA-III and MOEA/D studies).
// variant 1..9. InputError otherwise, naming the value.
std::unique_ptr<BenchmarkProblem> make_wfg(int variant, std::size_t objectives,
                                           std::size_t position, std::size_t distance);

// A Pareto-optimal decision vector of WFGv whose first k variables are `position` (z, in
// [0, 2i]): the distance variables z_i = 2i * 0.35 (WFG1-7), or the values that make WFG8's and
// WFG9's parameter-dependent bias give 0.35 (the toolkit's WFG_8/9_random_soln), so t_M = 0.
Vector wfg_optimal_point(int variant, std::size_t objectives, const Vector& position,
                         std::size_t distance);

}  // namespace gaitlab
