# The paper's Sec. IV-B: the single-DOF leg's highest jump (eq. 26, as NOTES.md reconstructs it).
# Objective eq. (11): the body's ballistic apex z + ż²/(2 g_eff) at take-off. Decision
# variables: the states at the knots, τ as a polynomial of order S in t/T, the foot position p
# and the stance duration T. The leg starts at rest with z[1] >= 3 cm.
robot: ../../robots/single_dof_leg.yaml
knots: 15            # N (the paper's); N = 60 brings the prediction within 0.2 % of simulation
order: 5             # S
transcription: acceleration
objective: {body_height: 1.0}
feet:
  foot: {x: 0.0775, free: true, bounds: [0.0, 0.3]}        # p [m]
duration: {initial: 0.09, free: true, bounds: [0.03, 0.2]}   # T [s]
initial_body_height: {initial: 0.03, free: true, bounds: [0.03, 0.35]}  # z[1] [m]
seed_posture: {hip: -1.0, knee: 2.7}   # the knee-up branch of the inverse kinematics
guide_friction: 0.0                    # d_f [N]; see single_leg_max_height_friction.yaml
# The default guess (a simulated maximum-torque push) is already close to the optimum: starting
# IPOPT's barrier at 1e-3 instead of 0.1 keeps it there (9 iterations instead of 14 at N = 15,
# 11 instead of 40 at N = 60, same optimum; bench/README.md).
solver: {mu_init: 1e-3}
