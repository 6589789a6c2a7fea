# Issue 21: the two-DOF leg's longest forward jump that lands and comes to rest. Three phases: the
# push on the foot, a planned flight (the legs move under the motors' torques, their limits
# hold), and the landing stance, which starts with the plastic touch-down impact (eq. 35) and
# ends at rest (q' = 0). The objective is the body's x at the end; the tie-break keeps the
# flight's torques, which the distance hardly sees, from wandering.
# `jumpopt solve` solves it (trajopt::solveSequence; --knots 7 for a run of seconds) and writes
# sequence.json and the report; the simulator's check of sequences is not built yet.
robot: ../../robots/two_dof_leg.yaml
phases:
  - {name: push, contacts: [foot], duration: {min: 0.05, max: 0.3, initial: 0.12}, knots: 15}
  - {name: flight, contacts: [], duration: {min: 0.05, max: 0.5, initial: 0.2}, knots: 15}
  - {name: land, contacts: [foot], duration: {min: 0.1, max: 0.4, initial: 0.2}, knots: 15}
objective: {distance: 1.0}
order: 5                        # S of each phase's torque polynomial
torque_regularization: 1e-4
feet:
  foot: {x: 0.0}
initial_body_height: {initial: 0.2, free: true, bounds: [0.05, 0.4]}
seed_posture: {z: 0.2, hip: -0.8, knee: 1.8}
ground: {slope: 0 deg, mu: 1.0}
solver: {tolerance: 1e-6, max_iterations: 3000}
