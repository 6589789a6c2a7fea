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
# level, a whole turn later. Push and landing stances of at least 0.12 s and 0.3 s (at 0.05 s
# and 0.1 s the optimum sat on both bounds, 528 iterations), the flight at most 0.32 s (with
# 0.8 s the landing's feet arrived sliding).
#
# For the simulator's tracking run: each
# stance foot carries at least 6 N at every stance knot but its lift-off knot
# (ground.min_normal_force; the tracking run slipped at t = 5 ms where the plan loaded a foot with
# 3-8 N), the plan's cone is mu (1 - 0.4) = 0.48 (room for the tracking's corrections), the
# push's last loaded knot within mu (1 - 0.95) (the feet unload nearly vertically: with 0.8 the
# rear foot slipped there at 3 N), and the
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
# Confirmed by the simulator with tracking (docs/method.md, "Contact sequences"): the
# Hermite-Simpson scheme with 8/10/6 knots (the trapezoid's last flight interval, integrated
# alone, ended 840 mrad off its next knot; with ten flight knots under Hermite-Simpson all but
# the last end within 3.1 mrad, the last 29 mrad), each foot landing at its own target 10 cm
# apart (both feet on one point pivot: the standing robot then falls over it), the last knot at
# rest (final_stance.static: with the trapezoid that end is locally infeasible), and the
# tracking's stance feedback kept within the feet's cones with the quintic reference (with the
# cubic one the right foot re-touches just after lift-off). The plan is confirmed at tracking
# bandwidths 5, 6.5 and 7 to 128; below 5 a knee reaches the ground (bench/README.md,
# "Hermite-Simpson for sequences", flip8).
robot: ../../robots/biped.yaml
phases:
  - {name: push, contacts: [left_foot, right_foot], duration: {min: 0.12, max: 0.4, initial: 0.2},
     knots: 8, rotation: 0 deg}
  - {name: flight, contacts: [], duration: {min: 0.2, max: 0.32, initial: 0.28}, knots: 10,
     rotation: -360 deg}
  - {name: land, contacts: [left_foot, right_foot], duration: {min: 0.3, max: 0.6, initial: 0.4},
     knots: 6, rotation: 0 deg}
scheme: hermite_simpson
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
verification: {quintic_reference: true, feedback_within_cone: true, tracking_bandwidth: 16}
landing_targets:
  - {point: left_foot, at: land, x: -0.13, tolerance: 0.03}
  - {point: right_foot, at: land, x: -0.23, tolerance: 0.03}
final_stance: {static: true}
