# Issue 21: the quadruped jumps onto a box 0.33 m high, 1.5 times its standing hip height
# (0.22 m), landing front feet first. Five phases: all four feet push, the rear pair pushes
# alone (the front pair lifts off), a planned flight, the front pair lands on the box, then the
# rear pair lands on it too and the robot comes to rest there. "Onto the box" is a landing
# target, not a distance: the body ends over the box's middle (x 0.75 m within 5 cm) and the
# objective is the least mechanical energy, so no objective presses against a bound (with
# `distance` the body crept past the box's far edge and IPOPT's dual infeasibility stalled,
# bench/README.md). The body starts centred between its feet (the crouch's target): free, the
# least-energy plan leaned back onto the rear feet and left the front pair with 2 N.
# The feet, the body and the joints clear the box's smooth profile at every knot
# (docs/method.md, "Terrain, keep-out boxes and landing targets").
# Solved by jumpopt::trajopt::SequenceProblem (bench/README.md, "Sequences on terrain").
robot: ../../robots/quadruped.yaml
terrain:
  steps: [{name: box, x: [0.45, 1.05], height: 0.33, mu: 0.8}]
# Stance bounds of a jump, not of a climb: with 0.4 s crouches and 0.3 s pushes the least-energy
# plan walked the body up slowly (0.1 s of flight) between knots 0.1 s apart. The crouch ends
# level (rotation 0): free, it pitched the body 53 deg nose-up on all four feet. Eight knots on
# the rear push: with five (44 ms apart) a rear foot slipped in the tracked push at 48 N.
# Fourteen on the flight (18 ms apart): the clearance rows hold at the knots only, and with five
# the tracked front a foot, swinging up, hit the box's riser 5 cm below its top between two
# knots. Ten on the front landing (22 ms apart): with five (50 ms) the plan's rear a foot crossed
# the riser's corner between two knots, 21 cm apart, and the tracked one hit the riser
# (bench/README.md, "The quadruped with the step's profile at the top").
phases:
  - {name: crouch, contacts: [front_a_foot, front_b_foot, rear_a_foot, rear_b_foot],
     duration: {min: 0.1, max: 0.25, initial: 0.15}, knots: 5, rotation: 0 deg}
  - {name: rear_push, contacts: [rear_a_foot, rear_b_foot],
     duration: {min: 0.05, max: 0.2, initial: 0.1}, knots: 8}
  - {name: flight, contacts: [], duration: {min: 0.15, max: 0.5, initial: 0.3}, knots: 14}
  - {name: front_land, contacts: [front_a_foot, front_b_foot], surface: box,
     duration: {min: 0.05, max: 0.2, initial: 0.1}, knots: 10}
  - {name: settle, contacts: [front_a_foot, front_b_foot, rear_a_foot, rear_b_foot], surface: box,
     duration: {min: 0.2, max: 0.5, initial: 0.3}, knots: 5}
landing_targets:
  - {point: body, at: crouch, x: -0.05, tolerance: 0.02}
  - {point: body, at: end, x: 0.75, tolerance: 0.05}
objective: {energy: 1.0}
# S = 3: eight motors on a body of three degrees of freedom leave the torque's distribution
# indeterminate, and higher orders let IPOPT creep along the flat directions
# (quadruped_vertical_flat.yaml).
order: 3
torque_regularization: 1e-4
# Each pair's feet 10 cm apart (with both at one point the pair's internal force is free): the
# a foot 10 cm in front of its hip, the b foot under it. With the b foot 5 cm behind the hip the
# b knee swung forward and down to the ground in the crouch (the simulator's collision). The
# start (feet and the crouch's body target) 5 cm further from the riser than at first: with the
# step's profile at its top at the riser (4.6 cm outside it) and the front a foot 15 cm from it,
# the tracked front pair lifted off late and hit the riser; from 20 cm the front pair clears it.
feet: {front_a_foot: {x: 0.25}, front_b_foot: {x: 0.15}, rear_a_foot: {x: -0.15},
       rear_b_foot: {x: -0.25}}
# The least body height 0.14 m (at every knot) keeps the folded knees off the ground too.
initial_body_height: {initial: 0.22, free: true, bounds: [0.14, 0.35]}
# Those feet at 0.22 m, the knees forward (inverse kinematics of a 0.2 + 0.2 m leg).
seed_posture: {z: 0.22, front_a_hip: 0.2218, front_a_knee: 1.8443, front_b_hip: 0.5825,
               front_b_knee: 1.9766, rear_a_hip: 0.2218, rear_a_knee: 1.8443, rear_b_hip: 0.5825,
               rear_b_knee: 1.9766}
# The plan's cone μ (1 − 0.35) and every stance foot carrying 3 N except at its lift-off knot
# (`min_normal_force`, branch flip): room for the tracking controller's corrections. With the
# margin 0.2 a front foot slipped 61 ms into the tracked crouch at 3.7 N.
ground: {mu: 0.8, friction_margin: 0.35, min_normal_force: 3.0}
# The torque continuous across each boundary: the crouch's last torque is the rear push's first.
# With a step there (the rear b foot's force 59.7 N at the crouch's last knot, 3 N at the push's
# first) the tracked rear b foot left its cone the instant the front pair lifted off, 1 ms late.
continuous_torque: true
# The monotone barrier: with mu_strategy adaptive IPOPT's barrier fell to 1e-11 within 40
# iterations, the dual infeasibility at 1e12 (bench/README.md, "Sequences on terrain").
solver: {tolerance: 1e-6, max_iterations: 3000, mu_strategy: monotone}
