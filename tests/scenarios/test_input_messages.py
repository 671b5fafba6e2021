"""Bad scenario, vehicle and cycle files: each message names the file, key, value and range."""

import re

import pytest

from scenarios import (
    CycleDrive,
    Scenario,
    SpecError,
    TorsionalModelSpec,
    apply_vehicle_file,
    load_scenario,
    read_cycle_csv,
)
from scenarios.errors import unknown_name_error
from scenarios.scenario import DrivelineModelSpec
from scenarios.units import kmh_to_mps, um_to_m

# 15 s cycle, 5-speed gearbox of the default van; gear 9 from t = 1 s
CYCLE_15S = "t_s,v_kmh\n0,0\n5,10\n15,0\n"


def _write(path, text):
    path.write_text(text)
    return path


def _error(load, *args) -> str:
    with pytest.raises(SpecError) as info:
        load(*args)
    return str(info.value)


# ------------------------------------------------------------------ non-finite numbers


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        (
            "[vehicle]\nmass_kg = inf\n",
            "[vehicle]: mass_kg = inf: must be a finite number; allowed: > 0 kg",
        ),
        (
            "[output]\nstore_rate_hz = inf\n",
            "[output]: store_rate_hz = inf: must be a finite number; allowed: > 0 Hz",
        ),
        (
            "[solver]\nstep_s = -inf\n",
            "[solver]: step_s = -inf: must be a finite number; allowed: > 0 s and <= 0.01 s",
        ),
        (
            "[engine.ripple]\norders = [2.0]\namplitudes = [inf]\nphases_deg = [0.0]\n",
            "[engine.ripple]: amplitudes = [inf]: has a value not finite; allowed: >= 0",
        ),
        # f1 has no bounds: infinity is still refused
        (
            "[vehicle.rolling_resistance]\nmodel = 'coastdown'\nf1_N_per_mps = -inf\n",
            "[vehicle.rolling_resistance]: f1_N_per_mps = -inf: must be a finite number",
        ),
    ],
)
def test_infinite_values_are_rejected_at_load_naming_file_key_and_range(tmp_path, text, expected):
    path = _write(tmp_path / "inf.toml", text)
    assert _error(load_scenario, path) == f"{path} {expected}"


# ---------------------------------------------------------------------------- solver


def test_fewer_than_20_steps_per_mesh_period_are_rejected(tmp_path):
    path = _write(tmp_path / "s.toml", "[solver]\nmin_steps_per_mesh_period = 19\n")
    assert _error(load_scenario, path) == (
        f"{path} [solver]: min_steps_per_mesh_period = 19: out of range; allowed: >= 20"
    )
    path.write_text("[solver]\nmin_steps_per_mesh_period = 20\n")
    assert load_scenario(path).solver.min_steps_per_mesh_period == 20


# ------------------------------------------------------------------ full-rate windows


def test_full_rate_window_past_the_cycle_end_names_the_cycle_duration(tmp_path):
    _write(tmp_path / "c.csv", CYCLE_15S)
    drive = "[drive]\ntype = 'cycle'\ncycle = 'c.csv'\ngear_choice = 'schedule'\n"
    path = _write(tmp_path / "s.toml", drive + "[output]\nfull_rate_windows_s = [[10, 20]]\n")
    assert _error(load_scenario, path) == (
        f"{path} [output]: full_rate_windows_s = [[10.0, 20.0]]: a window ends after the run "
        "(cycle 'c' lasts 15 s); allowed: windows within [0, 15] s"
    )
    path.write_text(drive + "[output]\nfull_rate_windows_s = [[10, 15]]\n")
    assert load_scenario(path).output.full_rate_windows == ((10.0, 15.0),)


def test_full_rate_window_past_a_shorter_solver_duration_names_duration_s(tmp_path):
    text = "[solver]\nduration_s = 2\n[output]\nfull_rate_windows_s = [[1, 1.5], [1.9, 2.5]]\n"
    path = _write(tmp_path / "s.toml", text)
    message = _error(load_scenario, path)
    assert message.startswith(f"{path} [output]: full_rate_windows_s = [[1.0, 1.5], [1.9, 2.5]]")
    assert message.endswith("([solver] duration_s = 2); allowed: windows within [0, 2] s")


def test_full_rate_window_past_the_manoeuvre_names_max_duration(tmp_path):
    # the default manoeuvre stops after max_duration_s = 300
    path = _write(tmp_path / "s.toml", "[output]\nfull_rate_windows_s = [[299, 301]]\n")
    assert "([drive] max_duration_s = 300); allowed: windows within [0, 300] s" in _error(
        load_scenario, path
    )


# --------------------------------------------------------------- prescribed gears


def test_prescribed_gear_beyond_the_gearbox_names_the_csv_file_and_its_gear_column(tmp_path):
    cycle = _write(tmp_path / "gear9.csv", "t_s,v_kmh,gear\n0,0,0\n1,3,9\n2,5,9\n")
    scenario = _write(
        tmp_path / "s.toml", "[drive]\ntype = 'cycle'\ncycle = 'gear9.csv'\n[model]\n"
    )
    expected = (
        f"{cycle}: gear = 9: cycle 'gear9' prescribes gear 9 at t = 1 s, beyond the gearbox; "
        "allowed: 1 to 5, or 0 (neutral); remove the gear column, or shift by engine speed: "
        "[drive] gear_choice = 'schedule'"
    )
    assert _error(load_scenario, scenario) == expected
    # a CSV driven without a scenario file (drivetrain run FILE.csv) gets the same message
    drive = CycleDrive(cycle=read_cycle_csv(cycle), gear_choice="prescribed")
    assert _error(lambda: Scenario(drive=drive)) == expected


# --------------------------------------------------------------------- speed columns


@pytest.mark.parametrize(
    ("column", "speeds_mps"),
    [("v_m/s", [0.0, 3.0]), ("v_km/h", [0.0, kmh_to_mps(3.0)]), ("V_MPS", [0.0, 3.0])],
)
def test_speed_column_units_spelled_with_a_slash_are_read(tmp_path, column, speeds_mps):
    cycle = read_cycle_csv(_write(tmp_path / "c.csv", f"t_s,{column}\n0,0\n1,3\n"))
    assert cycle.v.tolist() == pytest.approx(speeds_mps)


def test_speed_column_with_an_unknown_unit_lists_the_accepted_columns(tmp_path):
    path = _write(tmp_path / "c.csv", "# trace\nt_s,v_fps\n0,0\n1,3\n")
    assert _error(read_cycle_csv, path) == (
        f"{path}:2: 't_s,v_fps': speed column 'v_fps' has an unknown name or unit; "
        "allowed: v_kmh, v_mph, v_mps, v_km/h, v_mi/h, v_m/s"
    )


# ---------------------------------------------------------------------- vehicle files


@pytest.fixture
def driveline_scenario(tmp_path):
    """A driveline scenario whose model keys differ from every default."""
    text = (
        "[model]\nkind = 'driveline'\ngear_inertia_kgm2 = 0.04\nbacklash_half_um = 80\n"
        "synchroniser_damping_Nms_per_rad = 7.0\n[model.clutch]\ncapacity_Nm = 500\n"
    )
    return load_scenario(_write(tmp_path / "base.toml", text))


def test_vehicle_file_switching_the_model_kind_takes_that_kinds_defaults(
    tmp_path, driveline_scenario
):
    vehicle = _write(tmp_path / "v.toml", "[model]\nkind = 'torsional'\nbacklash_half_um = 40\n")
    model = apply_vehicle_file(driveline_scenario, vehicle).model
    # the torsional defaults (seed 003 table 1), not the driveline's 0.04 ring-gear inertia
    assert model == TorsionalModelSpec(backlash_half=um_to_m(40.0))
    assert model.gear_inertia == 5.81e-2


def test_vehicle_file_of_the_same_kind_keeps_the_keys_it_omits(tmp_path, driveline_scenario):
    vehicle = _write(tmp_path / "v.toml", "[model]\nbacklash_half_um = 40\n")
    model = apply_vehicle_file(driveline_scenario, vehicle).model
    assert isinstance(model, DrivelineModelSpec)
    assert model.backlash_half == pytest.approx(um_to_m(40.0))
    assert (model.gear_inertia, model.synchroniser_damping) == (0.04, 7.0)
    assert model.clutch.capacity == 500.0


def test_vehicle_file_errors_name_the_vehicle_file(tmp_path, driveline_scenario):
    vehicle = _write(tmp_path / "v.toml", "[vehicle]\nmass_kg = inf\n")
    assert _error(apply_vehicle_file, driveline_scenario, vehicle) == (
        f"{vehicle} [vehicle]: mass_kg = inf: must be a finite number; allowed: > 0 kg"
    )
    vehicle.write_text("[model]\nkind = 'torsional'\nsynchroniser_damping_Nms_per_rad = 3\n")
    message = _error(apply_vehicle_file, driveline_scenario, vehicle)
    assert message.startswith(
        f"{vehicle} [model]: unknown key 'synchroniser_damping_Nms_per_rad'; allowed: "
    )
    vehicle.write_text("[vehicles]\nmass_kg = 1500\n")
    assert _error(apply_vehicle_file, driveline_scenario, vehicle) == (
        f"{vehicle}: unknown vehicle table 'vehicles'; allowed: driver, engine, gearbox, "
        "model, vehicle; did you mean 'vehicle'?"
    )


def test_scenario_tells_which_file_set_each_table(tmp_path, driveline_scenario):
    vehicle = _write(tmp_path / "v.toml", "[model.mesh_friction]\nlubricant = 'sae75w90'\n")
    scenario = apply_vehicle_file(driveline_scenario, vehicle)
    base = tmp_path / "base.toml"
    assert scenario.file_of("model.mesh_friction") == vehicle
    assert scenario.file_of("model") == base  # the vehicle file set only the sub-table
    assert scenario.file_of("model.clutch") == base
    assert scenario.file_of("gearset") == base


# ------------------------------------------------------------------- unknown names


def test_unknown_name_error_adds_advice_after_the_closest_name():
    error = unknown_name_error(
        "mesh table",
        "seed002_8x4",
        ["seed002_8x41", "mohammadpour2014_13x36"],
        file="s.toml",
        key="gearset",
        hint="`drivetrain tables` computes one",
    )
    assert re.fullmatch(
        r"s\.toml: gearset = 'seed002_8x4': unknown mesh table; allowed: "
        r"mohammadpour2014_13x36, seed002_8x41; did you mean 'seed002_8x41'\?; "
        r"`drivetrain tables` computes one",
        str(error),
    )
