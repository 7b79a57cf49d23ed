"""Joint constraints of lower-mobility limbs: what a pose, twist and acceleration must satisfy.

Between its two ends a limb's angular velocity omega_i is restricted by each joint (models.md):
a U joint keeps omega_i - omega_b normal to n = k u - w_i (= u x (u x w_i), u its fixed axis on
body b); an R joint keeps it along its axis u, i.e. normal to n = k u - w_i and to u x w_i; a welded
piston keeps omega_i - omega = 0 (normal to the base axes); an S joint leaves it free. Each such normal c
is one condition

    c . (omega_i - omega_b) = 0,                                          (velocity)
    cdot . (omega_i - omega_b) + c . (epsilon_i - epsilon_b) = 0,         (acceleration, its time derivative)

with omega_i, epsilon_i the true (improved-model) limb motion. One condition per limb fixes the spin (the
improved model's s); the others constrain the platform. As linear forms in the twist V they are the limbs'
constraint wrenches zeta (rows of Z): zeta . V = J_omega_i^T c . V - beta_c omega . c. The allowed twists
are null(Z), of dimension n (the actuators) away from singularities; differentiating zeta . V = 0 gives
the affine acceptance set of accelerations, which the second condition checks (paper Eq. 48).
"""

from dataclasses import dataclass

import numpy as np

from .kinematics import omega_jacobian_transpose
from .vec3 import cross, dot, rotate_constant

KIND_NORMAL, KIND_AXIS_CROSS, KIND_FIXED = 0, 1, 2   # c = k u - w_i,  c = u x w_i,  c = u (base-fixed)


@dataclass(frozen=True)
class JointSet:
    """Joints with an axis (U, R, welded P) over all limbs, and the constraint normals they contribute."""

    # Every joint with an axis, for the pose checks: (n_j,) and axes (3, n_j, 1) / (3, n_j).
    joint_limb: np.ndarray
    joint_kind: np.ndarray        # 'U', 'R' or 'W' (welded piston)
    joint_axis_base: np.ndarray
    joint_axis_platform: np.ndarray
    joint_at_platform: np.ndarray  # bool: the joint is at the platform end
    joint_fixes_spin: np.ndarray   # bool: the joint whose axis fixes the limb's spin (kinematics.LimbGeometry)
    # Constraint normals of the limbs with fewer than 6 DOF: (K,), kinds and betas (K, 1), axes as above.
    normal_limb: np.ndarray
    normal_kind: np.ndarray
    normal_axis_base: np.ndarray
    normal_axis_platform: np.ndarray
    normal_beta: np.ndarray       # 1.0: relative to the platform

    @property
    def has_constraints(self):
        return self.normal_limb.size > 0

    @classmethod
    def from_mechanism(cls, mechanism):
        joints, normals = [], []
        for i, limb in enumerate(mechanism.limbs):
            for at_platform, kind, axis in ((False, limb.base_joint, limb.base_axis),
                                            (True, limb.platform_joint or 'W', limb.platform_axis)):
                if kind == 'S':
                    continue
                base_axis = np.zeros(3) if at_platform else axis
                platform_axis = axis if at_platform else np.zeros(3)
                fixes_spin = (kind in 'UR') and (not at_platform or limb.base_joint == 'S')
                joints.append((i, kind, base_axis, platform_axis, at_platform, fixes_spin))
                if limb.dof == 6:
                    continue   # its only condition fixes the spin: nothing left to constrain
                beta = 1.0 if at_platform else 0.0
                if kind in 'UR':
                    normals.append((i, KIND_NORMAL, base_axis, platform_axis, beta))
                if kind == 'R':
                    normals.append((i, KIND_AXIS_CROSS, base_axis, platform_axis, beta))
                if kind == 'W':
                    normals += [(i, KIND_FIXED, unit, np.zeros(3), 1.0) for unit in np.eye(3)]

        def columns(rows, width):
            if not rows:
                return [np.zeros(0, int), np.zeros(0, object), np.zeros((3, 0)), np.zeros((3, 0))] + \
                    [np.zeros(0)] * (width - 4)
            fields = list(zip(*rows))
            return [np.array(fields[0]), np.array(fields[1]), np.array(fields[2]).T, np.array(fields[3]).T] + \
                [np.array(field) for field in fields[4:]]

        j = columns(joints, 6)
        k = columns(normals, 5)
        return cls(joint_limb=j[0], joint_kind=j[1][:, None], joint_axis_base=j[2][:, :, None],
                   joint_axis_platform=j[3], joint_at_platform=j[4].astype(bool), joint_fixes_spin=j[5].astype(bool),
                   normal_limb=k[0], normal_kind=k[1][:, None].astype(int), normal_axis_base=k[2][:, :, None],
                   normal_axis_platform=k[3], normal_beta=k[4][:, None].astype(float))


def joint_axis_alignment(joints, R, pose):
    """k_j = u_j . w_i for every joint with an axis (n_j, N): U near +-1 is gimbal lock, an R axis must stay
    perpendicular to its limb (k = 0), a welded piston must lie along its platform-fixed axis (k = 1).
    The spin-fixing joints' k is the limb pose's spin_k already."""
    spin_k = np.broadcast_to(pose.spin_k, pose.L.shape)[joints.joint_limb]
    if joints.joint_fixes_spin.all():
        return spin_k
    u = joints.joint_axis_base + rotate_constant(R, joints.joint_axis_platform)
    return np.where(joints.joint_fixes_spin[:, None], spin_k, dot(u, pose.w[:, joints.joint_limb]))


@dataclass
class ConstraintNormals:
    c: np.ndarray       # (3, K, N)
    cdot: np.ndarray    # (3, K, N)


def constraint_normals(joints, R, pose, vel, omega):
    """The normals c (and their rates cdot) of the constrained limbs' joints, in the base frame."""
    idx = joints.normal_limb
    w, wdot = pose.w[:, idx], vel.wdot[:, idx]
    rotated = rotate_constant(R, joints.normal_axis_platform)
    u = joints.normal_axis_base + rotated
    udot = cross(omega, rotated)
    k = dot(u, w)
    kdot = dot(udot, w) + dot(u, wdot)
    kind = joints.normal_kind
    c = np.where(kind == KIND_NORMAL, k * u - w, np.where(kind == KIND_AXIS_CROSS, cross(u, w), u))
    cdot = np.where(kind == KIND_NORMAL, kdot * u + k * udot - wdot,
                    np.where(kind == KIND_AXIS_CROSS, cross(udot, w) + cross(u, wdot), udot))
    return ConstraintNormals(c=c, cdot=cdot)


def constraint_wrenches(joints, geometry, pose, normals):
    """Z (N, K, 6): rows zeta = [y; e x y + m - beta_c c] with (y, m) = J_omega_i^T c of the true (improved)
    limb model, so that zeta . V = c . (omega_i - omega_b)."""
    idx = joints.normal_limb
    u = np.broadcast_to(pose.spin_axis, pose.w.shape)[:, idx]
    k, gain = (np.broadcast_to(x, pose.L.shape)[idx] for x in (pose.spin_k, pose.spin_gain))
    y, m = omega_jacobian_transpose(normals.c, pose.w[:, idx], pose.e[:, idx], pose.L[idx], u, k, gain,
                                    geometry.spin_on_platform[idx])
    moment = cross(pose.e[:, idx], y) + m - joints.normal_beta * normals.c
    return np.concatenate([y, moment], axis=0).transpose(2, 1, 0)


def velocity_residual(joints, normals, vel, omega):
    """c . (omega_i - omega_b) per normal (K, N): zero for a twist the mechanism can make."""
    return dot(normals.c, vel.omega[:, joints.normal_limb] - joints.normal_beta * omega)


def acceleration_residual(joints, normals, vel, acc, omega, epsilon):
    """cdot . (omega_i - omega_b) + c . (epsilon_i - epsilon_b) per normal (K, N): zero for an admissible
    acceleration (the time derivative of the velocity condition)."""
    idx, beta = joints.normal_limb, joints.normal_beta
    return (dot(normals.cdot, vel.omega[:, idx] - beta * omega)
            + dot(normals.c, acc.epsilon[:, idx] - beta * epsilon))


def admissible_twist_basis(Z, dof):
    """J_B (N, 6, dof): an orthonormal basis of null(Z), the twists the joints allow (models.md).

    Rank-revealing (symmetric eigen-decomposition of Z^T Z), since constraints may repeat one another.
    Also returns the eigenvalues (N, 6), ascending, to judge the rank.
    """
    values, vectors = np.linalg.eigh(np.einsum('nki,nkj->nij', Z, Z))
    return vectors[..., :dof], values
