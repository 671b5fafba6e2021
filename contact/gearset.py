"""GearSet specification: blank data, cutters, synthesis targets, optional settings.

A gear set is a TOML file whose keys carry their unit (``offset_mm``,
``pinion_mean_spiral_angle_deg``); values are converted to SI once, here, and
every dataclass below holds SI values (m, rad). Tables:

``[blank]``
    :class:`BlankSpec`, the ISO 23509 Method 1 design inputs.
``[cutter]``
    :class:`CutterSpec`, blade edge radii and the pinion cutter radius.
``[synthesis]``
    :class:`SynthesisSpec`, local-synthesis targets of the pinion.
``[machine.gear.drive]``, ``[machine.gear.coast]``, ``[machine.pinion.drive]``,
``[machine.pinion.coast]`` (optional)
    :class:`MachineSettings` given by the user (e.g. from a summary sheet);
    when absent they are derived (:mod:`contact.machine`). The gear is
    formate-cut (no ``ratio_of_roll``), the pinion generated (``ratio_of_roll``
    required); the outside blade cuts the pinion drive and gear coast flanks
    (concave), the inside blade the others. A given pinion flank's angular
    position on its blank (its phase, which sets the tooth thickness) is not
    read: it is the one at which it touches the gear flank at the mean point's
    mesh position, the zero-backlash rule the synthesized pinion meets by
    construction (:func:`contact.surfaces.build_geometry`).
``[easeoff]`` (optional)
    :class:`EaseOffSpec`, seed-002 ease-off design parameters.
``[relief]`` (optional)
    :class:`ReliefSpec`, root, tip and end relief of the pinion flanks that
    the loaded contact adds to the generated surfaces.

Flank convention: ``drive`` is the pinion concave / gear convex flank pair,
``coast`` the pinion convex / gear concave pair (ISO 23509 naming).
"""

from __future__ import annotations

import dataclasses
import difflib
import math
import tomllib
from dataclasses import dataclass, field
from os import PathLike
from pathlib import Path

from contact.errors import SpecError, unknown_name_error
from contact.units import UNITS

__all__ = [
    "BlankSpec",
    "CutterSpec",
    "SynthesisSpec",
    "MachineSettings",
    "EaseOffSpec",
    "ReliefSpec",
    "GearSet",
    "BLADE",
    "read_gearset",
    "to_file_units",
    "MM",
    "DEG",
]

#: file unit -> SI factor of the key suffixes used here (contact.units.UNITS)
MM = UNITS["mm"][1]
DEG = UNITS["deg"][1]
UM = UNITS["um"][1]
ARCSEC = UNITS["arcsec"][1]
_SUFFIX_FACTOR = {
    "mm": MM,
    "deg": DEG,
    "um": UM,
    "arcsec": ARCSEC,
    "per_mm": 1.0 / MM,
    "per_rad": 1.0,
    "": 1.0,
}


def _f(
    key: str,
    *,
    default=dataclasses.MISSING,
    gt=None,
    ge=None,
    lt=None,
    le=None,
    choices=None,
    kind=float,
):
    """Declare a spec field: file key (with unit suffix), bounds on the SI value."""
    unit = next(
        (s for s in ("per_mm", "per_rad", "mm", "deg", "um", "arcsec") if key.endswith("_" + s)), ""
    )
    meta = dict(key=key, unit=unit, gt=gt, ge=ge, lt=lt, le=le, choices=choices, kind=kind)
    if default is dataclasses.MISSING:
        return field(metadata=meta)
    return field(default=default, metadata=meta)


def _check(obj, file=None, section=None):
    for f in dataclasses.fields(obj):
        meta = f.metadata
        if "key" not in meta:
            continue
        value = getattr(obj, f.name)
        if value is None:
            continue
        where = f"{file}: " if file else ""
        where += f"[{section}] " if section else ""
        shown = value / _SUFFIX_FACTOR[meta["unit"]] if meta["kind"] is float else value
        if meta["choices"] is not None and value not in meta["choices"]:
            raise SpecError(
                f"{where}{meta['key']} = {value!r}: unknown choice; allowed: "
                f"{', '.join(meta['choices'])}"
            )
        for bound, test, word in (
            ("gt", lambda v, b: v > b, ">"),
            ("ge", lambda v, b: v >= b, ">="),
            ("lt", lambda v, b: v < b, "<"),
            ("le", lambda v, b: v <= b, "<="),
        ):
            b = meta[bound]
            if b is not None and not test(value, b):
                shown_b = b / _SUFFIX_FACTOR[meta["unit"]]
                raise SpecError(
                    f"{where}{meta['key']} = {shown!r}: out of range; "
                    f"allowed: {word} {shown_b:.6g} {meta['unit']}".rstrip()
                )


@dataclass(frozen=True)
class BlankSpec:
    """Hypoid blank design inputs of ISO 23509:2016 Method 1 (SI).

    Attributes
    ----------
    pinion_teeth, gear_teeth : int
    shaft_angle : float [rad]
    offset : float [m]
        Hypoid offset ``a`` (> 0; its side follows from the hands).
    gear_outer_pitch_diameter, gear_outer_cone_distance : float or None [m]
        Exactly one of them.
    gear_face_width : float [m]
    pinion_mean_spiral_angle : float [rad]
        Desired pinion mean spiral angle ``beta_Delta1``.
    cutter_radius : float [m]
        Nominal cutter radius ``rc0``.
    drive_pressure_angle, coast_pressure_angle : float [rad]
        Nominal design pressure angles ``alpha_dD``, ``alpha_dC``.
    limit_pressure_angle_factor : float [-]
        ``f_alim`` (0 standard, 1 balanced generated angles).
    addendum_factor, dedendum_factor, profile_shift, thickness_modification : float [-]
        ``k_hap``, ``k_hfp``, ``x_hm1``, ``x_smn``.
    outer_normal_backlash : float [m]
    depth_taper : str
        ``standard``, ``uniform``, ``duplex``, ``trl`` (Annex C.5) or ``given``.
    gear_addendum_angle, gear_dedendum_angle : float or None [rad]
        Required with ``depth_taper = "given"``.
    pinion_hand : str
        ``left`` or ``right``; the gear has the opposite hand.
    """

    pinion_teeth: int = _f("pinion_teeth", ge=3, kind=int)
    gear_teeth: int = _f("gear_teeth", ge=3, kind=int)
    offset: float = _f("offset_mm", gt=0.0)
    gear_face_width: float = _f("gear_face_width_mm", gt=0.0)
    pinion_mean_spiral_angle: float = _f("pinion_mean_spiral_angle_deg", gt=0.0, lt=0.5 * math.pi)
    cutter_radius: float = _f("cutter_radius_mm", gt=0.0)
    gear_outer_pitch_diameter: float | None = _f(
        "gear_outer_pitch_diameter_mm", default=None, gt=0.0
    )
    gear_outer_cone_distance: float | None = _f("gear_outer_cone_distance_mm", default=None, gt=0.0)
    shaft_angle: float = _f("shaft_angle_deg", default=0.5 * math.pi, gt=0.0, lt=math.pi)
    drive_pressure_angle: float = _f(
        "drive_pressure_angle_deg", default=20.0 * DEG, gt=0.0, lt=0.5 * math.pi
    )
    coast_pressure_angle: float = _f(
        "coast_pressure_angle_deg", default=20.0 * DEG, gt=0.0, lt=0.5 * math.pi
    )
    limit_pressure_angle_factor: float = _f(
        "limit_pressure_angle_factor", default=1.0, ge=0.0, le=1.0
    )
    addendum_factor: float = _f("addendum_factor", default=1.0, gt=0.0)
    dedendum_factor: float = _f("dedendum_factor", default=1.25, gt=0.0)
    profile_shift: float = _f("profile_shift", default=0.0, gt=-1.0, lt=1.0)
    thickness_modification: float = _f("thickness_modification", default=0.0, gt=-0.5, lt=0.5)
    outer_normal_backlash: float = _f("outer_normal_backlash_mm", default=0.0, ge=0.0)
    depth_taper: str = _f(
        "depth_taper",
        default="standard",
        kind=str,
        choices=("standard", "uniform", "duplex", "trl", "given"),
    )
    gear_addendum_angle: float | None = _f("gear_addendum_angle_deg", default=None)
    gear_dedendum_angle: float | None = _f("gear_dedendum_angle_deg", default=None)
    pinion_hand: str = _f("pinion_hand", default="left", kind=str, choices=("left", "right"))

    def __post_init__(self):
        _check(self)
        if (self.gear_outer_pitch_diameter is None) == (self.gear_outer_cone_distance is None):
            raise SpecError(
                "gear_outer_pitch_diameter_mm / gear_outer_cone_distance_mm: give "
                "exactly one of them"
            )
        if self.gear_teeth < self.pinion_teeth:
            raise SpecError(
                f"gear_teeth = {self.gear_teeth}: out of range; allowed: >= "
                f"pinion_teeth = {self.pinion_teeth}"
            )
        if self.depth_taper == "given" and (
            self.gear_addendum_angle is None or self.gear_dedendum_angle is None
        ):
            raise SpecError(
                "depth_taper = 'given' needs gear_addendum_angle_deg and gear_dedendum_angle_deg"
            )


@dataclass(frozen=True)
class CutterSpec:
    """Cutter data not fixed by the blank design (SI).

    Attributes
    ----------
    gear_edge_radius, pinion_edge_radius : float [m]
        Blade tip (edge) radius that generates the fillet.
    """

    gear_edge_radius: float = _f("gear_edge_radius_mm", default=0.5 * MM, ge=0.0)
    pinion_edge_radius: float = _f("pinion_edge_radius_mm", default=0.5 * MM, ge=0.0)

    def __post_init__(self):
        _check(self)


@dataclass(frozen=True)
class SynthesisSpec:
    """Local-synthesis targets at the mean contact point (Litvin & Fuentes 2004, 9.2).

    Attributes
    ----------
    drive_path_angle, coast_path_angle : float or None [rad]
        Angle of the contact path on the gear flank of each flank pair,
        measured in the tangent plane from the gear's profile direction
        (towards the top) towards its heel, in ``[0, 180)`` deg. ``None`` keeps
        the natural direction that the other two targets give (the cradle
        angle is then not varied).
    ellipse_major_axis : float [m]
        Full length ``2a`` of the contact ellipse at the elastic approach.
    te_amplitude : float [rad]
        Amplitude of the parabolic TE over one mesh cycle ``2 pi / N1`` (gear rad).
    elastic_approach : float [m]
        Approach ``delta`` defining the ellipse (6.35 um by convention).
    pinion_root : {"local_synthesis", "root_cone"}
        Where the pinion's root is cut: ``"local_synthesis"`` (default) leaves
        it where the six local-synthesis settings put the blade tip;
        ``"root_cone"`` also puts the blade tip plane tangent to the blank's
        root cone at the mean section (:func:`contact.machine.synthesize_pinion`
        with the blank: slide of the cutter, blade angle and machine root angle
        join the unknowns), which keeps the pinion fillet out of the gear
        tip's path.
    """

    drive_path_angle: float | None = _f("drive_path_angle_deg", default=None, ge=0.0, lt=math.pi)
    coast_path_angle: float | None = _f("coast_path_angle_deg", default=None, ge=0.0, lt=math.pi)

    def path_angle(self, flank: str) -> float | None:
        """Prescribed path angle [rad] of ``flank`` (``None``: natural)."""
        return self.drive_path_angle if flank == "drive" else self.coast_path_angle

    ellipse_major_axis: float = _f("ellipse_major_axis_mm", default=10.0 * MM, gt=0.0)
    te_amplitude: float = _f("te_amplitude_arcsec", default=8.0 * ARCSEC, gt=0.0)
    elastic_approach: float = _f("elastic_approach_um", default=6.35 * UM, gt=0.0)
    pinion_root: str = _f(
        "pinion_root", default="local_synthesis", kind=str, choices=("local_synthesis", "root_cone")
    )

    def __post_init__(self):
        _check(self)


@dataclass(frozen=True)
class MachineSettings:
    """Cradle-machine settings of one member and flank (SI), seed 001 naming.

    Attributes
    ----------
    radial_setting : float [m]
        ``Sr``, cradle axis to cutter centre.
    cradle_angle : float [rad]
        ``q``, angular position of the cutter centre on the cradle.
    machine_root_angle : float [rad]
        ``gamma_m``, work axis to cradle plane.
    sliding_base : float [m]
        ``XB``, work head along the cradle axis.
    blank_offset : float [m]
        ``Em``, work axis offset from the cradle axis.
    machine_centre_to_back : float [m]
        ``XD``, work crossing point along the work axis.
    ratio_of_roll : float or None [-]
        ``Ra = omega_work / omega_cradle`` (signed, work turning about ``+z_w``
        while the cradle turns about ``+z_m``); ``None`` for a formate member.
    modified_roll_c, modified_roll_d : float [1/rad], [1/rad^2]
        Work roll ``phi = Ra (psi - C psi^2 - D psi^3)``.
    tilt, swivel : float [rad]
        Cutter tilt ``i`` and swivel ``j``.
    point_radius : float [m]
        Blade point radius at the cutter tip for this flank.
    blade_angle : float [rad]
        Blade (profile) angle of this flank, > 0.
    edge_radius : float [m]
        Blade tip radius (fillet generator).
    blade : str
        ``outside`` (cuts the concave flank) or ``inside`` (convex flank).
    """

    radial_setting: float = _f("radial_setting_mm", ge=0.0)
    cradle_angle: float = _f("cradle_angle_deg")
    machine_root_angle: float = _f("machine_root_angle_deg")
    sliding_base: float = _f("sliding_base_mm")
    blank_offset: float = _f("blank_offset_mm")
    machine_centre_to_back: float = _f("machine_centre_to_back_mm")
    point_radius: float = _f("point_radius_mm", gt=0.0)
    blade_angle: float = _f("blade_angle_deg", gt=0.0, lt=0.5 * math.pi)
    blade: str = _f("blade", kind=str, choices=("outside", "inside"))
    edge_radius: float = _f("edge_radius_mm", default=0.0, ge=0.0)
    ratio_of_roll: float | None = _f("ratio_of_roll", default=None)
    modified_roll_c: float = _f("modified_roll_c", default=0.0)
    modified_roll_d: float = _f("modified_roll_d", default=0.0)
    tilt: float = _f("tilt_deg", default=0.0)
    swivel: float = _f("swivel_deg", default=0.0)

    def __post_init__(self):
        _check(self)


@dataclass(frozen=True)
class EaseOffSpec:
    """Ease-off design parameters of seed 002 (SI); see :mod:`contact.easeoff`.

    Attributes
    ----------
    eps0 : float [rad]
        Constant pinion-angle offset of the predesigned TE.
    eps1 : float [-]
        Linear TE coefficient.
    eps2 : float [1/rad]
        Parabolic TE coefficient between the roll angles ``lambda1`` and ``lambda2``.
    eps3, eps4 : float [1/rad]
        Extra parabolic TE coefficients before ``lambda1`` and after ``lambda2``.
    lambda1, lambda2 : float [rad]
        Pinion roll angles bounding the central parabola, ``lambda1 <= 0 <= lambda2``.
    d1, d2 : float [1/m]
        Parabolic relief along the contact line beyond ``q1`` (heel side) and
        before ``q2`` (toe side).
    q1, q2 : float [m]
        Start of the contact-line relief, ``q2 <= q1``.
    theta_a : float [rad]
        Direction of the contact line in the pinion axial section, from the
        pinion axis towards the tooth top.
    """

    eps0: float = _f("eps0_arcsec", default=0.0)
    eps1: float = _f("eps1", default=0.0)
    eps2: float = _f("eps2_per_rad", default=0.0)
    eps3: float = _f("eps3_per_rad", default=0.0)
    eps4: float = _f("eps4_per_rad", default=0.0)
    lambda1: float = _f("lambda1_deg", default=-180.0 * DEG, le=0.0)
    lambda2: float = _f("lambda2_deg", default=180.0 * DEG, ge=0.0)
    d1: float = _f("d1_per_mm", default=0.0)
    d2: float = _f("d2_per_mm", default=0.0)
    q1: float = _f("q1_mm", default=0.0)
    q2: float = _f("q2_mm", default=0.0)
    theta_a: float = _f("theta_a_deg", default=0.0)

    def __post_init__(self):
        _check(self)
        if self.q2 > self.q1:
            raise SpecError(
                f"q2_mm = {self.q2 / MM:g}: out of range; allowed: <= q1_mm = {self.q1 / MM:g}"
            )


@dataclass(frozen=True)
class ReliefSpec:
    """Profile and end relief of both pinion flanks on top of the generated surfaces (SI).

    Each relief is a parabola in the tooth height (root and tip) or in the cone
    distance (ends) that starts with zero slope and removes ``amount`` at the
    flank edge; :func:`contact.tables_builder.pinion_relief` gives the normal
    depth removed at a point, which the loaded contact adds to the separations.

    Attributes
    ----------
    root_relief : float [m]
        Depth removed at the working-depth limit of the pinion (dedendum less
        the clearance: where the gear's tip edge meets it). Key ``pinion_root_relief_um``.
    root_relief_height : float [m]
        Height above that limit over which the root relief runs out. Key
        ``pinion_root_relief_height_mm``.
    tip_relief : float [m]
        Depth removed at the pinion's face cone (its tip edge). Key ``pinion_tip_relief_um``.
    tip_relief_height : float [m]
        Height below the face cone over which it runs out. Key ``pinion_tip_relief_height_mm``.
    end_relief : float [m]
        Depth removed at the toe and heel ends of the face width. Key ``end_relief_um``.
    end_relief_length : float [m]
        Cone-distance length from each end over which it runs out. Key ``end_relief_length_mm``.

    Notes
    -----
    A root relief of the generated member is what a blade with a tip
    protuberance (Gleason "Toprem") cuts, and profile and end relief keep a
    loaded contact off the tooth edges where the flanks of an unrelieved pair
    meet the mate's tip edge; the amounts are design choices of the order of the
    elastic approach at the load where edge contact is to begin.
    """

    root_relief: float = _f("pinion_root_relief_um", default=0.0, ge=0.0)
    root_relief_height: float = _f("pinion_root_relief_height_mm", default=0.0, ge=0.0)
    tip_relief: float = _f("pinion_tip_relief_um", default=0.0, ge=0.0)
    tip_relief_height: float = _f("pinion_tip_relief_height_mm", default=0.0, ge=0.0)
    end_relief: float = _f("end_relief_um", default=0.0, ge=0.0)
    end_relief_length: float = _f("end_relief_length_mm", default=0.0, ge=0.0)

    def __post_init__(self):
        _check(self)
        for amount, extent in (
            ("root_relief", "root_relief_height"),
            ("tip_relief", "tip_relief_height"),
            ("end_relief", "end_relief_length"),
        ):
            if getattr(self, amount) > 0.0 and not getattr(self, extent) > 0.0:
                keys = {f.name: f.metadata["key"] for f in dataclasses.fields(self)}
                raise SpecError(
                    f"{keys[extent]} = {getattr(self, extent) / MM:g}: out of range; allowed: "
                    f"> 0 when {keys[amount]} = {getattr(self, amount) / UM:g} > 0"
                )


#: members and flanks of the ``[machine.MEMBER.FLANK]`` tables
MEMBERS = ("pinion", "gear")
FLANKS = ("drive", "coast")
#: blade cutting each member's flank: the outside blade cuts the concave side
BLADE = {
    ("pinion", "drive"): "outside",
    ("pinion", "coast"): "inside",
    ("gear", "drive"): "inside",
    ("gear", "coast"): "outside",
}


@dataclass(frozen=True)
class GearSet:
    """A complete gear-set specification (SI).

    ``{member}_machine_{flank}`` are the user-given settings of
    ``[machine.MEMBER.FLANK]`` (``None``: derived); each must use the blade
    of :data:`BLADE`, a pinion's a ratio of roll, a gear's none.
    """

    name: str
    blank: BlankSpec
    cutter: CutterSpec = CutterSpec()
    synthesis: SynthesisSpec = SynthesisSpec()
    gear_machine_drive: MachineSettings | None = None
    gear_machine_coast: MachineSettings | None = None
    pinion_machine_drive: MachineSettings | None = None
    pinion_machine_coast: MachineSettings | None = None
    easeoff: EaseOffSpec | None = None
    relief: ReliefSpec | None = None
    description: str = ""
    source: str = ""
    source_file: str | None = None

    def __post_init__(self):
        where = f"{self.source_file}: " if self.source_file else ""
        for (member, flank), blade in BLADE.items():
            s = self.machine_settings(member, flank)
            if s is None:
                continue
            table = f"{where}[machine.{member}.{flank}]"
            if s.blade != blade:
                side = "concave" if blade == "outside" else "convex"
                raise SpecError(
                    f"{table} blade = {s.blade!r}: the {member}'s {flank} flank is its {side} "
                    f"side, cut by the {blade} blade; allowed: {blade!r}"
                )
            if member == "pinion" and s.ratio_of_roll is None:
                raise SpecError(
                    f"{table} ratio_of_roll: missing; the pinion is generated, its settings "
                    "need the ratio of roll"
                )
            if member == "gear" and (
                s.ratio_of_roll is not None or s.modified_roll_c or s.modified_roll_d
            ):
                raise SpecError(
                    f"{table} ratio_of_roll = {s.ratio_of_roll!r}, modified_roll_c = "
                    f"{s.modified_roll_c!r}, modified_roll_d = {s.modified_roll_d!r}: the gear "
                    "is formate-cut (no roll); allowed: none of these keys"
                )

    def machine_settings(self, member: str, flank: str) -> MachineSettings | None:
        """User-given settings of ``[machine.MEMBER.FLANK]`` (``None``: derived)."""
        return getattr(self, f"{member}_machine_{flank}")


def _from_table(cls, table: dict, file, section: str):
    fields = {f.metadata["key"]: f for f in dataclasses.fields(cls) if "key" in f.metadata}
    kwargs = {}
    for key, value in table.items():
        if key not in fields:
            near = difflib.get_close_matches(key, list(fields), n=1, cutoff=0.5)
            hint = f"; did you mean {near[0]!r}?" if near else ""
            raise SpecError(
                f"{file}: [{section}] {key}: unknown key; allowed: "
                f"{', '.join(sorted(fields))}{hint}"
            )
        f = fields[key]
        kind = f.metadata["kind"]
        if kind is float:
            if isinstance(value, bool) or not isinstance(value, (int, float)):
                raise SpecError(f"{file}: [{section}] {key} = {value!r}: must be a number")
            kwargs[f.name] = float(value) * _SUFFIX_FACTOR[f.metadata["unit"]]
        elif kind is int:
            if isinstance(value, bool) or not isinstance(value, int):
                raise SpecError(f"{file}: [{section}] {key} = {value!r}: must be an integer")
            kwargs[f.name] = value
        else:
            if not isinstance(value, str):
                raise SpecError(f"{file}: [{section}] {key} = {value!r}: must be a string")
            kwargs[f.name] = value
    missing = [
        f.metadata["key"]
        for f in dataclasses.fields(cls)
        if "key" in f.metadata and f.default is dataclasses.MISSING and f.name not in kwargs
    ]
    if missing:
        raise SpecError(f"{file}: [{section}] missing required keys: {', '.join(missing)}")
    try:
        return cls(**kwargs)
    except SpecError as err:
        raise SpecError(f"{file}: [{section}] {err}") from None


def _subtable(parent: dict, key: str, path, section: str) -> dict:
    """The table ``parent[key]`` (empty if absent); a value that is not a table is an error."""
    value = parent.get(key, {})
    if not isinstance(value, dict):
        raise SpecError(
            f"{path}: {section} = {value!r}: must be a table ([{section}] with its keys)"
        )
    return value


def _machine_tables(data: dict, path) -> dict:
    """``{(member, flank): table}`` of the given ``[machine.MEMBER.FLANK]`` tables.

    Every key below ``machine`` must be a member, below it a flank (a
    misspelt name would otherwise leave the settings derived without a word).
    """
    machine = _subtable(data, "machine", path, "machine")
    out = {}
    for member in machine:
        if member not in MEMBERS:
            raise unknown_name_error(
                "table", f"machine.{member}", [f"machine.{m}" for m in MEMBERS], where=str(path)
            )
        tables = _subtable(machine, member, path, f"machine.{member}")
        for flank in tables:
            if flank not in FLANKS:
                raise unknown_name_error(
                    "table",
                    f"machine.{member}.{flank}",
                    [f"machine.{member}.{f}" for f in FLANKS],
                    where=str(path),
                )
            section = f"machine.{member}.{flank}"
            out[member, flank] = _subtable(tables, flank, path, section)
    return out


def read_gearset(path: str | PathLike) -> GearSet:
    """Read a gear-set TOML file into a :class:`GearSet` (SI).

    Parameters
    ----------
    path : str or path-like
        TOML file.

    Raises
    ------
    SpecError
        Missing file, unknown or missing keys and tables (with the closest
        valid name), wrong types, out-of-range values; the message names the
        file and table.
    """
    path = Path(path)
    try:
        data = tomllib.loads(path.read_text())
    except tomllib.TOMLDecodeError as err:
        raise SpecError(f"{path}: not valid TOML: {err}") from None
    except OSError as err:
        raise SpecError(
            f"{path}: cannot read the gear-set file ({err.strerror}); allowed: an existing "
            "TOML file or a preset name (contact.gearsets.list_gearsets())"
        ) from None
    top = {
        "name",
        "description",
        "source",
        "blank",
        "cutter",
        "synthesis",
        "machine",
        "easeoff",
        "relief",
    }
    for key in data:
        if key not in top:
            near = difflib.get_close_matches(key, list(top), n=1, cutoff=0.5)
            hint = f"; did you mean {near[0]!r}?" if near else ""
            raise SpecError(
                f"{path}: {key}: unknown table or key; allowed: {', '.join(sorted(top))}{hint}"
            )
    if "blank" not in data:
        raise SpecError(f"{path}: missing table [blank]")
    machine = _machine_tables(data, path)

    def table(cls, section):
        return _from_table(cls, _subtable(data, section, path, section), path, section)

    def optional(cls, section):
        return table(cls, section) if section in data else None

    def settings(member, flank):
        given = machine.get((member, flank))
        section = f"machine.{member}.{flank}"
        return None if given is None else _from_table(MachineSettings, given, path, section)

    return GearSet(
        name=str(data.get("name", path.stem)),
        description=str(data.get("description", "")),
        source=str(data.get("source", "")),
        blank=table(BlankSpec, "blank"),
        cutter=table(CutterSpec, "cutter"),
        synthesis=table(SynthesisSpec, "synthesis"),
        gear_machine_drive=settings("gear", "drive"),
        gear_machine_coast=settings("gear", "coast"),
        pinion_machine_drive=settings("pinion", "drive"),
        pinion_machine_coast=settings("pinion", "coast"),
        easeoff=optional(EaseOffSpec, "easeoff"),
        relief=optional(ReliefSpec, "relief"),
        source_file=str(path),
    )


def to_file_units(spec) -> dict:
    """A spec dataclass as ``{file key: value in file units}`` (``None`` values omitted).

    >>> to_file_units(SynthesisSpec())["ellipse_major_axis_mm"]
    10.0
    """
    out = {}
    for f in dataclasses.fields(spec):
        if "key" not in f.metadata:
            continue
        value = getattr(spec, f.name)
        if value is None:
            continue
        if f.metadata["kind"] is float:
            value = float(value) / _SUFFIX_FACTOR[f.metadata["unit"]]
        out[f.metadata["key"]] = value
    return out
