# The paper's Sec. IV-C question asked directly: the most efficient jump height. Minimizes the
# cost of transport of eq. (29), η = Ẽ / ((M + 2m) g (h_max − z[1])), with h_max free, instead of
# sweeping the goal height (single_leg_min_energy.yaml) and reading off the minimum of η.
# With the calibrated guide friction d_f = 9.126 N η has an interior minimum; the solve lands on
# the sweep's parabola-refined minimum (η = 1.6651 at h = 0.505 m, README "Minimum energy").
# Without guide friction η falls toward the lowest hop, and the optimum is a 7 cm hop the
# simulator does not confirm (the body lands on the ground): use the sweep there.
robot: ../../robots/single_dof_leg.yaml
knots: 60
order: 5
transcription: acceleration
objective: {cost_of_transport: 1.0}
energy_model: mechanical
height_metric: body
feet:
  foot: {x: 0.0809, free: false}        # p [m], held
duration: {initial: 0.09, free: true, bounds: [0.03, 0.15]}   # T [s]
initial_body_height: {initial: 0.03, free: false}            # z[1] [m], held
seed_posture: {hip: -1.0, knee: 2.7}
guide_friction: 9.126                   # d_f [N], the calibrated value
solver: {tolerance: 1e-6}
