#pragma once
// Exact hypervolume on minimised objective vectors (indicators, SMS-EMOA's selection). Mismatched
// dimensions: InputError.
#include <cstddef>
#include <vector>

#include "core/problem.hpp"

namespace gaitlab {

// InputError "<what>: point i has n objectives, expected d" for the first point (1-based) of
// another length; the check every function on objective vectors here (and the indicators) makes.
void check_dims(const std::vector<Vector>& points, std::size_t d, const char* what);

// The mutually non-dominated subset of `points` (dominated points and duplicates removed), in
// lexicographic order.
std::vector<Vector> nondominated(const std::vector<Vector>& points);

// Exact hypervolume of the region dominated by `points` and bounded by `reference`. Points that do
// not strictly dominate the reference contribute nothing; dominated points and duplicates change
// nothing. 1-D and 2-D: sweep, O(n log n). 3-D: plane sweep in f3 over an incrementally updated
// 2-D staircase (the HV3D sweep of Beume, Fonseca et al. 2009), O(n log n). M >= 4: WFG (While,
// Bradstreet, Barone, IEEE TEC 16(1) 2012), slicing on the last objective as in its reference
// code; with 4 objectives left, each slice's exclusive 3-D volume is swept directly over one
// presorted f3 order with an early stop once the slice is covered (HV4D's scheme, Guerreiro,
// Fonseca, Emmerich 2012), O(n^2 log n) at worst; with 5, each slice's 4-D limit set is built
// from an archive of the earlier points' non-dominated 4-D projections and filtered in vectorised
// passes (hypervolume.cpp, wfg5).
double hypervolume(const std::vector<Vector>& points, const Vector& reference);
// Exclusive contribution of each of `points` (minimised, any mix of dominated points and
// duplicates): the volume inside [point, reference] that no other point weakly dominates; 0 for a
// point outside the reference box, a weakly dominated one, and every copy of a duplicate.
// 3-D: per point, one sweep up in f3 over the others (hypervolume.cpp, contributions3), stopping
// once its corner is covered; O(n^2 log n) at worst. Otherwise each point's box less the
// hypervolume of its limit set (WFG's exclusive volume).
std::vector<double> exclusive_contributions(const std::vector<Vector>& points,
                                            const Vector& reference);
// WFG recursion all the way down to the 2-D sweep (no 3-D, 4-D or 5-D shortcut), any M >= 2.
// Slower; exists to cross-check the other algorithms.
double hypervolume_wfg(const std::vector<Vector>& points, const Vector& reference);

}  // namespace gaitlab
