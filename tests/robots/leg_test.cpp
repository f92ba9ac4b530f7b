#include "robots/steve/leg.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "core/rng.hpp"
#include "robots/steve/steve_model.hpp"

namespace gaitlab::steve {
namespace {

constexpr int kPointsPerLeg = 10000;
constexpr double kSector = M_PI / 8;  // each hip yaw stays within +-22.5 deg of its centre

const SteveModel& model() {
  static const SteveModel m = SteveModel::load();
  return m;
}

// Reachable sample: angles inside the sector and the joint limits, knee-down branch (knee < 0).
Eigen::Vector3d random_angles(const LegGeometry& leg, Rng& rng) {
  const auto& j = leg.joints;
  return {rng.uniform(-kSector, kSector), rng.uniform(j[kHipPitch].lower, j[kHipPitch].upper),
          rng.uniform(j[kKnee].lower, 0.0)};  // uniform() < 1, so the knee < 0
}

JointAngles urdf_angles(const LegGeometry& leg, const Eigen::Vector3d& q) {
  return {{leg.joints[0].name, q[0]}, {leg.joints[1].name, q[1]}, {leg.joints[2].name, q[2]}};
}

TEST(Leg, FrameTranslatorFollowsEquationsOneAndTwo) {
  for (const auto& leg : model().legs()) {
    EXPECT_LT(body_to_leg(leg, leg.mount).norm(), 1e-15);
    const Eigen::Vector3d along(std::cos(leg.psi), std::sin(leg.psi), 0);
    EXPECT_LT((body_to_leg(leg, leg.mount + along) - Eigen::Vector3d::UnitX()).norm(), 1e-15);
    EXPECT_LT(
        (body_to_leg(leg, leg.mount + Eigen::Vector3d::UnitZ()) - Eigen::Vector3d::UnitZ()).norm(),
        1e-15);
    const Eigen::Vector3d p(0.3, -0.2, 0.1);
    EXPECT_LT((leg_to_body(leg, body_to_leg(leg, p)) - p).norm(), 1e-15);
  }
}

TEST(Leg, DhForwardKinematicsIsEquationThree) {
  Rng rng(5);
  const LegGeometry& leg = model().leg("L3");
  for (int k = 0; k < 1000; ++k) {
    const Eigen::Vector3d q{rng.uniform(-3, 3), rng.uniform(-3, 3), rng.uniform(-3, 3)};
    const double reach = leg.coxa + leg.femur * std::cos(q[1]) + leg.tibia * std::cos(q[1] + q[2]);
    const Eigen::Vector3d eq3(std::cos(q[0]) * reach, std::sin(q[0]) * reach,
                              leg.femur * std::sin(q[1]) + leg.tibia * std::sin(q[1] + q[2]));
    EXPECT_LT((leg_fk(leg, q) - eq3).norm(), 1e-15);
  }
}

// The DH table and the URDF (axes (0 -1 0) for hip pitch and knee) must describe the same leg:
// this is the check that the sign conventions agree.
TEST(Leg, DhForwardKinematicsEqualsTheUrdfJointTree) {
  Rng rng(17);
  double worst = 0;
  for (const auto& leg : model().legs()) {
    for (int k = 0; k < 2000; ++k) {
      const Eigen::Vector3d q{rng.uniform(leg.joints[0].lower, leg.joints[0].upper),
                              rng.uniform(leg.joints[1].lower, leg.joints[1].upper),
                              rng.uniform(leg.joints[2].lower, leg.joints[2].upper)};
      const Eigen::Vector3d tree =
          model().urdf().link_pose(leg.name + "_foot", urdf_angles(leg, q)).translation();
      const double err = (foot_body(leg, q) - tree).norm();
      worst = std::max(worst, err);
      ASSERT_LT(err, 1e-9) << leg.name << " q=" << q.transpose();
    }
  }
  std::printf("DH vs URDF tree FK: worst difference %.3g m (8 legs x 2000 angle sets)\n", worst);
}

TEST(Leg, SignConventions) {
  const LegGeometry& leg = model().leg("R1");
  const auto tree_z = [&](const Eigen::Vector3d& q) {
    return model().urdf().link_pose("R1_foot", urdf_angles(leg, q)).translation().z();
  };
  // Positive hip pitch lifts the (straight) leg; negative knee folds the tibia down.
  EXPECT_GT(tree_z({0, 0.3, 0}), 0.0);
  EXPECT_GT(leg_fk(leg, {0, 0.3, 0}).z(), 0.0);
  EXPECT_LT(tree_z({0, 0, -0.5}), 0.0);
  EXPECT_LT(leg_fk(leg, {0, 0, -0.5}).z(), 0.0);
  // Positive yaw turns the foot CCW seen from above: +y in the leg frame.
  EXPECT_GT(leg_fk(leg, {0.3, 0, 0}).y(), 0.0);
  // Straight leg at zero: 0.30 m out along psi.
  EXPECT_LT((leg_fk(leg, Eigen::Vector3d::Zero()) - Eigen::Vector3d(0.30, 0, 0)).norm(), 1e-15);
}

TEST(Leg, StandingPose) {
  for (const auto& leg : model().legs()) {
    const Eigen::Vector3d q = standing_angles(leg);
    EXPECT_LT((leg_fk(leg, q) - kStandingFootLeg).norm(), 1e-12);
    EXPECT_TRUE(within_limits(leg, q));
    EXPECT_LT(q[kKnee], 0.0);
    EXPECT_GT(q[kHipPitch], 0.0);  // knee above the hip plane (insect posture)
    // Tibia within 10 deg of vertical.
    EXPECT_NEAR(q[kHipPitch] + q[kKnee], -M_PI / 2, 10 * M_PI / 180);
    EXPECT_EQ(q, model().standing_angles(leg.index));
  }
}

struct RoundTrip {
  double worst = 0;        // m
  double worst_angle = 0;  // rad, vs the sampled angles
  int failures = 0;
};

template <typename Solve>
RoundTrip round_trip(const LegGeometry& leg, std::uint64_t seed, Solve solve) {
  Rng rng(seed);
  RoundTrip out;
  for (int k = 0; k < kPointsPerLeg; ++k) {
    const Eigen::Vector3d q_true = random_angles(leg, rng);
    const Eigen::Vector3d p = leg_fk(leg, q_true);
    const std::optional<Eigen::Vector3d> q = solve(p);
    if (!q) {
      if (++out.failures <= 3)
        ADD_FAILURE() << leg.name << ": reachable point reported unreachable, q_true "
                      << q_true.transpose();
      continue;
    }
    EXPECT_TRUE(within_limits(leg, *q));
    out.worst = std::max(out.worst, (leg_fk(leg, *q) - p).norm());
    out.worst_angle = std::max(out.worst_angle, (*q - q_true).cwiseAbs().maxCoeff());
  }
  return out;
}

TEST(Leg, ClosedFormIkRoundTrip) {
  for (const auto& leg : model().legs()) {
    const RoundTrip r =
        round_trip(leg, 100 + leg.index, [&](const Eigen::Vector3d& p) { return leg_ik(leg, p); });
    EXPECT_EQ(r.failures, 0) << leg.name;
    EXPECT_LT(r.worst, 1e-9) << leg.name;
    std::printf(
        "%s closed form: %d points, worst |FK(IK(p)) - p| = %.3g m, worst angle error "
        "%.3g rad\n",
        leg.name.c_str(), kPointsPerLeg, r.worst, r.worst_angle);
  }
}

TEST(Leg, CeresIkRoundTrip) {
  for (const auto& leg : model().legs()) {
    const Eigen::Vector3d seed = standing_angles(leg);
    const RoundTrip r = round_trip(
        leg, 200 + leg.index, [&](const Eigen::Vector3d& p) { return leg_ik_ceres(leg, p, seed); });
    EXPECT_EQ(r.failures, 0) << leg.name;
    EXPECT_LT(r.worst, 1e-9) << leg.name;
    std::printf("%s ceres: %d points, worst |FK(IK(p)) - p| = %.3g m, worst angle error %.3g rad\n",
                leg.name.c_str(), kPointsPerLeg, r.worst, r.worst_angle);
  }
}

TEST(Leg, SolversAgree) {
  Rng rng(300);
  double worst = 0;
  int compared = 0, box_reachable = 0, box_unreachable = 0;
  for (const auto& leg : model().legs()) {
    const Eigen::Vector3d seed = standing_angles(leg);
    for (int k = 0; k < 1000; ++k) {
      // Reachable points (as in the round trips), then points anywhere in a box around the leg.
      const Eigen::Vector3d p = leg_fk(leg, random_angles(leg, rng));
      const auto a = leg_ik(leg, p);
      const auto b = leg_ik_ceres(leg, p, seed);
      ASSERT_TRUE(a && b) << leg.name << " p=" << p.transpose();
      ++compared;
      worst = std::max(worst, (*a - *b).cwiseAbs().maxCoeff());
      EXPECT_LT((*a - *b).cwiseAbs().maxCoeff(), 1e-6) << leg.name << " p=" << p.transpose();
    }
    for (int k = 0; k < 500; ++k) {
      const Eigen::Vector3d p{rng.uniform(-0.1, 0.32), rng.uniform(-0.25, 0.25),
                              rng.uniform(-0.28, 0.28)};
      const auto a = leg_ik(leg, p);
      const auto b = leg_ik_ceres(leg, p, seed);
      // The closed form is exact; Ceres must agree on reachability (a point within
      // kIkUnreachableTolerance of the workspace boundary could differ; none is expected here).
      EXPECT_EQ(a.has_value(), b.has_value())
          << leg.name << ": closed " << a.has_value() << ", ceres " << b.has_value() << " at "
          << p.transpose();
      if (a && b) {
        ++compared;
        worst = std::max(worst, (*a - *b).cwiseAbs().maxCoeff());
        EXPECT_LT((*a - *b).cwiseAbs().maxCoeff(), 1e-6) << leg.name << " p=" << p.transpose();
      }
      (a ? box_reachable : box_unreachable)++;
    }
  }
  EXPECT_GT(box_reachable, 200);  // the box test must exercise both outcomes
  EXPECT_GT(box_unreachable, 200);
  std::printf(
      "solvers agree: %d points solved by both, worst angle difference %.3g rad; box: %d "
      "reachable, %d unreachable\n",
      compared, worst, box_reachable, box_unreachable);
}

// The thesis's IK, eqs. (4)-(11) of thesis.md (lines 223-252), written out
// as printed, in degrees, and mapped onto gaitlab's joints: a third, independent solver beside
// leg_ik's re-derivation and Ceres. The thesis measures from the downward vertical with depth
// positive (its z is gaitlab's -z once its Y/Z swap is undone, line 215); alpha is the knee's
// interior angle and gamma + beta the femur's angle from the downward vertical, so gaitlab's
// knee is alpha - 180 = -(theta1 + 90) and its hip pitch gamma + beta - 90 = -theta2; the yaw
// theta3 is gaitlab's. Eq. (6) is an arctan, not atan2: it holds for a foot below the hip-pitch
// axis, the walk's whole workspace, and the points here are drawn there.
TEST(Leg, ThesisIkEquationsFourToElevenEqualLegIk) {
  const double deg = 180.0 / M_PI;
  Rng rng(411);
  int compared = 0;
  double worst = 0;
  for (const auto& leg : model().legs()) {
    const double L1 = leg.coxa, L2 = leg.femur, L3 = leg.tibia;
    for (int k = 0; k < 2000; ++k) {
      const Eigen::Vector3d p = leg_fk(leg, random_angles(leg, rng));
      const double x = p.x(), y = p.y(), depth = -p.z();
      if (depth <= 0.0 || x <= 0.0) continue;     // eq. (6)'s arctan and eq. (11)'s y/x need both
      const double L = std::sqrt(x * x + y * y);  // (4)
      const double Lt = std::sqrt((L - L1) * (L - L1) + depth * depth);                       // (5)
      const double gamma = std::atan((L - L1) / depth) * deg;                                 // (6)
      const double beta = std::acos((L3 * L3 - L2 * L2 - Lt * Lt) / (-2.0 * L2 * Lt)) * deg;  // (7)
      const double alpha =
          std::acos((Lt * Lt - L2 * L2 - L3 * L3) / (-2.0 * L2 * L3)) * deg;  // (8)
      const double theta1 = 90.0 - alpha;                                     // (9)
      const double theta2 = 90.0 - (gamma + beta);                            // (10)
      const double theta3 = std::atan(y / x) * deg;                           // (11)
      const Eigen::Vector3d thesis(theta3 / deg, -theta2 / deg, -(theta1 + 90.0) / deg);
      const auto q = leg_ik(leg, p);
      ASSERT_TRUE(q) << leg.name << " p=" << p.transpose();
      const double d = (thesis - *q).cwiseAbs().maxCoeff();
      worst = std::max(worst, d);
      // acos loses digits near a straight or folded knee; 5.8e-12 rad is the worst seen.
      EXPECT_LT(d, 1e-9) << leg.name << " p=" << p.transpose() << " thesis " << thesis.transpose()
                         << " leg_ik " << q->transpose();
      ++compared;
    }
  }
  EXPECT_GT(compared, 8000);
  std::printf("thesis eqs. (4)-(11) against leg_ik: %d points, worst %.3g rad\n", compared, worst);
}

TEST(Leg, UnreachablePointsAreReportedByBothSolvers) {
  for (const auto& leg : model().legs()) {
    const Eigen::Vector3d seed = standing_angles(leg);
    const std::vector<Eigen::Vector3d> unreachable{
        {0.31, 0, 0},      // beyond the 0.30 m stretched leg
        {0.2, 0.2, -0.2},  // 0.35 m away
        {0.06, 0, 0.01},   // dead zone beside the hip-pitch axis
        {0.05, 0, -0.05},  // dead zone: needs the knee folded past -2.6 rad
        {0.1 * std::cos(1.0), 0.1 * std::sin(1.0) + 0.0, -0.15},  // azimuth 57 deg > 45 deg yaw
        {0.15, -0.20, -0.05},                                     // azimuth -53 deg
        {-0.2, 0, -0.1},                                          // behind the mount
    };
    for (const auto& p : unreachable) {
      EXPECT_FALSE(leg_ik(leg, p).has_value()) << leg.name << " " << p.transpose();
      EXPECT_FALSE(leg_ik_ceres(leg, p, seed).has_value()) << leg.name << " " << p.transpose();
    }
    const Eigen::Vector3d nan(NAN, 0, 0);
    EXPECT_FALSE(leg_ik(leg, nan).has_value());
    EXPECT_FALSE(leg_ik_ceres(leg, nan, seed).has_value());
  }
}

TEST(Leg, JointLimitAndStretchedPointsStayReachable) {
  const LegGeometry& leg = model().leg("L4");
  for (const Eigen::Vector3d& q :
       {Eigen::Vector3d(M_PI / 4, 0.3, -1.0), Eigen::Vector3d(-M_PI / 4, -0.2, -2.6),
        Eigen::Vector3d(0.1, M_PI / 2, -1.0), Eigen::Vector3d(0.1, -M_PI / 2, -0.5)}) {
    const Eigen::Vector3d p = leg_fk(leg, q);
    const auto a = leg_ik(leg, p);
    ASSERT_TRUE(a.has_value()) << q.transpose();
    EXPECT_LT((*a - q).norm(), 1e-9);
    const auto b = leg_ik_ceres(leg, p, standing_angles(leg));
    ASSERT_TRUE(b.has_value()) << q.transpose();
    EXPECT_LT((leg_fk(leg, *b) - p).norm(), 1e-9);
  }
}

}  // namespace
}  // namespace gaitlab::steve
