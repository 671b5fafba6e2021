"""``drivetrain tables``: compute a gear set's MeshTable from its tooth geometry.

Usage::

    drivetrain tables GEARSET [--torques T ...] [--flank drive|coast|both]
                      [--misalignment FILE] [--full-load-torque T] [--angles N] [--out FILE]
                      [--no-plots]

writes the MeshTable (netCDF, ``source = "computed"``) to ``--out`` and, beside
it, ``tables-summary.json`` and the plots. The summary holds per flank and
torque the mean mesh stiffness, the stiffness per effective face width (along
the flank's own line of action), loaded and unloaded TE peak-to-peak, the
loaded contact ratio, the largest contact pressure and the wall time. The
plots (PNG, per flank; skipped with ``--no-plots``) are those of
:func:`contact.contact_plots.write_table_plots`: ``te_<flank>.png``
(unloaded and loaded TE over the pinion angle), ``stiffness_<flank>.png``
(mesh stiffness over the angle at several torques), ``load_share_<flank>.png``
(load share of each tooth pair at the largest torque), ``pattern_<flank>.png``
(contact pattern on the gear flank at the largest torque) and
``pressure_<flank>.png`` (pressure map on the pinion flank at the angle of the
largest pressure). Torques are pinion torque magnitudes in N·m (the only
engineering unit here is the CLI's own: N·m is SI); they and the misalignment
file are checked before the (minutes-long) computation starts. A MeshTable
holds both flanks and needs two torque levels; with ``--flank drive`` or
``coast`` the file holds that flank's variables as a plain dataset (for
inspection and benchmarks, not loadable as a MeshTable).
"""

from __future__ import annotations

import argparse
import json
import sys
import time
import warnings
from pathlib import Path

__all__ = ["DEFAULT_TORQUES_NM", "register"]

#: Default pinion torque levels [N·m] (those of the shipped 13x36 tables).
DEFAULT_TORQUES_NM = (0.0, 25.0, 50.0, 100.0, 200.0, 350.0, 500.0, 750.0, 1000.0)


def register(subparsers) -> None:
    """Add the ``tables`` subcommand to the ``drivetrain`` parser's subparsers."""
    tables = subparsers.add_parser(
        "tables",
        help="compute a gear set's MeshTable (TCA, FE tooth compliance, loaded TCA)",
        description=__doc__.split("Usage::")[0].strip(),
    )
    tables.add_argument("gearset", help="gear-set preset name or path to a gear-set TOML")
    tables.add_argument(
        "--torques",
        type=float,
        nargs="+",
        default=list(DEFAULT_TORQUES_NM),
        metavar="T",
        help="pinion torque magnitudes in N·m, increasing (default: %(default)s)",
    )
    tables.add_argument(
        "--flank", choices=("drive", "coast", "both"), default="both", help="flanks to compute"
    )
    tables.add_argument(
        "--misalignment",
        type=Path,
        default=None,
        metavar="FILE",
        help="misalignment vs torque, TOML or CSV in the layout of seed 000 table 1 "
        "(forward rows for the drive flank, reverse rows for the coast flank)",
    )
    tables.add_argument(
        "--full-load-torque",
        type=float,
        default=None,
        metavar="T",
        help="pinion torque in N·m of 100 %% load, for misalignment rows given as load_percent",
    )
    tables.add_argument(
        "--angles", type=int, default=None, metavar="N", help="pinion angles per mesh period (32)"
    )
    tables.add_argument(
        "--out",
        type=Path,
        default=None,
        metavar="FILE",
        help="output netCDF file (default: results/tables/<gearset>_computed.nc)",
    )
    tables.add_argument(
        "--no-plots",
        action="store_true",
        help="write no plots (default: per flank, te_<flank>.png (unloaded and loaded TE), "
        "stiffness_<flank>.png (mesh stiffness vs angle at several torques), "
        "load_share_<flank>.png, pattern_<flank>.png (gear-flank contact pattern) and "
        "pressure_<flank>.png (pinion-flank pressure map) beside the table and "
        "tables-summary.json)",
    )
    tables.add_argument("--quiet", action="store_true", help="no progress output")
    tables.set_defaults(func=_cmd_tables)


def _cmd_tables(args: argparse.Namespace) -> int:
    from contact.contact_plots import write_table_plots
    from contact.errors import SpecError
    from contact.gearsets import load_gearset
    from contact.misalignment import read_misalignment_table
    from contact.tables_builder import (
        EdgeContactWarning,
        LineContactWarning,
        TableSettings,
        build_mesh_table,
        check_misalignment,
        torque_levels,
    )

    flanks = ("drive", "coast") if args.flank == "both" else (args.flank,)
    torques = torque_levels(args.torques, flanks, key="--torques")
    misalignment = None
    if args.misalignment is not None:
        misalignment = read_misalignment_table(
            args.misalignment, full_load_torque=args.full_load_torque
        )
        try:
            check_misalignment(misalignment, torques, flanks)
        except SpecError as err:
            where = "" if str(args.misalignment) in str(err) else f" {args.misalignment}"
            raise SpecError(f"--misalignment{where}: {err}") from None
    gearset = load_gearset(args.gearset)
    settings = TableSettings() if args.angles is None else TableSettings(angles=args.angles)
    out = args.out or Path("results") / "tables" / f"{gearset.name}_computed.nc"
    out.parent.mkdir(parents=True, exist_ok=True)

    def progress(flank: str, done: int, total: int) -> None:
        if not args.quiet:
            print(f"\r{flank}: angle {done}/{total}", end="" if done < total else "\n", flush=True)

    start = time.perf_counter()
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", EdgeContactWarning)
        warnings.simplefilter("always", LineContactWarning)
        result = build_mesh_table(
            gearset,
            torques,
            flanks=flanks,
            misalignment=misalignment,
            settings=settings,
            progress=progress,
        )
    for warning in caught:
        print(f"warning: {warning.message}", file=sys.stderr)
    if result.table is not None:
        result.table.save(out)
    else:
        result.dataset.to_netcdf(out, engine="h5netcdf")
        print(f"note: {out} holds the {flanks[0]} flank only (not a MeshTable; use --flank both)")
    plots = [] if args.no_plots else write_table_plots(result, out.parent)
    summary = {
        **result.summary,
        "wall_s": time.perf_counter() - start,
        "table": str(out),
        "plots": [str(path) for path in plots],
    }
    summary_path = out.parent / "tables-summary.json"
    summary_path.write_text(json.dumps(summary, indent=2) + "\n")
    print(_format(summary))
    extra = f" and {len(plots)} plots" if plots else ""
    print(f"wrote {out}, {summary_path}{extra} in {summary['wall_s']:.1f} s")
    return 0


def _format(summary: dict) -> str:
    radii = ", ".join(
        f"{flank} {radius * 1e3:.3f} mm" for flank, radius in summary["rotation_radius_m"].items()
    )
    lines = [
        f"{summary['gearset']}: lambda_p = {summary['lambda_p_m'] * 1e3:.3f} mm (mean-point "
        f"rotation radius: {radii}), b_eff = {summary['effective_face_width_m'] * 1e3:.2f} mm"
    ]
    for flank, rows in summary["flanks"].items():
        for row in rows:
            lines.append(
                f"  {flank:5s} {row['torque_Nm']:7.1f} N·m: k = "
                f"{row['stiffness_per_face_width_N_per_mm_um']:5.2f} N/(mm·µm), loaded TE p-p "
                f"{row['loaded_te_peak_to_peak_rad'] * 1e6:6.2f} µrad, contact ratio "
                f"{row['contact_ratio_loaded']:.2f}, p_max {row['max_pressure_Pa'] / 1e9:.2f} GPa"
                + "".join(
                    f", {kind} contact at {row[f'{kind}_contact_angles']} angles"
                    for kind in ("edge", "line")
                    if row[f"{kind}_contact_angles"]
                )
            )
    return "\n".join(lines)
