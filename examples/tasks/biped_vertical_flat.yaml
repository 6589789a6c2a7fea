# A vertical maximum-height jump of the biped with every foot in stance: the same NLP as the
# paper's single leg, from this file alone (issue: the method is generic). CoM apex, eq. (10);
# friction cone mu = 0.8 (eq. 20) on flat ground.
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
initial_body_height: {initial: 0.1, free: true, bounds: [0.05, 0.35]}
seed_posture: {z: 0.1, left_hip: -1.0, left_knee: 2.7, right_hip: 1.0, right_knee: 1.5}
feet: {left_foot: {x: 0.08}, right_foot: {x: -0.08}}
ground: {slope: 0 deg, mu: 0.8}
# IPOPT's adaptive barrier: 71 to 43 iterations, the same optimum; it pays on the biped and
# the quadruped only (bench/README.md, "Solver settings").
solver: {mu_strategy: adaptive}
