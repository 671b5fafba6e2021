"""Plots of the tooth contact a gear engineer expects: TE, stiffness, pattern, load share, pressure.

Every function draws on a given matplotlib ``Axes`` (or makes a figure) and
returns the axes; matplotlib is imported lazily. Inputs are the results of
:mod:`contact.tca` (:class:`~contact.tca.UnloadedTCA`) and
:mod:`contact.tables_builder` (:class:`~contact.tables_builder.FlankResults`,
:class:`~contact.tables_builder.AngleSolution`). Axes carry engineering units
(deg, µrad, µm, N/µm, mm, GPa); the data stay SI.

:func:`write_table_plots` writes the standard set for a computed table.
"""

from __future__ import annotations

import math
from os import PathLike
from pathlib import Path

import numpy as np

__all__ = [
    "plot_contact_pattern",
    "plot_load_share",
    "plot_pressure_map",
    "plot_stiffness",
    "plot_transmission_error",
    "write_table_plots",
]

_URAD = 1e6
_MM = 1e3


def _axes(ax, figsize=(6.4, 4.0)):
    import matplotlib.pyplot as plt

    if ax is None:
        _, ax = plt.subplots(figsize=figsize)
    return ax


def _torque_indices(results, torques) -> list[int]:
    if torques is None:
        n = results.torque.size
        return sorted({0, n // 3, (2 * n) // 3, n - 1})
    return [int(np.argmin(np.abs(results.torque - t))) for t in torques]


def plot_transmission_error(results, *, torques=None, tca=None, ax=None):
    """Unloaded and loaded transmission error [µrad of gear] over the pinion angle [deg].

    Parameters
    ----------
    results : FlankResults
    torques : sequence of float [N·m], optional
        Torque levels to draw (nearest tabulated; default: four spread levels).
    tca : UnloadedTCA, optional
        Adds the continuous TCA envelope (dashed) for comparison.
    ax : matplotlib Axes, optional
    """
    ax = _axes(ax)
    deg = np.degrees(results.angle)
    ax.plot(deg, -results.unloaded_te_loa / results.lambda_g * _URAD, "k-", lw=2, label="unloaded")
    if tca is not None:
        fine = np.linspace(results.angle[0], results.angle[-1] + np.diff(results.angle[:2])[0], 200)
        ax.plot(
            np.degrees(fine), tca.transmission_error(fine)["te"] * _URAD, "k--", lw=1, label="TCA"
        )
    for t in _torque_indices(results, torques):
        te = -results.loaded_te_loa[t] / results.lambda_g * _URAD
        ax.plot(deg, te, marker=".", label=f"loaded {results.torque[t]:g} N·m")
    ax.set_xlabel("pinion angle [deg]")
    ax.set_ylabel("TE = θg − (Np/Ng)θp [µrad]")
    ax.set_title(f"Transmission error, {results.flank} flank")
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    return ax


def plot_stiffness(results, *, torques=None, ax=None):
    """Secant mesh stiffness along the line of action [N/µm] over the pinion angle [deg]."""
    ax = _axes(ax)
    deg = np.degrees(results.angle)
    for t in _torque_indices(results, torques):
        ax.plot(deg, results.stiffness[t] * 1e-6, marker=".", label=f"{results.torque[t]:g} N·m")
    ax.set_xlabel("pinion angle [deg]")
    ax.set_ylabel("mesh stiffness [N/µm]")
    ax.set_title(f"Mesh stiffness, {results.flank} flank")
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    return ax


def plot_load_share(results, *, torque=None, ax=None):
    """Load share of each tooth pair over the pinion angle at one torque."""
    ax = _axes(ax)
    t = _torque_indices(results, None if torque is None else [torque])[-1]
    deg = np.degrees(results.angle)
    share = results.per_pair["load_share"][t]
    for k, label in enumerate(results.pair):
        if np.any(share[:, k] > 0):
            ax.plot(deg, share[:, k], marker=".", label=f"pair {label:+d}")
    ax.plot(
        deg,
        results.pairs_in_contact[t] / results.pairs_in_contact[t].max(),
        "k:",
        lw=1,
        label="pairs in contact (scaled)",
    )
    ax.set_xlabel("pinion angle [deg]")
    ax.set_ylabel("load share [-]")
    ax.set_ylim(0, 1.05)
    ax.set_title(f"Load sharing, {results.flank} flank, {results.torque[t]:g} N·m")
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    return ax


def _gear_outline(section, ax) -> None:
    big_r = np.linspace(section.inner_cone_distance, section.outer_cone_distance, 50)
    low = -section.dedendum(big_r) + section.clearance
    top = section.addendum(big_r)
    r = np.concatenate([big_r, big_r[::-1], big_r[:1]]) * _MM
    h = np.concatenate([low, top[::-1], low[:1]]) * _MM
    ax.plot(r, h, "k-", lw=1)
    ax.annotate("toe", (big_r[0] * _MM, top[0] * _MM), textcoords="offset points", xytext=(0, 4))
    ax.annotate(
        "heel", (big_r[-1] * _MM, top[-1] * _MM), textcoords="offset points", xytext=(-20, 4)
    )


def plot_contact_pattern(results, *, geometry, torque=None, tca=None, bins=(40, 16), ax=None):
    """Contact pattern on the gear flank: largest pressure over the mesh cycle [GPa].

    Parameters
    ----------
    results : FlankResults
    geometry : HypoidGeometry (keyword)
        For the gear flank's outline (active region in its axial section).
    torque : float [N·m], optional
        Torque level (nearest tabulated; default the largest).
    tca : UnloadedTCA, optional
        Adds the unloaded path of contact and the major axes of the contact
        ellipses at the elastic approach (the unloaded pattern).
    bins : (int, int)
        Raster along the face and the height.
    ax : matplotlib Axes, optional

    Notes
    -----
    The gear flank is drawn in its axial section: cone distance ``R`` from the
    toe to the heel, height ``h`` over the pitch cone.
    """
    ax = _axes(ax, figsize=(7.0, 3.6))
    t = _torque_indices(results, None if torque is None else [torque])[-1]
    section = geometry.gear_section
    cells = results.gear_pattern[t]
    r_edges = np.linspace(section.inner_cone_distance, section.outer_cone_distance, bins[0] + 1)
    top = section.addendum(r_edges).max()
    low = (-section.dedendum(r_edges) + section.clearance).min()
    h_edges = np.linspace(low, top, bins[1] + 1)
    raster = np.zeros(bins)
    i = np.clip(np.searchsorted(r_edges, cells[:, 0]) - 1, 0, bins[0] - 1)
    j = np.clip(np.searchsorted(h_edges, cells[:, 1]) - 1, 0, bins[1] - 1)
    np.maximum.at(raster, (i, j), cells[:, 2])
    shown = np.ma.masked_equal(raster.T, 0.0) / 1e9
    mesh = ax.pcolormesh(r_edges * _MM, h_edges * _MM, shown, cmap="inferno_r", shading="flat")
    ax.figure.colorbar(mesh, ax=ax, label="max pressure [GPa]")
    _gear_outline(section, ax)
    if tca is not None:
        path = tca.path
        on = path.on_flank
        ax.plot(
            path.gear_cone_coordinates[on, 0] * _MM,
            path.gear_cone_coordinates[on, 1] * _MM,
            "c-",
            lw=1.5,
            label="unloaded path",
        )
        ends = path.gear_major_ends[on] * _MM
        for end in ends[:: max(1, len(ends) // 12)]:
            ax.plot(end[:, 0], end[:, 1], "c-", lw=0.6)
        ax.legend(fontsize=8, loc="lower right")
    centre = results.pattern_centre()[t] * _MM
    ax.plot(*centre, "w+", ms=10, mew=2)
    mis = results.misalignment[t]
    note = "aligned" if mis.is_zero else "misaligned"
    ax.set_xlabel("gear cone distance R [mm] (toe → heel)")
    ax.set_ylabel("height h [mm]")
    ax.set_title(f"Contact pattern, {results.flank} flank, {results.torque[t]:g} N·m, {note}")
    return ax


def plot_pressure_map(model, solution, *, ax=None):
    """Pressure of every contact cell on the pinion flank at one angle and torque [GPa].

    Parameters
    ----------
    model : FlankModel
    solution : AngleSolution
        From :func:`contact.tables_builder.solve_angle`; the pairs' pressures
        are drawn on the same pinion flank (each pair is another pinion tooth).
    """
    ax = _axes(ax, figsize=(7.0, 3.6))
    rows, cols = model.cell_grid
    pressure = np.zeros(rows * cols)
    np.maximum.at(pressure, solution.cell, solution.contact.pressure)
    grid = np.ma.masked_equal(pressure.reshape(rows, cols), 0.0) / 1e9
    u = model.cells.u.reshape(rows, cols)[:, 0]
    v = model.cells.v.reshape(rows, cols)[0]
    mesh = ax.pcolormesh(v, u, grid, cmap="viridis", shading="nearest")
    ax.figure.colorbar(mesh, ax=ax, label="pressure [GPa]")
    fillet = np.interp(v, model.pinion.grid.length_parameters, model.pinion.generated_from)
    ax.plot(v, fillet, "r--", lw=1, label="fillet limit")
    ax.set_xlabel("pinion flank, toe → heel [-]")
    ax.set_ylabel("pinion flank, root → tip [-]")
    peak = solution.contact.max_pressure / 1e9
    ax.set_title(
        f"Pressure, {model.flank} flank, {abs(solution.torque):g} N·m, "
        f"{math.degrees(solution.angle):.2f} deg (max {peak:.2f} GPa)"
    )
    ax.legend(fontsize=8, loc="upper right")
    return ax


def write_table_plots(result, out_dir: str | PathLike, *, tca=None) -> list[Path]:
    """Write the standard plots of a computed table as PNG files.

    Parameters
    ----------
    result : TablesResult
        From :func:`contact.tables_builder.build_mesh_table`.
    out_dir : path
    tca : dict of UnloadedTCA, optional
        Per flank, to overlay the continuous TCA.

    Returns
    -------
    list of Path
        Per flank: ``te_<flank>.png`` (:func:`plot_transmission_error`),
        ``stiffness_<flank>.png`` (:func:`plot_stiffness`),
        ``load_share_<flank>.png`` and ``pattern_<flank>.png`` at the largest
        torque (:func:`plot_load_share`, :func:`plot_contact_pattern`) and
        ``pressure_<flank>.png`` (:func:`plot_pressure_map`) at the largest
        torque and the angle of its largest cell pressure, solved again there
        (one loaded contact, :func:`contact.tables_builder.solve_angle`).
    """
    import matplotlib

    matplotlib.use("Agg", force=False)
    import matplotlib.pyplot as plt

    from contact.tables_builder import solve_angle

    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    written = []
    for flank, results in result.flanks.items():
        model = result.models[flank]
        extra = None if tca is None else tca.get(flank)
        top = int(np.argmax(results.torque))
        peak = int(np.argmax(results.max_pressure[top]))
        solution = solve_angle(
            model,
            results.angle[peak],
            [model.sign * results.torque[top]],
            misalignment=results.misalignment[top],
        )[0]
        for name, draw, subject, kwargs in (
            ("te", plot_transmission_error, results, {"tca": extra}),
            ("stiffness", plot_stiffness, results, {}),
            ("load_share", plot_load_share, results, {}),
            ("pattern", plot_contact_pattern, results, {"geometry": model.geometry, "tca": extra}),
            ("pressure", plot_pressure_map, model, {"solution": solution}),
        ):
            fig, ax = plt.subplots(figsize=(7.0, 4.0))
            draw(subject, ax=ax, **kwargs)
            fig.tight_layout()
            path = out / f"{name}_{flank}.png"
            fig.savefig(path, dpi=110)
            plt.close(fig)
            written.append(path)
    return written
