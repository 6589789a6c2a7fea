# Issue 21: the quadruped jumps onto a box 0.33 m high, 1.5 times its standing hip height
# (0.22 m), landing front feet first. Five phases: all four feet push, the rear pair pushes
# alone (the front pair lifts off), a planned flight, the front pair lands on the box, then the
# rear pair lands on it too and the robot comes to rest there. The objective is the body's x at
# the end, bounded by the box: every foot ends on its top within [0.45, 1.05].
# The feet, the body and the joints clear the box's smooth profile at every knot
# (docs/method.md, "Terrain, keep-out boxes and landing targets").
# Solved by jumpopt::trajopt::SequenceProblem (bench/README.md, "Sequences on terrain").
robot: ../../robots/quadruped.yaml
terrain:
  steps: [{name: box, x: [0.45, 1.05], height: 0.33, mu: 0.8}]
phases:
  - {name: crouch, contacts: [front_a_foot, front_b_foot, rear_a_foot, rear_b_foot],
     duration: {min: 0.05, max: 0.4, initial: 0.15}, knots: 5}
  - {name: rear_push, contacts: [rear_a_foot, rear_b_foot],
     duration: {min: 0.03, max: 0.3, initial: 0.1}, knots: 5}
  - {name: flight, contacts: [], duration: {min: 0.1, max: 0.6, initial: 0.3}, knots: 5}
  - {name: front_land, contacts: [front_a_foot, front_b_foot], surface: box,
     duration: {min: 0.03, max: 0.3, initial: 0.1}, knots: 5}
  - {name: settle, contacts: [front_a_foot, front_b_foot, rear_a_foot, rear_b_foot], surface: box,
     duration: {min: 0.1, max: 0.5, initial: 0.2}, knots: 5}
objective: {distance: 1.0}
# S = 3: eight motors on a body of three degrees of freedom leave the torque's distribution
# indeterminate, and higher orders let IPOPT creep along the flat directions
# (quadruped_vertical_flat.yaml).
order: 3
torque_regularization: 1e-4
# Each pair's feet 10 cm apart, one in front of its hip and one behind: with both at one point
# the pair's internal force is free.
feet: {front_a_foot: {x: 0.25}, front_b_foot: {x: 0.15}, rear_a_foot: {x: -0.15},
       rear_b_foot: {x: -0.25}}
initial_body_height: {initial: 0.22, free: true, bounds: [0.1, 0.35]}
# The legs under the hips at 0.22 m, the knees forward (inverse kinematics of a 0.2 + 0.2 m leg).
seed_posture: {z: 0.22, front_a_hip: 0.3758, front_a_knee: 1.9431, front_b_hip: 0.8227,
               front_b_knee: 1.9431, rear_a_hip: 0.3758, rear_a_knee: 1.9431, rear_b_hip: 0.8227,
               rear_b_knee: 1.9431}
ground: {mu: 0.8}
# Five knots a phase: about 1 s an iteration at load 10 on 2 cores. The monotone barrier: with
# mu_strategy adaptive IPOPT's barrier fell to 1e-11 within 40 iterations, with the dual
# infeasibility at 1e12 and its Hessian regularization at 1e14 (bench/README.md, "Sequences on
# terrain"); monotone reaches a primal infeasibility of 1e-8 in about 1600 iterations.
solver: {tolerance: 1e-6, max_iterations: 3000, mu_strategy: monotone}
