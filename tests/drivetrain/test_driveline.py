"""Driveline model: element laws, steady torque chain, energy balance, step choice, skips,
checkpoints and bad input."""

import dataclasses
import math
import re
import warnings

import numpy as np
import pytest
from scipy.signal import butter, sosfiltfilt

from contact.tables import load_default
from drivetrain import driveline
from drivetrain.checkpoint import Checkpoint, CheckpointError
from drivetrain.driveline import (
    PARK_LEAD_S,
    DrivelineInputs,
    DrivelineModel,
    DrivelineSimulation,
    DrivelineState,
    clutch_law,
    synchroniser_torque,
)
from drivetrain.quasistatic import CycleFollowingWarning
from drivetrain.torsional import (
    ConstantFriction,
    IntegrationSettings,
    TorsionalInputs,
    TorsionalModel,
    TorsionalState,
    _FlankData,
    linear_mesh_frequency,
    static_state,
)
from scenarios import CycleDrive, DriveCycle, SpecError, load_scenario

TABLE = load_default("mohammadpour2014_13x36")


@pytest.fixture(scope="module")
def nedc():
    return load_scenario("nedc")


@pytest.fixture(scope="module")
def simulation(nedc):
    return DrivelineSimulation(nedc, TABLE)


def _cycle_scenario(scenario, t, v, gear=None, duration=None):
    cycle = DriveCycle(t=np.asarray(t, float), v=np.asarray(v, float), gear=gear, name="test")
    choice = "schedule" if gear is None else "prescribed"
    return dataclasses.replace(
        scenario,
        drive=CycleDrive(cycle=cycle, gear_choice=choice),
        solver=dataclasses.replace(scenario.solver, duration=duration),
    )


def _run_prescribed(scenario, t, v, gear, duration, store_rate):
    """Dataset of a driveline run of a prescribed-gear trace [km/h] (falling behind is quiet)."""
    scenario = dataclasses.replace(
        _cycle_scenario(scenario, t, np.asarray(v, float) / 3.6, gear=gear, duration=duration),
        output=dataclasses.replace(scenario.output, store_rate=store_rate),
    )
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", CycleFollowingWarning)
        return scenario, DrivelineSimulation(scenario, TABLE).run(progress=False).ds


# ---------------------------------------------------------------------------
# element laws
# ---------------------------------------------------------------------------


def test_clutch_sticks_within_its_capacity_and_slips_at_exactly_the_capacity():
    k, c = 800.0, 1.0
    # stuck: the damper follows the slip, torque k z + c slip
    torque, rate = clutch_law(0.1, 2.0, 450.0, k, c)
    assert (torque, rate) == (pytest.approx(82.0), 2.0)
    # slipping: transmits the capacity, the lining slips at slip - rate > 0 (dissipating)
    torque, rate = clutch_law(0.5, 100.0, 200.0, k, c)
    assert torque == 200.0
    assert k * 0.5 + c * rate == pytest.approx(200.0)
    assert torque * (100.0 - rate) > 0.0
    # open clutch: no torque, the damper relaxes with time constant c/k
    torque, rate = clutch_law(0.01, -30.0, 0.0, k, c)
    assert torque == 0.0 and rate == pytest.approx(-k * 0.01 / c)


def test_driveline_mesh_torques_are_the_torsional_models_mesh_law(simulation):
    # same state, same slices and friction: the pinion and gear mesh torques inside the
    # driveline's force function equal the 2-DOF model's, also after the slices change
    params = dataclasses.replace(simulation.params.mesh, friction=ConstantFriction(0.05))
    torsional = TorsionalModel(
        params,
        TABLE,
        lambda t, s: TorsionalInputs(0.0, 0.0, 0.0),
        TorsionalState(0.0, 0.0, 0.0, 0.0),
        IntegrationSettings(),
    )
    _, model = simulation.build()
    q = list(model._mbs.systemData.GetODE2Coordinates())
    v = list(model._mbs.systemData.GetODE2Coordinates_t())
    rng = np.random.default_rng(3)
    for torque in (0.0, 400.0):
        flanks = [
            _FlankData.from_slice(TABLE.angle_slice(torque, flank), params, torque)
            for flank in ("drive", "coast")
        ]
        torsional._load_law(*flanks, 0.0, 0.0, 1.0, 0.0, 1.0, params.friction)
        model._flanks[:] = flanks
        model._friction = params.friction
        for _ in range(25):
            qp = rng.uniform(0.0, 5.0)
            delta = rng.uniform(-1.2e-4, 1.2e-4)
            q[2], q[3] = qp, (params.lambda_p * qp - delta) / params.lambda_g
            v[2], v[3] = rng.uniform(50.0, 60.0), rng.uniform(18.0, 22.0)
            forces, diagnostics = model._evaluate(q, v)
            f, tfp, ths = diagnostics[0], diagnostics[8], diagnostics[7]
            expected = torsional._force(None, 0.0, 0, (q[2], q[3]), (v[2], v[3]))
            assert expected[0] == pytest.approx(-params.lambda_p * f + tfp, rel=1e-12, abs=1e-9)
            assert expected[1] == pytest.approx(forces[3] + ths, rel=1e-12, abs=1e-9)


# ---------------------------------------------------------------------------
# steady torque chain
# ---------------------------------------------------------------------------


def test_steady_cruise_transmits_the_engine_torque_through_every_ratio_and_loss(simulation):
    """Constant engine torque in 3rd against a matching road load: the torque chain of
    clutch, gearbox (ratio, efficiency), mesh (ratio, loss map), half-shafts and tyre."""
    p = dataclasses.replace(simulation.params, engine_orders=())
    loss_map = simulation.loss_map
    gear, engine_torque, speed = 3, 100.0, 15.0
    i_g, i_f, eta = p.gear_ratios[gear - 1], p.final_drive_ratio, p.gearbox_efficiency
    w_v = speed / p.wheel_radius
    w_p = w_v * i_f
    t_ps = eta * i_g * engine_torque
    eps = float(loss_map.loss_fraction(t_ps, w_p))
    t_hs = i_f * t_ps * (1.0 - eps)
    c_tyre = p.tyre_slip_stiffness * p.wheel_radius**2 / speed
    w_w = w_v + t_hs / c_tyre
    mesh = static_state(p.mesh, TABLE, t_ps * (1.0 - eps), w_w * i_f)
    state = DrivelineState(
        angles=(0.0, 0.0, 0.0, mesh.theta_g, mesh.theta_g - t_hs / p.halfshaft_stiffness, 0.0),
        speeds=(w_p * i_g, w_p * i_g, w_w * i_f, w_w, w_w, w_v),
        clutch_deflection=engine_torque / p.clutch_stiffness,
        tyre_torque=t_hs,
        propshaft_stretch=t_ps / p.propshaft_stiffness,
    )
    inputs = DrivelineInputs(engine_torque, 0.0, p.clutch_capacity, gear, "engaged", t_hs, 0.0)
    model = DrivelineModel(p, TABLE, lambda t, s: inputs, loss_map, state, simulation.settings)
    chunks = [model.advance(0.5) for _ in range(4)]  # the start transient decays in 1 s
    last = {name: np.concatenate([c[name] for c in chunks[2:]]) for name in chunks[0]}
    assert np.mean(last["clutch_torque"]) == pytest.approx(engine_torque, rel=1e-3)
    assert np.mean(last["pinion_torque"]) == pytest.approx(t_ps, rel=1e-3)
    assert np.mean(last["halfshaft_torque"]) == pytest.approx(t_hs, rel=1e-3)
    loss = np.mean(last["friction_power"]) / np.mean(last["pinion_torque"] * last["pinion_speed"])
    assert loss == pytest.approx(eps, rel=1e-2)
    assert np.mean(last["wheel_speed"] * p.wheel_radius - last["vehicle_speed"]) == pytest.approx(
        t_hs / c_tyre * p.wheel_radius, rel=1e-2
    )


# ---------------------------------------------------------------------------
# runs of scenarios
# ---------------------------------------------------------------------------


def test_energy_balance_closes_over_a_launch_with_slipping_clutch():
    # seed 003 manoeuvre start: 5 mph in 2nd is below idle, so the clutch slips at first
    scenario = load_scenario("seed003_acceleration")
    scenario = dataclasses.replace(
        scenario,
        model=load_scenario("nedc").model,
        solver=dataclasses.replace(load_scenario("nedc").solver, duration=3.0),
        output=dataclasses.replace(scenario.output, store_rate=1000.0),
    )
    result = DrivelineSimulation(scenario, TABLE).run(progress=False)
    attrs = result.ds.attrs
    assert result.status == "success"
    assert attrs["energy_clutch_work_J"] > 0.01 * attrs["energy_engine_work_J"]
    assert attrs["energy_friction_work_J"] > 0.005 * attrs["energy_engine_work_J"]
    assert abs(attrs["energy_relative_residual"]) < 1e-4
    # the file says where its friction came from: the loss map (friction work > 0 above)
    assert attrs["friction_model"] == f"mesh loss map ({attrs['mesh_loss_map']})"


def test_step_divides_the_store_period_and_resolves_mesh_frequency_and_mode(simulation):
    controller, model = simulation.build()
    settings = simulation.settings
    for speed in (0.0, 100.0, 400.0):  # pinion speed [rad/s]
        controller.target_pinion_speed = lambda t, speed=speed: speed
        h = model._chunk_step(0.0, 1.0, settings.store_period)
        assert settings.store_period / h == pytest.approx(
            round(settings.store_period / h), abs=1e-9
        )
        f_mesh = speed * TABLE.pinion_teeth / (2 * math.pi)
        assert h * f_mesh <= 1.0 / settings.min_steps_per_mesh_period + 1e-12
        stiffness = max(max(flank.stiffness) for flank in model._flanks)
        f_mode = float(linear_mesh_frequency(model.params, stiffness))
        assert h * f_mode <= 1.0 / settings.min_steps_per_mode_period + 1e-12


def test_standstill_with_the_clutch_open_is_filled_not_integrated(nedc):
    # NEDC: standing in neutral until t = 11 s
    scenario = dataclasses.replace(nedc, solver=dataclasses.replace(nedc.solver, duration=10.0))
    sim = DrivelineSimulation(scenario, TABLE)
    result = sim.run(progress=False)
    ds = result.ds
    # integrated: the first chunk, the lead before the launch at 11 s
    assert ds.attrs["skipped_standstill_s"] >= 11.0 - PARK_LEAD_S - 2.0
    t = ds.t.values
    filled = (t > 1.0) & (t <= 1.0 + ds.attrs["skipped_standstill_s"])
    np.testing.assert_allclose(ds.vehicle_speed.values[t > 0.5], 0.0, atol=1e-9)
    assert np.ptp(ds.engine_speed.values[filled]) == 0.0  # the idling engine, held
    for work in ("engine_work", "brake_work", "friction_work"):
        assert np.ptp(ds[work].values[filled]) == 0.0


def test_resumed_checkpoint_continues_the_run_exactly(nedc, tmp_path):
    # NEDC launch: 0-15 km/h in 1st from t = 11 s
    scenario = dataclasses.replace(nedc, solver=dataclasses.replace(nedc.solver, duration=14.0))
    straight = DrivelineSimulation(scenario, TABLE).run(progress=False).ds
    folder = tmp_path / "parts"
    first = Checkpoint(folder, scenario.to_toml(), every_s=1.0)
    DrivelineSimulation(scenario, TABLE).run(progress=False, duration=12.0, checkpoint=first)
    again = Checkpoint(folder, scenario.to_toml(), every_s=1.0)
    assert again.resumed_from == pytest.approx(12.0)
    resumed = DrivelineSimulation(scenario, TABLE).run(progress=False, checkpoint=again).ds
    np.testing.assert_array_equal(resumed.t.values, straight.t.values)
    for name in ("vehicle_speed", "dte", "clutch_torque", "friction_work", "engine_work"):
        np.testing.assert_allclose(
            resumed[name].values, straight[name].values, rtol=1e-9, atol=1e-12
        )
    with pytest.raises(CheckpointError, match="another scenario"):
        Checkpoint(folder, load_scenario("wltc3b").to_toml())


def test_resumed_checkpoint_continues_a_shift_exactly(nedc, tmp_path):
    # the 1 -> 2 upshift of the shift test: gear change at 5.52 s, the release pending until
    # the propshaft torque crosses zero (about 5.55 s), synchronising until about 5.74 s.
    # Stopped at 5.53 s (release pending) and at 5.6 s (synchronising), the resumed run is
    # the uninterrupted one. 10 ms chunks put both stops on chunk ends, as an interrupted
    # run resumes from its last whole chunk (each chunk's step follows its speeds).
    t = np.array([0.0, 0.5, 5.5, 9.0])
    v = np.array([0.0, 0.0, 40.0, 40.0]) / 3.6
    scenario = dataclasses.replace(
        _cycle_scenario(nedc, t, v, duration=6.2),
        output=dataclasses.replace(nedc.output, store_rate=1000.0),
    )
    scenario = dataclasses.replace(
        scenario, solver=dataclasses.replace(scenario.solver, chunk=0.01)
    )
    straight = DrivelineSimulation(scenario, TABLE).run(progress=False).ds
    folder = tmp_path / "parts"
    for stop in (5.53, 5.6):
        checkpoint = Checkpoint(folder, scenario.to_toml(), every_s=0.01)
        DrivelineSimulation(scenario, TABLE).run(
            progress=False, duration=stop, checkpoint=checkpoint
        )
    again = Checkpoint(folder, scenario.to_toml(), every_s=0.01)
    assert again.resumed_from == pytest.approx(5.6)
    resumed = DrivelineSimulation(scenario, TABLE).run(progress=False, checkpoint=again).ds
    np.testing.assert_allclose(resumed.t.values, straight.t.values, rtol=0.0, atol=1e-12)
    for name in ("pinion_torque", "disc_speed", "clutch_torque", "dte", "gearbox_work"):
        np.testing.assert_allclose(
            resumed[name].values, straight[name].values, rtol=1e-9, atol=1e-12
        )
    # a checkpoint of another format is refused by name, not misread
    meta = folder / "meta.json"
    meta.write_text(meta.read_text().replace('"format": 2', '"format": 1'))
    with pytest.raises(CheckpointError, match="checkpoint of format 1, written by another"):
        Checkpoint(folder, scenario.to_toml())


def test_engine_over_speed_ends_the_run_naming_the_time_and_the_gear(nedc):
    # 1st gear reaches 4500 rpm near 50 km/h
    t = np.arange(0.0, 12.0)
    v = np.clip((t - 1.0) * 6.0, 0.0, None) / 3.6
    scenario = _cycle_scenario(nedc, t, v, np.where(t >= 1.0, 1, 0))
    result = DrivelineSimulation(scenario, TABLE).run(progress=False)
    assert result.status == "failed"
    assert re.search(r"engine over-speed at t = (8|9|10)\.\d+ s in gear 1", result.message)
    assert result.ds.t.values[-1] < 11.0  # everything up to the failure is kept


def test_prescribed_gear_beyond_the_gearbox_names_the_time_and_the_gear(nedc):
    t = np.arange(0.0, 10.0)
    gear = np.where(t >= 3.0, 6, 0)
    with pytest.raises(SpecError, match=r"prescribes gear 6 at t = 3 s.*1 to 5"):
        _cycle_scenario(nedc, t, np.zeros(t.size), gear)


def test_cycle_beyond_the_vehicle_warns_with_times_and_shortfall(nedc):
    # 0 to 100 km/h in 5 s is beyond the 96 kW van: the driver stays at full load and falls behind
    t = np.array([0.0, 1.0, 6.0, 8.0])
    v = np.array([0.0, 0.0, 100.0, 100.0]) / 3.6
    scenario = _cycle_scenario(nedc, t, v, duration=8.0)
    with warnings.catch_warnings(record=True) as record:
        warnings.simplefilter("always")
        DrivelineSimulation(scenario, TABLE).run(progress=False)
    messages = [str(w.message) for w in record if issubclass(w.category, CycleFollowingWarning)]
    assert any(
        re.search(
            r"falls more than 2 km/h behind.*\d\.\d–\d\.\d s \(up to \d+\.\d+ km/h, full load", m
        )
        for m in messages
    )


def test_synchroniser_torque_is_viscous_near_synchronism_and_capped_by_a_rising_capacity():
    c, cap, rise = 3.0, 40.0, 0.03
    assert synchroniser_torque(c, 5.0, 1.0, cap, rise) == 15.0  # below the capacity
    assert synchroniser_torque(c, 50.0, 1.0, cap, rise) == 40.0
    assert synchroniser_torque(c, -50.0, 1.0, cap, rise) == -40.0
    assert synchroniser_torque(c, 50.0, 0.01, cap, rise) == pytest.approx(40.0 / 3)
    assert synchroniser_torque(c, 50.0, -1e-3, cap, rise) == 0.0  # not started
    assert synchroniser_torque(c, 50.0, 0.0, cap, 0.0) == 40.0  # no build-up: at once
    for slip in (-80.0, -1.0, 0.5, 80.0):  # dissipative
        for elapsed in (0.005, 0.02, 0.5):
            assert synchroniser_torque(c, slip, elapsed, cap, rise) * slip > 0.0


def test_upshift_releases_the_gear_at_zero_torque_and_synchronises_at_the_cone_capacity(nedc):
    # 0 -> 40 km/h: one 1 -> 2 upshift at 5.5 s. The throttle is off and the clutch opens
    # while the propshaft still carries about -100 N·m of coast torque. The sleeve leaves
    # 1st only once that torque has unwound through zero (before, the coupling was freed
    # with it: a -100 -> 0 N·m step on the pinion), then the cone torque rises over the
    # build-up to its capacity (before: viscous, 250 N·m at once) and decelerates the
    # gearbox input at exactly T_c / (i_2 J_d).
    t = np.array([0.0, 0.5, 5.5, 9.0])
    v = np.array([0.0, 0.0, 40.0, 40.0]) / 3.6
    scenario = dataclasses.replace(
        _cycle_scenario(nedc, t, v, duration=8.0),
        output=dataclasses.replace(nedc.output, store_rate=5000.0),
    )
    spec = scenario.model
    cap, rise = spec.synchroniser_capacity, spec.synchroniser_build_up
    assert (cap, rise) == (40.0, 0.03)
    ds = DrivelineSimulation(scenario, TABLE).run(progress=False).ds
    time, gear, clutch = ds.t.values, ds.gear.values, ds.clutch.values
    tps, disc = ds.pinion_torque.values, ds.disc_speed.values
    (k,) = np.flatnonzero(np.diff(gear) != 0) + 1
    assert (gear[k - 1], gear[k]) == (1, 2)
    window = (time > time[k] - 0.05) & (time < time[k] + 0.4)
    assert tps[window].min() < -80.0  # the coast torque at the release
    # no step in the pinion torque at 0.2 ms resolution (engaged-shaft vibration only)
    assert np.abs(np.diff(tps[window])).max() < 30.0
    # synchronisation: clutch open, after the gear change; never above the capacity
    sync = window & (clutch == 0.0) & (time >= time[k]) & (tps > 0.0)
    assert tps[sync].max() <= cap + 1e-9
    plateau = sync & (tps == cap)
    assert plateau.sum() * 2e-4 > 0.05  # capacity-limited for more than 50 ms
    slope = np.polyfit(time[plateau], disc[plateau], 1)[0]
    ratio = scenario.gearbox.ratios[1]
    assert slope == pytest.approx(-cap / (ratio * spec.clutch.disc_inertia), rel=1e-6)
    # the build-up: linear from zero to the capacity
    first = np.flatnonzero(plateau)[0]
    ramp = sync & (time < time[first]) & (tps > 0.1 * cap)
    rate = np.polyfit(time[ramp], tps[ramp], 1)[0]
    assert rate == pytest.approx(cap / rise, rel=1e-3)
    # the clutch capacity ramps between the controller's updates: no 22.5 N·m steps of the
    # slipping clutch's torque every 5 ms while it closes again
    assert np.abs(np.diff(ds.clutch_torque.values[window])).max() < 2.0
    # released at zero torque, the propshaft keeps no spring energy to lose (freeing it
    # wound up lost T²/2k = 0.78 J); the energy balance closes over the shift
    assert ds.attrs["energy_coupling_work_J"] < 1e-3
    assert abs(ds.attrs["energy_relative_residual"]) < 1e-5


def test_retargeting_a_synchronisation_keeps_the_cone_torque_continuous(nedc):
    # coasting at 45 km/h in 3rd, the prescribed gear goes to 2nd at 16.0 s and to 1st at
    # 16.15 s, while the input still synchronises to 2nd: the lever moves on to the 1st-gear
    # cone, whose torque builds from the one held (it restarted from zero: a 22 N·m step)
    t = np.round(np.arange(0.0, 19.0, 0.05), 2)
    v = np.interp(t, [0, 1, 4, 7, 10, 25], [0, 0, 15, 30, 45, 30])
    gear = np.select([t < 1, t < 4, t < 7, t < 16, t < 16.15], [0, 1, 2, 3, 2], 1)
    scenario, ds = _run_prescribed(nedc, t, v, gear, duration=16.6, store_rate=5000.0)
    window = (ds.t.values > 16.1) & (ds.t.values < 16.5)
    gears = ds.gear.values[window]
    assert {2, 1} <= set(gears.tolist())  # synchronising to 2nd, then to 1st
    tps = ds.pinion_torque.values[window]
    assert tps.min() == pytest.approx(-scenario.model.synchroniser_capacity)  # cone at its limit
    assert np.abs(np.diff(tps)).max() < 3.0


def test_anti_jerk_keeps_a_steady_cruise_in_top_gear_steady(nedc):
    # 100 km/h in 5th: the anti-jerk's engine damping, 600 N·m·s/rad at the wheels over
    # (i_g i_f)², held for each 5 ms update, overshot the free flywheel (loop gain 2.7) and
    # the throttle swung between 0 and 1 (standard deviation 0.33); capped at a loop gain
    # of 0.5 the command is steady and the half-shafts carry no 5-45 Hz oscillation
    t = np.arange(0.0, 60.0)
    v = np.interp(t, [0, 1, 6, 12, 20, 28, 60], [0, 0, 20, 40, 70, 100, 100])
    gear = np.select([t < 1, t < 6, t < 12, t < 20, t < 28], [0, 1, 2, 3, 4], 5)
    _, ds = _run_prescribed(nedc, t, v, gear, duration=50.0, store_rate=1000.0)
    steady = ds.sel(t=slice(40.0, 50.0))
    assert np.all(steady.gear.values == 5) and np.all(steady.clutch.values == 1.0)
    assert steady.throttle.values.std() < 0.05
    sos = butter(4, [5.0, 45.0], "bandpass", fs=1000.0, output="sos")
    band = sosfiltfilt(sos, ds.halfshaft_torque.values)[(ds.t.values > 40.0) & (ds.t.values < 50.0)]
    assert np.sqrt(np.mean(band**2)) < 1.0  # N·m (2.8 uncapped)


def _order_amplitude(t, x, frequency):
    """Amplitude of ``x`` at ``frequency`` [Hz] (quadratic trend removed, Hann window)."""
    x = x - np.polyval(np.polyfit(t, x, 2), t)
    window = np.hanning(x.size)
    spectrum = np.abs(np.fft.rfft(x * window)) * 2.0 / window.sum()
    k = np.argmin(np.abs(np.fft.rfftfreq(x.size, t[1] - t[0]) - frequency))
    return spectrum[k - 2 : k + 3].max()


def test_anti_jerk_damps_the_shuffle_without_answering_the_firing_order(nedc, monkeypatch):
    # steady 50 km/h in 3rd (about 1480 rpm, 2nd engine order near 50 Hz): the ECU's active
    # damping works on the twist rate averaged over a firing period. Sampled raw every 5 ms
    # it commanded 1.7 N·m at the firing order (and aliases), which raised the 2nd-order
    # pinion torque by 28 % above the run without active damping (42 % before the cap on
    # its loop gain, test_anti_jerk_keeps_a_steady_cruise_in_top_gear_steady).
    t = np.arange(0.0, 18.0)
    v = np.interp(t, [0, 1, 4, 7, 10, 18], [0, 0, 15, 30, 50, 50])
    gear = np.select([t < 1, t < 4, t < 7], [0, 1, 2], 3)
    runs = {}
    for damping in (driveline.ANTI_JERK_DAMPING, 0.0):
        monkeypatch.setattr(driveline, "ANTI_JERK_DAMPING", damping)
        _, ds = _run_prescribed(nedc, t, v, gear, duration=17.0, store_rate=2000.0)
        runs[damping] = ds.sel(t=slice(13.0, 17.0))
    active, passive = runs.values()
    time = active.t.values
    order = 2.0 * float(active.engine_speed.mean()) / (2.0 * np.pi)  # [Hz]
    assert 45.0 < order < 55.0
    assert _order_amplitude(time, active.engine_torque.values, order) < 0.1  # N·m
    pinion = [_order_amplitude(time, r.pinion_torque.values, order) for r in (active, passive)]
    assert pinion[0] == pytest.approx(pinion[1], rel=0.05)


def test_downshift_in_a_deceleration_opens_the_clutch_with_the_throttle_off():
    # 60 km/h down to 25 km/h on the WLTC's engine-speed schedule: one downshift 3 -> 2 while
    # braking. Rev matching waits until the clutch is open, so no drive torque reaches the
    # pinion (a blip through the half-open clutch pushed about +280 N·m into the coast mesh).
    wltc = load_scenario("wltc3b")
    t = np.array([0.0, 1.0, 16.0, 18.0, 26.0, 28.0])
    v = np.array([0.0, 0.0, 60.0, 60.0, 25.0, 25.0]) / 3.6
    scenario = dataclasses.replace(
        _cycle_scenario(wltc, t, v, duration=24.0),
        output=dataclasses.replace(wltc.output, store_rate=1000.0),
    )
    ds = DrivelineSimulation(scenario, TABLE).run(progress=False).ds
    gear, clutch, time = ds.gear.values, ds.clutch.values, ds.t.values
    shifts = np.flatnonzero(np.diff(gear) != 0) + 1
    down = [k for k in shifts if 0 < gear[k] < gear[k - 1]]
    assert [(gear[k - 1], gear[k]) for k in down] == [(3, 2)]
    (k,) = down
    opened = k - 1 - np.flatnonzero(clutch[:k][::-1] >= 1.0)[0]  # last sample fully closed
    assert clutch[opened + 1] < 1.0 and clutch[k - 1] < 1.0
    opening = slice(opened + 1, k)
    assert np.all(ds.throttle.values[opening] == 0.0)
    near = (time > time[opened] - 0.2) & (time < time[k] + 1.0)
    assert ds.pinion_torque.values[near].max() < 20.0  # N·m, coasting: the mesh stays on coast


def test_falling_behind_the_trace_does_not_lug_the_engine():
    # 0 to 100 km/h in 5 s is beyond the van: the schedule on the target speed alone asked
    # for 5th at 18 km/h (engine at half idle); the driver shifts on the vehicle's own speed
    wltc = load_scenario("wltc3b")
    t = np.array([0.0, 1.0, 6.0, 30.0])
    v = np.array([0.0, 0.0, 100.0, 100.0]) / 3.6
    scenario = dataclasses.replace(
        _cycle_scenario(wltc, t, v, duration=30.0),
        output=dataclasses.replace(wltc.output, store_rate=100.0),
    )
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", CycleFollowingWarning)
        ds = DrivelineSimulation(scenario, TABLE).run(progress=False).ds
    closed = (ds.clutch.values >= 1.0) & (ds.gear.values > 0)
    assert closed.any()
    assert ds.engine_speed.values[closed].min() >= wltc.engine.idle_speed
    assert ds.vehicle_speed.values[-1] == pytest.approx(100.0 / 3.6, abs=3.0 / 3.6)


def test_a_full_demand_launch_in_third_gear_does_not_stall_the_engine(nedc):
    """Below idle in gear the full-load map gives the idle torque (120 N·m), but the
    engine can give only that minus its drag: a clutch set to the demanded 120 N·m
    pulled it down to 238 rpm and stalled it. The launch clutch takes at most 90 % of
    the engine's net torque, so the governor holds the idle speed."""
    t = np.array([0.0, 1.0, 4.0, 6.0])
    v = np.array([0.0, 0.0, 20.0, 20.0]) / 3.6
    cycle = DriveCycle(t=t, v=v, gear=np.array([0, 3, 3, 3]), name="third-gear launch")
    scenario = dataclasses.replace(
        nedc,
        drive=CycleDrive(cycle=cycle, gear_choice="prescribed"),
        solver=dataclasses.replace(nedc.solver, duration=5.0),
        output=dataclasses.replace(nedc.output, store_rate=1000.0),
    )
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", CycleFollowingWarning)
        result = DrivelineSimulation(scenario, TABLE).run(progress=False)
    assert result.status == "success", result.message
    ds = result.ds
    after = ds.t.values > 1.0
    assert ds.engine_speed.values[after].min() >= 0.99 * nedc.engine.idle_speed
    assert ds.vehicle_speed.values[-1] > 2.0  # the van moves off in 3rd


def test_seed003_acceleration_map_shows_mesh_order_engine_order_and_sidebands():
    """Seed 003 Fig. 7: the DTE of the 2nd-gear acceleration carries the mesh frequency,
    the 2nd engine order and the sidebands fm +- fe, all 20 dB above the background."""
    from drivetrain import analysis

    nedc = load_scenario("nedc")
    scenario = load_scenario("seed003_acceleration")
    scenario = dataclasses.replace(
        scenario,
        model=nedc.model,
        solver=dataclasses.replace(nedc.solver, duration=6.0),
        output=dataclasses.replace(scenario.output, store_rate=10_000.0),
    )
    result = DrivelineSimulation(scenario, TABLE).run(progress=False)
    ds = result.ds.sel(t=slice(3.5, 6.0))  # clutch closed: the engine turns with the pinion
    t = ds.t.values
    fs = analysis.sampling_rate(t)
    dte = analysis.remove_trend(ds.dte.values, "highpass", fs=fs, cutoff=10.0)
    tf = analysis.stft_map(dte, fs, 4096, overlap=0.75)
    tracks = analysis.characteristic_frequencies(ds)
    for column in range(tf.time.size):
        amplitude = tf.amplitude[:, column]
        background = np.median(amplitude)
        sample = np.searchsorted(t, t[0] + tf.time[column])
        for name in ("fm", "fe", "fm-fe", "fm+fe"):
            row = np.argmin(np.abs(tf.frequency - tracks[name][sample]))
            peak = amplitude[max(row - 1, 0) : row + 2].max()
            assert peak > 10.0 * background, (name, t[0] + tf.time[column])  # 20 dB
