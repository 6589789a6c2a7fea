#include "jumpopt/sim/controllers.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "jumpopt/model/dynamics.hpp"

namespace jumpopt::sim {

namespace {

/// std::upper_bound(times, t) (the first knot after t), found from where t would be if the knots
/// were evenly spaced and then walked to: plans' knots are nearly even, so this takes a step or
/// two instead of the binary search's ~7 unpredictable branches, at every stage of every step.
std::vector<double>::const_iterator knotAfter(const std::vector<double>& times, double t) {
  const auto n = static_cast<std::ptrdiff_t>(times.size());
  const double span = times.back() - times.front();
  std::ptrdiff_t i = n;
  if (t < times.front()) {
    i = 0;
  } else if (t < times.back()) {
    const double guess = (t - times.front()) / span * static_cast<double>(n - 1);
    i = std::clamp<std::ptrdiff_t>(static_cast<std::ptrdiff_t>(guess), 0, n - 1);
    while (i > 0 && times[i - 1] > t) --i;
    while (i < n && times[i] <= t) ++i;
  }
  return times.begin() + i;
}

}  // namespace

ActuatorVector<double> motorTorqueLimits(const Model& model, const DofVector<double>& qd) {
  ActuatorVector<double> limits(model.actuatorCount());
  for (int k = 0; k < model.actuatorCount(); ++k) {
    const Joint<double>& joint = model.joints[model.actuatedJoints()[k]];
    limits[k] = joint.motor->maxJointTorqueAt(qd[joint.index]);
  }
  return limits;
}

ActuatorVector<double> clampToMotors(const Model& model, const ActuatorVector<double>& tau,
                                     const DofVector<double>& qd) {
  ActuatorVector<double> out(tau.size());
  for (int k = 0; k < tau.size(); ++k) {
    const Joint<double>& joint = model.joints[model.actuatedJoints()[k]];
    const TorqueRange range = joint.motor->jointTorqueRangeAt(qd[joint.index]);
    // NaN requests become zero rather than passing through std::clamp unchanged.
    out[k] = std::isnan(tau[k]) ? 0.0 : std::clamp(tau[k], range.lower, range.upper);
  }
  return out;
}

MaxTorque::MaxTorque(const Model& model, std::vector<double> directions)
    : model_(&model), directions_(std::move(directions)) {
  if (static_cast<int>(directions_.size()) != model.actuatorCount())
    throw std::invalid_argument("max torque: expected one direction per actuator");
  for (double& d : directions_) d = d >= 0 ? 1.0 : -1.0;
}

ActuatorVector<double> MaxTorque::torque(double, const State& state) const {
  ActuatorVector<double> tau = motorTorqueLimits(*model_, state.qd);
  for (int k = 0; k < tau.size(); ++k) tau[k] *= directions_[k];
  return tau;
}

std::string MaxTorque::describe() const {
  std::ostringstream out;
  out << "maximum torque, directions (";
  for (std::size_t k = 0; k < directions_.size(); ++k) out << (k ? ", " : "") << directions_[k];
  out << ")";
  return out.str();
}

std::vector<double> pushDirections(const Model& model, const State& stance_state,
                                   const std::vector<int>& stance_feet) {
  const ConstraintSet constraints(model, stance_feet);
  const FrameKinematics<double> kin = forwardKinematics(model, stance_state.q, stance_state.qd);
  const int z_index = model.bodyIndex(BodyAxis::Z);
  auto upward_acceleration = [&](const ActuatorVector<double>& tau) {
    const Acceleration<double> acc = forwardDynamics(model, kin, tau, constraints);
    if (z_index >= 0) return acc.qdd[z_index];
    return (comJacobian(model, kin) * acc.qdd)[1];
  };
  const ActuatorVector<double> none = ActuatorVector<double>::Zero(model.actuatorCount());
  const double passive = upward_acceleration(none);
  std::vector<double> directions(model.actuatorCount(), 1.0);
  for (int k = 0; k < model.actuatorCount(); ++k) {
    ActuatorVector<double> probe = none;
    probe[k] = 1.0;
    directions[k] = upward_acceleration(probe) >= passive ? 1.0 : -1.0;
  }
  return directions;
}

SampledTorque::SampledTorque(std::vector<double> times, Eigen::MatrixXd values, bool zero_after_end)
    : times_(std::move(times)), values_(std::move(values)), zero_after_end_(zero_after_end) {
  if (times_.empty() || static_cast<Eigen::Index>(times_.size()) != values_.rows())
    throw std::invalid_argument("sampled torque: expected one row of values per sample time");
  // A time given twice is a step (a contact sequence's boundary, whose two knots share a time):
  // the interpolant takes the later row from that time on, and never divides by the zero gap.
  for (std::size_t i = 1; i < times_.size(); ++i)
    if (!(times_[i] >= times_[i - 1]))
      throw std::invalid_argument("sampled torque: sample times must not decrease");
}

ActuatorVector<double> SampledTorque::torque(double t, const State&) const {
  if (t >= times_.back())
    return zero_after_end_ && t > times_.back()
               ? ActuatorVector<double>::Zero(values_.cols())
               : ActuatorVector<double>(values_.row(values_.rows() - 1).transpose());
  if (t <= times_.front()) return values_.row(0).transpose();
  const auto upper = knotAfter(times_, t);
  const auto i = static_cast<Eigen::Index>(upper - times_.begin());
  const double w = (t - times_[i - 1]) / (times_[i] - times_[i - 1]);
  return ((1.0 - w) * values_.row(i - 1) + w * values_.row(i)).transpose();
}

double SampledTorque::nextBreak(double t) const {
  const auto upper = knotAfter(times_, t);
  return upper == times_.end() ? std::numeric_limits<double>::infinity() : *upper;
}

std::string SampledTorque::describe() const {
  return "sampled torque (" + std::to_string(times_.size()) + " samples, linear)";
}

PolynomialTorque::PolynomialTorque(Eigen::MatrixXd coefficients, double duration,
                                   bool zero_after_end)
    : coefficients_(std::move(coefficients)), duration_(duration), zero_after_end_(zero_after_end) {
  if (!(duration_ > 0)) throw std::invalid_argument("polynomial torque: duration must be > 0");
}

ActuatorVector<double> PolynomialTorque::torque(double t, const State&) const {
  if (t > duration_ && zero_after_end_) return ActuatorVector<double>::Zero(coefficients_.rows());
  const double s = std::min(std::max(t, 0.0), duration_) / duration_;
  ActuatorVector<double> tau = ActuatorVector<double>::Zero(coefficients_.rows());
  for (Eigen::Index i = coefficients_.cols() - 1; i >= 0; --i)  // Horner
    tau = tau * s + coefficients_.col(i);
  return tau;
}

double PolynomialTorque::nextBreak(double t) const {
  return t < duration_ ? duration_ : std::numeric_limits<double>::infinity();
}

std::string PolynomialTorque::describe() const {
  return "polynomial torque of order " + std::to_string(coefficients_.cols() - 1) + " over " +
         std::to_string(duration_) + " s";
}

JointPd::JointPd(const Model& model, Eigen::VectorXd target, double kp, double kd)
    : model_(&model), target_(std::move(target)), kp_(kp), kd_(kd) {
  if (target_.size() != model.actuatorCount())
    throw std::invalid_argument("PD: expected one target angle per actuated joint");
}

ActuatorVector<double> JointPd::torque(double, const State& state) const {
  ActuatorVector<double> tau(model_->actuatorCount());
  for (int k = 0; k < tau.size(); ++k) {
    const int index = model_->joints[model_->actuatedJoints()[k]].index;
    tau[k] = kp_ * (target_[k] - state.q[index]) - kd_ * state.qd[index];
  }
  return tau;
}

std::string JointPd::describe() const {
  std::ostringstream out;
  out << "joint PD (kp " << kp_ << " N m/rad, kd " << kd_ << " N m s/rad)";
  return out.str();
}

PlanTracking::PlanTracking(const Model& model, std::unique_ptr<Controller> feedforward,
                           std::vector<double> knot_time, Eigen::MatrixXd theta,
                           Eigen::MatrixXd theta_dot, Eigen::VectorXd kp, Eigen::VectorXd kd,
                           Eigen::MatrixXd theta_ddot)
    : model_(&model),
      feedforward_(std::move(feedforward)),
      time_(std::move(knot_time)),
      theta_(std::move(theta)),
      theta_dot_(std::move(theta_dot)),
      theta_ddot_(std::move(theta_ddot)),
      kp_(std::move(kp)),
      kd_(std::move(kd)) {
  const Eigen::Index na = model.actuatorCount();
  const auto knots = static_cast<Eigen::Index>(time_.size());
  if (!feedforward_) throw std::invalid_argument("plan tracking: no feed-forward controller");
  if (knots < 2) throw std::invalid_argument("plan tracking: expected at least two knots");
  if (theta_.rows() != na || theta_dot_.rows() != na || theta_.cols() != knots ||
      theta_dot_.cols() != knots)
    throw std::invalid_argument("plan tracking: expected actuators x knots joint angles and rates");
  if (theta_ddot_.size() != 0 && (theta_ddot_.rows() != na || theta_ddot_.cols() != knots))
    throw std::invalid_argument("plan tracking: expected actuators x knots joint accelerations");
  if (kp_.size() != na || kd_.size() != na)
    throw std::invalid_argument("plan tracking: expected one kp and one kd per actuator");
  // As SampledTorque's: a repeated time is a step of the reference (a touch-down's velocity
  // jump); the Hermite interval used at t always has t_{i-1} <= t < t_i, so a positive length.
  for (std::size_t i = 1; i < time_.size(); ++i)
    if (!(time_[i] >= time_[i - 1]))
      throw std::invalid_argument("plan tracking: knot times must not decrease");
  if (!(time_.back() > time_.front()) || !(time_[time_.size() - 1] > time_[time_.size() - 2]))
    throw std::invalid_argument("plan tracking: the last knot must come after the one before it");
}

void PlanTracking::reference(double t, ActuatorVector<double>& theta,
                             ActuatorVector<double>& theta_dot) const {
  t = std::clamp(t, time_.front(), time_.back());
  const auto upper = knotAfter(time_, t);
  const auto i = std::clamp<Eigen::Index>(upper - time_.begin(), 1,
                                          static_cast<Eigen::Index>(time_.size()) - 1);
  const double h = time_[i] - time_[i - 1];
  const double s = (t - time_[i - 1]) / h;
  if (theta_ddot_.size() != 0) {
    quinticReference(i, h, s, theta, theta_dot);
    return;
  }
  const double s2 = s * s, s3 = s2 * s;
  // Cubic Hermite basis and its derivative in s.
  const double h00 = 2 * s3 - 3 * s2 + 1, h10 = s3 - 2 * s2 + s, h01 = -2 * s3 + 3 * s2,
               h11 = s3 - s2;
  const double d00 = 6 * s2 - 6 * s, d10 = 3 * s2 - 4 * s + 1, d01 = -6 * s2 + 6 * s,
               d11 = 3 * s2 - 2 * s;
  theta = h00 * theta_.col(i - 1) + h10 * h * theta_dot_.col(i - 1) + h01 * theta_.col(i) +
          h11 * h * theta_dot_.col(i);
  theta_dot = (d00 * theta_.col(i - 1) + d01 * theta_.col(i)) / h + d10 * theta_dot_.col(i - 1) +
              d11 * theta_dot_.col(i);
}

void PlanTracking::quinticReference(Eigen::Index i, double h, double s,
                                    ActuatorVector<double>& theta,
                                    ActuatorVector<double>& theta_dot) const {
  const double s2 = s * s, s3 = s2 * s, s4 = s3 * s, s5 = s4 * s;
  // Quintic Hermite basis (value, rate, acceleration at each end) and its derivative in s.
  const double p0 = 1 - 10 * s3 + 15 * s4 - 6 * s5, p1 = 10 * s3 - 15 * s4 + 6 * s5;
  const double v0 = s - 6 * s3 + 8 * s4 - 3 * s5, v1 = -4 * s3 + 7 * s4 - 3 * s5;
  const double a0 = 0.5 * (s2 - 3 * s3 + 3 * s4 - s5), a1 = 0.5 * (s3 - 2 * s4 + s5);
  const double dp0 = -30 * s2 + 60 * s3 - 30 * s4, dp1 = -dp0;
  const double dv0 = 1 - 18 * s2 + 32 * s3 - 15 * s4, dv1 = -12 * s2 + 28 * s3 - 15 * s4;
  const double da0 = s - 4.5 * s2 + 6 * s3 - 2.5 * s4, da1 = 1.5 * s2 - 4 * s3 + 2.5 * s4;
  const auto q0 = theta_.col(i - 1), q1 = theta_.col(i);
  const auto w0 = theta_dot_.col(i - 1), w1 = theta_dot_.col(i);
  const auto b0 = theta_ddot_.col(i - 1), b1 = theta_ddot_.col(i);
  theta = p0 * q0 + p1 * q1 + h * (v0 * w0 + v1 * w1) + h * h * (a0 * b0 + a1 * b1);
  theta_dot = (dp0 * q0 + dp1 * q1) / h + dv0 * w0 + dv1 * w1 + h * (da0 * b0 + da1 * b1);
}

ActuatorVector<double> PlanTracking::torque(double t, const State& state) const {
  ActuatorVector<double> theta(kp_.size()), theta_dot(kp_.size());
  reference(t, theta, theta_dot);
  ActuatorVector<double> tau = feedforward_->torque(t, state);
  for (Eigen::Index k = 0; k < tau.size(); ++k) {
    const int index = model_->joints[model_->actuatedJoints()[k]].index;
    tau[k] += kp_[k] * (theta[k] - state.q[index]) + kd_[k] * (theta_dot[k] - state.qd[index]);
  }
  return tau;
}

double PlanTracking::nextBreak(double t) const {
  const auto upper = knotAfter(time_, t);
  const double knot = upper == time_.end() ? std::numeric_limits<double>::infinity() : *upper;
  return std::min(knot, feedforward_->nextBreak(t));
}

std::string PlanTracking::describe() const {
  std::ostringstream out;
  out << "plan tracking (" << feedforward_->describe() << " + joint PD on " << time_.size()
      << " knots, kp";
  for (Eigen::Index k = 0; k < kp_.size(); ++k) out << (k ? "/" : " ") << kp_[k];
  out << " N m/rad, kd";
  for (Eigen::Index k = 0; k < kd_.size(); ++k) out << (k ? "/" : " ") << kd_[k];
  out << " N m s/rad)";
  return out.str();
}

}  // namespace jumpopt::sim
