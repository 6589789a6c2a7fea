// Loads a robot file through the installed jumpopt and prints its number of degrees of freedom
// ("dof N"), then one line per linked component. Exit code 1 on invalid input, 2 on bad usage.

#include <exception>
#include <iostream>

#include "jumpopt/io/robot_file.hpp"
#include "jumpopt/model/dynamics.hpp"
#ifdef JUMPOPT_CONSUMER_WITH_IPOPT
#include "jumpopt/solve/ipopt_solver.hpp"
#endif

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: jumpopt_consumer ROBOT.yaml\n";
    return 2;
  }
  try {
    const jumpopt::Model model = jumpopt::loadRobotFile(argv[1]);
    std::cout << "dof " << model.dof() << "\n";
    // Uses the dynamics as well, so that the instantiations in the library are linked.
    const jumpopt::DofVector<double> zero = jumpopt::DofVector<double>::Zero(model.dof());
    const auto kin = jumpopt::forwardKinematics(model, zero, zero);
    std::cout << "mass matrix " << jumpopt::massMatrix(model, kin).rows() << "x"
              << jumpopt::massMatrix(model, kin).cols() << "\n";
#ifdef JUMPOPT_CONSUMER_WITH_IPOPT
    const jumpopt::IpoptSolver solver;
    std::cout << "ipopt adapter linked (tolerance " << solver.options().tolerance << ")\n";
#endif
  } catch (const std::exception& e) {
    std::cerr << "jumpopt_consumer: error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
