# Issue 21: the biped's backflip from flat ground, landing on its feet. Three phases: the push on
# both feet, a planned flight in which the body's pitch turns by -360 deg between lift-off and
# touch-down (the phase's rotation, a row of the NLP), and the landing stance, which starts with
# the plastic touch-down impact (eq. 35) and ends at rest. The objective is the energy (eq. 13
# over all phases): the rotation goal is what makes it jump. docs/method.md, "Contact
# sequences", says how it solves and what the simulator finds.
#
# The push and the landing stance each turn the body by 0 deg: without them the least-energy plan
# pitches the body on the ground too (-42 deg in the push, -49 deg in the landing: -451 deg in
# all) and ends standing on its feet with the body vertical. With them it starts level and ends
# level, a whole turn later. 8 knots per phase (12 on the push, below) and push and landing
# stances of at least 0.12 s and 0.3 s (at 0.05 s and 0.1 s the optimum sat on both bounds, 528
# iterations).
#
# For the simulator's tracking run (not yet confirmed: docs/method.md, "Contact sequences"): each
# stance foot carries at least 6 N at every stance knot but its lift-off knot
# (ground.min_normal_force; the tracking run slipped at t = 5 ms where the plan loaded a foot with
# 3-8 N), the plan's cone is mu (1 - 0.4) = 0.48 (room for the tracking's corrections), the
# push's last loaded knot within mu (1 - 0.95) (the feet unload nearly vertically: with 0.8 the
# rear foot slipped there at 3 N), 12 push knots (with 8 the tracking slipped mid-push), and the
# torque continuous across lift-off and touch-down (with a step, the front foot, still down when
# the flight's torque began, was pressed into the ground and slipped). The neighbours of these
# values (bench/README.md, "The backflip") slip in the push or at lift-off.
#
# The joints above the ground (ground.joint_clearance: 0.03; the plan on flat ground otherwise
# stood the right knee 13 cm below it through the push), without the flight's boundary foot
# clearance rows (flight_boundary_clearance: false: with them every such variant stalled), and
# the start of the biped over the keep-out box (feet +-5 cm, body 0.22 m: both knees can then be
# above the ground with the feet under the hips).
#
# The simulator's tracking run follows the quintic joint reference through the knots'
# accelerations (verification.quintic_reference; with the cubic one the right foot lifts off
# 21 ms before the plan and touches down again with an impulse outside its cone).
#
# Not confirmed yet (docs/method.md, "Contact sequences", "Stance tracking"): the tracking run
# flies the turn and lands 4.7 mm and 8.5 mm from the plan's points, 2.4 deg of pitch off, but
# the left foot leaves its cone 0.16 s into the hold after the plan's end: the plan lands both
# feet on one point with the legs alike, a stance that pivots as one rigid body on that point,
# which joint tracking cannot see or balance. Landing targets that hold the feet apart move the
# optimum to other plans whose tracking run slips in the landing stance or lands off
# (bench/README.md, "The backflip with the quintic reference (issue 21, flip5)").
robot: ../../robots/biped.yaml
phases:
  - {name: push, contacts: [left_foot, right_foot], duration: {min: 0.12, max: 0.4, initial: 0.2},
     knots: 12, rotation: 0 deg}
  - {name: flight, contacts: [], duration: {min: 0.2, max: 0.8, initial: 0.45}, knots: 8,
     rotation: -360 deg}
  - {name: land, contacts: [left_foot, right_foot], duration: {min: 0.3, max: 0.6, initial: 0.4},
     knots: 8, rotation: 0 deg}
objective: {energy: 1.0}
order: 5
torque_regularization: 1e-4
feet: {left_foot: {x: 0.05}, right_foot: {x: -0.05}}
initial_body_height: {initial: 0.22, free: true, bounds: [0.05, 0.35]}
seed_posture: {z: 0.1, left_hip: -1.0, left_knee: 2.7, right_hip: 1.0, right_knee: 1.5}
ground: {slope: 0 deg, mu: 0.8, friction_margin: 0.4, lift_off_friction_margin: 0.95,
         min_normal_force: 6, joint_clearance: 0.03}
flight_boundary_clearance: false
continuous_torque: true
solver: {mu_strategy: adaptive, tolerance: 1e-6, max_iterations: 3000}
verification: {quintic_reference: true}
