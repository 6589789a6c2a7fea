# The paper's Sec. V: an energy-optimal periodic hopping gait of the two-DOF leg (both joints
# actuated, the body free in x and z). One cycle's stance, starting right after the touch-down
# impact; the flight is a projectile (eqs. 33-34), the touch-down a plastic impact (eq. 35), and
# the objective the cost of transport of eq. (38). v_d = -1 m/s, mu = 1, flat ground, N = 15, S = 5.
# The paper's gait also needs constraints it does not list (see the gait section): a least
# flight time and foot clearance, and a crouched touch-down posture, as in its Figs. 9-11.
robot: ../../robots/two_dof_leg.yaml
knots: 15
order: 5
objective: {cost_of_transport: 1.0}
gait:
  desired_velocity: -1.0        # v_d [m/s]
  min_flight_time: 0.1          # [s]
  min_foot_clearance: 0.03      # [m]
  touchdown_posture: {hip: [-60 deg, 30 deg], knee: [60 deg, 150 deg]}
feet:
  foot: {x: 0.0}
duration: {initial: 0.1, free: true, bounds: [0.03, 0.3]}
initial_body_height: {initial: 0.2, free: true, bounds: [0.05, 0.4]}
seed_posture: {z: 0.2, hip: -0.8, knee: 1.8}
ground: {slope: 0 deg, mu: 1.0}
solver: {tolerance: 1e-6}
