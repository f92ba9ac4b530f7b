#pragma once
// Bullet physics built from a URDF. Debian's Bullet ships no URDF importer, so the URDF ->
// btMultiBody builder is ours. Model vs state, as in MuJoCo: MultiBodyModel is the immutable
// description (parsed once, shared by every worker); World is one rollout's Bullet state.
#include <Eigen/Geometry>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace urdf {
class ModelInterface;
}

namespace gaitlab {

struct PhysicsOptions {
  // One control step: one unit of the thesis's 360-unit leg cycle; a 5 s rollout spans two
  // cycles, so one unit is 5/720 s. The controller runs once per unit.
  double control_period = 5.0 / 720.0;
  // Physics steps per control step: dt = 3.47 ms. The explicit PD servo is stable there for
  // STEVE's lightest link (tibia + foot, ~3e-4 kg m^2 about the knee: kp dt^2 / I ~ 0.3); see
  // robots/steve/README.md for the standing figures at 1, 2 and 4 sub-steps.
  int substeps = 2;
  int solver_iterations = 10;    // Bullet's sequential-impulse iterations per step
  double gravity = 9.81;         // m/s^2, along -z
  double ground_friction = 1.0;  // Coulomb coefficient, ground and feet alike
  bool self_collision = false;   // off by default, as in the thesis (legs keep to sectors)
  // Links on fixed joints (STEVE's feet, others_link, imu_link) become part of their parent's
  // Bullet link: same total mass, centre of mass and inertia, and the same collision shapes (a
  // compound), but 24 Bullet links instead of 34, so every articulated-body pass and every
  // contact row's response (O(links) each, Bullet's largest cost per step) costs less, and no
  // 1e-6 kg helper link (imu_link is massless in the URDF) sits in the articulated-body
  // recursion (PyBullet's URDF_MERGE_FIXED_LINKS). false keeps one Bullet link per URDF link:
  // the same model, other rounding, so other trajectories. Sensors, contacts, link poses and
  // touching() are reported per URDF link either way. With self_collision on, a merged link
  // never collides with its own parent body's other shapes.
  bool merge_fixed_links = true;
  // Servo model (MG996R class): commanded joint velocity = gain * position error, saturated at
  // the URDF velocity limit; the motor's impulse per step is bounded by effort * dt, so the
  // servos are not infinitely strong.
  enum class Servo { pd, motor };
  // pd: explicit torque-limited PD (fast; needs dt well under the servo's time constant);
  // motor: Bullet's implicit btMultiBodyJointMotor velocity constraint.
  Servo servo = Servo::pd;
  double servo_gain = 40.0;  // 1/s, motor servo: velocity per rad of error
  double kp = 8.0;           // N m / rad, pd servo stiffness
  double kd = 0.08;          // N m s / rad, pd servo damping
  // Rollouts blow up when a link moves faster than this: a failed evaluation, not a crash.
  double max_speed = 50.0;  // m/s
  bool valid(std::string* why) const;
};

// Immutable description of a URDF tree as Bullet needs it (COM frames, principal inertias).
struct MultiBodyModel {
  enum class Shape { box, cylinder, sphere };
  struct Collision {
    Shape shape;
    Eigen::Vector3d size;      // box: full extents; cylinder: (radius, radius, length); sphere: r
    Eigen::Isometry3d in_com;  // pose in the link's COM frame
  };
  struct Link {
    std::string name;
    int parent = -1;                // index into links; -1 for the root
    std::string joint;              // joint from the parent ("" for the root)
    bool revolute = false;          // otherwise fixed
    Eigen::Vector3d axis{0, 0, 1};  // joint axis, in the joint (= child link) frame
    Eigen::Isometry3d parent_to_joint = Eigen::Isometry3d::Identity();
    double lower = 0, upper = 0, effort = 0, velocity = 0;
    double mass = 0;
    Eigen::Vector3d principal{0, 0, 0};  // principal moments of inertia, kg m^2
    Eigen::Isometry3d com =
        Eigen::Isometry3d::Identity();  // COM frame (principal axes) in link frame
    std::vector<Collision> collisions;
  };
  std::vector<Link> links;  // links[0] is the root; parents precede children
  std::vector<int> joints;  // indices of links with revolute joints, in tree order

  // Reads the URDF tree: revolute (and continuous) and fixed joints; box/cylinder/sphere
  // collisions. Throws InputError for other joint types or meshes. `mass_override` replaces the
  // mass of named links and scales their inertia with it.
  static MultiBodyModel from_urdf(const urdf::ModelInterface& urdf,
                                  const std::map<std::string, double>& mass_override = {});
  int link_index(const std::string& name) const;   // InputError when absent
  int joint_index(const std::string& name) const;  // position in `joints`; InputError when absent
  double total_mass() const;
};

// What the robot senses at a control step.
struct Sensors {
  Eigen::Vector3d base_position;        // m, world frame (base_link origin)
  Eigen::Quaterniond base_orientation;  // world <- base_link
  Eigen::Vector3d base_velocity;        // m/s, world frame
  Eigen::Vector3d gyro;                 // rad/s, body angular velocity in the IMU (= body) frame
  std::vector<double> q, qd, tau;  // per revolute joint: rad, rad/s, N m (applied by the servo)
  std::vector<bool> contact;       // per contact link: touching the ground
};

class World {
 public:
  // `contact_links` are the links whose ground contact is reported (STEVE's foot buttons).
  World(const MultiBodyModel& model, const PhysicsOptions& options,
        const std::vector<std::string>& contact_links = {});
  ~World();
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  // Places the root (base_link frame) and sets joint angles at rest; servo targets follow.
  void reset(const Eigen::Isometry3d& base_pose, const std::vector<double>& q);
  void set_targets(const std::vector<double>& q_target);
  // Advances one control period (options.substeps physics steps).
  void step();
  // Advances one physics step; for benchmarks of the bare physics rate.
  void step_physics();
  Sensors sensors() const;
  // World pose of a link frame (not its COM frame).
  Eigen::Isometry3d link_pose(int link) const;
  Eigen::Vector3d centre_of_mass() const;
  // True once any state went NaN or a link exceeded options.max_speed.
  bool blown_up() const;
  // True when a non-contact link (e.g. the body) touched the ground in the last control step.
  bool body_touches_ground() const;
  // True when that link (any, contact link or not) touched the ground in the last control step.
  bool touches_ground(int link) const;
  // Which of `links` touch a link of another group (`group[k]` is links[k]'s group): pairs
  // (k, m), k < m, indices into `links`, whose collision shapes touch or interpenetrate at their
  // current poses. Bullet's narrowphase (contactPairTest, GJK/EPA) after an AABB test. A query
  // only: it adds no contact, so it measures self-contact with self_collision off without
  // changing the physics.
  std::vector<std::pair<int, int>> touching(const std::vector<int>& links,
                                            const std::vector<int>& group) const;
  double time() const { return time_; }
  const MultiBodyModel& model() const { return model_; }

 private:
  struct Impl;
  const MultiBodyModel& model_;
  PhysicsOptions options_;
  std::unique_ptr<Impl> impl_;
  double time_ = 0;
};

}  // namespace gaitlab
