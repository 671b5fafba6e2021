"""NVH and efficiency along a drive cycle: per phase, per driving mode, and one figure.

A driveline result of a whole cycle is cut two ways:

- by the **phases** of the cycle (NEDC: four ECE-15 urban cycles and the
  EUDC; WLTC: low, medium, high, extra high), the unit the regulations report;
- by **driving mode** of the target trace: standstill, acceleration, cruise,
  deceleration, and declutched (gear changes and coasting in neutral, where
  the backlash is crossed) (:func:`driving_modes`), the unit in which seed 003
  states its finding — the transmission is least efficient at the low speeds of urban
  driving, while its DTE and vibration are largest in the accelerations.

For each part: RMS of the dynamic DTE and of the mesh-point acceleration
(their fluctuation above :data:`NVH_HIGHPASS_HZ`, i.e. without the
quasi-static deflection that follows the torque), mesh friction loss and
positive wheel energy (from the work integrals the model carries with the
motion), positive pinion input energy and mean mesh efficiency
(energy-weighted over the driving samples). :func:`cycle_summary` adds these and the
quasi-static cross-check to the run summary; :func:`plot_nvh_efficiency`
draws NVH and efficiency side by side along the cycle.

Several runs (cycles and the seed 003 manoeuvre) are compared by **driving
part** (:data:`PARTS`): each cycle's urban and extra-urban phase, steady
driving below and above :data:`LOW_SPEED_LIMIT`, the accelerations and
decelerations of the trace in gear, the declutched samples, and the whole run
(:func:`driving_parts`). :func:`seed003_finding` checks the seed's conclusion
on them — mean mesh efficiency lowest in low-speed (urban) steady driving, DTE
and mesh-acceleration RMS highest in transient accelerative motion — and
:func:`plot_driving_parts` shows both in one figure.

RMS values from decimated (point-sampled) channels are unbiased estimates of
the RMS at full rate as long as the sampling is not locked to the mesh
(the mesh frequency varies along a cycle); spectra need full-rate windows.

References
----------
.. [1] Mohammadpour M et al. (2014) Proc IMechE K 228(1):19–33 (seed 003):
   inefficiency (Fig. 11 text), the NEDC vs off-cycle finding (Conclusions).
.. [2] UNECE Regulation No. 83, Annex 4a, Appendix 1: the NEDC's Part One
   (urban, four ECE-15 cycles, up to 50 km/h) and Part Two (extra-urban, EUDC).
.. [3] UN GTR No. 15 (WLTP), Annex 1: the WLTC phases Low, Medium, High, Extra High.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from drivetrain.analysis import AnalysisInputError, remove_trend, sampling_rate
from scenarios.units import kmh_to_mps, mps_to_kmh

__all__ = [
    "ACCELERATION_THRESHOLD",
    "CYCLE_PARTS",
    "DRIVE_PARTS",
    "IN_GEAR_PARTS",
    "LOW_SPEED_LIMIT",
    "LOW_SPEED_URBAN",
    "MODES",
    "NVH_HIGHPASS_HZ",
    "PARTS",
    "PART_CHANNELS",
    "TRANSIENT_ACCELERATION",
    "cycle_summary",
    "decimated",
    "driving_modes",
    "driving_parts",
    "part_figures",
    "plot_driving_parts",
    "plot_nvh_efficiency",
    "seed003_finding",
    "window_series",
]

#: Driving modes of :func:`driving_modes`.
MODES = ("standstill", "acceleration", "cruise", "deceleration", "declutched")
#: Target acceleration separating acceleration/deceleration from cruise [m/s²].
ACCELERATION_THRESHOLD = 0.1
#: Target speed below which the vehicle stands [m/s].
STANDSTILL_SPEED = 0.1
#: High-pass corner for the dynamic DTE and acceleration [Hz]: below the
#: 2nd engine order at idle (27 Hz), above the driveline shuffle (2–8 Hz).
NVH_HIGHPASS_HZ = 20.0
#: Averaging window of the NVH and efficiency series along the cycle [s].
WINDOW_S = 1.0
#: Least driving pinion input energy of a window with an efficiency value [J].
MIN_WINDOW_INPUT_J = 100.0
#: Target speed up to which steady driving is low-speed (urban) [m/s]: 50 km/h,
#: the top speed of the ECE-15 urban cycle [2] and the usual urban speed limit.
LOW_SPEED_LIMIT = kmh_to_mps(50.0)
#: The urban and the extra-urban phase of the shipped cycles (phase names of
#: their ``scenarios/data/cycles/cycles.toml`` entries) [2, 3].
CYCLE_PARTS = {
    "nedc": {"urban": "udc", "extra_urban": "eudc"},
    "wltc3b": {"urban": "low", "extra_urban": "extra_high"},
}
#: Driving parts of :func:`driving_parts` (standstill excluded from each), in
#: the order of the figure: name -> definition.
PARTS = {
    "urban": "the cycle's urban phase (NEDC: UDC, the four ECE-15 cycles; WLTC: Low)",
    "low_speed_cruise": (
        f"steady driving in gear at low speed: |target acceleration| <= "
        f"{ACCELERATION_THRESHOLD:g} m/s², target speed up to {mps_to_kmh(LOW_SPEED_LIMIT):g} km/h"
    ),
    "extra_urban": "the cycle's extra-urban phase (NEDC: EUDC; WLTC: Extra High)",
    "high_speed_cruise": (
        f"steady driving in gear above {mps_to_kmh(LOW_SPEED_LIMIT):g} km/h: "
        f"|target acceleration| <= "
        f"{ACCELERATION_THRESHOLD:g} m/s²"
    ),
    "acceleration": (
        f"accelerations in gear (clutch transmitting): a cycle's target acceleration > "
        f"{ACCELERATION_THRESHOLD:g} m/s²; a manoeuvre (accelerating throughout) in gear"
    ),
    "manoeuvre": "the whole run of a manoeuvre (no drive cycle), its gear changes included",
    "deceleration": (
        f"decelerations of the target trace in gear: target acceleration < "
        f"-{ACCELERATION_THRESHOLD:g} m/s², clutch transmitting"
    ),
    "declutched": "moving with the clutch open: gear changes, coasting in neutral",
    "cycle": "the whole cycle",
}
#: Seed 003's "low-speed steady-state driving conditions that form the main part
#: of the NEDC" [1], where it finds the transmission least efficient.
LOW_SPEED_URBAN = ("urban", "low_speed_cruise")
#: Its "transient accelerative motion" [1], where it finds NVH worst.
TRANSIENT_ACCELERATION = ("acceleration", "manoeuvre")
#: Parts driven in gear with the clutch transmitting and the trace in one state
#: (steady, accelerating or decelerating): the phases, the whole manoeuvre and
#: the declutched samples mix states, gear changes and coasting in neutral.
IN_GEAR_PARTS = ("low_speed_cruise", "high_speed_cruise", "acceleration", "deceleration")
#: Parts in which the engine drives the mesh, so that an efficiency of the
#: pinion input is defined (in decelerations and declutched the wheels drive it).
DRIVE_PARTS = tuple(part for part in PARTS if part not in ("deceleration", "declutched"))
#: Channels :func:`driving_parts` reads (those of a driveline result).
PART_CHANNELS = (
    "target_speed",
    "clutch",
    "dte",
    "mesh_acceleration",
    "pinion_torque",
    "pinion_speed",
    "friction_power",
    "friction_work",
    "wheel_work",
)


def driving_modes(target_speed, target_acceleration, clutch=None) -> np.ndarray:
    """Driving mode of each sample of a target trace.

    Parameters
    ----------
    target_speed : array [m/s]
    target_acceleration : array [m/s²]
    clutch : array [-], optional
        Transmitted fraction of the clutch capacity (0: open).

    Returns
    -------
    ndarray of str
        ``"standstill"`` (speed below 0.1 m/s), ``"declutched"`` (moving with
        the clutch open: gear changes, coasting in neutral), else
        ``"acceleration"`` / ``"deceleration"`` (beyond
        ±:data:`ACCELERATION_THRESHOLD`) or ``"cruise"``.
    """
    v = np.asarray(target_speed, dtype=float)
    a = np.asarray(target_acceleration, dtype=float)
    mode = np.full(v.shape, "cruise", dtype=object)
    mode[a > ACCELERATION_THRESHOLD] = "acceleration"
    mode[a < -ACCELERATION_THRESHOLD] = "deceleration"
    if clutch is not None:
        mode[np.asarray(clutch) == 0.0] = "declutched"
    mode[(v < STANDSTILL_SPEED) & (np.abs(a) <= ACCELERATION_THRESHOLD)] = "standstill"
    return mode.astype(str)


def decimated(ds, rate=None):
    """The samples of a result on its decimated grid (full-rate windows thinned out).

    Statistics along a cycle use these uniform samples; a result without the
    ``store_rate_Hz`` attribute is returned as it is.

    Parameters
    ----------
    ds : xarray.Dataset
    rate : float [Hz], optional
        Thin further to the instants that are multiples of ``1/rate`` (a
        divisor of the store rate); default: the store rate.
    """
    store_rate = ds.attrs.get("store_rate_Hz")
    if store_rate is None:
        return ds
    k = ds["t"].values * float(store_rate if rate is None else rate)
    return ds.isel(t=np.flatnonzero(np.abs(k - np.round(k)) < 1e-6))


def _dynamic(ds, name: str) -> np.ndarray:
    """A channel's fluctuation above :data:`NVH_HIGHPASS_HZ` (uniform samples assumed)."""
    t = ds["t"].values
    x = ds[name].values
    fs = sampling_rate(t, rtol=0.5)
    if x.size < 30 or fs <= 2.5 * NVH_HIGHPASS_HZ:
        return remove_trend(x, "mean")
    return remove_trend(x, "highpass", fs=fs, cutoff=NVH_HIGHPASS_HZ)


def _weights(t: np.ndarray) -> np.ndarray:
    return np.gradient(t) if t.size > 1 else np.ones_like(t)


def part_figures(ds, mask, dte=None, acceleration=None) -> dict:
    """NVH and energy figures of the samples selected by ``mask``.

    Parameters
    ----------
    ds : xarray.Dataset
        A driveline result.
    mask : array of bool
    dte, acceleration : array, optional
        Dynamic DTE [m] and mesh acceleration [m/s²] (computed if omitted).

    Returns
    -------
    dict
        ``duration_s``, ``dte_rms_m``, ``mesh_acceleration_rms_mps2``,
        ``axle_loss_J``, ``pinion_input_energy_J``, ``mesh_efficiency``
        (None without driving), ``cycle_energy_wheel_J``; None where empty.
    """
    dte = _dynamic(ds, "dte") if dte is None else dte
    acceleration = _dynamic(ds, "mesh_acceleration") if acceleration is None else acceleration
    t = ds["t"].values
    w = _weights(t) * np.asarray(mask, dtype=bool)
    if not w.any():
        return dict.fromkeys(
            (
                "duration_s",
                "dte_rms_m",
                "mesh_acceleration_rms_mps2",
                "axle_loss_J",
                "pinion_input_energy_J",
                "mesh_efficiency",
                "cycle_energy_wheel_J",
            )
        )
    p_in = ds["pinion_torque"].values * ds["pinion_speed"].values
    driving = p_in > 0.0
    friction = ds["friction_power"].values
    w_in = float(np.sum((w * p_in)[driving]))
    selected = np.asarray(mask, dtype=bool)
    return {
        "duration_s": float(w.sum()),
        "dte_rms_m": float(np.sqrt(np.sum(w * dte**2) / w.sum())),
        "mesh_acceleration_rms_mps2": float(np.sqrt(np.sum(w * acceleration**2) / w.sum())),
        "axle_loss_J": _work(ds, "friction_work", selected),
        "pinion_input_energy_J": w_in,
        "mesh_efficiency": (1.0 - float(np.sum((w * friction)[driving])) / w_in)
        if w_in > 0
        else None,
        "cycle_energy_wheel_J": _work(ds, "wheel_work", selected),
    }


def _work(ds, name: str, mask) -> float:
    """Work of an accumulated-work channel over the samples of ``mask`` (each sample
    carries the increment since the one before, integrated exactly with the motion)."""
    increments = np.diff(ds[name].values, prepend=ds[name].values[0])
    return float(np.sum(increments[mask]))


def _target_acceleration(ds) -> np.ndarray:
    """Slope of the target speed (the cycle's 1 Hz segments)."""
    return np.gradient(ds["target_speed"].values, ds["t"].values)


def _cycle(ds):
    """The drive cycle of the scenario in a result (None for a manoeuvre)."""
    from scenarios import parse_scenario

    scenario = parse_scenario(ds.attrs["scenario_toml"])
    return getattr(scenario.drive, "cycle", None)


def _phases(ds, phases):
    if phases is not None:
        return dict(phases)
    cycle = _cycle(ds)
    return {} if cycle is None else {p.name: (p.start, p.end) for p in cycle.phases}


def _in_window(t: np.ndarray, start: float, end: float) -> np.ndarray:
    """Samples of the window (start, end]: each sample carries the interval ending at it."""
    return (t > start) & (t <= end)


def cycle_summary(result, quasi_static=None, phases=None) -> dict:
    """The run summary with the cycle figures and the quasi-static cross-check.

    Parameters
    ----------
    result : drivetrain.result.Result
        A driveline result (:mod:`drivetrain.driveline`).
    quasi_static : drivetrain.quasistatic.QuasiStaticResult, optional
        The backward-facing path of the same scenario.
    phases : dict of str to (float, float), optional
        Default: the cycle's phases from the scenario in the result.

    Returns
    -------
    dict
        :meth:`Result.summary` plus ``cycle_energy_wheel_J`` (positive
        half-shaft work), ``axle_loss_J`` (mesh friction), ``mesh_efficiency_mean``
        (energy-weighted over driving), ``energy_balance_residual`` of the
        driveline balance, ``dte_dynamic_rms_m`` and ``mesh_acceleration_rms_mps2``
        of the whole run, ``phases`` and ``modes`` (:func:`part_figures` each;
        their ``dte_rms_m`` is that of the dynamic DTE, while the top-level
        ``dte_rms_m`` of :meth:`Result.summary` includes the static deflection)
        and, with a
        quasi-static result, ``quasi_static`` with its energies and the relative
        differences ``wheel_energy_difference`` and ``axle_loss_difference``
        ((dynamic − quasi-static)/quasi-static; None where the quasi-static
        figure is zero and the difference is undefined, e.g. a run that ends
        in the idle start of a cycle).
    """
    ds = decimated(result.ds)
    summary = result.summary()
    dte = _dynamic(ds, "dte")
    acceleration = _dynamic(ds, "mesh_acceleration")
    t = ds["t"].values
    whole = part_figures(ds, np.ones(t.size, dtype=bool), dte, acceleration)
    summary.update(
        cycle_energy_wheel_J=whole["cycle_energy_wheel_J"],
        axle_loss_J=whole["axle_loss_J"],
        mesh_efficiency_mean=whole["mesh_efficiency"],
        dte_dynamic_rms_m=whole["dte_rms_m"],
        mesh_acceleration_rms_mps2=whole["mesh_acceleration_rms_mps2"],
        energy_balance_residual=ds.attrs.get("energy_relative_residual"),
        skipped_standstill_s=ds.attrs.get("skipped_standstill_s"),
    )
    summary["phases"] = {
        name: part_figures(ds, _in_window(t, a, b), dte, acceleration)
        for name, (a, b) in _phases(ds, phases).items()
    }
    modes = driving_modes(ds["target_speed"].values, _target_acceleration(ds), ds["clutch"].values)
    summary["modes"] = {mode: part_figures(ds, modes == mode, dte, acceleration) for mode in MODES}
    if quasi_static is not None:
        end = float(t[-1])
        qs_wheel = quasi_static.wheel_energy(end=end)
        qs_loss = quasi_static.axle_loss(end=end)
        summary["quasi_static"] = {
            "cycle_energy_wheel_J": qs_wheel,
            "axle_loss_J": qs_loss,
            "mesh_efficiency_mean": quasi_static.mesh_efficiency(end=end),
            "wheel_energy_difference": _relative(whole["cycle_energy_wheel_J"], qs_wheel),
            "axle_loss_difference": _relative(whole["axle_loss_J"], qs_loss),
        }
    return summary


def _relative(value, reference):
    return (value - reference) / reference if reference else None


def window_series(ds, window_s: float = WINDOW_S) -> dict[str, np.ndarray]:
    """NVH and efficiency in consecutive windows along the cycle (decimated samples).

    Returns
    -------
    dict of str to ndarray
        ``t`` (window centres) [s], ``speed`` [m/s] and ``target_speed``
        [m/s] (means), ``dte_rms`` [m], ``acceleration_rms`` [m/s²],
        ``mesh_efficiency`` [-] (NaN without driving input), ``gear``.
    """
    ds = decimated(ds)
    t = ds["t"].values
    dte = _dynamic(ds, "dte")
    acceleration = _dynamic(ds, "mesh_acceleration")
    edges = np.arange(t[0], t[-1] + window_s, window_s)
    index = np.clip(np.searchsorted(edges, t, side="right") - 1, 0, edges.size - 2)
    count = np.bincount(index, minlength=edges.size - 1).astype(float)
    count[count == 0] = np.nan
    w = _weights(t)
    p_in = ds["pinion_torque"].values * ds["pinion_speed"].values
    driving = p_in > 0.0
    w_in = np.bincount(index, weights=np.where(driving, p_in * w, 0.0), minlength=edges.size - 1)
    w_f = np.bincount(
        index,
        weights=np.where(driving, ds["friction_power"].values * w, 0.0),
        minlength=edges.size - 1,
    )
    with np.errstate(invalid="ignore", divide="ignore"):
        # windows that hardly drive (shift, coasting) give no meaningful ratio
        efficiency = np.where(w_in > MIN_WINDOW_INPUT_J, 1.0 - w_f / w_in, np.nan)

    def mean(x):
        return np.bincount(index, weights=x, minlength=edges.size - 1) / count

    return {
        "t": 0.5 * (edges[:-1] + edges[1:]),
        "speed": mean(ds["vehicle_speed"].values),
        "target_speed": mean(ds["target_speed"].values),
        "dte_rms": np.sqrt(mean(dte**2)),
        "acceleration_rms": np.sqrt(mean(acceleration**2)),
        "mesh_efficiency": efficiency,
        "gear": np.round(mean(ds["gear"].values.astype(float))),
    }


def plot_nvh_efficiency(result, summary=None, window_s: float = WINDOW_S, figsize=(13.0, 8.0)):
    """NVH and efficiency side by side along the cycle (seed 003's finding in one figure).

    Left, on the cycle's time axis: vehicle and target speed with the phases
    shaded; the dynamic DTE and mesh-acceleration RMS per ``window_s``; the
    mesh efficiency per window. Right: the same figures per phase and per
    driving mode (bars), so that where efficiency is lowest (urban, low speed)
    and where NVH is highest (accelerations) read off directly.

    Parameters
    ----------
    result : Result
        A driveline run of a cycle.
    summary : dict, optional
        :func:`cycle_summary` of the result (computed if omitted).
    window_s : float [s]
    figsize : (float, float) [in]

    Returns
    -------
    matplotlib.figure.Figure
    """
    import matplotlib.pyplot as plt

    ds = decimated(result.ds)
    summary = cycle_summary(result) if summary is None else summary
    series = window_series(ds, window_s)
    fig = plt.figure(figsize=figsize, layout="constrained")
    grid = fig.add_gridspec(3, 2, width_ratios=(3.0, 1.2))
    ax_v = fig.add_subplot(grid[0, 0])
    ax_n = fig.add_subplot(grid[1, 0], sharex=ax_v)
    ax_e = fig.add_subplot(grid[2, 0], sharex=ax_v)
    t = series["t"]
    ax_v.plot(ds["t"].values, 3.6 * ds["target_speed"].values, color="0.5", lw=1.0, label="target")
    ax_v.plot(t, 3.6 * series["speed"], color="C0", lw=1.0, label="vehicle")
    phase_items = list(summary.get("phases", {}).items())
    phases = _phases(ds, None)
    for k, name in enumerate(phases):
        a, b = phases[name]
        # shade the elementary phases only (NEDC: the four ECE-15 and the EUDC, not the UDC)
        if not any(a <= c and d <= b and (c, d) != (a, b) for c, d in phases.values()):
            ax_v.axvspan(a, b, color=f"C{k % 10}", alpha=0.08, lw=0)
            ax_v.text(
                0.5 * (a + b),
                1.0,
                name,
                transform=ax_v.get_xaxis_transform(),
                ha="center",
                va="bottom",
                fontsize="small",
            )
    ax_v.set(ylabel="speed [km/h]")
    ax_v.legend(loc="upper left", fontsize="small")
    ax_n.plot(t, 1e6 * series["dte_rms"], color="C3", lw=1.0, label="DTE RMS")
    ax_n.set_ylabel("dynamic DTE RMS [µm]", color="C3")
    twin = ax_n.twinx()
    twin.plot(t, series["acceleration_rms"], color="C2", lw=0.8, alpha=0.8)
    twin.set_ylabel("mesh acceleration RMS [m/s²]", color="C2")
    ax_n.set_title(f"NVH: fluctuation above {NVH_HIGHPASS_HZ:g} Hz, RMS per {window_s:g} s")
    ax_e.plot(t, 100.0 * series["mesh_efficiency"], color="C1", lw=1.0)
    ax_e.set(
        xlabel="time [s]",
        ylabel="mesh efficiency [%]",
        title=f"Efficiency: 1 − friction/pinion input energy per {window_s:g} s",
    )
    for ax in (ax_v, ax_n, ax_e):
        ax.grid(True, alpha=0.3)

    def bars(ax, items, key, scale, label, colour, offset=0.0, height=0.8, first=True):
        names = [name for name, fig_ in items if fig_.get(key) is not None]
        values = [scale * fig_[key] for name, fig_ in items if fig_.get(key) is not None]
        ax.barh(np.arange(len(names)) + offset, values, height=height, color=colour)
        ax.set_yticks(np.arange(len(names)), names)
        ax.set_xlabel(label, color=colour if offset else "black")
        if values and key == "mesh_efficiency":
            low, high = min(values), max(values)
            ax.set_xlim(low - 0.3 * (high - low + 0.1), high + 0.3 * (high - low + 0.1))
        if first:  # a twin axis shares the (already inverted) y axis
            ax.invert_yaxis()
            ax.grid(True, axis="x", alpha=0.3)

    nvh_modes = [(m, f) for m, f in summary["modes"].items() if m != "standstill"]
    modes = [(m, f) for m, f in nvh_modes if m != "declutched"]
    bars(
        fig.add_subplot(grid[0, 1]),
        phase_items,
        "mesh_efficiency",
        100.0,
        "mesh efficiency by phase [%]",
        "C1",
    )
    ax_bars = fig.add_subplot(grid[1, 1])
    bars(ax_bars, nvh_modes, "dte_rms_m", 1e6, "dynamic DTE RMS by mode [µm]", "C3", -0.2, 0.4)
    bars(
        ax_bars.twiny(),
        nvh_modes,
        "mesh_acceleration_rms_mps2",
        1.0,
        "mesh acceleration RMS [m/s²]",
        "C2",
        0.2,
        0.4,
        first=False,
    )
    bars(
        fig.add_subplot(grid[2, 1]),
        modes,
        "mesh_efficiency",
        100.0,
        "mesh efficiency by mode [%]",
        "C1",
    )
    fig.suptitle(
        f"{ds.attrs.get('scenario', '')}: NVH and efficiency along the cycle "
        f"(mean mesh efficiency {100 * (summary.get('mesh_efficiency_mean') or math.nan):.2f} %)"
    )
    return fig


def _part_masks(ds, cycle) -> dict[str, np.ndarray]:
    """Sample masks of the driving parts of a decimated result (standstill excluded)."""
    t = ds["t"].values
    speed = ds["target_speed"].values
    modes = driving_modes(speed, _target_acceleration(ds), ds["clutch"].values)
    moving = modes != "standstill"
    declutched = modes == "declutched"
    if cycle is None:  # a manoeuvre accelerates throughout (seed 003: 60 % WOT, upshifts)
        return {"acceleration": moving & ~declutched, "manoeuvre": moving, "declutched": declutched}
    windows = {p.name: (p.start, p.end) for p in cycle.phases}
    masks = {
        part: moving & _in_window(t, *windows[phase])
        for part, phase in CYCLE_PARTS.get(cycle.name, {}).items()
    }
    cruise = modes == "cruise"
    low = speed <= LOW_SPEED_LIMIT * (1.0 + 1e-9)  # the ECE-15's 50 km/h cruise is urban
    return masks | {
        "low_speed_cruise": cruise & low,
        "high_speed_cruise": cruise & ~low,
        "acceleration": modes == "acceleration",
        "deceleration": modes == "deceleration",
        "declutched": declutched,
        "cycle": moving,
    }


def driving_parts(results) -> dict[str, dict[str, dict]]:
    """NVH and efficiency figures of the driving parts of several runs.

    Parameters
    ----------
    results : mapping of str to Result or xarray.Dataset
        Driveline results by label, e.g. ``{"nedc": ..., "wltc3b": ...,
        "seed003": ...}``. A run of a drive cycle is cut into the parts of
        :data:`PARTS` (the urban and extra-urban phase only for the cycles of
        :data:`CYCLE_PARTS`); a run of a manoeuvre, which accelerates
        throughout, into ``"acceleration"`` (in gear), ``"declutched"`` (its
        gear changes) and the whole ``"manoeuvre"``.

    Returns
    -------
    dict of str to dict of str to dict
        Per label, per part with samples (in the order of :data:`PARTS`), the
        figures of :func:`part_figures`: ``dte_rms_m`` [m] and
        ``mesh_acceleration_rms_mps2`` [m/s²] of the fluctuation above
        :data:`NVH_HIGHPASS_HZ`, ``mesh_efficiency`` [-], energies [J],
        ``duration_s`` [s]; the urban and extra-urban parts add the ``phase``
        they are.

    Raises
    ------
    AnalysisInputError
        A result lacks a channel of :data:`PART_CHANNELS` (a torsional-model
        result has no mesh acceleration or wheel work).

    Notes
    -----
    The parts follow the conclusion of seed 003 [1]_: NVH "deteriorates
    during transient accelerative motion, which at high speeds improves the
    chance of lubricant film formation and decreases transmission
    inefficiency. The converse is true at low-speed steady-state driving
    conditions that form the main part of the NEDC." Low-speed steady driving
    is cruise in gear up to :data:`LOW_SPEED_LIMIT` (the ECE-15's top speed)
    and the cycles' urban phases; transient accelerative motion is the
    accelerations in gear (a cycle's, by its target trace, and the
    manoeuvre's) and the whole seed 003 manoeuvre, gear changes included.
    Gear changes and coasting with the clutch open form a part of their own.
    Every part leaves out standstill, whose idling would dilute its NVH
    figures. The modes of a cycle come from its target trace
    (:func:`driving_modes`). All runs are sampled alike, at the lowest store
    rate among them: a coarser grid aliases part of the mesh harmonics below
    :data:`NVH_HIGHPASS_HZ`, where the high-pass removes them (the seed 003
    manoeuvre's mesh-acceleration RMS is 44 m/s² at 10 kHz, 42 m/s² at 1 kHz).
    """
    datasets = {label: getattr(result, "ds", result) for label, result in results.items()}
    rates = [ds.attrs["store_rate_Hz"] for ds in datasets.values() if "store_rate_Hz" in ds.attrs]
    parts = {}
    for label, full in datasets.items():
        ds = decimated(full, min(rates, default=None))
        missing = [name for name in PART_CHANNELS if name not in ds]
        if missing:
            raise AnalysisInputError(
                f"result {label!r} lacks the channels {missing}: driving parts need a "
                f"driveline result with {list(PART_CHANNELS)}"
            )
        cycle = _cycle(ds)
        phases = {} if cycle is None else CYCLE_PARTS.get(cycle.name, {})
        masks = _part_masks(ds, cycle)
        dte = _dynamic(ds, "dte")
        acceleration = _dynamic(ds, "mesh_acceleration")
        parts[label] = {
            part: part_figures(ds, masks[part], dte, acceleration)
            | ({"phase": phases[part]} if part in phases else {})
            for part in PARTS
            if part in masks and masks[part].any()
        }
    return parts


@dataclass(frozen=True)
class _Statement:
    """A statement of seed 003's conclusion, checked by :func:`seed003_finding`."""

    wording: str
    figure: str  # key of part_figures
    sense: float  # +1: highest, -1: lowest
    named: tuple[str, ...]  # the parts it names
    opposite: tuple[str, ...]  # the parts the seed contrasts them with
    compared: tuple[str, ...]  # the parts ranked


_STATEMENTS = {
    "efficiency_lowest_in_low_speed_urban": _Statement(
        "mean mesh efficiency lowest in low-speed urban driving",
        "mesh_efficiency",
        -1.0,
        LOW_SPEED_URBAN,
        TRANSIENT_ACCELERATION,
        DRIVE_PARTS,
    ),
    "dte_rms_highest_in_accelerations": _Statement(
        "dynamic DTE RMS highest in transient acceleration",
        "dte_rms_m",
        1.0,
        TRANSIENT_ACCELERATION,
        LOW_SPEED_URBAN,
        tuple(PARTS),
    ),
    "mesh_acceleration_rms_highest_in_accelerations": _Statement(
        "mesh-acceleration RMS highest in transient acceleration",
        "mesh_acceleration_rms_mps2",
        1.0,
        TRANSIENT_ACCELERATION,
        LOW_SPEED_URBAN,
        tuple(PARTS),
    ),
}


def seed003_finding(parts) -> dict[str, dict]:
    """Whether the driving parts bear out the finding of seed 003 [1]_.

    Parameters
    ----------
    parts : dict
        :func:`driving_parts` of one or more runs.

    Returns
    -------
    dict of str to dict
        ``efficiency_lowest_in_low_speed_urban`` (mean mesh efficiency lowest
        in a part of :data:`LOW_SPEED_URBAN`, ranked over the engine-driven
        :data:`DRIVE_PARTS`), ``dte_rms_highest_in_accelerations`` and
        ``mesh_acceleration_rms_highest_in_accelerations`` (highest in a part of
        :data:`TRANSIENT_ACCELERATION`, ranked over all parts). Each holds

        - ``figure``: the key of :func:`part_figures` ranked;
        - ``ranking``: ``{"run", "part", figure}`` of every part, most extreme first;
        - ``holds``: the most extreme part is one the statement names (None
          without such a part or without any other);
        - ``within``, ``elsewhere``: the most extreme of the named parts and
          of the others;
        - ``contrast_holds`` and ``opposite``: the seed's own two-way contrast,
          transient acceleration against low-speed steady driving — the most
          extreme named part beats the most extreme part of the other side;
        - ``holds_in_gear``, ``within_in_gear``, ``elsewhere_in_gear``: the
          ranking over the :data:`IN_GEAR_PARTS` only, where the statement
          names ``acceleration`` (NVH) or ``low_speed_cruise`` (efficiency),
          the seed's "transient accelerative motion" and "low-speed
          steady-state driving" without gear changes;

        and ``efficiency_urban_below_extra_urban``, the first statement in the
        regulations' phases: ``cycles`` gives, per cycle run, the ``urban`` and
        ``extra_urban`` efficiency and whether the urban one is lower
        (``holds``); ``holds`` is that for every cycle (None without a cycle run).
    """
    out = {}
    for name, statement in _STATEMENTS.items():
        key, sense = statement.figure, statement.sense
        ranking = sorted(
            (
                {"run": run, "part": part, key: figures[key]}
                for run, by_part in parts.items()
                for part, figures in by_part.items()
                if part in statement.compared and figures.get(key) is not None
            ),
            key=lambda entry: -sense * entry[key],
        )
        within = next((e for e in ranking if e["part"] in statement.named), None)
        elsewhere = next((e for e in ranking if e["part"] not in statement.named), None)
        other_side = next((e for e in ranking if e["part"] in statement.opposite), None)
        in_gear = [e for e in ranking if e["part"] in IN_GEAR_PARTS]
        named = [e for e in in_gear if e["part"] in statement.named]
        others = [e for e in in_gear if e["part"] not in statement.named]
        within_in_gear = named[0] if named else None
        elsewhere_in_gear = others[0] if others else None
        out[name] = {
            "statement": statement.wording,
            "figure": key,
            "holds": _beats(_value(within, key), _value(elsewhere, key), sense),
            "within": within,
            "elsewhere": elsewhere,
            "contrast_holds": _beats(_value(within, key), _value(other_side, key), sense),
            "opposite": other_side,
            "holds_in_gear": _beats(
                _value(within_in_gear, key), _value(elsewhere_in_gear, key), sense
            ),
            "within_in_gear": within_in_gear,
            "elsewhere_in_gear": elsewhere_in_gear,
            "ranking": ranking,
        }
    cycles = {
        run: {part: by_part[part]["mesh_efficiency"] for part in ("urban", "extra_urban")}
        for run, by_part in parts.items()
        if {"urban", "extra_urban"} <= set(by_part)
    }
    for efficiency in cycles.values():
        efficiency["holds"] = _beats(efficiency["urban"], efficiency["extra_urban"], -1.0)
    verdicts = [efficiency["holds"] for efficiency in cycles.values()]
    out["efficiency_urban_below_extra_urban"] = {
        "statement": "mean mesh efficiency of each cycle's urban phase below its extra-urban one",
        "figure": "mesh_efficiency",
        "holds": None if not verdicts or None in verdicts else all(verdicts),
        "cycles": cycles,
    }
    return out


def _value(entry, key: str):
    return None if entry is None else entry[key]


def _beats(value, other, sense: float) -> bool | None:
    """``value`` is beyond ``other`` in the sense ``sense`` (+1 higher, -1 lower); None
    if either is missing."""
    if value is None or other is None:
        return None
    return bool(sense * value > sense * other)


#: Short names of the parts on the figure.
_PART_TITLES = {
    "urban": "urban",
    "low_speed_cruise": f"cruise ≤ {mps_to_kmh(LOW_SPEED_LIMIT):g} km/h",
    "extra_urban": "extra-urban",
    "high_speed_cruise": f"cruise > {mps_to_kmh(LOW_SPEED_LIMIT):g} km/h",
    "acceleration": "accelerations",
    "manoeuvre": "whole manoeuvre",
    "deceleration": "decelerations",
    "declutched": "clutch open",
    "cycle": "whole cycle",
}
#: Colours of the figure: (colour, legend label, parts).
_PART_GROUPS = (
    ("C0", "low-speed urban (seed 003: least efficient)", LOW_SPEED_URBAN),
    ("C3", "transient acceleration (seed 003: NVH worst)", TRANSIENT_ACCELERATION),
    ("C2", "high-speed", ("extra_urban", "high_speed_cruise")),
    ("0.6", "other", ("deceleration", "declutched", "cycle")),
)


def _verdict(holds) -> str:
    return {True: "holds", False: "does not hold", None: "undecided"}[holds]


def plot_driving_parts(parts, finding=None, figsize=None):
    """Seed 003's finding in one figure: efficiency and NVH per driving part.

    Three panels side by side on the parts of :func:`driving_parts` (grouped
    by part, colour-coded low-speed urban / transient acceleration /
    high-speed / other): mean mesh efficiency (engine-driven parts only),
    dynamic DTE RMS and mesh-acceleration RMS. The lowest efficiency and the
    highest RMS are printed in bold, each panel's title says whether the
    statement of :func:`seed003_finding` holds.

    Parameters
    ----------
    parts : dict
        :func:`driving_parts`.
    finding : dict, optional
        :func:`seed003_finding` of ``parts`` (computed if omitted).
    figsize : (float, float) [in], optional
        Default: 14 wide, 0.32 per part high.

    Returns
    -------
    matplotlib.figure.Figure
    """
    import matplotlib.pyplot as plt
    from matplotlib.patches import Patch

    finding = seed003_finding(parts) if finding is None else finding
    rows = [(run, part, parts[run][part]) for part in PARTS for run in parts if part in parts[run]]
    if not rows:
        raise AnalysisInputError("no driving parts to plot")
    colour_of = {part: colour for colour, _, group in _PART_GROUPS for part in group}
    colours = [colour_of[part] for _, part, _ in rows]
    labels = [
        f"{run}: {_PART_TITLES[part]}"
        + (f" ({figures['phase']})" if "phase" in figures else "")
        + f", {figures['duration_s']:.{0 if figures['duration_s'] >= 10 else 1}f} s"
        for run, part, figures in rows
    ]
    y = np.arange(len(rows))
    figsize = (14.0, 1.8 + 0.32 * len(rows)) if figsize is None else figsize
    fig, axes = plt.subplots(1, 3, sharey=True, figsize=figsize, layout="constrained")
    panels = (  # statement, scale to the axis unit, axis label, value format
        ("efficiency_lowest_in_low_speed_urban", 100.0, "mean mesh efficiency [%]", "{:.2f}"),
        ("dte_rms_highest_in_accelerations", 1e6, "dynamic DTE RMS [µm]", "{:.2f}"),
        (
            "mesh_acceleration_rms_highest_in_accelerations",
            1.0,
            "mesh acceleration RMS [m/s²]",
            "{:.1f}",
        ),
    )
    part_of = np.array([part for _, part, _ in rows])
    for ax, (name, scale, xlabel, fmt) in zip(axes, panels, strict=True):
        key, shown = _STATEMENTS[name].figure, _STATEMENTS[name].compared
        statement = finding[name]
        values = np.array(
            [
                scale * figures[key] if part in shown and figures.get(key) is not None else np.nan
                for _, part, figures in rows
            ]
        )
        if key == "mesh_efficiency":  # a dot plot: the differences are tenths of a percent
            shown_rows = np.flatnonzero(np.isfinite(values))
            ax.scatter(values[shown_rows], shown_rows, c=[colours[k] for k in shown_rows], zorder=3)
            low, high = np.nanmin(values), np.nanmax(values)
            margin = 0.25 * (high - low) + 0.05
            ax.set_xlim(low - margin, high + 2.0 * margin)
        else:
            ax.barh(y, values, color=colours)
            ax.set_xlim(0.0, 1.25 * np.nanmax(values))
        first = statement["ranking"][0] if statement["ranking"] else {}
        for k, ((run, part, _), value) in enumerate(zip(rows, values, strict=True)):
            if np.isfinite(value):
                bold = (run, part) == (first.get("run"), first.get("part"))
                ax.annotate(
                    fmt.format(value),
                    (value, k),
                    xytext=(4, 0),
                    textcoords="offset points",
                    va="center",
                    fontsize="small",
                    fontweight="bold" if bold else "normal",
                )
        ax.set_xlabel(xlabel)
        lines = [
            f"{statement['statement']}?",
            f"over all parts: {_verdict(statement['holds'])}",
            f"against the seed's other side: {_verdict(statement['contrast_holds'])}",
        ]
        if "holds_in_gear" in statement:
            lines.append(f"in gear (gear changes left out): {_verdict(statement['holds_in_gear'])}")
        if key == "mesh_efficiency" and "efficiency_urban_below_extra_urban" in finding:
            verdict = _verdict(finding["efficiency_urban_below_extra_urban"]["holds"])
            lines.append(f"urban below extra-urban in each cycle: {verdict}")
        ax.set_title("\n".join(lines), fontsize="small", loc="left")
        ax.grid(True, axis="x", alpha=0.3)
        for k in np.flatnonzero(part_of[1:] != part_of[:-1]):  # between the parts
            ax.axhline(k + 0.5, color="0.85", lw=0.8)
    axes[0].set_yticks(y, labels)
    axes[0].invert_yaxis()
    fig.legend(
        handles=[Patch(color=colour, label=label) for colour, label, _ in _PART_GROUPS],
        loc="outside lower center",
        ncols=len(_PART_GROUPS),
        fontsize="small",
    )
    fig.suptitle(
        "Seed 003 finding: mesh efficiency lowest in low-speed urban driving, NVH worst "
        f"in transient acceleration (fluctuation above {NVH_HIGHPASS_HZ:g} Hz; standstill "
        "excluded)"
    )
    return fig
