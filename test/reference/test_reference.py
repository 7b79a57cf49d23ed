"""The exact reference (pm_dynamics.reference) on its own: against closed forms derived by hand, hand
statics and Newton-Euler solves, the paper's own J_B, and finite differences along the true trajectory."""

import numpy as np
import pytest

from pm_dynamics.errors import MotionError
from pm_dynamics.model import Mechanism, load_parameter_file
from pm_dynamics.motion.paper_example import coordinates
import pm_dynamics.reference.finite_differences as reference
from pm_dynamics.reference import body_poses, reference_kinematics, reference_solution
from pm_dynamics.motion.so3 import quaternion_to_matrix

import motions
from motions import relative_error, stencil_derivative, stencil_times


G = 9.81


def solve(mechanism, motion, wrench=None):
    return reference_solution(mechanism, motion.position, motion.quaternion, motion.twist, motion.accel, wrench)


def vee(matrix):
    return 0.5 * np.stack([matrix[..., 2, 1] - matrix[..., 1, 2], matrix[..., 0, 2] - matrix[..., 2, 0],
                           matrix[..., 1, 0] - matrix[..., 0, 1]], axis=-1)


def without_limb_masses(params):
    params = dict(params)
    for key in list(params):
        if key.endswith(('cylinder.mass', 'piston.mass')):
            params[key] = 0.0
        elif key.endswith(('cylinder.inertia', 'piston.inertia')):
            params[key] = [0.0] * 6
    return params


def stewart_params():
    return load_parameter_file(motions.STEWART_CONFIG)


MECHANISMS = {
    'paper': (lambda: Mechanism.from_yaml(motions.PAPER_CONFIG), motions.paper),
    'stewart': (lambda: Mechanism.from_yaml(motions.STEWART_CONFIG), motions.stewart),
    'mixed': (lambda: Mechanism.from_parameters(motions.mixed_6dof()), motions.mixed),
    '3upu': (lambda: Mechanism.from_parameters(motions.translational_3upu()), motions.translation),
    'planar': (lambda: Mechanism.from_parameters(motions.planar()), motions.planar_motion),
    'planar_upr': (lambda: Mechanism.from_parameters(motions.planar(('RPS', 'RPU', 'UPR'))), motions.planar_motion),
}


# ----------------------------------------------------------------------------------------------------
# The test motions themselves

_START = motions.chain_motion('SPU', np.array([0.0]))
MOTIONS = {name: motion_of for name, (_, motion_of) in MECHANISMS.items()}
MOTIONS.update({
    'rp': motions.rp_motion, 'sp': motions.sp_motion,
    'rotation about a point': lambda t: motions.rotation_about(
        np.array([0.1, -0.2, 0.05]), _START.position[0], quaternion_to_matrix(_START.quaternion[0]),
        [(0.0, 0.0, 1.0), (0.0, 0.6, 0.8), (1.0, 0.0, 0.0)], (0.2, 0.15, 0.1), (0.4, 0.3, 0.5), t),
})
MOTIONS.update({f'chain {limb_type}': (lambda t, limb_type=limb_type: motions.chain_motion(limb_type, t))
                for limb_type in ('UPU', 'SPU', 'SPS', 'UP', 'RPR')})


@pytest.mark.parametrize('name', list(MOTIONS))
def test_motion_twist_and_accel_are_the_derivatives_of_the_pose(name):
    motion_of = MOTIONS[name]
    t = motions.times(3.0, 7.0) + 0.1
    h = 1e-2
    along = motion_of(stencil_times(t, h))
    R = quaternion_to_matrix(along.quaternion)
    centre = motion_of(t)
    R0 = quaternion_to_matrix(centre.quaternion)
    v, a = stencil_derivative(along.position, h, 1), stencil_derivative(along.position, h, 2)
    Rdot, Rddot = stencil_derivative(R, h, 1), stencil_derivative(R, h, 2)
    omega = vee(Rdot @ np.swapaxes(R0, -1, -2))
    epsilon = vee(Rddot @ np.swapaxes(R0, -1, -2))   # d/dt(Rdot R^T) = Rddot R^T + (symmetric)
    for value, expected in ((v, centre.twist[:, :3]), (omega, centre.twist[:, 3:]),
                            (a, centre.accel[:, :3]), (epsilon, centre.accel[:, 3:])):
        assert relative_error(value, expected) < 1e-9


def test_stewart_motion_stays_within_stroke_and_moves_every_coordinate():
    mechanism = Mechanism.from_yaml(motions.STEWART_CONFIG)
    motion = motions.stewart()
    lengths = solve(mechanism, motion).lengths
    low, high = np.array([limb.stroke for limb in mechanism.limbs]).T
    assert np.all(lengths > low + 0.05) and np.all(lengths < high - 0.05)
    assert np.all(np.ptp(motion.twist, axis=0) > 0.05) and np.all(np.ptp(motion.position, axis=0) > 0.05)
    assert 3.0 <= motion.t[-1] <= 5.0


@pytest.mark.parametrize('name', ['paper', '3upu', 'planar', 'planar_upr'])
def test_lower_mobility_motions_are_ones_the_mechanism_can_make(name):
    build, motion_of = MECHANISMS[name]
    result = solve(build(), motion_of())
    assert result.twist_residual.max() < 1e-12
    assert result.twist_basis.shape[-1] == 3


# ----------------------------------------------------------------------------------------------------
# Kinematics against closed forms

@pytest.mark.parametrize('name', ['paper', 'stewart', 'mixed'])
def test_lengths_and_their_rates_match_the_closed_form(name):
    build, motion_of = MECHANISMS[name]
    mechanism, motion = build(), motion_of()
    result = reference_kinematics(mechanism, motion.position, motion.quaternion, motion.twist, motion.accel)
    R = quaternion_to_matrix(motion.quaternion)
    v, w, a, eps = motion.twist[:, :3], motion.twist[:, 3:], motion.accel[:, :3], motion.accel[:, 3:]
    for i, limb in enumerate(mechanism.limbs):
        e = R @ limb.platform_point
        d = motion.position + e - limb.base_point
        L = np.linalg.norm(d, axis=-1)
        u = d / L[:, None]
        bdot = v + np.cross(w, e)
        bddot = a + np.cross(eps, e) + np.cross(w, np.cross(w, e))
        Ldot = np.sum(u * bdot, axis=-1)
        Lddot = (np.sum(bdot * bdot, axis=-1) - Ldot ** 2) / L + np.sum(u * bddot, axis=-1)
        assert relative_error(result.lengths[:, i], L) < 1e-14
        assert relative_error(result.velocities[:, i], Ldot) < 1e-11
        assert relative_error(result.accelerations[:, i], Lddot) < 1e-9


def _limb_cases():
    for name in ('mixed', 'paper', 'planar', 'planar_upr', '3upu'):
        mechanism = MECHANISMS[name][0]()
        for i, limb in enumerate(mechanism.limbs[:3]):
            yield pytest.param(name, i, id=f'{name}-{limb.type}')


@pytest.mark.parametrize('name, index', list(_limb_cases()))
def test_limb_turning_rigidly_about_its_base_joint_has_the_platform_angular_motion(name, index):
    """Turning the platform about the limb's base joint (any axis through an S, the fixed axis of a U or
    R) carries the limb along rigidly: omega_i = omega, epsilon_i = eps, spin included. An SPS limb's
    spin is free and taken as zero: omega_i = omega - (omega.w) w, epsilon_i = w x wddot."""
    build, motion_of = MECHANISMS[name]
    mechanism = build()
    limb = mechanism.limbs[index]
    start = motion_of(np.array([0.0]))
    if limb.base_joint == 'S':
        axes, amplitudes, frequencies = [(0.0, 0.0, 1.0), (0.0, 1.0, 0.0), (1.0, 0.0, 0.0)], (0.2, 0.15, 0.1), \
            (0.4, 0.3, 0.5)
    else:
        axes, amplitudes, frequencies = [limb.base_axis], (0.2,), (0.4,)
    motion = motions.rotation_about(limb.base_point, start.position[0], quaternion_to_matrix(start.quaternion[0]),
                                    axes, amplitudes, frequencies)
    result = reference_kinematics(mechanism, motion.position, motion.quaternion, motion.twist, motion.accel)
    omega, eps = motion.twist[:, 3:], motion.accel[:, 3:]
    if limb.type == 'SPS':
        w = result.limb_frame[:, index, :, 2]
        spin = np.sum(omega * w, axis=-1, keepdims=True)
        wddot = np.cross(eps, w) + np.cross(omega, np.cross(omega, w))
        omega, eps = omega - spin * w, np.cross(w, wddot)
        assert np.max(np.abs(spin)) > 0.01   # the case is not trivial
    assert relative_error(result.limb_omega[:, index], omega) < 1e-12
    assert relative_error(result.limb_epsilon[:, index], eps) < 1e-10


def test_welded_up_limb_turns_with_the_platform_along_the_paper_trajectory():
    mechanism, motion = MECHANISMS['paper'][0](), motions.paper()
    result = solve(mechanism, motion)
    assert relative_error(result.limb_omega[:, 0], motion.twist[:, 3:]) < 1e-12
    assert relative_error(result.limb_epsilon[:, 0], motion.accel[:, 3:]) < 1e-10
    # ... and its spin is what the classical model drops: clearly not zero.
    spin = np.sum(result.limb_omega[:, 0] * result.limb_frame[:, 0, :, 2], axis=-1)
    assert np.max(np.abs(spin)) > 0.1 * np.max(np.abs(motion.twist[:, 3:]))


@pytest.mark.parametrize('name', ['paper', 'stewart', 'mixed', 'planar', 'planar_upr', '3upu'])
def test_limb_frames_follow_the_joint_axes(name):
    """[x_i, w_i x x_i, w_i] orthonormal and right-handed, x_i the revolute axis the limb carries."""
    build, motion_of = MECHANISMS[name]
    mechanism, motion = build(), motion_of()
    result = solve(mechanism, motion)
    R = quaternion_to_matrix(motion.quaternion)
    Q = result.limb_frame
    assert np.allclose(Q @ np.swapaxes(Q, -1, -2), np.eye(3), atol=1e-14)
    assert np.allclose(np.linalg.det(Q), 1.0, atol=1e-14)
    for i, limb in enumerate(mechanism.limbs):
        d = motion.position + R @ limb.platform_point - limb.base_point
        assert np.allclose(Q[:, i, :, 2], d / np.linalg.norm(d, axis=-1, keepdims=True), atol=1e-14)
        if limb.base_joint in 'UR':
            axis = np.broadcast_to(limb.base_axis, d.shape)
        elif limb.platform_joint in ('U', 'R'):
            axis = R @ limb.platform_axis
        else:
            continue
        x = Q[:, i, :, 0]
        if 'U' in (limb.base_joint if limb.base_joint in 'UR' else limb.platform_joint):
            assert np.allclose(np.sum(x * axis, axis=-1), 0.0, atol=1e-14)   # x = unit(u x w) is normal to u
            assert np.all(np.sum(np.cross(axis, Q[:, i, :, 2]) * x, axis=-1) > 0)
        else:
            assert np.allclose(x, axis, atol=1e-12)                          # x = the R axis itself


@pytest.mark.parametrize('name', ['paper', 'stewart', 'mixed', 'planar'])
def test_local_curve_gives_the_derivatives_along_the_true_trajectory(name):
    """omega_i, epsilon_i and the COM accelerations from the 2-jet's local curve equal finite differences
    of the explicit poses along the analytic trajectory itself."""
    build, motion_of = MECHANISMS[name]
    mechanism = build()
    t = motions.times(3.0, 3.0) + 0.05
    h = 5e-3
    along = motion_of(stencil_times(t, h))
    poses = body_poses(mechanism, along.position, quaternion_to_matrix(along.quaternion))
    result = solve(mechanism, motion_of(t))
    Q = result.limb_frame
    Qdot, Qddot = stencil_derivative(poses['frame'], h, 1), stencil_derivative(poses['frame'], h, 2)
    free = np.array([limb.type == 'SPS' for limb in mechanism.limbs])
    w = Q[..., 2]
    wdot, wddot = stencil_derivative(poses['axis'], h, 1), stencil_derivative(poses['axis'], h, 2)
    omega = np.where(free[:, None], np.cross(w, wdot), vee(Qdot @ np.swapaxes(Q, -1, -2)))
    epsilon = np.where(free[:, None], np.cross(w, wddot), vee(Qddot @ np.swapaxes(Q, -1, -2)))
    assert relative_error(result.limb_omega, omega) < 1e-9
    assert relative_error(result.limb_epsilon, epsilon) < 1e-7
    for body in ('cylinder', 'piston', 'platform'):
        assert relative_error(getattr(result, f'{body}_com_velocity'), stencil_derivative(poses[body], h, 1)) < 1e-9
        assert relative_error(getattr(result, f'{body}_com_acceleration'),
                              stencil_derivative(poses[body], h, 2)) < 1e-7


@pytest.mark.parametrize('name', ['paper', 'mixed', 'planar'])
def test_results_do_not_depend_on_the_finite_difference_step(name, monkeypatch):
    build, motion_of = MECHANISMS[name]
    mechanism, motion = build(), motion_of()
    wrench = np.array([10.0, -5.0, 30.0, 2.0, -1.0, 0.5])
    nominal = solve(mechanism, motion, wrench)
    fields = ('velocities', 'accelerations', 'forces', 'limb_omega', 'limb_epsilon', 'piston_com_acceleration')
    for fraction in (0.6 * reference.STEP_FRACTION, 1.4 * reference.STEP_FRACTION):
        monkeypatch.setattr(reference, 'STEP_FRACTION', fraction)
        other = solve(mechanism, motion, wrench)
        for field in fields:
            assert relative_error(getattr(other, field), getattr(nominal, field)) < 2e-10, field


# ----------------------------------------------------------------------------------------------------
# Dynamics against hand solutions

def _one_vertical_limb_params():
    """Six massless SPS limbs: one vertical under the platform's COM, five horizontal at other heights."""
    params = {'platform.mass': 12.0, 'platform.com': [0.0, 0.0, 0.0], 'platform.inertia': [0.3, 0.4, 0.5, 0, 0, 0]}
    # (base point, platform point); the platform sits at (0, 0, 0.8) with R = I.
    legs = [((0.0, 0.0, 0.0), (0.0, 0.0, 0.0)),
            ((0.3, 0.7, 0.9), (0.3, 0.0, 0.1)), ((-1.0, 0.0, 0.9), (-0.3, 0.0, 0.1)),
            ((0.7, 0.3, 0.7), (0.0, 0.3, -0.1)), ((0.0, -1.0, 0.7), (0.0, -0.3, -0.1)),
            ((0.7, -0.3, 0.8), (0.2, 0.2, 0.0))]
    names = [f'v{i}' for i in range(6)]
    for name, (base, top) in zip(names, legs):
        params[f'limbs.{name}.type'] = 'SPS'
        params[f'limbs.{name}.base_point'] = list(base)
        params[f'limbs.{name}.platform_point'] = list(top)
        for part in ('cylinder', 'piston'):
            params[f'limbs.{name}.{part}.mass'] = 0.0
            params[f'limbs.{name}.{part}.com_distance'] = 0.2
            params[f'limbs.{name}.{part}.inertia'] = [0.0] * 6
    params['limbs.names'] = names
    return params


@pytest.mark.parametrize('lift', [0.0, 2.5])
def test_platform_on_one_vertical_limb_needs_its_weight_upwards(lift):
    mechanism = Mechanism.from_parameters(_one_vertical_limb_params())
    result = reference_solution(mechanism, [0.0, 0.0, 0.8], [0.0, 0.0, 0.0, 1.0], np.zeros(6),
                                [0.0, 0.0, lift, 0.0, 0.0, 0.0])
    expected = np.zeros(6)
    expected[0] = 12.0 * (G + lift)          # F > 0 extends the limb and pushes the platform up
    assert result.forces.shape == (6,)
    assert np.allclose(result.forces, expected, rtol=0.0, atol=1e-9 * expected[0])


def hand_statics(mechanism, p, R, wrench):
    """Actuator forces holding the platform at rest: each limb (S or U at its ends) is a two-force member
    loaded by its own weight. Moments of the limb about a_i: the joint couples vanish, so the force the
    limb puts on the platform is f_i = (F_i + m_p g.w) w + k_i g_perp, k_i = (l_c m_c + (L - l_p) m_p) / L;
    then Sum f_i + m g + F_ext = 0 and Sum (b_i - c) x f_i + (p - c) x F_ext + T_ext = 0."""
    g = mechanism.gravity
    c = p + R @ mechanism.platform.com
    A = np.zeros((6, len(mechanism.limbs)))
    rhs = np.concatenate([-mechanism.platform.mass * g - wrench[:3], -np.cross(p - c, wrench[:3]) - wrench[3:]])
    for i, limb in enumerate(mechanism.limbs):
        b = p + R @ limb.platform_point
        d = b - limb.base_point
        L = np.linalg.norm(d)
        w = d / L
        k = (limb.cylinder.com_distance * limb.cylinder.mass + (L - limb.piston.com_distance) * limb.piston.mass) / L
        known = limb.piston.mass * np.dot(g, w) * w + k * (g - np.dot(g, w) * w)
        A[:, i] = np.concatenate([w, np.cross(b - c, w)])
        rhs -= np.concatenate([known, np.cross(b - c, known)])
    return np.linalg.solve(A, rhs)


@pytest.mark.parametrize('name', ['stewart', 'mixed'])
@pytest.mark.parametrize('wrench', [np.zeros(6), np.array([15.0, -20.0, -60.0, 3.0, -4.0, 2.5])])
def test_hexapod_at_rest_matches_hand_statics(name, wrench):
    build, motion_of = MECHANISMS[name]
    mechanism = build()
    poses = motion_of(np.array([0.0, 0.7, 1.9, 2.6]))
    result = reference_solution(mechanism, poses.position, poses.quaternion, np.zeros((4, 6)), np.zeros((4, 6)),
                                wrench)
    R = quaternion_to_matrix(poses.quaternion)
    expected = np.array([hand_statics(mechanism, p, r, wrench) for p, r in zip(poses.position, R)])
    assert relative_error(result.forces, expected) < 1e-11


def platform_newton_euler(mechanism, motion, wrench):
    """The wrench [force; moment about the COM] the limbs must put on the platform (massless limbs)."""
    platform = mechanism.platform
    R = quaternion_to_matrix(motion.quaternion)
    v, w, a, eps = motion.twist[:, :3], motion.twist[:, 3:], motion.accel[:, :3], motion.accel[:, 3:]
    r = R @ platform.com
    a_c = a + np.cross(eps, r) + np.cross(w, np.cross(w, r))
    inertia = R @ platform.inertia @ np.swapaxes(R, -1, -2)
    force = platform.mass * (a_c - mechanism.gravity) - wrench[:3]
    moment = (np.einsum('nij,nj->ni', inertia, eps) + np.cross(w, np.einsum('nij,nj->ni', inertia, w))
              - wrench[3:] + np.cross(r, wrench[:3]))            # (p - c) x F_ext = -r x F_ext
    return force, moment, R, r


def _limb_lines(mechanism, motion, R, r):
    """Per limb: unit axis w_i and moment arm (b_i - c), (N, n, 3) each."""
    axes, arms = [], []
    for limb in mechanism.limbs:
        e = R @ limb.platform_point
        d = motion.position + e - limb.base_point
        axes.append(d / np.linalg.norm(d, axis=-1, keepdims=True))
        arms.append(e - r)
    return np.stack(axes, 1), np.stack(arms, 1)


WRENCH = np.array([25.0, -10.0, -80.0, 4.0, 3.0, -6.0])


@pytest.mark.parametrize('name', ['stewart', 'mixed'])
def test_massless_limbs_6dof_forces_are_the_platform_newton_euler(name):
    motion_of = MECHANISMS[name][1]
    params = stewart_params() if name == 'stewart' else motions.mixed_6dof()
    mechanism, motion = Mechanism.from_parameters(without_limb_masses(params)), motion_of()
    force, moment, R, r = platform_newton_euler(mechanism, motion, WRENCH)
    w, arm = _limb_lines(mechanism, motion, R, r)
    A = np.concatenate([np.swapaxes(w, 1, 2), np.swapaxes(np.cross(arm, w), 1, 2)], axis=1)   # (N, 6, n)
    expected = np.linalg.solve(A, np.concatenate([force, moment], axis=-1)[..., None])[..., 0]
    assert relative_error(solve(mechanism, motion, WRENCH).forces, expected) < 1e-10


def test_massless_translational_3upu_forces_balance_the_platform_force():
    """Only translations: the UPU constraint couples take every moment; the actuators the force."""
    mechanism = Mechanism.from_parameters(without_limb_masses(motions.translational_3upu()))
    motion = motions.translation()
    force, _, R, r = platform_newton_euler(mechanism, motion, WRENCH)
    w, _ = _limb_lines(mechanism, motion, R, r)
    expected = np.linalg.solve(np.swapaxes(w, 1, 2), force[..., None])[..., 0]
    assert relative_error(solve(mechanism, motion, WRENCH).forces, expected) < 1e-10


@pytest.mark.parametrize('types', [('RPS', 'RPU', 'RPR'), ('RPS', 'RPU', 'UPR')])
def test_massless_planar_forces_balance_the_in_plane_platform_wrench(types):
    """Constraint wrenches (forces along y, couples normal to y) do no in-plane work: the actuators
    balance the force in x and z and the moment about y."""
    mechanism = Mechanism.from_parameters(without_limb_masses(motions.planar(types)))
    motion = motions.planar_motion()
    force, moment, R, r = platform_newton_euler(mechanism, motion, WRENCH)
    w, arm = _limb_lines(mechanism, motion, R, r)
    A = np.stack([w[..., 0], w[..., 2], np.cross(arm, w)[..., 1]], axis=1)                    # (N, 3, n)
    rhs = np.stack([force[:, 0], force[:, 2], moment[:, 1]], axis=-1)
    expected = np.linalg.solve(A, rhs[..., None])[..., 0]
    assert relative_error(solve(mechanism, motion, WRENCH).forces, expected) < 1e-10


def test_twist_basis_spans_the_papers_velocity_decoupling_matrix():
    """J_B from the joints' screws spans the same twists as the paper's Eqs. 45-47, written out here."""
    t = motions.times(10.0, 2.0)
    (alpha, beta, z), _, _ = coordinates(t)
    ca, sa, tb, ta = np.cos(alpha), np.sin(alpha), np.tan(beta), np.tan(alpha)
    zero, one = np.zeros_like(t), np.ones_like(t)
    J_v = np.stack([np.stack([z * tb * ta / ca, z / (ca * np.cos(beta) ** 2), tb / ca], -1),
                    np.stack([-z / ca ** 2, zero, -ta], -1),
                    np.stack([zero, zero, one], -1)], -2)
    J_w = np.stack([np.stack([one, zero, zero], -1), np.stack([zero, ca, zero], -1),
                    np.stack([zero, sa, zero], -1)], -2)
    paper_basis = np.concatenate([J_v, J_w], axis=-2)                                            # (N, 6, 3)
    result = solve(MECHANISMS['paper'][0](), motions.paper(t))
    basis = result.twist_basis
    assert basis.shape == (len(t), 6, 3)
    for first, second in ((paper_basis, basis), (basis, paper_basis)):
        coefficients = np.linalg.lstsq  # project every column of first on the span of second
        projected = np.stack([second[n] @ coefficients(second[n], first[n], rcond=None)[0] for n in range(len(t))])
        assert relative_error(projected, first) < 1e-12


def test_a_pose_from_a_file_with_seven_significant_digits_is_still_solved():
    """The paper's repeated constraint is dependent only up to the pose's rounding: still 3 DOF."""
    mechanism, motion = MECHANISMS['paper'][0](), motions.paper()
    rounded = [np.vectorize(lambda value: float(f'{value:.7g}'))(array)
               for array in (motion.position, motion.quaternion, motion.twist, motion.accel)]
    result = reference_solution(mechanism, *rounded)
    assert 1e-9 < result.twist_residual.max() < 1e-5
    assert relative_error(result.forces, solve(mechanism, motion).forces) < 1e-4


def test_twist_residual_flags_a_twist_the_mechanism_cannot_make():
    mechanism = MECHANISMS['paper'][0]()
    motion = motions.paper(np.array([1.0]))
    twist = motion.twist.copy()
    twist[0, 3:] += np.array([0.0, 0.0, 0.05])     # the paper's platform cannot turn about the base z axis here
    result = reference_solution(mechanism, motion.position, motion.quaternion, twist, motion.accel)
    assert result.twist_residual[0] > 0.01


# ----------------------------------------------------------------------------------------------------
# Inputs and errors

def test_single_sample_gives_unbatched_results():
    mechanism, motion = MECHANISMS['paper'][0](), motions.paper(np.array([0.3, 1.2]))
    batch = solve(mechanism, motion)
    one = reference_solution(mechanism, motion.position[1], motion.quaternion[1], motion.twist[1], motion.accel[1])
    assert one.forces.shape == (3,) and one.limb_omega.shape == (3, 3) and one.twist_basis.shape == (6, 3)
    # Equal to rounding: the reference differentiates numerically, and one sample's arithmetic rounds otherwise than a
    # batch's (2e-13 relative seen on an AMD EPYC).
    assert np.abs(one.forces - batch.forces[1]).max() <= 1e-12 * np.abs(batch.forces[1]).max()


def test_an_unnormalized_quaternion_is_normalized():
    mechanism, motion = MECHANISMS['paper'][0](), motions.paper(np.array([0.3]))
    scaled = reference_solution(mechanism, motion.position, 3.0 * motion.quaternion, motion.twist, motion.accel)
    assert np.allclose(scaled.forces, solve(mechanism, motion).forces, rtol=1e-13, atol=0.0)


@pytest.mark.parametrize('change, message', [
    (dict(twist=np.zeros((2, 5))), r'twist must have shape \(6,\) or \(N, 6\), got \(2, 5\)'),
    (dict(position=np.zeros(3)), 'must all be single samples or all batched'),
    (dict(accel=np.zeros((3, 6))), 'must have the same number of samples'),
    (dict(wrench=np.zeros((3, 6))), r'wrench must have shape \(6,\) or \(2, 6\), got \(3, 6\)'),
    (dict(position=np.zeros((0, 3)), quaternion=np.zeros((0, 4)), twist=np.zeros((0, 6)), accel=np.zeros((0, 6))),
     'no samples'),
])
def test_malformed_arrays_are_rejected_with_their_name(change, message):
    mechanism, motion = MECHANISMS['paper'][0](), motions.paper(np.array([0.3, 1.2]))
    arguments = dict(position=motion.position, quaternion=motion.quaternion, twist=motion.twist, accel=motion.accel)
    arguments.update(change)
    with pytest.raises(ValueError, match=message):
        reference_solution(mechanism, **arguments)


def test_non_finite_and_zero_quaternion_samples_are_all_listed():
    mechanism, motion = MECHANISMS['paper'][0](), motions.paper(np.array([0.3, 1.2, 2.0, 3.0]))
    twist, quaternion = motion.twist.copy(), motion.quaternion.copy()
    twist[1, 4] = np.nan
    quaternion[3] = 0.0
    with pytest.raises(MotionError) as caught:
        reference_solution(mechanism, motion.position, quaternion, twist, motion.accel)
    assert caught.value.bad_samples == [1, 3]
    assert 'sample 1: twist is not finite' in str(caught.value)
    assert 'sample 3: quaternion has zero norm' in str(caught.value)


def test_zero_length_limb_is_reported():
    mechanism = Mechanism.from_yaml(motions.STEWART_CONFIG)
    leg = mechanism.limbs[2]
    with pytest.raises(MotionError, match='sample 0, limb leg3: zero length'):
        reference_solution(mechanism, leg.base_point - leg.platform_point, [0, 0, 0, 1], np.zeros(6), np.zeros(6))


def test_gimbal_lock_of_a_u_joint_is_reported():
    params = stewart_params()
    home = np.array([0.0, 0.0, 0.85])
    d = home + np.array(params['limbs.leg1.platform_point']) - np.array(params['limbs.leg1.base_point'])
    params['limbs.leg1.base_axis'] = list(d / np.linalg.norm(d))
    with pytest.raises(MotionError, match='sample 0, limb leg1: the revolute axis the limb carries is undefined'):
        reference_solution(Mechanism.from_parameters(params), home, [0, 0, 0, 1], np.zeros(6), np.zeros(6))


def test_mobility_that_differs_from_the_actuator_count_is_reported():
    params = load_parameter_file(motions.PAPER_CONFIG)
    params = {key: value for key, value in params.items()
              if not key.startswith('limbs.l3') and key != 'independent_coordinates'}
    params['limbs.names'] = ['l1', 'l2']
    motion = motions.paper(np.array([0.5]))
    with pytest.raises(MotionError, match='sample 0: the joints leave the platform 3 DOF for 2 actuators'):
        solve(Mechanism.from_parameters(params), motion)


def test_singular_actuation_is_reported():
    params = stewart_params()
    for name in params['limbs.names']:   # every leg vertical: nothing resists a horizontal push
        top = params[f'limbs.{name}.platform_point']
        params[f'limbs.{name}.base_point'] = [top[0], top[1], 0.0]
    mechanism = Mechanism.from_parameters(params)
    with pytest.raises(MotionError, match=r'sample 0: singular: the actuators do not control the platform'):
        reference_solution(mechanism, [0.0, 0.0, 0.85], [0, 0, 0, 1], np.zeros(6), np.zeros(6))


@pytest.mark.parametrize('limb_type', motions.ALL_LIMB_TYPES)
def test_driven_limb_turns_as_its_base_joint_chain(limb_type):
    """Along chain_motion the driven limb's orientation is the base joint's rotation chain C(t): its
    angular velocity and acceleration are C's (SPS: spin free, taken as zero)."""
    mechanism = Mechanism.from_parameters(motions.chain_mechanism(limb_type))
    motion, omega, eps = motions.chain_motion(limb_type, limb_rates=True)
    result = solve(mechanism, motion)
    assert result.twist_residual.max() < 1e-12     # a motion the mechanism can make
    if limb_type == 'SPS':
        w = result.limb_frame[:, 0, :, 2]
        wddot = np.cross(eps, w) + np.cross(omega, np.cross(omega, w))
        omega, eps = omega - np.sum(omega * w, axis=-1, keepdims=True) * w, np.cross(w, wddot)
    assert relative_error(result.limb_omega[:, 0], omega) < 1e-12
    assert relative_error(result.limb_epsilon[:, 0], eps) < 1e-10
