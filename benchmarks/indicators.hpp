#pragma once
// Quality indicators of an obtained front, on objective vectors that are all minimised (negate
// maximised objectives first; core/problem.hpp minimised()). Mismatched dimensions: InputError.
#include <cstddef>
#include <optional>
#include <vector>

#include "core/problem.hpp"

namespace gaitlab {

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
// Fonseca, Emmerich 2012), O(n^2 log n) at worst; with 5, the 4-D limit sets are built in one
// presorted f4 order, so no level sorts per point.
double hypervolume(const std::vector<Vector>& points, const Vector& reference);
// WFG recursion all the way down to the 2-D sweep (no 3-D, 4-D or 5-D shortcut), any M >= 2.
// Slower; exists to cross-check the other algorithms.
double hypervolume_wfg(const std::vector<Vector>& points, const Vector& reference);

// Index of the first point that does not strictly dominate the reference (some objective >= the
// reference's), or nullopt when the reference is strictly worse than the whole front, which is
// what a user-given reference point must be.
std::optional<std::size_t> point_not_dominating(const std::vector<Vector>& front,
                                                const Vector& reference);
inline bool reference_dominated(const std::vector<Vector>& front, const Vector& reference) {
  return !point_not_dominating(front, reference).has_value();
}

// Distance-based indicators against a sample `truth` of the true front (Euclidean distance).
// An empty obtained front gives +infinity.
// IGD: mean over truth points of the distance to the nearest obtained point.
double igd(const std::vector<Vector>& front, const std::vector<Vector>& truth);
// IGD+ (Ishibuchi, Masuda, Tanigaki, Nojima, EMO 2015): as IGD with the dominance-compliant
// distance d+(z, a) = sqrt(sum_i max(a_i - z_i, 0)^2), z a truth point, a an obtained point.
double igd_plus(const std::vector<Vector>& front, const std::vector<Vector>& truth);
// GD (Van Veldhuizen & Lamont 1998), power p = 2 variant: sqrt(sum_a d_a^2) / N, where d_a is the
// distance from obtained point a to the nearest truth point and N the number of obtained points.
double gd(const std::vector<Vector>& front, const std::vector<Vector>& truth);
// Convergence metric Upsilon (Deb, Pratap, Agarwal, Meyarivan, IEEE TEC 6(2) 2002): mean of d_a
// over the obtained points. Deb uses 500 uniformly spaced truth points.
double convergence(const std::vector<Vector>& front, const std::vector<Vector>& truth);
// Diversity metric Delta (Deb et al. 2002, eq. 1), 2 objectives only (InputError otherwise):
// (d_f + d_l + sum |d_i - mean d|) / (d_f + d_l + (N - 1) mean d), d_i the distances between
// consecutive obtained points sorted by f1, d_f / d_l the distances from the obtained points with
// the smallest / largest f1 to the truth's extreme points (smallest / largest f1). NaN for N < 2.
double spread(const std::vector<Vector>& front, const std::vector<Vector>& truth);

// Normalisation by the ideal and nadir of a (true) front: f -> (f - ideal) / (nadir - ideal); an
// objective with zero range is only shifted.
struct Normalisation {
  Vector ideal;  // component-wise minimum of the front
  Vector nadir;  // component-wise maximum of the front
  Vector apply(const Vector& f) const;
  std::vector<Vector> apply(const std::vector<Vector>& points) const;
};
Normalisation normalisation_of(const std::vector<Vector>& front);
// The hypervolume reference point of a set with no conventional one: its nadir + 10% of its range
// in each objective, 10% of max(1, |nadir|) where the range is 0. The one rule of `gaitlab
// indicators`, a run's closing line and the experiment runner's derived references.
Vector nadir_reference(const std::vector<Vector>& points);

}  // namespace gaitlab
