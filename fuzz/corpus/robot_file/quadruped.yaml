# A simplified planar quadruped (the paper's Fig. 1, right): a floating body that may pitch, with
# four legs, each the paper's two-DOF leg (Table I links, both joints actuated by the Table I
# motor). The paper gives no numbers for this robot: every dimension below is an assumption.
#
# Generalized coordinates q = [x, z, alpha, front_a_hip, front_a_knee, front_b_hip, front_b_knee,
# rear_a_hip, rear_a_knee, rear_b_hip, rear_b_knee]: 3 + 8 = 11.
# In the sagittal plane the two front legs (a and b, e.g. left and right) share the front hip axis
# and overlap, as do the two rear legs. Angles: a hip angle near 90 deg points a leg straight down
# (a positive angle turns a link's x axis toward -z).
name: quadruped
gravity: 9.81
body:
  name: body
  # Assumption: a 0.5 m (along x) x 0.1 m box of 3 kg,
  # I = m (a^2 + b^2) / 12 = 3 (0.25 + 0.01) / 12.
  mass: 3.0
  inertia: 0.065
  com: [0, 0]                # assumption: the centre of mass midway between the hips
  coordinates:
    x: {mode: free}
    z: {mode: free}
    alpha: {mode: free}
joints:
  # Assumption: front hips at +0.2 m and rear hips at -0.2 m along the body x axis, on the body
  # axis. Limits as for the paper's leg (see single_dof_leg.yaml); assumption: all four knees bend
  # the same way (theta_2 in [0, 180] deg, the knee on the +x side of a vertical leg).
  - name: front_a_hip
    parent: body
    position: [0.2, 0]
    limits: [-90 deg, 180 deg]
    motor: {gear_ratio: 24, tau_max: 0.42, omega_c: 1755, omega_max: 1910}
    link: {name: front_a_femur, mass: 0.085, length: 0.2, com: [0.1, 0], inertia: 4.3e-4}
  - name: front_a_knee
    parent: front_a_femur
    limits: [0 deg, 180 deg]
    motor: {gear_ratio: 24, tau_max: 0.42, omega_c: 1755, omega_max: 1910}
    link: {name: front_a_tibia, mass: 0.085, length: 0.2, com: [0.1, 0], inertia: 4.3e-4}
  - name: front_b_hip
    parent: body
    position: [0.2, 0]
    limits: [-90 deg, 180 deg]
    motor: {gear_ratio: 24, tau_max: 0.42, omega_c: 1755, omega_max: 1910}
    link: {name: front_b_femur, mass: 0.085, length: 0.2, com: [0.1, 0], inertia: 4.3e-4}
  - name: front_b_knee
    parent: front_b_femur
    limits: [0 deg, 180 deg]
    motor: {gear_ratio: 24, tau_max: 0.42, omega_c: 1755, omega_max: 1910}
    link: {name: front_b_tibia, mass: 0.085, length: 0.2, com: [0.1, 0], inertia: 4.3e-4}
  - name: rear_a_hip
    parent: body
    position: [-0.2, 0]
    limits: [-90 deg, 180 deg]
    motor: {gear_ratio: 24, tau_max: 0.42, omega_c: 1755, omega_max: 1910}
    link: {name: rear_a_femur, mass: 0.085, length: 0.2, com: [0.1, 0], inertia: 4.3e-4}
  - name: rear_a_knee
    parent: rear_a_femur
    limits: [0 deg, 180 deg]
    motor: {gear_ratio: 24, tau_max: 0.42, omega_c: 1755, omega_max: 1910}
    link: {name: rear_a_tibia, mass: 0.085, length: 0.2, com: [0.1, 0], inertia: 4.3e-4}
  - name: rear_b_hip
    parent: body
    position: [-0.2, 0]
    limits: [-90 deg, 180 deg]
    motor: {gear_ratio: 24, tau_max: 0.42, omega_c: 1755, omega_max: 1910}
    link: {name: rear_b_femur, mass: 0.085, length: 0.2, com: [0.1, 0], inertia: 4.3e-4}
  - name: rear_b_knee
    parent: rear_b_femur
    limits: [0 deg, 180 deg]
    motor: {gear_ratio: 24, tau_max: 0.42, omega_c: 1755, omega_max: 1910}
    link: {name: rear_b_tibia, mass: 0.085, length: 0.2, com: [0.1, 0], inertia: 4.3e-4}
# Knees at the femurs' ends, feet at the tibias' ends (the defaults).
feet:
  - {name: front_a_foot, link: front_a_tibia}
  - {name: front_b_foot, link: front_b_tibia}
  - {name: rear_a_foot, link: rear_a_tibia}
  - {name: rear_b_foot, link: rear_b_tibia}
