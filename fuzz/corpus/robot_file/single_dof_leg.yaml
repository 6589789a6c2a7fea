# The single-DOF robotic leg of the paper, Sec. IV-A, Fig. 3 and Table I.
#
# The body slides on a vertical linear guide at x = x_o, the foot on a second vertical guide at
# horizontal position p. Only the femur (hip) joint is actuated; the tibia (knee) joint is passive.
# Generalized coordinates q = [x, z, hip, knee] = the paper's [x, z, theta_1, theta_2]; with the
# hip at the body origin and the knee at the femur's end, the foot is at
#   (x + l cos theta_1 + l cos(theta_1 + theta_2), z - l sin theta_1 - l sin(theta_1 + theta_2)),
# the paper's eq. (24) (a positive angle turns a link's x axis toward -z, i.e. downward).
# The stance constraint rows are [foot x, foot z, body x] (eq. 24), with d = [d_x, d_z, d_r].
name: single_dof_leg
gravity: 9.81
body:
  name: body
  mass: 0.88                 # M, Table I
  # The body cannot pitch (alpha fixed), so its inertia never enters the dynamics.
  inertia: 0.0
  com: [0, 0]                # assumption: the body's centre of mass at the hip axis
  coordinates:
    # The paper's x_o "is really arbitrary and is set to 0 for convenience". x stays in q (as in
    # the paper's q) and is held by the guide; its reaction is d_r.
    x: {mode: guided, value: 0.0}
    # Friction d_f of the body's vertical guide: constant, but its value is not given in the paper
    # (see shared/seed/NOTES.md). 0 here; a task file sets the calibrated value.
    z: {mode: free, friction: 0.0}
    # The paper's q has no alpha: the body does not pitch.
    alpha: {mode: fixed, value: 0.0}
joints:
  - name: hip                # theta_1, the femur joint, actuated by the only motor
    parent: body
    position: [0, 0]         # the hip axis at the body point (x, z), as eq. (24) implies
    # Limits (assumptions, the paper gives none): the knee stays in [0, 180] deg, which for a foot
    # ahead of the hip (p > 0, the paper's p = 8.09 cm) is the inverse-kinematics branch with the
    # knee above the ground (knee on the upper side of the hip-foot line). At the paper's start
    # posture (p = 8.09 cm, z[1] = 3 cm) this gives theta_1 = -57 deg, theta_2 = 155 deg; the
    # stretched leg at take-off has theta_1 near 80 deg, theta_2 near 0. The hip range
    # [-90, 180] deg contains all of these and lets the femur point anywhere below the horizontal
    # and up to vertical.
    limits: [-90 deg, 180 deg]
    motor:                   # Table I: a BLDC motor with a gearbox (Fig. 2 speed-torque curve)
      gear_ratio: 24         # gamma
      tau_max: 0.42          # [N m] motor stall torque: joint torque limit 24 * 0.42 = 10.08 N m
      omega_c: 1755          # [rad/s] motor cut-off speed: joint 73.1 rad/s
      omega_max: 1910        # [rad/s] motor no-load speed: joint 79.6 rad/s
    link:
      name: femur
      mass: 0.085            # m, Table I
      length: 0.2            # l, Table I
      # Assumption (the paper does not say): centre of mass at mid-length and J about it.
      com: [0.1, 0]
      inertia: 4.3e-4        # J, Table I
  - name: knee               # theta_2, the tibia joint, passive (no motor)
    parent: femur
    position: [0.2, 0]       # at the femur's end
    limits: [0 deg, 180 deg] # see the hip's comment: the knee-above-ground branch
    link:
      name: tibia
      mass: 0.085            # the femur and tibia share m, l and J (Sec. IV-A)
      length: 0.2
      com: [0.1, 0]          # assumption, as for the femur
      inertia: 4.3e-4
feet:
  - name: foot               # the point foot at the tibia's end
    link: tibia
    position: [0.2, 0]
    # The foot's own vertical guide at x = p: it holds the foot's x in flight. In stance the
    # ground contact holds both coordinates. Its friction is not given either (0).
    rail: {held: x, friction: 0.0}
