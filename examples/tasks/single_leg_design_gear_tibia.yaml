# The single-DOF leg's highest jump with two design variables free: the gear ratio γ of the hip
# motor and the tibia's length, each within ±30 % of the robot file's (Table I: γ = 24,
# l = 0.2 m); the femur is held at the robot file's 0.2 m. The design study's acceptance map
# (docs/studies.md) solves single_leg_max_height.yaml at --knots 30 over a 15 × 15 grid of the
# same two parameters in the same bounds, and compares its best point with this solve.
robot: ../../robots/single_dof_leg.yaml
knots: 30            # N: as single_leg_design.yaml
order: 5             # S
transcription: acceleration
objective: {body_height: 1.0}
feet:
  foot: {x: 0.0775, free: true, bounds: [0.0, 0.3]}        # p [m]
duration: {initial: 0.09, free: true, bounds: [0.03, 0.2]}   # T [s]
initial_body_height: {initial: 0.03, free: true, bounds: [0.03, 0.35]}  # z[1] [m]
seed_posture: {hip: -1.0, knee: 2.7}
gear_ratio: {hip: {initial: 24, free: true, bounds: [16.8, 31.2]}}      # γ, ±30 %
link_lengths:
  tibia: {initial: 0.2, free: true, bounds: [0.14, 0.26]}               # [m], ±30 %
guide_friction: 0.0
