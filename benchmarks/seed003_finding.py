"""Benchmark: seed 003's finding — efficiency lowest in low-speed urban driving, NVH worst
in transient acceleration — reproduced on the full driveline and shown in one figure.

Seed 003 (Mohammadpour et al. 2014, Conclusions): "NVH performance deteriorates
during transient accelerative motion, which at high speeds improves the chance
of lubricant film formation and decreases transmission inefficiency. The
converse is true at low-speed steady-state driving conditions that form the
main part of the NEDC."

The script runs, or loads with ``--from LABEL=PATH``,

- ``seed003``: the default scenario (``seed003_acceleration``: 60 % WOT from
  5 mph, upshifts 2→3 at 3500 rpm and 3→4 at 3200 rpm) with its model set to
  the full driveline (``[model] kind = "driveline"`` with that kind's defaults,
  the model of the cycles' runs), as ``drivetrain run --vehicle FILE`` does
  with that table. The default scenario's 2-DOF torsional model has a constant
  friction coefficient and no mesh-acceleration channel, so its efficiency and
  NVH would not be comparable with the cycles' driveline runs;
- the cycles of ``--cycles`` (default ``nedc``; ``nedc wltc3b`` adds the WLTC),
  the built-in scenarios with the full driveline (as ``bench_cycle.py``),

cuts them into the driving parts of :data:`drivetrain.cycle_analysis.PARTS`
(:func:`~drivetrain.cycle_analysis.driving_parts`), checks the two statements
(:func:`~drivetrain.cycle_analysis.seed003_finding`) and writes

- ``OUT/seed003_finding.png``: efficiency, dynamic DTE RMS and mesh-acceleration
  RMS per part side by side (:func:`~drivetrain.cycle_analysis.plot_driving_parts`);
- ``OUT/seed003_finding.json``: the part definitions, the figures of every part,
  the verdicts with their rankings, and the runs (source, wall time);
- with ``--save-results``, ``OUT/<label>.nc`` of every run it made (reuse them
  with ``--from``).

It prints whether each statement holds, with the numbers.

Run: ``python benchmarks/seed003_finding.py [--cycles nedc wltc3b] [--from nedc=PATH ...]
[--out DIR]`` (wall time on one core: manoeuvre ≈ 1.5 min, NEDC ≈ 4 min, WLTC ≈ 6.5 min).
"""

from __future__ import annotations

import argparse
import json
import sys
import tempfile
import time
import warnings
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from drivetrain.cycle_analysis import (  # noqa: E402
    ACCELERATION_THRESHOLD,
    CYCLE_PARTS,
    LOW_SPEED_LIMIT,
    LOW_SPEED_URBAN,
    NVH_HIGHPASS_HZ,
    PARTS,
    TRANSIENT_ACCELERATION,
    driving_parts,
    plot_driving_parts,
    seed003_finding,
)
from drivetrain.result import Result  # noqa: E402
from drivetrain.simulation import Simulation  # noqa: E402
from scenarios import apply_vehicle_file, default_scenario_name, load_scenario  # noqa: E402
from scenarios.units import mps_to_kmh  # noqa: E402

#: Label of the seed 003 manoeuvre run.
MANOEUVRE = "seed003"
#: The table that puts the default scenario on the full driveline (a ``--vehicle`` file).
DRIVELINE_MODEL_TOML = '[model]\nkind = "driveline"\n'
#: Scale and format of each figure in the printed lines.
FORMATS = {
    "mesh_efficiency": (100.0, "{:.3f} %"),
    "dte_rms_m": (1e6, "{:.2f} µm"),
    "mesh_acceleration_rms_mps2": (1.0, "{:.1f} m/s²"),
}


def manoeuvre_scenario():
    """The default scenario (the seed 003 manoeuvre) on the full driveline model."""
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "driveline.toml"
        path.write_text(DRIVELINE_MODEL_TOML, encoding="utf-8")
        return apply_vehicle_file(load_scenario(default_scenario_name()), path)


def record(result: Result, source: str) -> dict:
    """What the JSON says about a run: where it came from, its status and times."""
    attrs = result.ds.attrs
    t = result.ds["t"].values
    wall = attrs.get("wall_s")
    return {
        "source": source,
        "scenario": attrs.get("scenario"),
        "model": attrs.get("model_kind"),
        "status": result.status,
        "simulated_s": float(t[-1] - t[0]),
        "wall_s": None if wall is None else round(float(wall), 1),
    }


def _entry(entry: dict | None, key: str) -> str:
    if entry is None:
        return "none"
    scale, fmt = FORMATS[key]
    return f"{entry['run']} {entry['part']} {fmt.format(scale * entry[key])}"


def report_lines(finding: dict) -> list[str]:
    """One line per statement: verdict and the numbers behind it."""
    lines = []
    for statement in finding.values():
        key = statement["figure"]
        verdict = {True: "HOLDS", False: "DOES NOT HOLD", None: "UNDECIDED"}[statement["holds"]]
        if "cycles" in statement:  # the phases of each cycle
            numbers = "; ".join(
                f"{run}: urban {100 * c['urban']:.3f} %, extra-urban {100 * c['extra_urban']:.3f} %"
                for run, c in statement["cycles"].items()
            )
            lines.append(f"{statement['statement']}: {verdict} ({numbers})")
            continue
        contrast = {True: "holds", False: "does not hold", None: "undecided"}
        extreme = "lowest" if key == "mesh_efficiency" else "highest"
        lines.append(
            f"{statement['statement']}: {verdict} — {extreme} of the named parts: "
            f"{_entry(statement['within'], key)}; of the other parts: "
            f"{_entry(statement['elsewhere'], key)}; seed 003's two-way contrast, against "
            f"{_entry(statement['opposite'], key)}: {contrast[statement['contrast_holds']]}; "
            f"in gear (no gear changes): {contrast[statement['holds_in_gear']]} "
            f"({_entry(statement['within_in_gear'], key)} against "
            f"{_entry(statement['elsewhere_in_gear'], key)})"
        )
    return lines


def part_lines(parts: dict) -> list[str]:
    """A table of every part's efficiency and NVH."""
    header = ("time [s]", "eff. [%]", "DTE [µm]", "acc. [m/s²]")
    lines = [f"{'run':8s} {'part':18s} " + " ".join(f"{h:>11s}" for h in header)]
    for run, by_part in parts.items():
        for part, figures in by_part.items():
            efficiency = figures["mesh_efficiency"]
            lines.append(
                f"{run:8s} {part:18s} {figures['duration_s']:11.1f} "
                f"{'—' if efficiency is None else f'{100 * efficiency:.3f}':>11s} "
                f"{1e6 * figures['dte_rms_m']:11.2f} {figures['mesh_acceleration_rms_mps2']:11.1f}"
            )
    return lines


def main(cycles=("nedc",), sources=None, out="results/seed003_finding", save_results=False):
    """Run or load the runs, write figure and JSON; the JSON content."""
    import matplotlib

    matplotlib.use("Agg")
    folder = Path(out)
    folder.mkdir(parents=True, exist_ok=True)
    sources = dict(sources or {})
    results, runs = {}, {}
    for label in dict.fromkeys([*cycles, MANOEUVRE, *sources]):
        if label in sources:
            results[label] = Result.load(sources[label])
            runs[label] = record(results[label], str(sources[label]))
        else:
            scenario = manoeuvre_scenario() if label == MANOEUVRE else load_scenario(label)
            with warnings.catch_warnings(record=True) as caught:
                warnings.simplefilter("always")
                results[label] = Simulation(scenario).run(progress=False)
            runs[label] = record(results[label], "run") | {
                "warnings": [str(w.message) for w in caught]
            }
            if save_results:
                results[label].save(folder / f"{label}.nc")
        print(f"{label}: {runs[label]}", file=sys.stderr)
    start = time.perf_counter()
    parts = driving_parts(results)
    finding = seed003_finding(parts)
    figure = plot_driving_parts(parts, finding)
    figure_path = folder / "seed003_finding.png"
    figure.savefig(figure_path, dpi=130)
    analysis_s = time.perf_counter() - start
    report = {
        "benchmark": "seed003_finding",
        "definitions": {
            "parts": PARTS,
            "low_speed_urban_parts": list(LOW_SPEED_URBAN),
            "transient_acceleration_parts": list(TRANSIENT_ACCELERATION),
            "cycle_phases": CYCLE_PARTS,
            "low_speed_limit_kmh": round(mps_to_kmh(LOW_SPEED_LIMIT), 6),
            "acceleration_threshold_mps2": ACCELERATION_THRESHOLD,
            "nvh_highpass_Hz": NVH_HIGHPASS_HZ,
            "mesh_efficiency": "1 - friction energy / pinion input energy over the samples "
            "where the pinion drives (input power > 0)",
        },
        "runs": runs,
        "analysis_s": round(analysis_s, 1),
        "figure": str(figure_path),
        "finding": finding,
        "parts": parts,
    }
    (folder / "seed003_finding.json").write_text(json.dumps(report, indent=1) + "\n")
    return report


def _source(text: str) -> tuple[str, Path]:
    label, sep, path = text.partition("=")
    if not sep or not label or not path:
        raise argparse.ArgumentTypeError(f"{text!r}: expected LABEL=PATH, e.g. nedc=result.nc")
    return label, Path(path)


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument(
        "--cycles",
        nargs="*",
        default=["nedc"],
        choices=sorted(CYCLE_PARTS),
        help="drive cycles to compare with the manoeuvre (default: nedc)",
    )
    parser.add_argument(
        "--from",
        dest="sources",
        type=_source,
        action="append",
        default=[],
        metavar="LABEL=PATH",
        help=f"load a saved driveline result instead of running it (labels: {MANOEUVRE}, "
        "the cycle names, or a new label)",
    )
    parser.add_argument("--out", default="results/seed003_finding", help="output folder")
    parser.add_argument(
        "--save-results", action="store_true", help="also save each run made as OUT/LABEL.nc"
    )
    args = parser.parse_args()
    report = main(args.cycles, dict(args.sources), args.out, args.save_results)
    print("\n".join(part_lines(report["parts"])))
    print("\n".join(report_lines(report["finding"])))
    print(f"figure: {report['figure']}")
