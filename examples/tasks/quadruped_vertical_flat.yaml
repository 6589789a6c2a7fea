# A vertical maximum-height jump of the quadruped with every foot in stance: the same NLP as the
# paper's single leg, from this file alone (issue: the method is generic). CoM apex, eq. (10);
# friction cone mu = 0.8 (eq. 20) on flat ground.
#
# Each pair's feet stand 16 cm apart, one in front of its hip and one behind (with both at one
# point the pair's internal force is free and the open-loop simulation diverges). Eight motors
# hold a body with three degrees of freedom: the torque's distribution is five-fold
# indeterminate, and with order-5 torque polynomials IPOPT creeps along the near-flat
# directions for thousands of iterations; order 3 pins them (README.md, "Other robots").
# Hermite-Simpson at N = 30 is confirmed by the simulation to 0.001 % (the trapezoid at N = 60:
# 0.2 %).
robot: ../../robots/quadruped.yaml
knots: 30
scheme: hermite_simpson
order: 3
objective: {com_height: 1.0}
height_metric: com
duration: {initial: 0.09, free: true, bounds: [0.03, 0.2]}
initial_body_height: {initial: 0.1, free: true, bounds: [0.05, 0.35]}
seed_posture: {z: 0.1, front_a_hip: -1.0, front_a_knee: 2.7, front_b_hip: 1.0, front_b_knee: 1.5, rear_a_hip: -1.0, rear_a_knee: 2.7, rear_b_hip: 1.0, rear_b_knee: 1.5}
feet: {front_a_foot: {x: 0.28}, front_b_foot: {x: 0.12}, rear_a_foot: {x: -0.12}, rear_b_foot: {x: -0.28}}
ground: {slope: 0 deg, mu: 0.8}
# IPOPT's adaptive barrier: 84 to 47 iterations, the same optimum; it pays on the biped and
# the quadruped only (bench/README.md, "Solver settings").
solver: {mu_strategy: adaptive}
