// Replays a plan in MuJoCo (validate.hpp): the controllers, the stepping loop and its events.
#include <algorithm>
#include <cmath>
#include <memory>
#include <optional>

#include <fmt/format.h>

#include "jumpopt/input_error.hpp"
#include "jumpopt/model/dynamics.hpp"
#include "jumpopt/mujoco/engine.hpp"
#include "jumpopt/mujoco/validate.hpp"
#include "jumpopt/sim/gait.hpp"
#include "jumpopt/sim/simulator.hpp"

namespace jumpopt::mujoco {

namespace {

/// The plan's knots as matrices in the model's coordinate and actuator order.
struct PlanKnots {
  std::vector<double> time;
  Eigen::MatrixXd q, qd, tau;    ///< n x K, n x K, actuators x K
  Eigen::MatrixXd coefficients;  ///< actuators x (S+1); empty: the knots' torques
  std::vector<int> stance_feet;  ///< feet whose contact rows the plan has
};

const std::vector<double>& requireRow(const std::map<std::string, std::vector<double>>& rows,
                                      const std::string& name, const report::SolutionData& s,
                                      const std::string& block) {
  auto it = rows.find(name);
  if (it == rows.end())
    throw InputError(s.file.string(), block + "." + name,
                     "missing: the robot has this " +
                         std::string(block == "knots.q" ? "coordinate" : "actuator"));
  return it->second;
}

PlanKnots planKnots(const report::SolutionData& s, const Model& model) {
  PlanKnots plan;
  plan.time = s.t;
  const int k = static_cast<int>(s.t.size());
  if (k < 2) throw InputError(s.file.string(), "knots.t", "expected at least two knots");
  const std::vector<std::string> names = model.coordinateNames();
  plan.q.resize(model.dof(), k);
  plan.qd.resize(model.dof(), k);
  for (int i = 0; i < model.dof(); ++i) {
    const auto& q = requireRow(s.q, names[i], s, "knots.q");
    const auto& qd = requireRow(s.qd, names[i], s, "knots.qd");
    for (int j = 0; j < k; ++j) plan.q(i, j) = q[j], plan.qd(i, j) = qd[j];
  }
  const int na = model.actuatorCount();
  plan.tau.resize(na, k);
  for (int a = 0; a < na; ++a) {
    const std::string& name = model.joints[model.actuatedJoints()[a]].name;
    const auto& tau = requireRow(s.tau, name, s, "knots.tau");
    for (int j = 0; j < k; ++j) plan.tau(a, j) = tau[j];
    if (!s.tau_coefficients.empty()) {
      const auto& c = requireRow(s.tau_coefficients, name, s, "tau_polynomial.coefficients");
      if (a == 0) plan.coefficients.resize(na, static_cast<int>(c.size()));
      if (static_cast<int>(c.size()) != plan.coefficients.cols())
        throw InputError(s.file.string(), "tau_polynomial.coefficients." + name,
                         "expected as many coefficients as the other actuators'");
      for (std::size_t i = 0; i < c.size(); ++i) plan.coefficients(a, static_cast<int>(i)) = c[i];
    }
  }
  for (int f = 0; f < static_cast<int>(model.feet.size()); ++f)
    if (std::find(s.constraint_rows.begin(), s.constraint_rows.end(), model.feet[f].name + ".z") !=
        s.constraint_rows.end())
      plan.stance_feet.push_back(f);
  if (plan.stance_feet.empty())
    for (int f = 0; f < static_cast<int>(model.feet.size()); ++f) plan.stance_feet.push_back(f);
  return plan;
}

/// The plan's torque as the solve's verification builds it: held at τ(T) after T.
std::unique_ptr<sim::Controller> feedforward(const PlanKnots& plan, double duration) {
  if (plan.coefficients.size() > 0)
    return std::make_unique<sim::PolynomialTorque>(plan.coefficients, duration, false);
  return std::make_unique<sim::SampledTorque>(plan.time, plan.tau.transpose(), false);
}

std::vector<int> actuatedIndices(const Model& model) {
  std::vector<int> out;
  for (int j : model.actuatedJoints()) out.push_back(model.joints[j].index);
  return out;
}

struct Controllers {
  std::unique_ptr<sim::Controller> stance, flight;
};

/// Open loop, or the gait simulation's tracking (its gains: joint inertia times ω², sim/gait.hpp).
Controllers controllers(const Model& model, const PlanKnots& plan, double duration,
                        double flight_time, const ValidateOptions& options) {
  Controllers c;
  const int na = model.actuatorCount();
  if (!options.tracking) {
    c.stance = feedforward(plan, duration);
    c.flight = std::make_unique<sim::ZeroTorque>(model);
    return c;
  }
  const std::vector<int> theta_index = actuatedIndices(model);
  const Eigen::MatrixXd stance = sim::stanceJointInertia(model, plan.q.col(0), plan.stance_feet);
  const Eigen::MatrixXd flight = sim::flightJointInertia(model, plan.q.col(0));
  const double w = options.tracking_bandwidth / duration;
  const double wf = options.flight_bandwidth / (flight_time > 0 ? flight_time : 0.3);
  Eigen::VectorXd kp(na), kd(na), fkp(na), fkd(na);
  Eigen::MatrixXd theta(na, plan.q.cols()), theta_dot(na, plan.q.cols());
  Eigen::MatrixXd posture(na, 2), rest = Eigen::MatrixXd::Zero(na, 2);
  for (int a = 0; a < na; ++a) {
    const double inertia = stance.size() ? stance(a, a) : 0.0;
    kp[a] = inertia * w * w;
    kd[a] = 2.0 * options.tracking_damping * inertia * w;
    fkp[a] = flight(a, a) * wf * wf;
    fkd[a] = 2.0 * flight(a, a) * wf;
    theta.row(a) = plan.q.row(theta_index[a]);
    theta_dot.row(a) = plan.qd.row(theta_index[a]);
    posture.row(a).setConstant(plan.q(theta_index[a], 0));
  }
  c.stance = std::make_unique<sim::PlanTracking>(model, feedforward(plan, duration), plan.time,
                                                 theta, theta_dot, kp, kd);
  // A single jump's flight stays unpowered, as the plan's; a gait's returns the leg to the
  // touch-down posture, as the gait simulation does.
  if (options.jumps > 1)
    c.flight =
        std::make_unique<sim::PlanTracking>(model, std::make_unique<sim::ZeroTorque>(model),
                                            std::vector<double>{0.0, 1.0}, posture, rest, fkp, fkd);
  else
    c.flight = std::make_unique<sim::ZeroTorque>(model);
  return c;
}

/// How long the feet must be off the ground for a take-off [s]. A stiff soft contact chatters
/// where its equilibrium penetration nears zero (it holds a foot at a few µm): MuJoCo drops the
/// contact for a step or a few and makes it again. Gaps under 2 ms (20 steps of 0.1 ms, well
/// below a stance of 70-90 ms) are stance; the take-off is the last contact before a longer gap.
constexpr double kContactGap = 2e-3;

/// The stepping loop's bookkeeping of phases and events.
class Replay {
 public:
  Replay(const Model& model, Robot& robot, const Controllers& controllers,
         const ValidateOptions& options, ValidationResult& out)
      : model_(model),
        robot_(robot),
        controllers_(controllers),
        options_(options),
        out_(out),
        theta_index_(actuatedIndices(model)),
        anchor_(model.feet.size()) {
    const double beta = options.slope;
    tangent_ = Vec2<double>(std::cos(beta), std::sin(beta));
    record_every_ = std::max(1, static_cast<int>(std::lround(5e-4 / options.contact.timestep)));
  }

  void run(const sim::State& start) {
    robot_.setState(start);
    const mjModel* m = robot_.mj();
    mjData* d = robot_.data();
    for (long step = 0;; ++step) {
      const double t = d->time;
      const sim::State s = robot_.state();
      if (!s.q.allFinite() || !s.qd.allFinite())
        return stop("not_finite", "NaN or infinity in the state");
      const sim::Controller& law = flight_ ? *controllers_.flight : *controllers_.stance;
      const ActuatorVector<double> tau =
          sim::clampToMotors(model_, law.torque(t - phase_start_, s), s.qd);
      robot_.setJointTorques(tau);
      mj_forward(m, d);
      const std::vector<double> forces = robot_.footNormalForces();
      if (!observe(step, t, s, tau, forces)) return;
      if (t > options_.time_limit)
        return stop("time_limit", fmt::format("no end after {} s", options_.time_limit));
      if (options_.contact.integrator == "RK4")
        mj_RungeKutta(m, d, 4);
      else
        mj_Euler(m, d);
    }
  }

 private:
  void stop(const char* status, std::string message) {
    out_.status = status;
    out_.message = std::move(message);
  }

  void record(double t, const sim::State& s, const ActuatorVector<double>& tau,
              const std::vector<double>& forces) {
    out_.history.push_back(
        {t, phase_, s.q, s.qd, tau, forces, robot_.comPosition(), robot_.comVelocity()});
  }

  /// Energy, force, slip and penetration of this step.
  void account(const sim::State& s, const ActuatorVector<double>& tau,
               const std::vector<double>& forces) {
    const double dt = options_.contact.timestep;
    double power = 0.0;
    for (std::size_t a = 0; a < theta_index_.size(); ++a)
      power += std::abs(tau[static_cast<int>(a)] * s.qd[theta_index_[a]]);
    out_.energy += power * dt;
    if (out_.jumps_completed == 0 && !flight_) stance_energy_ += power * dt;
    double total = 0.0;
    const std::vector<Vec2<double>> feet = robot_.footPositions();
    for (std::size_t f = 0; f < forces.size(); ++f) {
      total += forces[f];
      if (forces[f] <= 0) {
        anchor_[f].reset();
        continue;
      }
      if (!anchor_[f]) anchor_[f] = feet[f];
      out_.max_slip = std::max(out_.max_slip, std::abs(tangent_.dot(feet[f] - *anchor_[f])));
    }
    out_.peak_normal_force = std::max(out_.peak_normal_force, total);
    out_.max_penetration = std::max(out_.max_penetration, robot_.maxPenetration());
  }

  /// Returns false when the run ends at this step.
  bool observe(long step, double t, const sim::State& s, const ActuatorVector<double>& tau,
               const std::vector<double>& forces) {
    account(s, tau, forces);
    const bool contact = std::any_of(forces.begin(), forces.end(), [](double f) { return f > 0; });
    const bool first_flight = flight_ && out_.jumps_completed == 0;
    if (step % record_every_ == 0 || (contact && flight_) || (!contact && !flight_))
      record(t, s, tau, forces);
    if (robot_.bodyHeight() <= 0) {
      stop("fall", fmt::format("the body point reached the ground at {:.4f} s", t));
      return false;
    }
    if (!flight_) {
      if (contact) {
        last_contact_ = t, contact_seen_ = true, take_off_state_ = s;
        energy_at_contact_ = stance_energy_;
      } else if (contact_seen_ && t - last_contact_ > kContactGap) {
        takeOff();
      } else if (!contact_seen_ && t - phase_start_ > 0.05) {
        stop("no_contact", "the feet did not touch the ground in the first 50 ms");
        return false;
      }
      if (flight_ || t - phase_start_ < 2.0) return true;
      stop("no_take_off",
           fmt::format("still in contact {:.1f} s into the stance", t - phase_start_));
      return false;
    }
    if (first_flight) {
      const int iz = model_.bodyIndex(BodyAxis::Z);
      out_.com_apex = std::max(out_.com_apex, robot_.comPosition().y());
      out_.body_apex = std::max(out_.body_apex, robot_.bodyHeight());
      const bool body_falls = iz < 0 || s.qd[iz] <= 0;
      if (options_.jumps == 1 && body_falls && robot_.comVelocity().y() <= 0) {
        record(t, s, tau, forces);
        return false;
      }
    }
    if (!contact) return true;
    ++out_.jumps_completed;
    out_.touchdown_times.push_back(t);
    if (out_.jumps_completed >= options_.jumps) {
      if (options_.jumps == 1) stop("touch_down", "a touch-down came before the apex");
      return false;
    }
    flight_ = false, ++phase_, phase_start_ = t, last_contact_ = t;
    return true;
  }

  void takeOff() {
    flight_ = true, ++phase_, phase_start_ = last_contact_;
    if (out_.jumps_completed > 0) return;
    out_.take_off_time = last_contact_;
    out_.stance_energy = energy_at_contact_;
    out_.ballistic_com_apex = sim::ballisticComApex(model_, take_off_state_);
    if (model_.bodyIndex(BodyAxis::Z) >= 0)
      out_.ballistic_body_apex = sim::ballisticBodyApex(model_, take_off_state_);
    out_.com_apex = -1e300, out_.body_apex = -1e300;
  }

  const Model& model_;
  Robot& robot_;
  const Controllers& controllers_;
  const ValidateOptions& options_;
  ValidationResult& out_;
  std::vector<int> theta_index_;
  std::vector<std::optional<Vec2<double>>> anchor_;
  Vec2<double> tangent_;
  int record_every_ = 1;
  bool flight_ = false, contact_seen_ = false;
  int phase_ = 0;
  double phase_start_ = 0.0, last_contact_ = kNaN, stance_energy_ = 0.0;
  double energy_at_contact_ = 0.0;  ///< stance_energy_ at the last step in contact
  sim::State take_off_state_;
};

}  // namespace

ValidationResult validate(const report::SolutionData& solution, const Model& model,
                          const ValidateOptions& options) {
  const PlanKnots plan = planKnots(solution, model);
  const double duration =
      std::isfinite(solution.T) ? solution.T : plan.time.back() - plan.time.front();
  MjcfOptions mjcf;
  mjcf.slope = options.slope;
  mjcf.mu = options.mu;
  mjcf.contact = options.contact;
  mjcf.posture = plan.q.col(0);
  Robot robot(model, mjcf);
  const Controllers laws = controllers(model, plan, duration, solution.gait_flight_time, options);
  ValidationResult out;
  out.engine = "MuJoCo " + engineVersion();
  out.options = options;
  out.coordinates = model.coordinateNames();
  for (int j : model.actuatedJoints()) out.actuators.push_back(model.joints[j].name);
  for (const auto& foot : model.feet) out.feet.push_back(foot.name);
  Replay replay(model, robot, laws, options, out);
  replay.run(sim::State{plan.q.col(0), plan.qd.col(0)});
  if (out.ok() && options.jumps == 1 && !std::isfinite(out.take_off_time))
    out.status = "no_take_off";
  return out;
}

}  // namespace jumpopt::mujoco
