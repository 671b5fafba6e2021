"""Bad gear-set and misalignment input: errors name the file, key, value and limit."""

import dataclasses
import math
import re

import numpy as np
import pytest

from contact.design import design_blank
from contact.errors import SpecError
from contact.gearsets import load_gearset, preset_path
from contact.machine import gear_settings_from_blank
from contact.misalignment import Misalignment, MisalignmentError, read_misalignment_table
from drivetrain.cli import main

_ROWS = "delta_p_um = [1.0, 2.0]\ndelta_w_um = [1.0, 2.0]\ndelta_y_um = [1.0, 2.0]\n"
_ROWS += "delta_sigma_urad = [1.0, 2.0]\n"


def _number_after(text, message):
    return float(re.search(re.escape(text) + r" ?(-?[\d.]+)", message).group(1))


def _write(path, text, *, bom=False):
    path.write_bytes(("\ufeff" if bom else "").encode() + text.encode())
    return path


# --------------------------------------------------------------------------- gear slot


def _van_gear_drive_settings(**change):
    gearset = load_gearset("mohammadpour2014_13x36")
    blank = dataclasses.replace(gearset.blank, **change)
    return gear_settings_from_blank(design_blank(blank), blank, gearset.cutter, "drive")


def test_closed_gear_slot_names_the_pressure_angles_and_limits_that_open_it():
    steep = math.radians(45.0)
    with pytest.raises(SpecError) as err:
        _van_gear_drive_settings(drive_pressure_angle=steep)
    message = str(err.value)
    assert message.startswith(
        "drive_pressure_angle_deg = 45, coast_pressure_angle_deg = 22.5: the gear slot closes"
    )
    # each stated limit is where the point width changes sign, the other inputs held
    angle = _number_after("allowed: drive_pressure_angle_deg <", message)
    _van_gear_drive_settings(drive_pressure_angle=math.radians(angle - 0.02))
    with pytest.raises(SpecError, match="slot closes"):
        _van_gear_drive_settings(drive_pressure_angle=math.radians(angle + 0.02))
    dedendum = _number_after("dedendum_factor <", message)
    _van_gear_drive_settings(drive_pressure_angle=steep, dedendum_factor=dedendum - 0.002)
    with pytest.raises(SpecError, match="slot closes"):
        _van_gear_drive_settings(drive_pressure_angle=steep, dedendum_factor=dedendum + 0.002)


# --------------------------------------------------------------------------- misalignment files


def test_direction_given_as_a_number_names_file_key_and_the_table_it_must_be(tmp_path):
    path = _write(tmp_path / "mis.toml", 'source = "test"\nforward = 3\n')
    with pytest.raises(MisalignmentError) as err:
        read_misalignment_table(path)
    assert str(err.value).startswith(
        f"{path}: forward = 3: must be a table [forward] with torque_<unit> or load_percent"
    )


@pytest.mark.parametrize(
    "body, key",
    [
        ('[forward]\ntorque_Nm = "abc"\n' + _ROWS, "torque_Nm"),
        (
            "[forward]\ntorque_Nm = [100.0, 200.0]\n" + _ROWS.replace("[1.0, 2.0]", '["a", 2]', 1),
            "delta_p_um",
        ),
        (
            'full_load_torque_kNm = "x"\n[forward]\nload_percent = [50, 100]\n' + _ROWS,
            "full_load_torque_kNm",
        ),
    ],
    ids=["torque", "misalignment", "full_load_torque"],
)
def test_non_numeric_values_name_file_and_key(tmp_path, body, key):
    path = _write(tmp_path / "mis.toml", body)
    with pytest.raises(MisalignmentError, match=re.escape(f"key {key!r}")) as err:
        read_misalignment_table(path)
    assert str(err.value).startswith(str(path))


def test_messages_show_torques_and_misalignments_as_plain_numbers(tmp_path):
    path = _write(tmp_path / "mis.toml", "[forward]\ntorque_Nm = [100.0, 50.0]\n" + _ROWS)
    with pytest.raises(MisalignmentError) as err:
        read_misalignment_table(path)
    assert "torque 50 N·m in row 2 does not exceed the previous 100 N·m" in str(err.value)
    with pytest.raises(MisalignmentError, match=r"delta_e = nan; allowed: finite number$"):
        Misalignment(delta_e=np.float64("nan"))


@pytest.mark.parametrize(
    "name, text",
    [
        (
            "mis.csv",
            "direction,torque_Nm,delta_p_um,delta_w_um,delta_y_um,delta_sigma_urad\n"
            "forward,100,101.6,-17.8,-128.6,0.22\n",
        ),
        ("mis.toml", "[forward]\ntorque_Nm = [100.0]\n" + _ROWS.replace("[1.0, 2.0]", "[101.6]")),
    ],
    ids=["csv", "toml"],
)
def test_files_with_a_utf8_byte_order_mark_are_read(tmp_path, name, text):
    table = read_misalignment_table(_write(tmp_path / name, text, bom=True))
    assert table.at(100.0, "drive").delta_p == pytest.approx(101.6e-6)


# --------------------------------------------------------------------------- through the CLI


@pytest.mark.parametrize(
    "line, replacement, message",
    [
        ("shaft_angle_deg = 90.0", "shaft_angle_deg = 10", "shaft_angle_deg = 10: "),
        ("addendum_factor = 1.0", "addendum_factor = 3", "addendum_factor = 3, "),
        ("gear_face_width_mm = 29.999", "gear_face_width_mm = 90", "gear_face_width_mm = 90: "),
        (
            "drive_pressure_angle_deg = 20.0",
            "drive_pressure_angle_deg = 45",
            "drive_pressure_angle_deg = 45, ",
        ),
    ],
    ids=["shaft_angle", "addendum_factor", "face_width", "pressure_angle"],
)
def test_cli_tables_reports_the_blank_key_at_fault(tmp_path, capsys, line, replacement, message):
    text = preset_path("mohammadpour2014_13x36").read_text()
    assert line in text
    path = _write(tmp_path / "bad.toml", text.replace(line, replacement))
    args = ["tables", str(path), "--angles", "4", "--torques", "50", "200"]
    assert main([*args, "--out", str(tmp_path / "t.nc"), "--quiet"]) == 2
    error = capsys.readouterr().err
    assert message in error and "allowed:" in error


def test_cli_tables_reports_a_bad_misalignment_file(tmp_path, capsys):
    path = _write(tmp_path / "mis.toml", "forward = 3\n")
    args = ["tables", "mohammadpour2014_13x36", "--angles", "4", "--torques", "50", "200"]
    assert main([*args, "--misalignment", str(path), "--out", str(tmp_path / "t.nc")]) == 2
    assert f"{path}: forward = 3: must be a table" in capsys.readouterr().err


def test_full_load_torque_given_twice_or_negative_is_an_error(tmp_path):
    path = tmp_path / "m.toml"
    path.write_text(
        "full_load_torque_Nm = 600.0\n"
        "[forward]\nload_percent = [50, 100]\ndelta_e_um = [-10, -20]\n"
        "delta_p_um = [10, 20]\ndelta_g_um = [-1, -2]\ndelta_sigma_urad = [1, 2]\n"
    )
    assert read_misalignment_table(path).at(300.0, "drive").delta_e == pytest.approx(-10e-6)
    assert read_misalignment_table(path, full_load_torque=600.0).at(
        600.0, "drive"
    ).delta_e == pytest.approx(-20e-6)
    with pytest.raises(MisalignmentError, match=r"600 N·m and the full_load_torque argument"):
        read_misalignment_table(path, full_load_torque=500.0)
    with pytest.raises(MisalignmentError, match=r"full_load_torque argument.*-5.*finite > 0"):
        read_misalignment_table(path, full_load_torque=-5.0)
