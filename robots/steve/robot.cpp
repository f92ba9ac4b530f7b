#include "robots/steve/robot.hpp"

#include <urdf_parser/urdf_parser.h>

#include <fstream>
#include <sstream>

#include "core/error.hpp"

namespace gaitlab::steve {

std::shared_ptr<const Robot> Robot::load(const RobotOptions& options) {
  auto robot = std::make_shared<Robot>();
  robot->kinematics_ = SteveModel::load(options.urdf);  // checks file and leg structure
  std::ifstream in(options.urdf);
  std::stringstream xml;
  xml << in.rdbuf();
  auto urdf = urdf::parseURDF(xml.str());
  if (!urdf) throw InputError("cannot parse URDF '" + options.urdf + "'");
  std::map<std::string, double> overrides;
  if (!std::isnan(options.others_mass)) overrides["others_link"] = options.others_mass;
  robot->body_ = MultiBodyModel::from_urdf(*urdf, overrides);
  for (int l = 0; l < kLegCount; ++l) {
    const auto& leg = robot->kinematics_.leg(l);
    for (int j = 0; j < 3; ++j) robot->joint_[l][j] = robot->body_.joint_index(leg.joints[j].name);
    robot->feet_.push_back(leg.name + "_foot");
  }
  const auto& foot = robot->body_.links[robot->body_.link_index(robot->feet_[0])];
  for (auto& c : foot.collisions)
    if (c.shape == MultiBodyModel::Shape::sphere) robot->foot_radius_ = c.size.x();
  if (!(robot->foot_radius_ > 0))
    throw InputError("URDF '" + options.urdf + "': foot link '" + robot->feet_[0] +
                     "' needs a sphere collision");
  return robot;
}

std::vector<double> Robot::standing_pose() const {
  std::vector<double> q(body_.joints.size(), 0.0);
  for (int l = 0; l < kLegCount; ++l) {
    const Eigen::Vector3d a = kinematics_.standing_angles(l);
    for (int j = 0; j < 3; ++j) q[joint_[l][j]] = a[j];
  }
  return q;
}

double Robot::standing_height() const {
  return -kStandingFootLeg.z() + foot_radius_;
}

void Robot::to_physics(const std::array<Eigen::Vector3d, kLegCount>& per_leg,
                       std::vector<double>& q) const {
  for (int l = 0; l < kLegCount; ++l)
    for (int j = 0; j < 3; ++j) q[joint(l, j)] = per_leg[l][j];
}

void Robot::from_physics(const std::vector<double>& q,
                         std::array<Eigen::Vector3d, kLegCount>& per_leg) const {
  for (int l = 0; l < kLegCount; ++l)
    for (int j = 0; j < 3; ++j) per_leg[l][j] = q[joint(l, j)];
}

Eigen::Isometry3d Robot::walk_start_pose(double walk_height) const {
  Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
  base.translation().z() = walk_height + foot_radius_ + 1e-3;
  return base;
}

}  // namespace gaitlab::steve
