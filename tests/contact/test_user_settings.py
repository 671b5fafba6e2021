"""Machine settings given by the user in ``[machine.MEMBER.FLANK]`` tables (issue 3, item 2).

The reference is the synthesized gear set: a file that gives exactly the
settings the code synthesizes must give the same geometry (phase, mean
point, grids, tooth checks, unloaded TCA), through an independent path (the
given pinion is placed by the tooth-contact solver, not by local synthesis).
"""

import math

import numpy as np
import pytest

from contact.errors import SpecError
from contact.gearset import to_file_units
from contact.gearsets import load_gearset, preset_path
from contact.surfaces import NoSurfaceSolutionError, build_geometry, check_teeth
from contact.tca import unloaded_tca

PRESET = "iso23509_f3_13x42"
FLANKS = ("drive", "coast")
#: TCA roll step [rad]: a sixteenth of the pinion pitch keeps the tests fast
STEP = 2.0 * math.pi / 13 / 16


def _settings_tables(geometry, changes=None, members=("gear", "pinion")) -> str:
    """``[machine.MEMBER.FLANK]`` tables of a geometry's settings (file units).

    ``changes`` maps ``(member, flank)`` to ``{file key: value}`` replacing values.
    """
    changes = changes or {}
    text = ""
    for flank in FLANKS:
        fp = geometry.flank(flank)
        for member in members:
            settings = fp.gear_settings if member == "gear" else fp.pinion_settings
            values = to_file_units(settings) | changes.get((member, flank), {})
            text += f"\n[machine.{member}.{flank}]\n"
            for key, value in values.items():
                text += f'{key} = "{value}"\n' if isinstance(value, str) else f"{key} = {value!r}\n"
    return text


def _without(text: str, table: str) -> str:
    """``text`` without the TOML table ``[table]`` (its header and keys)."""
    out, skip = [], False
    for line in text.splitlines():
        if line.startswith("["):
            skip = line == f"[{table}]"
        if not skip:
            out.append(line)
    return "\n".join(out) + "\n"


def _write(tmp_path, name, text):
    path = tmp_path / f"{name}.toml"
    path.write_text(text)
    return path


@pytest.fixture(scope="module")
def synthesized():
    return build_geometry(load_gearset(PRESET), check=False)


@pytest.fixture(scope="module")
def preset_text():
    return preset_path(PRESET).read_text()


@pytest.fixture(scope="module")
def given(synthesized, preset_text, tmp_path_factory):
    """The preset with the synthesized settings of both members and flanks given."""
    text = preset_text + _settings_tables(synthesized)
    path = _write(tmp_path_factory.mktemp("given"), "given", text)
    return build_geometry(load_gearset(path), check=False)


# ------------------------------------------------------------------ same settings, same geometry


@pytest.mark.parametrize("flank", FLANKS)
def test_given_copy_of_synthesized_pinion_has_its_phase_and_mean_point(synthesized, given, flank):
    """The phase rule (touch at the reference rotations) recovers the synthesized
    tooth thickness: drive and coast phases, mean-point parameters and point."""
    a, b = synthesized.flank(flank), given.flank(flank)
    assert b.pinion_phase == pytest.approx(a.pinion_phase, abs=1e-12)
    np.testing.assert_allclose(b.pinion_mean_parameters, a.pinion_mean_parameters, atol=1e-12)
    np.testing.assert_allclose(b.gear_mean_parameters, a.gear_mean_parameters, atol=1e-12)
    np.testing.assert_allclose(b.mean_point, a.mean_point, atol=1e-12)
    np.testing.assert_allclose(b.mean_normal, a.mean_normal, atol=1e-12)


def test_given_copy_builds_the_same_grids_and_tooth_checks(synthesized, given):
    """Grids and ``check_teeth`` work on a given pinion and match the synthesized one."""
    for flank in FLANKS:
        u_a, v_a, psi_a, pa = synthesized.grid("pinion", flank, 5, 4)
        u_b, v_b, psi_b, pb = given.grid("pinion", flank, 5, 4)
        assert np.isfinite(u_b).all()
        np.testing.assert_allclose(pb.r, pa.r, atol=1e-12)
        np.testing.assert_allclose(pb.n, pa.n, atol=1e-10)
    checks_a = check_teeth(synthesized, n_length=5, n_depth=4)
    checks_b = check_teeth(given, n_length=5, n_depth=4)
    assert checks_b.keys() == checks_a.keys()
    for key, value in checks_a.items():
        assert checks_b[key] == pytest.approx(value, abs=1e-10), key


@pytest.mark.parametrize("flank", FLANKS)
def test_given_copy_has_the_same_unloaded_te_and_contact_path(synthesized, given, flank):
    a = unloaded_tca(synthesized, flank, step=STEP).path
    b = unloaded_tca(given, flank, step=STEP).path
    np.testing.assert_array_equal(b.roll, a.roll)
    np.testing.assert_allclose(b.transmission_error, a.transmission_error, rtol=0, atol=1e-13)
    np.testing.assert_allclose(b.point, a.point, rtol=0, atol=1e-12)
    np.testing.assert_array_equal(b.on_flank, a.on_flank)


# ------------------------------------------------------------------ changed settings


@pytest.mark.parametrize(
    ("key", "factor"), [("ratio_of_roll", 1.002), ("radial_setting_mm", 1.001)]
)
def test_changed_given_pinion_builds_with_zero_te_at_reference_and_other_te(
    synthesized, preset_text, tmp_path, key, factor
):
    """A mismatched pinion (ratio of roll +0.2 %, radial setting +0.06 mm) is placed
    with zero TE at the reference (zero backlash) and gives a finite TE curve that
    differs from the synthesized one by far more than round-off."""
    value = to_file_units(synthesized.drive.pinion_settings)[key] * factor
    text = preset_text + _settings_tables(synthesized, {("pinion", "drive"): {key: value}})
    geo = build_geometry(load_gearset(_write(tmp_path, "changed", text)), check=False)
    reference = unloaded_tca(synthesized, "drive", step=STEP).path
    changed = unloaded_tca(geo, "drive", step=STEP).path
    at_zero = np.flatnonzero(changed.roll == 0.0)[0]
    assert abs(changed.transmission_error[at_zero]) < 1e-13
    assert np.isfinite(changed.transmission_error).all()
    assert changed.on_flank.sum() > 0.8 * reference.on_flank.sum()
    common = np.intersect1d(changed.roll[changed.on_flank], reference.roll[reference.on_flank])
    te_a = np.interp(common, reference.roll, reference.transmission_error)
    te_b = np.interp(common, changed.roll, changed.transmission_error)
    assert np.max(np.abs(te_b - te_a)) > math.radians(1.0 / 3600.0)  # > 1 arcsec
    assert geo.drive.pinion_phase != pytest.approx(synthesized.drive.pinion_phase, abs=1e-9)
    # the coast flank keeps its settings and so its placement
    assert geo.coast.pinion_phase == pytest.approx(synthesized.coast.pinion_phase, abs=1e-12)


def test_given_pinion_without_contact_near_the_mean_point_names_its_table(
    synthesized, preset_text, tmp_path
):
    # 3 mm more radial setting moves the contact off the gear flank
    value = to_file_units(synthesized.drive.pinion_settings)["radial_setting_mm"] + 3.0
    text = preset_text + _settings_tables(
        synthesized, {("pinion", "drive"): {"radial_setting_mm": value}}
    )
    path = _write(tmp_path, "far", text)
    with pytest.raises(NoSurfaceSolutionError, match=r"far\.toml: \[machine\.pinion\.drive\]"):
        build_geometry(load_gearset(path), check=False)


# ------------------------------------------------------------------ file errors


@pytest.mark.parametrize(
    ("table", "closest"),
    [("machine.pinon.drive", "machine.pinion"), ("machine.gear.drvie", "machine.gear.drive")],
)
def test_misspelt_machine_table_names_the_file_and_the_closest_table(
    preset_text, tmp_path, table, closest
):
    path = _write(tmp_path, "typo", preset_text + f"\n[{table}]\nradial_setting_mm = 60.0\n")
    with pytest.raises(SpecError, match=rf"typo\.toml.*did you mean '{closest}'"):
        load_gearset(path)


@pytest.mark.parametrize(
    ("change", "expected"),
    [
        (lambda t: "blank = 3\n" + _without(t, "blank"), r"blank = 3: must be a table"),
        (lambda t: 'cutter = "x"\n' + _without(t, "cutter"), r"cutter = 'x': must be a table"),
        (lambda t: "machine = 3\n" + t, r"machine = 3: must be a table"),
        (lambda t: t + "\n[machine.pinion]\ndrive = 3\n", r"machine\.pinion\.drive = 3: must be"),
    ],
    ids=["blank", "cutter", "machine", "machine.pinion.drive"],
)
def test_table_of_wrong_type_is_a_spec_error_naming_file_and_key(
    preset_text, tmp_path, change, expected
):
    path = _write(tmp_path, "types", change(preset_text))
    with pytest.raises(SpecError, match=rf"types\.toml: {expected}"):
        load_gearset(path)


def test_missing_gearset_file_is_a_spec_error(tmp_path):
    path = tmp_path / "missing.toml"
    with pytest.raises(SpecError, match=r"missing\.toml: cannot read the gear-set file"):
        load_gearset(path)


@pytest.mark.parametrize(
    ("member_flank", "change", "expected"),
    [
        (("pinion", "drive"), {"blade": "inside"}, r"allowed: 'outside'"),
        (("gear", "drive"), {"ratio_of_roll": 3.0}, r"the gear is formate-cut"),
    ],
)
def test_given_settings_inconsistent_with_their_flank_are_spec_errors(
    synthesized, preset_text, tmp_path, member_flank, change, expected
):
    text = preset_text + _settings_tables(synthesized, {member_flank: change})
    path = _write(tmp_path, "blade", text)
    table = r"\[machine\.{}\.{}\]".format(*member_flank)
    with pytest.raises(SpecError, match=rf"blade\.toml: {table}.*{expected}"):
        load_gearset(path)


def test_given_pinion_without_ratio_of_roll_is_a_spec_error(synthesized, preset_text, tmp_path):
    text = preset_text + _settings_tables(synthesized)
    lines = text.splitlines()
    coast = lines.index("[machine.pinion.coast]")
    roll = next(i for i in range(coast, len(lines)) if lines[i].startswith("ratio_of_roll"))
    path = _write(tmp_path, "roll", "\n".join(lines[:roll] + lines[roll + 1 :]))
    with pytest.raises(SpecError, match=r"\[machine\.pinion\.coast\] ratio_of_roll: missing"):
        load_gearset(path)


@pytest.mark.parametrize("given_gear", [False, True])
def test_grid_beyond_the_straight_blade_names_flank_and_edge_radius_key(
    synthesized, preset_text, tmp_path, given_gear
):
    """A 5 mm gear edge radius puts the fillet above the working depth: the error
    names the gear drive flank and the key that sets its edge radius."""
    if given_gear:
        text = preset_text + _settings_tables(
            synthesized, {("gear", "drive"): {"edge_radius_mm": 5.0}}
        )
        key = r"\[machine\.gear\.drive\] edge_radius_mm = 5 mm"
    else:
        # gear settings derived with the cutter's edge radius, pinion given (no synthesis)
        text = preset_text.replace("gear_edge_radius_mm = 0.5", "gear_edge_radius_mm = 5.0")
        text += _settings_tables(synthesized, members=("pinion",))
        key = r"\[cutter\] gear_edge_radius_mm = 5 mm"
    path = _write(tmp_path, "edge", text)
    with pytest.raises(NoSurfaceSolutionError, match=rf"edge\.toml: gear drive flank .*{key}"):
        build_geometry(load_gearset(path))
