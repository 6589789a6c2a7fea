#pragma once
// The paper's two legs built through the C++ API (independently of the YAML files), with the
// parameters of Table I. Used by the dynamics tests and benchmarks.

#include "jumpopt/model/model.hpp"

namespace jumpopt::test {

struct LegParameters {
  double body_mass = 0.88;
  double link_mass = 0.085;
  double link_length = 0.2;
  double link_inertia = 4.3e-4;
};

inline Motor paperMotor() { return Motor{24.0, 0.42, 1755.0, 1910.0}; }

/// Hip at the body origin, knee at the femur's end, foot at the tibia's end; centres of mass at
/// mid-length. With `guided` the body is on the vertical guide of Sec. IV (x guided, passive knee,
/// foot on a rail holding x); otherwise it is the free two-DOF leg of Sec. V (both joints driven).
inline Model paperLeg(bool guided, const LegParameters& p = {}) {
  Model model;
  model.name = guided ? "single_dof_leg" : "two_dof_leg";
  model.body.mass = p.body_mass;
  model.body.coordinates[0] = {guided ? CoordinateMode::Guided : CoordinateMode::Free, 0.0, 0.0};
  model.body.coordinates[1] = {CoordinateMode::Free, 0.0, 0.0};
  model.body.coordinates[2] = {CoordinateMode::Fixed, 0.0, 0.0};
  auto link = [&](const char* name) {
    Link<double> l;
    l.name = name;
    l.mass = p.link_mass;
    l.length = p.link_length;
    l.com = Vec2<double>(p.link_length / 2, 0.0);
    l.inertia = p.link_inertia;
    return l;
  };
  Joint<double> hip;
  hip.name = "hip";
  hip.parent_frame = 0;
  hip.motor = paperMotor();
  hip.link = link("femur");
  Joint<double> knee;
  knee.name = "knee";
  knee.parent_frame = 1;
  knee.position = Vec2<double>(p.link_length, 0.0);
  if (!guided) knee.motor = paperMotor();
  knee.link = link("tibia");
  model.joints = {hip, knee};
  Foot<double> foot;
  foot.name = "foot";
  foot.frame = 2;
  foot.position = Vec2<double>(p.link_length, 0.0);
  if (guided) foot.rail = FootRail{BodyAxis::X, 0.0};
  model.feet = {foot};
  model.finalize();
  return model;
}

}  // namespace jumpopt::test
