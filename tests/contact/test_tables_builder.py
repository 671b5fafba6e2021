"""Computed MeshTables: loaded TCA on the hypoid teeth vs TCA, ISO 10300, seed 001/000 trends.

One coarse table of the 13x36 set (8 angles, coarse FE mesh, the default contact
grid, FE cache in a temporary folder) serves most tests; the resolution study behind the
defaults is in the report of issue 4 and ``benchmarks/bench_tables.py``.
"""

import dataclasses
import json
import math
import warnings

import numpy as np
import pytest
from coarse_tables import coarse_settings

from contact.errors import SpecError
from contact.gearsets import load_gearset
from contact.meshtable import MeshTable
from contact.misalignment import Misalignment, seed000_table1
from contact.surfaces import build_geometry
from contact.tables_builder import (
    EdgeContactWarning,
    GeometryError,
    build_mesh_table,
    compute_flank,
    solve_angle,
)
from contact.tca import NoContactError, unloaded_tca

GEARSET = "mohammadpour2014_13x36"
#: nominal pinion torque of the 13x36 light-van set [N·m]: mid-range of its tables
#: (0-1000 N·m), line load ~ 900 N/mm, well above ISO 10300's 100 N/mm
NOMINAL = 500.0
TORQUES = [0.0, 50.0, 200.0, NOMINAL]
SETTINGS = coarse_settings()


@pytest.fixture(scope="module")
def built(tmp_path_factory):
    # the preset's generated surfaces without its [relief]: the unloaded TCA meshes these
    # surfaces, and unrelieved they load the gear's tip edge (tests/contact/test_relief.py
    # covers the relief)
    spec = dataclasses.replace(load_gearset(GEARSET), relief=None)
    with pytest.MonkeyPatch.context() as mp:
        mp.setenv("HYPOID_CACHE_DIR", str(tmp_path_factory.mktemp("fe-cache")))
        geometry = build_geometry(spec)
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            result = build_mesh_table(spec, TORQUES, settings=SETTINGS, geometry=geometry)
        yield geometry, result, caught


@pytest.fixture(scope="module")
def tca(built):
    geometry = built[0]
    return {flank: unloaded_tca(geometry, flank) for flank in ("drive", "coast")}


def test_computed_table_is_a_valid_meshtable_that_round_trips(built, tmp_path):
    table = built[1].table
    assert isinstance(table, MeshTable)
    ds = table.dataset
    assert ds.attrs["source"] == "computed"
    assert ds.attrs["gearset"] == GEARSET
    path = tmp_path / "computed.nc"
    table.save(path)
    back = MeshTable.load(path)
    assert back.content_hash == table.content_hash
    # secant stiffness rule of docs/architecture.md, checked independently here
    lam = table.lambda_p
    for flank, sign in (("drive", 1), ("coast", -1)):
        d = ds.sel(flank=flank)
        deflection = sign * d.torque / (lam * d.mesh_stiffness)
        np.testing.assert_allclose(d.loaded_te_loa - d.excitation_te_loa, deflection, atol=1e-15)
    shares = ds.load_share.sum("pair").values
    np.testing.assert_allclose(shares, 1.0, atol=1e-9)


@pytest.mark.parametrize("flank", ["drive", "coast"])
def test_unloaded_te_of_the_table_follows_the_tca(built, tca, flank):
    """The loaded contact's first-contact rotation (refined between cells) against the
    continuous TCA: within 8 % of the TCA's peak-to-peak (the cell discretisation)."""
    ds = built[1].table.dataset.sel(flank=flank)
    expected = tca[flank].transmission_error(ds.angle.values)["te"]
    error = ds.unloaded_te.values - expected
    assert np.ptp(expected) > 20e-6  # about 5 arcsec: a real motion curve
    assert np.max(np.abs(error)) < 0.08 * np.ptp(expected)


@pytest.mark.parametrize("flank", ["drive", "coast"])
def test_loaded_contact_tends_to_tca_point_and_te_as_torque_vanishes(built, tca, flank):
    geometry, result, _ = built
    model = result.models[flank]
    sign = model.sign
    angle = model.reference_angle + 0.2 * model.pitch
    reference = tca[flank].transmission_error(angle)
    lam_g = model.lambda_p * geometry.assembly.ratio
    # discretisation bound of the cell-centre TE: relative curvature times the cell size
    path = tca[flank].path
    k = int(np.argmin(np.abs(path.roll - reference["roll"][0])))
    curvature = path.relative_curvatures[k][1]
    half = np.hypot(model.cells.half_u, model.cells.half_v).max()
    bound = 0.5 * curvature * half**2 / lam_g  # [rad of gear]
    distances = []
    for torque in (1e-3, 1.0):
        solution = solve_angle(model, angle, [sign * torque])[0]
        te = -sign * model.lambda_p * solution.contact.rotation / lam_g
        assert abs(te - reference["te"][0]) < bound
        loaded = solution.contact.pair_force > 0
        label = solution.contact.pairs[loaded][np.argmax(solution.contact.pair_force[loaded])]
        assert label == reference["pair"][0]
        # pair `label` at this angle stands where the reference pair stands at its roll
        centre = solution.contact.pair_contact_point[list(solution.contact.pairs).index(label)]
        distances.append(np.linalg.norm(centre - reference["point"][0]))
    # at 1 N·m a few cells carry the load: their centre sits at the TCA point within
    # a millimetre (the contact ellipse at 6.35 um is 10 mm long)
    assert distances[1] < 1e-3


@pytest.mark.parametrize("flank", ["drive", "coast"])
def test_mean_stiffness_per_face_width_at_nominal_torque_is_in_iso10300_range(built, flank):
    """ISO 10300: c_gamma ~ 20 N/(mm um) for bevel and hypoid gears; accepted 10-30."""
    rows = {row["torque_Nm"]: row for row in built[1].summary["flanks"][flank]}
    assert 10.0 <= rows[NOMINAL]["stiffness_per_face_width_N_per_mm_um"] <= 30.0


@pytest.mark.parametrize("flank", ["drive", "coast"])
def test_stiffness_contact_ratio_and_pattern_grow_with_torque(built, flank):
    """Seed 001's trend table: mean mesh stiffness and instantaneous contact ratio
    increase with the torque, the loaded contact spreads over the flank."""
    result = built[1]
    results, model = result.flanks[flank], result.models[flank]
    loaded = results.torque > 0
    stiffness = results.stiffness[loaded].mean(axis=1)
    ratio = results.pairs_in_contact[loaded].mean(axis=1)
    area = results.pattern_area(model.cells.area)[loaded]
    assert np.all(np.diff(stiffness) > 0)
    assert np.all(np.diff(ratio) >= 0) and ratio[-1] > ratio[0]
    assert np.all(np.diff(area) > 0)
    assert ratio[-1] >= 2.0  # two to three pairs share the load (seed 001)


def test_loaded_pairs_have_rotation_radii_in_the_gear_ratio(built):
    """Near-conjugate flanks: the gear's rotation radius over the pinion's equals
    N2/N1 (docs/architecture.md) at every loaded pair, within 3 % (the flanks are
    conjugate only at the mean point; edge-loaded pairs deviate most, 2.2 %)."""
    ds = built[1].table.dataset.sel(torque=NOMINAL)
    ratio = (ds.gear_rotation_radius / ds.pinion_rotation_radius).values
    loaded = ds.load_share.values > 0.05
    np.testing.assert_allclose(ratio[loaded], 36 / 13, rtol=0.03)
    assert np.all(np.isnan(ratio[ds.load_share.values == 0]))


def test_edge_contact_is_flagged_per_angle_and_warned(built):
    _, result, caught = built
    ds = result.table.dataset
    flagged = ds.edge_contact.values == 1.0
    threshold = ds.attrs["edge_contact_threshold"]
    np.testing.assert_array_equal(flagged, ds.edge_load_share.values > threshold)
    assert flagged.any()  # the pinion's fillet line takes load on this gear set
    messages = [str(w.message) for w in caught if issubclass(w.category, EdgeContactWarning)]
    assert any(m.startswith("drive flank: edge contact") for m in messages)


def test_torque_of_the_wrong_sign_for_the_flank_is_rejected(built):
    model = built[1].models["drive"]
    with pytest.raises(
        SpecError, match=r"drive flank: pinion torque -100.0 N·m has the wrong sign"
    ):
        solve_angle(model, 0.0, [-100.0])
    with pytest.raises(SpecError, match="loads the coast flank"):
        compute_flank(model, [-50.0, 100.0])


def test_contact_pushed_off_the_flanks_raises_naming_the_angle(built):
    model = built[1].models["drive"]
    with pytest.raises(
        NoContactError, match=r"drive flank: no tooth pair in contact at pinion angle 0\.0000 deg"
    ):
        solve_angle(model, 0.0, [100.0], misalignment=Misalignment(delta_g=10e-3))


def test_failed_geometry_raises_an_error_naming_the_gear_set():
    spec = load_gearset(GEARSET)
    bad = dataclasses.replace(spec, blank=dataclasses.replace(spec.blank, addendum_factor=1.6))
    with pytest.raises(
        GeometryError, match=rf"gear set '{GEARSET}': the geometry failed validation"
    ):
        build_mesh_table(bad, [100.0, 200.0], flanks=["drive"], settings=SETTINGS)


def _shift_to_toe(built, flank):
    """Lengthwise shift [m] of the loaded pattern on the gear flank (negative: towards the toe)."""
    _, result, _ = built
    model = result.models[flank]
    table = seed000_table1(1000.0)  # 100 % load = the top of the 13x36 tables
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", EdgeContactWarning)
        moved = compute_flank(model, [NOMINAL], misalignment=table)
    aligned = result.flanks[flank]
    t = list(aligned.torque).index(NOMINAL)
    return moved.pattern_centre()[0, 0] - aligned.pattern_centre()[t, 0]


#: Why seed 000's contact-pattern table is not reproduced (issue 4/7 investigation, 13x36 preset
#: without its [relief], these settings, 500 N·m, table 1 scaled to 100 % = 1000 N·m, i.e.
#: forward ΔP +235.8, ΔW -38.3, ΔY -289.0 µm; reverse ΔP -401.2, ΔW +497.5, ΔY +379.1 µm).
#: Loaded pattern shift: drive +2.79 mm, coast -0.89 mm (negative = towards the toe; +2.72 /
#: -0.73 mm with the relief; +2.78 / -1.04 mm with the former 20 deg coast pressure angle, +2.55
#: / -0.67 mm before the preset took the paper's pinion profile shift 0.5). The offset term
#: dominates: a change ΔE of the offset is, at the mean point, a turn of the pinion about its
#: own axis (which leaves the pattern alone) plus a tilt of -ΔE/r_mp about the parallel line
#: through the contact, and the small lengthwise curvature mismatch turns that tilt into a long
#: lengthwise shift. Not a sign-convention slip: read with our signs, table 1 moves the pinion
#: along the tooth force of the loaded flank (test_tca's
#: test_seed000_table1_signs_are_those_of_the_mesh_force_on_the_pinion), and the TCA moves the
#: pattern with the gear position as the shop rule says (test_tca's
#: test_gear_moved_out_of_mesh_moves_drive_contact_to_heel_and_coast_contact_to_toe). Of the
#: eight sign readings of (ΔP, ΔW, ΔY) only the fully negated table gives seed 000's toe/heel;
#: it would move the pinion against the tooth force (F·δ < 0), which no compliant support does.
#: ΔΣ in mrad instead of the printed µrad does not change the directions (drive +4.2, coast -7.8
#: mm with 0.75 mrad and the former 20 deg coast pressure angle), nor does the 8x41 preset
#: (drive +2.3, coast +3.3 mm with its former profile shift 0.3 and locally synthesized root),
#: nor the misalignments of our own deflection model iterated with the LTCA
#: (contact.coupled_deflection: drive +1.6, coast +3.2 mm at 500 N·m). Our result (drive to the
#: heel under load) is the one HyGEARS anticipates when it places the unloaded drive pattern
#: towards the toe.
_SEED000_PATTERN = (
    "seed 000's contact-pattern table (forward: drive to the toe; reverse: coast to the heel) is "
    "not reproducible on the 13x36 preset with table 1's misalignments read with the physical "
    "signs: the offset term dominates and moves the drive pattern +2.79 mm to the heel, the "
    "coast pattern -0.89 mm to the toe; only the negated table (pinion moving against the "
    "tooth force) gives the seed's directions"
)


@pytest.mark.xfail(strict=True, reason=_SEED000_PATTERN)
def test_forward_load_misalignment_moves_the_drive_pattern_towards_the_toe(built):
    """Seed 000's contact-pattern table: forward full load, pattern shifted to the toe."""
    assert _shift_to_toe(built, "drive") < 0.0


@pytest.mark.xfail(strict=True, reason=_SEED000_PATTERN)
def test_reverse_load_misalignment_moves_the_coast_pattern_towards_the_heel(built):
    """Seed 000's contact-pattern table: reverse 60 % load, pattern shifted to the heel."""
    assert _shift_to_toe(built, "coast") > 0.0


def test_quasi_static_dynamic_run_reproduces_the_computed_loaded_te(built):
    """DESIGN's consistency rule on a computed table: the torsional model at very low
    speed and constant torque gives the table's loaded TE along the line of action."""
    from drivetrain.simulation import run_model
    from drivetrain.torsional import (
        IntegrationSettings,
        TorsionalInputs,
        TorsionalModel,
        TorsionalParameters,
        static_state,
    )

    table = built[1].table
    params = TorsionalParameters(
        pinion_inertia=1.734e-3,  # seed 003 table 1
        gear_inertia=5.81e-2,
        lambda_p=table.lambda_p,
        lambda_g=table.lambda_g,
        pinion_teeth=table.pinion_teeth,
        gear_teeth=table.gear_teeth,
        damping_ratio=0.1,
    )
    torque = NOMINAL
    inputs = TorsionalInputs(torque, torque * table.lambda_g / table.lambda_p)
    model = TorsionalModel(
        params,
        table,
        lambda t, state: inputs,
        static_state(params, table, torque, 1.0),
        IntegrationSettings(step_s=2e-5, store_period_s=1e-3),
    )
    ds = run_model(model, 0.5).ds  # one mesh period at 1 rad/s
    expected = table.evaluate(ds.pinion_angle.values, torque)["loaded_te_loa"]
    error = ds.dte.values - expected
    assert np.max(np.abs(error)) < 0.01 * np.mean(np.abs(expected))


def test_cli_writes_the_table_and_its_summary(built, tmp_path, monkeypatch):
    import argparse

    from drivetrain.cli_tables import register

    monkeypatch.setenv("HYPOID_CACHE_DIR", str(tmp_path / "cache"))
    parser = argparse.ArgumentParser()
    register(parser.add_subparsers(dest="command"))
    out = tmp_path / "t" / "table.nc"
    args = parser.parse_args(
        [
            "tables",
            GEARSET,
            "--torques",
            "100",
            "300",
            "--flank",
            "drive",
            "--angles",
            "4",
            "--out",
            str(out),
            "--quiet",
        ]
    )
    assert args.func(args) == 0
    summary = json.loads((out.parent / "tables-summary.json").read_text())
    rows = summary["flanks"]["drive"]
    assert [row["torque_Nm"] for row in rows] == [100.0, 300.0]
    for key in (
        "mean_stiffness_N_per_m",
        "stiffness_per_face_width_N_per_mm_um",
        "loaded_te_peak_to_peak_rad",
        "unloaded_te_peak_to_peak_rad",
        "contact_ratio_loaded",
        "max_pressure_Pa",
        "wall_s",
    ):
        assert all(math.isfinite(row[key]) and row[key] >= 0 for row in rows), key
    assert out.is_file()
