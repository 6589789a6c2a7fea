# A simplified planar biped (the paper's Fig. 1, middle): a floating body that may pitch, and two
# legs, each the paper's two-DOF leg (Table I links, both joints actuated by the Table I motor).
# The paper gives no numbers for this robot: every dimension below is an assumption.
#
# Generalized coordinates q = [x, z, alpha, left_hip, left_knee, right_hip, right_knee]: 3 + 4.
# In the sagittal plane the left and right legs overlap; they differ only in their joint angles.
# With the body level (alpha = 0), hip angle theta_1 and knee angle theta_2, each foot is at
# (x + l cos theta_1 + l cos(theta_1 + theta_2), z - l sin theta_1 - l sin(theta_1 + theta_2)):
# a hip angle near 90 deg points a leg straight down.
name: biped
gravity: 9.81
body:
  name: body
  # Assumption: a 0.3 m x 0.1 m box of 2 kg, I = m (a^2 + b^2) / 12 = 2 (0.09 + 0.01) / 12.
  mass: 2.0
  inertia: 0.0166667
  # Assumption: the body point (x, z) is the hip axis and the body's centre of mass lies on it.
  com: [0, 0]
  coordinates:
    x: {mode: free}
    z: {mode: free}
    alpha: {mode: free}      # the body pitches (Fig. 1)
joints:
  # Assumption: both hips at the body origin. Limits as for the paper's leg (see
  # single_dof_leg.yaml): the knees bend one way only, theta_2 in [0, 180] deg.
  - name: left_hip
    parent: body
    position: [0, 0]
    limits: [-90 deg, 180 deg]
    motor: {gear_ratio: 24, tau_max: 0.42, omega_c: 1755, omega_max: 1910}
    link: {name: left_femur, mass: 0.085, length: 0.2, com: [0.1, 0], inertia: 4.3e-4}
  - name: left_knee
    parent: left_femur
    limits: [0 deg, 180 deg]
    motor: {gear_ratio: 24, tau_max: 0.42, omega_c: 1755, omega_max: 1910}
    link: {name: left_tibia, mass: 0.085, length: 0.2, com: [0.1, 0], inertia: 4.3e-4}
  - name: right_hip
    parent: body
    position: [0, 0]
    limits: [-90 deg, 180 deg]
    motor: {gear_ratio: 24, tau_max: 0.42, omega_c: 1755, omega_max: 1910}
    link: {name: right_femur, mass: 0.085, length: 0.2, com: [0.1, 0], inertia: 4.3e-4}
  - name: right_knee
    parent: right_femur
    limits: [0 deg, 180 deg]
    motor: {gear_ratio: 24, tau_max: 0.42, omega_c: 1755, omega_max: 1910}
    link: {name: right_tibia, mass: 0.085, length: 0.2, com: [0.1, 0], inertia: 4.3e-4}
# The knees sit at the femurs' ends and the feet at the tibias' ends (the defaults).
feet:
  - {name: left_foot, link: left_tibia}
  - {name: right_foot, link: right_tibia}
