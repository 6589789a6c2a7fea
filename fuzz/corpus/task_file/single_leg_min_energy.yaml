# The paper's Sec. IV-C: the single-DOF leg's least-energy jump to a given height. The foot
# position p = 8.09 cm and the crouch z[1] = 3.00 cm are held (the paper's Fig. 8 values), the
# stance duration T is free, and the objective is the actuator energy of eq. (13),
# Ẽ = ∫ |τ θ̇| dt on the knots (the default `mechanical` model is its exact smooth form; `paper`
# is eq. 13 as written, `electrical` adds the copper loss and needs the motor's constants).
# goal_height fixes h_max = h (eq. 11, the body's ballistic apex). Sweep h for Fig. 8 and the
# cost of transport η = Ẽ / ((M + 2m) g (h − z[1])) of eq. (29):
#   jumpopt sweep examples/tasks/single_leg_min_energy.yaml --vary goal_height=0.30:1.05:0.025
robot: ../../robots/single_dof_leg.yaml
knots: 60   # N = 30 lets the optimizer hide power between knots at low h (T pressed to its bound,
            # simulated energy up to 1.6 % above the NLP's); at N = 60 every point of the sweep is
            # within 0.06 % of the simulation (README, "Minimum energy")
order: 5
transcription: acceleration
objective: {energy: 1.0}
energy_model: mechanical
# torque_regularization: 1e-6   # a tie-break ε Σ c² on the torque coefficients: the sweep at d_f = 0
#                               # 2.5x as fast, but energies up to 0.33 % higher at d_f = 9.126 N
#                               # (README, "Minimum energy"); off: the paper's objective exactly
goal_height: 0.8                        # h [m]
feet:
  foot: {x: 0.0809, free: false}        # p [m], held
duration: {initial: 0.09, free: true, bounds: [0.03, 0.15]}   # T [s]: a push, not a slow lift (see the README)
initial_body_height: {initial: 0.03, free: false}            # z[1] [m], held
seed_posture: {hip: -1.0, knee: 2.7}
guide_friction: 0.0                     # d_f [N]; --friction 9.126 for the calibrated value
solver: {tolerance: 1e-6}              # the energy valley is flat (1e-8: 52 iterations at h = 0.8 m)
