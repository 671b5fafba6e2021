"""Misalignment of a hypoid pair: the relative displacements of its members and tables vs torque.

System deflection (:mod:`contact.deflection`, seed 000) moves the pinion and
the gear away from their nominal positions; the tooth contact sees only their
relative position, four numbers (seed 000 names first, Gleason names in
brackets, both accepted everywhere):

- ``delta_y`` (``delta_e``) [m]: the offset grows (the pinion axis moves away
  from the gear axis along their common perpendicular);
- ``delta_p`` [m]: the pinion moves along its axis towards its back (mounting
  distance grows, out of mesh);
- ``delta_w`` (``delta_g``) [m]: the gear moves along its axis towards its
  back (out of mesh);
- ``delta_sigma`` [rad]: the shaft angle grows.

These are the signs of seed 000's table 1 as printed: its forward rows
(ΔP > 0, ΔY < 0) move the pinion out of mesh and towards the gear axis, along
the tooth force of the drive flank, its reverse rows (ΔP < 0, ΔY > 0) along
the force of the coast flank, as a compliant support must (``tests/contact/
test_tca.py`` checks it on the 13x36 surfaces).

A :class:`MisalignmentTable` gives them over the pinion torque for forward
load (pinion driving forward, drive flank loaded) and reverse load (coast
flank), in the layout of seed 000's table 1; it is read from a TOML or CSV file
(:func:`read_misalignment_table`), built from a system-deflection result
(:meth:`MisalignmentTable.from_deflection`) or is seed 000's own table
(:func:`seed000_table1`).

File layout (units in the key or column name, any length / angle / torque
unit of :mod:`contact.units`)::

    # TOML
    source = "seed 000 table 1"
    full_load_torque_Nm = 600.0
    [forward]
    load_percent = [20, 40]
    delta_p_um = [101.6, 191.7]
    delta_w_um = [-17.8, -31.7]    # or delta_g_um
    delta_y_um = [-128.6, -236.6]  # or delta_e_um
    delta_sigma_urad = [0.22, 0.38]
    [reverse]
    ...

    # CSV (full_load_torque passed as an argument)
    direction,load_percent,delta_p_um,delta_w_um,delta_y_um,delta_sigma_urad
    forward,20,101.6,-17.8,-128.6,0.22
    forward,40,191.7,-31.7,-236.6,0.38
    reverse,20,-173.9,231.1,173.7,0.21

Rows give either ``torque_<unit>`` (pinion torque magnitude) or
``load_percent`` of ``full_load_torque_<unit>`` (a TOML key, or the
``full_load_torque`` argument for CSV). Between zero torque (zero deflection)
and the rows the values are interpolated linearly; beyond the last row it is
an error.

References
----------
.. [1] Seed 000 (hypoid gear meshing efficiency with system deformation),
   table 1: misalignments ΔP, ΔW, ΔY, ΔΣ of a commercial drive axle for
   forward 20–100 % and reverse 20–60 % load.
.. [2] Gleason Works, "Understanding tooth contact analysis" (V-H check naming
   E, P, G, Σ of the mounting displacements).
"""

from __future__ import annotations

import csv
import json
import math
import numbers
import tomllib
from collections.abc import Mapping
from dataclasses import dataclass, fields
from pathlib import Path

import numpy as np

from contact.errors import SpecError, unknown_name_error
from contact.units import UNITS, to_si, unit_suffix, units_of

__all__ = [
    "DIRECTIONS",
    "Misalignment",
    "MisalignmentError",
    "MisalignmentTable",
    "read_misalignment_table",
    "seed000_table1",
]

#: load direction -> loaded flank
DIRECTIONS = {"forward": "drive", "reverse": "coast"}
_FLANK_DIRECTION = {flank: direction for direction, flank in DIRECTIONS.items()}

#: canonical field -> (accepted base names in files, quantity of the unit)
_FIELDS = {
    "delta_e": (("delta_e", "delta_y"), "length"),
    "delta_p": (("delta_p",), "length"),
    "delta_g": (("delta_g", "delta_w"), "length"),
    "delta_sigma": (("delta_sigma",), "angle"),
}
#: file units used when writing (µm, µrad, as in seed 000 table 1)
_FILE_UNIT = {"length": "um", "angle": "urad"}


class MisalignmentError(SpecError):
    """Invalid misalignment input (file, key, value and allowed range in the message)."""


def _unknown(kind: str, name: str, available, *, where: str = "") -> MisalignmentError:
    """:func:`contact.errors.unknown_name_error` as a :class:`MisalignmentError`."""
    return MisalignmentError(str(unknown_name_error(kind, name, available, where=where)))


def _is_number(value) -> bool:
    """A real number (Python or numpy), not a bool."""
    return isinstance(value, numbers.Real) and not isinstance(value, bool)


def _shown(value) -> str:
    """A number as plain text (``50`` rather than ``np.float64(50.0)``), anything else as repr."""
    return f"{float(value):g}" if _is_number(value) else repr(value)


def _numbers(raw, where: str, key: str) -> np.ndarray:
    """A number or a sequence of numbers as a 1-D float array; anything else raises."""
    entries = list(raw) if isinstance(raw, list | tuple | np.ndarray) else [raw]
    if not all(_is_number(v) for v in entries):
        raise MisalignmentError(
            f"{where}: key {key!r} = {raw!r}; allowed: a number or a list of numbers (one per row)"
        )
    values = np.asarray(entries, dtype=float)
    if not np.all(np.isfinite(values)):
        raise MisalignmentError(f"{where}: key {key!r} = {raw!r}; allowed: finite numbers")
    return values


def _field_keys(names) -> str:
    """File keys of canonical fields: ``delta_e_<unit> or delta_y_<unit>, ...``."""
    return ", ".join(" or ".join(f"{base}_<unit>" for base in _FIELDS[name][0]) for name in names)


@dataclass(frozen=True)
class Misalignment:
    """Relative displacement of pinion and gear from their nominal mounting (SI).

    Attributes
    ----------
    delta_e : float [m]
        Offset increase ΔE (seed 000: ΔY).
    delta_p : float [m]
        Pinion axial displacement ΔP towards the pinion's back (out of mesh).
    delta_g : float [m]
        Gear axial displacement ΔG towards the gear's back (seed 000: ΔW).
    delta_sigma : float [rad]
        Shaft-angle increase ΔΣ.
    """

    delta_e: float = 0.0
    delta_p: float = 0.0
    delta_g: float = 0.0
    delta_sigma: float = 0.0

    def __post_init__(self):
        for f in fields(self):
            value = getattr(self, f.name)
            if not (_is_number(value) and math.isfinite(value)):
                raise MisalignmentError(
                    f"Misalignment: {f.name} = {_shown(value)}; allowed: finite number"
                )
            object.__setattr__(self, f.name, float(value))

    @property
    def delta_y(self) -> float:
        """Seed 000 name of :attr:`delta_e` [m]."""
        return self.delta_e

    @property
    def delta_w(self) -> float:
        """Seed 000 name of :attr:`delta_g` [m]."""
        return self.delta_g

    @property
    def is_zero(self) -> bool:
        """True for the nominal (aligned) mounting."""
        return all(getattr(self, f.name) == 0.0 for f in fields(self))

    def to_file_units(self) -> dict[str, float]:
        """Values with the unit in the key (µm, µrad), Gleason names: ``{"delta_e_um": ...}``."""
        return {
            f"{name}_{_FILE_UNIT[quantity]}": getattr(self, name) / UNITS[_FILE_UNIT[quantity]][1]
            for name, (_, quantity) in _FIELDS.items()
        }

    @classmethod
    def from_mapping(cls, mapping: Mapping, *, where: str = "misalignment") -> Misalignment:
        """Read ``{key_<unit>: value}`` in either naming (``delta_y_um`` or ``delta_e_um``).

        Parameters
        ----------
        mapping : dict
            Keys ``<base>_<unit>`` with base ``delta_e``/``delta_y``, ``delta_p``,
            ``delta_g``/``delta_w``, ``delta_sigma``; missing ones are 0.
        where : str
            File or context for error messages.

        Returns
        -------
        Misalignment

        Examples
        --------
        >>> Misalignment.from_mapping({"delta_y_um": -125.0, "delta_p_um": 100.0}).delta_e
        -0.000125
        """
        values = _read_fields(
            {key: [value] for key, value in mapping.items()}, where, allow_missing=True
        )
        return cls(**{name: float(column[0]) for name, column in values.items()})


def _read_fields(columns: Mapping, where: str, *, allow_missing: bool) -> dict[str, np.ndarray]:
    """Canonical fields (SI arrays) from ``{key_<unit>: list}``; unknown or doubled keys raise."""
    known = [f"{base}_<unit>" for names, _ in _FIELDS.values() for base in names]
    found: dict[str, tuple[str, np.ndarray]] = {}
    for key, raw in columns.items():
        match = None
        for name, (bases, quantity) in _FIELDS.items():
            for base in bases:
                unit = unit_suffix(key, base)
                if unit is not None:
                    match = (name, quantity, unit)
        if match is None:
            raise _unknown("misalignment key", key, known, where=where)
        name, quantity, unit = match
        if name in found:
            raise MisalignmentError(
                f"{where}: keys {found[name][0]!r} and {key!r} both give {name} "
                "(ΔE = ΔY, ΔG = ΔW); give one of them"
            )
        values = _numbers(raw, where, key)
        found[name] = (key, to_si(values, unit, quantity, where=f"{where} key {key!r}"))
    if not allow_missing:
        missing = [name for name in _FIELDS if name not in found]
        if missing:
            raise MisalignmentError(f"{where}: missing {_field_keys(missing)}")
    return {name: values for name, (_, values) in found.items()}


@dataclass(frozen=True, eq=False)
class _Direction:
    """Rows of one load direction: torque [N·m] (strictly increasing, >= 0) and values (n, 4) SI."""

    torque: np.ndarray
    values: np.ndarray

    def at(self, torque: float, where: str) -> Misalignment:
        t, v = self.torque, self.values
        if t[0] > 0.0:  # zero torque, zero system deflection
            t, v = np.concatenate(([0.0], t)), np.vstack((np.zeros(4), v))
        if not (0.0 <= torque <= t[-1]):
            raise MisalignmentError(
                f"{where}: torque {torque:g} N·m is outside the table's range [0, {t[-1]:g}] N·m; "
                "add rows up to that torque (the table is not extrapolated)"
            )
        row = [float(np.interp(torque, t, v[:, k])) for k in range(4)]
        return Misalignment(*row)


@dataclass(frozen=True, eq=False)
class MisalignmentTable:
    """Misalignment vs pinion torque for forward (drive flank) and reverse (coast flank) load.

    Attributes
    ----------
    directions : dict
        ``"forward"`` and/or ``"reverse"`` -> rows (torque [N·m], values).
    source : str
        Where the numbers come from (file, paper, deflection model).
    """

    directions: Mapping[str, _Direction]
    source: str = ""

    def __post_init__(self):
        if not self.directions:
            raise MisalignmentError(
                f"{self.source or 'MisalignmentTable'}: no rows; give [forward] and/or [reverse]"
            )
        for direction in self.directions:
            if direction not in DIRECTIONS:
                raise _unknown("load direction", direction, DIRECTIONS)

    def torque_range(self, flank: str) -> tuple[float, float]:
        """Torque range ``(0, T_max)`` [N·m] covered for a flank (``"drive"``/``"coast"``)."""
        return 0.0, float(self._rows(flank).torque[-1])

    def at(self, torque: float, flank: str) -> Misalignment:
        """Misalignment at a pinion torque magnitude on a flank (linear in torque).

        Parameters
        ----------
        torque : float [N·m]
            Pinion torque magnitude, within :meth:`torque_range`.
        flank : {"drive", "coast"}
            ``"drive"`` reads the forward rows, ``"coast"`` the reverse rows.

        Returns
        -------
        Misalignment
        """
        return self._rows(flank).at(
            float(torque), f"{self.source or 'misalignment table'} [{_FLANK_DIRECTION[flank]}]"
        )

    def _rows(self, flank: str) -> _Direction:
        if flank not in _FLANK_DIRECTION:
            raise _unknown("flank", flank, _FLANK_DIRECTION)
        direction = _FLANK_DIRECTION[flank]
        if direction not in self.directions:
            raise MisalignmentError(
                f"{self.source or 'misalignment table'}: no [{direction}] rows, needed for the "
                f"{flank} flank"
            )
        return self.directions[direction]

    def to_dict(self) -> dict:
        """JSON-ready rows with the unit in each key (N·m, µm, µrad, Gleason names)."""
        out: dict = {"source": self.source}
        for direction, rows in self.directions.items():
            table = {"torque_Nm": rows.torque.tolist()}
            for k, (name, (_, quantity)) in enumerate(_FIELDS.items()):
                unit = _FILE_UNIT[quantity]
                table[f"{name}_{unit}"] = (rows.values[:, k] / UNITS[unit][1]).tolist()
            out[direction] = table
        return out

    def to_json(self) -> str:
        """:meth:`to_dict` as JSON text."""
        return json.dumps(self.to_dict(), sort_keys=True)

    def to_toml(self) -> str:
        """The table as a TOML file that :func:`read_misalignment_table` reads back."""
        data = self.to_dict()
        lines = [f"source = {json.dumps(data.pop('source'))}"]
        for direction, table in data.items():
            lines.append(f"\n[{direction}]")
            for key, values in table.items():
                lines.append(f"{key} = [{', '.join(repr(float(v)) for v in values)}]")
        return "\n".join(lines) + "\n"

    @classmethod
    def from_rows(cls, rows: Mapping[str, Mapping], *, source: str = "") -> MisalignmentTable:
        """Build from ``{"forward": {"torque_Nm": [...], "delta_p_um": [...], ...}, ...}``.

        Each direction's table holds ``torque_<unit>`` (strictly increasing, >= 0)
        and the four quantities in either naming, one value per torque.
        """
        return cls(
            {
                direction: _direction(table, f"{source or 'misalignment rows'} [{direction}]", None)
                for direction, table in rows.items()
            },
            source=source,
        )

    @classmethod
    def from_deflection(cls, forward=None, reverse=None) -> MisalignmentTable:
        """Build from system-deflection results (:func:`contact.deflection.deflection_vs_torque`).

        Parameters
        ----------
        forward, reverse : contact.deflection.DeflectionTable, optional
            Drive-flank and coast-flank tables (at least one).

        Returns
        -------
        MisalignmentTable
        """
        directions = {}
        for direction, table in (("forward", forward), ("reverse", reverse)):
            if table is None:
                continue
            if table.flank != DIRECTIONS[direction]:
                raise MisalignmentError(
                    f"MisalignmentTable.from_deflection: the {direction} table was computed for "
                    f"the {table.flank!r} flank; allowed: {DIRECTIONS[direction]!r}"
                )
            directions[direction] = _checked_direction(
                np.asarray(table.torque, float),
                np.column_stack([table.delta_e, table.delta_p, table.delta_g, table.delta_sigma]),
                f"deflection table {table.axle!r} [{direction}]",
            )
        names = {t.axle for t in (forward, reverse) if t is not None}
        return cls(directions, source=f"contact.deflection model {', '.join(sorted(names))}")


def _checked_direction(torque: np.ndarray, values: np.ndarray, where: str) -> _Direction:
    if torque.ndim != 1 or torque.size == 0:
        raise MisalignmentError(f"{where}: needs at least one torque row")
    if np.any(~np.isfinite(torque)) or np.any(torque < 0.0):
        k = int(np.argmax(~np.isfinite(torque) | (torque < 0.0)))
        raise MisalignmentError(
            f"{where}: torque {torque[k]:g} N·m in row {k + 1}; allowed: finite >= 0 "
            "(the pinion torque magnitude; the direction gives the flank)"
        )
    if np.any(np.diff(torque) <= 0.0):
        k = int(np.argmax(np.diff(torque) <= 0.0)) + 1
        raise MisalignmentError(
            f"{where}: torque {torque[k]:g} N·m in row {k + 1} does not exceed the previous "
            f"{torque[k - 1]:g} N·m; rows must be strictly increasing in torque"
        )
    if values.shape != (torque.size, 4):
        raise MisalignmentError(
            f"{where}: {values.shape[0]} value rows for {torque.size} torques; give one value of "
            "each quantity per torque"
        )
    return _Direction(torque, values)


def _direction(table: Mapping, where: str, full_load_torque: float | None) -> _Direction:
    """One direction from ``{torque_<unit> | load_percent, quantities}`` (lists or scalars)."""
    table = dict(table)
    torque_keys = [k for k in table if unit_suffix(k, "torque")]
    if "load_percent" in table and torque_keys:
        raise MisalignmentError(
            f"{where}: give either load_percent or {torque_keys[0]!r}, not both"
        )
    if "load_percent" in table:
        if full_load_torque is None:
            raise MisalignmentError(
                f"{where}: load_percent needs the full-load torque (key "
                "full_load_torque_<unit>, or the full_load_torque argument)"
            )
        torque = (
            _numbers(table.pop("load_percent"), where, "load_percent") / 100.0 * full_load_torque
        )
    elif len(torque_keys) == 1:
        key = torque_keys[0]
        unit = unit_suffix(key, "torque")
        values = _numbers(table.pop(key), where, key)
        torque = to_si(values, unit, "torque", where=f"{where} key {key!r}")
    else:
        raise MisalignmentError(
            f"{where}: give the torque of each row as torque_<unit> (unit one of "
            f"{', '.join(units_of('torque'))}) or load_percent"
        )
    values = _read_fields(table, where, allow_missing=False)
    for name, column in values.items():
        if column.size != torque.size:
            raise MisalignmentError(
                f"{where}: {name} has {column.size} values for {torque.size} torque rows"
            )
    return _checked_direction(
        np.asarray(torque, float), np.column_stack([values[n] for n in _FIELDS]), where
    )


def _full_load(value, where: str, unit: str = "N·m") -> float | None:
    """The full-load torque (in ``unit``) checked finite and > 0; ``None`` passes."""
    if value is None:
        return None
    if not (_is_number(value) and math.isfinite(value) and value > 0):
        raise MisalignmentError(
            f"{where}: full-load torque {_shown(value)} {unit}; allowed: finite > 0"
        )
    return float(value)


def read_misalignment_table(path, *, full_load_torque: float | None = None) -> MisalignmentTable:
    """Read a misalignment table (seed 000 table 1 layout) from a TOML or CSV file.

    Parameters
    ----------
    path : str or path-like
        ``.toml`` or ``.csv`` file (layout in the module docstring).
    full_load_torque : float [N·m], optional
        Pinion torque at 100 % load, for rows given as ``load_percent`` (a TOML
        file may give ``full_load_torque_<unit>`` instead).

    Returns
    -------
    MisalignmentTable

    Raises
    ------
    MisalignmentError
        Naming the file, line or key, the value and the allowed range.
    """
    path = Path(path)
    where = str(path)
    if not path.is_file():
        raise MisalignmentError(f"{where}: misalignment file not found")
    given = _full_load(full_load_torque, f"{where}: the full_load_torque argument")
    if path.suffix.lower() == ".toml":
        try:
            data = tomllib.loads(path.read_text(encoding="utf-8-sig"))
        except tomllib.TOMLDecodeError as err:
            raise MisalignmentError(f"{where}: not valid TOML: {err}") from None
        source = data.pop("source", where)
        load_keys = [k for k in data if unit_suffix(k, "full_load_torque")]
        if load_keys:
            key = load_keys[0]
            unit = unit_suffix(key, "full_load_torque")
            full_load_torque = to_si(
                _full_load(data.pop(key), f"{where} key {key!r}", unit), unit, "torque", where=where
            )
            if given is not None and not math.isclose(given, full_load_torque, rel_tol=1e-9):
                raise MisalignmentError(
                    f"{where}: {key} gives a full-load torque of {_shown(full_load_torque)} N·m "
                    f"and the full_load_torque argument (--full-load-torque) "
                    f"{_shown(given)} N·m; give one of them"
                )
        for key, value in data.items():
            if key not in DIRECTIONS:
                raise _unknown(
                    "key", key, ["source", "full_load_torque_<unit>", *DIRECTIONS], where=where
                )
            if not isinstance(value, dict):
                raise MisalignmentError(
                    f"{where}: {key} = {value!r}: must be a table [{key}] with torque_<unit> or "
                    f"load_percent and {_field_keys(_FIELDS)}, each a list with one value per row"
                )
        directions = {
            d: _direction(data[d], f"{where} [{d}]", _full_load(full_load_torque, where))
            for d in DIRECTIONS
            if d in data
        }
        return MisalignmentTable(directions, source=str(source))
    if path.suffix.lower() != ".csv":
        raise MisalignmentError(f"{where}: unknown file type {path.suffix!r}; allowed: .toml, .csv")
    with path.open(newline="", encoding="utf-8-sig") as stream:
        rows = [
            (number, [cell.strip() for cell in row])
            for number, row in enumerate(csv.reader(stream), start=1)
            if row and any(c.strip() for c in row) and not row[0].lstrip().startswith("#")
        ]
    if len(rows) < 2:
        raise MisalignmentError(f"{where}: needs a header line and data rows")
    (header_line, header), body = rows[0], rows[1:]
    if "direction" not in header:
        raise MisalignmentError(
            f"{where}, line {header_line}: missing column 'direction' (forward or reverse)"
        )
    columns: dict[str, dict[str, list]] = {}
    for line, row in body:
        if len(row) != len(header):
            raise MisalignmentError(
                f"{where}, line {line}: {len(row)} fields, the header has {len(header)}"
            )
        cells = dict(zip(header, row, strict=True))
        direction = cells.pop("direction")
        if direction not in DIRECTIONS:
            raise _unknown("load direction", direction, DIRECTIONS, where=f"{where}, line {line}")
        table = columns.setdefault(direction, {key: [] for key in cells})
        for key, cell in cells.items():
            try:
                table[key].append(float(cell))
            except ValueError:
                raise MisalignmentError(
                    f"{where}, line {line}, column {key!r}: {cell!r} is not a number"
                ) from None
    full = _full_load(full_load_torque, where)
    return MisalignmentTable(
        {d: _direction(t, f"{where} [{d}]", full) for d, t in columns.items()}, source=where
    )


#: Seed 000 table 1: load percent, ΔP, ΔW, ΔY [µm], ΔΣ [µrad].
_SEED000_TABLE1 = {
    "forward": (
        (20, 101.6, -17.8, -128.6, 0.22),
        (40, 191.7, -31.7, -236.6, 0.38),
        (60, 279.8, -44.9, -341.3, 0.51),
        (80, 366.8, -57.7, -444.1, 0.63),
        (100, 453.2, -70.3, -545.9, 0.75),
    ),
    "reverse": (
        (20, -173.9, 231.1, 173.7, 0.21),
        (40, -326.6, 411.4, 312.2, 0.49),
        (60, -475.7, 583.5, 445.9, 0.75),
    ),
}


def seed000_table1(full_load_torque: float) -> MisalignmentTable:
    """Seed 000's table 1 (commercial drive axle) with its load percentages scaled to a torque.

    Parameters
    ----------
    full_load_torque : float [N·m]
        Pinion torque taken as 100 % load (the paper does not give it).

    Returns
    -------
    MisalignmentTable
        Forward 20–100 % and reverse 20–60 % load [1]_.
    """
    full = _full_load(full_load_torque, "seed000_table1")
    rows = {
        direction: {
            "load_percent": [r[0] for r in table],
            "delta_p_um": [r[1] for r in table],
            "delta_w_um": [r[2] for r in table],
            "delta_y_um": [r[3] for r in table],
            "delta_sigma_urad": [r[4] for r in table],
        }
        for direction, table in _SEED000_TABLE1.items()
    }
    return MisalignmentTable(
        {d: _direction(t, f"seed 000 table 1 [{d}]", full) for d, t in rows.items()},
        source=f"seed 000 table 1, 100 % load = {full:g} N·m pinion torque",
    )
