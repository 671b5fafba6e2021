"""Computed MeshTables: unloaded TCA, FE tooth compliance and loaded TCA per pinion angle × torque.

The pipeline of one flank (drive or coast):

1. **Teeth.** Both members' flanks are sampled on their axial sections
   (:func:`contact.tca.member_flank`); the loaded flank and the other flank of
   the same tooth make a :class:`contact.flank.ToothGeometry` on a rim slab
   whose depth is ``rim_depth_factor`` times the mean whole depth (the blank
   data give no rim; 1 by default) and whose root land is half the root space
   width of the blank. The FE model of :mod:`contact.fe_tooth` gives each
   tooth's flank compliance (bending, shear, base rotation, rim), cached on
   disk by content hash.
2. **Contact cells.** A fixed grid of cells covers the pinion's active flank;
   cells in the pinion's fillet (not cut by the straight blade) never carry
   load.
3. **Separations.** At a pinion angle, pair ``j`` (which reaches its mean
   point ``j`` pitches later than the reference pair) is the reference pair at
   its roll; each cell's normal line meets the gear flank at the separation
   ε (:func:`contact.tca.separation`), with the gear at the ideal ratio,
   plus the pinion relief of the gear set's ``[relief]`` at the cell
   (:func:`pinion_relief`). Cells whose mate falls off the gear's active flank
   are out of contact.
4. **Loaded contact.** Candidates are the cells that a rigid pinion rotation
   up to the loaded rotation could close; the influence matrix is pinion
   bending + gear bending (FE, interpolated at the cells and at their mates) +
   the half-space contact compliance of the cells; the Conry–Seireg problem is
   solved by :func:`contact.ltca.solve_loaded_contact`. Excluded cells are
   checked to stay open at the solution (the candidate set is exact).
5. **Table.** Loaded and unloaded TE along the line of action, the secant mesh
   stiffness ``k = (T/λ_p) / (TE_loa,loaded − TE_loa,unloaded)`` and, per
   pair, load share, contact centre and normal, rotation radii, sliding and
   entrainment velocity, relative radii, Hertz semi-axes (those of a line
   contact, flagged, where the flanks close no ellipse: :func:`contact_ellipse`)
   and the largest cell pressure. :func:`build_mesh_table` assembles both flanks into a
   :class:`contact.meshtable.MeshTable` with ``source = "computed"``.

Conventions: torques are pinion torque magnitudes [N·m] in tables; the
lower-level :func:`solve_angle` takes signed pinion torques (positive loads
the drive flank, negative the coast flank). The pinion angle is measured from
the drive flank's reference (mean-point contact of the reference pair).
Along the line of action ``TE_loa = flank_sign λ_p θ`` with θ the pinion
rotation that closes the loaded flank (forward on the drive flank, backward on
the coast flank), so that ``loaded_te_loa = e + flank_sign T/(λ_p k)``
(docs/architecture.md). λ_p is the rotation radius at the drive flank's
mean point on both flanks (the table's single ``lambda_p_m``): ``k λ_p²`` is
each flank's torsional stiffness and the TE in gear angle is exact, while
along the coast flank's own line of action (its mean-point radius, attribute
``coast_rotation_radius_m``) the stiffness is ``k (λ_p/r_coast)²``, the figure
``tables-summary.json`` reports per face width. At zero torque the table
holds the limit T → 0 of the discretised contact: the stiffness of first
contact, loaded TE equal to the unloaded TE.

References
----------
.. [1] Conry T.F., Seireg A. (1973) J. Eng. Industry 95(4):1115–1122
   (loaded contact as a mathematical program). doi:10.1115/1.3438259
.. [2] Seed 001: FEM-based LTCA outputs (mesh force, loaded TE, stiffness,
   contact ratio) and their trends with load.
.. [3] Seed 002: mesh stiffness K = F/δ along the line of action.
.. [4] Seed 000: system deflection → misalignment → loaded contact (FLTCA).
.. [5] ISO 10300-1:2014, effective face width b_eff = 0.85 b.
"""

from __future__ import annotations

import dataclasses
import json
import math
import time
import warnings
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from contact.errors import SpecError, unknown_name_error
from contact.fe_tooth import FlankCompliance, ToothMeshSettings, tooth_compliance
from contact.flank import FlankCells, ToothGeometry
from contact.gearset import to_file_units
from contact.halfspace import cell_influence_matrix
from contact.ltca import (
    ContactCandidates,
    LoadedContact,
    assemble_influence,
    moment_arm,
    solve_loaded_contact,
)
from contact.meshtable import FLANK_CONVENTION, FLANK_SIGN, FLANKS, VARIABLES, MeshTable
from contact.misalignment import Misalignment, MisalignmentTable
from contact.surfaces import (
    Enveloped,
    HypoidGeometry,
    Patch,
    normal_differences,
    offset_along_normal,
)
from contact.tca import (
    MemberFlank,
    NoContactError,
    TCAError,
    cone_coordinates,
    member_flank,
    misaligned,
    second_order_contact,
    separation,
)
from contact.tribology.hertz import hertz_point_contact, reduced_modulus

__all__ = [
    "AngleSolution",
    "ContactEllipse",
    "EdgeContactWarning",
    "FlankModel",
    "FlankResults",
    "GeometryError",
    "LineContactWarning",
    "TableSettings",
    "TablesResult",
    "build_mesh_table",
    "check_misalignment",
    "compute_flank",
    "contact_ellipse",
    "flank_model",
    "hypoid_tooth",
    "pinion_relief",
    "RelievedPinion",
    "sliding_friction_arm",
    "solve_angle",
    "torque_levels",
]

#: ISO 10300-1 effective face width factor b_eff / b without a known pattern [5]_.
EFFECTIVE_FACE_WIDTH_FACTOR = 0.85
#: Pairs further than this many pitches of roll from their mean point are out of mesh.
_MAX_PAIR_ROLL = 2.0
#: Mesh stiffness per face width [N/m per m] used for the first guess of the loaded rotation.
_STIFFNESS_GUESS = 2.0e10  # 20 N/(mm·µm)
#: Largest rigid closure of first contact along the line of action, in mean normal modules.
_MAX_RIGID_SHIFT = 0.5
#: Torque of the zero-torque limit, relative to the largest torque.
_ZERO_TORQUE_FRACTION = 1e-6


class GeometryError(SpecError):
    """The gear set's geometry failed validation or cannot feed the contact analysis."""


class EdgeContactWarning(UserWarning):
    """Part of the load sits on a flank edge (tip, root limit, toe or heel)."""


class LineContactWarning(UserWarning):
    """A loaded pair closes no Hertz ellipse: its semi-axes are those of a line contact."""


@dataclass(frozen=True)
class TableSettings:
    """Resolution, material and modelling choices of a computed table.

    Attributes
    ----------
    angles : int
        Pinion angles per mesh period (uniform).
    contact_rows, contact_columns : int
        Contact cells over the pinion's active flank: along the profile and
        along the face.
    flank_fillet_rows, flank_active_rows, flank_columns : int
        Grid of each member's flank (:func:`contact.tca.member_flank`).
    fe_mesh : ToothMeshSettings
        FE mesh of each tooth (default: the converged mesh of
        ``docs/fe_convergence.md``).
    profile_stations, length_stations : int
        FE load stations over the active flank.
    young : float [Pa]
        Young's modulus of both members.
    poisson : float [-]
        Poisson's ratio of both members.
    rim_depth_factor : float [-]
        Rim slab depth below the root line, in mean whole depths (> 0).
    friction_coefficient : float [-]
        Constant μ >= 0 in the moment balance (seed 000 FLTCA). Both flanks
        slide as in forward rotation, the way ``drivetrain`` uses the tables:
        the pinion drives the gear on the drive flank, the gear drives the
        pinion on the coast flank (overrun), so friction adds to the pinion
        torque of the drive flank and takes from that of the coast flank
        (:func:`sliding_friction_arm`).
    edge_load_share : float [-]
        Share of the mesh force on edge cells above which an angle is flagged
        as edge contact.
    cache : bool
        Use the disk cache of the FE compliance.
    """

    angles: int = 32
    contact_rows: int = 40
    contact_columns: int = 64
    flank_fillet_rows: int = 3
    flank_active_rows: int = 12
    flank_columns: int = 17
    fe_mesh: ToothMeshSettings = ToothMeshSettings()
    profile_stations: int = 7
    length_stations: int = 10
    young: float = 210e9
    poisson: float = 0.3
    rim_depth_factor: float = 1.0
    friction_coefficient: float = 0.0
    edge_load_share: float = 0.05
    cache: bool = True

    def __post_init__(self):
        for name, low in (
            ("angles", 4),
            ("contact_rows", 4),
            ("contact_columns", 4),
            ("flank_fillet_rows", 1),
            ("flank_active_rows", 3),
            ("flank_columns", 3),
            ("profile_stations", 2),
            ("length_stations", 2),
        ):
            value = getattr(self, name)
            if not isinstance(value, int) or value < low:
                raise SpecError(f"TableSettings: {name} = {value!r}; allowed integer >= {low}")
        for name, ok, allowed in (
            ("young", self.young > 0, "> 0 Pa"),
            ("poisson", 0 < self.poisson < 0.5, "0 < poisson < 0.5"),
            ("rim_depth_factor", self.rim_depth_factor > 0, "> 0"),
            ("friction_coefficient", self.friction_coefficient >= 0, ">= 0"),
            ("edge_load_share", 0 < self.edge_load_share <= 1, "0 < share <= 1"),
        ):
            value = getattr(self, name)
            if not (math.isfinite(value) and ok):
                raise SpecError(f"TableSettings: {name} = {value!r}; allowed {allowed}")

    def to_dict(self) -> dict:
        """Plain-JSON settings (SI values, keys as the attributes)."""
        out = dataclasses.asdict(self)
        out["fe_mesh"] = dataclasses.asdict(self.fe_mesh)
        return out


# --------------------------------------------------------------------------- teeth


def hypoid_tooth(
    loaded: MemberFlank, opposite: MemberFlank, teeth: int, rim_depth: float
) -> ToothGeometry:
    """One tooth of a hypoid member as a solid for the FE model.

    Parameters
    ----------
    loaded : MemberFlank
        The flank whose compliance is wanted.
    opposite : MemberFlank
        The member's other flank (any tooth; it is turned onto the same tooth).
    teeth : int
        Number of teeth of the member.
    rim_depth : float [m]
        Depth of the rim slab below the root line.

    Returns
    -------
    ToothGeometry
        ``root_land`` is half the space width at the root line (mean over the
        face): ``(rho_root 2 pi/N - s_root) / 2`` with ``s_root`` the arc tooth
        thickness between the two flanks' root nodes.

    Raises
    ------
    GeometryError
        No turn of the other flank by whole pitches lies behind the loaded
        flank everywhere, or the root space width is not positive.
    """
    pitch = 2.0 * math.pi / teeth
    base = loaded.grid
    best = None
    for k in (-1, 0, 1):
        turned = opposite.rotated(k * pitch)
        inward = -np.einsum("ijk,ijk->ij", turned.points - base.points, base.normals)
        if inward.min() > 0.0 and (best is None or inward.mean() < best[0]):
            best = (inward.mean(), turned)
    label = f"{loaded.member} {loaded.flank} tooth"
    if best is None:
        raise GeometryError(
            f"{label}: the {opposite.flank} flank does not bound the tooth behind the "
            f"{loaded.flank} flank (overlapping or pointed tooth)"
        )
    turned = best[1]
    root_l = base.points[0, :, 0] + 1j * base.points[0, :, 1]  # root nodes as x + iy
    root_o = turned.points[0, :, 0] + 1j * turned.points[0, :, 1]
    thickness = np.abs(np.angle(root_l / root_o))  # angle between the flanks [rad]
    land = 0.5 * np.abs(root_l) * (pitch - thickness)
    if land.min() <= 0.0:
        raise GeometryError(f"{label}: no space between the teeth at the root line")
    return ToothGeometry(base, turned, rim_depth=float(rim_depth), root_land=float(land.mean()))


@dataclass(frozen=True, eq=False)
class FlankModel:
    """The angle-, torque- and misalignment-independent part of a flank's loaded contact.

    Attributes
    ----------
    geometry : HypoidGeometry
        Nominal mounting.
    flank : str
    settings : TableSettings
    pinion, gear : MemberFlank
        The loaded flanks of both members.
    pinion_compliance, gear_compliance : FlankCompliance
    cells : FlankCells
        Contact cells on the pinion flank (``contact_rows x contact_columns``,
        profile index major), body frame.
    generated : ndarray (m,) of bool
        Cells on the straight-blade part of the pinion flank.
    pinion_weights : ndarray (m, n_stations)
        Interpolation of the pinion compliance at the cells.
    lambda_p : float [m]
        Pinion rotation radius of the drive flank's mean point: the table's
        mean directional radius.
    e_reduced : float [Pa]
        Reduced modulus E' of the pair.
    fe_seconds : float [s]
        Wall time of the FE compliance (cache read or build).
    relief : ndarray (m,) [m]
        Depth removed from the pinion flank at the cells by the gear set's
        ``[relief]`` (:func:`pinion_relief`; zeros without it), added to every
        separation.
    """

    geometry: HypoidGeometry
    flank: str
    settings: TableSettings
    pinion: MemberFlank
    gear: MemberFlank
    pinion_compliance: FlankCompliance
    gear_compliance: FlankCompliance
    cells: FlankCells
    generated: np.ndarray
    pinion_weights: np.ndarray
    lambda_p: float
    e_reduced: float
    fe_seconds: float
    relief: np.ndarray

    @property
    def sign(self) -> int:
        """+1 on the drive flank, −1 on the coast flank."""
        return FLANK_SIGN[self.flank]

    @property
    def pitch(self) -> float:
        """Angular pitch of the pinion [rad]."""
        return 2.0 * math.pi / self.geometry.gearset.blank.pinion_teeth

    @property
    def reference_angle(self) -> float:
        """Pinion angle [rad] of this flank's mean-point contact (from the drive reference)."""
        return float(self.geometry.flank(self.flank).pinion_rotation)

    @property
    def cell_grid(self) -> tuple[int, int]:
        """(rows, columns) of the contact cells."""
        return self.settings.contact_rows, self.settings.contact_columns

    @property
    def effective_face_width(self) -> float:
        """ISO 10300 effective face width 0.85 b of the gear [m]."""
        return EFFECTIVE_FACE_WIDTH_FACTOR * self.geometry.gearset.blank.gear_face_width


def pinion_relief(spec, section, points) -> np.ndarray:
    """Depth removed from the pinion flank by root, tip and end relief [m].

    Parameters
    ----------
    spec : contact.gearset.ReliefSpec or None
        Amounts and extents; None gives zeros.
    section : contact.surfaces.AxialSection
        The pinion's axial section (``HypoidGeometry.pinion_section``).
    points : array_like (..., 3) [m]
        Points of the pinion flank in its body frame.

    Returns
    -------
    ndarray (...) [m]
        ``δ = C_r <1 − (h − h_w)/L_r>² + C_t <1 − (h_a − h)/L_t>²
        + C_e (<1 − (R − R_i)/L_e>² + <1 − (R_e − R)/L_e>²)`` with
        ``<x> = max(x, 0)``, ``(R, h)`` the cone distance and height of the
        point in the axial section (:func:`contact.tca.cone_coordinates`),
        ``h_w = −h_f + c`` the working-depth limit, ``h_a`` the face cone and
        ``R_i``, ``R_e`` the inner and outer cone distances at the point's
        section.

    Notes
    -----
    Each term is a parabola that leaves the generated flank with zero slope
    and removes its amount ``C`` at the edge (root: the working-depth limit,
    where the gear's tip edge meets the pinion; tip: the pinion's face cone;
    ends: toe and heel). The relief is a normal depth on the pinion, so it adds
    to the separation of the pinion's cell from its mate to first order in
    ``δ`` (micrometres against millimetre curvature radii).
    """
    return _relief_and_slopes(spec, section, points)[0]


def _relief_and_slopes(spec, section, points):
    """``(δ, ∂δ/∂R, ∂δ/∂h)`` of :func:`pinion_relief` at body-frame points [m, -, -]."""
    points = np.asarray(points, dtype=float)
    if spec is None:
        zeros = np.zeros(points.shape[:-1])
        return zeros, zeros, zeros
    big_r, h = cone_coordinates(section, points)
    delta, d_r, d_h = np.zeros(big_r.shape), np.zeros(big_r.shape), np.zeros(big_r.shape)

    def ramp(amount, distance, extent, distance_r, distance_h):
        # C <1 − s/L>² and its derivatives through s(R, h) = distance
        if amount == 0.0:
            return
        left = np.maximum(1.0 - distance / extent, 0.0)
        slope = -2.0 * amount * left / extent
        delta[...] += amount * left**2
        d_r[...] += slope * distance_r
        d_h[...] += slope * distance_h

    tan_f, tan_a = math.tan(section.dedendum_angle), math.tan(section.addendum_angle)
    working = -section.dedendum(big_r) + section.clearance
    ramp(spec.root_relief, h - working, spec.root_relief_height, tan_f, 1.0)
    ramp(spec.tip_relief, section.addendum(big_r) - h, spec.tip_relief_height, tan_a, -1.0)
    ramp(spec.end_relief, big_r - section.inner_cone_distance, spec.end_relief_length, 1.0, 0.0)
    ramp(spec.end_relief, section.outer_cone_distance - big_r, spec.end_relief_length, -1.0, 0.0)
    return delta, d_r, d_h


def _relief_gradient(spec, section, points):
    """``(δ, ∇δ)`` at body-frame points: δ [m] and its gradient (..., 3) [-]."""
    points = np.asarray(points, dtype=float)
    delta, d_r, d_h = _relief_and_slopes(spec, section, points)
    rho = np.hypot(points[..., 0], points[..., 1])
    radial = np.zeros(points.shape)
    radial[..., 0], radial[..., 1] = points[..., 0] / rho, points[..., 1] / rho
    axial = np.zeros(points.shape)
    axial[..., 2] = 1.0
    d = section.pitch_angle
    grad_r = math.sin(d) * radial + math.cos(d) * axial  # ∇R
    grad_h = math.cos(d) * radial - math.sin(d) * axial  # ∇h
    return delta, d_r[..., None] * grad_r + d_h[..., None] * grad_h


@dataclass(frozen=True)
class RelievedPinion:
    """A pinion flank with the gear set's relief removed: ``r' = r − δ(r)·n``.

    Wraps a pinion surface (e.g. the machine-generated one) so that the
    unloaded TCA (:func:`contact.tca.unloaded_tca` with ``pinion_surface=``)
    meshes the relieved flank that the loaded contact's separations describe.
    ``n`` is the base surface's outward unit normal and ``δ`` is
    :func:`pinion_relief` at the base point.

    Attributes
    ----------
    surface : GeneratedSurface
        Base pinion flank, body frame.
    spec : contact.gearset.ReliefSpec
    section : contact.surfaces.AxialSection
        The pinion's axial section.

    Notes
    -----
    ``r_u' = r_u − (∇δ·r_u)·n − δ·n_u`` (and alike in ``v``) with the exact
    gradient of ``δ`` through the cone coordinates; ``n_u``, ``n_v`` are
    central differences of the exact normal of the relieved surface
    (:func:`contact.surfaces.normal_differences`), as for
    :class:`contact.easeoff.ModifiedPinion`.
    """

    surface: object
    spec: object
    section: object

    @property
    def blade_start(self) -> float:
        """The base surface's first straight-blade parameter [m]."""
        return getattr(self.surface, "blade_start", -math.inf)

    def _exact(self, env: Enveloped):
        p = env.patch
        delta, gradient = _relief_gradient(self.spec, self.section, p.r)
        d_u, d_v = np.sum(gradient * p.r_u, -1), np.sum(gradient * p.r_v, -1)
        return offset_along_normal(p, delta, d_u, d_v)

    def relief(self, u, v, psi0=0.0) -> np.ndarray:
        """``δ`` [m] at the base parameters ``(u, v)``."""
        return pinion_relief(self.spec, self.section, self.surface.evaluate(u, v, psi0).patch.r)

    def evaluate(self, u, v, psi0=0.0) -> Enveloped:
        """The relieved flank at the base parameters (``psi`` the base's generating roll)."""
        env = self.surface.evaluate(u, v, psi0)
        r, n, r_u, r_v = self._exact(env)
        n_u, n_v = normal_differences(
            lambda uu, vv: self._exact(self.surface.evaluate(uu, vv, env.psi))[1], u, v
        )
        return Enveloped(
            patch=Patch(r=r, n=n, r_u=r_u, r_v=r_v, n_u=n_u, n_v=n_v), psi=env.psi, f_psi=env.f_psi
        )

    def patch(self, u, v, psi=0.0) -> Patch:
        """The relieved flank as a :class:`contact.surfaces.Patch`."""
        return self.evaluate(u, v, psi).patch


def mean_point_rotation_radius(geometry: HypoidGeometry, flank: str = "drive") -> float:
    """Pinion rotation radius [m] at a flank's mean point (the drive flank's: λ_p of the tables).

    ``σ ((x_m - O1) x n1) . omega_1`` with ``n1`` the pinion normal (opposite
    to the gear's mean normal) and ``σ`` the flank sign;
    :func:`contact.ltca.moment_arm`.
    """
    fp, asm = geometry.flank(flank), geometry.assembly
    arm = moment_arm(fp.mean_point, -fp.mean_normal, asm.pinion_origin, asm.pinion_omega)
    return float(FLANK_SIGN[flank] * arm)


def flank_model(
    geometry: HypoidGeometry, flank: str, settings: TableSettings = TableSettings()
) -> FlankModel:
    """Build the teeth, their FE compliance and the contact cells of one flank.

    Parameters
    ----------
    geometry : HypoidGeometry
        Nominal mounting (:func:`contact.surfaces.build_geometry`).
    flank : {"drive", "coast"}
    settings : TableSettings

    Returns
    -------
    FlankModel
    """
    if flank not in FLANK_SIGN:
        raise unknown_name_error("flank", flank, FLANKS)
    s = settings
    other = "coast" if flank == "drive" else "drive"
    blank = geometry.gearset.blank
    rim = s.rim_depth_factor * geometry.design.mean_whole_depth
    grid = dict(
        n_fillet=s.flank_fillet_rows, n_active=s.flank_active_rows, n_length=s.flank_columns
    )
    flanks = {
        (member, f): member_flank(geometry, member, f, **grid)
        for member in ("pinion", "gear")
        for f in (flank, other)
    }
    start = time.perf_counter()
    compliance = {}
    for member, teeth in (("pinion", blank.pinion_teeth), ("gear", blank.gear_teeth)):
        tooth = hypoid_tooth(flanks[member, flank], flanks[member, other], teeth, rim)
        compliance[member] = tooth_compliance(
            tooth,
            settings=s.fe_mesh,
            young=s.young,
            poisson=s.poisson,
            profile_stations=s.profile_stations,
            length_stations=s.length_stations,
            cache=s.cache,
        )
    fe_seconds = time.perf_counter() - start
    pinion = flanks["pinion", flank]
    u0 = compliance["pinion"].profile_stations[0]
    cells = pinion.grid.cells(
        np.linspace(u0, 1.0, s.contact_rows + 1), np.linspace(0.0, 1.0, s.contact_columns + 1)
    )
    # the separations need the flank to well below a micrometre: cell centres and normals
    # on the exact surface instead of the grid's spline; a cell is on the generated flank
    # where its normal line meets the straight-blade surface (the grid's own limit is
    # known only to one row)
    centers, normals, exact = pinion.project(cells.centers, cells.normals)
    cells = dataclasses.replace(cells, centers=centers, normals=normals)
    return FlankModel(
        geometry=geometry,
        flank=flank,
        settings=s,
        pinion=pinion,
        gear=flanks["gear", flank],
        pinion_compliance=compliance["pinion"],
        gear_compliance=compliance["gear"],
        cells=cells,
        generated=exact,
        pinion_weights=compliance["pinion"].interpolation(cells.u, cells.v),
        lambda_p=mean_point_rotation_radius(geometry),
        e_reduced=float(reduced_modulus(s.young, s.poisson, s.young, s.poisson)),
        fe_seconds=fe_seconds,
        relief=pinion_relief(geometry.gearset.relief, geometry.pinion_section, cells.centers),
    )


# --------------------------------------------------------------------------- one angle


@dataclass(frozen=True, eq=False)
class _MeshState:
    """Separations of every pair that can be in mesh at one angle and mounting."""

    geometry: HypoidGeometry
    pairs: np.ndarray  # (p,) labels
    rolls: np.ndarray  # (p,) [rad]
    distance: np.ndarray  # (p, m) [m]
    point: np.ndarray  # (p, m, 3) S_h
    normal: np.ndarray  # (p, m, 3)
    gear_point: np.ndarray  # (p, m, 3) gear body
    valid: np.ndarray  # (p, m)
    rotation_radius: np.ndarray  # (p, m)
    friction_arm: np.ndarray  # (p, m)

    @property
    def unloaded_rotation(self) -> float:
        """θ0 = min ε/r over the valid cells of all pairs [rad]."""
        return float(np.min(self.distance[self.valid] / self.rotation_radius[self.valid]))


def sliding_friction_arm(assembly, flank: str, points, normals) -> np.ndarray:
    """Friction arm ``s`` of the loaded contact's moment balance ``T = Σ F (r + μ s)`` [m].

    Parameters
    ----------
    assembly : contact.machine.Assembly
        Mounting of the pair (``relative_velocity``, pinion axis).
    flank : {"drive", "coast"}
        Loaded flank; both turn forward (drive: the pinion drives; coast: the
        gear drives the pinion, overrun).
    points : array_like (..., 3) [m]
        Contact points in ``S_h``.
    normals : array_like (..., 3) [-]
        Outward unit normals of the pinion flank at the points.

    Returns
    -------
    ndarray (...) [m]
        ``s = σ ((x − O1) × t)·ω̂1`` with ``σ`` the flank sign, ``t`` the unit
        sliding velocity of the pinion relative to the gear in the tangent
        plane for forward rotation and ``ω̂1`` the pinion's forward axis
        (zero where the flanks roll without sliding).

    Notes
    -----
    Friction on the pinion opposes its sliding over the gear: the force
    ``−μF t`` has the moment ``−μF ((x − O1) × t)·ω̂1`` about the forward
    axis; the normal force ``−F n1`` has ``−F ((x − O1) × n1)·ω̂1 = −σ F r``
    with the rotation radius ``r > 0`` of the loaded flank. The pinion torque
    of magnitude ``T`` acts in the closing sense ``σ`` of the flank, so the
    moment balance ``σ T − σ Σ F r − μ Σ F ((x − O1) × t)·ω̂1 = 0`` is
    ``T = Σ F (r + μ s)`` with the ``s`` above (seed 000's FLTCA
    equilibrium). On the coast flank in overrun the sliding is that of
    forward rotation while the normal force's moment has the opposite sense,
    hence the factor ``σ``; a pinion driving in reverse on the coast flank
    would reverse ``t`` and give ``−s``.
    """
    points, normals = np.asarray(points, float), np.asarray(normals, float)
    slide = assembly.relative_velocity(points)
    slide = slide - np.sum(slide * normals, -1, keepdims=True) * normals
    speed = np.linalg.norm(slide, axis=-1, keepdims=True)
    direction = np.where(speed > 0.0, slide / np.where(speed > 0.0, speed, 1.0), 0.0)
    arm = moment_arm(points, direction, assembly.pinion_origin, assembly.pinion_omega)
    return FLANK_SIGN[flank] * arm


def _mesh_state(model: FlankModel, angle: float, geometry: HypoidGeometry) -> _MeshState:
    """Separations of the pairs within ``_MAX_PAIR_ROLL`` pitches of their mean point."""
    pitch, cells = model.pitch, model.cells
    roll0 = angle - model.reference_angle
    lo = math.ceil((roll0 - _MAX_PAIR_ROLL * pitch) / pitch)
    hi = math.floor((roll0 + _MAX_PAIR_ROLL * pitch) / pitch)
    pairs = np.arange(lo, hi + 1)
    rolls = roll0 - pairs * pitch
    sep = separation(geometry, model.flank, cells.centers, cells.normals, rolls)
    asm = geometry.assembly
    radius = model.sign * moment_arm(sep.point, sep.normal, asm.pinion_origin, asm.pinion_omega)
    valid = model.generated[None, :] & sep.on_gear_flank & (radius > 0.0)
    arm = sliding_friction_arm(asm, model.flank, sep.point, sep.normal)
    keep = valid.any(axis=1)
    if not keep.any():
        raise NoContactError(
            f"{model.flank} flank: no tooth pair in contact at pinion angle "
            f"{math.degrees(angle):.4f} deg (every cell's mate is off the gear's active flank "
            "or the pinion cell is in the fillet); the misalignment may push the contact off "
            "the flanks"
        )
    state = _MeshState(
        geometry=geometry,
        pairs=pairs[keep],
        rolls=rolls[keep],
        distance=np.where(valid, sep.distance + model.relief, np.inf)[keep],
        point=sep.point[keep],
        normal=sep.normal[keep],
        gear_point=sep.gear_point[keep],
        valid=valid[keep],
        rotation_radius=np.where(valid, radius, 1.0)[keep],
        friction_arm=np.where(valid, arm, 0.0)[keep],
    )
    shift = model.lambda_p * state.unloaded_rotation
    limit = _MAX_RIGID_SHIFT * geometry.design.mean_normal_module
    if abs(shift) > limit:
        raise TCAError(
            f"{model.flank} flank at pinion angle {math.degrees(angle):.4f} deg: the teeth must "
            f"turn by {shift * 1e3:.3f} mm along the line of action to touch (allowed within "
            f"±{limit * 1e3:.3f} mm, half the mean normal module); the misalignment moves the "
            "members too far for a tooth contact analysis"
        )
    return state


@dataclass(frozen=True, eq=False)
class AngleSolution:
    """Loaded contact of all pairs at one pinion angle and torque.

    Attributes
    ----------
    angle : float [rad]
        Pinion angle (from the drive flank's reference).
    torque : float [N·m]
        Signed pinion torque (positive: drive flank).
    misalignment : Misalignment
    candidates : ContactCandidates
        Candidate cells of all pairs (points in ``S_h``, separations, radii).
    contact : LoadedContact
        Solution over the candidates.
    pair_label : ndarray (n,) of int
        Pair of each candidate.
    cell : ndarray (n,) of int
        Contact-cell index of each candidate (into ``FlankModel.cells``).
    gear_uv : ndarray (n, 2) [-]
        Gear flank parameters of the candidates' mates.
    gear_cone : ndarray (n, 2) [m]
        ``(R, h)`` of the mates on the gear flank.
    edge : ndarray (n,) of bool
        Candidates on the edge of their pair's contact region.
    rolls : dict
        Roll [rad] of each pair label.
    unloaded_rotation : float [rad]
        Rotation of first contact θ0 refined between the cells
        (:func:`_refined_rotation`); ``contact.unloaded_rotation`` is the
        cell-centre value the solver uses.
    solve_seconds : float [s]
        Wall time of this torque's :func:`contact.ltca.solve_loaded_contact`
        (for the largest torque of an angle, of all its attempts, the
        retries with a larger candidate set included).
    """

    angle: float
    torque: float
    misalignment: Misalignment
    candidates: ContactCandidates
    contact: LoadedContact
    pair_label: np.ndarray
    cell: np.ndarray
    gear_uv: np.ndarray
    gear_cone: np.ndarray
    edge: np.ndarray
    rolls: dict
    unloaded_rotation: float
    solve_seconds: float

    @property
    def edge_load_share(self) -> float:
        """Share of the total normal force on edge cells [-]."""
        return min(1.0, float(self.contact.force[self.edge].sum() / self.contact.total_force))


def _edge_cells(valid: np.ndarray, shape: tuple[int, int]) -> np.ndarray:
    """Valid cells with an invalid or missing 4-neighbour (the region's boundary), flattened."""
    grid = valid.reshape(shape)
    padded = np.pad(grid, 1, constant_values=False)
    inner = padded[:-2, 1:-1] & padded[2:, 1:-1] & padded[1:-1, :-2] & padded[1:-1, 2:]
    return (grid & ~inner).ravel()


class _Influence:
    """Influence matrices of candidate sets at one mesh state (per-pair blocks, reused)."""

    def __init__(self, model: FlankModel, state: _MeshState):
        self.model, self.state = model, state
        self._gear_uv: dict[int, np.ndarray] = {}

    def gear_uv(self, p: int, cells: np.ndarray) -> np.ndarray:
        """Gear flank parameters of the mates of ``cells`` of pair index ``p`` (cached)."""
        cache = self._gear_uv.setdefault(p, np.full((self.model.cells.size, 2), np.nan))
        todo = cells[np.isnan(cache[cells, 0])]
        if todo.size:
            u, v = self.model.gear.grid.locate(self.state.gear_point[p, todo])
            cache[todo] = np.column_stack([u, v])
        return cache[cells]

    def matrix(self, p: int, cells: np.ndarray) -> np.ndarray:
        """Pinion bending + gear bending + contact compliance of pair index ``p`` [m/N]."""
        m = self.model
        c = m.cells
        wp = m.pinion_weights[cells]
        uv = self.gear_uv(p, cells)
        su = m.gear_compliance.profile_stations
        wg = m.gear_compliance.interpolation(np.clip(uv[:, 0], su[0], su[-1]), uv[:, 1])
        contact = cell_influence_matrix(
            c.centers[cells],
            c.axis_u[cells],
            c.axis_v[cells],
            c.half_u[cells],
            c.half_v[cells],
            m.e_reduced,
        )
        return (
            wp @ m.pinion_compliance.bending @ wp.T
            + wg @ m.gear_compliance.bending @ wg.T
            + contact
        )


def solve_angle(
    model: FlankModel,
    angle: float,
    torques: Sequence[float],
    *,
    misalignment: Misalignment | None = None,
) -> list[AngleSolution]:
    """Loaded contact at one pinion angle for several torques of one mounting.

    Parameters
    ----------
    model : FlankModel
    angle : float [rad]
        Pinion angle from the drive flank's reference.
    torques : sequence of float [N·m]
        Signed pinion torques, nonzero, all of the flank's sign (positive on
        the drive flank, negative on the coast flank).
    misalignment : Misalignment, optional

    Returns
    -------
    list of AngleSolution
        In the order of ``torques``.

    Raises
    ------
    SpecError
        A torque of the other flank's sign, or zero.
    NoContactError
        No pair can touch at this angle.

    Notes
    -----
    The candidate set is built at the largest torque from a guessed loaded
    rotation and enlarged until every excluded cell stays open at the
    solution (``ε_i − r_i θ > 0``: its gap exceeds the rigid closure, so no
    elastic deflection can close it); smaller torques, whose rotation is
    smaller, reuse it. Each torque warm-starts from the previous active set.
    """
    torques = np.asarray(torques, float)
    if not math.isfinite(angle):
        raise SpecError(f"{model.flank} flank: pinion angle {angle!r} rad; allowed: a finite angle")
    for t in torques:
        if not (math.isfinite(t) and t != 0.0 and np.sign(t) == model.sign):
            other = "coast" if model.flank == "drive" else "drive"
            allowed, opposite = ("> 0", "negative") if model.sign > 0 else ("< 0", "positive")
            problem = "has the wrong sign" if math.isfinite(t) and t != 0.0 else "is not loading"
            raise SpecError(
                f"{model.flank} flank: pinion torque {float(t)!r} N·m {problem}; allowed "
                f"finite and {allowed} (a {opposite} pinion torque loads the {other} flank)"
            )
    misalignment = misalignment or Misalignment()
    state = _mesh_state(model, angle, misaligned(model.geometry, misalignment))
    theta0 = state.unloaded_rotation
    ratio = state.distance / state.rotation_radius
    influence = _Influence(model, state)
    magnitudes = np.abs(torques)
    order = np.argsort(-magnitudes)
    lam = model.lambda_p
    reach = 1.5 * magnitudes.max() / (lam**2 * _STIFFNESS_GUESS * model.effective_face_width)
    top_seconds = 0.0  # every attempt's solve, the candidate-set retries included
    for _ in range(8):
        candidate = state.valid & (ratio <= theta0 + reach)
        problem = _problem(model, state, influence, candidate)
        start = time.perf_counter()
        top = _solve(model, problem, magnitudes[order[0]], None)
        top_seconds += time.perf_counter() - start
        closed = state.distance - state.rotation_radius * top.rotation
        if np.all(closed[state.valid & ~candidate] > 0.0):
            break
        reach = 2.0 * (top.rotation - theta0)
    else:  # pragma: no cover - the loop enlarges the set geometrically
        raise TCAError(
            f"{model.flank} flank: no exact candidate set at {math.degrees(angle):.4f} deg"
        )
    solutions: dict[int, tuple[LoadedContact, float]] = {int(order[0]): (top, top_seconds)}
    active = top.active
    for k in order[1:]:
        start = time.perf_counter()
        solution = _solve(model, problem, magnitudes[k], active)
        solutions[int(k)] = (solution, time.perf_counter() - start)
        active = solution.active
    edge = np.concatenate(
        [_edge_cells(state.valid[p], model.cell_grid)[cells] for p, cells in problem["blocks"]]
    )
    gear_uv = np.concatenate([influence.gear_uv(p, cells) for p, cells in problem["blocks"]])
    gear_points = np.concatenate([state.gear_point[p, cells] for p, cells in problem["blocks"]])
    cone = np.column_stack(cone_coordinates(state.geometry.gear_section, gear_points))
    rolls = {int(state.pairs[p]): float(state.rolls[p]) for p in range(state.pairs.size)}
    refined = _refined_rotation(state, model.cell_grid)
    return [
        AngleSolution(
            angle=float(angle),
            torque=float(torques[k]),
            misalignment=misalignment,
            candidates=problem["candidates"],
            contact=solutions[k][0],
            pair_label=problem["candidates"].pair,
            cell=problem["cell"],
            gear_uv=gear_uv,
            gear_cone=cone,
            edge=edge,
            rolls=rolls,
            unloaded_rotation=refined,
            solve_seconds=solutions[k][1],
        )
        for k in range(torques.size)
    ]


def _refined_rotation(state: _MeshState, grid: tuple[int, int]) -> float:
    """Rotation of first contact θ0 [rad] refined between the cell centres.

    Notes
    -----
    Near its minimum the closure ratio ``q = ε/r`` of a pair is a quadratic
    function of the position on the flank (the separation of two surfaces in
    point contact). For each pair the quadratic
    ``q ≈ a + b x + c y + d x² + e xy + f y²`` is fitted by least squares to
    the valid cells of the 3 x 3 block around the pair's smallest value
    (``x, y`` the cell indices); when it is convex, its least value over the
    block (:func:`_box_minimum`) replaces the cell minimum if smaller. Where it
    is not convex (a kink, an edge with too few valid neighbours) the cell
    minimum stays. θ0 is the least over the pairs.
    """
    best = math.inf
    offsets = np.array([(i, j) for i in (-1, 0, 1) for j in (-1, 0, 1)])
    for p in range(state.pairs.size):
        ratio = np.where(state.valid[p], state.distance[p] / state.rotation_radius[p], np.inf)
        q = ratio.reshape(grid)
        i0, j0 = np.unravel_index(np.argmin(q), grid)
        low = float(q[i0, j0])
        ii, jj = i0 + offsets[:, 0], j0 + offsets[:, 1]
        inside = (ii >= 0) & (ii < grid[0]) & (jj >= 0) & (jj < grid[1])
        ii, jj, xy = ii[inside], jj[inside], offsets[inside].astype(float)
        ok = np.isfinite(q[ii, jj])
        if ok.sum() >= 6:
            x, y = xy[ok].T
            design = np.column_stack([np.ones_like(x), x, y, x * x, x * y, y * y])
            a, b, c, d, e, f = np.linalg.lstsq(design, q[ii, jj][ok], rcond=None)[0]
            low = min(low, _box_minimum(a, np.array([b, c]), np.array([[2 * d, e], [e, 2 * f]])))
        best = min(best, low)
    return best


def _box_minimum(a: float, g: np.ndarray, hessian: np.ndarray) -> float:
    """Least value of ``a + g.x + x.H.x/2`` over the box ``|x_i| <= 1`` for a convex quadratic.

    Returns ``inf`` when the quadratic is not convex (a saddle or a ridge: no
    refinement). Otherwise the interior vertex if it lies in the box, else the
    least of the minima along the four sides (each a 1-D quadratic).
    """
    if not np.all(np.linalg.eigvalsh(hessian) > 0.0):
        return math.inf
    vertex = -np.linalg.solve(hessian, g)
    if np.all(np.abs(vertex) <= 1.0):
        return float(a + 0.5 * g @ vertex)
    best = math.inf
    for axis in (0, 1):
        other = 1 - axis
        for side in (-1.0, 1.0):
            # fix x_axis = side, minimise over x_other in [-1, 1]
            x = np.zeros(2)
            x[axis] = side
            slope = g[other] + hessian[other, axis] * side
            t = float(np.clip(-slope / hessian[other, other], -1.0, 1.0))
            x[other] = t
            best = min(best, float(a + g @ x + 0.5 * x @ hessian @ x))
    return best


def _problem(model: FlankModel, state: _MeshState, influence: _Influence, candidate) -> dict:
    """Candidates and block-diagonal influence matrix of a candidate set."""
    blocks = [(p, np.flatnonzero(candidate[p])) for p in range(state.pairs.size)]
    blocks = [(p, cells) for p, cells in blocks if cells.size]
    size = sum(cells.size for _, cells in blocks)
    matrix = np.zeros((size, size))
    start = 0
    for p, cells in blocks:
        stop = start + cells.size
        matrix[start:stop, start:stop] = influence.matrix(p, cells)
        start = stop
    label = np.concatenate([np.full(cells.size, state.pairs[p]) for p, cells in blocks])
    pick = tuple(
        np.concatenate(arrays)
        for arrays in zip(*[(np.full(c.size, p), c) for p, c in blocks], strict=True)
    )
    candidates = ContactCandidates(
        points=state.point[pick],
        separation=state.distance[pick],
        rotation_radius=state.rotation_radius[pick],
        cell_area=model.cells.area[pick[1]],
        pair=label,
        friction_arm=state.friction_arm[pick],
    )
    return {
        "blocks": blocks,
        "candidates": candidates,
        "influence": assemble_influence(label, matrix),
        "cell": pick[1],
    }


def _solve(model: FlankModel, problem: dict, torque: float, active) -> LoadedContact:
    return solve_loaded_contact(
        problem["influence"],
        problem["candidates"],
        torque,
        pinion_radius=model.lambda_p,
        friction_coefficient=model.settings.friction_coefficient,
        initial_active=active,
    )


# --------------------------------------------------------------------------- per-pair fields

#: Per-pair fields of the MeshTable filled by :func:`_pair_fields`.
_PAIR_FIELDS = (
    "load_share",
    "pinion_rotation_radius",
    "gear_rotation_radius",
    "sliding_velocity",
    "entrainment_velocity",
    "rx",
    "ry",
    "semi_axis_a",
    "semi_axis_b",
    "max_pressure",
)


@dataclass(frozen=True)
class ContactEllipse:
    """Relative radii and contact semi-axes of one loaded tooth pair.

    Attributes
    ----------
    rx, ry : float [m]
        Principal relative radii, ``rx <= ry`` (``ry`` infinite for a line contact).
    semi_axis_a, semi_axis_b : float [m]
        Semi-major and semi-minor axes of the contact.
    line_contact : bool
        The smaller principal relative curvature is not positive: no Hertz
        ellipse closes along the contact line.
    """

    rx: float
    ry: float
    semi_axis_a: float
    semi_axis_b: float
    line_contact: bool


def contact_ellipse(
    force, relative_curvatures, e_reduced, loaded_length, *, where: str = ""
) -> ContactEllipse:
    """Relative radii and contact semi-axes of a loaded pair: Hertz ellipse or line contact.

    Parameters
    ----------
    force : float [N]
        Normal force of the pair (> 0).
    relative_curvatures : array_like (2,) [1/m]
        Principal relative curvatures at the pair's contact centre (any order).
    e_reduced : float [Pa]
        Reduced modulus E'.
    loaded_length : float [m]
        Length of the pair's loaded cells along the direction of the smaller
        curvature (used for a line contact only).
    where : str
        Flank, torque, angle and pair, for the message.

    Returns
    -------
    ContactEllipse
        Both curvatures positive: the exact elliptical Hertz contact
        (:func:`contact.tribology.hertz.hertz_point_contact`). The smaller one
        zero or negative (flanks that do not close an ellipse along the
        contact line): a line contact, ``ry = inf``, ``a = L/2`` with ``L``
        the loaded length and ``b = sqrt(8 w' rx / (π E'))`` with the load per
        length ``w' = F/L`` (Hertz line contact, Johnson eq. 4.43 with
        ``E' = 2 E*``), flagged ``line_contact``.

    Raises
    ------
    GeometryError
        Curvatures not finite, the larger one not positive (no contact of
        either kind), or a line contact without a positive loaded length.

    References
    ----------
    .. [1] Johnson K.L. (1985) Contact Mechanics, Cambridge University
       Press, §4.3. doi:10.1017/CBO9781139171731
    """
    low, high = np.sort(np.asarray(relative_curvatures, dtype=float))
    prefix = f"{where}: " if where else ""
    if not (np.isfinite([low, high]).all() and high > 0.0):
        raise GeometryError(
            f"{prefix}principal relative curvatures {low:.4g} and {high:.4g} 1/m at the loaded "
            "contact; allowed: finite, the larger > 0 (the flanks must be convex towards each "
            "other across the contact line for a Hertz contact)"
        )
    rx = 1.0 / high
    if low > 0.0:
        hertz = hertz_point_contact(force, rx, 1.0 / low, e_reduced, method="exact")
        return ContactEllipse(
            rx, 1.0 / low, float(hertz.semi_major), float(hertz.semi_minor), line_contact=False
        )
    if not (math.isfinite(loaded_length) and loaded_length > 0.0):
        raise GeometryError(
            f"{prefix}line contact (smaller relative curvature {low:.4g} 1/m) with loaded length "
            f"{loaded_length!r} m; allowed: > 0"
        )
    width = math.sqrt(8.0 * force / loaded_length * rx / (math.pi * e_reduced))
    return ContactEllipse(rx, math.inf, 0.5 * loaded_length, width, line_contact=True)


def _loaded_length(points, half_u, half_v, axis_u, axis_v, direction) -> float:
    """Length [m] of cells (centres, half sides and side axes in one frame) along a direction."""
    along = points @ direction
    reach = half_u * np.abs(axis_u @ direction) + half_v * np.abs(axis_v @ direction)
    return float(np.max(along + reach) - np.min(along - reach))


def _pair_fields(model: FlankModel, solution: AngleSolution) -> dict:
    """Per-pair kinematics, curvature and pressure of the loaded pairs of one solution.

    Returns ``{label: {field: value, "contact_point": (3,), "contact_normal": (3,),
    "line_contact": bool}}`` (:func:`contact_ellipse`).
    """
    c = solution.contact
    geo = misaligned(model.geometry, solution.misalignment)
    asm, fp = geo.assembly, geo.flank(model.flank)
    cells = model.cells
    out = {}
    for label in np.unique(solution.pair_label):
        on = (solution.pair_label == label) & (c.force > 0.0)
        if not on.any():
            continue
        w = c.force[on] / c.force[on].sum()
        idx = solution.cell[on]
        roll = solution.rolls[int(label)]
        point = w @ solution.candidates.points[on]
        pin = asm.pinion_rotation(fp.pinion_rotation + roll)[:3, :3]
        gear = asm.gear_rotation(fp.gear_rotation + roll / asm.ratio)[:3, :3]
        normals = cells.normals[idx] @ pin.T  # pinion normals in S_h, the force on the gear
        normal = w @ normals
        normal /= np.linalg.norm(normal)
        s1 = pin @ model.pinion.shape_at(w @ cells.u[idx], w @ cells.v[idx]) @ pin.T
        uv = w @ solution.gear_uv[on]
        s2 = gear @ model.gear.shape_at(uv[0], uv[1]) @ gear.T
        loc = second_order_contact(
            point, normal, s1, s2, asm, geo.gearset.synthesis.elastic_approach
        )
        slide = asm.relative_velocity(point)
        slide -= (slide @ normal) * normal
        force = float(c.force[on].sum())
        length = _loaded_length(
            solution.candidates.points[on],
            cells.half_u[idx],
            cells.half_v[idx],
            cells.axis_u[idx] @ pin.T,
            cells.axis_v[idx] @ pin.T,
            np.asarray(loc["major_direction"], float),
        )
        ellipse = contact_ellipse(
            force,
            loc["relative_curvatures"],
            model.e_reduced,
            length,
            where=(
                f"{model.flank} flank, {abs(solution.torque):g} N·m, pinion angle "
                f"{math.degrees(solution.angle):.4f} deg, pair {int(label):+d}"
            ),
        )
        gear_arm = model.sign * moment_arm(
            solution.candidates.points[on], normals, np.zeros(3), asm.gear_omega
        )
        out[int(label)] = {
            "load_share": min(1.0, force / c.total_force),  # rounding can give 1 + 2e-16
            "pinion_rotation_radius": float(w @ solution.candidates.rotation_radius[on]),
            "gear_rotation_radius": float(w @ gear_arm),
            "sliding_velocity": float(np.linalg.norm(slide)),
            "entrainment_velocity": 0.5
            * float(np.linalg.norm(loc["pinion_path_velocity"] + loc["gear_path_velocity"])),
            "rx": ellipse.rx,
            "ry": ellipse.ry,
            "semi_axis_a": ellipse.semi_axis_a,
            "semi_axis_b": ellipse.semi_axis_b,
            "line_contact": ellipse.line_contact,
            "max_pressure": float(c.pressure[on].max()),
            "contact_point": point,
            "contact_normal": normal,
        }
    return out


# --------------------------------------------------------------------------- one flank


@dataclass(frozen=True, eq=False)
class FlankResults:
    """Loaded TCA of one flank over pinion angle × torque.

    Arrays are indexed ``(torque, angle[, pair[, xyz]])``; per-pair fields are
    NaN where the pair carries no load.

    Attributes
    ----------
    flank : str
    torque : ndarray (n_t,) [N·m]
        Pinion torque magnitudes.
    angle : ndarray (n_a,) [rad]
        Pinion angles over one mesh period, from the drive flank's reference.
    misalignment : tuple of Misalignment
        Mounting at each torque.
    lambda_p, lambda_g : float [m]
        Directional radii of the line of action (``lambda_g = lambda_p N2/N1``):
        the drive flank's mean-point radii on both flanks (the table's).
    rotation_radius : float [m]
        Pinion rotation radius at this flank's own mean point
        (:func:`mean_point_rotation_radius`; ``lambda_p`` on the drive flank).
    effective_face_width : float [m]
    stiffness : ndarray (n_t, n_a) [N/m]
        Secant mesh stiffness along the line of action of ``lambda_p``: the
        torsional stiffness ``k λ_p²`` [N·m/rad] is the flank's own; along the
        flank's own line of action (radius ``rotation_radius``) the stiffness
        is ``k (λ_p / rotation_radius)²``.
    loaded_te_loa, excitation_te_loa : ndarray (n_t, n_a) [m]
        Loaded TE and the unloaded TE of each torque's mounting, along the LOA.
    unloaded_te_loa : ndarray (n_a,) [m]
        Unloaded TE of the mounting at zero torque.
    pairs_in_contact : ndarray (n_t, n_a) [-]
    edge_load_share : ndarray (n_t, n_a) [-]
        Share of the force on edge cells; ``edge_contact`` is it above the threshold.
    line_contact : ndarray (n_t, n_a) of bool
        Angles where a loaded pair is a line contact (:func:`contact_ellipse`).
    max_pressure : ndarray (n_t, n_a) [Pa]
        Largest cell pressure.
    pair : ndarray (n_p,) of int
    per_pair : dict of ndarray
        ``load_share``, ``pinion_rotation_radius``, ``gear_rotation_radius``,
        ``sliding_velocity``, ``entrainment_velocity``, ``rx``, ``ry``,
        ``semi_axis_a``, ``semi_axis_b``, ``max_pressure`` (n_t, n_a, n_p);
        ``contact_point``, ``contact_normal`` (n_t, n_a, n_p, 3) in ``S_h``.
    pinion_pattern : ndarray (n_t, rows, columns) [Pa]
        Largest pressure of each pinion contact cell over the mesh cycle.
    gear_pattern : tuple of ndarray (k, 4)
        Per torque, every loaded cell over the cycle as ``(R, h, pressure, force)``
        on the gear flank ([m], [m], [Pa], [N]).
    solve_seconds : ndarray (n_t, n_a) [s]
        Wall time of each LTCA solve.
    wall_seconds : ndarray (n_t,) [s]
        Wall time spent per torque (its solves and outputs, and its share of
        the per-angle separations).
    fe_seconds : float [s]
    edge_threshold : float [-]
    """

    flank: str
    torque: np.ndarray
    angle: np.ndarray
    misalignment: tuple
    lambda_p: float
    lambda_g: float
    rotation_radius: float
    effective_face_width: float
    stiffness: np.ndarray
    loaded_te_loa: np.ndarray
    excitation_te_loa: np.ndarray
    unloaded_te_loa: np.ndarray
    pairs_in_contact: np.ndarray
    edge_load_share: np.ndarray
    line_contact: np.ndarray
    max_pressure: np.ndarray
    pair: np.ndarray
    per_pair: dict
    pinion_pattern: np.ndarray
    gear_pattern: tuple
    solve_seconds: np.ndarray
    wall_seconds: np.ndarray
    fe_seconds: float
    edge_threshold: float

    @property
    def sign(self) -> int:
        return FLANK_SIGN[self.flank]

    @property
    def edge_contact(self) -> np.ndarray:
        """Angles flagged as edge contact, (n_t, n_a) bool."""
        return self.edge_load_share > self.edge_threshold

    def pattern_centre(self) -> np.ndarray:
        """Force-weighted centre ``(R, h)`` [m] of the loaded gear-flank contact, shape (n_t, 2)."""
        return np.array([np.average(p[:, :2], axis=0, weights=p[:, 3]) for p in self.gear_pattern])

    def pattern_area(self, cell_area: np.ndarray) -> np.ndarray:
        """Pinion flank area [m²] loaded at some angle of the cycle, per torque (n_t,)."""
        return np.array([cell_area[(p > 0.0).ravel()].sum() for p in self.pinion_pattern])

    def summary(self) -> list[dict]:
        """Per-torque figures of ``tables-summary.json`` (SI, unit in each key).

        ``mean_stiffness_N_per_m`` is the table's (along the line of action of
        ``lambda_p``); ``stiffness_per_face_width_N_per_mm_um`` is along the
        flank's own line of action, ``mean k (λ_p/rotation_radius)² / b_eff``,
        the figure ISO 10300's c_γ compares with on either flank.
        """
        rows = []
        own_loa = (self.lambda_p / self.rotation_radius) ** 2
        for t, torque in enumerate(self.torque):
            mean_k = float(self.stiffness[t].mean())
            loaded = -self.loaded_te_loa[t] / self.lambda_g
            unloaded = -self.excitation_te_loa[t] / self.lambda_g
            rows.append(
                {
                    "torque_Nm": float(torque),
                    "mean_stiffness_N_per_m": mean_k,
                    "stiffness_per_face_width_N_per_mm_um": mean_k
                    * own_loa
                    / self.effective_face_width
                    * 1e-9,
                    "loaded_te_peak_to_peak_rad": float(np.ptp(loaded)),
                    "unloaded_te_peak_to_peak_rad": float(np.ptp(unloaded)),
                    "contact_ratio_loaded": float(self.pairs_in_contact[t].mean()),
                    "max_pressure_Pa": float(self.max_pressure[t].max()),
                    "edge_contact_angles": int(self.edge_contact[t].sum()),
                    "line_contact_angles": int(self.line_contact[t].sum()),
                    "misalignment": self.misalignment[t].to_file_units(),
                    "wall_s": float(self.wall_seconds[t]),
                }
            )
        return rows


def torque_levels(torques, flanks: Sequence[str] = FLANKS, *, key: str = "torques") -> np.ndarray:
    """Check the torque levels of a table request before any geometry or FE work.

    Parameters
    ----------
    torques : array_like [N·m]
        Pinion torque magnitudes.
    flanks : sequence of {"drive", "coast"}
        Flanks to compute: both make a MeshTable, which needs two levels to
        interpolate in torque.
    key : str
        Name of the input in messages (``"--torques"`` for the CLI).

    Returns
    -------
    ndarray [N·m]
        The levels as floats.

    Raises
    ------
    SpecError
        Naming ``key``, the value and the allowed range: not finite or
        negative levels, levels not strictly increasing, none above zero, or
        fewer than two levels for both flanks.
    """
    torque = np.atleast_1d(np.asarray(torques, dtype=float))
    if torque.ndim != 1 or torque.size == 0:
        raise SpecError(f"{key}: give at least one pinion torque magnitude [N·m]")
    bad = ~np.isfinite(torque) | (torque < 0.0)
    if bad.any():
        value = float(torque[bad][0])
        raise SpecError(
            f"{key} = {torque.tolist()} N·m: {value!r} N·m; allowed finite >= 0: tables take "
            "pinion torque magnitudes (a negative pinion torque loads the coast flank, which "
            "the coast-flank table holds at the magnitude)"
        )
    if np.any(np.diff(torque) <= 0.0):
        raise SpecError(f"{key} = {torque.tolist()} N·m; allowed: strictly increasing levels")
    if torque.max() <= 0.0:
        raise SpecError(f"{key} = {torque.tolist()} N·m; allowed: at least one level > 0 N·m")
    if len(set(flanks)) == len(FLANKS) and torque.size < 2:
        raise SpecError(
            f"{key} = {torque.tolist()} N·m: {torque.size} level; allowed: at least 2 levels for "
            "a MeshTable of both flanks (the drivetrain interpolates in torque), e.g. "
            f"[0, {torque[0]:g}]; or compute one flank"
        )
    return torque


def check_misalignment(misalignment, torques, flanks: Sequence[str] = FLANKS) -> None:
    """Check that a misalignment input covers the flanks and torques of a table request.

    Parameters
    ----------
    misalignment : Misalignment, MisalignmentTable or None
    torques : array_like [N·m]
        Pinion torque magnitudes (:func:`torque_levels`).
    flanks : sequence of {"drive", "coast"}

    Raises
    ------
    contact.misalignment.MisalignmentError
        A table without the rows of a flank (``[forward]`` for the drive
        flank, ``[reverse]`` for the coast flank) or whose rows end below the
        largest torque, naming the table's source, the rows, the torque and
        the covered range.
    SpecError
        ``misalignment`` of another type.

    Notes
    -----
    Resolves the mounting of every flank at zero torque (the unloaded TE) and
    at every level, as :func:`compute_flank` does.
    """
    for flank in flanks:
        for torque in (0.0, *np.asarray(torques, dtype=float)):
            _mounting(misalignment, float(torque), flank)


def _mounting(misalignment, torque: float, flank: str) -> Misalignment:
    if misalignment is None:
        return Misalignment()
    if isinstance(misalignment, MisalignmentTable):
        return misalignment.at(torque, flank)
    if isinstance(misalignment, Misalignment):
        return misalignment
    raise SpecError(
        f"misalignment: {type(misalignment).__name__}; allowed None, Misalignment or "
        "MisalignmentTable"
    )


def _flagged_angles(flagged: np.ndarray, torque: np.ndarray, angles: np.ndarray) -> str:
    """``"T N·m: k of n angles (a..b, c)"`` per torque: the flagged angles [deg], runs of
    neighbouring grid angles as ranges."""
    parts = []
    for t in np.flatnonzero(flagged.any(axis=1)):
        index = np.flatnonzero(flagged[t])
        runs = np.split(index, np.flatnonzero(np.diff(index) > 1) + 1)
        where = ", ".join(
            f"{np.degrees(angles[r[0]]):.2f}"
            if r.size == 1
            else f"{np.degrees(angles[r[0]]):.2f}..{np.degrees(angles[r[-1]]):.2f}"
            for r in runs
        )
        parts.append(f"{torque[t]:g} N·m: {index.size} of {angles.size} angles ({where})")
    return "; ".join(parts)


def compute_flank(
    model: FlankModel,
    torques,
    *,
    misalignment: Misalignment | MisalignmentTable | None = None,
    progress=None,
) -> FlankResults:
    """Loaded TCA of one flank at every pinion angle and torque.

    Parameters
    ----------
    model : FlankModel
    torques : array_like [N·m]
        Pinion torque magnitudes, strictly increasing, >= 0 (0 gives the
        limit T → 0).
    misalignment : Misalignment or MisalignmentTable, optional
        A fixed mounting, or one per torque (forward rows for the drive flank,
        reverse rows for the coast flank).
    progress : callable, optional
        Called with ``(done, total)`` after each angle.

    Returns
    -------
    FlankResults

    Warns
    -----
    EdgeContactWarning
        Where more than ``settings.edge_load_share`` of the load sits on edge
        cells (naming the torques and angles).
    LineContactWarning
        Where a loaded pair is a line contact (:func:`contact_ellipse`).

    Notes
    -----
    ``excitation_te_loa = s λ_p θ0`` (θ0 refined between cells,
    :func:`_refined_rotation`), ``loaded_te_loa = s λ_p (θ0 + θ − θ0,c)`` and
    ``k = (T/λ_p) / (λ_p (θ − θ0,c))`` with ``s`` the flank sign (seed 002's
    K = F/δ along the line of action): the elastic rotation ``θ − θ0,c``
    counts from the cell-centre first contact ``θ0,c`` the solver's gaps
    close from, so that ``k`` is the LTCA's own secant stiffness and the
    loaded TE tends to the unloaded TE as T → 0. At T = 0 the loaded TE is
    the unloaded TE and ``k`` the first-contact stiffness of the discretised
    contact, solved at ``_ZERO_TORQUE_FRACTION`` of the largest torque; that
    value depends on the cell size (the secant stiffness of a Hertzian point
    contact tends to 0 as T → 0) and only bounds the interpolation below the
    lowest nonzero torque.
    """
    torque = torque_levels(torques, [model.flank])
    angles = np.arange(model.settings.angles) * model.pitch / model.settings.angles
    mounts = [_mounting(misalignment, float(t), model.flank) for t in torque]
    zero_mount = _mounting(misalignment, 0.0, model.flank)
    lam = model.lambda_p
    lam_g = (
        lam * model.geometry.gearset.blank.gear_teeth / model.geometry.gearset.blank.pinion_teeth
    )
    eps_torque = _ZERO_TORQUE_FRACTION * torque.max()
    solve_torque = np.where(torque > 0.0, torque, eps_torque) * model.sign
    groups: dict[Misalignment, list[int]] = {}
    for t, mount in enumerate(mounts):
        groups.setdefault(mount, []).append(t)
    n_t, n_a = torque.size, angles.size
    rows, cols = model.cell_grid
    stiffness = np.zeros((n_t, n_a))
    loaded = np.zeros((n_t, n_a))
    excitation = np.zeros((n_t, n_a))
    unloaded = np.zeros(n_a)
    pairs_in = np.zeros((n_t, n_a))
    edge = np.zeros((n_t, n_a))
    line = np.zeros((n_t, n_a), bool)
    pmax = np.zeros((n_t, n_a))
    seconds = np.zeros((n_t, n_a))
    wall = np.zeros(n_t)
    pinion_pattern = np.zeros((n_t, rows * cols))
    gear_pattern: list[list] = [[] for _ in range(n_t)]
    fields: list[list[dict]] = [[{} for _ in range(n_a)] for _ in range(n_t)]
    for a, angle in enumerate(angles):
        if zero_mount not in groups:
            state = _mesh_state(model, angle, misaligned(model.geometry, zero_mount))
            unloaded[a] = model.sign * lam * _refined_rotation(state, model.cell_grid)
        for mount, members in groups.items():
            start = time.perf_counter()
            try:
                solutions = solve_angle(model, angle, solve_torque[members], misalignment=mount)
            except TCAError as err:
                levels = ", ".join(f"{torque[t]:g}" for t in members)
                mounting = ", ".join(
                    f"{k} = {v:g}" for k, v in mount.to_file_units().items() if v != 0.0
                )
                raise type(err)(
                    f"{err} (torque {levels} N·m, mounting {mounting or 'aligned'})"
                ) from err
            shared = (time.perf_counter() - start - sum(s.solve_seconds for s in solutions)) / len(
                members
            )
            for t, sol in zip(members, solutions, strict=True):
                begin = time.perf_counter()
                c = sol.contact
                theta0 = sol.unloaded_rotation
                excitation[t, a] = model.sign * lam * theta0
                if torque[t] > 0.0:
                    # the elastic rotation counts from the solver's own first contact
                    # (cell centres), the unloaded TE from the refined one: so the loaded
                    # TE tends to the unloaded TE as T -> 0 and k is the LTCA's secant
                    elastic = c.rotation - c.unloaded_rotation
                    loaded[t, a] = model.sign * lam * (theta0 + elastic)
                    stiffness[t, a] = torque[t] / lam / (lam * elastic)
                else:
                    loaded[t, a] = excitation[t, a]
                    stiffness[t, a] = c.mesh_stiffness
                if mount == zero_mount:
                    unloaded[a] = excitation[t, a]
                pairs_in[t, a] = c.pairs_in_contact
                edge[t, a] = sol.edge_load_share
                pmax[t, a] = c.max_pressure
                seconds[t, a] = sol.solve_seconds
                fields[t][a] = _pair_fields(model, sol)
                line[t, a] = any(v.pop("line_contact") for v in fields[t][a].values())
                on = c.force > 0.0
                np.maximum.at(pinion_pattern[t], sol.cell[on], c.pressure[on])
                gear_pattern[t].append(
                    np.column_stack([sol.gear_cone[on], c.pressure[on], c.force[on]])
                )
                wall[t] += sol.solve_seconds + shared + time.perf_counter() - begin
        if progress is not None:
            progress(a + 1, n_a)
    labels = sorted(
        {label for per_torque in fields for per_angle in per_torque for label in per_angle}
    )
    pair = np.array(labels, dtype=np.int64)
    per_pair = {name: np.full((n_t, n_a, pair.size), np.nan) for name in _PAIR_FIELDS}
    per_pair["load_share"][:] = 0.0
    for name in ("contact_point", "contact_normal"):
        per_pair[name] = np.full((n_t, n_a, pair.size, 3), np.nan)
    for t in range(n_t):
        for a in range(n_a):
            for label, values in fields[t][a].items():
                k = labels.index(label)
                for name, value in values.items():
                    per_pair[name][t, a, k] = value
    results = FlankResults(
        flank=model.flank,
        torque=torque,
        angle=angles,
        misalignment=tuple(mounts),
        lambda_p=lam,
        lambda_g=lam_g,
        rotation_radius=mean_point_rotation_radius(model.geometry, model.flank),
        effective_face_width=model.effective_face_width,
        stiffness=stiffness,
        loaded_te_loa=loaded,
        excitation_te_loa=excitation,
        unloaded_te_loa=unloaded,
        pairs_in_contact=pairs_in,
        edge_load_share=edge,
        line_contact=line,
        max_pressure=pmax,
        pair=pair,
        per_pair=per_pair,
        pinion_pattern=pinion_pattern.reshape(n_t, rows, cols),
        gear_pattern=tuple(np.concatenate(p) for p in gear_pattern),
        solve_seconds=seconds,
        wall_seconds=wall,
        fe_seconds=model.fe_seconds,
        edge_threshold=model.settings.edge_load_share,
    )
    if results.edge_contact.any():
        share = 100 * model.settings.edge_load_share
        warnings.warn(
            f"{model.flank} flank: edge contact (more than {share:g} % of the load on the edge "
            f"of the contact region; variable edge_contact) at "
            f"{_flagged_angles(results.edge_contact, torque, angles)} deg",
            EdgeContactWarning,
            stacklevel=2,
        )
    if results.line_contact.any():
        warnings.warn(
            f"{model.flank} flank: line contact (a loaded pair's smaller principal relative "
            "curvature is not positive: its semi_axis_a is half the loaded length, semi_axis_b "
            "the Hertz line-contact half width, ry infinite; variable line_contact) at "
            f"{_flagged_angles(results.line_contact, torque, angles)} deg",
            LineContactWarning,
            stacklevel=2,
        )
    return results


# --------------------------------------------------------------------------- MeshTable


@dataclass(frozen=True, eq=False)
class TablesResult:
    """Output of :func:`build_mesh_table`.

    Attributes
    ----------
    table : MeshTable or None
        The computed MeshTable (None unless both flanks were computed: a
        MeshTable holds both).
    dataset : xarray.Dataset
        The table's dataset, or for one flank the same variables over that flank.
    flanks : dict of FlankResults
    models : dict of FlankModel
    summary : dict
        The content of ``tables-summary.json``.
    """

    table: object
    dataset: object
    flanks: dict
    models: dict
    summary: dict


#: How the single ``lambda_p_m`` of a computed table serves both flanks (global attribute).
LAMBDA_P_CONVENTION = (
    "lambda_p_m is the pinion rotation radius at the drive flank's mean point; both flanks' "
    "mesh_stiffness and *_te_loa are along its line of action, so mesh_stiffness*lambda_p_m**2 "
    "is each flank's torsional mesh stiffness [N m/rad] and loaded_te [rad] is exact; along the "
    "coast flank's own line of action (coast_rotation_radius_m) the stiffness is "
    "mesh_stiffness*(lambda_p_m/coast_rotation_radius_m)**2"
)

#: Extra variables of a computed table (beyond the MeshTable contract).
_EXTRA = {
    "edge_load_share": ("1", "share of the mesh force on the edge of the contact region"),
    "edge_contact": ("1", "1 where edge_load_share exceeds the edge_contact_threshold"),
    "max_cell_pressure": ("Pa", "largest pressure of the loaded contact over all pairs"),
    "line_contact": (
        "1",
        "1 where a loaded pair is a line contact (smaller principal relative curvature <= 0): "
        "its semi_axis_a is half the loaded length, semi_axis_b the Hertz line-contact half "
        "width, ry infinite",
    ),
}


def _dataset(flanks: Mapping[str, FlankResults], attrs: dict):
    """xarray dataset of the MeshTable variables (both flanks: a valid MeshTable dataset)."""
    import xarray as xr

    names = list(flanks)
    first = flanks[names[0]]
    pairs = sorted({int(p) for r in flanks.values() for p in r.pair})
    n_t, n_a = first.stiffness.shape

    def per_pair(r: FlankResults, name: str):
        values = r.per_pair[name]
        shape = (n_t, n_a, len(pairs)) + values.shape[3:]
        out = np.zeros(shape) if name == "load_share" else np.full(shape, np.nan)
        for k, label in enumerate(r.pair):
            out[:, :, pairs.index(int(label))] = values[:, :, k]
        return out

    mesh = {
        "mesh_stiffness": lambda r: r.stiffness,
        "loaded_te_loa": lambda r: r.loaded_te_loa,
        "loaded_te": lambda r: -r.loaded_te_loa / r.lambda_g,
        "excitation_te_loa": lambda r: r.excitation_te_loa,
        "pairs_in_contact": lambda r: r.pairs_in_contact,
        "unloaded_te_loa": lambda r: r.unloaded_te_loa,
        "unloaded_te": lambda r: -r.unloaded_te_loa / r.lambda_g,
        "edge_load_share": lambda r: r.edge_load_share,
        "edge_contact": lambda r: r.edge_contact.astype(float),
        "line_contact": lambda r: r.line_contact.astype(float),
        "max_cell_pressure": lambda r: r.max_pressure,
    }
    data = {}
    for name, spec in VARIABLES.items():
        getter = mesh.get(name)
        stack = np.stack(
            [getter(flanks[f]) if getter else per_pair(flanks[f], name) for f in names]
        )
        data[name] = (spec.dims, stack, {"units": spec.units, "long_name": spec.long_name})
    # the discretised contact's peak, which exceeds the Hertz p0 of the same load at an edge
    data["max_pressure"][2]["long_name"] = "largest cell pressure of the pair's loaded contact"
    for name, (units, long_name) in _EXTRA.items():
        stack = np.stack([mesh[name](flanks[f]) for f in names])
        data[name] = (("flank", "torque", "angle"), stack, {"units": units, "long_name": long_name})
    coords = {
        "flank": ("flank", names, {"long_name": "loaded flank"}),
        "flank_sign": (
            "flank",
            [FLANK_SIGN[f] for f in names],
            {"units": "1", "long_name": "sign of delta and F on the flank"},
        ),
        "torque": (
            "torque",
            first.torque,
            {"units": "N m", "long_name": "pinion torque magnitude"},
        ),
        "angle": (
            "angle",
            first.angle,
            {"units": "rad", "long_name": "pinion roll angle within one mesh period"},
        ),
        "pair": (
            "pair",
            np.asarray(pairs, dtype=np.int64),
            {"units": "1", "long_name": "tooth pair index relative to the reference pair"},
        ),
        "xyz": ("xyz", ["x", "y", "z"], {"long_name": "Cartesian component"}),
    }
    return xr.Dataset(data, coords, {"flank_convention": FLANK_CONVENTION, **attrs})


def build_mesh_table(
    gearset,
    torques,
    *,
    flanks: Sequence[str] = FLANKS,
    misalignment: Misalignment | MisalignmentTable | None = None,
    settings: TableSettings = TableSettings(),
    geometry: HypoidGeometry | None = None,
    progress=None,
) -> TablesResult:
    """Compute the MeshTable of a gear set (``source = "computed"``).

    Parameters
    ----------
    gearset : GearSet, str or path
        A :class:`contact.gearset.GearSet`, a preset name or a gear-set TOML file.
    torques : array_like [N·m]
        Pinion torque magnitudes (strictly increasing, >= 0, at least two for a
        MeshTable).
    flanks : sequence of {"drive", "coast"}
        Flanks to compute; a MeshTable needs both.
    misalignment : Misalignment or MisalignmentTable, optional
    settings : TableSettings
    geometry : HypoidGeometry, optional
        The gear set's geometry if already built.
    progress : callable, optional
        ``progress(flank, done, total)`` after each angle.

    Returns
    -------
    TablesResult

    Raises
    ------
    SpecError
        Bad torque levels (:func:`torque_levels`) or a misalignment that does
        not cover the flanks and torques (:func:`check_misalignment`), raised
        before the geometry and the FE models are built.
    GeometryError
        The gear set's geometry fails validation (undercut, pointed teeth, no
        surface point), naming the gear set.
    """
    from contact import __version__
    from contact.gearset import GearSet
    from contact.gearsets import load_gearset

    flanks = list(flanks)
    if not flanks or any(f not in FLANKS for f in flanks) or len(set(flanks)) != len(flanks):
        raise SpecError(f"flanks: {flanks!r}; allowed: one or both of 'drive', 'coast'")
    flanks = [f for f in FLANKS if f in flanks]
    torque = torque_levels(torques, flanks)
    check_misalignment(misalignment, torque, flanks)
    spec = gearset if isinstance(gearset, GearSet) else load_gearset(gearset)
    start = time.perf_counter()
    if geometry is None:
        from contact.surfaces import build_geometry

        try:
            geometry = build_geometry(spec)
        except SpecError as err:
            raise GeometryError(
                f"gear set {spec.name!r}: the geometry failed validation: {err}"
            ) from err
    geometry_seconds = time.perf_counter() - start
    models, results = {}, {}
    for flank in flanks:
        try:
            models[flank] = flank_model(geometry, flank, settings)
        except TCAError as err:
            raise GeometryError(f"gear set {spec.name!r}: {err}") from err
        report = (
            None if progress is None else (lambda done, total, f=flank: progress(f, done, total))
        )
        results[flank] = compute_flank(
            models[flank], torque, misalignment=misalignment, progress=report
        )
    first = results[flanks[0]]
    blank = spec.blank
    mis_json = json.dumps(
        {
            f: {
                "torque_Nm": r.torque.tolist(),
                **{
                    key: [m.to_file_units()[key] for m in r.misalignment]
                    for key in Misalignment().to_file_units()
                },
            }
            for f, r in results.items()
        }
        | ({"source": misalignment.source} if isinstance(misalignment, MisalignmentTable) else {}),
        sort_keys=True,
    )
    attrs = {
        "name": f"{spec.name}_computed",
        "gearset": spec.name,
        "description": f"{spec.description} — computed TCA/FE/LTCA tables",
        "references": (
            "seed 001 (TCA r1 = r2, n1 = n2; FEM LTCA); seed 002 (K = F/delta); "
            "seed 000 (misalignment, FLTCA); Conry & Seireg 1973 (loaded contact)"
        ),
        "source": "computed",
        "library_version": __version__,
        "interpolation": "linear",
        "pinion_teeth": int(blank.pinion_teeth),
        "gear_teeth": int(blank.gear_teeth),
        "lambda_p_m": float(first.lambda_p),
        "lambda_g_m": float(first.lambda_g),
        "effective_face_width_m": float(first.effective_face_width),
        "misalignment_json": mis_json,
        "settings_json": json.dumps(settings.to_dict(), sort_keys=True),
        "relief_json": json.dumps(
            {} if spec.relief is None else to_file_units(spec.relief), sort_keys=True
        ),
        "edge_contact_threshold": float(settings.edge_load_share),
        "lambda_p_convention": LAMBDA_P_CONVENTION,
        **(
            {"coast_rotation_radius_m": float(results["coast"].rotation_radius)}
            if "coast" in results
            else {}
        ),
        "contact_frame": (
            "S_h of contact.surfaces: gear frame at zero gear rotation, z along the gear axis "
            "towards its back"
        ),
        "te_reference": (
            "pinion angle from the drive flank's mean-point contact; unloaded_te at the "
            "zero-torque mounting, excitation_te_loa at each torque's mounting"
        ),
    }
    dataset = _dataset(results, attrs)
    table = None
    if len(results) == 2:
        table = MeshTable(dataset, origin=f"computed table of {spec.name!r}")
        dataset = table.dataset
    summary = {
        "gearset": spec.name,
        "source": "computed",
        "flanks": {f: r.summary() for f, r in results.items()},
        "lambda_p_m": float(first.lambda_p),
        "rotation_radius_m": {f: float(r.rotation_radius) for f, r in results.items()},
        "effective_face_width_m": float(first.effective_face_width),
        "geometry_s": geometry_seconds,
        "fe_s": {f: m.fe_seconds for f, m in models.items()},
        "fe_from_cache": {
            f: bool(m.pinion_compliance.from_cache and m.gear_compliance.from_cache)
            for f, m in models.items()
        },
        "solve_ms_mean": {f: 1e3 * float(r.solve_seconds.mean()) for f, r in results.items()},
        "settings": settings.to_dict(),
        "content_hash": None if table is None else table.content_hash,
    }
    return TablesResult(
        table=table, dataset=dataset, flanks=results, models=models, summary=summary
    )
