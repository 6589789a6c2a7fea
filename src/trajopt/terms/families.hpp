#pragma once
// The term families of a JumpProblem, in the order their rows are numbered (internal).
//
// A family is one file that defines its term classes (TermOf, term.hpp) and one function adding
// the terms and rows a task has of it (none if the task has no such rows). Adding a constraint
// means that file, its function's declaration below and its line in kTermFamilies.
#include "assembly.hpp"

namespace jumpopt::trajopt::detail {

void addDynamicsTerms(TermAssembly& assembly);              // dynamics.cpp
void addTrapezoidalDefectTerms(TermAssembly& assembly);     // trapezoidal_defects.cpp
void addHermiteSimpsonTerms(TermAssembly& assembly);        // hermite_simpson.cpp
void addTakeOffTerms(TermAssembly& assembly);               // take_off.cpp
void addMotorEnvelopeTerms(TermAssembly& assembly);         // motor_envelope.cpp
void addContactTerms(TermAssembly& assembly);               // contact.cpp
void addEnergyTerms(TermAssembly& assembly);                // energy.cpp
void addGaitTerms(TermAssembly& assembly);                  // gait.cpp
void addCostOfTransportTerms(TermAssembly& assembly);       // cost_of_transport.cpp
void addTorqueRegularizationTerms(TermAssembly& assembly);  // torque_regularization.cpp
void addJointClearanceTerms(TermAssembly& assembly);        // joint_clearance.cpp

struct TermFamily {
  const char* name;
  void (*add)(TermAssembly&);
};

/// The registration list: JumpProblem adds every family's terms in this order.
inline constexpr TermFamily kTermFamilies[] = {
    {"dynamics", addDynamicsTerms},
    {"trapezoidal defects", addTrapezoidalDefectTerms},
    {"hermite-simpson", addHermiteSimpsonTerms},
    {"take-off", addTakeOffTerms},
    {"motor envelope", addMotorEnvelopeTerms},
    {"contact", addContactTerms},
    {"energy", addEnergyTerms},
    {"gait", addGaitTerms},
    {"cost of transport", addCostOfTransportTerms},
    {"torque regularization", addTorqueRegularizationTerms},
    {"joint clearance", addJointClearanceTerms},
};

}  // namespace jumpopt::trajopt::detail
