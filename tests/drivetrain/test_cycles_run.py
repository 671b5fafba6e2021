"""Drive cycles end to end through ``drivetrain run``: NEDC tracking, R83 gears, energy
balance and the quasi-static cross-check; a user CSV with a vehicle file; a crash or a
Ctrl-C, then ``--resume``.

The complete NEDC and WLTC 3b runs are in ``benchmarks/bench_cycle.py`` (minutes each);
here the first minute of the NEDC (two launches, a stop, the 1->2 gear change) and short
user cycles keep the suite fast.
"""

import json
import os
import signal

import numpy as np
import pytest

from drivetrain.cli import main
from drivetrain.driveline import DrivelineController, DrivelineModel
from drivetrain.result import Result
from scenarios import load_scenario

SUMMARY_KEYS = {
    "cycle_energy_wheel_J",
    "axle_loss_J",
    "mesh_efficiency_mean",
    "speed_tracking_error_max_kmh",
    "energy_balance_residual",
    "phases",
    "modes",
    "quasi_static",
}


@pytest.fixture(scope="module")
def nedc_minute(tmp_path_factory):
    out = tmp_path_factory.mktemp("nedc")
    code = main(["run", "nedc", "--duration", "60", "--out", str(out), "--quiet", "--no-plots"])
    return code, out, Result.load(out / "result.nc"), json.loads((out / "summary.json").read_text())


def test_nedc_first_minute_stays_within_the_r83_speed_tolerance(nedc_minute):
    code, _, result, summary = nedc_minute
    assert code == 0 and result.status == "success"
    assert SUMMARY_KEYS <= set(summary)
    assert summary["speed_tracking_error_max_kmh"] < 2.0  # UNECE R83: +-2 km/h


def test_nedc_gears_follow_the_r83_schedule(nedc_minute):
    _, _, result, _ = nedc_minute
    ds = result.ds
    t = ds.t.values
    prescribed = load_scenario("nedc").drive.cycle.gear_at(t)
    # a change takes effect once the clutch has opened (0.1 s) and the gear synchronised
    settled = np.ones(t.size, dtype=bool)
    for change in np.flatnonzero(np.diff(prescribed)):
        settled &= ~((t > t[change]) & (t < t[change] + 0.25))
    assert np.array_equal(ds.gear.values[settled], prescribed[settled])


def test_nedc_energy_balance_closes_and_matches_the_quasi_static_path(nedc_minute):
    _, _, result, summary = nedc_minute
    assert abs(summary["energy_balance_residual"]) < 0.01
    quasi_static = summary["quasi_static"]
    assert abs(quasi_static["wheel_energy_difference"]) < 0.02
    # the dynamic van coasts through the R83 gear change and makes the speed up at a
    # higher torque, where the mesh loss fraction is higher; over this launch-heavy minute
    # that costs a few per cent of axle loss (the complete cycle: bench_cycle.py, < 2 %)
    assert abs(quasi_static["axle_loss_difference"]) < 0.05
    # every term of the balance is there: clutch slip at the launches, brakes at the stop
    attrs = result.ds.attrs
    for term in ("clutch_work", "brake_work", "friction_work", "gearbox_work", "tyre_work"):
        assert attrs[f"energy_{term}_J"] > 0.0


def _user_cycle(folder):
    path = folder / "my_cycle.csv"
    rows = ["t_s,v_kmh", "0,0", "2,0", "8,20", "12,20", "16,0", "18,0"]
    path.write_text("\n".join(rows) + "\n")
    return path


#: Simulated time of the stop-and-resume runs [s]: the standstill, the launch and a cruise
#: (the cycle scenario's chunks are 1 s, its checkpoint blocks 10 s).
RESUMED_DURATION = "12"


@pytest.fixture(scope="module")
def straight_run(tmp_path_factory):
    """The user cycle's first 12 s run without a stop: the reference of the resumed runs."""
    folder = tmp_path_factory.mktemp("straight")
    cycle = _user_cycle(folder)
    args = ["run", str(cycle), "--duration", RESUMED_DURATION, "--out", str(folder / "out")]
    assert main([*args, "--quiet", "--no-plots"]) == 0
    return cycle, Result.load(folder / "out" / "result.nc").ds


def _assert_continues_the_straight_run(out, straight):
    """A resumed run: final summary and no checkpoint left, a uniform record equal to the
    run without a stop (the fixed-step integration is deterministic)."""
    assert json.loads((out / "summary.json").read_text())["status"] == "success"
    assert not (out / "result.parts").exists()
    resumed = Result.load(out / "result.nc").ds
    t = resumed.t.values
    np.testing.assert_allclose(np.diff(t), 1.0 / resumed.attrs["store_rate_Hz"], rtol=1e-9)
    assert t[-1] == pytest.approx(float(RESUMED_DURATION))
    assert resumed.attrs["steps"] == straight.attrs["steps"]
    for name in straight.data_vars:
        np.testing.assert_allclose(
            resumed[name].values, straight[name].values, rtol=1e-12, atol=0.0, err_msg=name
        )


def test_user_cycle_csv_with_a_vehicle_file_writes_result_summary_and_plots(tmp_path):
    cycle = _user_cycle(tmp_path)
    vehicle = tmp_path / "van.toml"
    vehicle.write_text("[vehicle]\nmass_kg = 1600.0\n\n[model.clutch]\ncapacity_Nm = 400.0\n")
    out = tmp_path / "out"
    assert main(["run", str(cycle), "--vehicle", str(vehicle), "--out", str(out), "--quiet"]) == 0
    for name in ("result.nc", "summary.json", "time_frequency.png", "nvh_efficiency.png"):
        assert (out / name).stat().st_size > 1000, name
    assert not (out / "result.parts").exists()  # the checkpoint is removed after success
    ds = Result.load(out / "result.nc").ds
    assert "mass_kg = 1600.0" in ds.attrs["scenario_toml"]
    assert "capacity_Nm = 400.0" in ds.attrs["scenario_toml"]
    summary = json.loads((out / "summary.json").read_text())
    assert SUMMARY_KEYS <= set(summary)
    for mode in ("acceleration", "cruise", "deceleration"):
        assert summary["modes"][mode]["dte_rms_m"] > 0.0
    assert 0.95 < summary["modes"]["acceleration"]["mesh_efficiency"] < 1.0
    assert abs(summary["quasi_static"]["wheel_energy_difference"]) < 0.02


def test_vehicle_file_with_an_unknown_table_is_rejected_naming_the_file(tmp_path, capsys):
    vehicle = tmp_path / "bad.toml"
    vehicle.write_text("[vehicel]\nmass_kg = 1600.0\n")
    assert main(["run", str(_user_cycle(tmp_path)), "--vehicle", str(vehicle), "--quiet"]) == 2
    assert "bad.toml" in capsys.readouterr().err


def test_crashed_run_keeps_its_samples_and_resumes(straight_run, tmp_path, monkeypatch, capsys):
    cycle, straight = straight_run
    out = tmp_path / "out"
    run = ["run", str(cycle), "--duration", RESUMED_DURATION, "--out", str(out), "--quiet"]
    advance = DrivelineModel.advance

    def crash_after_ten_seconds(self, duration, store_period=None):
        if self.time >= 10.0 - 1e-9:
            raise RuntimeError("simulated crash")
        return advance(self, duration, store_period)

    monkeypatch.setattr(DrivelineModel, "advance", crash_after_ten_seconds)
    assert main([*run, "--no-plots"]) == 1
    # the hint repeats the run's inputs: resuming without --duration would run the cycle on
    hint = capsys.readouterr().err
    assert f"--out {out} --duration {RESUMED_DURATION} --no-plots --resume" in hint
    partial = Result.load(out / "result.nc")
    assert partial.status == "failed" and "simulated crash" in partial.message
    assert partial.ds.t.values[-1] == pytest.approx(10.0)
    monkeypatch.setattr(DrivelineModel, "advance", advance)
    # a shorter --duration than the checkpoint already holds is refused, nothing is lost
    shorter = ["run", str(cycle), "--duration", "5", "--out", str(out), "--quiet"]
    with pytest.raises(SystemExit, match=r"already runs to t = 10.0 s, beyond --duration 5 s"):
        main([*shorter, "--no-plots", "--resume"])
    assert (out / "result.parts").exists()
    assert main([*run, "--no-plots", "--resume"]) == 0
    _assert_continues_the_straight_run(out, straight)


def test_ctrl_c_mid_chunk_then_resume_equals_the_run_without_a_stop(
    straight_run, tmp_path, monkeypatch
):
    cycle, straight = straight_run
    out = tmp_path / "out"
    run = ["run", str(cycle), "--duration", RESUMED_DURATION, "--out", str(out), "--quiet"]
    control = DrivelineController.__call__
    sent = []

    def ctrl_c_at_9_3_s(self, t, state):
        if t >= 9.3 and not sent:
            sent.append(t)
            os.kill(os.getpid(), signal.SIGINT)
        return control(self, t, state)

    monkeypatch.setattr(DrivelineController, "__call__", ctrl_c_at_9_3_s)
    assert main([*run, "--no-plots"]) == 1
    partial = Result.load(out / "result.nc")
    assert partial.status == "interrupted" and "SIGINT" in partial.message
    # stopped at the next controller update, inside the chunk from 9 to 10 s
    assert 9.3 < partial.ds.t.values[-1] < 10.0
    assert json.loads((out / "summary.json").read_text())["status"] == "interrupted"
    assert (out / "result.parts").exists()
    monkeypatch.setattr(DrivelineController, "__call__", control)
    assert main([*run, "--no-plots", "--resume"]) == 0
    _assert_continues_the_straight_run(out, straight)
