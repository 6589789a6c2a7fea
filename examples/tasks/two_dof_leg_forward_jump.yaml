# Issue 21: the two-DOF leg's longest forward jump that lands and comes to rest. Three phases: the
# push on the foot, a planned flight (the legs move under the motors' torques, their limits
# hold), and the landing stance, which starts with the plastic touch-down impact (eq. 35, its
# impulse inside the friction cone) and ends at rest (q' = 0). The objective is the body's x at
# the end; the tie-break keeps the flight's torques, which the distance hardly sees, from
# wandering.
# `jumpopt solve` solves it (trajopt::solveSequence) and checks the plan in the simulator, open
# loop and with joint tracking (trajopt::verifySequence). NOT CONFIRMED: the tracked foot leaves
# the ground at the touch-down instant (the plan lands on a nearly straight leg) and re-touches
# 0.13 s later with an impulse outside the cone (exit 3; bench/README.md, "The forward jump with
# the simulator's check"). With `final_stance: {static: true}` added (the last knot in
# equilibrium, not only at rest) it solves in 2535 iterations, lands on a bent knee 5.9 mm from
# the plan without the bounce, and the tracked foot slips 35 ms into the landing on its cone's
# edge; a wider friction margin with it stops at the iteration limit (bench/README.md, branch
# fwd5), so the example keeps the keys of its last measured table row. What the keys below do:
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
solver: {tolerance: 1e-6, max_iterations: 3000}
