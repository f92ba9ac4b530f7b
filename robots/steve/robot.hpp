#pragma once
// STEVE, loaded once and shared by every rollout: its kinematic model (legs, DH, IK) and its
// Bullet description (core/physics), with the map from (leg, joint) to the physics joint order.
#include <array>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "core/physics.hpp"
#include "robots/steve/steve_model.hpp"

namespace gaitlab::steve {

struct RobotOptions {
  std::string urdf = default_urdf_path();  // path of the URDF
  double others_mass = NAN;                // kg; NaN keeps the URDF's "others section" mass
};

class Robot {
 public:
  static std::shared_ptr<const Robot> load(const RobotOptions& options = {});
  const SteveModel& kinematics() const { return kinematics_; }
  const MultiBodyModel& body() const { return body_; }
  // Physics joint index of leg l (0..7), joint j (kHipYaw, kHipPitch, kKnee).
  int joint(int leg, int j) const { return joint_[leg][j]; }
  // Names of the foot links, in leg order: the contact buttons.
  const std::vector<std::string>& feet() const { return feet_; }
  // Joint angles (physics order) of the standing pose: every foot at kStandingFootLeg.
  std::vector<double> standing_pose() const;
  // Base height (m) at which the standing feet just touch the ground.
  double standing_height() const;
  double foot_radius() const { return foot_radius_; }
  // Per-leg joint angles (hip yaw, hip pitch, knee per leg) written into, or read from, a vector
  // in the physics joint order (the rollout and the servo-chatter loop use the same map).
  void to_physics(const std::array<Eigen::Vector3d, kLegCount>& per_leg,
                  std::vector<double>& q) const;
  void from_physics(const std::vector<double>& q,
                    std::array<Eigen::Vector3d, kLegCount>& per_leg) const;
  // The base pose a walk starts from: the hip plane walk_height above the foot-sphere centres,
  // plus 1 mm so the feet start just clear of the ground.
  Eigen::Isometry3d walk_start_pose(double walk_height) const;

 private:
  SteveModel kinematics_;
  MultiBodyModel body_;
  std::array<std::array<int, 3>, kLegCount> joint_{};
  std::vector<std::string> feet_;
  double foot_radius_ = 0;
};

}  // namespace gaitlab::steve
