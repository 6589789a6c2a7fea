# A vertical maximum-height jump of the biped with every foot in stance: the same NLP as the
# paper's single leg, from this file alone (issue: the method is generic). CoM apex, eq. (10);
# friction cone mu = 0.8 (eq. 20) on a 10 degree slope.
#
# The feet stand 16 cm apart, one in front of the hips and one behind (the seed posture picks
# each leg's knee-forward branch): with both feet at one point the body's pitch is not held by
# the contacts and the legs' internal force is free, and the open-loop simulation slips. The
# body starts level (initial_body_pitch, by default the seed posture's alpha). Hermite-Simpson
# at N = 30 is confirmed by the simulation to 0.001 %; the trapezoid needs N = 60 (0.2 %), and at
# N = 15 its unloading tail leaves the friction cone (README.md, "Other robots").
robot: ../../robots/biped.yaml
knots: 30
scheme: hermite_simpson
order: 5
objective: {com_height: 1.0}
height_metric: com
duration: {initial: 0.09, free: true, bounds: [0.03, 0.2]}
initial_body_height: {initial: 0.25, free: true, bounds: [0.2, 0.35]}
seed_posture: {z: 0.25, left_hip: -1.0, left_knee: 2.7, right_hip: 1.0, right_knee: 1.5}
feet: {left_foot: {x: 0.08}, right_foot: {x: -0.08}}
# The knees above the ground and the body starting at least 20 cm up, as biped_vertical_flat.yaml
# says why (crouched to 5 cm the plan stood the right knee 149 mm inside the ground).
ground: {slope: 10 deg, mu: 0.8, joint_clearance: 0.01}
# IPOPT's adaptive barrier: 53 to 39 iterations, the same optimum; it pays on the biped and
# the quadruped only (bench/README.md, "Solver settings").
solver: {mu_strategy: adaptive}
