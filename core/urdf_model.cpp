#include "core/urdf_model.hpp"

#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>

#include <algorithm>
#include <deque>
#include <fstream>
#include <mutex>
#include <sstream>

#include "core/error.hpp"

namespace gaitlab {

namespace {

// urdfdom reports parse errors through console_bridge (to stderr by default). Capture them so
// the first one can go into our one-line InputError instead of cluttering the terminal.
class CaptureHandler : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR && first_error.empty())
      first_error = text;
  }
  std::string first_error;
};

std::string one_line(std::string text) {
  std::replace(text.begin(), text.end(), '\n', ' ');
  while (!text.empty() && text.back() == ' ') text.pop_back();
  return text;
}

const char* type_name(int type) {
  switch (type) {
    case urdf::Joint::PRISMATIC:
      return "prismatic";
    case urdf::Joint::FLOATING:
      return "floating";
    case urdf::Joint::PLANAR:
      return "planar";
    default:
      return "unknown";
  }
}

}  // namespace

Eigen::Isometry3d to_isometry(const urdf::Pose& pose) {
  double x, y, z, w;
  pose.rotation.getQuaternion(x, y, z, w);
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = Eigen::Quaterniond(w, x, y, z).normalized().toRotationMatrix();
  t.translation() = Eigen::Vector3d(pose.position.x, pose.position.y, pose.position.z);
  return t;
}

// ---- SerialChain ---------------------------------------------------------------------------

std::size_t SerialChain::dof() const {
  return static_cast<std::size_t>(std::count_if(
      joints.begin(), joints.end(), [](const auto& j) { return j.type == JointType::revolute; }));
}

Eigen::VectorXd SerialChain::lower() const {
  Eigen::VectorXd out(static_cast<Eigen::Index>(dof()));
  Eigen::Index i = 0;
  for (const auto& j : joints)
    if (j.type == JointType::revolute) out[i++] = j.lower;
  return out;
}

Eigen::VectorXd SerialChain::upper() const {
  Eigen::VectorXd out(static_cast<Eigen::Index>(dof()));
  Eigen::Index i = 0;
  for (const auto& j : joints)
    if (j.type == JointType::revolute) out[i++] = j.upper;
  return out;
}

Eigen::Isometry3d SerialChain::tip_pose(const Eigen::VectorXd& q) const {
  if (static_cast<std::size_t>(q.size()) != dof())
    throw InputError("chain " + root_link + " -> " + tip_link + ": expected " +
                     std::to_string(dof()) + " joint angles, got " + std::to_string(q.size()));
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  Eigen::Index qi = 0;
  for (const auto& j : joints) {
    t = t * j.origin;
    if (j.type == JointType::revolute) t = t * Eigen::AngleAxisd(q[qi++], j.axis);
  }
  return t;
}

// ---- UrdfModel -----------------------------------------------------------------------------

UrdfModel UrdfModel::load(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError("URDF file '" + path + "': cannot open (missing or unreadable)");
  std::stringstream text;
  text << in.rdbuf();
  return parse(text.str(), path);
}

UrdfModel UrdfModel::parse(const std::string& xml, const std::string& source) {
  const std::string where = "URDF file '" + source + "'";
  urdf::ModelInterfaceSharedPtr model;
  std::string error;
  {
    // console_bridge's handler is process-global: serialise parses.
    static std::mutex mutex;
    std::lock_guard lock(mutex);
    CaptureHandler capture;
    console_bridge::useOutputHandler(&capture);
    try {
      model = urdf::parseURDF(xml);
    } catch (const std::exception& e) {
      model.reset();
      capture.first_error = e.what();
    }
    console_bridge::restorePreviousOutputHandler();
    error = capture.first_error;
  }
  if (!model)
    throw InputError(where + ": not a valid URDF" + (error.empty() ? "" : ": " + one_line(error)));

  UrdfModel out;
  out.name_ = model->getName();
  out.source_ = source;
  if (!model->getRoot()) throw InputError(where + ": no root link");
  out.root_ = model->getRoot()->name;

  for (const auto& [name, link] : model->links_) {
    std::optional<UrdfInertial> inertial;
    if (link->inertial) {
      const auto& u = *link->inertial;
      UrdfInertial in;
      in.mass = u.mass;
      in.origin = to_isometry(u.origin);
      in.inertia << u.ixx, u.ixy, u.ixz, u.ixy, u.iyy, u.iyz, u.ixz, u.iyz, u.izz;
      inertial = in;
    }
    out.links_[name] = inertial;
  }
  for (const auto& [name, j] : model->joints_) {
    UrdfJoint joint;
    joint.name = name;
    joint.parent_link = j->parent_link_name;
    joint.child_link = j->child_link_name;
    joint.origin = to_isometry(j->parent_to_joint_origin_transform);
    switch (j->type) {
      case urdf::Joint::FIXED:
        joint.type = JointType::fixed;
        break;
      case urdf::Joint::REVOLUTE:
      case urdf::Joint::CONTINUOUS: {
        joint.type = JointType::revolute;
        const Eigen::Vector3d axis(j->axis.x, j->axis.y, j->axis.z);
        if (!(axis.norm() > 1e-12))
          throw InputError(where + ": joint '" + name + "' has a zero axis");
        joint.axis = axis.normalized();
        if (j->type == urdf::Joint::CONTINUOUS) {
          joint.lower = -INFINITY;
          joint.upper = INFINITY;
        }
        if (j->limits) {
          if (j->type == urdf::Joint::REVOLUTE) {
            joint.lower = j->limits->lower;
            joint.upper = j->limits->upper;
          }
          joint.effort = j->limits->effort;
          joint.velocity = j->limits->velocity;
        }
        if (!(joint.lower <= joint.upper))
          throw InputError(where + ": joint '" + name + "' has lower limit above upper");
        break;
      }
      default:
        throw InputError(where + ": joint '" + name + "' has unsupported type " +
                         type_name(j->type));
    }
    out.parent_joint_[joint.child_link] = name;
    out.child_joints_[joint.parent_link].push_back(name);
    out.joints_[name] = std::move(joint);
  }
  return out;
}

std::vector<std::string> UrdfModel::link_names() const {
  std::vector<std::string> names;
  for (const auto& [name, _] : links_) names.push_back(name);
  return names;
}

std::vector<std::string> UrdfModel::joint_names() const {
  std::vector<std::string> names;
  for (const auto& [name, _] : joints_) names.push_back(name);
  return names;
}

bool UrdfModel::has_link(const std::string& link) const {
  return links_.count(link) > 0;
}
bool UrdfModel::has_joint(const std::string& joint) const {
  return joints_.count(joint) > 0;
}

const UrdfJoint& UrdfModel::joint(const std::string& name) const {
  const auto it = joints_.find(name);
  if (it == joints_.end()) throw InputError("URDF file '" + source_ + "': no joint '" + name + "'");
  return it->second;
}

std::optional<UrdfInertial> UrdfModel::inertial(const std::string& link) const {
  const auto it = links_.find(link);
  if (it == links_.end()) throw InputError("URDF file '" + source_ + "': no link '" + link + "'");
  return it->second;
}

double UrdfModel::total_mass() const {
  double total = 0.0;
  for (const auto& [_, inertial] : links_)
    if (inertial) total += inertial->mass;
  return total;
}

SerialChain UrdfModel::chain(const std::string& root, const std::string& tip) const {
  const std::string where = "URDF file '" + source_ + "'";
  if (!has_link(root)) throw InputError(where + ": no link '" + root + "'");
  if (!has_link(tip)) throw InputError(where + ": no link '" + tip + "'");
  SerialChain chain;
  chain.root_link = root;
  chain.tip_link = tip;
  for (std::string link = tip; link != root;) {
    const auto it = parent_joint_.find(link);
    if (it == parent_joint_.end())
      throw InputError(where + ": link '" + tip + "' is not below link '" + root + "'");
    const UrdfJoint& j = joints_.at(it->second);
    chain.joints.push_back(j);
    link = j.parent_link;
  }
  std::reverse(chain.joints.begin(), chain.joints.end());
  return chain;
}

std::map<std::string, Eigen::Isometry3d> UrdfModel::link_poses(const JointAngles& q) const {
  for (const auto& [name, _] : q)
    if (!has_joint(name))
      throw InputError("URDF file '" + source_ + "': joint angle given for unknown joint '" + name +
                       "'");
  std::map<std::string, Eigen::Isometry3d> poses;
  poses[root_] = Eigen::Isometry3d::Identity();
  std::deque<std::string> todo{root_};
  while (!todo.empty()) {
    const std::string link = todo.front();
    todo.pop_front();
    const auto children = child_joints_.find(link);
    if (children == child_joints_.end()) continue;
    for (const auto& name : children->second) {
      const UrdfJoint& j = joints_.at(name);
      Eigen::Isometry3d t = poses.at(link) * j.origin;
      if (j.type == JointType::revolute) {
        const auto angle = q.find(name);
        if (angle != q.end()) t = t * Eigen::AngleAxisd(angle->second, j.axis);
      }
      poses[j.child_link] = t;
      todo.push_back(j.child_link);
    }
  }
  return poses;
}

Eigen::Isometry3d UrdfModel::link_pose(const std::string& link, const JointAngles& q) const {
  if (!has_link(link)) throw InputError("URDF file '" + source_ + "': no link '" + link + "'");
  return link_poses(q).at(link);
}

}  // namespace gaitlab
