# The single-DOF leg's highest jump (single_leg_max_height.yaml) with the design free as well:
# the gear ratio γ of the hip motor and the lengths of the femur and the tibia, each within
# ±30 % of the robot file's (Table I: γ = 24, l = 0.2 m). A length change scales the link
# geometrically (task_file.hpp): CoM and the attached joint or foot move with it, the mass stays,
# the inertia about the CoM scales with the square. `jumpopt solve` writes the optimized robot to
# OUTDIR/robot.yaml, so that `jumpopt simulate` can run it.
robot: ../../robots/single_dof_leg.yaml
knots: 30            # N: the regression's N for the fixed design (prediction within 1 %)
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
  femur: {initial: 0.2, free: true, bounds: [0.14, 0.26]}               # [m], ±30 %
  tibia: {initial: 0.2, free: true, bounds: [0.14, 0.26]}
guide_friction: 0.0
# IPOPT's adaptive barrier: 19 iterations instead of 46, the same optimum (bench/README.md,
# "Solver settings").
solver: {mu_strategy: adaptive}
