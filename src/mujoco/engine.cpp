// A jumpopt robot in MuJoCo: loading through the VFS and the coordinate map (engine.hpp).
#include "jumpopt/mujoco/engine.hpp"

#include <algorithm>
#include <array>
#include <cstring>
#include <stdexcept>

#include "jumpopt/model/dynamics.hpp"

namespace jumpopt::mujoco {

std::string engineVersion() {
  const int v = mj_version();  // 222 for 2.2.2
  return std::to_string(v / 100) + "." + std::to_string(v / 10 % 10) + "." + std::to_string(v % 10);
}

mjModel* loadMjcfText(const std::string& mjcf) {
  // mjVFS is about 2 MB: on the heap.
  auto vfs = std::make_unique<mjVFS>();
  mj_defaultVFS(vfs.get());
  const char* name = "jumpopt_robot.xml";
  if (mj_makeEmptyFileVFS(vfs.get(), name, static_cast<int>(mjcf.size())) != 0)
    throw std::runtime_error("MuJoCo: cannot create the virtual file for the MJCF");
  const int file = mj_findFileVFS(vfs.get(), name);
  std::memcpy(vfs->filedata[file], mjcf.data(), mjcf.size());
  std::array<char, 1000> error{};
  mjModel* model = mj_loadXML(name, vfs.get(), error.data(), static_cast<int>(error.size()));
  mj_deleteVFS(vfs.get());
  if (!model) throw std::runtime_error(std::string("MuJoCo rejected the MJCF: ") + error.data());
  return model;
}

namespace {

int requireId(const mjModel* m, int type, const std::string& name) {
  const int id = mj_name2id(m, type, name.c_str());
  if (id < 0) throw std::runtime_error("MuJoCo model: no element named '" + name + "'");
  return id;
}

}  // namespace

Robot::Robot(const Model& model, const MjcfOptions& options)
    : model_(std::make_unique<Model>(model)),
      mjcf_(mjcfText(model, options)),
      mj_(loadMjcfText(mjcf_)),
      data_(mj_makeData(mj_.get())) {
  const mjModel* m = mj_.get();
  // Only hinges and slides: qpos and qvel share their addresses.
  if (m->nq != m->nv)
    throw std::runtime_error("MuJoCo model: expected only hinge and slide joints");
  const std::vector<std::string> names = model.coordinateNames();
  address_.assign(model.dof(), -1);
  for (int i = 0; i < model.dof(); ++i) {
    bool guided = false;
    for (const BodyCoordinate& c : model.body.coordinates)
      guided |= c.index == i && c.mode == CoordinateMode::Guided;
    if (!guided) address_[i] = m->jnt_qposadr[requireId(m, mjOBJ_JOINT, names[i])];
  }
  for (const Foot<double>& foot : model.feet)
    foot_geom_.push_back(requireId(m, mjOBJ_GEOM, foot.name));
  for (int j : model.actuatedJoints())
    actuator_.push_back(requireId(m, mjOBJ_ACTUATOR, model.joints[j].name));
  for (int f = 0; f < static_cast<int>(model.feet.size()); ++f)
    rail_body_.push_back(model.feet[f].rail ? requireId(m, mjOBJ_BODY, railBodyName(model, f))
                                            : -1);
  body_id_ = requireId(m, mjOBJ_BODY, model.body.name);
  ground_geom_ = requireId(m, mjOBJ_GEOM, "ground");
}

void Robot::setState(const sim::State& state) {
  const mjModel* m = mj_.get();
  mjData* d = data_.get();
  mj_resetData(m, d);
  for (int i = 0; i < model_->dof(); ++i) {
    if (address_[i] < 0) continue;
    d->qpos[address_[i]] = state.q[i];
    d->qvel[address_[i]] = state.qd[i];
  }
  // A carriage's free slide follows its foot: its position from the foot's, relative to where
  // the foot is in the XML's zero configuration (the carriage's origin).
  const auto kin = forwardKinematics(*model_, state.q, state.qd);
  for (int f = 0; f < static_cast<int>(model_->feet.size()); ++f) {
    if (rail_body_[f] < 0) continue;
    const int held = static_cast<int>(model_->feet[f].rail->held);
    const int free_axis = 1 - held;
    const int joint = m->body_jntadr[rail_body_[f]] + 1;  // the held slide first, then the free one
    const Vec2<double> p = pointPosition(kin, footPoint(*model_, f));
    const Vec2<double> v = pointVelocity(kin, footPoint(*model_, f));
    const double origin = m->body_pos[3 * rail_body_[f] + (free_axis == 0 ? 0 : 2)];
    d->qpos[m->jnt_qposadr[joint]] = p[free_axis] - origin;
    d->qvel[m->jnt_dofadr[joint]] = v[free_axis];
    const int held_joint = joint - 1;
    const double held_origin = m->body_pos[3 * rail_body_[f] + (held == 0 ? 0 : 2)];
    d->qpos[m->jnt_qposadr[held_joint]] = p[held] - held_origin;
  }
  mj_forward(m, d);
}

sim::State Robot::state() const {
  sim::State s{DofVector<double>::Zero(model_->dof()), DofVector<double>::Zero(model_->dof())};
  for (const BodyCoordinate& c : model_->body.coordinates)
    if (c.index >= 0) s.q[c.index] = c.value;
  for (int i = 0; i < model_->dof(); ++i) {
    if (address_[i] < 0) continue;
    s.q[i] = data_->qpos[address_[i]];
    s.qd[i] = data_->qvel[address_[i]];
  }
  return s;
}

void Robot::setJointTorques(const ActuatorVector<double>& tau) {
  for (std::size_t a = 0; a < actuator_.size(); ++a)
    data_->ctrl[actuator_[a]] = tau[static_cast<int>(a)] / mj_->actuator_gear[6 * actuator_[a]];
}

std::vector<double> Robot::footNormalForces() const {
  std::vector<double> forces(foot_geom_.size(), 0.0);
  for (int c = 0; c < data_->ncon; ++c) {
    const mjContact& contact = data_->contact[c];
    for (std::size_t f = 0; f < foot_geom_.size(); ++f) {
      if (contact.geom1 != foot_geom_[f] && contact.geom2 != foot_geom_[f]) continue;
      mjtNum wrench[6];
      mj_contactForce(mj_.get(), data_.get(), c, wrench);
      forces[f] += wrench[0];
    }
  }
  return forces;
}

std::vector<Vec2<double>> Robot::footPositions() const {
  std::vector<Vec2<double>> out;
  for (int g : foot_geom_) out.emplace_back(data_->geom_xpos[3 * g], data_->geom_xpos[3 * g + 2]);
  return out;
}

Vec2<double> Robot::comPosition() const {
  return {data_->subtree_com[3 * body_id_], data_->subtree_com[3 * body_id_ + 2]};
}

Vec2<double> Robot::comVelocity() const {
  mj_subtreeVel(mj_.get(), data_.get());
  return {data_->subtree_linvel[3 * body_id_], data_->subtree_linvel[3 * body_id_ + 2]};
}

double Robot::bodyHeight() const { return data_->xpos[3 * body_id_ + 2]; }

double Robot::maxPenetration() const {
  double deepest = 0.0;
  for (int c = 0; c < data_->ncon; ++c) {
    const mjContact& contact = data_->contact[c];
    if (contact.geom1 == ground_geom_ || contact.geom2 == ground_geom_)
      deepest = std::max(deepest, -contact.dist);
  }
  return deepest;
}

}  // namespace jumpopt::mujoco
