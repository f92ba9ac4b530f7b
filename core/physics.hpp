#pragma once
// Physics built from a URDF: Bullet (Debian's ships no URDF importer, so the URDF -> btMultiBody
// builder is ours) or MuJoCo (core/physics_mujoco.hpp), one World interface for both. Model vs
// state, as in MuJoCo: MultiBodyModel is the immutable description (parsed once, shared by every
// worker); World is one rollout's engine state.
#include <Eigen/Geometry>
#include <cmath>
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
  // The engine every rollout runs on: Bullet 3.24 (the default) or MuJoCo 2.2.2, behind the same
  // World (core/physics_mujoco.hpp says what differs). The Bullet-only settings below
  // (solver_iterations, solver_residual, the motor and implicit_pd servos) do not apply to MuJoCo,
  // which runs its Newton solver at its defaults.
  enum class Engine { bullet, mujoco };
  Engine engine = Engine::bullet;
  // One control step: one unit of the thesis's 360-unit leg cycle; a 5 s rollout spans two
  // cycles, so one unit is 5/720 s. The controller runs once per unit.
  double control_period = 5.0 / 720.0;
  // Physics steps per control step: dt = 3.47 ms. `gaitlab converge` runs a walk at 2x and 4x
  // this to show that its figures do not depend on it.
  int substeps = 2;
  static constexpr int kMaxSubsteps = 64;
  // Bullet's sequential-impulse iterations per step, at most: the solve stops early once no
  // row's impulse changes by more than sqrt(solver_residual) N s in an iteration. 10 fixed
  // iterations (Bullet's default) leave the friction of sliding feet unconverged: 5 of 20
  // random basic walks converged in the step against 11 with these (docs/speed.md).
  int solver_iterations = 50;
  double solver_residual = 1e-6;  // (N s)^2
  double gravity = 9.81;          // m/s^2, along -z
  double ground_friction = 1.0;   // Coulomb coefficient, ground and feet alike
  bool self_collision = false;    // off by default, as in the thesis (legs keep to sectors)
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
  // Servo model (MG996R class): a set point slews towards the target at the URDF velocity
  // limit (the datasheet's 0.17 s/60 deg), and the servo pushes the joint towards it with
  // torque kp (set point - q) - kd qd, clamped at the URDF effort (1.0 N m).
  //  implicit_damping (default): the damping solved with the contacts at the step's end
  //    velocity, the spring from the step's start (core/physics.cpp, ImplicitServo): stable
  //    and converged at the default step (`gaitlab converge`).
  //  implicit_pd: spring and damping both at the step's end (backward Euler, Tan, Liu and Turk
  //    2011's stable PD): stable at any step, but damps the body's fast modes numerically.
  //  explicit_pd: the law from the step's start state as a joint torque; at this stiffness
  //    it chatters at the default step (the tibia's small inertia about the knee).
  //  motor: Bullet's btMultiBodyJointMotor velocity servo, velocity servo_gain x error.
  enum class Servo { implicit_damping, implicit_pd, explicit_pd, motor };
  Servo servo = Servo::implicit_damping;
  bool solved_servo() const {
    return servo == Servo::implicit_damping || servo == Servo::implicit_pd;
  }
  double servo_gain = 40.0;  // 1/s, motor servo: velocity per rad of error
  // Stiffness from the servo: full stall torque (1.0 N m) at 2 deg of error, the proportional
  // band of a digital hobby servo (robots/steve/README.md, "Servo stiffness").
  double kp = 1.0 / (2.0 * M_PI / 180.0);  // N m / rad
  // Damping from the motor: stall torque over no-load speed (1.0 N m / 6 rad/s), the slope of a
  // DC motor's torque-speed line.
  double kd = 1.0 / 6.0;  // N m s / rad
  // Rollouts blow up when a link moves faster than this: a failed evaluation, not a crash.
  double max_speed = 50.0;  // m/s
  bool valid(std::string* why) const;
  // The servo model in one line (its law and constants), as a run's stored configuration
  // holds it: "implicit_pd kp=28.6479 kd=0.166667 N m/rad, N m s/rad".
  std::string servo_description() const;
  // The constraint solve in one line: "iterations=50 residual=1e-06 (N s)^2" (Bullet), or
  // MuJoCo's solver, cone and integrator.
  std::string solver_description() const;
  // The engine and its version: "bullet 3.24", "mujoco 2.2.2".
  std::string engine_description() const;
};

// Engine names as the CLI and files spell them: bullet, mujoco.
const char* engine_name(PhysicsOptions::Engine engine);
// InputError naming `flag` and the choices for an unknown name; for mujoco on a build without
// MuJoCo, an InputError saying how to install it.
PhysicsOptions::Engine engine_from_name(const std::string& name, const std::string& flag);
// Whether this build has the engine.
bool engine_available(PhysicsOptions::Engine engine);

// Servo law names as the CLI and files spell them: implicit_pd, explicit_pd, motor.
const char* servo_name(PhysicsOptions::Servo servo);
// InputError naming `flag` for an unknown name.
PhysicsOptions::Servo servo_from_name(const std::string& name, const std::string& flag);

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
class MujocoWorld;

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
  // Physics steps since reset() in which a servo's torque jumped from beyond +half its effort
  // to beyond -half, or back (summed over joints): an explicit servo chattering at its step.
  long torque_reversals() const;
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
  void step_servos_and_physics();
  struct Impl;
  const MultiBodyModel& model_;
  PhysicsOptions options_;
  std::unique_ptr<Impl> impl_;           // Bullet
  std::unique_ptr<MujocoWorld> mujoco_;  // MuJoCo; every call goes here when set
  double time_ = 0;
};

}  // namespace gaitlab
