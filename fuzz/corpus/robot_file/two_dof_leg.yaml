# The two-DOF robotic leg of the paper, Sec. V-A: the leg of Sec. IV-A (Table I) without the two
# linear guides, both joints actuated by the same motor as the single-DOF leg's hip.
#
# Generalized coordinates q = [x, z, hip, knee] = the paper's [x, z, theta_1, theta_2], the foot
# at eq. (30): (x + l cos theta_1 + l cos(theta_1 + theta_2), z - l sin theta_1 - l sin(theta_1 +
# theta_2)). Stance constraint rows [foot x, foot z], d = [d_x, d_z].
name: two_dof_leg
gravity: 9.81
body:
  name: body
  mass: 0.88                 # M, Table I
  inertia: 0.0               # irrelevant: alpha is fixed
  com: [0, 0]                # assumption: at the hip axis
  coordinates:
    x: {mode: free}
    z: {mode: free}
    # Assumption: the paper's q = [x, z, theta_1, theta_2] has no alpha, so the body does not
    # pitch (as if carried by a boom or a planarizing mechanism that keeps it level).
    alpha: {mode: fixed, value: 0.0}
joints:
  - name: hip
    parent: body
    position: [0, 0]         # assumption: the hip axis at the body point (x, z)
    # Assumed limits, as for the single-DOF leg: the knee bends only one way (theta_2 in [0, 180]
    # deg, the knee on the +x side of a vertical leg, i.e. behind it when the robot hops toward
    # -x with the paper's v_d < 0).
    limits: [-90 deg, 180 deg]
    motor: {gear_ratio: 24, tau_max: 0.42, omega_c: 1755, omega_max: 1910}   # Table I
    link: {name: femur, mass: 0.085, length: 0.2, com: [0.1, 0], inertia: 4.3e-4}
  - name: knee
    parent: femur
    position: [0.2, 0]
    limits: [0 deg, 180 deg]
    # Sec. V-A: the knee is now actuated too. Assumption: by the same motor and gearbox.
    motor: {gear_ratio: 24, tau_max: 0.42, omega_c: 1755, omega_max: 1910}
    # Assumption (both links): centre of mass at mid-length, J about it.
    link: {name: tibia, mass: 0.085, length: 0.2, com: [0.1, 0], inertia: 4.3e-4}
feet:
  - name: foot
    link: tibia
    position: [0.2, 0]
