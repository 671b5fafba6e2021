"""Mapping between frozen spec dataclasses and TOML tables.

A spec dataclass declares, per field, the file key (with its unit suffix), the
converter to SI and back, the value kind and the allowed range, through
:func:`spec_field`. From that one declaration this module

* validates and normalises a constructed object (:func:`check_fields`, called
  from ``__post_init__``), so objects built in Python are checked like files;
* builds an object from a TOML table (:func:`from_table`), rejecting unknown keys
  with the closest valid key, wrong types and out-of-range values, naming the file;
* writes an object back to a table in file units (:func:`to_table`) and a table
  tree to TOML text (:func:`dumps`), so a spec round-trips through a file.
"""

from __future__ import annotations

import dataclasses
import json
import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from os import PathLike
from typing import Any

from .errors import SpecError, unknown_name_error


def _identity(value):
    return value


#: Value kinds a field may hold.
KINDS = ("float", "int", "str", "floats", "intervals", "nested")


@dataclass(frozen=True)
class FieldSpec:
    """How one dataclass field appears in a file.

    Attributes
    ----------
    key : str
        File key, with the unit suffix (``"mass_kg"``).
    kind : str
        One of :data:`KINDS`; ``"floats"`` is a sequence of numbers stored as a
        tuple, ``"intervals"`` a sequence of ``[start, end]`` pairs, ``"nested"``
        a nested spec read by ``reader`` and written by ``writer``.
    unit : str
        Unit of the file value, for messages (``"kg"``).
    to_si, from_si : callable
        Converters file unit -> SI and back (see :mod:`scenarios.units`).
    gt, ge, lt, le : float, optional
        Open/closed bounds on the SI value (each element for sequences).
    choices : tuple of str, optional
        Allowed values of a ``"str"`` field.
    min_length : int
        Minimum length of a sequence.
    reader : callable, optional
        ``reader(value, file=..., section=...) -> object`` for ``"nested"``
        fields; ``value`` is the file value (a table, or e.g. a name string).
    writer : callable, optional
        ``writer(object) -> file value`` for ``"nested"`` fields.
    """

    key: str
    kind: str = "float"
    unit: str = ""
    to_si: Callable = _identity
    from_si: Callable = _identity
    gt: float | None = None
    ge: float | None = None
    lt: float | None = None
    le: float | None = None
    choices: tuple[str, ...] = ()
    min_length: int = 0
    reader: Callable | None = None
    writer: Callable | None = None

    def allowed(self) -> str:
        """Describe the allowed values in file units."""
        if self.choices:
            return ", ".join(repr(c) for c in self.choices)
        unit = f" {self.unit}" if self.unit else ""
        parts = []
        for op, bound in ((">", self.gt), (">=", self.ge), ("<", self.lt), ("<=", self.le)):
            if bound is not None:
                parts.append(f"{op} {_format_number(self.from_si(bound))}{unit}")
        return " and ".join(parts)

    def check_number(self, value: float) -> bool:
        """Whether an SI value is finite and lies within the bounds."""
        if not math.isfinite(value):
            return False
        return not (
            (self.gt is not None and not value > self.gt)
            or (self.ge is not None and not value >= self.ge)
            or (self.lt is not None and not value < self.lt)
            or (self.le is not None and not value <= self.le)
        )


def spec_field(
    key: str,
    default: Any = dataclasses.MISSING,
    *,
    default_factory: Any = dataclasses.MISSING,
    **spec,
) -> Any:
    """Declare a dataclass field with its file key, unit, kind and range.

    Parameters
    ----------
    key : str
        File key with unit suffix.
    default : object, optional
        Default value in SI.
    default_factory : callable, optional
        Builds the default (for nested spec objects).
    **spec
        Remaining :class:`FieldSpec` attributes.
    """
    return dataclasses.field(
        default=default,
        default_factory=default_factory,
        metadata={"spec": FieldSpec(key, **spec)},
    )


def nested_field(
    key: str, cls, reader: Callable | None = None, writer: Callable | None = None
) -> Any:
    """Declare a field holding a nested spec (a TOML sub-table by default).

    Parameters
    ----------
    key : str
        File key of the sub-table.
    cls : type
        Spec dataclass; its default instance is the field's default.
    reader, writer : callable, optional
        Default :func:`from_table` of ``cls`` and :func:`to_table`.
    """

    def read(table, *, file=None, section=None):
        return from_table(cls, table, file=file, section=section)

    return spec_field(
        key, default_factory=cls, kind="nested", reader=reader or read, writer=writer or to_table
    )


def _format_number(value: float) -> str:
    value = float(value)
    return repr(int(value)) if value.is_integer() and abs(value) < 1e15 else f"{value:.6g}"


def _spec_fields(obj_or_cls) -> list[tuple[dataclasses.Field, FieldSpec]]:
    return [(f, f.metadata["spec"]) for f in dataclasses.fields(obj_or_cls) if "spec" in f.metadata]


def _in_file_units(spec: FieldSpec, value: float) -> float:
    """Convert an SI number to file units with the fewest digits (12 to 17) that
    convert back to exactly ``value``, so files stay tidy and round-trip exactly."""
    exact = float(spec.from_si(value))
    for digits in range(12, 17):
        short = float(f"{exact:.{digits}g}")
        if float(spec.to_si(short)) == value:
            return short
    return exact


def _file_value(spec: FieldSpec, value):
    """An SI value as it appears in the file (for messages and writing)."""
    if spec.kind == "float":
        return _in_file_units(spec, value)
    if spec.kind == "floats":
        return [_in_file_units(spec, v) for v in value]
    if spec.kind == "intervals":
        return [[_in_file_units(spec, a), _in_file_units(spec, b)] for a, b in value]
    return value


def _range_error(spec: FieldSpec, value, problem: str = "out of range") -> SpecError:
    return SpecError(problem, key=spec.key, value=value, allowed=spec.allowed() or None)


def check_fields(obj) -> None:
    """Validate and normalise the spec fields of a dataclass instance in place.

    Numbers become ``float`` (or ``int``), sequences become tuples; values
    outside the declared range raise :class:`SpecError` naming the file key,
    the value in file units and the allowed range. Call from ``__post_init__``.
    """
    for field, spec in _spec_fields(obj):
        value = getattr(obj, field.name)
        if value is None or spec.kind == "nested":
            continue
        normalised = _normalise(spec, value)
        object.__setattr__(obj, field.name, normalised)


def _normalise(spec: FieldSpec, value):
    if spec.kind in ("float", "int"):
        if isinstance(value, bool) or not isinstance(value, int | float):
            try:
                value = float(value)  # numpy scalars
            except (TypeError, ValueError):
                raise _range_error(spec, value, "must be a number") from None
        if spec.kind == "int":
            if float(value) != int(value):
                raise _range_error(spec, value, "must be a whole number")
            value = int(value)
        else:
            value = float(value)
        if not spec.check_number(value):
            problem = "out of range" if math.isfinite(value) else "must be a finite number"
            raise _range_error(spec, _file_value(spec, value), problem)
        return value
    if spec.kind == "str":
        if not isinstance(value, str):
            raise _range_error(spec, value, "must be a string")
        if spec.choices and value not in spec.choices:
            raise _range_error(spec, value, "not a valid choice")
        return value
    if spec.kind == "floats":
        try:
            values = tuple(float(v) for v in value)
        except (TypeError, ValueError):
            raise _range_error(spec, value, "must be a list of numbers") from None
        if len(values) < spec.min_length:
            raise _range_error(spec, value, f"needs at least {spec.min_length} values")
        for v in values:
            if not spec.check_number(v):
                finite = math.isfinite(v)
                problem = "has a value out of range" if finite else "has a value not finite"
                raise _range_error(spec, _file_value(spec, values), problem)
        return values
    if spec.kind == "intervals":
        try:
            pairs = tuple((float(a), float(b)) for a, b in value)
        except (TypeError, ValueError):
            raise _range_error(spec, value, "must be a list of [start, end] pairs") from None
        for a, b in pairs:
            if not (spec.check_number(a) and spec.check_number(b)) or not b > a:
                raise _range_error(spec, _file_value(spec, pairs), "needs start < end within range")
        return pairs
    raise ValueError(f"unknown field kind {spec.kind!r}")  # programming error


def _to_si(spec: FieldSpec, value, *, file, section):
    """Convert a file value to SI, checking its type; errors name the key."""
    try:
        if spec.kind == "float":
            if isinstance(value, bool) or not isinstance(value, int | float):
                raise _range_error(spec, value, "must be a number")
            return spec.to_si(float(value))
        if spec.kind == "floats":
            if not isinstance(value, list) or any(
                isinstance(v, bool) or not isinstance(v, int | float) for v in value
            ):
                raise _range_error(spec, value, "must be a list of numbers")
            return tuple(float(spec.to_si(float(v))) for v in value)
        if spec.kind == "intervals":
            if not isinstance(value, list) or any(
                not isinstance(p, list)
                or len(p) != 2
                or any(isinstance(v, bool) or not isinstance(v, int | float) for v in p)
                for p in value
            ):
                raise _range_error(spec, value, "must be a list of [start, end] pairs")
            return tuple((float(spec.to_si(a)), float(spec.to_si(b))) for a, b in value)
        if spec.kind == "int" and (isinstance(value, bool) or not isinstance(value, int)):
            raise _range_error(spec, value, "must be a whole number")
        return value
    except SpecError as err:
        raise err.located(file=file, section=section) from None


def from_table(
    cls,
    table: Mapping[str, Any],
    *,
    file: str | PathLike | None = None,
    section: str | None = None,
    ignore: tuple[str, ...] = (),
):
    """Build a spec dataclass from a TOML table.

    Parameters
    ----------
    cls : type
        Dataclass whose fields are declared with :func:`spec_field`.
    table : mapping
        The parsed TOML table.
    file : path-like, optional
        File the table comes from (for messages and relative paths).
    section : str, optional
        Dotted name of the table in the file (for messages).
    ignore : tuple of str
        Keys handled by the caller (e.g. a ``type`` discriminator).

    Raises
    ------
    SpecError
        Unknown key (with the closest valid one), wrong type, out-of-range value.
    """
    if not isinstance(table, Mapping):
        raise SpecError("must be a table", file=file, key=section)
    fields = _spec_fields(cls)
    by_key = {spec.key: (field, spec) for field, spec in fields}
    for key in table:
        if key not in by_key and key not in ignore:
            raise unknown_name_error("key", key, [*by_key, *ignore], file=file, section=section)
    kwargs = {}
    for key, value in table.items():
        if key in ignore:
            continue
        field, spec = by_key[key]
        if spec.kind == "nested":
            sub = f"{section}.{key}" if section else key
            kwargs[field.name] = spec.reader(value, file=file, section=sub)
        else:
            kwargs[field.name] = _to_si(spec, value, file=file, section=section)
    try:
        return cls(**kwargs)
    except SpecError as err:
        raise err.located(file=file, section=section) from None


def to_table(obj) -> dict[str, Any]:
    """Write a spec dataclass as a table in file units (None fields omitted)."""
    table = {}
    for field, spec in _spec_fields(obj):
        value = getattr(obj, field.name)
        if value is None:
            continue
        table[spec.key] = spec.writer(value) if spec.kind == "nested" else _file_value(spec, value)
    return table


def from_variant_table(
    variants: Mapping[str, type],
    table: Mapping[str, Any],
    *,
    tag: str,
    default: str,
    what: str,
    file: str | PathLike | None = None,
    section: str | None = None,
):
    """Build one of several spec classes, chosen by a tag key of the table.

    Parameters
    ----------
    variants : mapping of str to type
        Tag value -> spec dataclass.
    table : mapping
        The TOML table; ``table[tag]`` selects the class (``default`` if absent).
    tag : str
        Key holding the variant name, e.g. ``"model"`` or ``"type"``.
    default : str
        Variant used when the tag is absent.
    what : str
        What the tag names, for messages (``"drive type"``).
    """
    if not isinstance(table, Mapping):
        raise SpecError("must be a table", file=file, key=section, value=table)
    name = table.get(tag, default)
    if name not in variants:
        raise unknown_name_error(what, str(name), variants, file=file, section=section, key=tag)
    return from_table(variants[name], table, file=file, section=section, ignore=(tag,))


def to_variant_table(obj, tag: str, name: str) -> dict[str, Any]:
    """Write a spec chosen by a tag key: ``{tag: name, **to_table(obj)}``."""
    return {tag: name, **to_table(obj)}


# --------------------------------------------------------------------------- TOML text


def _toml_value(value) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int):
        return repr(value)
    if isinstance(value, float):
        if math.isnan(value):
            return "nan"
        return repr(value)
    if isinstance(value, str):
        return json.dumps(value, ensure_ascii=False)
    if isinstance(value, list | tuple):
        return "[" + ", ".join(_toml_value(v) for v in value) + "]"
    raise TypeError(f"cannot write {type(value).__name__} to TOML")


def dumps(table: Mapping[str, Any], *, header: str = "") -> str:
    """Write a table tree (dicts of scalars, lists and dicts) as TOML text.

    Parameters
    ----------
    table : mapping
        Top-level table; nested mappings become ``[section]`` tables.
    header : str
        Comment lines written first (without the leading ``#``).
    """
    lines = [f"# {line}".rstrip() for line in header.splitlines()]
    if lines:
        lines.append("")

    def emit(tab: Mapping[str, Any], name: str | None) -> None:
        scalars = [(k, v) for k, v in tab.items() if not isinstance(v, Mapping)]
        tables = [(k, v) for k, v in tab.items() if isinstance(v, Mapping)]
        if name is not None:
            if lines and lines[-1] != "":
                lines.append("")
            lines.append(f"[{name}]")
        lines.extend(f"{k} = {_toml_value(v)}" for k, v in scalars)
        for key, sub in tables:
            emit(sub, key if name is None else f"{name}.{key}")

    emit(table, None)
    return "\n".join(lines) + "\n"
