#pragma once
// Reference directions on the unit simplex {w >= 0, sum w = 1}: NSGA-III's reference points,
// MOEA/D's weight vectors, and the lattices the DTLZ true fronts are drawn on.
#include <cstddef>
#include <vector>

#include "core/problem.hpp"

namespace gaitlab {

// Das & Dennis (1998) simplex lattice: every w with components multiples of 1/p summing to 1,
// C(m + p - 1, p) of them (das_dennis_count), in lexicographically increasing order of
// (w_0, w_1, ...). m >= 1 and p >= 1 (InputError otherwise).
std::vector<Vector> das_dennis(std::size_t m, std::size_t p);
// C(m + p - 1, p), saturating at SIZE_MAX.
std::size_t das_dennis_count(std::size_t m, std::size_t p);

// Deb & Jain (2014, sec. V-D): the boundary layer das_dennis(m, p_outer) followed by an inner
// layer das_dennis(m, p_inner) shrunk halfway towards the centroid, w = (1/m + w_inner) / 2, so
// many objectives get interior directions without a huge p. p_inner = 0: the boundary layer only.
std::vector<Vector> two_layer_directions(std::size_t m, std::size_t p_outer, std::size_t p_inner);

// The default directions for m >= 2 objectives (Deb & Jain 2014, Table I, where it has the
// count): m = 2: das_dennis(2, 99) (100); 3: p 12 (91); 4: p 8 (165); 5: p 6 (210); 6-10: two
// layers p 3 and 2; more: two layers p 2 and 1. InputError for m < 2.
std::vector<Vector> default_directions(std::size_t m);

}  // namespace gaitlab
