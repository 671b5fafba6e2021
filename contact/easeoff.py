"""Conjugate pinion, ease-off maps and ease-off synthesis (seed 002).

* The **conjugate pinion** of a flank pair is the envelope of the gear flank
  in the pinion frame under the ideal ratio ``phi2 = phi1 N1/N2`` (Litvin &
  Fuentes 2004, 6.1): it meshes with zero transmission error along lines.
  Its parameters are the gear flank's ``(u, v)``; ``psi`` is the pinion
  rotation (from the flank's reference) at which that gear point is in contact.
* The **ease-off** of a pinion flank is its normal distance from the
  conjugate pinion, measured along the conjugate's normal line from each
  conjugate point, positive where material is removed (relief).
* **Ease-off synthesis** builds the modified pinion ``R1g = R1 + delta1 N1``
  (seed 002), ``N1`` the unit normal pointing into the pinion tooth (so a
  positive ``delta1`` is relief), with
  ``delta1 = rho_n(psi) TE1(psi) + C(eta)``:

  - ``TE1(psi) = eps0 + eps1 psi + eps2 psi^2 + eps3 <lambda1 - psi>^2
    + eps4 <psi - lambda2>^2`` [rad of pinion] is the predesigned TE of the
    contact line that is in mesh at roll ``psi`` (``<x> = max(x, 0)``) and
    ``rho_n = |n . (z1 x r)|`` the normal rotation radius, so that a rigid
    pinion rotation ``TE1`` restores contact on that line;
  - ``C(eta) = d1 <eta - q1>^2 + d2 <q2 - eta>^2`` is the parabolic
    contact-line relief, ``eta`` the coordinate along the direction ``theta_a``
    in the pinion axial section (from the axis direction towards the top),
    measured from the mean point.

  Seed 002 names the parameters (eps0...eps4, lambda1, lambda2; d1, d2, q1,
  q2, theta_a) but not their formulas; the definitions above are this
  module's.

References
----------
.. [1] Litvin, F. L., Fuentes, A., Gear Geometry and Applied Theory, 2nd ed.,
   Cambridge University Press, 2004, 6.1 and 9.
.. [2] Seed 002: ease-off topography R1g = delta1 N1 + R1 and its parameters.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from contact.gearset import EaseOffSpec
from contact.surfaces import (
    Enveloped,
    GeneratedSurface,
    HypoidGeometry,
    Patch,
    conjugate_pinion,
    continuation,
    normal_differences,
    normal_line_intersection,
    offset_along_normal,
)

__all__ = [
    "conjugate_pinion",
    "ease_off",
    "EaseOffMap",
    "ModifiedPinion",
    "synthesize_ease_off",
    "ease_off_relief",
]


@dataclass(frozen=True)
class EaseOffMap:
    """Ease-off of a pinion flank over the mates of the gear's active flank (SI).

    The grid is the gear's active-flank grid (toe to heel x root to top of the
    gear); each node's conjugate pinion point is given with its pinion
    axial-section coordinates ``(rho, z)``.

    Attributes
    ----------
    rho, z : ndarray (n_length, n_depth) [m]
        Pinion axial-section coordinates of the conjugate points.
    ease_off : ndarray [m]
        Normal distance from the conjugate flank, positive = relief; NaN where
        the conjugate normal line does not meet the measured flank.
    conjugate_parameters : tuple of ndarray
        ``(u, v, psi)`` of the conjugate points (gear flank parameters and roll).
    conjugate_points, conjugate_normals : ndarray (..., 3)
        Conjugate flank in the pinion body frame (normals out of the tooth).
    """

    rho: np.ndarray
    z: np.ndarray
    ease_off: np.ndarray
    conjugate_parameters: tuple
    conjugate_points: np.ndarray
    conjugate_normals: np.ndarray


def ease_off(
    geometry: HypoidGeometry, flank: str, pinion=None, *, n_length: int = 15, n_depth: int = 9
) -> EaseOffMap:
    """Ease-off map of a pinion flank relative to the conjugate pinion.

    Parameters
    ----------
    geometry : HypoidGeometry
    flank : {"drive", "coast"}
    pinion : GeneratedSurface or ModifiedPinion, optional
        The flank to measure: the machine-generated pinion (default) or a
        flank parametrised like the conjugate (:func:`conjugate_pinion`,
        :func:`synthesize_ease_off`).
    n_length, n_depth : int
        Grid size over the gear's active flank.

    Notes
    -----
    At each conjugate point ``R`` with outward normal ``n`` the line
    ``R + t n`` is intersected with the pinion flank; the ease-off is ``-t``.
    """
    fp = geometry.flank(flank)
    pinion = fp.pinion_surface if pinion is None else pinion
    u, v, psi, cpatch = geometry.conjugate_grid(flank, n_length, n_depth)
    mid = (n_length // 2, n_depth // 2)
    if pinion is fp.pinion_surface:
        start = (0.0, *fp.pinion_mean_parameters)
    else:  # a conjugate-parametrised flank (conjugate or ease-off modified)
        start = (0.0, u[mid], v[mid], psi[mid])

    def solve_at(idx, guess):
        t, uu, vv, pp, _ = normal_line_intersection(
            pinion, cpatch.r[idx], cpatch.n[idx], *guess[1:], strict=False
        )
        return t, uu, vv, pp

    t, *_ = continuation(u.shape, solve_at, start)
    rho = np.hypot(cpatch.r[..., 0], cpatch.r[..., 1])
    return EaseOffMap(
        rho=rho,
        z=cpatch.r[..., 2],
        ease_off=-t,
        conjugate_parameters=(u, v, psi),
        conjugate_points=cpatch.r,
        conjugate_normals=cpatch.n,
    )


def ease_off_relief(spec: EaseOffSpec, psi, eta, normal_radius):
    """Seed-002 ease-off ``delta1`` [m] and its partial derivatives.

    Parameters
    ----------
    spec : EaseOffSpec
    psi : array_like [rad]
        Conjugate roll of the point.
    eta : array_like [m]
        Contact-line coordinate of the point.
    normal_radius : array_like [m]
        ``rho_n = |n . (z1 x r)|``.

    Returns
    -------
    (delta, d_delta_d_psi, d_delta_d_eta, d_delta_d_rho_n)

    Notes
    -----
    ``delta1 = rho_n TE1(psi) + d1 <eta - q1>^2 + d2 <q2 - eta>^2`` (module docstring).
    """
    psi, eta = np.asarray(psi, float), np.asarray(eta, float)
    lo = np.maximum(spec.lambda1 - psi, 0.0)
    hi = np.maximum(psi - spec.lambda2, 0.0)
    te = spec.eps0 + spec.eps1 * psi + spec.eps2 * psi**2 + spec.eps3 * lo**2 + spec.eps4 * hi**2
    dte = spec.eps1 + 2.0 * spec.eps2 * psi - 2.0 * spec.eps3 * lo + 2.0 * spec.eps4 * hi
    heel = np.maximum(eta - spec.q1, 0.0)
    toe = np.maximum(spec.q2 - eta, 0.0)
    line = spec.d1 * heel**2 + spec.d2 * toe**2
    dline = 2.0 * spec.d1 * heel - 2.0 * spec.d2 * toe
    return normal_radius * te + line, normal_radius * dte, dline, te


@dataclass(frozen=True)
class ModifiedPinion:
    """Ease-off-synthesized pinion ``R1g = R1 - delta1 n`` over the conjugate's parameters.

    ``n`` is the conjugate's outward normal, so ``-n`` is seed 002's ``N1``.
    :meth:`evaluate` returns points, exact unit normals and exact first
    derivatives ``r_u, r_v``; ``n_u, n_v`` are central differences of the
    exact normal (step 1e-7 of the parameter scale).
    """

    conjugate: GeneratedSurface
    spec: EaseOffSpec
    mean_axial: tuple

    def _relief_terms(self, env: Enveloped):
        p = env.patch
        rho = np.hypot(p.r[..., 0], p.r[..., 1])
        c, s = math.cos(self.spec.theta_a), math.sin(self.spec.theta_a)
        rho_m, z_m = self.mean_axial
        eta = (p.r[..., 2] - z_m) * c + (rho - rho_m) * s
        zc = np.zeros(p.r.shape)
        zc[..., 2] = 1.0
        zxr = np.cross(zc, p.r)
        rho_n = np.abs(np.sum(p.n * zxr, -1))
        sign = np.sign(np.sum(p.n * zxr, -1))
        delta, d_psi, d_eta, d_rn = ease_off_relief(self.spec, env.psi, eta, rho_n)

        def d_of(dr, dn):
            d_rho = (p.r[..., 0] * dr[..., 0] + p.r[..., 1] * dr[..., 1]) / rho
            d_eta_ = dr[..., 2] * c + d_rho * s
            d_rho_n = sign * (np.sum(dn * zxr, -1) + np.sum(p.n * np.cross(zc, dr), -1))
            return d_eta_, d_rho_n

        return delta, d_psi, d_eta, d_rn, d_of

    def _patch_exact(self, env: Enveloped, psi_u, psi_v):
        p = env.patch
        delta, d_psi, d_eta, d_rn, d_of = self._relief_terms(env)
        eu, nu_ = d_of(p.r_u, p.n_u)
        ev, nv_ = d_of(p.r_v, p.n_v)
        delta_u = d_psi * psi_u + d_eta * eu + d_rn * nu_
        delta_v = d_psi * psi_v + d_eta * ev + d_rn * nv_
        return (*offset_along_normal(p, delta, delta_u, delta_v), delta)

    def _env_with_rates(self, u, v, psi0):
        env = self.conjugate.evaluate(u, v, psi0)
        terms = GeneratedSurface._terms(self.conjugate.tool(u, v), self.conjugate.motion, env.psi)
        return env, -terms["f_u"] / terms["f_psi"], -terms["f_v"] / terms["f_psi"]

    def relief(self, u, v, psi0=0.0):
        """``delta1`` [m] at conjugate parameters ``(u, v)``."""
        env, _, _ = self._env_with_rates(u, v, psi0)
        return self._relief_terms(env)[0]

    def evaluate(self, u, v, psi0=0.0) -> Enveloped:
        """Modified flank at conjugate parameters ``(u, v)`` (``psi`` = conjugate roll)."""
        env, psi_u, psi_v = self._env_with_rates(u, v, psi0)
        r, n, r_u, r_v, _ = self._patch_exact(env, psi_u, psi_v)
        n_u, n_v = normal_differences(
            lambda uu, vv: self._patch_exact(*self._env_with_rates(uu, vv, env.psi))[1], u, v
        )
        return Enveloped(
            patch=Patch(r=r, n=n, r_u=r_u, r_v=r_v, n_u=n_u, n_v=n_v), psi=env.psi, f_psi=env.f_psi
        )

    def patch(self, u, v, psi=0.0) -> Patch:
        """The modified flank as a :class:`Patch`."""
        return self.evaluate(u, v, psi).patch


def synthesize_ease_off(
    geometry: HypoidGeometry, flank: str, spec: EaseOffSpec | None = None
) -> ModifiedPinion:
    """Pinion flank with the seed-002 ease-off ``spec`` applied to the conjugate.

    Parameters
    ----------
    geometry : HypoidGeometry
    flank : {"drive", "coast"}
    spec : EaseOffSpec, optional
        Default: the gear set's ``[easeoff]`` table (zero ease-off if absent).
    """
    spec = spec or geometry.gearset.easeoff or EaseOffSpec()
    fp = geometry.flank(flank)
    to_body = np.linalg.inv(geometry.assembly.pinion_rotation(fp.pinion_rotation))
    m = to_body[:3, :3] @ fp.mean_point + to_body[:3, 3]
    return ModifiedPinion(
        conjugate=conjugate_pinion(geometry, flank),
        spec=spec,
        mean_axial=(float(np.hypot(m[0], m[1])), float(m[2])),
    )
