# The two-DOF leg's highest vertical jump (two_dof_leg_vertical_flat.yaml), on the robot imported
# from a URDF: robots/urdf/two_dof_leg.yaml is
#   jumpopt model import robots/urdf/two_dof_leg.urdf --fix alpha --foot foot=foot \
#     --gear-ratio 24 --corner-speed 1755 -o robots/urdf/two_dof_leg.yaml
# (docs/urdf.md). The URDF's leg hangs straight down at zero angles, so its hip angle is the
# robot file's minus 90 deg: the seed posture's hip -1.0 rad there is -1.0 - pi/2 here.
robot: ../../robots/urdf/two_dof_leg.yaml
knots: 30
scheme: hermite_simpson
order: 5
objective: {com_height: 1.0}
height_metric: com
duration: {initial: 0.09, free: true, bounds: [0.03, 0.2]}
initial_body_height: {initial: 0.1, free: true, bounds: [0.05, 0.35]}
seed_posture: {z: 0.1, hip: -2.5707963267948966, knee: 2.7}
ground: {slope: 0 deg, mu: 0.8}
