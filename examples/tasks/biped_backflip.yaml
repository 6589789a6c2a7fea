# Issue 21: the biped's backflip from flat ground, landing on its feet. Three phases: the push on
# both feet, a planned flight in which the body's pitch turns by -360 deg between lift-off and
# touch-down (the phase's rotation, a row of the NLP), and the landing stance, which starts with
# the plastic touch-down impact (eq. 35) and ends at rest. The objective is the energy (eq. 13
# over all phases): the rotation goal is what makes it jump. docs/method.md, "Contact
# sequences", says how it solves.
robot: ../../robots/biped.yaml
phases:
  - {name: push, contacts: [left_foot, right_foot], duration: {min: 0.05, max: 0.4, initial: 0.15},
     knots: 15}
  - {name: flight, contacts: [], duration: {min: 0.2, max: 0.8, initial: 0.45}, knots: 15,
     rotation: -360 deg}
  - {name: land, contacts: [left_foot, right_foot], duration: {min: 0.1, max: 0.5, initial: 0.25},
     knots: 15}
objective: {energy: 1.0}
order: 5
torque_regularization: 1e-4
feet: {left_foot: {x: 0.08}, right_foot: {x: -0.08}}
initial_body_height: {initial: 0.1, free: true, bounds: [0.05, 0.35]}
seed_posture: {z: 0.1, left_hip: -1.0, left_knee: 2.7, right_hip: 1.0, right_knee: 1.5}
ground: {slope: 0 deg, mu: 0.8}
solver: {mu_strategy: adaptive, tolerance: 1e-6, max_iterations: 3000}
