#pragma once
/// @file
/// A jumpopt robot loaded in MuJoCo: the model and data, and the map between jumpopt's
/// coordinates q and MuJoCo's qpos / qvel (mjcf.hpp says how the MJCF is built).

#include <memory>
#include <string>
#include <vector>

#include <mujoco/mujoco.h>

#include "jumpopt/model/model.hpp"
#include "jumpopt/mujoco/mjcf.hpp"
#include "jumpopt/sim/controllers.hpp"

namespace jumpopt::mujoco {

/// MuJoCo's version string ("2.2.2").
std::string engineVersion();

/// Parses MJCF text with MuJoCo's own parser (through its virtual file system: MuJoCo 2.2 has no
/// load from a string). Throws std::runtime_error with MuJoCo's message if it rejects it.
mjModel* loadMjcfText(const std::string& mjcf);

/// The robot in MuJoCo. Owns its mjModel and mjData; move-only.
class Robot {
 public:
  /// Builds the MJCF of `model` with `options` and loads it. Throws as loadMjcfText().
  Robot(const Model& model, const MjcfOptions& options);
  Robot(Robot&&) noexcept = default;
  Robot& operator=(Robot&&) noexcept = default;

  const Model& model() const { return *model_; }
  const mjModel* mj() const { return mj_.get(); }
  mjData* data() const { return data_.get(); }
  const std::string& mjcf() const { return mjcf_; }

  /// MuJoCo's qpos (= qvel) address of jumpopt coordinate i; -1 for a Guided coordinate (it
  /// has no MuJoCo joint, mjcf.hpp).
  int address(int i) const { return address_[i]; }
  /// Sets qpos, qvel (the rail carriages follow their feet) and runs mj_forward.
  void setState(const sim::State& state);
  /// jumpopt's state from MuJoCo's (a Guided coordinate at its value, at rest).
  sim::State state() const;
  /// The motor commands (motor-side torques) for the actuated joints' torques τ.
  void setJointTorques(const ActuatorVector<double>& tau);
  /// The ground's normal force on each foot [N] (0 without contact).
  std::vector<double> footNormalForces() const;
  /// Each foot sphere's centre in the plane (x, z) [m].
  std::vector<Vec2<double>> footPositions() const;
  /// The robot's centre of mass and its velocity from MuJoCo (subtree of the body, so without
  /// rail carriages) [m, m/s].
  Vec2<double> comPosition() const;
  Vec2<double> comVelocity() const;
  /// The body point's height [m].
  double bodyHeight() const;
  /// The deepest penetration of a foot into the ground now [m] (≥ 0).
  double maxPenetration() const;

 private:
  struct ModelDeleter {
    void operator()(mjModel* m) const { mj_deleteModel(m); }
  };
  struct DataDeleter {
    void operator()(mjData* d) const { mj_deleteData(d); }
  };
  std::unique_ptr<Model> model_;
  std::string mjcf_;
  std::unique_ptr<mjModel, ModelDeleter> mj_;
  std::unique_ptr<mjData, DataDeleter> data_;
  std::vector<int> address_;
  std::vector<int> foot_geom_;
  std::vector<int> actuator_;   ///< MuJoCo actuator of each jumpopt actuator
  std::vector<int> rail_body_;  ///< carriage body per foot, -1 without a rail
  int body_id_ = -1;
  int ground_geom_ = -1;
};

}  // namespace jumpopt::mujoco
