# Issue 21: the two-DOF leg's longest forward jump that lands and comes to rest. Three phases: the
# push on the foot, a planned flight (the legs move under the motors' torques, their limits
# hold), and the landing stance, which starts with the plastic touch-down impact (eq. 35, its
# impulse inside the friction cone) and ends at rest (q' = 0). The objective is the body's x at
# the end; the tie-break keeps the flight's torques, which the distance hardly sees, from
# wandering.
# `jumpopt solve` solves it (trajopt::solveSequence) and checks the plan in the simulator, open
# loop and with joint tracking (trajopt::verifySequence). CONFIRMED by the tracking run (branch
# cone6, bench/README.md "Tracking within the friction cone"): the plan lands on a bent knee
# 4.3 mm from its point and stays at rest through the hold. Two keys made it: the last knot in
# equilibrium (final_stance static: without it the plan lands on a nearly straight leg, its
# last torque pushes on, and the tracked foot bounces, or with the cone bound slips 41 ms into
# the hold), and the tracking's stance feedback kept within the foot's friction cone
# (verification.feedback_within_cone: without it the joint PD tips the landing foot's force out
# of its cone 35 ms into the landing and it slips). The open loop is not confirmed (its knee
# reaches the ground 55 ms into the landing). What the keys below do:
# the body point and the knee at least 1 cm above the ground at every knot (joint_clearance:
# without it the optimum sat the body on its 5 cm bound with the knee 122 mm below the ground,
# which the simulator now stops at t = 0);
# 20 knots on the 70-90 ms push, whose force the tracking's correction tilts; the push leaving
# the ground nearly vertically (lift_off_friction_margin: the last loaded knot's cone is
# mu (1 - 0.8)), so the lift-off is on time; the torque continuous across lift-off and
# touch-down, so a simulated event 0.1 ms off the plan's does not meet the other phase's torque;
# the landing foot arriving at least 5 cm/s down and sliding at most 10 cm/s (touch_down_speed,
# touch_down_tangential_speed: without them the optimum swings the leg into the ground at
# 40 rad/s and lets the impact stop it); 20 knots in the flight, where the leg swings through
# 3 rad; and a landing stance of 0.1-0.15 s, in which the distance cannot vault the body over the
# planted foot.
robot: ../../robots/two_dof_leg.yaml
phases:
  - {name: push, contacts: [foot], duration: {min: 0.05, max: 0.3, initial: 0.12}, knots: 20}
  - {name: flight, contacts: [], duration: {min: 0.05, max: 0.5, initial: 0.2}, knots: 20}
  - {name: land, contacts: [foot], duration: {min: 0.1, max: 0.15, initial: 0.12}, knots: 10}
objective: {distance: 1.0}
order: 5                        # S of each phase's torque polynomial
torque_regularization: 1e-4
continuous_torque: true
feet:
  foot: {x: 0.0}
initial_body_height: {initial: 0.2, free: true, bounds: [0.05, 0.4]}
seed_posture: {z: 0.2, hip: -0.8, knee: 1.8}
ground: {slope: 0 deg, mu: 1.0, friction_margin: 0.05, lift_off_friction_margin: 0.8,
         touch_down_speed: 0.05, touch_down_tangential_speed: 0.1, joint_clearance: 0.01}
final_stance: {static: true}   # the last knot in equilibrium: the hold keeps its torque
# The tracking run's stance feedback kept within the foot's friction cone, and its gains at
# bandwidth 8 (confirmed from 4.5 to 16; at the default 4 the hold ends at |q'| 0.069, above 0.05).
verification: {feedback_within_cone: true, tracking_bandwidth: 8}
solver: {tolerance: 1e-6, max_iterations: 3000}
