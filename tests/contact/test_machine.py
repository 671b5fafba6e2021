"""Cradle-machine kinematics, gear settings from the blank, pinion synthesis, TOML input."""

import dataclasses
import functools
import math

import numpy as np
import pytest
from local_synthesis_checks import assert_local_synthesis_targets

from contact.errors import SpecError
from contact.gearset import MachineSettings, SynthesisSpec, read_gearset
from contact.gearsets import list_gearsets, load_gearset
from contact.machine import (
    conjugate_pinion_settings,
    cutter_to_cradle,
    gear_settings_from_blank,
    generated_root,
    generating_motion,
    mean_root_point,
    rot_x,
    rot_z,
    rz_chain,
    slide_cutter,
    synthesize_pinion,
    translation,
    work_to_machine,
)
from contact.surfaces import (
    NoSurfaceSolutionError,
    build_geometry,
    fillet_range,
    gear_path_angle,
    generated_pinion,
    principal_curvatures,
    solve_cone_distance,
)

PRESETS = ["iso23509_f3_13x42", "seed002_8x41", "mohammadpour2014_13x36"]


@pytest.fixture(scope="module")
def geo():
    return build_geometry(load_gearset("iso23509_f3_13x42"))


def _settings(**changes):
    base = dict(
        radial_setting=0.06,
        cradle_angle=0.7,
        machine_root_angle=0.4,
        sliding_base=0.003,
        blank_offset=-0.012,
        machine_centre_to_back=0.002,
        point_radius=0.063,
        blade_angle=0.35,
        blade="outside",
        ratio_of_roll=3.1,
        modified_roll_c=0.05,
        modified_roll_d=-0.1,
        tilt=0.1,
        swivel=0.3,
    )
    base.update(changes)
    return MachineSettings(**base)


def test_machine_transforms_are_rigid():
    s = _settings()
    for m in (cutter_to_cradle(s), work_to_machine(s, 0.37), generating_motion(s, 0.2)[0]):
        rot = m[:3, :3]
        np.testing.assert_allclose(rot.T @ rot, np.eye(3), atol=1e-15)
        assert np.linalg.det(rot) == pytest.approx(1.0, abs=1e-15)
        np.testing.assert_array_equal(m[3], [0.0, 0.0, 0.0, 1.0])


def test_tilt_and_swivel_incline_the_cutter_axis_by_the_tilt():
    s = _settings()
    axis = cutter_to_cradle(s)[:3, 2]
    assert math.acos(axis[2]) == pytest.approx(s.tilt, rel=1e-12)
    untilted = cutter_to_cradle(dataclasses.replace(s, tilt=0.0))
    np.testing.assert_allclose(untilted[:3, :3], np.eye(3), atol=1e-15)


def test_generating_motion_derivatives_match_finite_differences():
    s = _settings()
    h = 1e-5
    m, dm, ddm = generating_motion(s, 0.1)
    mp, mm = generating_motion(s, 0.1 + h)[0], generating_motion(s, 0.1 - h)[0]
    np.testing.assert_allclose(dm, (mp - mm) / (2 * h), atol=1e-8)
    np.testing.assert_allclose(ddm, (mp - 2 * m + mm) / h**2, atol=1e-4)


def test_modified_roll_gives_work_rotation_polynomial():
    # the work turns by Ra (psi - C psi^2 - D psi^3) about its axis
    s = _settings(tilt=0.0)
    psi = 0.15
    phi = s.ratio_of_roll * (psi - s.modified_roll_c * psi**2 - s.modified_roll_d * psi**3)
    head = work_to_machine(s, 0.0)
    expected = rot_z(-phi) @ np.linalg.inv(head) @ rot_z(psi) @ cutter_to_cradle(s)
    np.testing.assert_allclose(generating_motion(s, psi)[0], expected, atol=1e-15)


def test_rz_chain_is_composition_of_rotations():
    mid, right = rot_x(0.3), rot_x(-0.2)
    m = rz_chain((0.1, 2.0), mid, (0.2, -1.0, 0.5), right, 0.4)[0]
    np.testing.assert_allclose(
        m, rot_z(0.1 + 0.8) @ mid @ rot_z(0.2 - 0.4 + 0.08) @ right, atol=1e-15
    )


def test_pitch_point_relative_velocity_makes_the_spiral_angles(geo):
    """At the pitch point the relative velocity runs along the tooth: it makes
    the mean spiral angles of ISO 23509 (F.3: 49.998 and 38.609 deg) with the
    pitch-cone generatrices of pinion and gear."""
    d, asm = geo.design, geo.assembly
    p = asm.pitch_point
    v12 = asm.relative_velocity(p)
    v12 /= np.linalg.norm(v12)
    radial = (p - asm.pinion_origin) - ((p - asm.pinion_origin) @ asm.pinion_axis) * asm.pinion_axis
    radial /= np.linalg.norm(radial)
    gen1 = (
        math.sin(d.pinion_pitch_angle) * radial + math.cos(d.pinion_pitch_angle) * asm.pinion_axis
    )
    gen2 = np.array([math.sin(d.gear_pitch_angle), 0.0, math.cos(d.gear_pitch_angle)])
    assert math.degrees(math.acos(abs(v12 @ gen1))) == pytest.approx(49.998, abs=5e-4)
    assert math.degrees(math.acos(abs(v12 @ gen2))) == pytest.approx(38.609, abs=5e-4)
    # and the pitch point is at the mean pitch radii of both members
    assert np.linalg.norm(np.cross(asm.pinion_axis, p - asm.pinion_origin)) == pytest.approx(
        d.pinion_mean_pitch_radius, rel=1e-12
    )


@pytest.mark.parametrize("flank", ["drive", "coast"])
def test_gear_cutter_passes_mean_root_point_at_mean_spiral_angle(geo, flank):
    s = gear_settings_from_blank(geo.design, geo.gearset.blank, geo.gearset.cutter, flank)
    point = mean_root_point(geo.design)
    centre = cutter_to_cradle(s)[:3, 3]
    radius_vec = point - centre
    # the space centre line (nominal cutter radius) passes the mean root point
    assert np.linalg.norm(radius_vec) == pytest.approx(geo.design.cutter_radius, rel=1e-12)
    tangent = np.cross([0.0, 0.0, 1.0], radius_vec)
    tangent /= np.linalg.norm(tangent)
    assert math.degrees(math.acos(abs(tangent[0]))) == pytest.approx(
        math.degrees(geo.design.gear_mean_spiral_angle), abs=1e-9
    )


def test_gear_formate_settings_follow_the_blank(geo):
    s = geo.drive.gear_settings
    assert s.ratio_of_roll is None and s.tilt == 0.0
    assert s.machine_root_angle == geo.design.gear_root_angle
    assert s.blade_angle == geo.design.drive_pressure_angle and s.blade == "inside"
    assert geo.coast.gear_settings.blade == "outside"


def test_user_given_settings_are_read_in_si(tmp_path):
    text = open(load_gearset("iso23509_f3_13x42").source_file).read()
    text += """
[machine.pinion.drive]
radial_setting_mm = 43.0
cradle_angle_deg = -59.4
machine_root_angle_deg = 20.3
sliding_base_mm = 0.0
blank_offset_mm = 3.0
machine_centre_to_back_mm = -4.8
point_radius_mm = 62.1
blade_angle_deg = 13.6
blade = "outside"
ratio_of_roll = 2.49
modified_roll_c = 0.056
"""
    path = tmp_path / "given.toml"
    path.write_text(text)
    gs = read_gearset(path)
    s = gs.pinion_machine_drive
    assert s.radial_setting == pytest.approx(0.043)
    assert s.cradle_angle == pytest.approx(math.radians(-59.4))
    assert s.ratio_of_roll == 2.49 and s.modified_roll_c == 0.056
    assert s.edge_radius == 0.0 and s.tilt == 0.0  # defaults of keys not given
    assert gs.pinion_machine_coast is None and gs.gear_machine_drive is None


def test_unknown_setting_key_suggests_the_closest(tmp_path):
    text = open(load_gearset("iso23509_f3_13x42").source_file).read()
    text += "\n[machine.pinion.drive]\nradial_seting_mm = 43.0\n"
    path = tmp_path / "typo.toml"
    path.write_text(text)
    with pytest.raises(SpecError, match="radial_setting_mm"):
        read_gearset(path)


def test_synthesis_target_out_of_reach_names_the_targets():
    gs = load_gearset("iso23509_f3_13x42")
    gs = dataclasses.replace(gs, synthesis=SynthesisSpec(drive_path_angle=math.radians(150.0)))
    with pytest.raises(NoSurfaceSolutionError, match="path_angle_deg"):
        build_geometry(gs)


def test_presets_are_listed_and_load():
    names = list_gearsets()
    assert "iso23509_f3_13x42" in names
    with pytest.raises(SpecError, match="iso23509_f3_13x42"):
        load_gearset("iso23509_f3_13x4")


@pytest.mark.parametrize("flank", ["drive", "coast"])
def test_gear_cradle_settings_generate_the_exact_conjugate_pinion(geo, flank):
    """With the cradle playing the gear (cutter tilted by 90 deg - gear machine
    root angle, ratio of roll N2/N1) the generated pinion is the conjugate one:
    zero ease-off."""
    from contact.easeoff import ease_off
    from contact.machine import conjugate_pinion_settings, generating_motion
    from contact.surfaces import generated_pinion

    fp, asm = geo.flank(flank), geo.assembly
    gear_to_fixed = asm.gear_rotation(fp.gear_rotation)
    pinion_to_fixed = asm.pinion_rotation(fp.pinion_rotation)
    gear = fp.gear_surface.patch(*fp.gear_mean_parameters).transformed(gear_to_fixed)
    s, phase = conjugate_pinion_settings(
        fp.gear_settings, geo.design, gear_to_fixed, pinion_to_fixed, gear.r, gear.n, 5e-4
    )
    assert abs(s.ratio_of_roll) == pytest.approx(42 / 13, rel=1e-12)
    assert s.tilt == pytest.approx(0.5 * math.pi - fp.gear_settings.machine_root_angle, abs=1e-12)
    x1 = np.linalg.inv(pinion_to_fixed) @ np.append(gear.r, 1.0)
    local = np.linalg.inv(generating_motion(s, 0.0, phase)[0]) @ x1
    start = (-local[2] / math.cos(s.blade_angle), math.atan2(local[1], local[0]), 0.0)
    conj = dataclasses.replace(
        fp,
        pinion_settings=s,
        pinion_surface=generated_pinion(s, phase),
        pinion_mean_parameters=start,
    )
    em = ease_off(dataclasses.replace(geo, **{flank: conj}), flank)
    assert np.nanmax(np.abs(em.ease_off)) <= 0.01e-6


def test_sliding_the_cutter_along_its_axis_moves_only_its_tip(geo):
    """The slid cutter frame is the old one moved by d along z_c (exact, any roll), the
    blade cone stays: the flank point at blade length u + d / cos(alpha) is the old one
    at u, normal and roll included."""
    fp = geo.drive
    s, d = fp.pinion_settings, 0.4e-3
    slid = slide_cutter(s, d)
    for psi in (-0.2, 0.0, 0.13):
        np.testing.assert_allclose(
            generating_motion(slid, psi, fp.pinion_phase)[0],
            generating_motion(s, psi, fp.pinion_phase)[0] @ translation(0.0, 0.0, d),
            atol=1e-15,
        )
    u, v, psi = fp.pinion_mean_parameters
    old = fp.pinion_surface.evaluate(u, v, psi)
    new = generated_pinion(slid, fp.pinion_phase).evaluate(u + d / math.cos(s.blade_angle), v, psi)
    np.testing.assert_allclose(new.patch.r, old.patch.r, atol=1e-14)
    np.testing.assert_allclose(new.patch.n, old.patch.n, atol=1e-14)
    assert float(new.psi) == pytest.approx(float(old.psi), abs=1e-14)


@pytest.fixture(scope="module")
def classic(geo):
    """Untilted drive cutter on the cradle plane z_m = 0 (its tip plane), the pinion at
    machine root angle = blank root angle with the root apex at the machine centre (zero
    blank offset and sliding base, XD = root apex beyond the crossing point); the tip circle
    passes the mean root point at the pinion's mean spiral angle."""
    section = geo.pinion_section
    df = section.pitch_angle - section.dedendum_angle
    # the blank root line of the axial section: mean root point, root apex on the axis at
    # distance L from it
    rho_m, z_m = section.point(section.mean_cone_distance, -section.mean_dedendum)
    length = float(rho_m) / math.sin(df)
    apex = length * math.cos(df) - float(z_m)
    rp, beta = geo.drive.pinion_settings.point_radius, geo.design.pinion_mean_spiral_angle
    centre = (length - rp * math.sin(beta), rp * math.cos(beta))
    s = dataclasses.replace(
        geo.drive.pinion_settings,
        radial_setting=math.hypot(*centre),
        cradle_angle=math.atan2(centre[1], centre[0]),
        tilt=0.0,
        swivel=0.0,
        machine_root_angle=df,
        blank_offset=0.0,
        sliding_base=0.0,
        machine_centre_to_back=apex,
    )
    guess = (math.atan2(-centre[1], length - centre[0]), 0.0)
    return s, guess


def test_untilted_cutter_at_the_blank_root_angle_cuts_the_root_cone(geo, classic):
    """Classic root condition: the tip plane is the cradle plane, invariant under the cradle
    roll, tangent to the root cone along +x_m; its envelope on the work is that cone, so the
    blade tip cuts the blank root with the cone's normal at toe, mean and heel. Slid back by
    d, the tip plane cuts the cone offset by d: d / cos(theta_f) higher at fixed R."""
    s, guess = classic
    section, d = geo.pinion_section, 0.3e-3
    for cone_distance in (section.inner_cone_distance, None, section.outer_cone_distance):
        height, tilt, _ = generated_root(s, 0.0, geo.design, cone_distance, guess)
        assert abs(height) <= 1e-11
        np.testing.assert_allclose(tilt, 0.0, atol=1e-11)
        height, tilt, _ = generated_root(slide_cutter(s, -d), 0.0, geo.design, cone_distance, guess)
        assert height == pytest.approx(d / math.cos(section.dedendum_angle), abs=1e-11)
        np.testing.assert_allclose(tilt, 0.0, atol=1e-11)


@functools.cache
def _preset_geometry(name):
    return build_geometry(load_gearset(name), check=False)


@functools.cache
def _root_synthesis(name, flank):
    """The preset's pinion synthesized as build_geometry does, with the root conditions."""
    geo = _preset_geometry(name)
    fp, asm, gs = geo.flank(flank), geo.assembly, geo.gearset
    gear_to_fixed = asm.gear_rotation(fp.gear_rotation)
    pinion_to_fixed = asm.pinion_rotation(fp.pinion_rotation)
    gear = fp.gear_surface.patch(*fp.gear_mean_parameters).transformed(gear_to_fixed)
    start, phase = conjugate_pinion_settings(
        fp.gear_settings,
        geo.design,
        gear_to_fixed,
        pinion_to_fixed,
        gear.r,
        gear.n,
        gs.cutter.pinion_edge_radius,
    )
    settings, mean = synthesize_pinion(
        start,
        phase,
        gs.synthesis,
        asm,
        pinion_to_fixed,
        gear,
        gs.blank.pinion_teeth,
        geo.design.gear_pitch_angle,
        gs.synthesis.path_angle(flank),
        design=geo.design,
    )
    return geo, settings, mean


@pytest.mark.parametrize("flank", ["drive", "coast"])
@pytest.mark.parametrize("name", PRESETS)
def test_synthesized_blade_tip_cuts_the_blank_root_cone_at_the_mean_section(name, flank):
    """With the blank given, the blade tip cuts the mean section's root on the blank root
    cone (height within 10 um, the cut root tangent to the cone) and it is the lowest point of
    the fillet there; the local-synthesis conditions hold as without the root conditions:
    tangency, m21' of the TE parabola, ellipse length, path angle, and so the same
    mean-point curvatures."""
    geo, s, (u, v, psi) = _root_synthesis(name, flank)
    fp, target = geo.flank(flank), geo.gearset.synthesis
    height, tilt, (v_root, psi_root) = generated_root(
        s, fp.pinion_phase, geo.design, guess=(v, psi)
    )
    assert abs(height) <= 10e-6
    np.testing.assert_allclose(tilt, 0.0, atol=1e-6)
    # the fillet section at the mean cone distance: no edge-arc point below the tip
    surface = generated_pinion(s, fp.pinion_phase)
    section = geo.pinion_section
    gamma = np.linspace(0.0, fillet_range(s)[1], 9)
    _, _, arc = solve_cone_distance(
        surface, section, gamma, section.mean_cone_distance, v_root, psi_root, fillet=True
    )
    d = section.pitch_angle
    rho = np.hypot(arc.r[:, 0], arc.r[:, 1])
    arc_height = (rho - section.mean_cone_distance * math.sin(d)) / math.cos(d)
    assert np.all(arc_height + section.mean_dedendum >= height - 1e-9)
    # local synthesis at the mean point, as without the root conditions
    patch = surface.evaluate(u, v, psi).patch
    loc, gear = assert_local_synthesis_targets(geo, flank, patch)
    pinion = geo.pinion_point_in_fixed(flank, patch)
    eta = gear_path_angle(gear.r, gear.n, loc["gear_path_velocity"], geo.design.gear_pitch_angle)
    assert eta == pytest.approx(target.path_angle(flank), abs=1e-6)
    before = geo.pinion_point_in_fixed(
        flank, fp.pinion_surface.evaluate(*fp.pinion_mean_parameters).patch
    )
    np.testing.assert_allclose(
        principal_curvatures(pinion)[:2], principal_curvatures(before)[:2], rtol=1e-5
    )
