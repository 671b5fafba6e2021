"""Tests of drivetrain.cycle_analysis on synthetic driveline results built segment by segment.

Each segment of the synthetic NEDC-timed run has a known driving mode, a
dynamic DTE and mesh acceleration of known amplitude (sinusoids above the
20 Hz high-pass, over a slow quasi-static DTE the high-pass must remove) and a
known friction loss per pinion input, so RMS values, efficiencies and
energies of every part follow analytically.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import matplotlib
import numpy as np
import pytest
import xarray as xr

from drivetrain import cycle_analysis as ca
from drivetrain.analysis import AnalysisInputError
from drivetrain.result import Result
from scenarios import load_scenario
from scenarios.units import kmh_to_mps

matplotlib.use("Agg")

FS = 200.0  # sampling rate of the synthetic results [Hz]
DTE_HZ = 60.0  # frequency of the dynamic DTE [Hz], well above the 20 Hz high-pass
ACCELERATION_HZ = 70.0  # frequency of the mesh acceleration [Hz]
PINION_SPEED = 100.0  # pinion speed while moving [rad/s]
URBAN = kmh_to_mps(50.0)  # the ECE-15's top cruise, exactly at the low-speed limit
HIGH = kmh_to_mps(90.0)


class Segment(NamedTuple):
    """A piece of the synthetic run: linear target speed, constant everything else."""

    start: float  # [s]
    end: float  # [s]
    v0: float  # target speed at start [m/s]
    v1: float  # ... at end [m/s]
    clutch: float  # transmitted fraction [-]
    dte: float  # dynamic DTE amplitude [m]
    acceleration: float  # mesh acceleration amplitude [m/s²]
    torque: float  # pinion torque [N·m]
    loss: float  # friction power per |pinion input power| [-]


# The synthetic NEDC-timed run (UDC 0–780 s, EUDC 780–1180 s) and the parts
# each segment belongs to (besides "cycle" for all moving segments).
CYCLE = {
    "idle_1": (Segment(0, 100, 0, 0, 1, 0, 0, 0, 0), ()),
    "launch_urban": (
        Segment(100, 110, 0, URBAN, 1, 4e-6, 40, 200, 0.02),
        ("urban", "acceleration"),
    ),
    "cruise_urban_1": (
        Segment(110, 400, URBAN, URBAN, 1, 1e-6, 10, 50, 0.01),
        ("urban", "low_speed_cruise"),
    ),
    "gear_change": (Segment(400, 410, URBAN, URBAN, 0, 6e-6, 60, 0, 0), ("urban", "declutched")),
    "cruise_urban_2": (
        Segment(410, 700, URBAN, URBAN, 1, 1e-6, 10, 50, 0.01),
        ("urban", "low_speed_cruise"),
    ),
    "stop_urban": (Segment(700, 710, URBAN, 0, 1, 3e-6, 30, -50, 0.02), ("urban", "deceleration")),
    "idle_2": (Segment(710, 790, 0, 0, 1, 0, 0, 0, 0), ()),
    "launch_extra_urban": (
        Segment(790, 800, 0, HIGH, 1, 4e-6, 40, 200, 0.02),
        ("extra_urban", "acceleration"),
    ),
    "cruise_extra_urban": (
        Segment(800, 1100, HIGH, HIGH, 1, 2e-6, 20, 100, 0.015),
        ("extra_urban", "high_speed_cruise"),
    ),
    "stop_extra_urban": (
        Segment(1100, 1110, HIGH, 0, 1, 3e-6, 30, -50, 0.02),
        ("extra_urban", "deceleration"),
    ),
    "idle_3": (Segment(1110, 1180, 0, 0, 1, 0, 0, 0, 0), ()),
}
# The seed 003 manoeuvre, accelerating throughout, with one gear change.
MANOEUVRE = {
    "second": (Segment(0, 4, 2.2, 10.2, 1, 2e-6, 20, 200, 0.02), ("acceleration",)),
    "shift": (Segment(4, 4.5, 10.2, 11.2, 0, 10e-6, 100, 0, 0), ("declutched",)),
    "third": (Segment(4.5, 10, 11.2, 22.2, 1, 1.5e-6, 30, 150, 0.015), ("acceleration",)),
}


def synthetic_result(segments, scenario: str, fs: float = FS) -> xr.Dataset:
    """A driveline-like result of the segments, with the scenario's TOML in its attributes."""
    pieces = [segment for segment, _ in segments.values()]
    end = pieces[-1].end
    t = np.arange(round(end * fs) + 1) / fs
    index = np.clip(np.searchsorted([s.start for s in pieces], t, side="right") - 1, 0, None)

    def per_sample(field):
        return np.array([getattr(s, field) for s in pieces])[index]

    start, stop = per_sample("start"), per_sample("end")
    v0, v1 = per_sample("v0"), per_sample("v1")
    speed = v0 + (v1 - v0) * (t - start) / (stop - start)
    moving = (v0 > 0) | (v1 > 0)
    pinion_speed = np.where(moving, PINION_SPEED, 0.0)
    torque = per_sample("torque")
    power = torque * pinion_speed
    friction = per_sample("loss") * np.abs(power)
    quasi_static = 50e-6 + 10e-6 * np.sin(2 * np.pi * 0.2 * t)  # removed by the high-pass
    channels = {
        "target_speed": speed,
        "vehicle_speed": speed,
        "clutch": per_sample("clutch"),
        "gear": np.where(per_sample("clutch") > 0, 2, 0),
        "dte": quasi_static + per_sample("dte") * np.sin(2 * np.pi * DTE_HZ * t),
        "mesh_acceleration": per_sample("acceleration") * np.sin(2 * np.pi * ACCELERATION_HZ * t),
        "mesh_force": 1e8 * quasi_static,
        "mesh_approach": np.full(t.size, 1e-6),
        "pinion_torque": torque,
        "pinion_speed": pinion_speed,
        "friction_power": friction,
        "friction_work": np.cumsum(friction) / fs,  # each sample carries its interval's work
        "wheel_work": np.cumsum(np.clip(0.97 * power, 0.0, None)) / fs,
    }
    attrs = {
        "scenario": scenario,
        "scenario_toml": load_scenario(scenario).to_toml(),
        "status": "success",
        "store_rate_Hz": fs,
    }
    return xr.Dataset(
        {name: ("t", values) for name, values in channels.items()},
        coords={"t": t},
        attrs=attrs,
    )


def expected(segments, part: str) -> dict:
    """Analytic figures of a part: duration, RMS of the sinusoids, efficiency, energies."""
    chosen = [
        s for s, parts in segments.values() if part in parts or part in ("cycle", "manoeuvre")
    ]
    chosen = [s for s in chosen if s.v0 > 0 or s.v1 > 0]  # standstill is never part of a part
    duration = sum(s.end - s.start for s in chosen)

    def rms(field):
        return math.sqrt(
            sum(getattr(s, field) ** 2 / 2 * (s.end - s.start) for s in chosen) / duration
        )

    def input_energy(s):
        return s.torque * PINION_SPEED * (s.end - s.start)

    drive = [s for s in chosen if s.torque > 0]
    energy_in = sum(input_energy(s) for s in drive)
    return {
        "duration_s": duration,
        "dte_rms_m": rms("dte"),
        "mesh_acceleration_rms_mps2": rms("acceleration"),
        "mesh_efficiency": 1 - sum(s.loss * input_energy(s) for s in drive) / energy_in
        if energy_in
        else None,
        "axle_loss_J": sum(s.loss * abs(input_energy(s)) for s in chosen),
        "cycle_energy_wheel_J": 0.97 * energy_in,
    }


@pytest.fixture(scope="module")
def cycle_ds():
    return synthetic_result(CYCLE, "nedc")


@pytest.fixture(scope="module")
def manoeuvre_ds():
    return synthetic_result(MANOEUVRE, "seed003_acceleration")


@pytest.fixture(scope="module")
def parts(cycle_ds, manoeuvre_ds):
    return ca.driving_parts({"nedc": cycle_ds, "seed003": manoeuvre_ds})


def assert_figures(figures: dict, reference: dict):
    # one sample at each segment boundary may fall on either side: 1/200 s of 10 s or more
    assert figures["duration_s"] == pytest.approx(reference["duration_s"], rel=2e-3)
    assert figures["dte_rms_m"] == pytest.approx(reference["dte_rms_m"], rel=1e-2)
    assert figures["mesh_acceleration_rms_mps2"] == pytest.approx(
        reference["mesh_acceleration_rms_mps2"], rel=1e-2
    )
    assert figures["mesh_efficiency"] == pytest.approx(reference["mesh_efficiency"], abs=2e-5)
    assert figures["axle_loss_J"] == pytest.approx(reference["axle_loss_J"], rel=2e-3)
    assert figures["cycle_energy_wheel_J"] == pytest.approx(
        reference["cycle_energy_wheel_J"], rel=2e-3
    )


def test_driving_modes_of_a_known_trace():
    speed = np.array([0.0, 0.0, 5.0, 5.0, 5.0, 5.0, 0.05])
    acceleration = np.array([0.0, 1.0, 0.5, 0.05, -0.5, 0.0, -0.05])
    clutch = np.array([1.0, 1.0, 1.0, 1.0, 1.0, 0.0, 1.0])
    modes = ca.driving_modes(speed, acceleration, clutch)
    # a launch from rest accelerates; the clutch-open sample is declutched, not cruise
    assert list(modes) == [
        "standstill",
        "acceleration",
        "acceleration",
        "cruise",
        "deceleration",
        "declutched",
        "standstill",
    ]


def test_decimated_keeps_the_store_grid_and_thins_to_a_coarser_rate():
    store = np.arange(0, 201) / 100.0  # 100 Hz for 2 s ...
    window = 1.0 + np.arange(1, 100) / 1000.0  # ... and a 1 kHz window within 1–1.1 s
    t = np.sort(
        np.concatenate([store, window[np.abs(window * 100 - np.round(window * 100)) > 1e-6]])
    )
    ds = xr.Dataset({"x": ("t", t)}, coords={"t": t}, attrs={"store_rate_Hz": 100.0})
    np.testing.assert_allclose(ca.decimated(ds)["t"].values, store, atol=1e-12)
    np.testing.assert_allclose(ca.decimated(ds, 25.0)["t"].values, store[::4], atol=1e-12)


def test_part_figures_of_an_empty_mask_are_none(cycle_ds):
    figures = ca.part_figures(cycle_ds, np.zeros(cycle_ds.sizes["t"], dtype=bool))
    assert set(figures) >= {"dte_rms_m", "mesh_efficiency", "axle_loss_J"}
    assert all(value is None for value in figures.values())


@pytest.mark.parametrize(
    "part",
    [
        "urban",
        "extra_urban",
        "low_speed_cruise",
        "high_speed_cruise",
        "acceleration",
        "deceleration",
        "declutched",
        "cycle",
    ],
)
def test_driving_parts_of_a_cycle_match_the_analytic_figures(parts, part):
    assert_figures(parts["nedc"][part], expected(CYCLE, part))


def test_driving_parts_name_the_cycle_phases_and_follow_the_part_order(parts):
    assert parts["nedc"]["urban"]["phase"] == "udc"
    assert parts["nedc"]["extra_urban"]["phase"] == "eudc"
    assert list(parts["nedc"]) == [p for p in ca.PARTS if p in parts["nedc"]]
    # the 50 km/h cruise is low-speed (urban), the 90 km/h one is not
    assert parts["nedc"]["low_speed_cruise"]["duration_s"] == pytest.approx(580, rel=2e-3)


@pytest.mark.parametrize("part", ["acceleration", "declutched", "manoeuvre"])
def test_driving_parts_of_a_manoeuvre_split_in_gear_and_gear_changes(parts, part):
    assert set(parts["seed003"]) == {"acceleration", "declutched", "manoeuvre"}
    assert_figures(parts["seed003"][part], expected(MANOEUVRE, part))


def test_driving_parts_sample_all_runs_at_the_lowest_store_rate(manoeuvre_ds):
    # a 50 Hz sine sampled at 100 Hz hits its zeros: at the common 100 Hz grid its RMS vanishes
    nyquist = manoeuvre_ds.assign(
        dte=("t", 1e-6 * np.sin(2 * np.pi * 50.0 * manoeuvre_ds["t"].values))
    )
    coarse = manoeuvre_ds.isel(t=slice(None, None, 2)).assign_attrs(store_rate_Hz=100.0)
    alone = ca.driving_parts({"m": nyquist})["m"]["manoeuvre"]["dte_rms_m"]
    together = ca.driving_parts({"m": nyquist, "coarse": coarse})["m"]["manoeuvre"]["dte_rms_m"]
    assert alone == pytest.approx(1e-6 / math.sqrt(2), rel=1e-2)
    assert together < 1e-9


def test_driving_parts_reject_a_result_without_driveline_channels(cycle_ds):
    with pytest.raises(AnalysisInputError, match="mesh_acceleration"):
        ca.driving_parts({"torsional": cycle_ds.drop_vars("mesh_acceleration")})


def finding_parts(declutched_dte=2e-6, decel_efficiency=0.5):
    """Hand-made part figures: urban least efficient, the manoeuvre the noisiest."""

    def figures(efficiency, dte, acceleration):
        return {
            "mesh_efficiency": efficiency,
            "dte_rms_m": dte,
            "mesh_acceleration_rms_mps2": acceleration,
        }

    return {
        "nedc": {
            "urban": figures(0.984, 1.5e-6, 12.0),
            "low_speed_cruise": figures(0.987, 1.0e-6, 4.0),
            "extra_urban": figures(0.985, 2.0e-6, 14.0),
            "acceleration": figures(0.986, 2.5e-6, 20.0),
            # the wheels drive the mesh here: its efficiency must not count
            "deceleration": figures(decel_efficiency, 1.8e-6, 13.0),
            "declutched": figures(None, declutched_dte, 25.0),
        },
        "seed003": {"manoeuvre": figures(0.988, 3.0e-6, 40.0)},
    }


def test_seed003_finding_holds_when_urban_is_least_efficient_and_the_manoeuvre_noisiest():
    finding = ca.seed003_finding(finding_parts())
    efficiency = finding["efficiency_lowest_in_low_speed_urban"]
    assert efficiency["holds"] is True
    assert (efficiency["within"]["part"], efficiency["elsewhere"]["part"]) == (
        "urban",
        "extra_urban",
    )
    assert "deceleration" not in [entry["part"] for entry in efficiency["ranking"]]
    assert efficiency["contrast_holds"] is True  # 98.4 % < the acceleration's 98.6 %
    for name in (
        "dte_rms_highest_in_accelerations",
        "mesh_acceleration_rms_highest_in_accelerations",
    ):
        assert finding[name]["holds"] is True
        assert finding[name]["within"]["run"] == "seed003"
    assert finding["efficiency_urban_below_extra_urban"]["holds"] is True
    assert finding["efficiency_urban_below_extra_urban"]["cycles"]["nedc"] == {
        "urban": 0.984,
        "extra_urban": 0.985,
        "holds": True,
    }


def test_seed003_finding_fails_when_gear_changes_are_noisier_than_the_accelerations():
    finding = ca.seed003_finding(finding_parts(declutched_dte=9e-6))
    dte = finding["dte_rms_highest_in_accelerations"]
    assert dte["holds"] is False
    assert dte["elsewhere"] == {"run": "nedc", "part": "declutched", "dte_rms_m": 9e-6}
    assert [entry["dte_rms_m"] for entry in dte["ranking"]] == sorted(
        (entry["dte_rms_m"] for entry in dte["ranking"]), reverse=True
    )
    # the seed's own contrast, transient acceleration against low-speed urban, still holds
    assert dte["contrast_holds"] is True
    assert dte["opposite"]["part"] == "urban"
    # and in gear, without the gear changes: the NEDC accelerations beat its other states
    assert dte["holds_in_gear"] is True
    assert dte["within_in_gear"] == {"run": "nedc", "part": "acceleration", "dte_rms_m": 2.5e-6}
    assert dte["elsewhere_in_gear"]["part"] == "deceleration"


def test_in_gear_verdict_ranks_only_the_single_state_parts():
    # the efficiency in gear: low-speed cruise (98.7 %) is not below the accelerations
    # (98.6 %), though the urban phase (98.4 %) is the least efficient part overall
    finding = ca.seed003_finding(finding_parts())
    efficiency = finding["efficiency_lowest_in_low_speed_urban"]
    assert efficiency["holds"] is True
    assert efficiency["holds_in_gear"] is False
    assert efficiency["within_in_gear"]["part"] == "low_speed_cruise"
    assert efficiency["elsewhere_in_gear"]["part"] == "acceleration"
    assert {e["part"] for e in efficiency["ranking"]} - set(ca.IN_GEAR_PARTS) >= {"urban"}


def test_seed003_finding_is_undecided_without_transient_parts():
    parts = finding_parts()
    del parts["seed003"]
    del parts["nedc"]["acceleration"]
    finding = ca.seed003_finding(parts)
    assert finding["dte_rms_highest_in_accelerations"]["holds"] is None
    assert finding["efficiency_lowest_in_low_speed_urban"]["contrast_holds"] is None


def test_plot_driving_parts_shows_every_part_and_marks_the_extremes(parts):
    finding = ca.seed003_finding(parts)
    figure = ca.plot_driving_parts(parts, finding)
    axes = figure.axes
    assert len(axes) == 3
    n_parts = sum(len(by_part) for by_part in parts.values())
    assert len(axes[0].get_yticklabels()) == n_parts
    # decelerations and declutched samples have no efficiency point
    n_drive = sum(p in ca.DRIVE_PARTS for by_part in parts.values() for p in by_part)
    assert len(axes[0].collections[0].get_offsets()) == n_drive
    scales = {"mesh_efficiency": (100.0, "{:.2f}"), "dte_rms_m": (1e6, "{:.2f}")}
    scales["mesh_acceleration_rms_mps2"] = (1.0, "{:.1f}")
    statements = list(finding.values())[:3]
    for ax, statement in zip(axes, statements, strict=True):
        bold = [text.get_text() for text in ax.texts if text.get_fontweight() == "bold"]
        scale, fmt = scales[statement["figure"]]
        first = statement["ranking"][0]
        assert bold == [fmt.format(scale * first[statement["figure"]])]
    matplotlib.pyplot.close(figure)


def test_cycle_summary_gives_the_phase_and_mode_figures(cycle_ds):
    summary = ca.cycle_summary(Result(cycle_ds))
    assert summary["mesh_efficiency_mean"] == pytest.approx(
        expected(CYCLE, "cycle")["mesh_efficiency"], abs=2e-5
    )
    assert set(summary["phases"]) == {"ece1", "ece2", "ece3", "ece4", "udc", "eudc"}
    # phases keep their standstill (the regulation's unit); the efficiency counts driving only
    assert summary["phases"]["eudc"]["duration_s"] == pytest.approx(400.0, rel=2e-3)
    assert summary["phases"]["eudc"]["mesh_efficiency"] == pytest.approx(
        expected(CYCLE, "extra_urban")["mesh_efficiency"], abs=2e-5
    )
    cruise = [CYCLE[name][0] for name in ("cruise_urban_1", "cruise_urban_2", "cruise_extra_urban")]
    duration = sum(s.end - s.start for s in cruise)
    dte = math.sqrt(sum(s.dte**2 / 2 * (s.end - s.start) for s in cruise) / duration)
    assert summary["modes"]["cruise"]["dte_rms_m"] == pytest.approx(dte, rel=1e-2)
    assert summary["modes"]["declutched"]["duration_s"] == pytest.approx(10.0, rel=2e-2)


def test_window_series_resolves_segment_efficiency_and_rms(cycle_ds):
    series = ca.window_series(cycle_ds, window_s=1.0)
    cruising = (series["t"] > 200) & (series["t"] < 300)
    np.testing.assert_allclose(series["mesh_efficiency"][cruising], 0.99, atol=1e-9)
    np.testing.assert_allclose(series["dte_rms"][cruising], 1e-6 / math.sqrt(2), rtol=2e-2)
    idle = series["t"] < 90
    assert np.isnan(series["mesh_efficiency"][idle]).all()
    assert np.all(series["dte_rms"][idle] < 1e-8)


def test_plot_nvh_efficiency_draws_the_phase_efficiencies_of_the_summary(cycle_ds):
    result = Result(cycle_ds)
    summary = ca.cycle_summary(result)
    figure = ca.plot_nvh_efficiency(result, summary)
    (ax,) = [ax for ax in figure.axes if ax.get_xlabel() == "mesh efficiency by phase [%]"]
    widths = [patch.get_width() for patch in ax.patches]
    values = [100 * summary["phases"][name]["mesh_efficiency"] for name in summary["phases"]]
    np.testing.assert_allclose(widths, values)
    matplotlib.pyplot.close(figure)


class FixedQuasiStatic:
    """A backward-facing result with given energies (the interface cycle_summary reads)."""

    def __init__(self, wheel_J, loss_J):
        self.wheel_J, self.loss_J = wheel_J, loss_J

    def wheel_energy(self, end):
        return self.wheel_J

    def axle_loss(self, end):
        return self.loss_J

    def mesh_efficiency(self, end):
        return None


def test_quasi_static_differences_are_relative_and_undefined_against_a_zero_reference(cycle_ds):
    result = Result(cycle_ds)
    dynamic = ca.cycle_summary(result)
    loss = 0.5 * dynamic["axle_loss_J"]  # the dynamic loss is twice this: difference +100 %
    summary = ca.cycle_summary(result, FixedQuasiStatic(0.0, loss))
    assert summary["quasi_static"]["wheel_energy_difference"] is None
    assert summary["quasi_static"]["axle_loss_difference"] == pytest.approx(1.0, rel=1e-12)
