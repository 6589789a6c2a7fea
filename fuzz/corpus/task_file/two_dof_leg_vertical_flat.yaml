# A vertical maximum-height jump of the two-dof-leg with every foot in stance: the same NLP as the
# paper's single leg, from this file alone (issue: the method is generic). CoM apex, eq. (10);
# friction cone mu = 0.8 (eq. 20) on flat ground.
# Hermite-Simpson at N = 30 is confirmed by the simulation to 0.001 % (the trapezoid at N = 15:
# 2.3 % below the simulation). Its knee still brakes at take-off, near its no-load speed: the
# simulated motors brake up to their current limit there (the robot file's default `braking`).
robot: ../../robots/two_dof_leg.yaml
knots: 30
scheme: hermite_simpson
order: 5
objective: {com_height: 1.0}
height_metric: com
duration: {initial: 0.09, free: true, bounds: [0.03, 0.2]}
initial_body_height: {initial: 0.1, free: true, bounds: [0.05, 0.35]}
seed_posture: {z: 0.1, hip: -1.0, knee: 2.7}
ground: {slope: 0 deg, mu: 0.8}
