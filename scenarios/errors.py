"""Input errors of the :mod:`scenarios` package.

Every problem with user input (a scenario file, a drive-cycle CSV, a keyword
argument) raises :class:`SpecError`, a :class:`ValueError` whose message names
where the problem is (file, line, section, key), the offending value, what is
allowed and, for unknown names, the closest known ones.
"""

from __future__ import annotations

import difflib
from collections.abc import Iterable
from os import PathLike

_UNSET = object()


class SpecError(ValueError):
    """Invalid input: a bad value, key, name or file.

    Parameters
    ----------
    problem : str
        What is wrong, e.g. ``"must be > 0"`` or ``"unknown key"``.
    file : str or path-like, optional
        File the value came from.
    line : int, optional
        1-based line number in ``file``.
    section : str, optional
        Dotted table name in a TOML file, e.g. ``"vehicle.rolling_resistance"``.
    key : str, optional
        Key (file spelling, with its unit suffix) or argument name.
    value : object, optional
        The offending value, in the units of ``key``.
    allowed : str, optional
        The allowed range or the allowed names.
    hint : str, optional
        How to fix it, e.g. ``"did you mean 'mass_kg'?"``.
    """

    def __init__(
        self,
        problem: str,
        *,
        file: str | PathLike | None = None,
        line: int | None = None,
        section: str | None = None,
        key: str | None = None,
        value: object = _UNSET,
        allowed: str | None = None,
        hint: str | None = None,
    ):
        self.problem = problem
        self.file = None if file is None else str(file)
        self.line = line
        self.section = section
        self.key = key
        self.value = value
        self.allowed = allowed
        self.hint = hint
        super().__init__(self._text())

    def _text(self) -> str:
        where = []
        if self.file is not None:
            where.append(self.file if self.line is None else f"{self.file}:{self.line}")
        elif self.line is not None:
            where.append(f"line {self.line}")
        if self.section:
            where.append(f"[{self.section}]")
        subject = ""
        if self.key is not None:
            subject = self.key if self.value is _UNSET else f"{self.key} = {self.value!r}"
        elif self.value is not _UNSET:
            subject = repr(self.value)
        head = " ".join(where)
        text = ": ".join(part for part in (head, subject, self.problem) if part)
        if self.allowed:
            text += f"; allowed: {self.allowed}"
        if self.hint:
            text += f"; {self.hint}"
        return text

    def __str__(self) -> str:
        return self._text()

    def located(
        self, *, file: str | PathLike | None = None, section: str | None = None
    ) -> SpecError:
        """Return a copy that also names the file and the enclosing TOML section.

        A section given here is prefixed to the error's own (``"vehicle"`` +
        ``"rolling_resistance"`` -> ``"vehicle.rolling_resistance"``); a file is
        only filled in when the error does not name one yet.
        """
        if section and self.section:
            section = f"{section}.{self.section}"
        return SpecError(
            self.problem,
            file=self.file if self.file is not None else file,
            line=self.line,
            section=section or self.section,
            key=self.key,
            value=self.value,
            allowed=self.allowed,
            hint=self.hint,
        )


def closest(name: str, names: Iterable[str]) -> str | None:
    """Return the known name most similar to ``name``, or None if none is close.

    Examples
    --------
    >>> closest("mass_kgs", ["mass_kg", "frontal_area_m2"])
    'mass_kg'
    """
    matches = difflib.get_close_matches(name, list(names), n=1, cutoff=0.5)
    return matches[0] if matches else None


def unknown_name_error(
    kind: str,
    name: str,
    names: Iterable[str],
    *,
    file: str | PathLike | None = None,
    section: str | None = None,
    key: str | None = None,
    hint: str | None = None,
) -> SpecError:
    """Build the error for a name that is not among the known ``names``.

    The message lists the available names and suggests the closest one.

    Parameters
    ----------
    kind : str
        What the name denotes, e.g. ``"scenario"``, ``"key"``, ``"drive cycle"``.
    name : str
        The unknown name.
    names : iterable of str
        The known names.
    file, section, key : optional
        Where the name was given (see :class:`SpecError`).
    hint : str, optional
        Further advice, after the suggestion of the closest name.
    """
    names = sorted(names)
    suggestion = closest(name, names)
    advice = [f"did you mean {suggestion!r}?"] if suggestion else []
    hint = "; ".join([*advice, *([hint] if hint else [])]) or None
    if key is None:
        return SpecError(
            f"unknown {kind} {name!r}",
            file=file,
            section=section,
            allowed=", ".join(names) or "(none)",
            hint=hint,
        )
    return SpecError(
        f"unknown {kind}",
        file=file,
        section=section,
        key=key,
        value=name,
        allowed=", ".join(names) or "(none)",
        hint=hint,
    )
