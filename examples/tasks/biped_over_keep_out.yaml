# Issue 21: the biped jumps over a keep-out box (a hurdle 12 cm high and 10 cm deep) and lands
# with its body at a target, 0.6 m ahead, then comes to rest. Three phases: the push on both
# feet, a planned flight, the landing stance. The body, both feet and all four joints stay out
# of the box at every knot (the smooth clearance of docs/method.md, "Terrain, keep-out boxes and
# landing targets"); the landing target holds the body's x at the end within 2 cm, and the
# distance objective presses it to the target's far edge.
# flight_boundary_clearance: false drops each foot's clearance row at the flight's first and
# last knots, where the push's and the touch-down's rows hold the foot on the ground: with them
# (main's default, which the forward jump needs) IPOPT stalls here with opposite multipliers of
# 1e5 (3000 iterations); without them it solves (491 iterations). The simulator with tracking
# then lands both feet in one impact and contradicts the plan at that instant: the right foot's
# force leaves the cone (bench/README.md, "The biped over the keep-out box").
#
# Changed from the first version (push >= 0.05 s, landing >= 0.1 s, the default friction margin
# 0.05), which solved too with that change but whose plan slipped in the simulator's push (a foot at 3 N): the
# push and landing stances last at least 0.12 s and 0.3 s, as the backflip's (both least
# durations were active), and the plan's cone is mu (1 - 0.25) = 0.6 on the simulator's 0.8.
# With these the tracking run lifts off and lands on time.
#
# Not confirmed (branch keep5, bench/README.md "The biped over the keep-out box (branch keep5)").
# This plan has no ground.joint_clearance: it lands both feet on one point and rests there, a
# stance that cannot balance, with both knees 1.2 mm inside the ground at its last knot (the
# tracking run slips at the touch-down before it gets there). Measured on copies of this file:
# the push slips whenever the plan puts its front foot on the cone (the distance optimum does),
# because the tracking's derived knee gains (kd 35 N m s/rad) move its force by several
# newtons; least energy with `rotation: 0 deg` on the flight passes the push and lands 5 mm
# from the plan, then slips at the impact of the legs' whip; feet landing apart solve only with
# a one-foot landing stance first (front foot, then both), whose energy optimum starts the push
# with no force on the feet and falls onto a knee at 35 ms.
robot: ../../robots/biped.yaml
terrain:
  keep_out: [{name: hurdle, x: [0.25, 0.35], z: [0.0, 0.12]}]
phases:
  - {name: push, contacts: [left_foot, right_foot], duration: {min: 0.12, max: 0.4, initial: 0.2},
     knots: 10}
  - {name: flight, contacts: [], duration: {min: 0.1, max: 0.6, initial: 0.3}, knots: 12}
  - {name: land, contacts: [left_foot, right_foot], duration: {min: 0.3, max: 0.6, initial: 0.4},
     knots: 10}
landing_targets:
  - {point: body, at: end, x: 0.6, tolerance: 0.02}
objective: {distance: 1.0}
order: 3
torque_regularization: 1e-4
# The feet 10 cm apart, one in front of the hips and one behind (biped_vertical_flat.yaml says
# why), the knees forward; the body starts level (initial_body_pitch's default).
feet: {left_foot: {x: 0.05}, right_foot: {x: -0.05}}
initial_body_height: {initial: 0.22, free: true, bounds: [0.1, 0.35]}
seed_posture: {z: 0.22, left_hip: 0.3758, left_knee: 1.9431, right_hip: 0.8227,
               right_knee: 1.9431}
ground: {mu: 0.8, friction_margin: 0.25}
solver: {tolerance: 1e-6, max_iterations: 3000, mu_strategy: adaptive}
flight_boundary_clearance: false
