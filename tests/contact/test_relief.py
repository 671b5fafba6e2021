"""Root, tip and end relief of the pinion flanks in the loaded contact ([relief] of a gear set)."""

import dataclasses
import json
import math
import warnings

import numpy as np
import pytest
from coarse_tables import coarse_settings

from contact.errors import SpecError
from contact.gearset import ReliefSpec, read_gearset
from contact.gearsets import load_gearset
from contact.surfaces import build_geometry
from contact.tables_builder import (
    EdgeContactWarning,
    LineContactWarning,
    RelievedPinion,
    build_mesh_table,
    compute_flank,
    flank_model,
    pinion_relief,
    solve_angle,
)
from contact.tca import unloaded_tca

GEARSET = "mohammadpour2014_13x36"
SETTINGS = coarse_settings(4)
RELIEF = ReliefSpec(
    root_relief=30e-6,
    root_relief_height=2e-3,
    tip_relief=20e-6,
    tip_relief_height=1.5e-3,
    end_relief=10e-6,
    end_relief_length=3e-3,
)


@pytest.fixture(scope="module")
def geometry():
    spec = dataclasses.replace(load_gearset(GEARSET), relief=None)
    return build_geometry(spec)


def _points(section, big_r, h):
    """Body-frame points of the axial section at cone distances ``big_r`` and heights ``h``."""
    rho, z = section.point(np.asarray(big_r, float), np.asarray(h, float))
    phi = 0.3
    return np.stack([rho * math.cos(phi), rho * math.sin(phi), z], -1)


def test_root_and_tip_relief_are_parabolas_that_remove_their_amount_at_the_edges(geometry):
    section = geometry.pinion_section
    big_r = np.full(5, section.mean_cone_distance)
    working = -section.dedendum(big_r[0]) + section.clearance
    top = section.addendum(big_r[0])
    spec = dataclasses.replace(RELIEF, end_relief=0.0)
    # root: C at the working-depth limit, C/4 half-way, zero at its height and above
    h = working + np.array([0.0, 0.5, 1.0, 1.5, 0.25]) * spec.root_relief_height
    relief = pinion_relief(spec, section, _points(section, big_r, h))
    expected = spec.root_relief * np.array([1.0, 0.25, 0.0, 0.0, 0.5625])
    np.testing.assert_allclose(relief, expected, rtol=1e-9, atol=1e-15)
    # tip: C at the face cone, zero one relief height below it
    h = top - np.array([0.0, 0.5, 1.0]) * spec.tip_relief_height
    relief = pinion_relief(spec, section, _points(section, big_r[:3], h))
    np.testing.assert_allclose(
        relief, spec.tip_relief * np.array([1.0, 0.25, 0.0]), rtol=1e-9, atol=1e-15
    )


def test_end_relief_runs_out_from_toe_and_heel_and_the_parabola_starts_with_zero_slope(geometry):
    section = geometry.pinion_section
    spec = dataclasses.replace(RELIEF, root_relief=0.0, tip_relief=0.0)
    inner, outer = section.inner_cone_distance, section.outer_cone_distance
    length = spec.end_relief_length
    big_r = np.array([inner, inner + 0.5 * length, section.mean_cone_distance, outer])
    relief = pinion_relief(spec, section, _points(section, big_r, np.zeros(4)))
    np.testing.assert_allclose(
        relief, spec.end_relief * np.array([1.0, 0.25, 0.0, 1.0]), rtol=1e-9, atol=1e-15
    )
    # zero slope where the relief starts: a step of 1 % of its length removes 1e-4 of C
    step = inner + np.array([1.0, 0.99]) * length
    relief = pinion_relief(spec, section, _points(section, step, np.zeros(2)))
    assert relief[0] == pytest.approx(0.0, abs=1e-18)
    assert relief[1] == pytest.approx(1e-4 * spec.end_relief, rel=1e-6)


def test_no_relief_spec_removes_nothing(geometry):
    section = geometry.pinion_section
    points = _points(section, [section.mean_cone_distance] * 2, [0.0, 1e-3])
    np.testing.assert_array_equal(pinion_relief(None, section, points), np.zeros(2))


def test_relief_adds_to_every_separation_of_its_cells(geometry):
    model = flank_model(geometry, "drive", SETTINGS)
    assert np.all(model.relief == 0.0)
    relieved = dataclasses.replace(
        model, relief=pinion_relief(RELIEF, geometry.pinion_section, model.cells.centers)
    )
    assert relieved.relief.max() > 0.5 * RELIEF.root_relief  # the cells reach the relief
    plain, moved = (solve_angle(m, 0.0, [500.0])[0] for m in (model, relieved))

    def separations(sol):
        keys = zip(sol.pair_label.tolist(), sol.cell.tolist(), strict=True)
        return dict(zip(keys, sol.candidates.separation, strict=True))

    a, b = separations(plain), separations(moved)
    common = sorted(set(a) & set(b))
    assert len(common) > 10
    difference = np.array([b[key] - a[key] for key in common])
    relief = relieved.relief[[cell for _, cell in common]]
    assert relief.max() > 0.0  # some candidates lie in the relieved band
    np.testing.assert_allclose(difference, relief, rtol=1e-9, atol=1e-15)


def test_root_and_tip_relief_keep_the_loaded_contact_off_the_tooth_edges(geometry, tmp_path):
    torques = [100.0, 200.0]
    spec = dataclasses.replace(geometry.gearset, relief=RELIEF)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", EdgeContactWarning)
        plain = build_mesh_table(
            geometry.gearset, torques, flanks=["drive"], settings=SETTINGS, geometry=geometry
        )
        relieved = build_mesh_table(
            spec,
            torques,
            flanks=["drive"],
            settings=SETTINGS,
            geometry=dataclasses.replace(geometry, gearset=spec),
        )
    edge_plain = plain.flanks["drive"].edge_load_share
    edge_relieved = relieved.flanks["drive"].edge_load_share
    # the unrelieved flank loads the gear-tip edge at every angle (> 5 % of the load)
    assert np.all(edge_plain > 0.05)
    assert np.all(edge_relieved < 0.01)
    # the edge singularity is gone: lower largest cell pressure at both torques
    assert np.all(
        relieved.flanks["drive"].max_pressure.max(axis=1)
        < plain.flanks["drive"].max_pressure.max(axis=1)
    )
    attrs = relieved.dataset.attrs
    assert json.loads(attrs["relief_json"])["pinion_root_relief_um"] == pytest.approx(30.0)


def test_relief_table_reads_from_toml_and_rejects_an_amount_without_extent(tmp_path):
    with open(load_gearset(GEARSET).source_file) as f:
        body = f.read().split("[relief]")[0]
    good = tmp_path / "good.toml"
    good.write_text(
        body + "\n[relief]\npinion_root_relief_um = 25.0\npinion_root_relief_height_mm = 1.8\n"
    )
    spec = read_gearset(good).relief
    assert spec.root_relief == pytest.approx(25e-6)
    assert spec.root_relief_height == pytest.approx(1.8e-3)
    bad = tmp_path / "bad.toml"
    bad.write_text(body + "\n[relief]\npinion_tip_relief_um = 25.0\n")
    with pytest.raises(SpecError, match=r"bad.toml: \[relief\] pinion_tip_relief_height_mm = 0"):
        read_gearset(bad)
    typo = tmp_path / "typo.toml"
    typo.write_text(body + "\n[relief]\npinion_tip_relief_mm = 25.0\n")
    with pytest.raises(SpecError, match="did you mean 'pinion_tip_relief_um'"):
        read_gearset(typo)


@pytest.fixture(scope="module")
def relieved(geometry):
    fp = geometry.drive
    surface = RelievedPinion(fp.pinion_surface, RELIEF, geometry.pinion_section)
    u, v = fp.pinion_mean_parameters[:2]
    # a point in the root-relief band of the mean section: the mate of the gear tip region
    return surface, fp.pinion_surface, u - 2.5e-3, v


def test_relieved_pinion_moves_the_flank_by_the_relief_along_its_normal(relieved):
    surface, base, u, v = relieved
    env, plain = surface.evaluate(u, v), base.evaluate(u, v)
    delta = surface.relief(u, v)
    assert delta > 1e-6  # the point lies in the relieved band
    np.testing.assert_allclose(env.patch.r, plain.patch.r - delta * plain.patch.n, atol=1e-15)


def test_relieved_pinion_derivatives_and_normal_are_those_of_its_points(relieved):
    surface, _, u, v = relieved
    patch = surface.evaluate(u, v).patch
    h = (1e-7, 1e-5)  # u [m], v [rad]
    r_u = (surface.evaluate(u + h[0], v).patch.r - surface.evaluate(u - h[0], v).patch.r) / (
        2.0 * h[0]
    )
    r_v = (surface.evaluate(u, v + h[1]).patch.r - surface.evaluate(u, v - h[1]).patch.r) / (
        2.0 * h[1]
    )
    np.testing.assert_allclose(patch.r_u, r_u, rtol=0, atol=1e-7 * np.linalg.norm(r_u))
    np.testing.assert_allclose(patch.r_v, r_v, rtol=0, atol=1e-7 * np.linalg.norm(r_v))
    assert np.linalg.norm(patch.n) == pytest.approx(1.0, abs=1e-12)
    assert abs(patch.n @ patch.r_u) < 1e-9 * np.linalg.norm(patch.r_u)
    assert abs(patch.n @ patch.r_v) < 1e-9 * np.linalg.norm(patch.r_v)


def test_unloaded_tca_of_the_relieved_pinion_is_the_zero_torque_limit_of_the_table(geometry):
    # the loaded contact adds the relief to its separations; the continuous TCA meshes the
    # relieved flank: both give the same unloaded TE (the table's cell discretisation aside),
    # far from the TCA of the unrelieved flank
    spec = dataclasses.replace(geometry.gearset, relief=RELIEF)
    relieved_geometry = dataclasses.replace(geometry, gearset=spec)
    model = flank_model(relieved_geometry, "drive", coarse_settings(16))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", EdgeContactWarning)
        result = compute_flank(model, [1.0])
    table_te = -result.unloaded_te_loa / result.lambda_g
    pinion = RelievedPinion(geometry.drive.pinion_surface, RELIEF, geometry.pinion_section)
    tca = unloaded_tca(relieved_geometry, "drive", pinion_surface=pinion)
    expected = tca.transmission_error(result.angle)["te"]
    bare = unloaded_tca(geometry, "drive").transmission_error(result.angle)["te"]
    assert np.ptp(expected) > 1.5 * np.ptp(bare)  # the relief deepens the hand-over dip
    assert np.max(np.abs(table_te - expected)) < 0.08 * np.ptp(expected)
    assert np.max(np.abs(table_te - bare)) > 0.3 * np.ptp(expected)


@pytest.mark.parametrize("name", ["iso23509_f3_13x42", "seed002_8x41"])
def test_packaged_relief_of_the_presets_keeps_moderate_loads_off_the_tooth_edges(
    name, tmp_path, monkeypatch
):
    """The presets' [relief] (a design choice, see their TOML) against their bare generated
    flanks at 100 and 400 N·m: bare, more than 5 % of the load sits on the flank edges at
    every angle of both flanks; relieved, no angle is flagged."""
    monkeypatch.setenv("HYPOID_CACHE_DIR", str(tmp_path))
    geometry = build_geometry(load_gearset(name))
    assert geometry.gearset.relief is not None
    for flank in ("drive", "coast"):
        relieved = flank_model(geometry, flank, SETTINGS)
        bare = dataclasses.replace(relieved, relief=np.zeros_like(relieved.relief))
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", EdgeContactWarning)
            warnings.simplefilter("ignore", LineContactWarning)
            edge_bare = compute_flank(bare, [100.0, 400.0]).edge_contact
            edge_relieved = compute_flank(relieved, [100.0, 400.0]).edge_contact
        assert edge_bare.all(), flank
        assert not edge_relieved.any(), flank
