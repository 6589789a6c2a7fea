"""jumpopt.Robot: the robot file's model and the C++ dynamics, checked against values computed
another way: the paper's closed forms (eqs. 24-25), the C++ energies the CLI's simulation
writes, finite differences and the Lagrangian's identities."""

import csv

import numpy
import pytest

import jumpopt
from conftest import ROBOTS, SINGLE_LEG, run_cli

L, M_BODY, M_LINK, J_LINK, G = 0.2, 0.88, 0.085, 4.3e-4, 9.81  # single_dof_leg.yaml, Table I


@pytest.fixture(scope="module")
def leg():
    return jumpopt.Robot.load(SINGLE_LEG)


def random_states(robot, count, seed=3):
    rng = numpy.random.default_rng(seed)
    return [(rng.uniform(-1.0, 1.0, robot.dof), rng.uniform(-2.0, 2.0, robot.dof))
            for _ in range(count)]


def paper_mass_matrix(q):
    """M(q) of the single-DOF leg from its links' centre-of-mass Jacobians written out by hand:
    q = (x, z, theta1, theta2), each link's CoM at l/2, the body's at the hip."""
    _, _, t1, t2 = q
    t12 = t1 + t2
    femur = numpy.array([[1, 0, -L / 2 * numpy.sin(t1), 0],
                         [0, 1, -L / 2 * numpy.cos(t1), 0]])
    tibia = numpy.array([[1, 0, -L * numpy.sin(t1) - L / 2 * numpy.sin(t12), -L / 2 * numpy.sin(t12)],
                         [0, 1, -L * numpy.cos(t1) - L / 2 * numpy.cos(t12), -L / 2 * numpy.cos(t12)]])
    body = numpy.array([[1, 0, 0, 0], [0, 1, 0, 0]])
    femur_angle = numpy.array([[0, 0, 1, 0]])
    tibia_angle = numpy.array([[0, 0, 1, 1]])
    return (M_BODY * body.T @ body + M_LINK * (femur.T @ femur + tibia.T @ tibia)
            + J_LINK * (femur_angle.T @ femur_angle + tibia_angle.T @ tibia_angle))


def test_robot_describes_its_coordinates_actuators_feet_and_motors(leg):
    assert leg.name == "single_dof_leg"
    assert leg.coordinates == ["x", "z", "hip", "knee"]
    assert leg.dof == 4
    assert leg.actuators == ["hip"]
    assert leg.feet == ["foot"]
    (motor,) = leg.motors
    assert motor["joint"] == "hip" and motor["gear_ratio"] == 24 and motor["tau_max"] == 0.42
    assert motor["joint_torque_limit"] == pytest.approx(24 * 0.42, rel=1e-15)
    assert leg.mass == pytest.approx(M_BODY + 2 * M_LINK, rel=1e-15)
    assert "single_dof_leg" in repr(leg)


def test_describe_is_the_cli_model_describe(leg):
    assert leg.describe().strip() in run_cli("model", "describe", SINGLE_LEG).stdout


def test_mass_matrix_equals_the_closed_form(leg):
    # Both are sums of a few products of sines and cosines of the same angles: they agree to
    # rounding (1e-15 relative of entries of order 1).
    for q, _ in random_states(leg, 20):
        numpy.testing.assert_allclose(leg.mass_matrix(q), paper_mass_matrix(q), rtol=0, atol=1e-14)


def test_mass_matrix_is_symmetric_positive_definite_for_every_robot():
    for name in ["single_dof_leg", "two_dof_leg", "biped", "quadruped"]:
        robot = jumpopt.Robot.load(ROBOTS / f"{name}.yaml")
        for q, _ in random_states(robot, 5):
            mass = robot.mass_matrix(q)
            assert mass.shape == (robot.dof, robot.dof)
            numpy.testing.assert_allclose(mass, mass.T, rtol=0, atol=1e-15)
            assert numpy.linalg.eigvalsh(mass).min() > 0, name


def test_foot_position_and_contact_jacobian_equal_paper_eq24(leg):
    for q, _ in random_states(leg, 20):
        x, z, t1, t2 = q
        t12 = t1 + t2
        foot = leg.forward_kinematics(q)["feet"]["foot"]
        numpy.testing.assert_allclose(
            foot, [x + L * numpy.cos(t1) + L * numpy.cos(t12), z - L * numpy.sin(t1) - L * numpy.sin(t12)],
            rtol=0, atol=1e-15)
        expected = numpy.array([
            [1, 0, -L * (numpy.sin(t1) + numpy.sin(t12)), -L * numpy.sin(t12)],
            [0, 1, -L * (numpy.cos(t1) + numpy.cos(t12)), -L * numpy.cos(t12)],
            [1, 0, 0, 0]])
        numpy.testing.assert_allclose(leg.contact_jacobian(q), expected, rtol=0, atol=1e-15)
    assert leg.constraint_rows() == ["foot.x", "foot.z", "body.x"]


def test_contact_jacobian_matches_finite_differences_for_the_quadruped():
    robot = jumpopt.Robot.load(ROBOTS / "quadruped.yaml")
    q, _ = random_states(robot, 1)[0]
    step = 1e-6
    numeric = []
    for i in range(robot.dof):
        dq = numpy.zeros(robot.dof)
        dq[i] = step
        plus, minus = robot.forward_kinematics(q + dq)["feet"], robot.forward_kinematics(q - dq)["feet"]
        numeric.append(numpy.concatenate([(plus[f] - minus[f]) / (2 * step) for f in robot.feet]))
    analytic = robot.contact_jacobian(q, feet=robot.feet)[: 2 * len(robot.feet)]
    # Central differences of step h: error h^2/6 |h'''| ~ 1e-13 for lengths of 0.2 m, plus
    # rounding 1e-16/h ~ 1e-10.
    numpy.testing.assert_allclose(analytic, numpy.array(numeric).T, rtol=0, atol=1e-8)


def test_gravity_forces_are_the_gradient_of_the_potential(leg):
    def potential(q):
        return leg.mass * leg.gravity * leg.forward_kinematics(q)["com"][1]

    for q, _ in random_states(leg, 5):
        gravity = leg.nonlinear_effects(q, numpy.zeros(leg.dof))
        step = 1e-6
        gradient = [(potential(q + step * e) - potential(q - step * e)) / (2 * step)
                    for e in numpy.eye(leg.dof)]
        # Potentials of ~10 J: rounding 1e-15 * 10 / 1e-6 = 1e-8, truncation ~1e-12.
        numpy.testing.assert_allclose(gravity, gradient, rtol=0, atol=1e-7)


def test_velocity_terms_satisfy_the_lagrangian_identity(leg):
    # qd . (C(q, qd) - G(q)) = 1/2 qd^T Mdot qd: the Coriolis and centrifugal forces do no work
    # beyond the change of the kinetic energy's metric (skew symmetry of Mdot - 2 C).
    for q, qd in random_states(leg, 10):
        velocity_terms = leg.nonlinear_effects(q, qd) - leg.nonlinear_effects(q, numpy.zeros(leg.dof))
        step = 1e-6
        mass_dot = (leg.mass_matrix(q + step * qd) - leg.mass_matrix(q - step * qd)) / (2 * step)
        assert qd @ velocity_terms == pytest.approx(0.5 * qd @ mass_dot @ qd, abs=1e-8)


def test_energies_equal_the_cli_simulations_cpp_values(leg, tmp_path):
    # The CLI's simulation.csv holds, per sample, q, qd and the kinetic and potential energies
    # the C++ simulator computed (kineticEnergy(), potentialEnergy()); Python's M(q) and CoM
    # must give them back to rounding.
    run_cli("simulate", SINGLE_LEG, "--until", "apex", "--no-report", "-o", tmp_path)
    with open(tmp_path / "simulation.csv") as f:
        rows = [row for row in csv.reader(f) if not row[0].startswith("#")]
    header, samples = rows[0], rows[1::25]
    column = {name.split(" ")[0]: i for i, name in enumerate(header)}
    for sample in samples:
        q = numpy.array([float(sample[column[f"q.{c}"]]) for c in leg.coordinates])
        qd = numpy.array([float(sample[column[f"qd.{c}"]]) for c in leg.coordinates])
        kinetic = 0.5 * qd @ leg.mass_matrix(q) @ qd
        potential = leg.mass * leg.gravity * leg.forward_kinematics(q)["com"][1]
        # The CSV's numbers are shortest round-trip texts: exact doubles; the sums differ by
        # their order of rounding only (1e-12 of energies of a few J).
        assert kinetic == pytest.approx(float(sample[column["kinetic"]]), rel=1e-12, abs=1e-12)
        assert potential == pytest.approx(float(sample[column["potential"]]), rel=1e-12, abs=1e-12)
    assert len(samples) > 5


def test_forward_kinematics_reports_every_frame(leg):
    kin = leg.forward_kinematics([0.0, 0.3, 0.0, 0.0], [0.0, 1.0, 0.0, 0.0])
    assert kin["frames"] == ["body", "femur", "tibia"]
    numpy.testing.assert_allclose(kin["origin"], [[0, 0.3], [0, 0.3], [0.2, 0.3]], atol=1e-15)
    numpy.testing.assert_allclose(kin["origin_velocity"][:, 1], [1, 1, 1], atol=1e-15)
    numpy.testing.assert_allclose(kin["feet"]["foot"], [0.4, 0.3], atol=1e-15)


def test_actuation_matrix_selects_the_hip(leg):
    numpy.testing.assert_array_equal(leg.actuation_matrix(), [[0], [0], [1], [0]])


def test_robot_from_yaml_round_trips(leg):
    copy = jumpopt.Robot.from_yaml(leg.to_yaml())
    q = numpy.array([0.0, 0.1, -1.0, 2.7])
    numpy.testing.assert_array_equal(copy.mass_matrix(q), leg.mass_matrix(q))
