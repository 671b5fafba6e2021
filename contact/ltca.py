"""Loaded tooth contact analysis: load distribution over all tooth pairs in mesh.

At one pinion angle every tooth pair that can touch contributes candidate
contact points (cells of a flank grid) with their initial separations. Under
a pinion torque the teeth deflect (bending, shear, base rotation and rim from
:mod:`contact.fe_tooth`, local contact deformation from
:mod:`contact.halfspace`) and the pinion turns by a rigid rotation θ until
compatibility, equilibrium and no tension hold (Conry–Seireg form [1]_,
friction in the moment balance as in the FLTCA of seed 000):

    Σ_j a_ij F_j + ε_i − r_i θ = y_i,   F_i ≥ 0,  y_i ≥ 0,  F_i y_i = 0,
    Σ_j F_j (r_j + μ_j s_j) = T.

``a_ij`` [m/N] is the combined influence matrix, ``ε_i`` [m] the initial
separation along the normal at the reference position (ease-off and the
unloaded transmission error), ``r_i`` [m] the pinion's rotation radius at the
point (approach per unit pinion rotation), ``s_i`` [m] the friction arm and
``y_i`` the loaded gap. Without friction this is the optimality system of the
convex quadratic program min ½FᵀAF + εᵀF subject to F ≥ 0, rᵀF = T, with θ
its multiplier.

Sign conventions (see ``docs/architecture.md``): θ is the pinion rotation in
the drive direction beyond the reference position at which ε is measured
(gear held at its ideal, conjugate-ratio position). The transmission error
along the line of action is TE_loa = λ_p θ; unloaded, the first point touches
at θ0 = min_i ε_i/r_i. The mesh stiffness is the secant k = F_static /
(loaded_te_loa − unloaded_te_loa), F_static = T/λ_p, so that the torsional
model's quasi-static deflection equals the loaded TE.

References
----------
.. [1] Conry T.F., Seireg A. (1973) A mathematical programming technique for
   the evaluation of load distribution and optimal modifications for gear
   systems. J. Eng. Industry 95(4):1115–1122. doi:10.1115/1.3438259
.. [2] Júdice J.J., Pires F.M. (1994) A block principal pivoting algorithm
   for large-scale strictly monotone linear complementarity problems.
   Computers & Operations Research 21(5):587–596.
   doi:10.1016/0305-0548(94)90106-6
.. [3] Murty K.G. (1974) Note on a Bard-type scheme for solving the
   complementarity problem. Opsearch 11:123–130.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from contact.errors import SpecError

__all__ = [
    "ContactCandidates",
    "LoadedContact",
    "LoadedContactError",
    "assemble_influence",
    "moment_arm",
    "solve_loaded_contact",
]


class LoadedContactError(SpecError):
    """Invalid input to the loaded contact solver, or a solve that did not converge."""


def moment_arm(points, directions, axis_point, axis_direction) -> np.ndarray:
    """Moment about an axis of unit forces along ``directions`` at ``points``.

    Parameters
    ----------
    points : array_like, shape (..., 3) [m]
        Points of application.
    directions : array_like, shape (..., 3) [-]
        Unit force directions.
    axis_point : array_like, shape (3,) [m]
        A point of the axis.
    axis_direction : array_like, shape (3,) [-]
        Axis direction (normalised here); positive rotation by the right-hand rule.

    Returns
    -------
    ndarray [m]
        ((x − o) × d)·â.

    Notes
    -----
    With d the outward normal of the pinion flank this is the rotation radius
    r_i of the compatibility equation: a pinion rotation θ about â moves the
    flank point by θ â × (x − o), whose component along the normal is θ r_i.
    The gear's normal force on the pinion, −F n, then has moment −F r_i. With
    d the unit sliding velocity of the pinion relative to the gear, it is the
    friction arm s_i: the friction force on the pinion, −μF d, has moment
    −μF s_i, so the driving torque balances Σ F_i (r_i + μ s_i) (seed 000,
    FLTCA equilibrium). On the coast flank in overrun (the gear driving the
    pinion forward) the tables pass s_i with the flank's sign
    (:func:`contact.tables_builder.sliding_friction_arm`).
    """
    a = np.asarray(axis_direction, float)
    a = a / np.linalg.norm(a)
    arm = np.asarray(points, float) - np.asarray(axis_point, float)
    return np.cross(arm, np.asarray(directions, float)) @ a


def assemble_influence(pair, *matrices) -> np.ndarray:
    """Combined influence matrix: the sum of compliances, coupled within a tooth pair only.

    Parameters
    ----------
    pair : array_like, shape (m,), int
        Tooth pair of each candidate point.
    *matrices : array_like, shape (m, m) [m/N]
        Compliance contributions evaluated at the candidate points (pinion and
        gear bending from :meth:`contact.fe_tooth.FlankCompliance.bending_at`,
        contact from :func:`contact.halfspace.cell_influence_matrix`).

    Returns
    -------
    ndarray, shape (m, m) [m/N]
        Σ matrices, with entries between different pairs set to zero (different
        teeth; the coupling through the rim is neglected).
    """
    pair = np.asarray(pair)
    total = np.sum([np.asarray(m, float) for m in matrices], axis=0)
    if total.shape != (pair.size, pair.size):
        raise LoadedContactError(
            f"assemble_influence: matrices of shape {total.shape}; expected ({pair.size}, "
            f"{pair.size}) for {pair.size} candidate points"
        )
    return np.where(pair[:, None] == pair[None, :], total, 0.0)


def _vector(name, value, m, *, positive=False, nonnegative=False) -> np.ndarray:
    arr = np.broadcast_to(np.asarray(value, float), (m,)).copy()
    if not np.isfinite(arr).all():
        raise LoadedContactError(f"ContactCandidates: key {name!r} contains NaN or inf")
    if positive and arr.min() <= 0.0:
        k = int(np.argmin(arr))
        raise LoadedContactError(
            f"ContactCandidates: key {name!r} = {arr[k]!r} at point {k}; allowed > 0"
        )
    if nonnegative and arr.min() < 0.0:
        k = int(np.argmin(arr))
        raise LoadedContactError(
            f"ContactCandidates: key {name!r} = {arr[k]!r} at point {k}; allowed >= 0"
        )
    return arr


@dataclass(frozen=True, eq=False)
class ContactCandidates:
    """Candidate contact points of all tooth pairs in mesh at one pinion angle.

    Attributes
    ----------
    points : ndarray, shape (m, 3) [m]
        Cell centres (in any fixed frame; used for the pairs' contact points).
    separation : ndarray, shape (m,) [m]
        Initial separation ε along the normal at the reference position.
    rotation_radius : ndarray, shape (m,) [m]
        r > 0: normal approach per unit pinion rotation (:func:`moment_arm`
        of the pinion flank's outward normal).
    cell_area : ndarray, shape (m,) [m²]
        Area of each cell (pressure = force / area).
    pair : ndarray, shape (m,), int
        Tooth-pair label of each point (e.g. −1, 0, 1).
    friction_arm : ndarray, shape (m,) [m]
        s: :func:`moment_arm` of the pinion's relative sliding direction
        (zeros: friction without moment).
    """

    points: np.ndarray
    separation: np.ndarray
    rotation_radius: np.ndarray
    cell_area: np.ndarray
    pair: np.ndarray
    friction_arm: np.ndarray | None = None

    def __post_init__(self):
        points = np.asarray(self.points, float)
        if points.ndim != 2 or points.shape[1] != 3 or points.shape[0] == 0:
            raise LoadedContactError(
                f"ContactCandidates: key 'points' has shape {points.shape}; expected (m, 3), m >= 1"
            )
        m = points.shape[0]
        object.__setattr__(self, "points", points)
        object.__setattr__(self, "separation", _vector("separation", self.separation, m))
        object.__setattr__(
            self,
            "rotation_radius",
            _vector("rotation_radius", self.rotation_radius, m, positive=True),
        )
        object.__setattr__(
            self, "cell_area", _vector("cell_area", self.cell_area, m, positive=True)
        )
        object.__setattr__(self, "pair", np.broadcast_to(np.asarray(self.pair, int), (m,)).copy())
        arm = 0.0 if self.friction_arm is None else self.friction_arm
        object.__setattr__(self, "friction_arm", _vector("friction_arm", arm, m))

    @property
    def size(self) -> int:
        """Number of candidate points m."""
        return self.points.shape[0]


@dataclass(frozen=True, eq=False)
class LoadedContact:
    """Solution of the loaded tooth contact at one pinion angle and torque.

    Attributes
    ----------
    force : ndarray, shape (m,) [N]
        Normal force of each candidate cell (>= 0).
    gap : ndarray, shape (m,) [m]
        Loaded separation y (0 where in contact).
    pressure : ndarray, shape (m,) [Pa]
        Mean pressure of each cell, force / cell area.
    rotation : float [rad]
        Pinion rotation θ beyond the reference position.
    unloaded_rotation : float [rad]
        θ0 = min ε/r at which the first point touches.
    torque : float [N·m]
        Pinion torque.
    pinion_radius : float [m]
        λ_p: directional rotation radius that converts to the line of action.
    pairs : ndarray, int
        Tooth-pair labels (sorted).
    pair_force : ndarray [N]
        Total normal force of each pair.
    pair_contact_point : ndarray, shape (n_pairs, 3) [m]
        Force-weighted centre of each pair's contact (NaN: pair not in contact).
    moment_residual : float [N·m]
        Σ F (r + μ s) − T.
    iterations : int
        Active-set iterations used.
    active : ndarray of bool, shape (m,)
        Cells carrying load (a warm start for the next torque at this angle).
    """

    force: np.ndarray
    gap: np.ndarray
    pressure: np.ndarray
    rotation: float
    unloaded_rotation: float
    torque: float
    pinion_radius: float
    pairs: np.ndarray
    pair_force: np.ndarray
    pair_contact_point: np.ndarray
    moment_residual: float
    iterations: int
    active: np.ndarray = field(repr=False)

    @property
    def total_force(self) -> float:
        """Sum of the normal forces [N]."""
        return float(self.force.sum())

    @property
    def load_share(self) -> np.ndarray:
        """Share of the total normal force carried by each pair [-] (sums to 1)."""
        return self.pair_force / self.pair_force.sum()

    @property
    def pairs_in_contact(self) -> int:
        """Number of tooth pairs that carry load."""
        return int(np.count_nonzero(self.pair_force > 0.0))

    @property
    def max_pressure(self) -> float:
        """Largest cell pressure [Pa]."""
        return float(self.pressure.max())

    @property
    def loaded_te_loa(self) -> float:
        """Loaded transmission error along the line of action, λ_p θ [m]."""
        return self.pinion_radius * self.rotation

    @property
    def unloaded_te_loa(self) -> float:
        """Unloaded transmission error along the line of action, λ_p θ0 [m]."""
        return self.pinion_radius * self.unloaded_rotation

    @property
    def approach(self) -> float:
        """Elastic approach along the line of action, λ_p (θ − θ0) [m]."""
        return self.loaded_te_loa - self.unloaded_te_loa

    @property
    def mesh_stiffness(self) -> float:
        """Secant mesh stiffness along the line of action, (T/λ_p) / approach [N/m]."""
        return self.torque / self.pinion_radius / self.approach


def _bordered_solve(a, eps, r, w, active):
    """Forces on the active set and θ from compatibility (y = 0 there) and equilibrium.

    All quantities scaled (see :func:`_pivoting`): [A_SS, −r_S; w_Sᵀ, 0] [F_S; θ] = [−ε_S; 1].
    """
    idx = np.flatnonzero(active)
    n = idx.size
    system = np.zeros((n + 1, n + 1))
    system[:n, :n] = a[np.ix_(idx, idx)]
    system[:n, n] = -r[idx]
    system[n, :n] = w[idx]
    rhs = np.append(-eps[idx], 1.0)
    solution = np.linalg.solve(system, rhs)
    force = np.zeros(a.shape[0])
    force[idx] = solution[:n]
    return force, solution[n]


def _pivoting(a, eps, r, w, active, limit, tol=1e-10):
    """Block principal pivoting with a least-index fallback on scaled quantities.

    Returns the forces, θ, the gaps y = A F + ε − r θ, the final active set and
    the number of iterations, or None when ``limit`` iterations did not suffice.
    """
    seen: set[bytes] = set()
    single_pivot = False
    for iteration in range(1, limit + 1):
        force, theta = _bordered_solve(a, eps, r, w, active)
        gap = a @ force + eps - r * theta
        negative_force = active & (force < -tol)
        negative_gap = ~active & (gap < -tol)
        infeasible = negative_force | negative_gap
        if not infeasible.any():
            return force, theta, gap, active, iteration
        seen.add(active.tobytes())
        block = (active & ~negative_force) | negative_gap
        single_pivot = single_pivot or block.tobytes() in seen or not block.any()
        if single_pivot:  # Murty's least-index rule: flip the first infeasible point
            k = int(np.argmax(infeasible))
            active = active.copy()
            active[k] = not active[k]
        else:
            active = block
    return None


def solve_loaded_contact(
    compliance,
    candidates: ContactCandidates,
    torque: float,
    *,
    pinion_radius: float,
    friction_coefficient=0.0,
    initial_active=None,
    max_iter: int | None = None,
) -> LoadedContact:
    """Load distribution, rigid rotation and loaded TE at one pinion angle and torque.

    Parameters
    ----------
    compliance : array_like, shape (m, m) [m/N]
        Combined influence matrix A (symmetric positive definite; see
        :func:`assemble_influence`).
    candidates : ContactCandidates
        Candidate points of all pairs in mesh.
    torque : float [N·m]
        Pinion torque T > 0 on the flank the candidates belong to.
    pinion_radius : float [m]
        λ_p, the mean directional rotation radius of the pinion (MeshTable's
        ``lambda_p_m``) for the line-of-action outputs.
    friction_coefficient : float or array_like, shape (m,) [-]
        μ >= 0 per point (constant until a tribology model supplies it).
    initial_active : array_like of bool, shape (m,), optional
        Starting active set (e.g. the solution at the neighbouring torque).
    max_iter : int, optional
        Active-set iterations allowed (default 10 m + 50).

    Returns
    -------
    LoadedContact

    Raises
    ------
    LoadedContactError
        Bad input (torque <= 0, shapes, friction locking r + μ s <= 0) or no
        convergence.

    Notes
    -----
    On an active set S the compatibility rows (y_S = 0) and the moment
    balance form one bordered linear system in (F_S, θ): this is the outer
    iteration on the approach, solved exactly (Newton on θ converges in one
    step while S holds). S is updated by block principal pivoting [2]_ (drop
    every negative force, add every negative gap); when a set repeats, the
    single least-index pivot of Murty [3]_ takes over, which cannot cycle.
    Unknowns are scaled (F by T/mean(r + μs), θ accordingly) so the
    tolerances are relative: forces and gaps are feasible to 1e-10 of their
    scales and the moment balance holds to rounding.
    """
    cand = candidates
    m = cand.size
    a = np.asarray(compliance, float)
    if a.shape != (m, m):
        raise LoadedContactError(
            f"solve_loaded_contact: compliance has shape {a.shape}; expected ({m}, {m})"
        )
    if not np.isfinite(a).all() or np.diag(a).min() <= 0.0:
        raise LoadedContactError(
            "solve_loaded_contact: compliance must be finite with a positive diagonal"
        )
    if not (np.isfinite(torque) and torque > 0.0):
        raise LoadedContactError(
            f"solve_loaded_contact: torque = {torque!r} N·m; allowed > 0 (a negative torque "
            "loads the other flank: pass that flank's candidates with the torque's magnitude; "
            "zero torque is the unloaded TCA)"
        )
    if not (np.isfinite(pinion_radius) and pinion_radius > 0.0):
        raise LoadedContactError(
            f"solve_loaded_contact: pinion_radius = {pinion_radius!r} m; allowed > 0"
        )
    mu = _vector("friction_coefficient", friction_coefficient, m, nonnegative=True)
    r = cand.rotation_radius
    w = r + mu * cand.friction_arm
    if w.min() <= 0.0:
        k = int(np.argmin(w))
        raise LoadedContactError(
            f"solve_loaded_contact: at point {k} the friction moment cancels the normal force's "
            f"(r + μ s = {w[k]:.3e} m <= 0; μ = {mu[k]:.3g}): self-locking contact"
        )
    eps = cand.separation
    ratio = eps / r
    first = int(np.argmin(ratio))
    theta0 = float(ratio[first])

    # Scales: forces by T/mean(w), gaps by mean(diag A) times that, θ by gap/mean(r).
    a_ref = float(np.mean(np.diag(a)))
    f_ref = torque / float(w.mean())
    gap_ref = a_ref * f_ref
    r_ref = float(r.mean())
    if initial_active is None:
        active = np.zeros(m, bool)
    else:
        active = np.asarray(initial_active, bool).copy()
        if active.shape != (m,):
            raise LoadedContactError(
                f"solve_loaded_contact: initial_active has shape {active.shape}; expected ({m},)"
            )
    if not active.any():
        active[first] = True
    limit = 10 * m + 50 if max_iter is None else max_iter
    result = _pivoting(a / a_ref, eps / gap_ref, r / r_ref, w / float(w.mean()), active, limit)
    if result is None:
        raise LoadedContactError(
            f"solve_loaded_contact: no convergence in {limit} active-set iterations (m = {m}); "
            "check that the compliance is symmetric positive definite"
        )
    force, theta, gap, active, iterations = result
    force = np.maximum(force, 0.0) * f_ref
    theta = theta * gap_ref / r_ref
    gap = np.where(active, 0.0, np.maximum(gap, 0.0) * gap_ref)
    pairs, index = np.unique(cand.pair, return_inverse=True)
    pair_force = np.bincount(index, weights=force, minlength=pairs.size)
    weighted = np.stack(
        [
            np.bincount(index, weights=force * cand.points[:, c], minlength=pairs.size)
            for c in range(3)
        ],
        axis=1,
    )
    with np.errstate(invalid="ignore", divide="ignore"):
        centre = np.where(pair_force[:, None] > 0.0, weighted / pair_force[:, None], np.nan)
    return LoadedContact(
        force=force,
        gap=gap,
        pressure=force / cand.cell_area,
        rotation=float(theta),
        unloaded_rotation=theta0,
        torque=float(torque),
        pinion_radius=float(pinion_radius),
        pairs=pairs,
        pair_force=pair_force,
        pair_contact_point=centre,
        moment_residual=float(force @ w - torque),
        iterations=iterations,
        active=active & (force > 0.0),
    )
