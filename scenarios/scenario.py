"""Scenario: everything one simulation run needs, as a tree of frozen dataclasses.

A scenario file is TOML; every key is optional and defaults to the seed 003
light-van acceleration (the default scenario ``seed003_acceleration``). Keys
carry their unit (``mass_kg``, ``backlash_half_um``); values are converted to SI
once, at load. :meth:`Scenario.to_toml` writes a scenario back so that loading
the text gives the same scenario.

Layout of a file (tables in any order)::

    name = "..."; description = "..."; gearset = "..."; mesh_table = "file.nc"
    [vehicle]  [vehicle.rolling_resistance]  [engine]  [engine.ripple]
    [gearbox]  [drive]  [driver]  [model]  [solver]  [output]

``[model]`` names its template with ``kind``: ``"torsional"`` (the 2-DOF
pinion–gear model, :class:`TorsionalModelSpec`, the default) or
``"driveline"`` (engine, clutch, gearbox, propshaft, mesh, differential,
half-shafts and vehicle, :class:`DrivelineModelSpec`, with the sub-tables
``[model.clutch]``, ``[model.propshaft]``, ``[model.half_shafts]`` and
``[model.mesh_friction]``).

References
----------
.. [1] M. Mohammadpour et al., Proc. IMechE Part K 228(1), 19–33, 2014.
   doi:10.1177/1464419313496559
"""

from __future__ import annotations

import dataclasses
import functools
import tomllib
from dataclasses import dataclass
from os import PathLike
from pathlib import Path
from typing import ClassVar

import numpy as np

from ._spec import (
    check_fields,
    dumps,
    from_table,
    from_variant_table,
    nested_field,
    spec_field,
    to_table,
    to_variant_table,
)
from .driver import Driver
from .engine import Engine
from .errors import SpecError, unknown_name_error
from .gearbox import Gearbox, check_upshift_speeds
from .manoeuvre import Drive, Manoeuvre, Trajectory, read_drive, reference_trajectory, write_drive
from .units import (
    deg_to_rad,
    degc_to_k,
    k_to_degc,
    m_to_mm,
    m_to_um,
    mm_to_m,
    rad_to_deg,
    radps_to_rpm,
    rpm_to_radps,
    um_to_m,
)
from .vehicle import Vehicle, read_vehicle

SCENARIO_DIR = Path(__file__).with_name("data") / "scenarios"
DEFAULT_SCENARIO = "seed003_acceleration"
DEFAULT_GEARSET = "mohammadpour2014_13x36"


def _read_mesh_friction(table, *, file=None, section=None):
    """Read a ``[model.mesh_friction]`` table (:class:`MeshFrictionSpec`, defined below)."""
    return from_table(MeshFrictionSpec, table, file=file, section=section)


@dataclass(frozen=True)
class TorsionalModelSpec:
    """Parameters of the 2-DOF torsional pinion–gear model (seed 003).

    Attributes
    ----------
    pinion_inertia : float [kg·m²]
        Seed 003 table 1: 1734e-6 (includes shafts on the pinion side).
    gear_inertia : float [kg·m²]
        Seed 003 table 1: 5.81e-2 (includes the rear-axle parts).
    backlash_half : float [m]
        Half backlash ``b`` along the line of action (eq. 4 of [1]); key
        ``backlash_half_um``. Default 60 µm: half of a 0.12 mm total normal
        backlash, within the 0.10–0.20 mm usual for automotive hypoid sets of
        this size (an assumption; seed 003 gives no value).
    mesh_damping_ratio : float [-]
        Viscous mesh damping as a fraction of critical for the two-inertia mesh
        mode, default 0.05 (typical 0.03–0.1 for gear meshes; assumed).
    friction_coefficient : float [-]
        Constant flank friction coefficient of the friction hook, default 0.05
        (EHL gear contacts 0.02–0.08; assumed until the tribology model is used).
    mesh_friction : MeshFrictionSpec or None
        ``[model.mesh_friction]``: flank friction from the tribology models
        (:func:`drivetrain.friction.scenario_friction`); None (table omitted,
        the default): the constant ``friction_coefficient``.
    """

    KIND: ClassVar[str] = "torsional"
    pinion_inertia: float = spec_field("pinion_inertia_kgm2", 1734e-6, unit="kg m2", gt=0.0)
    gear_inertia: float = spec_field("gear_inertia_kgm2", 5.81e-2, unit="kg m2", gt=0.0)
    backlash_half: float = spec_field(
        "backlash_half_um",
        um_to_m(60.0),
        unit="um",
        to_si=um_to_m,
        from_si=m_to_um,
        ge=0.0,
        lt=1e-3,
    )
    mesh_damping_ratio: float = spec_field("mesh_damping_ratio", 0.05, ge=0.0, le=1.0)
    friction_coefficient: float = spec_field("friction_coefficient", 0.05, ge=0.0, lt=1.0)
    mesh_friction: MeshFrictionSpec | None = spec_field(
        "mesh_friction", None, kind="nested", reader=_read_mesh_friction, writer=to_table
    )

    def __post_init__(self):
        check_fields(self)


@dataclass(frozen=True)
class ClutchSpec:
    """Dry clutch with its torsional damper (driveline template).

    The clutch is a Coulomb slider of capacity ``c(t)·capacity`` in series with
    the disc's torsional damper (spring and viscous damper): it sticks while
    the damper torque stays within the capacity and slips at exactly the
    capacity otherwise (:func:`drivetrain.driveline.clutch_torque`).

    Attributes
    ----------
    disc_inertia : float [kg·m²]
        Clutch disc, gearbox input shaft and the gears turning with it,
        referred to the gearbox input; key ``disc_inertia_kgm2``, default 0.015
        (assumed: a 240 mm disc of about 0.008 kg·m² plus the input shaft).
    capacity : float [N·m]
        Torque capacity when fully engaged; key ``capacity_Nm``, default 450
        (1.45 times the 310 N·m engine peak, within the usual 1.3–1.6 reserve).
    damper_stiffness : float [N·m/rad]
        Torsional stiffness of the disc damper springs; key
        ``damper_stiffness_Nm_per_rad``, default 800 (about 14 N·m/deg, usual
        for light-van clutch discs; assumed).
    damper_damping : float [N·m·s/rad]
        Viscous equivalent of the damper's friction hysteresis; key
        ``damper_damping_Nms_per_rad``, default 1.0 (about 15 % of critical
        for the disc-on-flywheel mode; assumed). It also sets the relaxation
        time ``damping/stiffness`` of the slipping lining, which must span a
        few integration steps.
    engage_time : float [s]
        Duration of each capacity ramp when the clutch opens or closes for a
        shift; key ``engage_time_s``, default 0.1 (a quick manual shift).
    launch_speed : float [rad/s]
        Engine speed the driver holds while the clutch slips at a launch; key
        ``launch_engine_speed_rpm``, default 1100 rpm (assumed).
    """

    disc_inertia: float = spec_field("disc_inertia_kgm2", 0.015, unit="kg m2", gt=0.0)
    capacity: float = spec_field("capacity_Nm", 450.0, unit="N m", gt=0.0)
    damper_stiffness: float = spec_field(
        "damper_stiffness_Nm_per_rad", 800.0, unit="N m/rad", gt=0.0
    )
    damper_damping: float = spec_field("damper_damping_Nms_per_rad", 1.0, unit="N m s/rad", gt=0.0)
    engage_time: float = spec_field("engage_time_s", 0.1, unit="s", gt=0.0, le=2.0)
    launch_speed: float = spec_field(
        "launch_engine_speed_rpm",
        rpm_to_radps(1100.0),
        unit="rpm",
        to_si=rpm_to_radps,
        from_si=radps_to_rpm,
        gt=0.0,
    )

    def __post_init__(self):
        check_fields(self)


@dataclass(frozen=True)
class ShaftSpec:
    """A torsional shaft: stiffness and viscous damping (driveline template).

    Attributes
    ----------
    stiffness : float [N·m/rad]
        Key ``stiffness_Nm_per_rad``.
    damping : float [N·m·s/rad]
        Key ``damping_Nms_per_rad``.
    """

    stiffness: float = spec_field("stiffness_Nm_per_rad", 1.0e4, unit="N m/rad", gt=0.0)
    damping: float = spec_field("damping_Nms_per_rad", 0.5, unit="N m s/rad", ge=0.0)

    def __post_init__(self):
        check_fields(self)


#: Propshaft of the seed 003 van (assumed: a steel tube of 60 mm x 1.6 mm wall
#: and 1.4 m with its joints, 1.0e4 N·m/rad; damping 0.5 N·m·s/rad gives about
#: 6 % of critical for the pinion-on-propshaft mode near 400 Hz).
VAN_PROPSHAFT = ShaftSpec(stiffness=1.0e4, damping=0.5)
#: Both half-shafts in parallel (assumed: two solid shafts of 28 mm and 0.6 m,
#: G·J/L = 6e3 N·m/rad each); 5 N·m·s/rad is steel's material damping of
#: about 2 % (the shuffle mode is damped by the tyres).
VAN_HALF_SHAFTS = ShaftSpec(stiffness=1.2e4, damping=5.0)

FRICTION_MODELS = ("eyring_greenwood_tripp", "xu_kahraman", "constant")


@dataclass(frozen=True)
class MeshFrictionSpec:
    """Flank friction of the driveline's hypoid mesh from the tribology functions.

    The coefficient model is evaluated over the mesh cycle with the mean-point
    kinematics of the blank data below (``contact.tribology.kinematics``) into a
    loss map over pinion torque and speed; the dynamic model and the
    quasi-static path both read that map.

    Attributes
    ----------
    model : str
        ``"eyring_greenwood_tripp"`` (seed 003 eqs. 17–29, default),
        ``"xu_kahraman"`` (seed 000) or ``"constant"`` (``model.friction_coefficient``).
    lubricant : str
        Lubricant preset (``contact.tribology``), default
        ``"mohammadpour2014_table6"`` (seed 003 table 6).
    oil_temperature : float [K]
        Bulk oil temperature; key ``oil_temperature_C``, default 80 °C (assumed;
        seed 003 gives none).
    roughness : float [m]
        Composite rms roughness; key ``roughness_um``, default 0.707 µm
        (seed 003 table 5: 0.5 µm per surface, combined as √2·0.5).
    pinion_mean_radius : float [m]
        Key ``pinion_mean_radius_mm``, default 32.036 (seed 003 tables 3–4, see
        the packaged table's source).
    pinion_spiral_angle, gear_spiral_angle : float [rad]
        Keys ``*_spiral_angle_deg``, default 45.989° and 27.601° (tables 3–4).
    pinion_pitch_angle, gear_pitch_angle : float [rad]
        Keys ``*_pitch_angle_deg``, default 29.056° and 59.653° (tables 3–4).
    normal_pressure_angle : float [rad]
        Key ``normal_pressure_angle_deg``, default 16.683°: the generated
        drive-flank pressure angle of the 13x36 preset (20° less the ISO 23509
        Method 1 limit pressure angle 3.317°), as in the computed default table.
    coast_normal_pressure_angle : float [rad]
        Key ``coast_normal_pressure_angle_deg``, default 25.817°: the generated
        coast-flank pressure angle of the 13x36 preset. ``contact.design``
        (ISO 23509 Method 1, formula (32)) gives the preset
        (``contact/gearsets/mohammadpour2014_13x36.toml``) the limit pressure
        angle α_lim = −3.3165° and, with ``limit_pressure_angle_factor`` 1,
        α_nD = 20° + α_lim = 16.6835° and α_nC = 22.5° − α_lim = 25.8165°.
    profile_contact_ratio, total_contact_ratio : float [-]
        Default 1.3 and 2.6 (assumed; seed 003: about three pairs in mesh).
    """

    model: str = spec_field("model", "eyring_greenwood_tripp", kind="str", choices=FRICTION_MODELS)
    lubricant: str = spec_field("lubricant", "mohammadpour2014_table6", kind="str")
    oil_temperature: float = spec_field(
        "oil_temperature_C",
        degc_to_k(80.0),
        unit="degC",
        to_si=degc_to_k,
        from_si=k_to_degc,
        gt=233.0,
        lt=473.0,
    )
    roughness: float = spec_field(
        "roughness_um",
        um_to_m(0.707),
        unit="um",
        to_si=um_to_m,
        from_si=m_to_um,
        gt=0.0,
        lt=1e-4,
    )
    pinion_mean_radius: float = spec_field(
        "pinion_mean_radius_mm",
        mm_to_m(32.036),
        unit="mm",
        to_si=mm_to_m,
        from_si=m_to_mm,
        gt=0.0,
    )
    pinion_spiral_angle: float = spec_field(
        "pinion_spiral_angle_deg",
        deg_to_rad(45.989),
        unit="deg",
        to_si=deg_to_rad,
        from_si=rad_to_deg,
        ge=0.0,
        lt=1.5,
    )
    gear_spiral_angle: float = spec_field(
        "gear_spiral_angle_deg",
        deg_to_rad(27.601),
        unit="deg",
        to_si=deg_to_rad,
        from_si=rad_to_deg,
        ge=0.0,
        lt=1.5,
    )
    pinion_pitch_angle: float = spec_field(
        "pinion_pitch_angle_deg",
        deg_to_rad(29.056),
        unit="deg",
        to_si=deg_to_rad,
        from_si=rad_to_deg,
        gt=0.0,
        lt=1.5,
    )
    gear_pitch_angle: float = spec_field(
        "gear_pitch_angle_deg",
        deg_to_rad(59.653),
        unit="deg",
        to_si=deg_to_rad,
        from_si=rad_to_deg,
        gt=0.0,
        lt=1.5,
    )
    normal_pressure_angle: float = spec_field(
        "normal_pressure_angle_deg",
        deg_to_rad(16.683),
        unit="deg",
        to_si=deg_to_rad,
        from_si=rad_to_deg,
        gt=0.0,
        lt=0.8,
    )
    coast_normal_pressure_angle: float = spec_field(
        "coast_normal_pressure_angle_deg",
        deg_to_rad(25.817),
        unit="deg",
        to_si=deg_to_rad,
        from_si=rad_to_deg,
        gt=0.0,
        lt=0.8,
    )
    profile_contact_ratio: float = spec_field("profile_contact_ratio", 1.3, gt=0.0)
    total_contact_ratio: float = spec_field("total_contact_ratio", 2.6, gt=0.0)

    def __post_init__(self):
        check_fields(self)
        if self.total_contact_ratio < self.profile_contact_ratio:
            raise SpecError(
                "must be >= profile_contact_ratio",
                key="total_contact_ratio",
                value=self.total_contact_ratio,
                allowed=f">= {self.profile_contact_ratio:g}",
            )


def _read_shaft(default: ShaftSpec, table, *, file=None, section=None) -> ShaftSpec:
    """A shaft table; keys it omits keep the values of ``default``."""
    read = from_table(ShaftSpec, table, file=file, section=section)
    given = {f.name for f in dataclasses.fields(ShaftSpec) if f.metadata["spec"].key in table}
    return dataclasses.replace(default, **{name: getattr(read, name) for name in given})


def _shaft_field(key: str, default: ShaftSpec):
    """Declare a nested shaft table whose omitted keys keep ``default``'s values."""
    return spec_field(
        key,
        default,
        kind="nested",
        reader=functools.partial(_read_shaft, default),
        writer=to_table,
    )


def _per_krpm_to_per_radps(value):
    """N·m per 1000 rpm -> N·m per rad/s."""
    return value / rpm_to_radps(1000.0)


def _per_radps_to_per_krpm(value):
    """N·m per rad/s -> N·m per 1000 rpm."""
    return value * rpm_to_radps(1000.0)


@dataclass(frozen=True)
class DrivelineModelSpec(TorsionalModelSpec):
    """The full driveline (``[model] kind = "driveline"``), seed 003 light van defaults.

    Engine (``engine.inertia``, torque map and engine-order ripple) – clutch and
    damper (:class:`ClutchSpec`) – gearbox (``[gearbox]`` ratios and
    efficiency, synchroniser) – propshaft (:class:`ShaftSpec`) – hypoid pinion
    and ring gear with the table-driven mesh (the inherited keys of
    :class:`TorsionalModelSpec`; here ``gear_inertia`` is the ring gear and
    differential case alone) – open differential driving both half-shafts
    equally – wheels and the vehicle's translating mass with road load and
    brakes. See :mod:`drivetrain.driveline`.

    Attributes
    ----------
    clutch : ClutchSpec
    propshaft : ShaftSpec
        Between the gearbox output and the pinion; default :data:`VAN_PROPSHAFT`.
    half_shafts : ShaftSpec
        Both shafts in parallel (the differential splits the torque equally);
        default :data:`VAN_HALF_SHAFTS`.
    synchroniser_damping : float [N·m·s/rad]
        Slope of the synchroniser torque near synchronism: torque per unit
        speed difference (referred to the gearbox output) until the cone
        capacity is reached; key ``synchroniser_damping_Nms_per_rad``, default
        3.0 (assumed; the torque is viscous below 13 rad/s of output speed
        difference with the default capacity).
    synchroniser_capacity : float [N·m]
        Largest torque of the synchroniser cone at the gearbox output, reached
        after ``synchroniser_build_up``; key ``synchroniser_capacity_Nm``,
        default 40 (assumed: the cone torque ``n F_a μ R_c / sin α`` of a
        multi-cone 1st/2nd-gear synchroniser of a light van, e.g. 3 cones,
        sleeve force 380 N, μ = 0.1, mean cone radius 40 mm, cone angle 6.5°
        give 40 N·m; a 1→2 upshift at 39 km/h then synchronises 0.22 s after
        the gear change, 0.13 s of it at the capacity).
    synchroniser_build_up : float [s]
        Time over which the cone torque rises linearly from zero to the
        capacity after the synchronisation starts (the shift force building
        up as the sleeve moves onto the blocker ring); key
        ``synchroniser_build_up_s``, default 0.03 (assumed; 0 applies the
        capacity at once).
    tyre_slip_stiffness : float [N]
        Longitudinal slip stiffness of both driven tyres together; key
        ``tyre_slip_stiffness_N``, default 1.28e5 (about 20 times the 3.2 kN
        static load of each rear tyre, usual for passenger and van tyres;
        assumed).
    tyre_relaxation_length : float [m]
        Distance the tyre rolls to build up its slip force; key
        ``tyre_relaxation_length_mm``, default 300 (passenger and van tyres:
        0.2–0.5 m; assumed).
    engine_drag : float [N·m]
        Engine friction (motoring) torque at zero speed; key ``engine_drag_Nm``,
        default 15.
    engine_drag_slope : float [N·m·s/rad]
        Its increase with engine speed; key ``engine_drag_per_krpm_Nm``, default
        5 N·m per 1000 rpm (assumed: friction mean effective pressure of
        1.5–2.4 bar for a 2.2 L diesel, 25 N·m at 2000 rpm).
    mesh_friction : MeshFrictionSpec
    """

    KIND: ClassVar[str] = "driveline"
    clutch: ClutchSpec = nested_field("clutch", ClutchSpec)
    propshaft: ShaftSpec = _shaft_field("propshaft", VAN_PROPSHAFT)
    half_shafts: ShaftSpec = _shaft_field("half_shafts", VAN_HALF_SHAFTS)
    synchroniser_damping: float = spec_field(
        "synchroniser_damping_Nms_per_rad", 3.0, unit="N m s/rad", gt=0.0
    )
    synchroniser_capacity: float = spec_field("synchroniser_capacity_Nm", 40.0, unit="N m", gt=0.0)
    synchroniser_build_up: float = spec_field(
        "synchroniser_build_up_s", 0.03, unit="s", ge=0.0, le=1.0
    )
    tyre_slip_stiffness: float = spec_field("tyre_slip_stiffness_N", 1.28e5, unit="N", gt=0.0)
    tyre_relaxation_length: float = spec_field(
        "tyre_relaxation_length_mm", 0.3, unit="mm", to_si=mm_to_m, from_si=m_to_mm, gt=0.0, le=2.0
    )
    engine_drag: float = spec_field("engine_drag_Nm", 15.0, unit="N m", ge=0.0)
    engine_drag_slope: float = spec_field(
        "engine_drag_per_krpm_Nm",
        5.0 / rpm_to_radps(1000.0),
        unit="N m per 1000 rpm",
        to_si=_per_krpm_to_per_radps,
        from_si=_per_radps_to_per_krpm,
        ge=0.0,
    )
    mesh_friction: MeshFrictionSpec = nested_field("mesh_friction", MeshFrictionSpec)

    def __post_init__(self):
        check_fields(self)


ModelSpec = TorsionalModelSpec | DrivelineModelSpec
_MODELS = {cls.KIND: cls for cls in (TorsionalModelSpec, DrivelineModelSpec)}


def read_model(table, *, file=None, section="model") -> ModelSpec:
    """Read a ``[model]`` table: ``kind`` (``"torsional"`` or ``"driveline"``) and its keys."""
    return from_variant_table(
        _MODELS,
        table,
        tag="kind",
        default=TorsionalModelSpec.KIND,
        what="model kind",
        file=file,
        section=section,
    )


def write_model(model: ModelSpec) -> dict:
    """Write a model spec as a ``[model]`` table (inverse of :func:`read_model`)."""
    return to_variant_table(model, "kind", model.KIND)


#: Fewest integration steps per mesh period a scenario may ask for (issue 6).
MIN_STEPS_PER_MESH_PERIOD = 20


@dataclass(frozen=True)
class SolverSpec:
    """Time integration settings.

    Attributes
    ----------
    step : float [s]
        Largest time step, default 1e-5 s.
    min_steps_per_mesh_period : int
        The step is also kept below one mesh period / this, default and
        minimum :data:`MIN_STEPS_PER_MESH_PERIOD` (fewer steps do not resolve
        the mesh-frequency content of the transmission error).
    min_steps_per_mode_period : int
        ... and below one period of the stiffest mesh mode / this, default 8
        (explicit RK4 at 8 steps per period damps a mode by 0.2 % of critical
        and shifts its frequency by 0.3 %).
    update_period : float [s]
        Period of the driver, engine and clutch controller and of the mesh-slice
        and friction refresh; key ``update_period_s``, default 1 ms.
    duration : float [s] or None
        Simulated time; None = the whole manoeuvre or cycle.
    chunk : float [s]
        Length of the pieces the run is integrated and stored in, default 0.1 s.
    """

    step: float = spec_field("step_s", 1e-5, unit="s", gt=0.0, le=1e-2)
    min_steps_per_mesh_period: int = spec_field(
        "min_steps_per_mesh_period",
        MIN_STEPS_PER_MESH_PERIOD,
        kind="int",
        ge=MIN_STEPS_PER_MESH_PERIOD,
    )
    min_steps_per_mode_period: int = spec_field("min_steps_per_mode_period", 8, kind="int", ge=4)
    update_period: float = spec_field("update_period_s", 1e-3, unit="s", gt=0.0, le=0.1)
    duration: float | None = spec_field("duration_s", None, unit="s", gt=0.0)
    chunk: float = spec_field("chunk_s", 0.1, unit="s", gt=0.0)

    def __post_init__(self):
        check_fields(self)


@dataclass(frozen=True)
class OutputSpec:
    """What the run stores.

    Attributes
    ----------
    store_rate : float [Hz]
        Sampling rate of the stored (decimated) channels, default 10 kHz.
    full_rate_windows : tuple of (float, float) [s]
        Time windows stored at every solver step, e.g. ``[[1.0, 1.2]]``.
    """

    store_rate: float = spec_field("store_rate_hz", 10_000.0, unit="Hz", gt=0.0)
    full_rate_windows: tuple[tuple[float, float], ...] = spec_field(
        "full_rate_windows_s", (), kind="intervals", unit="s", ge=0.0
    )

    def __post_init__(self):
        check_fields(self)


def _read_path(value, *, file=None, section=None) -> Path:
    if not isinstance(value, str) or not value:
        raise SpecError("must be a file path", file=file, key=section, value=value)
    path = Path(value)
    if file is not None and not path.is_absolute():
        path = Path(file).resolve().parent / path
    return path


@dataclass(frozen=True)
class Scenario:
    """A complete simulation scenario (see the module docstring for the file).

    Attributes
    ----------
    name : str
    description : str
    gearset : str
        Gear-set preset name (resolved by ``contact``), default
        ``"mohammadpour2014_13x36"`` (seed 003 tables 3–4).
    mesh_table : Path or None
        MeshTable file, or the name of a packaged table
        (``contact.tables.list_tables()``); None = the gear set's packaged
        default table.
    vehicle : Vehicle
    engine : Engine
    gearbox : Gearbox
    drive : Manoeuvre or CycleDrive
        Default: the seed 003 manoeuvre.
    driver : Driver
    model : TorsionalModelSpec or DrivelineModelSpec
        Default: the 2-DOF torsional model.
    solver : SolverSpec
    output : OutputSpec
    source_file : Path or None
        File the scenario was loaded from (not compared, not written).
    table_files : tuple of (str, Path)
        Tables replaced from vehicle files (:func:`apply_vehicle_file`), as
        ``(table, file)`` in the order applied (not compared, not written);
        :meth:`file_of` tells which file a table came from.
    """

    name: str = spec_field("name", DEFAULT_SCENARIO, kind="str")
    description: str = spec_field("description", "", kind="str")
    gearset: str = spec_field("gearset", DEFAULT_GEARSET, kind="str")
    mesh_table: Path | None = spec_field(
        "mesh_table", None, kind="nested", reader=_read_path, writer=str
    )
    vehicle: Vehicle = nested_field("vehicle", Vehicle, read_vehicle)
    engine: Engine = nested_field("engine", Engine)
    gearbox: Gearbox = nested_field("gearbox", Gearbox)
    drive: Drive = nested_field("drive", Manoeuvre, read_drive, write_drive)
    driver: Driver = nested_field("driver", Driver)
    model: ModelSpec = nested_field("model", TorsionalModelSpec, read_model, write_model)
    solver: SolverSpec = nested_field("solver", SolverSpec)
    output: OutputSpec = nested_field("output", OutputSpec)
    source_file: Path | None = dataclasses.field(default=None, compare=False)
    table_files: tuple[tuple[str, Path], ...] = dataclasses.field(default=(), compare=False)

    def __post_init__(self):
        check_fields(self)
        if self.mesh_table is not None:
            object.__setattr__(self, "mesh_table", Path(self.mesh_table))
        try:
            check_upshift_speeds(self.gearbox, self.engine.max_speed)
        except SpecError as err:
            raise err.located(section="gearbox") from None
        gears = len(self.gearbox.ratios)
        drive = self.drive
        if isinstance(drive, Manoeuvre):
            for key, gear in (("start_gear", drive.start_gear), ("final_gear", drive.final_gear)):
                if gear > gears:
                    raise SpecError(
                        "no such gear in the gearbox",
                        section="drive",
                        key=key,
                        value=gear,
                        allowed=f"1 to {gears}",
                    )
        elif drive.gear_choice == "prescribed":
            _check_prescribed_gears(drive.cycle, gears)
        _check_full_rate_windows(self)

    def file_of(self, section: str) -> Path | None:
        """The file a table's keys came from, for messages about them.

        Parameters
        ----------
        section : str
            Dotted table name, e.g. ``"model.mesh_friction"``, or a top-level key.

        Returns
        -------
        Path or None
            The last vehicle file that set the table or an enclosing one, else
            :attr:`source_file`.
        """
        for table, file in reversed(self.table_files):
            if section == table or section.startswith(f"{table}."):
                return file
        return self.source_file

    def to_toml(self) -> str:
        """The scenario as TOML text, in file units; loading it gives this scenario."""
        return dumps(to_table(self), header=f"Scenario {self.name!r} (scenarios.Scenario.to_toml)")


def _check_prescribed_gears(cycle, gears: int) -> None:
    """Every gear of a prescribing cycle must exist in a gearbox of ``gears`` gears.

    The error names the cycle's CSV file and its ``gear`` column, or for a
    built-in cycle the ``[drive] gear_choice`` that follows it.
    """
    if cycle.gear.max() <= gears:
        return
    first = int(np.argmax(cycle.gear > gears))
    gear = int(cycle.gear[first])
    where = (
        {"section": "drive", "key": "gear_choice", "value": "prescribed"}
        if cycle.source_file is None
        else {"file": cycle.source_file, "key": "gear", "value": gear}
    )
    raise SpecError(
        f"cycle {cycle.name!r} prescribes gear {gear} at t = {cycle.t[first]:g} s, "
        "beyond the gearbox",
        allowed=f"1 to {gears}, or 0 (neutral)",
        hint="remove the gear column, or shift by engine speed: [drive] gear_choice = 'schedule'",
        **where,
    )


def _run_end(scenario: Scenario) -> tuple[float, str]:
    """Longest simulated time of a scenario [s] and what sets it, for messages.

    ``[solver] duration_s`` if given and shorter, else the cycle's duration or
    the manoeuvre's ``max_duration_s``.
    """
    drive = scenario.drive
    if isinstance(drive, Manoeuvre):
        end = drive.max_duration
        what = f"[drive] max_duration_s = {end:g}"
    else:
        end = drive.cycle.duration
        what = f"cycle {drive.cycle.name!r} lasts {end:g} s"
    duration = scenario.solver.duration
    if duration is not None and duration < end:
        return duration, f"[solver] duration_s = {duration:g}"
    return end, what


def _check_full_rate_windows(scenario: Scenario) -> None:
    """Full-rate windows must lie within the run (a window past its end stores nothing)."""
    windows = scenario.output.full_rate_windows
    end, what = _run_end(scenario)
    if all(stop <= end for _, stop in windows):
        return
    raise SpecError(
        f"a window ends after the run ({what})",
        section="output",
        key="full_rate_windows_s",
        value=[list(window) for window in windows],
        allowed=f"windows within [0, {end:g}] s",
    )


def scenario_trajectory(
    scenario: Scenario, final_drive_ratio: float, dt: float = 0.01
) -> Trajectory:
    """Reference trajectory of a manoeuvre scenario (see :func:`reference_trajectory`).

    Parameters
    ----------
    scenario : Scenario
        A scenario whose drive is a :class:`Manoeuvre`; the model's pinion and
        gear inertias enter the equivalent mass.
    final_drive_ratio : float [-]
        Gear / pinion teeth of the scenario's gear set.
    dt : float [s]
        Sampling step.
    """
    if not isinstance(scenario.drive, Manoeuvre):
        raise SpecError(
            "a drive cycle has no reference trajectory; follow drive.cycle instead",
            section="drive",
            key="type",
            value=scenario.drive.KIND,
            allowed="'manoeuvre'",
        )
    return reference_trajectory(
        scenario.drive,
        scenario.vehicle,
        scenario.engine,
        scenario.gearbox,
        final_drive_ratio,
        pinion_inertia=scenario.model.pinion_inertia,
        gear_inertia=scenario.model.gear_inertia,
        dt=dt,
    )


def parse_scenario(text: str, *, file: str | PathLike | None = None) -> Scenario:
    """Build a scenario from TOML text.

    Parameters
    ----------
    text : str
    file : path-like, optional
        Where the text comes from: named in errors, base of relative paths, and
        the default ``name`` (its stem).
    """
    try:
        table = tomllib.loads(text)
    except tomllib.TOMLDecodeError as err:
        raise SpecError(f"not valid TOML ({err})", file=file) from None
    if file is not None:
        table.setdefault("name", Path(file).stem)
    scenario = from_table(Scenario, table, file=file)
    return dataclasses.replace(scenario, source_file=None if file is None else Path(file))


#: Tables a vehicle file may set (the vehicle and its powertrain).
VEHICLE_TABLES = ("vehicle", "engine", "gearbox", "driver", "model")
#: Tables that name their variant with a tag key, and the default variant.
_VARIANT_TAGS = {"model": ("kind", TorsionalModelSpec.KIND)}


def _merged_table(base: dict, override: dict, section: str) -> dict:
    """A table with the keys of ``override`` replacing those of ``base``.

    Sub-tables of ``override`` replace those of ``base`` whole. A table naming
    another variant (``[model] kind``) starts from that variant's defaults: the
    keys of the base variant do not belong to it.
    """
    if section in _VARIANT_TAGS:
        tag, default = _VARIANT_TAGS[section]
        if override.get(tag, base.get(tag, default)) != base.get(tag, default):
            return dict(override)
    return {**base, **override}


def apply_vehicle_file(scenario: Scenario, path: str | PathLike) -> Scenario:
    """The scenario with the tables of a vehicle file merged in.

    Parameters
    ----------
    scenario : Scenario
    path : path-like
        TOML file with any of the tables :data:`VEHICLE_TABLES`; its keys
        replace the scenario's, keys it omits keep the scenario's values. A
        sub-table such as ``[vehicle.rolling_resistance]`` is replaced whole,
        and a ``[model]`` of another ``kind`` replaces the scenario's model
        whole (keys it omits take that kind's defaults).

    Returns
    -------
    Scenario
        With :attr:`Scenario.table_files` naming ``path`` for its tables.

    Raises
    ------
    SpecError
        Missing file, invalid TOML, a table that is not a vehicle table, an
        unknown key or a value out of range, naming ``path``.
    """
    path = Path(path)
    try:
        override = tomllib.loads(path.read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise SpecError("vehicle file not found", file=path) from None
    except tomllib.TOMLDecodeError as err:
        raise SpecError(f"not valid TOML ({err})", file=path) from None
    merged = to_table(scenario)
    for section, table in override.items():
        if section not in VEHICLE_TABLES:
            raise unknown_name_error("vehicle table", section, VEHICLE_TABLES, file=path)
        if not isinstance(table, dict):
            raise SpecError("must be a table", file=path, key=section, value=table)
        merged[section] = _merged_table(merged.get(section, {}), table, section)
    merged["description"] = f"{scenario.description}; vehicle tables from {path}"
    try:
        result = from_table(Scenario, merged)
    except SpecError as err:  # every merged value that can be wrong came from the file
        raise err.located(file=path) from None
    return dataclasses.replace(
        result,
        source_file=scenario.source_file,
        table_files=(*scenario.table_files, *((name, path) for name in _table_names(override))),
    )


def _table_names(tables: dict, prefix: str = "") -> list[str]:
    """Dotted names of the tables of a TOML tree that set keys of their own."""
    names = []
    for key, table in tables.items():
        if isinstance(table, dict):
            name = f"{prefix}{key}"
            if any(not isinstance(value, dict) for value in table.values()):
                names.append(name)
            names.extend(_table_names(table, f"{name}."))
    return names


def list_scenarios() -> list[str]:
    """Names of the built-in scenarios."""
    return sorted(path.stem for path in SCENARIO_DIR.glob("*.toml"))


def default_scenario_name() -> str:
    """Name of the default scenario (the seed 003 acceleration)."""
    return DEFAULT_SCENARIO


def load_scenario(name_or_path: str | PathLike | None = None) -> Scenario:
    """Load a built-in scenario by name or a scenario file by path.

    Parameters
    ----------
    name_or_path : str or path-like, optional
        A name from :func:`list_scenarios` or a ``.toml`` path; None loads the
        default scenario.

    Raises
    ------
    SpecError
        Unknown name (listing the built-in scenarios and the closest), missing
        file, invalid TOML, unknown key (with the closest valid key) or a value
        out of its allowed range.
    """
    if name_or_path is None:
        name_or_path = DEFAULT_SCENARIO
    if not isinstance(name_or_path, PathLike) and str(name_or_path) in list_scenarios():
        path = SCENARIO_DIR / f"{name_or_path}.toml"
    else:
        path = Path(name_or_path)
        if path.suffix.lower() != ".toml" and not path.exists():
            raise unknown_name_error("scenario", str(name_or_path), list_scenarios())
    try:
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise SpecError("scenario file not found", file=path) from None
    return parse_scenario(text, file=path)
