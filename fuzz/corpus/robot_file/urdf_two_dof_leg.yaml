# Imported by jumpopt model import from robots/urdf/two_dof_leg.urdf
# coordinates from the URDF:
#   x: the root link 'body' horizontal position (free)
#   z: the root link 'body' height (free)
#   alpha: the root link 'body' pitch about the plane's normal (fixed at 0)
#   hip: revolute joint 'hip' moving link 'thigh'
#   knee: revolute joint 'knee' moving link 'shank'
# merged:
#   link 'foot' into 'shank' (fixed joint 'ankle')
# locked: none
# dropped:
#   joint 'hip': 0.04 m out of the plane (along the normal; no effect on planar motion)
#   every link's inertia about the in-plane axes and its visual and collision geometry (planar motion rotates about the normal only)
# assumed:
#   link lengths: the distance to the farthest child joint or foot
name: two_dof_leg
gravity: 9.81
body:
  name: body
  mass: 0.88
  inertia: 0.002
  com: [0, 0]
  coordinates:
    x: {mode: free, friction: 0}
    z: {mode: free, friction: 0}
    alpha: {mode: fixed, value: 0}
joints:
  - name: hip
    parent: body
    position: [0, 0]
    limits: [-3.141592653589793, 1.5707963267948966]
    motor: {gear_ratio: 24, tau_max: 0.42, omega_c: 1755, omega_max: 1910}
    link: {name: thigh, mass: 0.085, length: 0.2, com: [0, -0.1], inertia: 0.00043}
  - name: knee
    parent: thigh
    position: [0, -0.2]
    limits: [0, 3.141592653589793]
    motor: {gear_ratio: 24, tau_max: 0.42, omega_c: 1755, omega_max: 1910}
    link: {name: shank, mass: 0.085, length: 0.2, com: [0, -0.1], inertia: 0.00043}
feet:
  - name: foot
    link: shank
    position: [0, -0.2]
