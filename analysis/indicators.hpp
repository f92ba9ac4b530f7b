#pragma once
// Quality indicators of an obtained front, on objective vectors that are all minimised (negate
// maximised objectives first; core/problem.hpp minimised()). Mismatched dimensions: InputError.
#include <cstddef>
#include <optional>
#include <vector>

#include "analysis/hypervolume.hpp"  // nondominated, hypervolume, hypervolume_wfg
#include "core/problem.hpp"

namespace gaitlab {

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
