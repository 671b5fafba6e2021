"""Regenerate the packaged computed MeshTable(s) after checking them against issue 4's acceptance.

For each gear set (default: the 13x36 light-van pair of seed 003) the script
computes the MeshTable with :func:`contact.tables_builder.build_mesh_table`
(both flanks, default settings, torques 0-1000 N·m) and writes it to
``contact/tables/<gearset>.nc`` (the gear set's default table) only when these checks pass:

1. the conjugate pinion meshes with zero unloaded TE (< 1e-3 arcsec), both flanks;
2. the table's unloaded TE follows the continuous TCA of the same pinion flank
   (with the gear set's ``[relief]``, :class:`contact.tables_builder.RelievedPinion`)
   within 8 % of its peak-to-peak (the contact cells' discretisation);
3. the mean mesh stiffness per effective face width at the nominal torque lies
   in 10–30 N/(mm·µm) (ISO 10300: about 20);
4. mean stiffness, loaded contact ratio and loaded pattern area rise with the
   torque (seed 001's trend table);
5. the torsional model at very low speed reproduces the table's loaded TE
   within 1 % (DESIGN's quasi-static consistency rule).

Seed 000's contact-pattern table (misalignment moves the pattern to the toe
under forward load, to the heel under reverse load) is evaluated and printed
but does not gate: it concerns the misaligned mounting, not this aligned table,
and is not reproduced on the 13x36 preset (see the issue-4 report).

Run from the repository root::

    OPENBLAS_NUM_THREADS=1 python benchmarks/regenerate_default_tables.py [GEARSET ...]

(about 40 s per gear set with a cold FE cache). Exit status 1 when a check fails.
"""

from __future__ import annotations

import argparse
import sys
import time
import warnings
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from contact.gearsets import load_gearset  # noqa: E402
from contact.misalignment import seed000_table1  # noqa: E402
from contact.surfaces import build_geometry, conjugate_pinion  # noqa: E402
from contact.tables_builder import (  # noqa: E402
    EdgeContactWarning,
    RelievedPinion,
    TableSettings,
    build_mesh_table,
    compute_flank,
)
from contact.tca import unloaded_tca  # noqa: E402

TORQUES = [0.0, 25.0, 50.0, 100.0, 200.0, 350.0, 500.0, 750.0, 1000.0]  # pinion [N·m]
NOMINAL = 500.0  # [N·m]
ARCSEC = np.pi / 648000.0


def _quasi_static_error(table, torque: float) -> float:
    """Largest |DTE - loaded TE| of a slow constant-torque run, relative to the mean loaded TE."""
    from drivetrain.simulation import run_model
    from drivetrain.torsional import (
        IntegrationSettings,
        TorsionalInputs,
        TorsionalModel,
        TorsionalParameters,
        static_state,
    )

    params = TorsionalParameters(
        pinion_inertia=1.734e-3,  # seed 003 table 1
        gear_inertia=5.81e-2,
        lambda_p=table.lambda_p,
        lambda_g=table.lambda_g,
        pinion_teeth=table.pinion_teeth,
        gear_teeth=table.gear_teeth,
        damping_ratio=0.1,
    )
    inputs = TorsionalInputs(torque, torque * table.lambda_g / table.lambda_p)
    model = TorsionalModel(
        params,
        table,
        lambda t, state: inputs,
        static_state(params, table, torque, 1.0),
        IntegrationSettings(step_s=2e-5, store_period_s=1e-3),
    )
    ds = run_model(model, 0.5).ds
    expected = table.evaluate(ds.pinion_angle.values, torque)["loaded_te_loa"]
    return float(np.max(np.abs(ds.dte.values - expected)) / np.mean(np.abs(expected)))


def check(name: str) -> tuple[dict, object]:
    """Compute the table of a gear set and evaluate the checks; returns (checks, result)."""
    geometry = build_geometry(load_gearset(name))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", EdgeContactWarning)
        result = build_mesh_table(name, TORQUES, settings=TableSettings(), geometry=geometry)
    ds = result.table.dataset
    checks: dict = {}
    for flank in ("drive", "coast"):
        fp = geometry.flank(flank)
        conj = unloaded_tca(
            geometry,
            flank,
            pinion_surface=conjugate_pinion(geometry, flank),
            start=fp.gear_mean_parameters,
            max_roll=0.75,
        ).path
        te = np.abs(conj.transmission_error[conj.on_flank]).max() / ARCSEC
        checks[f"{flank}: conjugate pair max |TE| = {te:.2e} arcsec < 1e-3"] = te < 1e-3
        # the TCA of the pinion flank the table's cells describe: with the gear set's [relief]
        pinion = fp.pinion_surface
        if geometry.gearset.relief is not None:
            pinion = RelievedPinion(pinion, geometry.gearset.relief, geometry.pinion_section)
        tca = unloaded_tca(geometry, flank, pinion_surface=pinion)
        reference = tca.transmission_error(ds.angle.values)["te"]
        error = np.abs(ds.unloaded_te.sel(flank=flank).values - reference).max()
        share = error / np.ptp(reference)
        checks[f"{flank}: unloaded TE vs TCA {100 * share:.1f} % of p-p < 8 %"] = share < 0.08
        rows = {row["torque_Nm"]: row for row in result.summary["flanks"][flank]}
        k = rows[NOMINAL]["stiffness_per_face_width_N_per_mm_um"]
        checks[f"{flank}: k/b_eff at {NOMINAL:g} N·m = {k:.2f} N/(mm·µm) in [10, 30]"] = (
            10 <= k <= 30
        )
        r = result.flanks[flank]
        loaded = r.torque > 0
        trends = (
            np.all(np.diff(r.stiffness[loaded].mean(axis=1)) > 0)
            and np.all(np.diff(r.pairs_in_contact[loaded].mean(axis=1)) >= 0)
            and np.all(np.diff(r.pattern_area(result.models[flank].cells.area)[loaded]) > 0)
        )
        checks[f"{flank}: stiffness, contact ratio and pattern rise with torque"] = bool(trends)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", EdgeContactWarning)
            moved = compute_flank(
                result.models[flank], [NOMINAL], misalignment=seed000_table1(1000.0)
            )
        t = list(r.torque).index(NOMINAL)
        shift = (moved.pattern_centre()[0, 0] - r.pattern_centre()[t, 0]) * 1e3
        wanted = "toe" if flank == "drive" else "heel"
        print(
            f"  info: {flank}: seed 000 table 1 at {NOMINAL:g} N·m moves the pattern "
            f"{shift:+.2f} mm along the face (seed 000: towards the {wanted})"
        )
    error = _quasi_static_error(result.table, NOMINAL)
    checks[f"quasi-static DTE vs loaded TE {100 * error:.3f} % < 1 %"] = error < 0.01
    return checks, result


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("gearsets", nargs="*", default=["mohammadpour2014_13x36"])
    args = parser.parse_args(argv)
    status = 0
    for name in args.gearsets:
        start = time.perf_counter()
        print(f"{name}:")
        checks, result = check(name)
        for text, ok in checks.items():
            print(f"  {'pass' if ok else 'FAIL'}: {text}")
        if all(checks.values()):
            path = ROOT / "contact" / "tables" / f"{name}.nc"
            result.table.save(path)
            print(
                f"  wrote {path.relative_to(ROOT)} ({result.table.content_hash[:12]}) in "
                f"{time.perf_counter() - start:.1f} s"
            )
        else:
            print("  not written: a check failed")
            status = 1
    return status


if __name__ == "__main__":
    sys.exit(main())
