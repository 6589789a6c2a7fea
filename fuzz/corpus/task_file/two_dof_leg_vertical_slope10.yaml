# A vertical maximum-height jump of the two-dof-leg with every foot in stance: the same NLP as the
# paper's single leg, from this file alone (issue: the method is generic). CoM apex, eq. (10);
# friction cone mu = 0.8 (eq. 20) on a 10 degree slope.
# Hermite-Simpson at N = 30 is confirmed by the simulation to 0.001 %; with the trapezoid at
# N = 15 the foot leaves the cone at 4.9 N while unloading (N = 60 is confirmed, 0.13 %).
robot: ../../robots/two_dof_leg.yaml
knots: 30
scheme: hermite_simpson
order: 5
objective: {com_height: 1.0}
height_metric: com
duration: {initial: 0.09, free: true, bounds: [0.03, 0.2]}
initial_body_height: {initial: 0.1, free: true, bounds: [0.05, 0.35]}
seed_posture: {z: 0.1, hip: -1.0, knee: 2.7}
ground: {slope: 10 deg, mu: 0.8}
