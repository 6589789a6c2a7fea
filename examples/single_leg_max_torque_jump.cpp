// The paper's Sec. IV-B experiment through the library API: the single-DOF leg (Table I)
// crouched at p = 7.75 cm, z[1] = 3 cm, jumping with the maximum-torque strategy, simulated
// through take-off to the apex. The same numbers as `jumpopt simulate ... --until apex`.
//
//   build/examples/single_leg_max_torque_jump [robots/single_dof_leg.yaml]

#include <cstdio>
#include <exception>
#include <string>

#include "jumpopt/io/robot_file.hpp"
#include "jumpopt/sim/simulator.hpp"

int main(int argc, char** argv) {
  using namespace jumpopt;
  try {
    const std::string path = argc > 1 ? argv[1] : JUMPOPT_SOURCE_DIR "/robots/single_dof_leg.yaml";
    const Model model = loadRobotFile(path);

    // Body at z[1] = 3 cm on its guide, foot on the ground at p = 7.75 cm, knee up, at rest.
    sim::State start{DofVector<double>::Zero(model.dof()), DofVector<double>::Zero(model.dof())};
    start.q[model.bodyIndex(BodyAxis::Z)] = 0.03;
    start.q[model.joints[0].index] = -1.0;  // seeds the knee-up branch of the inverse kinematics
    start.q[model.joints[1].index] = 2.7;
    if (!sim::solveStancePosture(model, {0}, {Vec2<double>(0.0775, 0.0)}, start.q)) {
      std::fprintf(stderr, "no posture puts the foot at p = 7.75 cm\n");
      return 1;
    }

    const sim::MaxTorque push(model, sim::pushDirections(model, start, {0}));
    const sim::ZeroTorque motors_off(model);
    sim::SimulationOptions options;
    options.stop = sim::StopAt::Apex;
    const sim::SimulationResult result =
        sim::simulate(model, start, {0}, push, motors_off, options);
    if (!result.ok()) {
      std::fprintf(stderr, "simulation failed: %s\n", result.message.c_str());
      return 1;
    }
    const sim::PhaseSummary& stance = *result.firstStance();
    std::printf("take-off after %.1f ms at z = %.3f m, rising at %.3f m/s\n",
                1e3 * stance.duration(), stance.end.q[1], stance.end.qd[1]);
    std::printf("motor work in stance: %.2f J\n", stance.motor_net_work[0]);
    std::printf("apex: body %.4f m (eq. 11 predicts %.4f m), CoM %.4f m (eq. 10: %.4f m)\n",
                result.bodyApex(), sim::ballisticBodyApex(model, stance.end), result.comApex(),
                sim::ballisticComApex(model, stance.end));
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
}
