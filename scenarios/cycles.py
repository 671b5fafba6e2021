"""Drive cycles: shipped regulation traces and validated user CSV files.

Built-in cycles (see ``data/cycles/cycles.toml`` for sources and licences):
``nedc`` (UNECE R83, with its manual gear schedule), ``wltc3b`` (UN GTR 15),
``ftp75``, ``hwfet`` and ``us06`` (US EPA). All are 1 Hz traces shipped as CSV;
nothing is downloaded at run time.

A cycle CSV has a header naming its columns with units: ``t_s`` (time [s]) and
one speed column ``v_kmh``, ``v_mph`` or ``v_mps`` (also spelled ``v_km/h``,
``v_mi/h``, ``v_m/s``); an optional ``gear`` column
holds the gear engaged during the following interval (0 = neutral / clutch
open). Other columns are ignored; blank lines and lines starting with ``#`` are
skipped. Time must start at 0 and increase strictly; speeds must be finite and
non-negative. Errors give the file and the line number.

The trace between samples is linear in time (the regulations' "smooth trace"
through the points): :meth:`DriveCycle.speed_at` interpolates linearly,
:meth:`DriveCycle.acceleration_at` is the slope of the segment, and
:attr:`DriveCycle.distance` is the trapezoidal integral.
"""

from __future__ import annotations

import csv
import functools
import math
import tomllib
from dataclasses import dataclass
from os import PathLike
from pathlib import Path

import numpy as np

from .errors import SpecError, unknown_name_error
from .units import km_to_m, kmh_to_mps, mile_to_m, mph_to_mps

CYCLE_DIR = Path(__file__).with_name("data") / "cycles"
_REGISTRY = CYCLE_DIR / "cycles.toml"

#: Speed column names and their converters to m/s.
SPEED_COLUMNS = {"v_kmh": kmh_to_mps, "v_mph": mph_to_mps, "v_mps": lambda v: v}
#: Other spellings of the speed columns' units, read as the column they name.
SPEED_COLUMN_SPELLINGS = {"v_km/h": "v_kmh", "v_mi/h": "v_mph", "v_m/s": "v_mps"}
TIME_COLUMN = "t_s"
GEAR_COLUMN = "gear"
_DISTANCE_KEYS = {"published_distance_km": km_to_m, "published_distance_mi": mile_to_m}
_SPEED_KEYS = {"published_max_speed_kmh": kmh_to_mps, "published_max_speed_mph": mph_to_mps}


@dataclass(frozen=True)
class Published:
    """Figures a cycle's source publishes (SI; None where not published).

    Attributes
    ----------
    duration : float or None [s]
    distance : float or None [m]
    max_speed : float or None [m/s]
    """

    duration: float | None = None
    distance: float | None = None
    max_speed: float | None = None


@dataclass(frozen=True)
class Phase:
    """A named time window of a cycle.

    Attributes
    ----------
    name : str
    start, end : float [s]
    published : Published
    """

    name: str
    start: float
    end: float
    published: Published = Published()


def cycle_distance(t, v) -> float:
    """Distance of a piecewise-linear speed trace [m] (trapezoidal rule).

    Parameters
    ----------
    t : array [s]
    v : array [m/s]
    """
    return float(np.trapezoid(v, t))


@dataclass(frozen=True, eq=False)
class DriveCycle:
    """A speed-versus-time trace, optionally with a prescribed gear.

    Attributes
    ----------
    t : ndarray [s]
        Sample times, from 0, strictly increasing.
    v : ndarray [m/s]
        Speeds at ``t``, finite and >= 0.
    gear : ndarray of int or None
        Gear engaged from ``t[i]`` to ``t[i+1]``; 0 = no torque path (neutral,
        clutch disengaged or gear change). None when the cycle prescribes none.
    name : str
    source : str
        Where the trace comes from.
    phases : tuple of Phase
    published : Published
        The source's published duration, distance and maximum speed.
    source_file : Path or None
        The user file it was read from; None for a built-in cycle.
    """

    t: np.ndarray
    v: np.ndarray
    gear: np.ndarray | None = None
    name: str = "cycle"
    source: str = ""
    phases: tuple[Phase, ...] = ()
    published: Published = Published()
    source_file: Path | None = None

    def __post_init__(self):
        t = np.array(self.t, dtype=float)
        v = np.array(self.v, dtype=float)
        if t.ndim != 1 or t.shape != v.shape or t.size < 2:
            raise SpecError(
                "needs equal-length 1-D time and speed arrays of two or more samples",
                key=f"cycle {self.name!r}",
                value=(t.shape, v.shape),
            )
        if t[0] != 0.0 or np.any(np.diff(t) <= 0.0) or not np.all(np.isfinite(t)):
            raise SpecError(
                "time must start at 0 and increase strictly", key=f"cycle {self.name!r}"
            )
        if not np.all(np.isfinite(v)) or np.any(v < 0.0):
            raise SpecError("speeds must be finite and >= 0", key=f"cycle {self.name!r}")
        arrays = {"t": t, "v": v}
        if self.gear is not None:
            gear = np.array(self.gear)
            if gear.shape != t.shape or np.any(gear < 0) or np.any(gear != np.round(gear)):
                raise SpecError(
                    "gear needs one whole number >= 0 per sample", key=f"cycle {self.name!r}"
                )
            arrays["gear"] = gear.astype(int)
        for attr, array in arrays.items():
            array.setflags(write=False)
            object.__setattr__(self, attr, array)
        object.__setattr__(self, "phases", tuple(self.phases))

    def __eq__(self, other):
        if not isinstance(other, DriveCycle):
            return NotImplemented
        same_gear = (self.gear is None and other.gear is None) or (
            self.gear is not None
            and other.gear is not None
            and np.array_equal(self.gear, other.gear)
        )
        return (
            self.name == other.name
            and self.source_file == other.source_file
            and np.array_equal(self.t, other.t)
            and np.array_equal(self.v, other.v)
            and same_gear
            and self.phases == other.phases
        )

    __hash__ = None

    @property
    def duration(self) -> float:
        """Duration [s]."""
        return float(self.t[-1])

    @property
    def distance(self) -> float:
        """Distance [m], trapezoidal."""
        return cycle_distance(self.t, self.v)

    @property
    def max_speed(self) -> float:
        """Maximum speed [m/s]."""
        return float(np.max(self.v))

    def speed_at(self, time):
        """Target speed [m/s] at ``time`` [s], linear between samples.

        Before 0 and after the end the first and last speeds hold.
        """
        return np.interp(time, self.t, self.v)

    def acceleration_at(self, time):
        """Target acceleration [m/s²]: slope of the segment containing ``time``.

        At a sample time the following segment counts; outside the cycle it is 0.
        """
        time = np.asarray(time, dtype=float)
        slopes = np.diff(self.v) / np.diff(self.t)
        index = np.clip(np.searchsorted(self.t, time, side="right") - 1, 0, slopes.size - 1)
        inside = (time >= self.t[0]) & (time < self.t[-1])
        return np.where(inside, slopes[index], 0.0)

    def gear_at(self, time):
        """Prescribed gear at ``time`` [s] (held from the preceding sample).

        Raises
        ------
        SpecError
            If the cycle prescribes no gear.
        """
        if self.gear is None:
            raise SpecError("prescribes no gear; use a gear schedule", key=f"cycle {self.name!r}")
        index = np.clip(np.searchsorted(self.t, time, side="right") - 1, 0, self.t.size - 1)
        return self.gear[index]

    def phase(self, name: str) -> DriveCycle:
        """The part of the cycle within a phase, as a cycle whose time starts at 0.

        Parameters
        ----------
        name : str
            Phase name (see :attr:`phases`).
        """
        for phase in self.phases:
            if phase.name == name:
                break
        else:
            raise unknown_name_error(
                f"phase of cycle {self.name!r}", name, [p.name for p in self.phases]
            )
        inner = (self.t > phase.start) & (self.t < phase.end)
        t = np.concatenate(([phase.start], self.t[inner], [phase.end]))
        gear = None if self.gear is None else self.gear_at(t)
        return DriveCycle(
            t=t - phase.start,
            v=self.speed_at(t),
            gear=gear,
            name=f"{self.name}:{phase.name}",
            source=self.source,
            published=phase.published,
            source_file=self.source_file,
        )


# ------------------------------------------------------------------------ reading


def read_cycle_csv(path: str | PathLike, *, name: str | None = None) -> DriveCycle:
    """Read and validate a drive-cycle CSV file.

    Parameters
    ----------
    path : path-like
        CSV file with a header (see the module docstring for the format).
    name : str, optional
        Cycle name; default the file stem.

    Returns
    -------
    DriveCycle
        With ``source_file`` set to ``path``.

    Raises
    ------
    SpecError
        Naming the file and line: missing header or unit, fewer than two
        columns or samples, a value that is not a number, NaN, negative speed,
        time not starting at 0 or not strictly increasing, bad gear.
    """
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8-sig")
    except FileNotFoundError:
        raise SpecError("drive-cycle file not found", file=path) from None
    rows = [
        (number, row)
        for number, row in enumerate(csv.reader(text.splitlines()), start=1)
        if row and any(cell.strip() for cell in row) and not row[0].lstrip().startswith("#")
    ]
    if not rows:
        raise SpecError("empty drive-cycle file", file=path)
    header_line, header = rows[0]
    columns = [cell.strip().lower() for cell in header]
    columns = [SPEED_COLUMN_SPELLINGS.get(name, name) for name in columns]
    t_col, v_col, gear_col, to_mps = _header_columns(columns, path, header_line)
    times, speeds, gears = [], [], []
    previous = None
    for number, row in rows[1:]:
        cells = [cell.strip() for cell in row]
        if len(cells) < len(columns):
            raise SpecError(
                f"has {len(cells)} values, the header names {len(columns)} columns",
                file=path,
                line=number,
            )
        t = _number(cells[t_col], path, number, TIME_COLUMN)
        v = _number(cells[v_col], path, number, columns[v_col])
        if previous is None and t != 0.0:
            raise SpecError(
                "time must start at 0", file=path, line=number, key=TIME_COLUMN, value=t
            )
        if previous is not None and not t > previous:
            raise SpecError(
                "time must increase strictly",
                file=path,
                line=number,
                key=TIME_COLUMN,
                value=t,
                allowed=f"> {previous:g} (previous line)",
            )
        if v < 0.0:
            raise SpecError(
                "speed must be >= 0", file=path, line=number, key=columns[v_col], value=v
            )
        if gear_col is not None:
            gear = _number(cells[gear_col], path, number, GEAR_COLUMN)
            if gear < 0 or gear != int(gear):
                raise SpecError(
                    "gear must be a whole number >= 0",
                    file=path,
                    line=number,
                    key=GEAR_COLUMN,
                    value=gear,
                )
            gears.append(int(gear))
        times.append(t)
        speeds.append(v)
        previous = t
    if len(times) < 2:
        raise SpecError("needs at least two samples", file=path, line=header_line)
    return DriveCycle(
        t=np.array(times),
        v=to_mps(np.array(speeds)),
        gear=np.array(gears) if gear_col is not None else None,
        name=name or path.stem,
        source=f"user file {path}",
        source_file=path,
    )


def _header_columns(columns, path, line):
    if TIME_COLUMN not in columns:
        hint = "the first line must be a header such as 't_s,v_kmh'"
        if columns and _is_number(columns[0]):
            raise SpecError("no header line", file=path, line=line, hint=hint)
        raise SpecError(
            f"no time column {TIME_COLUMN!r}",
            file=path,
            line=line,
            value=",".join(columns),
            hint=hint,
        )
    speed = [c for c in columns if c in SPEED_COLUMNS]
    if len(speed) != 1:
        other = [c for c in columns if c.startswith(("v", "speed")) and c not in SPEED_COLUMNS]
        if other and not speed:
            name = other[0]
            problem = (
                f"speed column {name!r} has an unknown name or unit"
                if "_" in name
                else f"speed column {name!r} has no unit"
            )
        else:
            problem = "needs exactly one speed column with its unit"
        raise SpecError(
            problem,
            file=path,
            line=line,
            value=",".join(columns),
            allowed=", ".join([*SPEED_COLUMNS, *SPEED_COLUMN_SPELLINGS]),
        )
    gear = columns.index(GEAR_COLUMN) if GEAR_COLUMN in columns else None
    return columns.index(TIME_COLUMN), columns.index(speed[0]), gear, SPEED_COLUMNS[speed[0]]


def _is_number(text: str) -> bool:
    try:
        float(text)
    except ValueError:
        return False
    return True


def _number(cell: str, path, line: int, column: str) -> float:
    try:
        value = float(cell)
    except ValueError:
        raise SpecError("not a number", file=path, line=line, key=column, value=cell) from None
    if not math.isfinite(value):
        raise SpecError("not a finite number", file=path, line=line, key=column, value=cell)
    return value


# ----------------------------------------------------------------------- registry


def _published(entry: dict) -> Published:
    distance = [conv(entry[k]) for k, conv in _DISTANCE_KEYS.items() if k in entry]
    speed = [conv(entry[k]) for k, conv in _SPEED_KEYS.items() if k in entry]
    return Published(
        duration=float(entry["published_duration_s"]) if "published_duration_s" in entry else None,
        distance=distance[0] if distance else None,
        max_speed=speed[0] if speed else None,
    )


@functools.cache
def _registry() -> dict:
    with open(_REGISTRY, "rb") as f:
        return tomllib.load(f)


def list_cycles() -> list[str]:
    """Names of the built-in drive cycles."""
    return sorted(_registry())


@functools.cache
def _builtin_cycle(name: str) -> DriveCycle:
    entry = _registry()[name]
    cycle = read_cycle_csv(CYCLE_DIR / entry["file"], name=name)
    phases = tuple(
        Phase(p["name"], float(p["start_s"]), float(p["end_s"]), _published(p))
        for p in entry.get("phases", ())
    )
    return DriveCycle(
        t=cycle.t,
        v=cycle.v,
        gear=cycle.gear,
        name=name,
        source=entry["source"],
        phases=phases,
        published=_published(entry),
    )


def load_cycle(
    name_or_path: str | PathLike, *, base_dir: str | PathLike | None = None
) -> DriveCycle:
    """Load a built-in cycle by name or a user CSV by path.

    Parameters
    ----------
    name_or_path : str or path-like
        A name from :func:`list_cycles` (case-insensitive) or a CSV path.
    base_dir : path-like, optional
        Directory relative paths are resolved against (e.g. the scenario file's).

    Raises
    ------
    SpecError
        Unknown name (listing the built-in cycles and the closest), or a bad file.
    """
    text = str(name_or_path)
    if not isinstance(name_or_path, PathLike) and text.lower() in _registry():
        return _builtin_cycle(text.lower())
    path = Path(name_or_path)
    if base_dir is not None and not path.is_absolute():
        path = Path(base_dir) / path
    if path.suffix.lower() == ".csv" or path.exists():
        return read_cycle_csv(path)
    raise unknown_name_error("drive cycle", text, list_cycles())
