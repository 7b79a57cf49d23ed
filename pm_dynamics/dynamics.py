"""Inverse dynamics by the principle of virtual work (paper Sec. 4, Eqs. 34-39; models.md).

Every body (platform, each cylinder, each piston) needs the wrench W_body = [m (a_c - g); I eps + omega x I omega]
at its centre of mass (I in the base frame). Paired with the body's twist, which is linear in the platform
twist V, the bodies' wrenches add up to one generalized wrench at o' (the right-hand side of Eq. 38):

    W = W_platform + sum_i (J_ci^T W_ci + J_pi^T W_pi) - W_ext

and the actuator forces F (F_i > 0 extends limb i) satisfy F . (J_m V) = W . V for every allowed twist V:

    J_m^T F + Z^T lambda = W      (J_m rows [w_i, e_i x w_i]; Z the constraint wrenches, lambda their forces)

For a 6-DOF platform Z is empty and F = J_m^-T W. Otherwise the minimum-norm solution of that full-rank
system, F = J_m (J_m^T J_m + Z^T Z)^-1 W, gives the unique F = (J_D^T)^-1 J_B^T W of Eq. 38 for any basis
J_B of null(Z) (J_D = J_m J_B) without computing one, and copes with repeated constraints.
"""

from dataclasses import dataclass

import numpy as np

from .kinematics import omega_jacobian_transpose
from .vec3 import cross, dot, matvec


@dataclass(frozen=True)
class InertialParameters:
    platform_mass: float
    platform_inertia: np.ndarray   # (3, 3, 1), platform frame, about the COM
    cylinder_mass: np.ndarray      # (n, 1)
    piston_mass: np.ndarray        # (n, 1)
    cylinder_com: np.ndarray       # l_ci (n, 1), from a_i
    piston_com: np.ndarray         # l_pi (n, 1), from b_i
    limb_inertia: np.ndarray       # (3, 3, n, 1): cylinder + piston about their COMs, limb frame
    limb_principal: np.ndarray     # (3, n, 1): its diagonal, or None when some limb has products of inertia

    @classmethod
    def from_mechanism(cls, mechanism):
        limbs = mechanism.limbs
        # Cylinder and piston turn together (same omega_i, same frame), so their rotational terms add up.
        limb_inertia = np.array([limb.cylinder.inertia + limb.piston.inertia for limb in limbs])
        return cls(platform_mass=mechanism.platform.mass,
                   platform_inertia=mechanism.platform.inertia[:, :, None],
                   cylinder_mass=np.array([[limb.cylinder.mass] for limb in limbs]),
                   piston_mass=np.array([[limb.piston.mass] for limb in limbs]),
                   cylinder_com=np.array([[limb.cylinder.com_distance] for limb in limbs]),
                   piston_com=np.array([[limb.piston.com_distance] for limb in limbs]),
                   limb_inertia=limb_inertia.transpose(1, 2, 0)[:, :, :, None],
                   limb_principal=(np.einsum('nii->in', limb_inertia)[:, :, None]
                                   if all(np.count_nonzero(I - np.diag(np.diag(I))) == 0 for I in limb_inertia)
                                   else None))


def rigid_body_torque(inertia, omega, epsilon, principal=None):
    """I eps + omega x (I omega): the torque a body needs about its COM (Euler), in the inertia's frame.

    ``principal``: the diagonal of I when I is diagonal in that frame (then products replace matvecs).
    """
    if principal is not None:
        return principal * epsilon + cross(omega, principal * omega)
    return matvec(inertia, epsilon) + cross(omega, matvec(inertia, omega))


def platform_wrench(params, R, r, omega, a_c, epsilon, gravity):
    """[f; tau + r x f] at o' (6, N): the platform's need with r = R c its COM from o', f = m (a_c - g)."""
    force = params.platform_mass * (a_c - gravity)
    inertia = np.einsum('iaN,ab,jbN->ijN', R, params.platform_inertia[:, :, 0], R)   # R I R^T, base frame
    torque = rigid_body_torque(inertia, omega, epsilon)
    return np.concatenate([force, torque + cross(r, force)])


def limb_wrench(params, pose, vel, acc, gravity, spin_on_platform, model):
    """sum_i (J_ci^T W_ci + J_pi^T W_pi) at o' (6, N) for the limbs' cylinders and pistons (paper Eqs. 34-38).

    Cylinder COM a_i + l_c w_i moves at l_c wdot; piston COM b_i - l_p w_i at v_b - l_p wdot. A force f at
    one of them pairs with omega_perp through (w_i x f): it joins the torque in J_omega^T.
    """
    w, e, L = pose.w, pose.e, pose.L
    if model == 'improved':
        omega, epsilon, spin = vel.omega, acc.epsilon, (pose.spin_axis, pose.spin_k, pose.spin_gain, spin_on_platform)
    else:
        omega, epsilon, spin = vel.omega_perp, acc.epsilon_perp, ()
    if pose.frame is None:
        # Inertia symmetric about w_i: I = A (1 - w w^T) + C w w^T in the base frame, so that
        # I eps + omega x I omega = A eps + (C - A) ((w . eps) w + (w . omega) wdot), as omega x w_i = wdot.
        A, C = params.limb_principal[0], params.limb_principal[2]
        torque = A * epsilon + (C - A) * (dot(w, epsilon) * w + dot(w, omega) * vel.wdot)
    else:
        frame = pose.frame                            # (axis, component, n, N)
        to_limb = 'aimN,imN->amN'
        torque_l = rigid_body_torque(params.limb_inertia, np.einsum(to_limb, frame, omega),
                                     np.einsum(to_limb, frame, epsilon), params.limb_principal)
        torque = np.einsum('aimN,amN->imN', frame, torque_l)
    f_cylinder = params.cylinder_mass * (params.cylinder_com * acc.wddot - gravity)
    f_piston = params.piston_mass * (acc.a_b - params.piston_com * acc.wddot - gravity)
    tau = torque + cross(w, params.cylinder_com * f_cylinder - params.piston_com * f_piston)
    y, m = omega_jacobian_transpose(tau, w, e, L, *spin)
    force = y + f_piston
    moment = cross(e, force) + m
    return np.concatenate([force.sum(1), moment.sum(1)])


def actuator_jacobian(pose):
    """J_m (N, n, 6): rows [w_i, e_i x w_i], Ldot = J_m V (paper Eq. 12)."""
    return np.concatenate([pose.w, cross(pose.e, pose.w)]).transpose(2, 1, 0)


@dataclass
class ActuatorSolve:
    forces: np.ndarray       # (N, n)
    regularity: np.ndarray   # (N,): normalized determinant in (0, 1], 0 at a singularity


def actuator_forces(J_m, Z, W):
    """Solve J_m^T F + Z^T lambda = W for F (N, n); W (6, N) or (B, 6, N) for several right-hand sides.

    ``regularity`` is |det J_m| / prod |rows| (6-DOF), or sqrt(det M / prod diag M) for
    M = J_m^T J_m + Z^T Z: scale-free, 1 for orthogonal rows, 0 exactly at a singularity.
    """
    rhs = W.swapaxes(-2, -1)[..., None]                # (..., N, 6, 1)
    if Z is None:
        A = J_m.transpose(0, 2, 1)
        regularity = np.abs(np.linalg.det(A)) / np.prod(np.sqrt((J_m * J_m).sum(-1)), axis=-1)
        return ActuatorSolve(forces=_solve(A, rhs, regularity)[..., 0], regularity=regularity)
    M = J_m.transpose(0, 2, 1) @ J_m + Z.transpose(0, 2, 1) @ Z
    diagonal = np.einsum('nii->ni', M)
    regularity = np.sqrt(np.clip(np.linalg.det(M) / np.prod(diagonal, axis=-1), 0.0, None))
    return ActuatorSolve(forces=(J_m @ _solve(M, rhs, regularity))[..., 0], regularity=regularity)


def _solve(A, rhs, regularity):
    """np.linalg.solve, with exactly singular matrices (regularity 0, reported by the caller) replaced by I."""
    try:
        return np.linalg.solve(A, rhs)
    except np.linalg.LinAlgError:
        return np.linalg.solve(np.where((regularity > 0.0)[:, None, None], A, np.eye(A.shape[-1])), rhs)
