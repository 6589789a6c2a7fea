// The simulator tells its controllers which feet are down (Controller::contactTorque), as a
// robot's contact sensors tell its controller: the sets a controller sees are the phases'.

#include <gtest/gtest.h>

#include <vector>

#include "jumpopt/io/robot_file.hpp"
#include "jumpopt/sim/simulator.hpp"

namespace jumpopt::sim {
namespace {

/// Zero torque, recording each new set of feet it is told (a test's controller may allocate).
class ContactRecorder final : public Controller {
 public:
  explicit ContactRecorder(const Model& model) : off_(model) {}
  ActuatorVector<double> torque(double t, const State& s) const override {
    return off_.torque(t, s);
  }
  ActuatorVector<double> contactTorque(double t, const State& s, FootSet feet) const override {
    if (seen.empty() || !(seen.back() == feet)) seen.push_back(feet);
    return off_.torque(t, s);
  }
  std::string describe() const override { return "contact recorder"; }
  mutable std::vector<FootSet> seen;

 private:
  ZeroTorque off_;
};

TEST(FootSet, HoldsTheFeetItIsGiven) {
  const FootSet feet = FootSet::of(std::vector<int>{0, 3});
  EXPECT_TRUE(feet.contains(0));
  EXPECT_TRUE(feet.contains(3));
  EXPECT_FALSE(feet.contains(1));
  EXPECT_FALSE(feet.contains(-1));
  EXPECT_EQ(feet.bits(), 0b1001u);
  EXPECT_TRUE(FootSet().empty());
  EXPECT_EQ(feet, FootSet().insert(3).insert(0));
}

TEST(ControllerContacts, AControllerSeesTheFeetOfEachPhase) {
  // The biped dropped with both legs alike: both feet land at once (as in
  // Simulator.SymmetricBipedLandsOnBothFeetAtOnce), so the run goes from no foot down to both.
  const Model model = loadRobotFile(std::string(JUMPOPT_SOURCE_DIR) + "/robots/biped.yaml");
  State s{DofVector<double>::Zero(model.dof()), DofVector<double>::Zero(model.dof())};
  s.q << 0.0, 0.5, 0.0, 1.2, 0.6, 1.2, 0.6;
  SimulationOptions options;
  options.stop = StopAt::Time;
  options.end_time = 0.35;
  const ContactRecorder recorder(model);
  const SimulationResult result = simulate(model, s, {}, recorder, recorder, options);
  // Whatever ends the run (the unpowered legs fold), each phase's feet were the controller's.
  std::vector<FootSet> phases;
  for (const PhaseSummary& p : result.phases) {
    const FootSet feet = FootSet::of(p.stance_feet);
    if (phases.empty() || !(phases.back() == feet)) phases.push_back(feet);
  }
  ASSERT_GE(phases.size(), 2u) << result.message;
  EXPECT_TRUE(phases[0].empty());
  EXPECT_EQ(phases[1], FootSet().insert(0).insert(1));
  ASSERT_EQ(recorder.seen.size(), phases.size());
  for (std::size_t p = 0; p < phases.size(); ++p)
    EXPECT_EQ(recorder.seen[p].bits(), phases[p].bits()) << "phase " << p;
}

}  // namespace
}  // namespace jumpopt::sim
