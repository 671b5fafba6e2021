"""Full driveline in exudyn: engine, clutch, gearbox, propshaft, hypoid mesh, half-shafts, vehicle.

Six inertias on one ``NodeGenericODE2`` (one ``ObjectGenericODE2`` with a
diagonal mass matrix and a Python force user function), integrated with
exudyn's explicit RK44:

====  ==========  ====================================================  ======================
 q    symbol      body                                                  inertia
====  ==========  ====================================================  ======================
 0    θ_e         crank train and flywheel                              ``engine.inertia``
 1    θ_d         clutch disc, gearbox input shaft and its gears        ``clutch.disc_inertia``
 2    θ_p         hypoid pinion with the propshaft (seed 003 table 1)   ``model.pinion_inertia``
 3    θ_g         ring gear and differential case (table 1)             ``model.gear_inertia``
 4    θ_w         driven (rear) wheels with hubs and brake discs        ``J_wheels/2``
 5    θ_v         vehicle's translating mass and the undriven wheels    ``m·r_w² + J_wheels/2``
====  ==========  ====================================================  ======================

(``θ_v`` is the vehicle position over the wheel radius, so ``v = r_w·ω_v``.)

Elements between them (each a template of :class:`scenarios.scenario.DrivelineModelSpec`):

- engine torque ``throttle·T_full(ω_e)·(1 + Σ a_k cos(n_k θ_e + φ_k)) − T_drag(ω_e)``
  (full-load map and engine-order ripple of :class:`scenarios.Engine`, seed 003
  eq. 13 with the crank angle itself as the phase);
- clutch: Coulomb slider of capacity ``c(t)·C`` in series with the disc's
  torsional damper (:func:`clutch_law`);
- gearbox and propshaft: ``T_ps = k_ps(θ_d/i_g − θ_p − o) + c_ps(ω_d/i_g − ω_p)``
  with the gearbox efficiency on the input torque; a shift opens the clutch,
  frees the coupling, synchronises the input (a cone synchroniser: viscous
  near synchronism, limited to its capacity, which builds up linearly over
  ``synchroniser_build_up`` from the start of the synchronisation) and
  engages the new ratio with the offset ``o`` set for a continuous (zero)
  propshaft torque;
- the table-driven hypoid mesh, the mesh law of the torsional model
  (:class:`drivetrain.torsional.TorsionalModel`: backlash dead zone,
  time-varying stiffness and TE of the MeshTable slices, damping, friction
  hook whose coefficient follows the tribology loss map of
  :mod:`drivetrain.quasistatic`);
- open differential in straight driving: both half-shafts carry the same
  torque, so they act as one shaft of twice the stiffness on one wheel inertia;
- tyre longitudinal slip with carcass relaxation between the driven wheels
  and the vehicle, ``dT/dt = k_t (ω_w − ω_v) − T·max(|v|, v_0)/σ`` with
  ``k_t = C_x r_w²/σ`` (slip stiffness ``C_x`` of both driven tyres,
  relaxation length ``σ``): in steady state the slip damper
  ``T = C_x r_w²/|v|·(ω_w − ω_v)``, and near the shuffle frequency the
  relaxation damps the driveline's first mode (Pacejka [4]_);
- road load (seed 003 eqs. 8–12, :func:`scenarios.road_load_torque`) and the
  brakes of all wheels (regularised through standstill) on the vehicle.

Twelve more coordinates of the node carry the clutch damper deflection and
the tyre torque (as velocity coordinates) and the work integrals of the
energy balance, integrated with the motion by the same RK4 scheme
(:data:`WORK_TERMS`).

The driver, engine governor, clutch and gearbox sequencing are in
:class:`DrivelineController`; slowly varying inputs are held between its
updates (``solver.update_period``). The step of each chunk follows the
current mesh frequency (at least ``min_steps_per_mesh_period`` steps per mesh
period) and the stiffest mesh mode (``min_steps_per_mode_period`` steps per
period); stored samples are decimated to ``output.store_rate`` except in
full-rate windows; standstills with the clutch open are not integrated but
filled with the resting state (:meth:`DrivelineModel.advance`).

References
----------
.. [1] Mohammadpour M, Theodossiades S, Rahnejat H, Kelly P (2014) Transmission
   efficiency and noise, vibration and harshness refinement of differential
   hypoid gear pairs. Proc IMechE K 228(1):19–33. doi:10.1177/1464419313496559
.. [2] Karnopp D (1985) Computer simulation of stick-slip friction in
   mechanical dynamic systems. J Dyn Syst Meas Control 107(1):100–103
   (stick–slip switching of the clutch slider).
.. [3] Serrarens A, Dassen M, Steinbuch M (2004) Simulation and control of an
   automotive dry clutch. Proc. American Control Conference, 4078–4083
   (clutch with torsional damper, launch control).
.. [4] Pacejka HB (2012) Tyre and Vehicle Dynamics, 3rd ed., Butterworth-
   Heinemann, ch. 7 (transient slip, relaxation length).
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass

import numpy as np

from drivetrain._exudyn import StopRequests, fixed_step_settings
from drivetrain.friction import check_table_friction
from drivetrain.quasistatic import (
    DRIVEN_WHEEL_SHARE,
    TYRE_SLIP_MIN_SPEED,
    CycleFollowingWarning,
    MeshLossMap,
    drive_engaged,
    effective_friction_coefficient,
    mesh_loss_map,
    quasi_static_cycle,
    requested_gear,
    shortfall_intervals,
)
from drivetrain.torsional import (
    ConstantFriction,
    Failure,
    ModelParameterError,
    StopIntegration,
    TableSlices,
    TorsionalParameters,
    build_mesh_law,
    linear_mesh_frequency,
    static_state,
)

__all__ = [
    "BODIES",
    "DRIVELINE_CHANNELS",
    "ENERGY_TERMS",
    "WORK_TERMS",
    "DrivelineController",
    "DrivelineInputs",
    "DrivelineModel",
    "DrivelineParameters",
    "DrivelineSettings",
    "DrivelineSimulation",
    "DrivelineState",
    "clutch_law",
    "driveline_energy_balance",
    "driveline_parameters",
    "initial_state",
    "warn_tracking_shortfall",
]

#: Degrees of freedom (inertias) of the driveline.
BODIES = ("engine", "disc", "pinion", "gear", "wheel", "vehicle")
#: Work integrals [J] carried by the coordinates after the two state coordinates.
WORK_TERMS = (
    "engine_work",
    "clutch_work",
    "gearbox_work",
    "shaft_damping_work",
    "tyre_work",
    "damping_work",
    "friction_work",
    "parametric_work",
    "road_work",
    "brake_work",
    "wheel_work",
)
_N_BODIES = len(BODIES)
_Z = _N_BODIES  # coordinate whose velocity is the clutch damper deflection
_TT = _N_BODIES + 1  # coordinate whose velocity is the tyre torque
_W0 = _N_BODIES + 2  # first work integral
_N_COORDINATES = _W0 + len(WORK_TERMS)

#: Channels a driveline result adds to :data:`drivetrain.result.CHANNELS`:
#: name -> (units, long name).
DRIVELINE_CHANNELS: dict[str, tuple[str, str]] = {
    "disc_speed": ("rad/s", "clutch disc (gearbox input) speed"),
    "wheel_speed": ("rad/s", "driven wheel speed"),
    "clutch_torque": ("N*m", "torque through the clutch and its damper"),
    "halfshaft_torque": ("N*m", "torque of both half-shafts together"),
    "tyre_torque": ("N*m", "traction torque of the driven tyres on the road, r_w x force"),
    "brake_torque": ("N*m", "brake torque of all wheels (opposing the motion)"),
    "mesh_acceleration": (
        "m/s^2",
        "relative acceleration of the mesh point along the line of action, "
        "lambda_p*theta_p'' - lambda_g*theta_g'' (second derivative of the DTE)",
    ),
    "friction_coefficient": ("1", "Coulomb coefficient of the flank-friction hook"),
    "engine_work": ("J", "accumulated engine work, net of engine friction"),
    "clutch_work": ("J", "accumulated clutch slip loss"),
    "gearbox_work": ("J", "accumulated gearbox loss (efficiency and synchroniser)"),
    "shaft_damping_work": ("J", "accumulated damping loss of clutch damper and shafts"),
    "tyre_work": ("J", "accumulated tyre slip loss"),
    "road_work": ("J", "accumulated road-load work"),
    "brake_work": ("J", "accumulated brake work"),
    "wheel_work": ("J", "accumulated positive work of the half-shafts on the wheels"),
}

#: Brake and standstill regularisation speed at the tyre [m/s].
BRAKE_REGULARISATION_SPEED = 0.1
#: Time constant of the driver's pedal response [s] (human drivers act within
#: 0.1–0.3 s; it also keeps the speed loop off the shuffle resonance).
PEDAL_LAG_S = 0.2
#: The driver's integral action works on speed errors below this [m/s] (1 km/h).
INTEGRATION_BAND = 1.0 / 3.6
#: Period of the driver's decisions (gear, demand) and of the road-load and
#: full-load torque updates [s]; clutch, governor and throttle follow every
#: controller update.
DRIVER_PERIOD_S = 0.02
#: Engine governor: proportional gain [N·m/(rad/s)] and integral time [s]
#: (time constant J_e/K_p = 0.1 s with the default 0.25 kg·m² engine).
GOVERNOR_GAIN = 2.5
GOVERNOR_INTEGRAL_TIME = 0.5
#: Time constant of the low-pass filter on the propshaft torque that sets the
#: mesh slice level and the friction operating point [s].
TORQUE_FILTER_S = 0.05
#: A gear leaving mesh waits for its propshaft torque to cross zero unless it is
#: below this already [N·m]; it lets go after RELEASE_TIMEOUT_S at the latest.
RELEASE_TORQUE = 1.0
RELEASE_TIMEOUT_S = 0.1
#: Synchronised when the speed difference at the gearbox output is below
#: this [rad/s] (plus 1 % of the pinion speed).
SYNC_TOLERANCE = 0.5
#: An engine below this fraction of its idle speed has stalled.
STALL_FRACTION = 0.3
#: A standstill is skipped (not integrated) until this long before the drive resumes [s].
PARK_LEAD_S = 2.0
#: Speeds below which the driveline counts as at rest for skipping a standstill [rad/s].
REST_SPEED = 1e-3


# ---------------------------------------------------------------------------
# Plain element laws (scalar, called at every force evaluation)
# ---------------------------------------------------------------------------


def synchroniser_torque(damping, slip_speed, elapsed, capacity, build_up):
    """Torque of a cone synchroniser at the gearbox output.

    Parameters
    ----------
    damping : float [N·m·s/rad]
        Slope ``c`` of the torque near synchronism.
    slip_speed : float [rad/s]
        ``ω_d/i_g − ω_p``, the speed of the gearbox input referred to the
        output less the output's.
    elapsed : float [s]
        Time since the synchronisation started.
    capacity : float [N·m]
        Cone capacity ``T_c`` once built up.
    build_up : float [s]
        Rise time of the capacity (0: at once).

    Returns
    -------
    float [N·m]
        ``c Δω`` limited to ``±T_c min(1, elapsed/build_up)``: on the output
        side it acts with ``Δω``'s sign, on the input side against it, so its
        power ``T Δω >= 0`` is dissipated.

    Notes
    -----
    The cone torque of a synchroniser is ``n F_a μ R_c / sin α`` (cones,
    axial sleeve force, friction coefficient, mean cone radius, cone half
    angle) and rises with the shift force while the sleeve loads the blocker
    ring; the linear term regularises the Coulomb law through synchronism,
    as the clutch damper does for the clutch.
    """
    torque = damping * slip_speed
    if elapsed >= build_up:
        limit = capacity
    elif elapsed <= 0.0:
        return 0.0
    else:
        limit = capacity * elapsed / build_up
    return limit if torque > limit else -limit if torque < -limit else torque


def clutch_law(deflection, slip_speed, capacity, stiffness, damping):
    """Torque of a Coulomb clutch in series with its torsional damper.

    Parameters
    ----------
    deflection : float [rad]
        Damper spring deflection ``z``.
    slip_speed : float [rad/s]
        ``ω_flywheel − ω_disc``.
    capacity : float [N·m]
        Slider capacity, >= 0.
    stiffness : float [N·m/rad]
        Damper spring ``k``.
    damping : float [N·m·s/rad]
        Damper viscous term ``c`` > 0.

    Returns
    -------
    torque : float [N·m]
        Transmitted from flywheel to disc.
    deflection_rate : float [rad/s]
        ``dz/dt``.

    Notes
    -----
    Stick while the damper torque ``k z + c Δω`` stays within the capacity:
    ``dz/dt = Δω``. Otherwise the (massless) lining slips and transmits
    exactly ``±C``, so ``k z + c dz/dt = ±C`` gives ``dz/dt`` (Karnopp's
    switching [2]_ without a regularisation band; the slip transient has the
    time constant ``c/k``). Slider power ``T (Δω − dz/dt) >= 0``, damper
    power ``c (dz/dt)²``.
    """
    torque = stiffness * deflection + damping * slip_speed
    if torque > capacity:
        return capacity, (capacity - stiffness * deflection) / damping
    if torque < -capacity:
        return -capacity, (-capacity - stiffness * deflection) / damping
    return torque, slip_speed


# ---------------------------------------------------------------------------
# Configuration
# ---------------------------------------------------------------------------


@dataclass(frozen=True)
class DrivelineParameters:
    """Parameters of the driveline model (SI), see the module docstring.

    Parameters
    ----------
    mesh : TorsionalParameters
        The pinion–gear pair: pinion and ring-gear inertias, radii, tooth
        numbers, backlash and mesh damping ratio (friction comes from the
        loss map, not from ``mesh.friction``).
    engine_inertia, disc_inertia, wheel_inertia, vehicle_inertia : float [kg·m²]
        ``wheel_inertia``: the driven wheels; ``vehicle_inertia = m r_w²`` plus
        the other wheels.
    clutch_capacity, clutch_stiffness, clutch_damping : float
        [N·m], [N·m/rad], [N·m·s/rad].
    propshaft_stiffness, propshaft_damping : float [N·m/rad], [N·m·s/rad]
    halfshaft_stiffness, halfshaft_damping : float [N·m/rad], [N·m·s/rad]
        Both half-shafts together.
    tyre_slip_stiffness : float [N]
        Longitudinal slip stiffness of both driven tyres.
    tyre_relaxation_length : float [m]
    synchroniser_damping : float [N·m·s/rad]
        Slope of the synchroniser torque below its capacity.
    synchroniser_capacity : float [N·m]
        Cone capacity at the gearbox output.
    synchroniser_build_up : float [s]
        Rise time of the capacity from the start of a synchronisation (0: at once).
    gear_ratios : tuple of float [-]
    gearbox_efficiency : float [-]
    engine_drag, engine_drag_slope : float [N·m], [N·m·s/rad]
    engine_orders : tuple of (order, amplitude, phase)
        Engine-order ripple of the combustion torque.
    wheel_radius : float [m]
    """

    mesh: TorsionalParameters
    engine_inertia: float
    disc_inertia: float
    wheel_inertia: float
    vehicle_inertia: float
    tyre_slip_stiffness: float
    tyre_relaxation_length: float
    clutch_capacity: float
    clutch_stiffness: float
    clutch_damping: float
    propshaft_stiffness: float
    propshaft_damping: float
    halfshaft_stiffness: float
    halfshaft_damping: float
    synchroniser_damping: float
    gear_ratios: tuple
    gearbox_efficiency: float
    engine_drag: float
    engine_drag_slope: float
    engine_orders: tuple
    wheel_radius: float
    synchroniser_capacity: float = 40.0
    synchroniser_build_up: float = 0.03

    def __post_init__(self):
        for name in (
            "engine_inertia",
            "disc_inertia",
            "wheel_inertia",
            "vehicle_inertia",
            "tyre_slip_stiffness",
            "tyre_relaxation_length",
            "clutch_capacity",
            "clutch_stiffness",
            "clutch_damping",
            "propshaft_stiffness",
            "halfshaft_stiffness",
            "synchroniser_damping",
            "synchroniser_capacity",
            "gearbox_efficiency",
            "wheel_radius",
        ):
            value = getattr(self, name)
            if not (math.isfinite(value) and value > 0.0):
                raise ModelParameterError(f"{name} = {value!r}: must be finite and > 0")
        build_up = self.synchroniser_build_up
        if not (math.isfinite(build_up) and build_up >= 0.0):
            raise ModelParameterError(
                f"synchroniser_build_up = {build_up!r}: must be finite and >= 0"
            )

    @property
    def inertias(self) -> tuple[float, ...]:
        """Inertias of :data:`BODIES` [kg·m²]."""
        return (
            self.engine_inertia,
            self.disc_inertia,
            self.mesh.pinion_inertia,
            self.mesh.gear_inertia,
            self.wheel_inertia,
            self.vehicle_inertia,
        )

    @property
    def final_drive_ratio(self) -> float:
        """``N_g/N_p`` [-]."""
        return self.mesh.gear_teeth / self.mesh.pinion_teeth

    @property
    def tyre_stiffness(self) -> float:
        """Tyre carcass torsional stiffness ``C_x r_w²/σ`` [N·m/rad]."""
        return self.tyre_slip_stiffness * self.wheel_radius**2 / self.tyre_relaxation_length


def driveline_parameters(scenario, table) -> DrivelineParameters:
    """Driveline parameters from a scenario with a driveline ``[model]`` and a mesh table."""
    spec, vehicle, engine = scenario.model, scenario.vehicle, scenario.engine
    ripple = engine.ripple
    return DrivelineParameters(
        mesh=TorsionalParameters(
            pinion_inertia=spec.pinion_inertia,
            gear_inertia=spec.gear_inertia,
            lambda_p=table.lambda_p,
            lambda_g=table.lambda_g,
            pinion_teeth=table.pinion_teeth,
            gear_teeth=table.gear_teeth,
            half_backlash=spec.backlash_half,
            damping_ratio=spec.mesh_damping_ratio,
            coast_lambda_p=table.rotation_radius("coast"),
        ),
        engine_inertia=engine.inertia,
        disc_inertia=spec.clutch.disc_inertia,
        wheel_inertia=DRIVEN_WHEEL_SHARE * vehicle.wheel_inertia,
        vehicle_inertia=vehicle.mass * vehicle.wheel_radius**2
        + (1.0 - DRIVEN_WHEEL_SHARE) * vehicle.wheel_inertia,
        tyre_slip_stiffness=spec.tyre_slip_stiffness,
        tyre_relaxation_length=spec.tyre_relaxation_length,
        clutch_capacity=spec.clutch.capacity,
        clutch_stiffness=spec.clutch.damper_stiffness,
        clutch_damping=spec.clutch.damper_damping,
        propshaft_stiffness=spec.propshaft.stiffness,
        propshaft_damping=spec.propshaft.damping,
        halfshaft_stiffness=spec.half_shafts.stiffness,
        halfshaft_damping=spec.half_shafts.damping,
        synchroniser_damping=spec.synchroniser_damping,
        synchroniser_capacity=spec.synchroniser_capacity,
        synchroniser_build_up=spec.synchroniser_build_up,
        gear_ratios=tuple(scenario.gearbox.ratios),
        gearbox_efficiency=scenario.gearbox.efficiency,
        engine_drag=spec.engine_drag,
        engine_drag_slope=spec.engine_drag_slope,
        engine_orders=tuple(zip(ripple.orders, ripple.amplitudes, ripple.phases, strict=True)),
        wheel_radius=vehicle.wheel_radius,
    )


@dataclass(frozen=True)
class DrivelineSettings:
    """Integration and storage settings of the driveline model.

    Parameters
    ----------
    max_step : float [s]
        Largest step.
    min_steps_per_mesh_period : int
        At least this many steps per period of the current mesh frequency.
    min_steps_per_mode_period : int
        At least this many steps per period of the stiffest mesh mode.
    store_period : float [s]
        Decimated sample period; the step divides it exactly.
    update_period : float [s]
        Controller period, rounded to a whole number of store periods.
    dte_bound : float [m]
        |DTE| beyond this ends the run as failed.
    slice_tolerance : float [-]
        Mesh slices follow the filtered propshaft torque when it moves by more
        than this fraction of the table's torque range.
    """

    max_step: float = 1e-4
    min_steps_per_mesh_period: int = 20
    min_steps_per_mode_period: int = 8
    store_period: float = 1e-3
    update_period: float = 5e-3
    dte_bound: float = 1e-3
    slice_tolerance: float = 0.005


@dataclass(frozen=True)
class DrivelineState:
    """Angles [rad] and speeds [rad/s] of :data:`BODIES`, element states and preload.

    Attributes
    ----------
    angles, speeds : tuple of float
    clutch_deflection : float [rad]
        Damper spring deflection ``z``.
    tyre_torque : float [N·m]
        Traction torque of the driven tyres.
    propshaft_stretch : float [rad]
        Propshaft twist at the first engagement of a gear (an initial preload;
        later engagements start untwisted).
    """

    angles: tuple
    speeds: tuple
    clutch_deflection: float = 0.0
    tyre_torque: float = 0.0
    propshaft_stretch: float = 0.0

    def speed(self, body: str) -> float:
        """Speed of one body [rad/s]."""
        return self.speeds[BODIES.index(body)]


@dataclass(frozen=True)
class DrivelineInputs:
    """Inputs held between controller updates.

    Attributes
    ----------
    combustion_torque : float [N·m]
        ``throttle·T_full(ω_e)`` before the engine-order ripple.
    drag_torque : float [N·m]
        Engine friction at the current speed.
    clutch_capacity : float [N·m]
    gear : int
        Gear of the coupling (0: free).
    coupling : str
        ``"free"``, ``"sync"`` (synchronising to ``gear``) or ``"engaged"``.
    road_torque : float [N·m]
    brake_torque : float [N·m]
        Magnitude, applied against the vehicle speed.
    """

    combustion_torque: float = 0.0
    drag_torque: float = 0.0
    clutch_capacity: float = 0.0
    gear: int = 0
    coupling: str = "free"
    road_torque: float = 0.0
    brake_torque: float = 0.0


# ---------------------------------------------------------------------------
# The exudyn model
# ---------------------------------------------------------------------------

# indices of the held-input list used by the force function
(
    _COMB,
    _DRAG,
    _CAP,
    _KPS,
    _CSHAFT,
    _CSYNC,
    _INV_RATIO,
    _OFFSET,
    _ETA,
    _ROAD,
    _BRAKE,
    _TYRE,
    _SYNC_START,
    _CAP0,
    _CAP_T0,
    _CAP_DT,
) = range(16)
_N_HELD = 16


class DrivelineModel(TableSlices, StopRequests):
    """The driveline built in exudyn and integrated chunk by chunk.

    Parameters
    ----------
    params : DrivelineParameters
    mesh : MeshProvider
        ``contact.MeshTable`` (or :class:`drivetrain.torsional.FixedMesh`).
    controller : callable
        ``controller(t, state) -> DrivelineInputs`` (e.g. :class:`DrivelineController`),
        called every update period; raising :class:`StopIntegration` ends the
        run as failed. Optional methods used when present:
        ``parked_until(t, state) -> float`` (time until which the vehicle
        stands with the clutch open and nothing moves but the idling engine),
        ``target_pinion_speed(t) -> float`` [rad/s] (for the step) and
        ``checkpoint_state()``/``restore(state)``.
    loss_map : drivetrain.quasistatic.MeshLossMap or None
        Mesh loss fraction setting the friction hook's coefficient at the
        filtered operating point; None is frictionless.
    initial_state : DrivelineState
    settings : DrivelineSettings
    """

    _clamp_stacklevel = 4  # one call level deeper than the torsional model

    def __init__(
        self, params, mesh, controller, loss_map, initial_state, settings=DrivelineSettings()
    ):
        import exudyn as exu

        self.params = params.mesh  # the mesh pair, as for the torsional runner's attributes
        self.driveline = params
        self.settings = settings
        self._exu = exu
        self._mesh = mesh
        self._controller = controller
        self._loss_map = loss_map
        self._torque_ranges = {flank: mesh.torque_range(flank) for flank in ("drive", "coast")}
        self._clamp_warned = False
        self.failure: Failure | None = None
        self.steps = 0
        self._time = 0.0
        self.step_s = settings.max_step
        self.store_period_s = settings.store_period
        self.table_refresh_work = 0.0
        self.coupling_work = 0.0  # propshaft spring energy released when a gear disengages
        self.skipped_s = 0.0
        self.initial_potential = None
        self.step_range = (math.inf, 0.0)
        self._held = [0.0] * _N_HELD
        self._held[_ETA] = 1.0
        self._held[_TYRE] = self._tyre_relaxation_rate(0.0)
        self._inputs = DrivelineInputs()
        self._coupled = (self._inputs.coupling, self._inputs.gear)  # what ``held`` applies
        self._release: tuple[float, float] | None = None  # (torque sign, deadline [s])
        self._friction = None
        self._friction_point = (0.0, 0.0)
        self._friction_flank = 0
        self._flanks: list = []
        self._torque_level = 0.0
        self._filtered_torque = 0.0
        self._last_update = None
        self._log: list = []
        self._recording = [False]
        self._diagnostics = [0.0] * 13
        self._samples: list = []
        self._counter = [0, 1, 1, 0]
        self._chunk_start = 0.0
        self._initial_stretch = initial_state.propshaft_stretch
        self._force = self._make_force_function()
        self._refresh_slices(0.0, None)
        self._mbs = self._build(initial_state)

    # -- exudyn system -----------------------------------------------------

    def _build(self, state: DrivelineState):
        exu = self._exu
        from exudyn.itemInterface import NodeGenericODE2, ObjectGenericODE2

        exu.config.printToConsole = False
        self._container = exu.SystemContainer()
        mbs = self._container.AddSystem()
        mass = np.eye(_N_COORDINATES)
        for k, inertia in enumerate(self.driveline.inertias):
            mass[k, k] = inertia
        zeros = [0.0] * len(WORK_TERMS)
        node = mbs.AddNode(
            NodeGenericODE2(
                numberOfODE2Coordinates=_N_COORDINATES,
                referenceCoordinates=[0.0] * _N_COORDINATES,
                initialCoordinates=[*state.angles, 0.0, 0.0, *zeros],
                initialCoordinates_t=[
                    *state.speeds,
                    state.clutch_deflection,
                    state.tyre_torque,
                    *zeros,
                ],
            )
        )
        mbs.AddObject(
            ObjectGenericODE2(nodeNumbers=[node], massMatrix=mass, forceUserFunction=self._force)
        )
        mbs.SetPreStepUserFunction(self._pre_step)
        mbs.Assemble()
        return mbs

    # -- forces --------------------------------------------------------------

    def _make_force_function(self):
        """The exudyn force user function over all coordinates (see the module docstring).

        While ``self._recording[0]`` is true it stores, in ``self._diagnostics``,
        ``(F, k, e, approach, T_engine, T_clutch, T_propshaft, T_halfshaft,
        T_fp, T_brake, friction power, mesh damping power, T_tyre)``.
        """
        p = self.driveline
        mesh = p.mesh
        lp, lg = mesh.lambda_p, mesh.lambda_g
        # the torsional model's mesh law, without its applied torques and engine orders
        law, load_law, _ = build_mesh_law(mesh, (), False, recording=True)
        loaded = [None, None, None]  # the slices and friction model the law holds
        kc, cc = p.clutch_stiffness, p.clutch_damping
        kt = p.tyre_stiffness
        khs, chs = p.halfshaft_stiffness, p.halfshaft_damping
        inv_wreg = p.wheel_radius / BRAKE_REGULARISATION_SPEED
        sync_cap, sync_rise = p.synchroniser_capacity, p.synchroniser_build_up
        orders = p.engine_orders
        held, flanks, model = self._held, self._flanks, self
        recording, diagnostics = self._recording, self._diagnostics
        cos = math.cos

        def force(mbs, t, item, q, v):
            qd, qp, qg, qw = q[1], q[2], q[3], q[4]
            we, wd, wp, wg, ww, wv, z, tt = v[0], v[1], v[2], v[3], v[4], v[5], v[6], v[7]
            (
                comb,
                drag,
                cap,
                kps,
                cshaft,
                csync,
                inv_i,
                offset,
                eta,
                road,
                brake,
                rate_t,
                t0,
                cap0,
                tc0,
                dtc,
            ) = held
            if t < tc0 + dtc:  # the capacity ramps to the controller's value over an update
                cap = cap0 + (cap - cap0) * (t - tc0) / dtc if t > tc0 else cap0
            te = comb
            if orders and comb != 0.0:
                ripple = 1.0
                for order, amplitude, phase in orders:
                    ripple += amplitude * cos(order * q[0] + phase)
                te = comb * ripple
            te -= drag
            slip = we - wd
            tc, dz = clutch_law(z, slip, cap, kc, cc)
            rate = wd * inv_i - wp
            ts = synchroniser_torque(csync, rate, t - t0, sync_cap, sync_rise) if csync else 0.0
            tps = kps * (qd * inv_i - qp - offset) + cshaft * rate + ts
            tin = tps * inv_i / eta if tps * wd > 0.0 else tps * inv_i * eta
            drive, coast, friction = flanks[0], flanks[1], model._friction
            if drive is not loaded[0] or coast is not loaded[1] or friction is not loaded[2]:
                load_law(drive, coast, 0.0, 0.0, 1.0, 0.0, 0.0, friction)
                loaded[:] = drive, coast, friction
            f, k, e, approach, _, tfp, p_damp, p_fric, tfg, p_par = law(
                None, 0.0, 0, (qp, qg), (wp, wg)
            )
            twist = wg - ww
            ths = khs * (qg - qw) + chs * twist
            relaxation = tt * rate_t
            x = wv * inv_wreg
            tb = brake * (1.0 if x > 1.0 else -1.0 if x < -1.0 else x)
            wheel = ths * ww
            if recording[0]:
                diagnostics[:] = (f, k, e, approach, te, tc, tps, ths, tfp, tb, p_fric, p_damp, tt)
            return [
                te - tc,
                tc - tin,
                tps - lp * f + tfp,
                lg * f + tfg - ths,
                ths - tt,
                tt - road - tb,
                dz,
                kt * (ww - wv) - relaxation,
                te * we,
                tc * (slip - dz),
                (tin - tps * inv_i) * wd + ts * rate,
                cc * dz * dz + cshaft * rate * rate + chs * twist * twist,
                relaxation * tt / kt,
                p_damp,
                p_fric,
                p_par,
                road * wv,
                tb * wv,
                wheel if wheel > 0.0 else 0.0,
            ]

        return force

    def _evaluate(self, q, v, t: float = 0.0):
        """Force vector and diagnostics at a state and time [s] with the held inputs and slices.

        The time matters only for the synchroniser's build-up (not for the
        elastic energy of :meth:`_potential`).
        """
        self._recording[0] = True
        try:
            forces = self._force(None, t, 0, q, v)
        finally:
            self._recording[0] = False
        return forces, list(self._diagnostics)

    def _potential(self, q, v) -> float:
        """Elastic energy of clutch damper, tyre carcass, propshaft, half-shafts and mesh [J]."""
        p, held = self.driveline, self._held
        _, (f, k, e, approach, *_rest) = self._evaluate(q, v)
        stretch = q[1] * held[_INV_RATIO] - q[2] - held[_OFFSET]
        return 0.5 * (
            p.clutch_stiffness * v[_Z] ** 2
            + v[_TT] ** 2 / p.tyre_stiffness
            + held[_KPS] * stretch**2
            + p.halfshaft_stiffness * (q[3] - q[4]) ** 2
            + (k * approach**2 if approach > 0.0 else 0.0)
        )

    # -- inputs ----------------------------------------------------------------

    def _refresh_slices(self, torque: float, state) -> None:
        """Mesh slices at the filtered propshaft torque; the potential jump is booked."""
        low, high = self._torque_ranges["drive"]
        moved = abs(abs(torque) - self._torque_level)
        if self._flanks and not (
            math.isfinite(high) and moved > self.settings.slice_tolerance * (high - low)
        ):
            return
        booked = state is not None and bool(self._flanks)
        before = self._potential(*state) if booked else 0.0
        drive, coast = (self._slice_data(torque, flank) for flank in ("drive", "coast"))
        if drive.size != coast.size:
            raise ModelParameterError(
                f"drive and coast mesh slices need the same angle grid: {drive.size} and "
                f"{coast.size} points"
            )
        self._flanks[:] = [drive, coast]
        self._torque_level = abs(torque)
        if booked:
            self.table_refresh_work += self._potential(*state) - before

    def _tyre_relaxation_rate(self, vehicle_speed: float) -> float:
        """``max(|v|, v_0)/σ`` [1/s] at the vehicle speed [rad/s] (held between updates)."""
        p = self.driveline
        speed = max(abs(vehicle_speed) * p.wheel_radius, TYRE_SLIP_MIN_SPEED)
        return speed / p.tyre_relaxation_length

    def _set_friction(self, torque: float, pinion_speed: float) -> None:
        """Friction coefficient at the operating point, refreshed when it moves by > 1 %."""
        if self._loss_map is None:
            self._friction = None
            return
        point = (abs(torque), abs(pinion_speed))
        flank = 0 if torque >= 0.0 else 1  # the loaded flank: drive, coast
        last = self._friction_point
        if (
            self._friction is not None
            and flank == self._friction_flank
            and abs(point[0] - last[0]) <= 0.01 * last[0] + 0.5
            and abs(point[1] - last[1]) <= 0.01 * last[1] + 0.1
        ):
            return
        self._friction_point, self._friction_flank = point, flank
        eps = float(self._loss_map.loss_fraction(torque, pinion_speed))
        arm = float(np.mean(self._flanks[flank].friction_arm))
        # the formula follows the power flow (the pinion driving or driven), the arm the flank
        driving = torque * pinion_speed >= 0.0
        mu = float(
            effective_friction_coefficient(
                eps, self.params.lambda_p, arm, "drive" if driving else "coast"
            )
        )
        self._friction = ConstantFriction(mu)

    def _clutch_capacity_at(self, t: float) -> float:
        """Clutch capacity [N·m] the force function applies at time ``t``."""
        held = self._held
        cap, cap0, t0, dt = held[_CAP], held[_CAP0], held[_CAP_T0], held[_CAP_DT]
        if t >= t0 + dt:
            return cap
        return cap0 + (cap - cap0) * (t - t0) / dt if t > t0 else cap0

    def _shaft_torque(self, q, v) -> float:
        """Propshaft torque of the engaged gear [N·m] (spring and damper; 0 when not engaged)."""
        held = self._held
        stretch = q[1] * held[_INV_RATIO] - q[2] - held[_OFFSET]
        return held[_KPS] * stretch + held[_CSHAFT] * (v[1] * held[_INV_RATIO] - v[2])

    def _cone_torque(self, t: float, v) -> float:
        """Synchroniser torque [N·m] of the held synchronisation at time ``t`` (0 when none)."""
        held, p = self._held, self.driveline
        if not held[_CSYNC]:
            return 0.0
        return synchroniser_torque(
            held[_CSYNC],
            v[1] * held[_INV_RATIO] - v[2],
            t - held[_SYNC_START],
            p.synchroniser_capacity,
            p.synchroniser_build_up,
        )

    def _set_coupling(self, t: float, q, v, inputs: DrivelineInputs) -> None:
        """Apply the coupling and gear of ``inputs`` to the held values at time ``t``."""
        p, held = self.driveline, self._held
        retarget = inputs.coupling == "sync" and self._coupled[0] == "sync"
        cone = abs(self._cone_torque(t, v)) if retarget else 0.0  # before the ratio changes
        if self._coupled[0] == "engaged":
            stretch = q[1] * held[_INV_RATIO] - q[2] - held[_OFFSET]
            self.coupling_work += 0.5 * held[_KPS] * stretch**2
        ratio = p.gear_ratios[inputs.gear - 1] if inputs.gear else math.inf
        held[_INV_RATIO] = 1.0 / ratio
        engaged = inputs.coupling == "engaged"
        held[_KPS] = p.propshaft_stiffness if engaged else 0.0
        held[_CSHAFT] = p.propshaft_damping if engaged else 0.0
        held[_CSYNC] = p.synchroniser_damping if inputs.coupling == "sync" else 0.0
        # a new synchronisation builds its cone torque from zero; a retarget (another gear
        # requested while synchronising) builds the new cone's from the torque the lever
        # holds now, so the torque neither drops nor jumps
        share = min(cone / p.synchroniser_capacity, 1.0) if retarget else 0.0
        held[_SYNC_START] = t - share * p.synchroniser_build_up
        held[_ETA] = p.gearbox_efficiency if engaged else 1.0
        held[_OFFSET] = q[1] / ratio - q[2] - self._initial_stretch if engaged else 0.0
        if engaged:
            self._initial_stretch = 0.0
        self._coupled = (inputs.coupling, inputs.gear)
        self._release = None

    def _release_due(self, t: float, q, v) -> bool:
        """A gear waiting to disengage lets go: its torque crossed zero, or the wait timed out."""
        sign, deadline = self._release
        return sign * self._shaft_torque(q, v) <= 0.0 or t >= deadline

    def _check_release(self, t: float) -> None:
        """Per-step test of a pending disengagement (from the pre-step function)."""
        data = self._mbs.systemData
        q, v = data.GetODE2Coordinates().tolist(), data.GetODE2Coordinates_t().tolist()
        if self._release_due(t, q, v):
            self._set_coupling(t, q, v, self._inputs)
            self._log.append((t, tuple(self._held), tuple(self._flanks), self._friction))

    def _apply(self, t: float, q, v, inputs: DrivelineInputs) -> None:
        held = self._held
        if (inputs.coupling, inputs.gear) != self._coupled:
            # the sleeve leaves an engaged gear when its torque has (nearly) gone: with the
            # clutch open the wound-up propshaft unwinds on the disc within a few ms; freeing
            # the coupling at once released that torque on the pinion as a step
            leaving = self._coupled[0] == "engaged" and inputs.coupling != "engaged"
            torque = self._shaft_torque(q, v)
            if leaving and abs(torque) > RELEASE_TORQUE:
                if self._release is None:
                    self._release = (math.copysign(1.0, torque), t + RELEASE_TIMEOUT_S)
                if self._release_due(t, q, v):
                    self._set_coupling(t, q, v, inputs)
            else:
                self._set_coupling(t, q, v, inputs)
        else:
            self._release = None  # back to the coupling in effect: nothing to let go
        held[_COMB] = inputs.combustion_torque
        held[_DRAG] = inputs.drag_torque
        # first-order hold: from the capacity in effect now to the new one over the next
        # update interval (held as a step, a slipping clutch stepped its torque by up to
        # 22.5 N·m every 5 ms while engaging)
        start = self._last_update is None  # the first update: the state's own clutch
        held[_CAP0] = inputs.clutch_capacity if start else self._clutch_capacity_at(t)
        held[_CAP] = inputs.clutch_capacity
        held[_CAP_T0] = t
        held[_CAP_DT] = self._counter[1] * self.step_s
        held[_ROAD] = inputs.road_torque
        held[_BRAKE] = inputs.brake_torque
        held[_TYRE] = self._tyre_relaxation_rate(v[5])
        self._inputs = inputs
        # propshaft torque, filtered, sets the mesh slices and the friction operating point
        torque = self._shaft_torque(q, v) + self._cone_torque(t, v)
        dt = 0.0 if self._last_update is None else t - self._last_update
        self._filtered_torque += (torque - self._filtered_torque) * min(1.0, dt / TORQUE_FILTER_S)
        self._last_update = t
        self._refresh_slices(self._filtered_torque, (q, v))
        self._set_friction(self._filtered_torque, v[2])
        self._log.append((t, tuple(held), tuple(self._flanks), self._friction))

    def _state(self, q, v) -> DrivelineState:
        return DrivelineState(tuple(q[:_N_BODIES]), tuple(v[:_N_BODIES]), v[_Z], v[_TT])

    def _check(self, q, v) -> str | None:
        if not all(math.isfinite(x) for x in (*q[:_N_BODIES], *v[:_W0])):
            return "non-finite state"
        mesh = self.params
        delta = mesh.lambda_p * q[2] - mesh.lambda_g * q[3]
        if abs(delta) > self.settings.dte_bound:
            return (
                f"|DTE| = {abs(delta):.3e} m exceeds the bound {self.settings.dte_bound:.3e} m"
                " (integration diverging; reduce the step)"
            )
        return None

    def _update(self, t: float, q, v) -> bool:
        reason = self._check(q, v)
        if reason is not None:
            self.failure = Failure(t, reason)
            return False
        if self._stop_reason is not None:
            self.failure = Failure(t, self._stop_reason, status="interrupted")
            return False
        try:
            inputs = self._controller(t, self._state(q, v))
        except StopIntegration as stop:
            self.failure = Failure(t, str(stop))
            return False
        self._apply(t, q, v, inputs)
        if self.initial_potential is None:
            self.initial_potential = self._potential(q, v)
        return True

    def _pre_step(self, mbs, t):
        """Controller updates and decimated samples, counted in steps of the chunk."""
        counter = self._counter
        step = counter[0]
        counter[0] = step + 1
        if step >= counter[3]:  # exudyn may add a round-off step at the end of a solve
            return True
        if self._release is not None:
            self._check_release(self._chunk_start + step * self.step_s)
        if step % counter[1] and step % counter[2]:
            return True
        data = mbs.systemData
        q = data.GetODE2Coordinates().tolist()
        v = data.GetODE2Coordinates_t().tolist()
        now = self._chunk_start + step * self.step_s
        if step % counter[1] == 0 and not self._update(now, q, v):
            counter[0] = step  # this step is not taken
            return False
        if step % counter[2] == 0 and step > 0:
            self._samples.append((now, q, v))
        return True

    # -- integration -----------------------------------------------------------

    @property
    def time(self) -> float:
        """Simulated time reached [s]."""
        return self._time

    def _chunk_step(self, start: float, duration: float, store_period: float) -> float:
        """Step for a chunk: divides ``store_period``, resolves the mesh frequency and mode."""
        s = self.settings
        speed = abs(float(self._mbs.systemData.GetODE2Coordinates_t()[2]))
        target = getattr(self._controller, "target_pinion_speed", None)
        if target is not None:
            speed = max(speed, *(target(start + x * duration) for x in (0.0, 0.5, 1.0)))
        f_mesh = 1.1 * speed * self.params.pinion_teeth / (2.0 * math.pi)
        stiffness = max(max(flank.stiffness) for flank in self._flanks)
        f_mode = float(linear_mesh_frequency(self.params, stiffness))
        h = min(s.max_step, 1.0 / (s.min_steps_per_mode_period * f_mode))
        if f_mesh > 0.0:
            h = min(h, 1.0 / (s.min_steps_per_mesh_period * f_mesh))
        return store_period / math.ceil(store_period / h * (1.0 - 1e-12))

    def advance(self, duration: float, store_period: float | None = None) -> dict[str, np.ndarray]:
        """Integrate ``duration`` [s] further and return the chunk's channels.

        Parameters
        ----------
        duration : float [s]
            Rounded to whole store periods.
        store_period : float [s] or None
            Sample period of this chunk; None uses ``settings.store_period``; a
            value below it stores every step (full-rate window).

        Returns
        -------
        dict of str to ndarray
            Channels at the samples of this chunk (the first chunk starts with
            the initial state; later chunks start one sample after the
            previous chunk's end): the bodies' speeds and angles, mesh
            channels as in the torsional model, driveline torques
            (:data:`DRIVELINE_CHANNELS`) and the work integrals. A standstill
            with the clutch open is filled with the resting state instead of
            being integrated (:attr:`skipped_s` accumulates it).
        """
        if self.failure is not None:
            raise RuntimeError(f"model stopped at t = {self.failure.time} s: {self.failure.reason}")
        base = self.settings.store_period
        n = max(1, round(duration / base))
        start = self._time
        first = self.steps == 0 and not self._log
        parked = getattr(self._controller, "parked_until", None)
        if parked is not None and not first:
            q, v = self._current()
            until = parked(start, self._state(q, v))
            if until >= start + n * base - 1e-9:
                return self._skip(n, base, q, v)
        full_rate = store_period is not None and store_period < base
        h = self._chunk_step(start, n * base, base)
        store_every = 1 if full_rate else round(base / h)
        steps = round(n * base / h)
        self.step_s = h
        self.step_range = (min(self.step_range[0], h), max(self.step_range[1], h))
        update_every = max(1, round(self.settings.update_period / base)) * round(base / h)
        self._counter = [0, update_every, store_every, steps]
        self._chunk_start = start
        self._samples = []
        if first:
            q, v = self._current()
            self._samples.append((start, q, v))
        end = start + steps * h
        try:
            self._mbs.SolveDynamic(
                fixed_step_settings(self._exu, start, end, steps, end - start),
                solverType=self._exu.DynamicSolverType.RK44,
                updateInitialValues=True,
            )
        except self._exu.ModelError:
            # a second Ctrl-C inside a user function, or a non-finite state; else a bug
            if not (self.stop_requested or self._check(*self._current()) == "non-finite state"):
                raise
            self.failure = self.failure or Failure(
                self._chunk_start + self._counter[0] * h,
                self._stop_reason or "non-finite state",
                status="interrupted" if self.stop_requested else "failed",
            )
        done = min(self._counter[0], steps)
        self.steps += done
        if self.failure is None:
            self._time = end
            q, v = self._current()
            self._samples.append((end, q, v))
        else:
            self._time = self._chunk_start + done * h
        return self._channels()

    def _current(self):
        data = self._mbs.systemData
        return data.GetODE2Coordinates().tolist(), data.GetODE2Coordinates_t().tolist()

    def _skip(self, n: int, period: float, q, v) -> dict[str, np.ndarray]:
        """Fill ``n`` sample periods of a standstill: engine and disc turn on, the rest rests."""
        start = self._time
        self._samples = []
        for k in range(1, n + 1):
            dt = k * period
            qs = list(q)
            qs[0] = q[0] + v[0] * dt
            qs[1] = q[1] + v[1] * dt
            self._samples.append((start + dt, qs, v))
        self._time = start + n * period
        self.skipped_s += n * period
        exu = self._exu
        self._mbs.systemData.SetODE2Coordinates(self._samples[-1][1], exu.ConfigurationType.Initial)
        self._mbs.systemData.SetODE2Coordinates_t(v, exu.ConfigurationType.Initial)
        return self._channels()

    def _channels(self) -> dict[str, np.ndarray]:
        samples = self._samples
        n = len(samples)
        t = np.array([s[0] for s in samples])
        q = np.array([s[1] for s in samples]).reshape(n, _N_COORDINATES)
        v = np.array([s[2] for s in samples]).reshape(n, _N_COORDINATES)
        keep = np.isfinite(q[:, :_N_BODIES]).all(axis=1) & np.isfinite(v).all(axis=1)
        t, q, v = t[keep], q[keep], v[keep]
        n = t.size
        diag = np.empty((n, 13))
        accel = np.empty((n, 2))
        mu = np.empty(n)
        held_log = np.empty((n, _N_HELD))
        # inputs held from each log entry's time on (right-continuous), as in the solve
        log_times = np.array([entry[0] for entry in self._log])
        starts = np.searchsorted(t, log_times - 1e-9 * self.step_s, side="left")
        starts[0] = 0
        ends = np.append(starts[1:], n)
        saved = (list(self._held), list(self._flanks), self._friction)
        jp, jg = self.params.pinion_inertia, self.params.gear_inertia
        qs, vs, ts = q.tolist(), v.tolist(), t.tolist()
        try:
            for (_, held, flanks, friction), first, last in zip(
                self._log, starts, ends, strict=True
            ):
                self._held[:] = held
                self._flanks[:] = flanks
                self._friction = friction
                held_log[first:last] = held
                mu[first:last] = 0.0 if friction is None else friction.coefficient
                for row in range(first, last):
                    forces, diag[row] = self._evaluate(qs[row], vs[row], ts[row])
                    accel[row] = forces[2] / jp, forces[3] / jg
        finally:
            self._held[:], self._flanks[:], self._friction = saved
        del self._log[:-1]  # the last entry stays in effect for the next chunk
        lp, lg = self.params.lambda_p, self.params.lambda_g
        channels = {
            "t": t,
            "engine_speed": v[:, 0],
            "disc_speed": v[:, 1],
            "pinion_speed": v[:, 2],
            "gear_speed": v[:, 3],
            "wheel_speed": v[:, 4],
            "vehicle_speed": v[:, 5] * self.driveline.wheel_radius,
            "pinion_angle": q[:, 2],
            "gear_angle": q[:, 3],
            "dte": lp * q[:, 2] - lg * q[:, 3],
            "mesh_force": diag[:, 0],
            "normal_force": self.params.normal_force(diag[:, 0]),
            "mesh_stiffness": diag[:, 1],
            "excitation_te": diag[:, 2],
            "mesh_approach": diag[:, 3],
            "clutch_torque": diag[:, 5],
            "pinion_torque": diag[:, 6],
            "halfshaft_torque": diag[:, 7],
            "friction_torque": diag[:, 8],
            "brake_torque": np.abs(diag[:, 9]),
            "friction_power": diag[:, 10],
            "damping_power": diag[:, 11],
            "tyre_torque": diag[:, 12],
            "road_torque": held_log[:, _ROAD],
            "mesh_acceleration": lp * accel[:, 0] - lg * accel[:, 1],
            "friction_coefficient": mu,
        }
        for k, name in enumerate(WORK_TERMS):
            channels[name] = v[:, _W0 + k]
        return channels

    def potential_energy(self) -> float:
        """Elastic energy stored in clutch damper, tyres, shafts and mesh now [J]."""
        return self._potential(*self._current())

    # -- checkpoints -----------------------------------------------------------

    def checkpoint_state(self) -> dict:
        """Everything needed to continue the run later (plain JSON-ready values),
        the controller's memory under ``"controller"``."""
        q, v = self._current()
        last = self._log[-1]
        return {
            "controller": self._controller.checkpoint_state(),
            "initial_potential": self.initial_potential,
            "step_range": list(self.step_range),
            "time": self._time,
            "steps": self.steps,
            "q": q,
            "v": v,
            "held": list(last[1]),
            "inputs": vars(self._inputs).copy(),
            "torque_level": self._torque_level,
            "friction_coefficient": None if self._friction is None else self._friction.coefficient,
            "friction_point": list(self._friction_point),
            "friction_flank": self._friction_flank,
            "filtered_torque": self._filtered_torque,
            "last_update": self._last_update,
            "table_refresh_work": self.table_refresh_work,
            "coupling_work": self.coupling_work,
            "skipped_s": self.skipped_s,
            "clamp_warned": self._clamp_warned,
            "initial_stretch": self._initial_stretch,
            "coupled": list(self._coupled),
            "release": None if self._release is None else list(self._release),
        }

    def restore(self, state: dict) -> None:
        """Continue model and controller from :meth:`checkpoint_state`."""
        exu = self._exu
        self._controller.restore(state["controller"])
        self.initial_potential = state["initial_potential"]
        self.step_range = tuple(state["step_range"])
        self._time = float(state["time"])
        self.steps = int(state["steps"])
        self._held[:] = state["held"]
        self._inputs = DrivelineInputs(**state["inputs"])
        self._filtered_torque = float(state["filtered_torque"])
        self._last_update = state["last_update"]
        self.table_refresh_work = float(state["table_refresh_work"])
        self.coupling_work = float(state["coupling_work"])
        self.skipped_s = float(state["skipped_s"])
        self._clamp_warned = bool(state["clamp_warned"])
        self._initial_stretch = float(state["initial_stretch"])
        coupled = state.get("coupled", (self._inputs.coupling, self._inputs.gear))
        self._coupled = (str(coupled[0]), int(coupled[1]))
        release = state.get("release")
        self._release = None if release is None else (float(release[0]), float(release[1]))
        mu = state["friction_coefficient"]
        self._friction = None if mu is None else ConstantFriction(mu)
        self._friction_point = tuple(state["friction_point"])
        self._friction_flank = int(state.get("friction_flank", 0))
        self._flanks[:] = []
        self._refresh_slices(float(state["torque_level"]), None)
        self._log[:] = [(self._time, tuple(self._held), tuple(self._flanks), self._friction)]
        self._mbs.systemData.SetODE2Coordinates(state["q"], exu.ConfigurationType.Initial)
        self._mbs.systemData.SetODE2Coordinates_t(state["v"], exu.ConfigurationType.Initial)


# ---------------------------------------------------------------------------
# Driver, engine governor, clutch and gearbox
# ---------------------------------------------------------------------------

#: Controller phases: ``parked`` (neutral), ``declutched`` (in gear, clutch
#: open), ``engage`` (clutch slipping in under the driver's control), ``drive``
#: (clutch stuck and closing fully), and the shift steps ``open`` → ``sync``.
PHASES = ("parked", "declutched", "engage", "drive", "open", "sync")
#: Least clutch torque while slipping in after a shift [N·m].
ENGAGE_MARGIN = 20.0
#: While launching, the slipping clutch takes at most this share of the net torque the
#: engine can give at its speed (full load minus drag), so that its governor can hold
#: the launch speed instead of stalling under a full-demand clutch.
LAUNCH_TORQUE_SHARE = 0.9
#: Active damping of the engine ECU (anti-jerk), referred to the wheels
#: [N·m·s/rad]: the engine torque is corrected by ``−c/(i_g i_f)²·(ω_e − i_g i_f ω_w)``
#: while the clutch is closed, with both speeds averaged over a firing period and the
#: engine damping capped (ANTI_JERK_WINDOW_MAX_S, ANTI_JERK_LOOP_GAIN). 600 N·m·s/rad
#: damps the 1st-gear shuffle mode (3 Hz) at about 30 % of critical, as production
#: anti-jerk functions aim at.
ANTI_JERK_DAMPING = 600.0
#: Largest loop gain ``c_e Δt / J_e`` of the sampled anti-jerk on the flywheel (engine
#: damping ``c_e`` = ANTI_JERK_DAMPING/(i_g i_f)², update period Δt): above the damper
#: mode the flywheel is a free inertia, and the held correction overshoots for gains
#: near 2. The wheel-referred 600 N·m·s/rad gives 1.0, 1.7 and 2.7 in 3rd to 5th gear;
#: at 100 km/h in 5th the throttle swung between 0 and 1 every few updates.
ANTI_JERK_LOOP_GAIN = 0.5
#: The anti-jerk acts on the twist rate averaged over one period of the lowest engine
#: order (a crank-angle mean speed, as an ECU's segment time gives it), over at most
#: this long [s]. Sampled raw at each update it answered the firing ripple (1.7 N·m of
#: command at the 2nd order in 3rd, with aliases) and raised the 2nd-order pinion torque
#: by 28 %. Without the loop-gain cap its lag made the loop unstable in 5th gear.
ANTI_JERK_WINDOW_MAX_S = 0.1


class DrivelineController:
    """Forward-facing driver with engine governor, clutch and gearbox sequencing.

    Parameters
    ----------
    scenario : scenarios.Scenario
        A drive cycle (``CycleDrive``) or the seed 003 manoeuvre.
    params : DrivelineParameters
    trajectory : scenarios.Trajectory or None
        Reference trajectory of a manoeuvre (its speed is the target).

    Notes
    -----
    **Driver.** A PI speed controller (:func:`scenarios.driver_step`) with the
    feed-forward of :func:`scenarios.feedforward_demand` (a cycle) or the
    manoeuvre's throttle, through a first-order pedal lag
    (:data:`PEDAL_LAG_S`; the feed-forward previews the trace by that lag),
    gives a signed demand ``u``: ``u > 0`` is the throttle (clutch closed) or
    the clutch torque ``u·T_full`` while the clutch slips in, ``u < 0`` the
    brake force ``−u·F_max`` (the engine drags at zero throttle; the
    feed-forward accounts for that drag, :meth:`_with_engine_drag`). The PI
    integral works on errors within :data:`INTEGRATION_BAND` and holds while
    traction is wanted but cannot reach the wheels (clutch open, shifting), so
    that catching up after a shift does not wind it up. The driver decides
    every :data:`DRIVER_PERIOD_S`.

    **Gears.** A cycle's gear comes from :func:`drivetrain.quasistatic.requested_gear`
    (the NEDC's UNECE R83 column, or the engine-speed schedule for WLTC);
    the manoeuvre shifts up by the gearbox schedule on the engine speed. A
    shift opens the clutch over ``clutch.engage_time`` (throttle off),
    frees the coupling, synchronises the gearbox input to the new gear,
    engages it once synchronised and at least ``gearbox.shift_duration −
    engage_time`` after the start (a prescribed schedule engages as soon as
    synchronised), then lets the clutch in (below).

    **Clutch.** The driver declutches in gear when coasting below idle
    (:func:`drivetrain.quasistatic.drive_engaged`). It lets the clutch in,
    at a launch and after every shift, by slipping it at the demanded torque
    ``u·T_full`` (the full-load torque at the in-gear engine speed, at least
    idle, as in the feed-forward; at least :data:`ENGAGE_MARGIN` after a shift)
    while the engine governor aims at ``clutch.launch_speed`` (pulling away
    in 1st; 1.05 × idle in other gears) or at the disc's speed; once the
    clutch sticks it closes fully over ``clutch.engage_time``.

    **Engine.** The combustion torque is ``throttle·T_full(ω_e)``; a PI
    governor (gain :data:`GOVERNOR_GAIN`) holds the engine, while the clutch
    is open, at the synchronous speed of the gear coming next (rev matching;
    at least idle; while a shift opens the clutch the throttle is off), at the
    launch or disc speed while slipping, and above idle when closed. Over-speed or
    stalling ends the run with the time and the gear.
    """

    def __init__(self, scenario, params: DrivelineParameters, trajectory=None):
        from scenarios import CycleDrive, DriverState

        self._scenario = scenario
        self._params = params
        self._is_cycle = isinstance(scenario.drive, CycleDrive)
        self._trajectory = trajectory
        self._i_f = params.final_drive_ratio
        self.driver_state = DriverState()
        self.governor_integral = 0.0
        self.pedal = 0.0
        self.clutch = 0.0
        self.request = 0
        self.pending = 0
        self.shift_start = -math.inf
        self.last_t = None
        self.last_driver = None
        self.road = self.full = self.full_in_gear = 0.0
        if self._is_cycle:
            self.phase, self.gear, self.coupling = "parked", 0, "free"
        else:
            self.phase, self.gear, self.coupling = "drive", scenario.drive.start_gear, "engaged"
            self.clutch = 1.0
            self.request = self.gear
            start = scenario.drive.start_speed / params.wheel_radius * params.final_drive_ratio
            if start * params.gear_ratios[self.gear - 1] < scenario.engine.idle_speed:
                self.phase = "engage"  # seed 003: 5 mph in 2nd is below idle, the clutch slips
            self.pedal = scenario.drive.throttle
        self.log: list[tuple] = []
        self._standstills = self._standing_intervals() if self._is_cycle else []
        orders = [o for o in scenario.engine.ripple.orders if o > 0.0]
        self._lowest_order = min(orders) if orders else None
        #: (t, crank angle, wheel angle) at the recent updates, for the anti-jerk's mean speeds
        self._angles: list[tuple[float, float, float]] = []

    # -- targets ---------------------------------------------------------------

    def target_speed(self, t):
        """Target vehicle speed [m/s] at time(s) ``t`` [s]."""
        if self._is_cycle:
            return self._scenario.drive.cycle.speed_at(t)
        return self._trajectory.speed_at(t)

    def target_pinion_speed(self, t: float) -> float:
        """Pinion speed of the target vehicle speed [rad/s] (for the step choice)."""
        return float(self.target_speed(t)) / self._params.wheel_radius * self._i_f

    def duration(self) -> float:
        """Length of the drive [s]."""
        return self._scenario.drive.cycle.duration if self._is_cycle else self._trajectory.duration

    def _standing_intervals(self):
        """Intervals [s] where the trace stands and no gear is selected."""
        cycle = self._scenario.drive.cycle
        t = np.arange(0.0, cycle.duration + 0.5, 0.5)
        standing = np.asarray(cycle.speed_at(t)) <= 0.0
        if self._scenario.drive.gear_choice == "prescribed":
            standing &= np.asarray(cycle.gear_at(t)) == 0
        edges = np.flatnonzero(np.diff(np.concatenate(([0], standing.astype(np.int8), [0]))))
        return [(t[a], t[b - 1]) for a, b in zip(edges[::2], edges[1::2], strict=True)]

    def parked_until(self, t: float, state: DrivelineState) -> float:
        """Time [s] until which the vehicle rests in neutral with the clutch open (``t`` if not)."""
        s = state.speeds
        resting = (
            self.phase == "parked"
            and self.clutch == 0.0
            and all(abs(w) < REST_SPEED for w in s[2:])
            and abs(s[0] - self._scenario.engine.idle_speed) < 1.0
        )
        if not resting:
            return t
        for start, end in self._standstills:
            if start <= t <= end:
                return max(t, end - PARK_LEAD_S)
        return t

    # -- the driver --------------------------------------------------------------

    def _requested_gear(self, t: float, wheel_speed: float) -> int:
        from scenarios import scheduled_gear

        s, p = self._scenario, self._params
        if self._is_cycle:
            gear = requested_gear(
                s.drive,
                s.gearbox,
                t,
                self.request,
                float(self.target_speed(t)),
                p.wheel_radius,
                self._i_f,
            )
            if s.drive.gear_choice == "schedule" and gear >= 2 and self.pedal > 0.0:
                # behind the trace the schedule on the target speed would lug the engine:
                # not above the gear the schedule gives on the vehicle's own speed
                base = max(self.request, 1)
                in_gear = p.gear_ratios[base - 1] * self._i_f * wheel_speed
                gear = min(gear, scheduled_gear(s.gearbox, base, in_gear))
            return gear
        # the manoeuvre only shifts up, on the engine speed in the requested gear
        in_gear = p.gear_ratios[self.request - 1] * self._i_f * wheel_speed
        return max(
            self.request,
            scheduled_gear(s.gearbox, self.request, in_gear, highest_gear=s.drive.final_gear),
        )

    def _demand(self, t: float, dt: float, speed: float, gear: int) -> float:
        """Signed driver demand; the PI integral holds while a wanted traction cannot
        reach the wheels (clutch open, shifting), so the driver does not wind up."""
        from scenarios import driver_step, feedforward_demand

        s = self._scenario
        target = float(self.target_speed(t))
        traction = self.phase in ("drive", "engage")
        if self._is_cycle:
            p = self._params
            inertia = p.mesh.gear_inertia + p.mesh.pinion_inertia * self._i_f**2
            if gear:
                # while the clutch slips the engine does not follow the vehicle
                engine = p.engine_inertia if self.phase != "engage" else 0.0
                inertia += (engine + p.disc_inertia) * (p.gear_ratios[gear - 1] * self._i_f) ** 2
            ahead = t + PEDAL_LAG_S  # the driver reads the trace ahead by the pedal lag
            feedforward = feedforward_demand(
                s.vehicle,
                s.engine,
                s.gearbox,
                s.driver,
                gear,
                self._i_f,
                float(self.target_speed(ahead)),
                float(s.drive.cycle.acceleration_at(ahead)),
                s.drive.final_drive_efficiency,
                inertia,
            )
            if gear and self.phase == "drive":  # the slipping clutch hides the engine drag
                feedforward = self._with_engine_drag(feedforward, gear, speed)
        else:
            feedforward = s.drive.throttle if traction else 0.0
        # conditional integration: the integral trims steady offsets; it holds through
        # the large errors of a catch-up and while traction cannot reach the wheels
        small = abs(target - speed) < INTEGRATION_BAND
        integrate = dt if small and (traction or target <= speed) else 0.0
        command = driver_step(s.driver, self.driver_state, target, speed, feedforward, integrate)
        self.driver_state = command.state
        return command.demand

    def _with_engine_drag(self, feedforward: float, gear: int, speed: float) -> float:
        """Feed-forward of :func:`scenarios.feedforward_demand` with the engine drag.

        The demand asks for throttle, and the engine drags at zero throttle
        (:func:`scenarios.feedforward_demand` assumes it does not): a traction
        demand needs ``T_drag/T_full`` more throttle; a deceleration gets the
        drag's wheel force ``T_drag·i/(η·r_w)`` from the engine and brakes
        only for the rest (or asks for a little throttle when the drag alone
        decelerates too much).
        """
        s, p = self._scenario, self._params
        total = p.gear_ratios[gear - 1] * self._i_f
        drag = p.engine_drag + p.engine_drag_slope * speed / p.wheel_radius * total
        full = max(self.full_in_gear, 1e-9)
        if feedforward > 0.0:
            return min(feedforward + drag / full, 1.0)
        efficiency = s.gearbox.efficiency * s.drive.final_drive_efficiency
        force = feedforward * s.driver.max_brake_force + drag * total / (
            efficiency * p.wheel_radius
        )
        if force >= 0.0:
            return force * p.wheel_radius / (total * efficiency * full)
        return force / s.driver.max_brake_force

    def _driver_update(self, t: float, state: DrivelineState) -> None:
        """The driver's slow decisions: gear request, demand, road load and full-load torque."""
        from scenarios import full_load_torque, road_load_torque

        s, p = self._scenario, self._params
        dt = 0.0 if self.last_driver is None else t - self.last_driver
        self.last_driver = t
        speed = state.speed("vehicle") * p.wheel_radius
        self.request = self._requested_gear(t, state.speed("wheel"))
        gear = self.gear if self.coupling == "engaged" else self.request
        self.road = float(road_load_torque(s.vehicle, speed))
        self.full = float(full_load_torque(s.engine, state.speed("engine")))
        # the feed-forward's torque per unit demand: full load at the in-gear speed (>= idle)
        ratio = p.gear_ratios[gear - 1] if gear else 0.0
        in_gear = ratio * self._i_f * state.speed("wheel")
        self.full_in_gear = float(full_load_torque(s.engine, min(in_gear, s.engine.max_speed)))
        raw = self._demand(t, dt, speed, gear)
        self.pedal += (raw - self.pedal) * min(1.0, dt / PEDAL_LAG_S)

    # -- engine, clutch and gearbox ------------------------------------------------

    def _governor(
        self, target: float, engine_speed: float, load: float, drag: float, full: float, dt: float
    ):
        """Throttle [-] holding ``target`` engine speed against a load torque."""
        error = target - engine_speed
        torque = drag + load + GOVERNOR_GAIN * (error + self.governor_integral)
        throttle = torque / full
        if 0.0 < throttle < 1.0:
            self.governor_integral += error * dt / GOVERNOR_INTEGRAL_TIME
        return min(max(throttle, 0.0), 1.0)

    def _matching_speed(self, t: float, wheel_speed: float) -> float:
        """Engine speed the driver aims for with the clutch open [rad/s]: the
        synchronous speed of the gear coming next (rev matching), at least idle."""
        s, p = self._scenario, self._params
        gear = self.pending if self.phase == "sync" else self.gear
        if not gear and self._is_cycle and s.drive.gear_choice == "prescribed":
            ahead = s.drive.cycle.gear_at(t + np.arange(0.5, 3.01, 0.5))
            gear = int(next((g for g in ahead if g), 0))
        if not gear:
            return s.engine.idle_speed
        synchronous = p.gear_ratios[gear - 1] * self._i_f * wheel_speed
        return min(max(synchronous, s.engine.idle_speed), 0.9 * s.engine.max_speed)

    def _ramp(self, target: float, dt: float) -> None:
        rate = dt / self._scenario.model.clutch.engage_time
        self.clutch = (
            min(self.clutch + rate, target)
            if target > self.clutch
            else max(self.clutch - rate, target)
        )

    def _synchronised(self, state: DrivelineState) -> bool:
        ratio = self._params.gear_ratios[self.gear - 1]
        difference = state.speed("disc") / ratio - state.speed("pinion")
        return abs(difference) < SYNC_TOLERANCE + 0.01 * abs(state.speed("pinion"))

    def _sequence(self, t, dt, state, engine_in_gear, demand, prescribed):
        """Advance the clutch/gearbox state machine by one update."""
        s = self._scenario
        idle = s.engine.idle_speed
        if self.request != (self.pending if self.phase in ("open", "sync") else self.gear):
            if self.gear == 0 and self.coupling == "free" and self.clutch == 0.0:
                self.gear, self.pending = self.request, self.request
                self.coupling = "sync" if self.request else "free"
                self.phase = "sync" if self.request else "parked"
                self.shift_start = t
            elif self.phase == "sync":
                self.pending = self.gear = self.request
                self.coupling = "sync" if self.request else "free"
                if not self.request:
                    self.phase = "parked"
            else:
                self.phase, self.pending, self.shift_start = "open", self.request, t
        if self.phase == "open":
            self._ramp(0.0, dt)
            if self.clutch == 0.0:
                self.gear = self.pending
                self.coupling = "sync" if self.gear else "free"
                self.phase = "sync" if self.gear else "parked"
        elif self.phase == "sync":
            waited = prescribed or t - self.shift_start >= (
                s.gearbox.shift_duration - s.model.clutch.engage_time
            )
            if self._synchronised(state) and waited:
                self.coupling = "engaged"
                self.phase = "declutched"
        if self.phase == "declutched" and drive_engaged(self.gear, engine_in_gear, demand, idle):
            self.phase = "engage"
        if self.phase in ("declutched", "parked"):
            self._ramp(0.0, dt)
        elif self.phase == "engage":
            if demand <= 0.0 and engine_in_gear < idle:
                self.phase = "declutched"
            elif abs(state.speed("engine") - state.speed("disc")) < 1.0 and self.clutch > 0.0:
                self.phase = "drive"  # stuck
        elif self.phase == "drive":
            self._ramp(1.0, dt)
            if not drive_engaged(self.gear, engine_in_gear, demand, idle):
                self.phase = "declutched"
            elif engine_in_gear < 0.9 * idle:
                self.phase = "engage"  # lugging: slip the clutch again

    def _engage(
        self, dt: float, demand: float, engine_in_gear: float, engine_net: float
    ) -> tuple[float, float]:
        """Clutch fraction and engine-speed target while the clutch slips in.

        The capacity is the demanded torque ``u·T_full`` (at least
        :data:`ENGAGE_MARGIN` after a shift, so that the slip also ends at a
        low demand), rising at most at the closing rate; while launching it is
        at most :data:`LAUNCH_TORQUE_SHARE` of the engine's net torque
        ``engine_net`` [N·m] (full load minus drag at its speed). The engine
        aims at the launch speed (1st gear, the vehicle below the idle speed in
        gear; 1.05 × idle in other gears) or at the synchronous speed of the disc.
        """
        s, p = self._scenario, self._params
        idle = s.engine.idle_speed
        launching = engine_in_gear < idle
        torque = max(max(demand, 0.0) * self.full_in_gear, 0.0 if launching else ENGAGE_MARGIN)
        if launching:
            torque = min(torque, LAUNCH_TORQUE_SHARE * max(engine_net, 0.0))
        self.clutch = min(
            torque / p.clutch_capacity, 1.0, self.clutch + dt / s.model.clutch.engage_time
        )
        if not launching:
            return self.clutch, engine_in_gear
        return self.clutch, s.model.clutch.launch_speed if self.gear == 1 else 1.05 * idle

    def _mean_speeds(self, t: float, state: DrivelineState) -> tuple[float, float]:
        """Engine and wheel speeds [rad/s] averaged over one period of the lowest engine order.

        From the angles at the recent updates (recorded by :meth:`__call__`), the
        one a period ago interpolated linearly; the raw speeds without engine
        orders or without history.
        """
        angles = self._angles
        _, theta_e, theta_w = angles[-1]
        w_e = state.speed("engine")
        if self._lowest_order is None or w_e <= 0.0:
            return w_e, state.speed("wheel")
        window = min(2.0 * math.pi / (self._lowest_order * w_e), ANTI_JERK_WINDOW_MAX_S)
        start = t - window
        if angles[0][0] > start - 1e-12:  # not enough history yet
            t0, e0, w0 = angles[0]
        else:
            k = next(i for i in range(len(angles) - 1, -1, -1) if angles[i][0] <= start)
            (ta, ea, wa), (tb, eb, wb) = angles[k], angles[k + 1]
            x = (start - ta) / (tb - ta)
            t0, e0, w0 = start, ea + x * (eb - ea), wa + x * (wb - wa)
        if t - t0 <= 0.0:
            return w_e, state.speed("wheel")
        return (theta_e - e0) / (t - t0), (theta_w - w0) / (t - t0)

    # -- the controller --------------------------------------------------------------

    def __call__(self, t: float, state: DrivelineState) -> DrivelineInputs:
        from scenarios import EngineOverspeedError
        from scenarios.units import radps_to_rpm

        s, p = self._scenario, self._params
        dt = 0.0 if self.last_t is None else t - self.last_t
        self.last_t = t
        w_e, w_w = state.speed("engine"), state.speed("wheel")
        if w_e > s.engine.max_speed:
            raise StopIntegration(
                f"engine over-speed at t = {t:.3f} s in gear {self.gear}: "
                f"{radps_to_rpm(w_e):.0f} rpm > {radps_to_rpm(s.engine.max_speed):.0f} rpm"
            )
        if w_e < STALL_FRACTION * s.engine.idle_speed:
            raise StopIntegration(
                f"engine stalled at t = {t:.3f} s in gear {self.gear}: {radps_to_rpm(w_e):.0f} rpm"
            )
        if self.last_driver is None or t - self.last_driver >= DRIVER_PERIOD_S - 1e-9:
            try:
                self._driver_update(t, state)
            except EngineOverspeedError as err:  # the target speed over-speeds the engine
                raise StopIntegration(
                    f"engine over-speed at t = {t:.3f} s in gear {self.request}: the target "
                    f"{3.6 * float(self.target_speed(t)):.1f} km/h needs {err.value} rpm"
                ) from None
        angles = self._angles
        angles.append((t, state.angles[0], state.angles[BODIES.index("wheel")]))
        while len(angles) > 2 and angles[1][0] <= t - ANTI_JERK_WINDOW_MAX_S:
            del angles[0]
        ratio = p.gear_ratios[self.gear - 1] if self.gear else 0.0
        engine_in_gear = ratio * self._i_f * w_w
        demand, full = self.pedal, self.full
        prescribed = self._is_cycle and s.drive.gear_choice == "prescribed"
        self._sequence(t, dt, state, engine_in_gear, demand, prescribed)
        drag = p.engine_drag + p.engine_drag_slope * w_e
        idle = s.engine.idle_speed
        if self.phase == "engage":
            clutch, target = self._engage(dt, demand, engine_in_gear, full - drag)
            slip = math.copysign(1.0, w_e - state.speed("disc"))
            load = slip * clutch * p.clutch_capacity
            throttle = self._governor(target, w_e, load, drag, full, dt)
        elif self.phase == "drive":
            # the engine ECU's active damping (anti-jerk) against the driveline twist rate
            w_e_mean, w_w_mean = self._mean_speeds(t, state)
            twist = w_e_mean - ratio * self._i_f * w_w_mean
            damping = min(
                ANTI_JERK_DAMPING / (ratio * self._i_f) ** 2,
                ANTI_JERK_LOOP_GAIN * p.engine_inertia / s.solver.update_period,
            )
            throttle = min(max(demand - damping * twist / full, 0.0), 1.0)
            if w_e < idle:
                throttle = max(throttle, self._governor(idle, w_e, 0.0, drag, full, dt))
        elif self.phase == "open":
            # throttle off while the clutch opens; rev matching waits until it is open
            throttle = self._governor(idle, w_e, 0.0, drag, full, dt)
        else:
            throttle = self._governor(self._matching_speed(t, w_w), w_e, 0.0, drag, full, dt)
        brake = max(-demand, 0.0) * s.driver.max_brake_force * p.wheel_radius
        combustion = throttle * full
        self.log.append((t, self.gear, self.clutch, throttle, combustion - drag, ratio))
        return DrivelineInputs(
            combustion_torque=combustion,
            drag_torque=drag,
            clutch_capacity=self.clutch * p.clutch_capacity,
            gear=self.gear,
            coupling=self.coupling,
            road_torque=self.road,
            brake_torque=brake,
        )

    def channels(self, t: np.ndarray, chunk: dict) -> dict:
        """Controller channels at the stored times of a chunk (held between updates)."""
        log = np.array(self.log)
        index = np.clip(np.searchsorted(log[:, 0], t + 1e-12, side="right") - 1, 0, len(log) - 1)
        held = log[index]
        del self.log[:-1]
        return {
            "target_speed": np.asarray(self.target_speed(t), dtype=float),
            "gear": held[:, 1].astype(np.int8),
            "clutch": held[:, 2],
            "throttle": held[:, 3],
            "engine_torque": held[:, 4],
            "gear_ratio": held[:, 5],
        }

    # -- checkpoints -----------------------------------------------------------

    def checkpoint_state(self) -> dict:
        """The controller's memory (plain values) for a resumed run."""
        return {
            "driver_integral": self.driver_state.integral,
            "governor_integral": self.governor_integral,
            "pedal": self.pedal,
            "clutch": self.clutch,
            "request": self.request,
            "pending": self.pending,
            "shift_start": self.shift_start if math.isfinite(self.shift_start) else None,
            "last_t": self.last_t,
            "last_driver": self.last_driver,
            "road": self.road,
            "full": self.full,
            "full_in_gear": self.full_in_gear,
            "phase": self.phase,
            "gear": self.gear,
            "coupling": self.coupling,
            "log": [list(entry) for entry in self.log[-1:]],
            "angles": [list(entry) for entry in self._angles],
        }

    def restore(self, state: dict) -> None:
        """Continue from :meth:`checkpoint_state`."""
        from scenarios import DriverState

        self.driver_state = DriverState(state["driver_integral"])
        self.governor_integral = state["governor_integral"]
        self.pedal = state["pedal"]
        self.clutch = state["clutch"]
        self.request = state["request"]
        self.pending = state["pending"]
        self.shift_start = -math.inf if state["shift_start"] is None else state["shift_start"]
        self.last_t = state["last_t"]
        self.last_driver, self.road = state["last_driver"], state["road"]
        self.full, self.full_in_gear = state["full"], state["full_in_gear"]
        self.phase, self.gear, self.coupling = state["phase"], state["gear"], state["coupling"]
        self.log = [tuple(entry) for entry in state["log"]]
        self._angles = [tuple(entry) for entry in state["angles"]]


# ---------------------------------------------------------------------------
# Initial state, energy balance and the scenario runner
# ---------------------------------------------------------------------------


def initial_state(scenario, params: DrivelineParameters, mesh) -> DrivelineState:
    """Start of a run: at rest with the engine idling (a cycle), or the manoeuvre's
    start speed in its start gear with the shafts preloaded by its throttle torque.

    The preload is the quasi-static torque chain ``T_c = throttle·T_full``,
    ``T_ps = η·i_g·T_c``, ``F = T_ps/λ_p`` (:func:`drivetrain.torsional.static_state`
    for the mesh), ``T_hs = λ_g·F`` and the tyres creeping by ``T_hs`` over
    their slip damper; below idle the clutch slips at ``T_c``.
    """
    from scenarios import CycleDrive, full_load_torque

    engine = scenario.engine
    if isinstance(scenario.drive, CycleDrive):
        speeds = (engine.idle_speed, 0.0, 0.0, 0.0, 0.0, 0.0)
        return DrivelineState(angles=(0.0,) * _N_BODIES, speeds=speeds)
    drive = scenario.drive
    ratio = params.gear_ratios[drive.start_gear - 1]
    w_v = drive.start_speed / params.wheel_radius
    slipping = w_v * params.final_drive_ratio * ratio < engine.idle_speed
    w_e = 1.05 * engine.idle_speed if slipping else w_v * params.final_drive_ratio * ratio
    torque = drive.throttle * float(full_load_torque(engine, w_e))
    t_ps = params.gearbox_efficiency * ratio * torque
    t_hs = params.mesh.lambda_g / params.mesh.lambda_p * t_ps
    slip_damper = (
        params.tyre_stiffness
        * params.tyre_relaxation_length
        / max(drive.start_speed, TYRE_SLIP_MIN_SPEED)
    )
    w_w = w_v + t_hs / slip_damper
    w_p = w_w * params.final_drive_ratio
    w_d = w_p * ratio
    mesh_state = static_state(params.mesh, mesh, t_ps, w_p)
    theta_g = mesh_state.theta_g
    theta_w = theta_g - t_hs / params.halfshaft_stiffness
    return DrivelineState(
        angles=(0.0, 0.0, 0.0, theta_g, theta_w, theta_w),
        speeds=(w_e if slipping else w_d, w_d, w_p, w_w, w_w, w_v),
        clutch_deflection=torque / params.clutch_stiffness,
        tyre_torque=t_hs,
        propshaft_stretch=t_ps / params.propshaft_stiffness,
    )


#: Terms of the driveline energy balance, stored as ``energy_<term>_J`` attributes.
ENERGY_TERMS = (
    "engine_work",
    "road_work",
    "brake_work",
    "clutch_work",
    "gearbox_work",
    "shaft_damping_work",
    "tyre_work",
    "damping_work",
    "friction_work",
    "kinetic_energy_change",
    "potential_energy_change",
    "parametric_work",
    "table_refresh_work",
    "coupling_work",
    "residual",
)


def driveline_energy_balance(ds) -> dict[str, float]:
    """Energy balance of a driveline run [J].

    Parameters
    ----------
    ds : xarray.Dataset
        Driveline result with the work channels, the body speeds (the vehicle's
        as ``vehicle_speed`` [m/s]) and the attributes ``inertias_kgm2``,
        ``wheel_radius_m``, ``potential_energy_start_J``,
        ``potential_energy_end_J``, ``table_refresh_work_J`` and ``coupling_work_J``.

    Returns
    -------
    dict
        :data:`ENERGY_TERMS` between the first and the last sample and
        ``relative_residual`` (the residual over the engine work, or over
        the largest term when the engine does no net work).

    Notes
    -----
    ``W_engine = W_road + W_brake + W_clutch + W_gearbox + W_damping,shafts + W_tyre
    + W_damping,mesh + W_friction + ΔKE + ΔV − W_parametric − W_refresh + W_coupling``
    with ``KE = ½ Σ J_i ω_i²`` over the six bodies, ``V`` the elastic energy
    of clutch damper, tyre carcass, shafts and mesh, ``W_refresh`` the jumps
    of the mesh potential at slice refreshes and ``W_coupling`` the propshaft
    energy released when a gear disengages.
    """
    inertias = np.asarray(ds.attrs["inertias_kgm2"], dtype=float)
    speeds = np.array(
        [ds[f"{body}_speed"].values[[0, -1]] for body in BODIES[:-1]]
        + [ds["vehicle_speed"].values[[0, -1]] / ds.attrs["wheel_radius_m"]]
    )

    def change(name):
        values = ds[name].values
        return float(values[-1] - values[0])

    terms = {name: change(name) for name in ENERGY_TERMS[:9]}
    kinetic = 0.5 * (inertias[:, None] * speeds**2).sum(axis=0)
    terms["kinetic_energy_change"] = float(kinetic[1] - kinetic[0])
    terms["potential_energy_change"] = float(
        ds.attrs["potential_energy_end_J"] - ds.attrs["potential_energy_start_J"]
    )
    terms["parametric_work"] = change("parametric_work")
    terms["table_refresh_work"] = float(ds.attrs["table_refresh_work_J"])
    terms["coupling_work"] = float(ds.attrs["coupling_work_J"])
    out = sum(terms[name] for name in ENERGY_TERMS[1:11])
    terms["residual"] = terms["engine_work"] - (
        out - terms["parametric_work"] - terms["table_refresh_work"] + terms["coupling_work"]
    )
    scale = abs(terms["engine_work"]) or max(abs(terms[name]) for name in ENERGY_TERMS[:11])
    terms["relative_residual"] = terms["residual"] / scale if scale > 0.0 else math.nan
    return terms


def scenario_loss_map(scenario, mesh_table) -> MeshLossMap:
    """The mesh loss map of a driveline scenario on its table (:func:`mesh_loss_map`).

    Shared by the dynamic model and the backward-facing path, so both see the
    same friction.
    """
    spec = scenario.model
    return mesh_loss_map(
        spec.mesh_friction,
        spec.friction_coefficient,
        mesh_table.pinion_teeth,
        mesh_table.gear_teeth,
        mesh_table.lambda_p,
        coast_lambda_p=mesh_table.dataset.attrs.get("coast_rotation_radius_m"),
    )


class DrivelineSimulation:
    """Run a scenario with a driveline ``[model]`` (:class:`scenarios.scenario.DrivelineModelSpec`).

    Parameters
    ----------
    scenario : scenarios.Scenario
    mesh_table : contact.meshtable.MeshTable

    Attributes
    ----------
    params : DrivelineParameters
    loss_map : drivetrain.quasistatic.MeshLossMap
    settings : DrivelineSettings
    """

    def __init__(self, scenario, mesh_table):
        self.scenario = scenario
        self.mesh_table = mesh_table
        self.params = driveline_parameters(scenario, mesh_table)
        spec, solver = scenario.model, scenario.solver
        check_table_friction(spec, mesh_table)
        self.loss_map = scenario_loss_map(scenario, mesh_table)
        self.settings = DrivelineSettings(
            max_step=solver.step,
            min_steps_per_mesh_period=solver.min_steps_per_mesh_period,
            min_steps_per_mode_period=solver.min_steps_per_mode_period,
            store_period=1.0 / scenario.output.store_rate,
            update_period=solver.update_period,
        )

    def _trajectory(self):
        from scenarios import CycleDrive, reference_trajectory

        s, p = self.scenario, self.params
        if isinstance(s.drive, CycleDrive):
            return None
        return reference_trajectory(
            s.drive,
            s.vehicle,
            s.engine,
            s.gearbox,
            p.final_drive_ratio,
            pinion_inertia=p.mesh.pinion_inertia,
            gear_inertia=p.mesh.gear_inertia,
        )

    def quasi_static(self, warn_until: float | None = None):
        """The backward-facing path over the scenario's cycle (:func:`quasi_static_cycle`).

        ``warn_until`` [s] limits its shortfall warnings to those starting
        before that time (the end of a shorter dynamic run); None: all.
        """
        return quasi_static_cycle(
            self.scenario, self.mesh_table, self.loss_map, warn_until=warn_until
        )

    def build(self):
        """A fresh controller and model at time 0."""
        controller = DrivelineController(self.scenario, self.params, self._trajectory())
        model = DrivelineModel(
            self.params,
            self.mesh_table,
            controller,
            self.loss_map,
            initial_state(self.scenario, self.params, self.mesh_table),
            self.settings,
        )
        return controller, model

    def run(self, progress: bool = True, duration: float | None = None, checkpoint=None):
        """Integrate the scenario and return its Result.

        Parameters
        ----------
        progress : bool
            Show a progress bar on simulated time.
        duration : float [s] or None
            End time; default ``solver.duration`` or the whole drive (a longer
            one is cut to the drive, with a warning).
        checkpoint : drivetrain.checkpoint.Checkpoint or None
            Writes every chunk and the model state to disk; a checkpoint
            holding a previous run of the same scenario is resumed from its end.

        Returns
        -------
        Result
            The standard channels plus :data:`DRIVELINE_CHANNELS`, the energy
            balance as ``energy_<term>_J`` attributes
            (:func:`driveline_energy_balance`).

        Warns
        -----
        CycleFollowingWarning
            Where the vehicle falls behind the target by more than the
            regulations' 2 km/h (:func:`warn_tracking_shortfall`).
        """
        from drivetrain.simulation import MemoryStore, run_model

        s = self.scenario
        controller, model = self.build()
        if duration is None:
            duration = s.solver.duration or controller.duration()
        if duration > controller.duration():
            warnings.warn(
                f"{s.name}: duration = {duration:g} s is longer than the drive "
                f"({controller.duration():g} s); the run ends with the drive",
                stacklevel=2,
            )
            duration = controller.duration()
        store = MemoryStore() if checkpoint is None else checkpoint
        if checkpoint is not None and checkpoint.state is not None:
            model.restore(checkpoint.state)
        p = self.params

        def extra(chunk):
            channels = controller.channels(chunk["t"], chunk)
            channels["output_power"] = (
                chunk["road_torque"] * chunk["vehicle_speed"] / p.wheel_radius
            )
            return channels

        result = run_model(
            model,
            duration,
            chunk_s=s.solver.chunk,
            progress=progress,
            label=s.name,
            extra_channels=extra,
            full_rate_windows=s.output.full_rate_windows,
            attrs={
                "scenario": s.name,
                "scenario_toml": s.to_toml(),
                "gearset": s.gearset,
                "mesh_table_hash": self.mesh_table.content_hash,
                "model_kind": "driveline",
                "solver": "exudyn explicit RK44, fixed step per chunk from the mesh frequency",
                "inertias_kgm2": np.asarray(p.inertias),
                "wheel_radius_m": p.wheel_radius,
                "mesh_loss_map": self.loss_map.description,
                # the mesh friction comes from the loss map's hook, not a constant-μ model
                "friction_model": f"mesh loss map ({self.loss_map.description})",
            },
            channel_info=DRIVELINE_CHANNELS,
            store=store,
        )
        result.ds.attrs.update(
            coupling_work_J=model.coupling_work,
            potential_energy_start_J=model.initial_potential,
            potential_energy_end_J=model.potential_energy(),
            skipped_standstill_s=model.skipped_s,
            step_min_s=model.step_range[0],
            step_max_s=model.step_range[1],
        )
        for term, value in driveline_energy_balance(result.ds).items():
            key = f"energy_{term}" + ("" if term == "relative_residual" else "_J")
            result.ds.attrs[key] = value
        warn_tracking_shortfall(result)
        return result


#: Regulation speed tolerance of the NEDC (UNECE R83) and WLTC traces [m/s].
TRACKING_TOLERANCE = 2.0 / 3.6


def warn_tracking_shortfall(result) -> list:
    """Warn where the vehicle falls behind the target by more than the tolerance.

    Parameters
    ----------
    result : Result
        With ``t``, ``vehicle_speed``, ``target_speed`` and ``throttle``.

    Returns
    -------
    list of (float, float, float)
        ``(start [s], end [s], largest shortfall [m/s])`` per interval; each
        is also reported as a :class:`drivetrain.quasistatic.CycleFollowingWarning`
        saying whether the engine was at full load (power limited) there.
    """
    ds = result.ds
    t = ds["t"].values
    deficit = np.maximum(ds["target_speed"].values - ds["vehicle_speed"].values, 0.0)
    intervals = shortfall_intervals(t, deficit, TRACKING_TOLERANCE)
    if intervals:
        full_load = ds["throttle"].values >= 0.99
        parts = []
        for a, b, worst in intervals:
            inside = (t >= a) & (t <= b)
            limited = "full load" if full_load[inside].any() else "below full load"
            parts.append(f"{a:.1f}–{b:.1f} s (up to {3.6 * worst:.2f} km/h, {limited})")
        warnings.warn(
            f"{ds.attrs.get('scenario', 'run')}: the vehicle falls more than "
            f"{3.6 * TRACKING_TOLERANCE:.0f} km/h behind the target at " + ", ".join(parts),
            CycleFollowingWarning,
            stacklevel=3,
        )
    return intervals
