#pragma once
// World's MuJoCo engine (PhysicsOptions::Engine::mujoco): the same MultiBodyModel, servo law,
// sensors and measures as the Bullet one, on MuJoCo 2.2.2. Private to core/physics.cpp, which
// forwards every World call here when the engine is MuJoCo; nothing else includes it.
//
// The MJCF is written from MultiBodyModel, not loaded from the URDF with mj_loadXML: MuJoCo's
// URDF reader fixes the root (STEVE must float), drops the effort and velocity limits the servo
// needs, takes cylinders as capsules and loses the fixed links' names, and the inertias would
// pass through a second parser. From one MultiBodyModel both engines get the same links,
// principal inertias, collision shapes and joint axes.
//
// One compiled mjModel per distinct MJCF text is shared read-only by every World (a
// process-wide cache); each World owns its mjData.
#include <Eigen/Geometry>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "core/physics.hpp"

namespace gaitlab {

// True when this build links MuJoCo.
bool mujoco_available();
// "2.2.2", or "" without MuJoCo.
std::string mujoco_version();

class MujocoWorld {
 public:
  MujocoWorld(const MultiBodyModel& model, const PhysicsOptions& options,
              const std::vector<std::string>& contact_links);
  ~MujocoWorld();
  MujocoWorld(const MujocoWorld&) = delete;
  MujocoWorld& operator=(const MujocoWorld&) = delete;

  void reset(const Eigen::Isometry3d& base_pose, const std::vector<double>& q);
  void set_targets(const std::vector<double>& q_target);
  void step_physics();
  void read_contacts();  // after the control period's last physics step
  Sensors sensors() const;
  Eigen::Isometry3d link_pose(int link) const;
  Eigen::Vector3d centre_of_mass() const;
  long torque_reversals() const;
  bool blown_up() const;
  bool body_touches_ground() const;
  bool touches_ground(int link) const;
  std::vector<std::pair<int, int>> touching(const std::vector<int>& links,
                                            const std::vector<int>& group) const;
  // The MJCF text this world was compiled from (tests, `gaitlab info`).
  const std::string& mjcf() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace gaitlab
