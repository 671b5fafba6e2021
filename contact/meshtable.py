"""MeshTable: tabulated tooth-mesh properties of a gear set, the input of the drivetrain models.

A :class:`MeshTable` wraps an :class:`xarray.Dataset` over the dimensions
``flank`` (``"drive"``, ``"coast"``), ``torque`` (pinion torque magnitude [N·m],
strictly increasing, >= 0), ``angle`` (pinion roll angle within one mesh period,
uniform on ``[0, 2*pi/N_p)``, periodic), ``pair`` (tooth pair index relative to
the reference pair) and ``xyz``. It is saved as one self-describing netCDF4/HDF5
file (``engine="h5netcdf"``) that ``xarray.open_dataset(path)`` opens in one line;
loading never unpickles.

Sign conventions (docs/architecture.md, "Sign conventions of the torsional mesh"):
``delta = lambda_p*theta_p - lambda_g*theta_g`` is the relative displacement along
the line of action (LOA), ``TE = theta_g - (N_p/N_g)*theta_p`` the transmission
error in gear angle and ``TE_loa = -lambda_g*TE``. The drive flank is loaded for
``delta > 0`` (mesh force ``F > 0``), the coast flank for ``delta < 0``; the
coordinate ``flank_sign`` holds +1 / -1. ``mesh_stiffness`` is the secant
stiffness of the force law ``F = k*(delta - e)``: with ``F_static = flank_sign *
torque / lambda_p``, ``loaded_te_loa = excitation_te_loa + F_static / k``.

Three sources build tables: :meth:`MeshTable.from_fourier` (Fourier coefficients
of stiffness and TE per torque level, as seeds 002 and 003 feed their dynamic
models), :meth:`MeshTable.from_csv` (external TCA/LTCA results) and, in later
issues, the computed LTCA (``source="computed"``).

References
----------
.. [1] M. Mohammadpour, S. Theodossiades, H. Rahnejat, P. Kelly, "Transmission
   efficiency and noise, vibration and harshness refinement of differential hypoid
   gear pairs", Proc. IMechE Part K 228(1):19-33, 2014. doi:10.1177/1464419313496559
.. [2] E. Buckingham, "Analytical Mechanics of Gears", McGraw-Hill, 1949 (Dover
   1963), chapter "Efficiencies of gears", pp. 395-425.
.. [3] F. L. Litvin, A. Fuentes, "Gear Geometry and Applied Theory", 2nd ed.,
   Cambridge University Press, 2004.
.. [4] ISO 23509:2016, "Bevel and hypoid gear geometry".
"""

from __future__ import annotations

import csv
import hashlib
import json
import math
import os
import re
import tomllib
import warnings
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import NamedTuple

import numpy as np
import xarray as xr
from scipy.interpolate import PchipInterpolator

from contact import __version__
from contact.errors import SpecError, TableRangeError, TableRangeWarning, unknown_name_error
from contact.units import UNITS, to_si, unit_suffix, units_of

FLANKS = ("drive", "coast")
FLANK_SIGN = {"drive": 1, "coast": -1}
SOURCES = ("computed", "fourier", "imported-csv")
INTERPOLATIONS = ("linear", "pchip")
TE_KINDS = ("unloaded", "loaded")

FLANK_CONVENTION = (
    "theta_p, theta_g positive in forward rotation; delta = lambda_p*theta_p - lambda_g*theta_g; "
    "TE = theta_g - (N_p/N_g)*theta_p, TE_loa = -lambda_g*TE; drive flank loaded for delta > 0 "
    "(F > 0), coast flank for delta < 0 (F < 0); torque = pinion torque magnitude; "
    "loaded_te_loa = excitation_te_loa + flank_sign*torque/(lambda_p*mesh_stiffness)"
)

#: Relative tolerance of the uniform angle grid, in angle steps.
ANGLE_GRID_TOLERANCE = 1e-4
#: Allowed deviation of the sum of load shares from 1.
LOAD_SHARE_SUM_TOLERANCE = 1e-3

_MESH = ("flank", "torque", "angle")
_PAIR = (*_MESH, "pair")


@dataclass(frozen=True)
class _Variable:
    dims: tuple[str, ...]
    units: str
    long_name: str
    required: bool = False  # required variables may not contain NaN


VARIABLES: dict[str, _Variable] = {
    "mesh_stiffness": _Variable(
        _MESH, "N/m", "secant mesh stiffness along the line of action", True
    ),
    "unloaded_te": _Variable(
        ("flank", "angle"), "rad", "unloaded transmission error theta_g - (N_p/N_g)*theta_p"
    ),
    "unloaded_te_loa": _Variable(
        ("flank", "angle"), "m", "unloaded transmission error along the line of action"
    ),
    "loaded_te": _Variable(_MESH, "rad", "loaded transmission error (gear angle)", True),
    "loaded_te_loa": _Variable(
        _MESH, "m", "loaded transmission error along the line of action", True
    ),
    "excitation_te_loa": _Variable(
        _MESH,
        "m",
        "excitation e of the mesh force law F = k*(delta - e), along the line of action",
        True,
    ),
    "pairs_in_contact": _Variable(_MESH, "1", "number of tooth pairs in contact"),
    "load_share": _Variable(_PAIR, "1", "share of the mesh force carried by the tooth pair", True),
    "contact_point": _Variable((*_PAIR, "xyz"), "m", "contact point in the gear-set frame"),
    "contact_normal": _Variable((*_PAIR, "xyz"), "1", "unit normal of the contact"),
    "pinion_rotation_radius": _Variable(
        _PAIR, "m", "directional rotation radius of the pinion along the contact normal"
    ),
    "gear_rotation_radius": _Variable(
        _PAIR, "m", "directional rotation radius of the gear along the contact normal"
    ),
    "sliding_velocity": _Variable(
        _PAIR, "m/(rad/s)", "sliding velocity per unit pinion speed (its magnitude sets friction)"
    ),
    "entrainment_velocity": _Variable(
        _PAIR, "m/(rad/s)", "entrainment (mean surface) velocity per unit pinion speed"
    ),
    "rx": _Variable(_PAIR, "m", "principal relative radius of curvature along x of the contact"),
    "ry": _Variable(_PAIR, "m", "principal relative radius of curvature along y of the contact"),
    "semi_axis_a": _Variable(_PAIR, "m", "major semi-axis of the Hertz contact ellipse"),
    "semi_axis_b": _Variable(_PAIR, "m", "minor semi-axis of the Hertz contact ellipse"),
    "max_pressure": _Variable(
        _PAIR,
        "Pa",
        "maximum contact pressure of the pair (Hertz p0, or the largest cell pressure of an LTCA)",
    ),
}

#: Per-pair fields with one value per (flank, torque, angle, pair); NaN = pair not in contact.
PAIR_SCALARS = tuple(n for n, v in VARIABLES.items() if v.dims == _PAIR and n != "load_share")

#: Quantity of each per-pair scalar field, for unit conversion at the file boundary.
_PAIR_QUANTITY = {
    "pinion_rotation_radius": "length",
    "gear_rotation_radius": "length",
    "sliding_velocity": "velocity_per_pinion_speed",
    "entrainment_velocity": "velocity_per_pinion_speed",
    "rx": "length",
    "ry": "length",
    "semi_axis_a": "length",
    "semi_axis_b": "length",
    "max_pressure": "pressure",
}

_REQUIRED_ATTRS: dict[str, type | tuple[type, ...]] = {
    "gearset": str,
    "pinion_teeth": (int, np.integer),
    "gear_teeth": (int, np.integer),
    "flank_convention": str,
    "misalignment_json": str,
    "source": str,
    "library_version": str,
    "interpolation": str,
    "effective_face_width_m": (float, np.floating),
    "lambda_p_m": (float, np.floating),
    "lambda_g_m": (float, np.floating),
}


# --------------------------------------------------------------------------- formulas


def gear_mean_pitch_radius(outer_cone_distance, face_width, pitch_angle):
    """Mean pitch radius of a bevel or hypoid gear.

    Parameters
    ----------
    outer_cone_distance : float or array_like [m]
    face_width : float or array_like [m]
    pitch_angle : float or array_like [rad]

    Returns
    -------
    float or numpy.ndarray [m]

    Notes
    -----
    ``r_m = (A_o - b/2) * sin(delta)``: the mean point lies at mid face width on the
    pitch cone, at the mean cone distance ``A_m = A_o - b/2`` from the apex [3]_.
    """
    return (np.asarray(outer_cone_distance) - 0.5 * np.asarray(face_width)) * np.sin(pitch_angle)


def pinion_mean_pitch_radius(
    gear_mean_radius, pinion_teeth, gear_teeth, pinion_spiral_angle, gear_spiral_angle
):
    """Pinion mean pitch radius of a hypoid pair from the gear mean point.

    Parameters
    ----------
    gear_mean_radius : float or array_like [m]
    pinion_teeth, gear_teeth : int
    pinion_spiral_angle, gear_spiral_angle : float or array_like [rad]
        Mean spiral angles.

    Returns
    -------
    float or numpy.ndarray [m]

    Notes
    -----
    The pitch-line velocities of pinion and gear at the common mean point have
    equal components normal to the tooth trace, ``v_p cos(psi_p) = v_g cos(psi_g)``
    with ``v = omega*r`` and ``omega_g/omega_p = N_p/N_g``, hence
    ``r_mp = r_mg (N_p/N_g) cos(psi_g)/cos(psi_p)``, the mean-point relation of
    hypoid geometry (ISO 23509 [4]_).
    """
    return (
        np.asarray(gear_mean_radius)
        * pinion_teeth
        / gear_teeth
        * np.cos(gear_spiral_angle)
        / np.cos(pinion_spiral_angle)
    )


def directional_rotation_radius(mean_radius, normal_pressure_angle, spiral_angle):
    """Directional rotation radius of a member at its mean pitch point.

    Parameters
    ----------
    mean_radius : float or array_like [m]
    normal_pressure_angle : float or array_like [rad]
    spiral_angle : float or array_like [rad]

    Returns
    -------
    float or numpy.ndarray [m]
        ``lambda = (r x n) . a``, the moment arm of the unit tooth normal about the axis.

    Notes
    -----
    In the pitch plane the normal has the component ``cos(alpha_n)`` perpendicular
    to the tooth trace, which makes the angle ``psi`` with the circumferential
    direction's normal (the cone generatrix); the out-of-plane component
    ``sin(alpha_n)`` lies in the axial plane and has no moment about the axis.
    Hence ``lambda = r_m cos(alpha_n) cos(psi)``. With the pinion radius of
    :func:`pinion_mean_pitch_radius`, ``lambda_g/lambda_p = N_g/N_p`` exactly.
    """
    return np.asarray(mean_radius) * np.cos(normal_pressure_angle) * np.cos(spiral_angle)


def lengthwise_sliding_per_pinion_speed(pinion_mean_radius, pinion_spiral_angle, gear_spiral_angle):
    """Lengthwise sliding velocity of a hypoid pair at the mean point per unit pinion speed.

    Parameters
    ----------
    pinion_mean_radius : float or array_like [m]
    pinion_spiral_angle, gear_spiral_angle : float or array_like [rad]
        Mean spiral angles.

    Returns
    -------
    float or numpy.ndarray [m/s per rad/s]
        Magnitude of the sliding velocity along the tooth trace divided by the
        pinion speed.

    Notes
    -----
    With equal normal components ``v_p cos(psi_p) = v_g cos(psi_g)`` the surfaces
    slide along the trace at ``v_s = v_p sin(psi_p) - v_g sin(psi_g) =
    v_p sin(psi_p - psi_g)/cos(psi_g)``, ``v_p = omega_p r_mp``; this is the
    classical pitch-point sliding of hypoid gears [2]_. The profile-direction
    sliding vanishes at the pitch point and is neglected, so this is an estimate
    for the mean point, not a contact-path value; spiral bevel gears
    (``psi_p = psi_g``) give zero.
    """
    return np.abs(
        np.asarray(pinion_mean_radius)
        * np.sin(np.subtract(pinion_spiral_angle, gear_spiral_angle))
        / np.cos(gear_spiral_angle)
    )


def static_deflection_loa(torque, stiffness, lambda_p, flank_sign=1):
    """Quasi-static mesh deflection along the line of action under a pinion torque.

    Parameters
    ----------
    torque : float or numpy.ndarray or xarray.DataArray [N·m]
        Pinion torque magnitude.
    stiffness : float or array_like [N/m]
        Secant mesh stiffness.
    lambda_p : float [m]
        Directional rotation radius of the pinion.
    flank_sign : int
        +1 for the drive flank, -1 for the coast flank.

    Returns
    -------
    float or numpy.ndarray [m]

    Notes
    -----
    Secant stiffness rule of docs/architecture.md: ``F_static = flank_sign*T/lambda_p``
    and ``loaded_te_loa - excitation_te_loa = F_static / k``.
    """
    return flank_sign * torque / (lambda_p * stiffness)


def te_to_loa(te, lambda_g):
    """Transmission error in gear angle [rad] to displacement along the line of action [m].

    ``TE_loa = -lambda_g * TE`` with ``TE = theta_g - (N_p/N_g) theta_p`` (seed 001).
    """
    return -lambda_g * te


def te_from_loa(te_loa, lambda_g):
    """Displacement along the line of action [m] to transmission error in gear angle [rad]."""
    return -te_loa / lambda_g


def fourier_series(angle, mean, cos, sin, pinion_teeth):
    """Evaluate a Fourier series in the mesh order of the pinion angle.

    Parameters
    ----------
    angle : array_like [rad]
        Pinion angles, shape ``(n,)``.
    mean : float or array_like
        Mean value(s), shape ``(...)``.
    cos, sin : array_like
        Coefficients of harmonics 1..H of the mesh order, shape ``(..., H)``.
    pinion_teeth : int

    Returns
    -------
    numpy.ndarray
        ``mean + sum_h cos_h cos(h N_p angle) + sin_h sin(h N_p angle)``, shape ``(..., n)``.
    """
    cos, sin = np.asarray(cos, dtype=float), np.asarray(sin, dtype=float)
    phase = np.multiply.outer(np.arange(1, cos.shape[-1] + 1) * pinion_teeth, np.asarray(angle))
    return np.asarray(mean, dtype=float)[..., None] + cos @ np.cos(phase) + sin @ np.sin(phase)


def friction_arm(load_share, sliding_velocity):
    """Load-share-weighted sliding velocity per unit pinion speed.

    Parameters
    ----------
    load_share : array_like [-]
        Shares of the mesh force per pair, last axis = pair.
    sliding_velocity : array_like [m/s per rad/s]
        Sliding velocity per unit pinion speed per pair (NaN where not in contact).

    Returns
    -------
    numpy.ndarray [m]
        ``sum_j s_j |v_j|`` over the pairs in contact; NaN where a loaded pair has
        an unknown sliding velocity.

    Notes
    -----
    With the pinion friction torque ``T_f = -mu |F| friction_arm`` the friction
    power ``-T_f omega_p = mu |F| sum_j s_j |v_j| omega_p`` equals the sum of
    ``mu F_j |v_s,j|`` over the pairs, the loss of seed 003 (Fig. 11 text) [1]_.
    """
    share = np.asarray(load_share, dtype=float)
    speed = np.abs(np.asarray(sliding_velocity, dtype=float))
    loaded = share > 0.0
    arm = np.where(loaded, share * np.where(loaded, speed, 0.0), 0.0).sum(axis=-1)
    return np.where((loaded & np.isnan(speed)).any(axis=-1), np.nan, arm)


# --------------------------------------------------------------------------- MeshSlice


# MeshSample(...) runs a Python-level __new__; tuple.__new__ builds the same object ~2x faster
_new_tuple = tuple.__new__

#: Mesh-level arrays of a MeshSlice, one value per grid angle.
_SLICE_MESH = ("stiffness", "excitation_te_loa", "loaded_te_loa", "friction_arm")


class MeshSample(NamedTuple):
    """Mesh properties at one pinion angle (returned by :meth:`MeshSlice.lookup`)."""

    stiffness: float  #: [N/m]
    excitation_te_loa: float  #: [m]
    friction_arm: float  #: [m]


@dataclass(frozen=True, eq=False)
class MeshSlice:
    """Periodic 1-D mesh tables at one torque level, for fast lookups in a dynamic model.

    All arrays are sampled on the uniform angle grid ``i*angle_step``,
    ``i = 0 .. n-1``, of one mesh period ``period = n*angle_step``.

    Attributes
    ----------
    flank : str
    torque : float [N·m]
        Torque level the slice was interpolated at.
    period : float [rad]
        Mesh period ``2*pi/N_p``.
    angle_step : float [rad]
    stiffness : numpy.ndarray [N/m], shape (n,)
    excitation_te_loa : numpy.ndarray [m], shape (n,)
    loaded_te_loa : numpy.ndarray [m], shape (n,)
    friction_arm : numpy.ndarray [m], shape (n,)
        Load-share-weighted sliding velocity per unit pinion speed (:func:`friction_arm`).
    pair : numpy.ndarray [-], shape (m,)
        Tooth pair indices.
    load_share : numpy.ndarray [-], shape (n, m)
    sliding_velocity : numpy.ndarray [m/s per rad/s], shape (n, m)
        NaN where the pair is out of contact.
    """

    flank: str
    torque: float
    period: float
    angle_step: float
    stiffness: np.ndarray
    excitation_te_loa: np.ndarray
    loaded_te_loa: np.ndarray
    friction_arm: np.ndarray
    pair: np.ndarray
    load_share: np.ndarray
    sliding_velocity: np.ndarray
    _columns: tuple = field(init=False, repr=False)

    def __post_init__(self):
        n = round(self.period / self.angle_step)
        if n < 2 or not math.isclose(n * self.angle_step, self.period, rel_tol=1e-12):
            raise SpecError(
                f"MeshSlice: period {self.period!r} rad is not a multiple (>= 2) of "
                f"angle_step {self.angle_step!r} rad"
            )
        shapes = {name: (n,) for name in _SLICE_MESH}
        shapes |= {
            "pair": (len(self.pair),),
            "load_share": (n, len(self.pair)),
            "sliding_velocity": (n, len(self.pair)),
        }
        for name, shape in shapes.items():
            array = np.array(getattr(self, name), dtype=np.int64 if name == "pair" else float)
            if array.shape != shape:
                raise SpecError(f"MeshSlice: {name} must have shape {shape}, got {array.shape}")
            array.flags.writeable = False
            object.__setattr__(self, name, array)
        # wrapped Python lists (first sample appended) for scalar lookups without numpy
        columns = tuple(
            [*getattr(self, name).tolist(), float(getattr(self, name)[0])]
            for name in MeshSample._fields
        )
        object.__setattr__(self, "_columns", (n, 1.0 / self.angle_step, *columns))

    def lookup(self, angle: float) -> MeshSample:
        """Periodic linear interpolation at a pinion angle, in plain scalar Python.

        Parameters
        ----------
        angle : float [rad]
            Any real pinion angle; it is wrapped into the mesh period.

        Returns
        -------
        MeshSample
            ``(stiffness [N/m], excitation_te_loa [m], friction_arm [m])``.
        """
        n, inv_step, k, e, a = self._columns
        u = angle * inv_step
        i = math.floor(u)
        w = u - i
        i %= n
        k0, e0, a0 = k[i], e[i], a[i]
        return _new_tuple(
            MeshSample,
            (k0 + w * (k[i + 1] - k0), e0 + w * (e[i + 1] - e0), a0 + w * (a[i + 1] - a0)),
        )


# --------------------------------------------------------------------------- MeshTable

#: Quantities interpolated by :meth:`MeshTable.evaluate`, in the column order of the interpolant.
_EVALUATED = (
    "stiffness",
    "excitation_te_loa",
    "loaded_te_loa",
    "pairs_in_contact",
    "sliding_velocity_mean",
)


class MeshTable:
    """Tooth-mesh tables of a gear set over flank x torque x pinion angle (x pair).

    Parameters
    ----------
    dataset : xarray.Dataset
        A dataset with every dimension, variable and attribute of the MeshTable
        contract (docs/architecture.md); it is copied, validated and made
        read-only. Use the builders :meth:`from_fourier`, :meth:`from_csv` or
        :meth:`load` rather than assembling one by hand.
    origin : str, optional
        File or description used in error messages.

    Raises
    ------
    SpecError
        Naming the field and the offending index and value when the dataset
        breaks the contract: torque not strictly increasing or negative, angle
        grid not uniform on ``[0, 2*pi/N_p)``, stiffness not finite and > 0,
        NaN in a required field, load shares outside [0, 1] or not summing to 1,
        TE fields inconsistent with the secant stiffness rule.

    Notes
    -----
    ``interpolation`` (global attribute) is ``"linear"`` or ``"pchip"`` in torque
    (PCHIP, the monotone piecewise-cubic Hermite interpolant, is used rather than a
    cubic spline because it cannot overshoot, so an interpolated stiffness stays
    within its neighbours and positive). In angle the interpolation is always
    linear and periodic. Columns that contain NaN (unknown values) are interpolated
    linearly.
    """

    def __init__(self, dataset: xr.Dataset, *, origin: str = "MeshTable dataset"):
        ds = dataset.copy(deep=True)
        ds.attrs.pop("content_hash", None)
        _validate(ds, origin)
        for var in ds.variables.values():
            var.values.flags.writeable = False
        ds.attrs["content_hash"] = _content_hash(ds)
        self._ds = ds
        self._interpolants: dict[str, _TorqueInterpolant] = {}
        self._clamp_warned = False

    # ---- properties
    @property
    def dataset(self) -> xr.Dataset:
        """The underlying dataset (a shallow copy; its arrays are read-only)."""
        return self._ds.copy(deep=False)

    @property
    def content_hash(self) -> str:
        """SHA-256 of the numeric content and the describing attributes (hex)."""
        return self._ds.attrs["content_hash"]

    @property
    def pinion_teeth(self) -> int:
        return int(self._ds.attrs["pinion_teeth"])

    @property
    def gear_teeth(self) -> int:
        return int(self._ds.attrs["gear_teeth"])

    @property
    def lambda_p(self) -> float:
        """Mean directional rotation radius of the pinion [m]."""
        return float(self._ds.attrs["lambda_p_m"])

    @property
    def lambda_g(self) -> float:
        """Mean directional rotation radius of the gear [m]."""
        return float(self._ds.attrs["lambda_g_m"])

    def rotation_radius(self, flank: str) -> float:
        """Pinion rotation radius at one flank's own mean point [m].

        Parameters
        ----------
        flank : {"drive", "coast"}

        Returns
        -------
        float [m]
            :attr:`lambda_p` on the drive flank; on the coast flank the
            attribute ``coast_rotation_radius_m`` of a computed table (its
            own line of action, along which its stiffness is
            ``mesh_stiffness*(lambda_p/r)**2``), else :attr:`lambda_p`
            (tables that give one line of action for both flanks).
        """
        if flank not in FLANKS:
            raise unknown_name_error("flank", flank, FLANKS)
        if flank == "coast" and "coast_rotation_radius_m" in self._ds.attrs:
            return float(self._ds.attrs["coast_rotation_radius_m"])
        return self.lambda_p

    @property
    def period(self) -> float:
        """Mesh period in pinion angle, ``2*pi/N_p`` [rad]."""
        return 2.0 * math.pi / self.pinion_teeth

    @property
    def angle_step(self) -> float:
        """Spacing of the angle grid [rad]."""
        return self.period / self._ds.sizes["angle"]

    def torque_range(self, flank: str) -> tuple[float, float]:
        """Tabulated pinion torque range ``(T_min, T_max)`` [N·m] of a flank."""
        _check_flank(flank)
        torque = self._ds["torque"].values
        return float(torque[0]), float(torque[-1])

    def __repr__(self) -> str:
        a = self._ds.attrs
        lo, hi = self.torque_range("drive")
        return (
            f"<MeshTable {a['gearset']!r} source={a['source']!r} {a['pinion_teeth']}x"
            f"{a['gear_teeth']} torque {lo:g}..{hi:g} N·m x {self._ds.sizes['angle']} angles "
            f"hash={self.content_hash[:12]}>"
        )

    # ---- persistence
    def save(self, path: str | os.PathLike) -> None:
        """Write the table to one netCDF4/HDF5 file (h5netcdf engine)."""
        self._ds.to_netcdf(path, engine="h5netcdf")

    @classmethod
    def load(cls, path: str | os.PathLike) -> MeshTable:
        """Read a table written by :meth:`save`; the stored content hash is verified."""
        try:
            with xr.open_dataset(path, engine="h5netcdf") as opened:
                ds = opened.load()
        except (OSError, ValueError) as err:
            raise SpecError(f"{path}: cannot read a MeshTable netCDF file: {err}") from err
        table = cls(ds, origin=str(path))
        stored = ds.attrs.get("content_hash")
        if stored != table.content_hash:
            raise SpecError(
                f"{path}: content_hash {stored!r} does not match the content "
                f"({table.content_hash!r}); the file was modified or is corrupt"
            )
        return table

    # ---- interpolation
    def evaluate(self, angle, torque, flank: str = "drive", out_of_range: str = "error") -> dict:
        """Interpolate the mesh properties at pinion angles and torques.

        Parameters
        ----------
        angle : float or array_like [rad]
            Pinion angle; any real value, wrapped into the mesh period (linear,
            periodic interpolation).
        torque : float or array_like [N·m]
            Pinion torque magnitude, broadcast against ``angle``; interpolated as
            the ``interpolation`` attribute says.
        flank : {"drive", "coast"}
        out_of_range : {"error", "clamp"}
            ``"error"`` raises :class:`~contact.errors.TableRangeError` for a torque
            outside :meth:`torque_range`; ``"clamp"`` clamps it to the range and
            issues one :class:`~contact.errors.TableRangeWarning` per table.

        Returns
        -------
        dict of numpy.ndarray
            ``stiffness`` [N/m], ``excitation_te_loa`` [m], ``loaded_te_loa`` [m],
            ``pairs_in_contact`` [-] (NaN if unknown), ``sliding_velocity_mean``
            [m/s per rad/s] (load-share-weighted, equal to the friction arm [m]),
            each of the broadcast shape of ``angle`` and ``torque``.
        """
        angle, torque = np.broadcast_arrays(
            np.asarray(angle, dtype=float), self._checked_torque(torque, flank, out_of_range)
        )
        if not np.all(np.isfinite(angle)):
            bad = float(angle[~np.isfinite(angle)].flat[0])
            raise TableRangeError(
                f"pinion angle {bad!r} rad given to mesh table {self._ds.attrs['gearset']!r}; "
                "allowed: a finite angle"
            )
        u = angle / self.angle_step
        base = np.floor(u)
        weight = (u - base)[..., None]
        n = self._ds.sizes["angle"]
        i0 = base.astype(np.int64) % n
        interp = self._interpolant(flank)
        v0 = interp(torque, i0)
        values = v0 + weight * (interp(torque, (i0 + 1) % n) - v0)
        return {key: values[..., col] for col, key in enumerate(_EVALUATED)}

    def angle_slice(
        self, torque: float, flank: str = "drive", out_of_range: str = "error"
    ) -> MeshSlice:
        """Periodic 1-D tables at one torque level (see :class:`MeshSlice`).

        Parameters
        ----------
        torque : float [N·m]
            Pinion torque magnitude (checked as in :meth:`evaluate`).
        flank : {"drive", "coast"}
        out_of_range : {"error", "clamp"}

        Returns
        -------
        MeshSlice
        """
        level = float(self._checked_torque(float(torque), flank, out_of_range))
        n = self._ds.sizes["angle"]
        values = self._interpolant(flank)(np.full(n, level), np.arange(n))
        mesh = dict(zip(_EVALUATED, values[:, : len(_EVALUATED)].T, strict=True))
        per_pair = values[:, len(_EVALUATED) :]
        n_pair = self._ds.sizes["pair"]
        return MeshSlice(
            flank=flank,
            torque=level,
            period=self.period,
            angle_step=self.angle_step,
            stiffness=mesh["stiffness"],
            excitation_te_loa=mesh["excitation_te_loa"],
            loaded_te_loa=mesh["loaded_te_loa"],
            friction_arm=mesh["sliding_velocity_mean"],
            pair=self._ds["pair"].values,
            load_share=per_pair[:, :n_pair],
            sliding_velocity=per_pair[:, n_pair:],
        )

    def _checked_torque(self, torque, flank: str, out_of_range: str):
        _check_flank(flank)
        if out_of_range not in ("error", "clamp"):
            raise unknown_name_error("out_of_range mode", out_of_range, ("error", "clamp"))
        torque = np.asarray(torque, dtype=float)
        lo, hi = self.torque_range(flank)
        outside = ~((torque >= lo) & (torque <= hi))
        if not outside.any():
            return torque
        offending = float(torque[outside].flat[0]) if torque.ndim else float(torque)
        message = (
            f"torque {offending!r} N·m is outside the {flank}-flank range [{lo:g}, {hi:g}] N·m "
            f"of mesh table {self._ds.attrs['gearset']!r}"
        )
        if out_of_range == "error" or np.isnan(torque).any():
            raise TableRangeError(
                message + "; torque is the pinion torque magnitude (negative "
                "pinion torque loads the coast flank), or pass out_of_range='clamp'"
            )
        if not self._clamp_warned:
            self._clamp_warned = True
            warnings.warn(
                message + "; clamped to the range (warned once per table)",
                TableRangeWarning,
                stacklevel=3,
            )
        return np.clip(torque, lo, hi)

    def _interpolant(self, flank: str) -> _TorqueInterpolant:
        """Interpolant of the :data:`_EVALUATED` columns, then load shares and sliding per pair."""
        if flank not in self._interpolants:
            ds = self._ds.sel(flank=flank)
            share, speed = ds["load_share"].values, ds["sliding_velocity"].values
            mesh = {
                "stiffness": ds["mesh_stiffness"].values,
                "excitation_te_loa": ds["excitation_te_loa"].values,
                "loaded_te_loa": ds["loaded_te_loa"].values,
                "pairs_in_contact": ds["pairs_in_contact"].values,
                "sliding_velocity_mean": friction_arm(share, speed),
            }
            stacked = np.stack([mesh[key] for key in _EVALUATED], axis=-1)
            self._interpolants[flank] = _TorqueInterpolant(
                ds["torque"].values,
                np.concatenate([stacked, share, speed], axis=-1),
                self._ds.attrs["interpolation"],
            )
        return self._interpolants[flank]

    # ---- sources
    @classmethod
    def from_fourier(cls, spec: Mapping | str | os.PathLike) -> MeshTable:
        """Build a table from Fourier coefficients of stiffness and TE per torque level.

        Parameters
        ----------
        spec : dict or path of a TOML file
            Keys carry their unit (``<name>_<unit>``, units of :mod:`contact.units`):

            - ``gearset`` (str), optional ``name``, ``description`` (str),
              ``references`` (list of str);
            - ``pinion_teeth``, ``gear_teeth`` (int);
            - ``effective_face_width_mm`` (any length unit);
            - ``angle_samples`` (int >= 8, default 64) per mesh period;
            - ``interpolation`` (``"linear"`` default or ``"pchip"``) in torque;
            - ``te_kind``: ``"unloaded"`` (the TE given is the unloaded TE, torque
              independent, and is the excitation ``e``) or ``"loaded"`` (the TE
              given per torque level is the loaded TE; ``e`` follows from the
              secant rule and the unloaded TE is unknown, NaN);
            - ``torque_Nm``: pinion torque levels, strictly increasing, >= 0,
              shared by both flanks;
            - ``[mean_point]``: ``gear_outer_cone_distance_mm``,
              ``gear_face_width_mm``, ``gear_pitch_angle_deg``,
              ``pinion_spiral_angle_deg``, ``gear_spiral_angle_deg``,
              ``normal_pressure_angle_deg`` (any length/angle unit) — the
              mean-point data from which ``lambda_p``, ``lambda_g`` and the sliding
              velocity are derived;
            - ``[drive]`` and ``[coast]``, each with
              ``stiffness_mean_N_per_um`` (one per torque level),
              ``stiffness_cos_N_per_um`` and ``stiffness_sin_N_per_um`` (one list of
              harmonics 1..H of the mesh order per torque level), and
              ``te_mean_<unit>``, ``te_cos_<unit>``, ``te_sin_<unit>`` with an angle
              unit (TE in gear angle, seed 001 sign) or a length unit (along the
              LOA): scalar / lists of harmonics for ``te_kind="unloaded"``, one
              value / list per torque level for ``"loaded"``.

        Returns
        -------
        MeshTable
            ``source="fourier"``; one equivalent pair ``0`` with load share 1 that
            carries the mean-point sliding velocity and rotation radii; the other
            per-pair fields and ``pairs_in_contact`` are NaN (unknown).

        Notes
        -----
        At pinion angle ``phi`` a quantity is ``mean + sum_h a_h cos(h N_p phi) +
        b_h sin(h N_p phi)`` (:func:`fourier_series`), seed 003's "Fourier
        functions" of stiffness produced from TCA per torque [1]_. The mean-point
        geometry uses :func:`gear_mean_pitch_radius`,
        :func:`pinion_mean_pitch_radius`, :func:`directional_rotation_radius`
        (``lambda_g = (N_g/N_p) lambda_p``) and
        :func:`lengthwise_sliding_per_pinion_speed`; the loaded or excitation TE
        follows from :func:`static_deflection_loa`.
        """
        return cls(_fourier_dataset(*_read_spec(spec)), origin=_spec_origin(spec))

    @classmethod
    def from_csv(
        cls,
        path: str | os.PathLike,
        *,
        pinion_teeth: int,
        gear_teeth: int,
        lambda_p: float,
        lambda_g: float,
        gearset: str = "unknown",
        effective_face_width: float = math.nan,
        interpolation: str = "linear",
        misalignment: Mapping | None = None,
        description: str = "",
    ) -> MeshTable:
        """Import an external TCA/LTCA result table from a CSV file.

        Parameters
        ----------
        path : path of the CSV file
        pinion_teeth, gear_teeth : int
        lambda_p, lambda_g : float [m]
            Mean directional rotation radii; ``lambda_g/lambda_p`` must equal
            ``gear_teeth/pinion_teeth``.
        gearset : str
        effective_face_width : float [m], optional (NaN = unknown)
        interpolation : {"linear", "pchip"}
        misalignment : dict, optional
            Misalignment state the table was computed for (stored as JSON).
        description : str

        Returns
        -------
        MeshTable
            ``source="imported-csv"``.

        Notes
        -----
        File layout: lines starting with ``#`` are comments; the first other line
        is the header; one row per (flank, torque, pinion angle), rows grouped by
        flank, then by torque (increasing), then by angle (strictly increasing);
        every (flank, torque) block has the same angle grid, uniform on
        ``[0, 360°/N_p)`` (first sample 0, ``n`` samples), and both flanks have the
        same torques. Columns (unit in the name, any unit of :mod:`contact.units`):

        ============================  ==============================================
        ``flank``                     ``drive`` or ``coast`` (required)
        ``pinion_angle_deg`` / _rad   pinion roll angle in the mesh period (required)
        ``torque_Nm``                 pinion torque magnitude >= 0 (required)
        ``mesh_stiffness_N_per_um``   secant mesh stiffness along the LOA (required)
        ``loaded_te_urad`` or         loaded TE in gear angle (seed 001 sign,
        ``loaded_te_loa_um``          ``theta_g - N_p/N_g theta_p``) or along the
                                      LOA (``-lambda_g TE``); exactly one (required)
        ``unloaded_te_urad`` or       unloaded TE, same for every torque (optional)
        ``unloaded_te_loa_um``
        ``load_share_pair<j>``        load share of pair ``j`` (e.g. ``pair-1``,
                                      ``pair0``, ``pair1``), 0 when out of contact
        ``<field>_pair<j>_<unit>``    per-pair ``sliding_velocity`` /
                                      ``entrainment_velocity`` (``mm_per_rad``),
                                      ``pinion_rotation_radius``,
                                      ``gear_rotation_radius``, ``rx``, ``ry``,
                                      ``semi_axis_a``, ``semi_axis_b`` (``mm``),
                                      ``max_pressure`` (``MPa``); empty = unknown
        ============================  ==============================================

        Without load-share columns the mesh is one equivalent pair 0 with load share
        1 and ``pairs_in_contact`` is NaN; otherwise ``pairs_in_contact`` counts
        the pairs with a positive share. The excitation is
        ``e = loaded_te_loa - flank_sign*T/(lambda_p*k)`` (:func:`static_deflection_loa`).
        Errors name the file, line and column.
        """
        dataset = _csv_dataset(
            Path(path),
            pinion_teeth=pinion_teeth,
            gear_teeth=gear_teeth,
            lambda_p=lambda_p,
            lambda_g=lambda_g,
            gearset=gearset,
            effective_face_width=effective_face_width,
            interpolation=interpolation,
            misalignment=misalignment or {},
            description=description,
        )
        return cls(dataset, origin=str(path))


# --------------------------------------------------------------------------- interpolation


class _TorqueInterpolant:
    """Piecewise polynomials in torque of stacked quantities at every grid angle.

    ``values`` has shape (n_torque, n_angle, n_quantity); the coefficients follow
    scipy's ``PPoly`` layout, (degree + 1, n_torque - 1, n_angle, n_quantity) in
    powers of ``torque - torque[j]``.
    """

    def __init__(self, torque: np.ndarray, values: np.ndarray, method: str):
        slope = np.diff(values, axis=0) / np.diff(torque)[:, None, None]
        coefficients = np.stack([slope, values[:-1]])
        if method == "pchip":
            known = np.isfinite(values).all(axis=0)
            cubic = PchipInterpolator(torque, np.where(known, values, 0.0), axis=0).c
            padded = np.concatenate([np.zeros_like(coefficients), coefficients])
            coefficients = np.where(known, cubic, padded)
        self.torque = torque
        self.coefficients = coefficients

    def __call__(self, torque: np.ndarray, angle_index: np.ndarray) -> np.ndarray:
        j = np.clip(np.searchsorted(self.torque, torque, side="right") - 1, 0, len(self.torque) - 2)
        s = (torque - self.torque[j])[..., None]
        c = self.coefficients[:, j, angle_index]
        result = c[0]
        for term in c[1:]:
            result = result * s + term
        return result


# --------------------------------------------------------------------------- validation


def _check_flank(flank: str) -> None:
    if flank not in FLANKS:
        raise unknown_name_error("flank", flank, FLANKS)


def _locate(da: xr.DataArray, bad: np.ndarray) -> str:
    """Describe the first offending element of ``da`` (coordinates and indices)."""
    index = tuple(np.argwhere(bad)[0])
    parts = []
    for dim, i in zip(da.dims, index, strict=True):
        coord = da[dim].values[i]
        unit = da[dim].attrs.get("units", "")
        value = repr(str(coord)) if isinstance(coord, str) else f"{float(coord):.6g} {unit}".strip()
        parts.append(f"{dim}[{i}]={value}")
    return f"{da.values[index].item()!r} at " + ", ".join(parts)


def angle_grid_violation(angle: np.ndarray, period: float) -> int | None:
    """Index of the first sample off the uniform grid ``i*period/len(angle)``, or None."""
    step = period / len(angle)
    off = np.abs(np.asarray(angle) - np.arange(len(angle)) * step) > ANGLE_GRID_TOLERANCE * step
    return int(np.argmax(off)) if off.any() else None


def _validate(ds: xr.Dataset, origin: str) -> None:
    """Raise SpecError (prefixed with ``origin``) where ``ds`` breaks the MeshTable contract."""
    try:
        _validate_attrs(ds.attrs)
        _validate_grids(ds)
        _validate_variables(ds)
        _validate_consistency(ds)
    except SpecError as err:
        raise SpecError(f"{origin}: {err}") from None


def _validate_attrs(attrs: Mapping) -> None:
    for name, kind in _REQUIRED_ATTRS.items():
        if name not in attrs:
            raise SpecError(f"missing global attribute {name!r}")
        if not isinstance(attrs[name], kind) or isinstance(attrs[name], bool):
            raise SpecError(f"attribute {name!r} = {attrs[name]!r} must be of type {kind}")
    for name, allowed in (("source", SOURCES), ("interpolation", INTERPOLATIONS)):
        if attrs[name] not in allowed:
            raise unknown_name_error(f"{name} attribute", attrs[name], allowed)
    try:
        json.loads(attrs["misalignment_json"])
    except json.JSONDecodeError as err:
        raise SpecError(f"attribute 'misalignment_json' is not JSON text: {err}") from None
    n_p, n_g = int(attrs["pinion_teeth"]), int(attrs["gear_teeth"])
    if n_p < 1 or n_g < 1:
        raise SpecError(f"pinion_teeth = {n_p}, gear_teeth = {n_g}; allowed: integers >= 1")
    lam_p, lam_g = float(attrs["lambda_p_m"]), float(attrs["lambda_g_m"])
    if not (0 < lam_p < math.inf and 0 < lam_g < math.inf):
        raise SpecError(f"lambda_p_m = {lam_p!r}, lambda_g_m = {lam_g!r}; allowed: finite > 0")
    if not math.isclose(lam_g / lam_p, n_g / n_p, rel_tol=1e-9):
        raise SpecError(
            f"lambda_g_m/lambda_p_m = {lam_g / lam_p!r} must equal gear_teeth/pinion_teeth = "
            f"{n_g / n_p!r} (conjugate action); set lambda_g = lambda_p*{n_g}/{n_p}"
        )
    if "coast_rotation_radius_m" in attrs:
        r_c = float(attrs["coast_rotation_radius_m"])
        if not 0 < r_c < math.inf:
            raise SpecError(f"coast_rotation_radius_m = {r_c!r}; allowed: finite > 0")
    b_eff = float(attrs["effective_face_width_m"])
    if not (b_eff > 0 or math.isnan(b_eff)):
        raise SpecError(f"effective_face_width_m = {b_eff!r}; allowed: > 0 or NaN (unknown)")


def _validate_grids(ds: xr.Dataset) -> None:
    for dim in ("flank", "torque", "angle", "pair", "xyz"):
        if dim not in ds.coords:
            raise SpecError(f"missing coordinate {dim!r}")
    for dim, values in (("flank", list(FLANKS)), ("xyz", ["x", "y", "z"])):
        if [str(v) for v in ds[dim].values] != values:
            raise SpecError(f"coordinate {dim!r} = {ds[dim].values.tolist()} must be {values}")
    if "flank_sign" not in ds.coords or ds["flank_sign"].values.tolist() != [1, -1]:
        raise SpecError("coordinate 'flank_sign' (on flank) must be [1, -1]")
    pair = ds["pair"].values
    if pair.dtype.kind not in "iu" or len(np.unique(pair)) != len(pair) or len(pair) == 0:
        raise SpecError(f"coordinate 'pair' = {pair.tolist()} must hold distinct integers")
    torque = ds["torque"].values.astype(float)
    if len(torque) < 2:
        raise SpecError(f"torque has {len(torque)} level(s); allowed: at least 2")
    if not np.all(torque >= 0) or not np.all(np.isfinite(torque)):
        raise SpecError(
            f"torque must be finite and >= 0 N·m; got {_locate(ds['torque'], ~(torque >= 0))}"
        )
    steps = np.diff(torque)
    if np.any(steps <= 0):
        i = int(np.argmax(steps <= 0)) + 1
        raise SpecError(
            f"torque must be strictly increasing; torque[{i}] = {float(torque[i])!r} <= "
            f"torque[{i - 1}] = {float(torque[i - 1])!r} N·m"
        )
    angle = ds["angle"].values.astype(float)
    period = 2 * math.pi / int(ds.attrs["pinion_teeth"])
    if len(angle) < 2:
        raise SpecError(f"angle has {len(angle)} sample(s); allowed: at least 2")
    bad = angle_grid_violation(angle, period)
    if bad is not None:
        raise SpecError(
            f"angle must be uniform on [0, 2*pi/N_p) = [0, {period!r}) rad with {len(angle)} "
            f"samples; angle[{bad}] = {float(angle[bad])!r}, expected {bad * period / len(angle)!r}"
        )


def _validate_variables(ds: xr.Dataset) -> None:
    for name, spec in VARIABLES.items():
        if name not in ds.data_vars:
            raise SpecError(f"missing variable {name!r} {spec.dims} [{spec.units}]")
        var = ds[name]
        if var.dims != spec.dims:
            raise SpecError(f"variable {name!r} has dims {var.dims}, expected {spec.dims}")
        if var.attrs.get("units") != spec.units:
            raise SpecError(
                f"variable {name!r} has units {var.attrs.get('units')!r}, expected {spec.units!r}"
            )
        if spec.required and not np.all(np.isfinite(var.values)):
            where = _locate(var, ~np.isfinite(var.values))
            raise SpecError(f"variable {name!r} must be finite (no NaN); got {where}")
    stiffness = ds["mesh_stiffness"]
    if np.any(stiffness.values <= 0):
        where = _locate(stiffness, stiffness.values <= 0)
        raise SpecError(f"mesh_stiffness must be > 0 N/m; got {where}")
    share = ds["load_share"]
    outside = (share.values < 0) | (share.values > 1)
    if outside.any():
        raise SpecError(f"load_share must lie in [0, 1]; got {_locate(share, outside)}")
    total = share.sum("pair")
    off = np.abs(total.values - 1.0) > LOAD_SHARE_SUM_TOLERANCE
    if off.any():
        raise SpecError(
            f"load_share summed over pairs must be 1 ± {LOAD_SHARE_SUM_TOLERANCE}; "
            f"got {_locate(total, off)}"
        )


def _validate_consistency(ds: xr.Dataset) -> None:
    """The secant stiffness rule and the gear-angle / LOA forms of the TE agree."""
    lam_p, lam_g = float(ds.attrs["lambda_p_m"]), float(ds.attrs["lambda_g_m"])
    deflection = static_deflection_loa(ds["torque"], ds["mesh_stiffness"], lam_p, ds["flank_sign"])
    residual = (ds["loaded_te_loa"] - ds["excitation_te_loa"] - deflection).transpose(*_MESH)
    off = np.abs(residual.values) > 1e-9 * float(np.abs(deflection).max()) + 1e-15
    if off.any():
        raise SpecError(
            "loaded_te_loa - excitation_te_loa must equal flank_sign*torque/(lambda_p*"
            f"mesh_stiffness) (secant stiffness rule); residual {_locate(residual, off)}"
        )
    for rad, loa in (("loaded_te", "loaded_te_loa"), ("unloaded_te", "unloaded_te_loa")):
        given, expected = ds[rad].values, te_from_loa(ds[loa].values, lam_g)
        tolerance = 1e-9 * (np.nanmax(np.abs(given), initial=0.0) + 1e-12)
        if np.any((np.abs(given - expected) > tolerance) | (np.isnan(given) != np.isnan(expected))):
            raise SpecError(f"{rad} must equal -{loa}/lambda_g")


def _plain(value):
    """Attribute value as a plain Python object for hashing."""
    return value.item() if isinstance(value, np.generic) else value


def _content_hash(ds: xr.Dataset) -> str:
    """SHA-256 over every variable (name, dims, units, long_name, values) and the global attrs.

    Excludes ``content_hash`` and ``library_version``; NaN and -0.0 are
    canonicalised so the hash survives a netCDF round trip.
    """
    digest = hashlib.sha256()
    for name in sorted(ds.variables):
        var = ds.variables[name]
        meta = {
            "name": name,
            "dims": list(var.dims),
            "shape": list(var.shape),
            "units": var.attrs.get("units"),
            "long_name": var.attrs.get("long_name"),
        }
        digest.update(json.dumps(meta, sort_keys=True).encode())
        values = var.values
        if values.dtype.kind in "OUS":
            digest.update(json.dumps([str(v) for v in values.ravel()]).encode())
        else:
            numbers = np.ascontiguousarray(values, dtype="<f8") + 0.0
            numbers[np.isnan(numbers)] = np.nan
            digest.update(numbers.tobytes())
    attrs = {
        k: _plain(v) for k, v in ds.attrs.items() if k not in ("content_hash", "library_version")
    }
    digest.update(json.dumps(attrs, sort_keys=True).encode())
    return digest.hexdigest()


# --------------------------------------------------------------------------- assembly


def _assemble(
    *,
    torque,
    angle_samples: int,
    pinion_teeth: int,
    gear_teeth: int,
    lambda_p: float,
    lambda_g: float,
    stiffness,
    loaded_te_loa,
    unloaded_te_loa,
    pairs,
    per_pair: dict,
    pairs_in_contact,
    attrs: dict,
) -> xr.Dataset:
    """Build a contract-complete dataset; unknown fields are NaN.

    Array arguments are in SI with the flank axis first: ``stiffness`` and
    ``loaded_te_loa`` (2, n_torque, n_angle), ``unloaded_te_loa`` (2, n_angle),
    ``per_pair[name]`` (2, n_torque, n_angle, n_pair) including ``load_share``.
    Per-pair fields are set to NaN where the load share is 0.
    """
    torque = np.asarray(torque, dtype=float)
    n_t, n_pair = len(torque), len(pairs)
    sign = np.array([FLANK_SIGN[f] for f in FLANKS])
    excitation = loaded_te_loa - static_deflection_loa(
        torque[None, :, None], stiffness, lambda_p, sign[:, None, None]
    )
    share = np.asarray(per_pair["load_share"], dtype=float)
    out_of_contact = share == 0.0
    nan_pairs = np.full((2, n_t, angle_samples, n_pair), np.nan)

    def pair_field(name):
        values = np.asarray(per_pair.get(name, nan_pairs), dtype=float)
        return np.where(out_of_contact, np.nan, values)

    arrays = {
        "mesh_stiffness": stiffness,
        "unloaded_te": te_from_loa(unloaded_te_loa, lambda_g),
        "unloaded_te_loa": unloaded_te_loa,
        "loaded_te": te_from_loa(loaded_te_loa, lambda_g),
        "loaded_te_loa": loaded_te_loa,
        "excitation_te_loa": excitation,
        "pairs_in_contact": pairs_in_contact,
        "load_share": share,
        "contact_point": np.full((*nan_pairs.shape, 3), np.nan),
        "contact_normal": np.full((*nan_pairs.shape, 3), np.nan),
        **{name: pair_field(name) for name in PAIR_SCALARS},
    }
    data_vars = {
        name: (
            spec.dims,
            np.asarray(arrays[name], dtype=float),
            {"units": spec.units, "long_name": spec.long_name},
        )
        for name, spec in VARIABLES.items()
    }
    coords = {
        "flank": ("flank", list(FLANKS), {"long_name": "loaded flank"}),
        "flank_sign": (
            "flank",
            sign,
            {"units": "1", "long_name": "sign of delta and F on the flank"},
        ),
        "torque": ("torque", torque, {"units": "N m", "long_name": "pinion torque magnitude"}),
        "angle": (
            "angle",
            np.arange(angle_samples) * (2 * math.pi / pinion_teeth / angle_samples),
            {"units": "rad", "long_name": "pinion roll angle within one mesh period"},
        ),
        "pair": (
            "pair",
            np.asarray(pairs, dtype=np.int64),
            {"units": "1", "long_name": "tooth pair index relative to the reference pair"},
        ),
        "xyz": ("xyz", ["x", "y", "z"], {"long_name": "Cartesian component"}),
    }
    full_attrs = {
        "pinion_teeth": int(pinion_teeth),
        "gear_teeth": int(gear_teeth),
        "lambda_p_m": float(lambda_p),
        "lambda_g_m": float(lambda_g),
        "flank_convention": FLANK_CONVENTION,
        "library_version": __version__,
        **attrs,
    }
    return xr.Dataset(data_vars, coords, full_attrs)


# --------------------------------------------------------------------------- Fourier source

_MISSING = object()


def _spec_origin(spec) -> str:
    return "Fourier spec dict" if isinstance(spec, Mapping) else str(spec)


def _read_spec(spec) -> tuple[Mapping, str]:
    if isinstance(spec, Mapping):
        return spec, _spec_origin(spec)
    path = Path(spec)
    try:
        with path.open("rb") as stream:
            return tomllib.load(stream), str(path)
    except FileNotFoundError as err:
        raise SpecError(f"{path}: Fourier spec file not found") from err
    except tomllib.TOMLDecodeError as err:
        raise SpecError(f"{path}: not valid TOML: {err}") from err


class _SpecReader:
    """Reads the keys of one TOML table, converting units; :meth:`finish` rejects unknown keys."""

    def __init__(self, mapping: Mapping, where: str):
        if not isinstance(mapping, Mapping):
            raise SpecError(f"{where}: expected a table, got {mapping!r}")
        self.mapping, self.where = mapping, where
        self.used: set[str] = set()
        self.known: list[str] = []

    def plain(self, key: str, kind: type | tuple[type, ...], default=_MISSING):
        self.known.append(key)
        if key not in self.mapping:
            if default is _MISSING:
                raise SpecError(f"{self.where}: missing key {key!r}")
            return default
        self.used.add(key)
        value = self.mapping[key]
        if not isinstance(value, kind) or isinstance(value, bool):
            raise SpecError(f"{self.where}: key {key!r} = {value!r} must be of type {kind}")
        return value

    def integer(self, key: str, minimum: int, default=_MISSING) -> int:
        value = self.plain(key, int, default)
        if value < minimum:
            raise SpecError(f"{self.where}: key {key!r} = {value!r}; allowed: integer >= {minimum}")
        return value

    def choice(self, key: str, allowed: tuple[str, ...], default=_MISSING) -> str:
        value = self.plain(key, str, default)
        if value not in allowed:
            raise unknown_name_error(f"value of {key!r}", value, allowed, where=self.where)
        return value

    def table(self, key: str) -> _SpecReader:
        return _SpecReader(self.plain(key, Mapping), f"{self.where} [{key}]")

    def quantity(
        self,
        base: str,
        quantities: tuple[str, ...],
        shape=None,
        low: float = -math.inf,
        high: float = math.inf,
    ) -> tuple[np.ndarray, str]:
        """Value of the key ``<base>_<unit>`` in SI and the quantity of its unit."""
        self.known.extend(f"{base}_{unit}" for q in quantities for unit in units_of(q))
        matches = {
            key: unit
            for key in self.mapping
            if (unit := unit_suffix(key, base)) and UNITS[unit][0] in quantities
        }
        if len(matches) != 1:
            if matches:
                raise SpecError(f"{self.where}: keys {list(matches)} give {base!r} more than once")
            units = ", ".join(u for q in quantities for u in units_of(q))
            raise SpecError(f"{self.where}: missing key '{base}_<unit>' (unit one of {units})")
        [(key, unit)] = matches.items()
        self.used.add(key)
        where = f"{self.where} key {key!r}"
        try:
            raw = np.asarray(self.mapping[key], dtype=float)
        except (TypeError, ValueError) as err:
            raise SpecError(f"{where}: not a number or rectangular list of numbers: {err}") from err
        if shape is not None and raw.shape != tuple(shape):
            raise SpecError(
                f"{where}: shape {raw.shape} does not match the expected {tuple(shape)}"
            )
        value = to_si(raw, unit, quantities, where=where)
        bad = ~((np.asarray(value) >= low) & (np.asarray(value) <= high))
        if np.any(bad):
            offending = float(raw[bad].flat[0]) if raw.ndim else float(raw)
            factor = UNITS[unit][1]
            raise SpecError(
                f"{where} = {offending!r} {unit} is outside the allowed range "
                f"[{low / factor:g}, {high / factor:g}] {unit}"
            )
        return np.asarray(value, dtype=float), UNITS[unit][0]

    def finish(self) -> None:
        for key in self.mapping:
            if key not in self.used:
                raise unknown_name_error("key", key, self.known, where=self.where)


def _fourier_flank(
    f: _SpecReader,
    sign: int,
    angles,
    torque,
    n_p: int,
    te_kind: str,
    lambda_p: float,
    lambda_g: float,
):
    """Stiffness [N/m], loaded TE [m] (torque, angle) and unloaded TE [m] (angle) of a flank."""
    n_t = len(torque)
    k_mean = f.quantity("stiffness_mean", ("stiffness",), shape=(n_t,))[0]
    k_cos = f.quantity("stiffness_cos", ("stiffness",))[0]
    k_sin = f.quantity("stiffness_sin", ("stiffness",), shape=k_cos.shape)[0]
    if k_cos.ndim != 2 or k_cos.shape[0] != n_t:
        raise SpecError(
            f"{f.where}: stiffness_cos_<unit> must hold one list of harmonics per "
            f"torque level ({n_t}), got shape {k_cos.shape}"
        )
    stiffness = fourier_series(angles, k_mean, k_cos, k_sin, n_p)
    te_shape = () if te_kind == "unloaded" else (n_t,)
    te_mean, kind = f.quantity("te_mean", ("angle", "length"), shape=te_shape)
    te_cos = f.quantity("te_cos", (kind,))[0]
    te_sin = f.quantity("te_sin", (kind,), shape=te_cos.shape)[0]
    if te_cos.shape[:-1] != te_shape or te_cos.ndim != len(te_shape) + 1:
        per_level = " per torque level" if te_kind == "loaded" else ""
        raise SpecError(
            f"{f.where}: te_cos_<unit> must be a list of harmonics{per_level}, "
            f"got shape {te_cos.shape}"
        )
    f.finish()
    te = fourier_series(angles, te_mean, te_cos, te_sin, n_p)
    te_loa = te_to_loa(te, lambda_g) if kind == "angle" else te
    if te_kind == "loaded":
        return stiffness, te_loa, np.full(len(angles), np.nan)
    deflection = static_deflection_loa(torque[:, None], stiffness, lambda_p, sign)
    return stiffness, te_loa + deflection, te_loa


def _fourier_dataset(spec: Mapping, where: str) -> xr.Dataset:
    top = _SpecReader(spec, where)
    gearset = top.plain("gearset", str)
    name = top.plain("name", str, gearset)
    description = top.plain("description", str, "")
    references = top.plain("references", list, [])
    n_p = top.integer("pinion_teeth", 1)
    n_g = top.integer("gear_teeth", 1)
    b_eff = float(top.quantity("effective_face_width", ("length",), shape=(), low=1e-9)[0])
    n_angle = top.integer("angle_samples", 8, 64)
    interpolation = top.choice("interpolation", INTERPOLATIONS, "linear")
    te_kind = top.choice("te_kind", TE_KINDS)
    torque = top.quantity("torque", ("torque",), low=0.0)[0]
    if torque.ndim != 1:
        raise SpecError(f"{where}: torque_<unit> must be a list of torque levels")
    n_t = len(torque)

    mp = top.table("mean_point")

    def mean_point_angle(key, low=0.0):
        return float(mp.quantity(key, ("angle",), shape=(), low=low, high=math.pi / 2)[0])

    outer_cone = float(mp.quantity("gear_outer_cone_distance", ("length",), shape=(), low=1e-9)[0])
    face = float(
        mp.quantity("gear_face_width", ("length",), shape=(), low=1e-9, high=outer_cone)[0]
    )
    pitch = mean_point_angle("gear_pitch_angle", 1e-9)
    psi_p = mean_point_angle("pinion_spiral_angle")
    psi_g = mean_point_angle("gear_spiral_angle")
    alpha_n = mean_point_angle("normal_pressure_angle", 1e-9)
    mp.finish()
    r_mg = gear_mean_pitch_radius(outer_cone, face, pitch)
    r_mp = pinion_mean_pitch_radius(r_mg, n_p, n_g, psi_p, psi_g)
    lambda_p = float(directional_rotation_radius(r_mp, alpha_n, psi_p))
    lambda_g = lambda_p * n_g / n_p
    sliding = float(lengthwise_sliding_per_pinion_speed(r_mp, psi_p, psi_g))

    angles = np.arange(n_angle) * (2 * math.pi / n_p / n_angle)
    flanks = [
        _fourier_flank(
            top.table(flank), FLANK_SIGN[flank], angles, torque, n_p, te_kind, lambda_p, lambda_g
        )
        for flank in FLANKS
    ]
    top.finish()
    stiffness, loaded, unloaded = (np.array(arrays) for arrays in zip(*flanks, strict=True))

    ones = np.ones((2, n_t, n_angle, 1))
    return _assemble(
        torque=torque,
        angle_samples=n_angle,
        pinion_teeth=n_p,
        gear_teeth=n_g,
        lambda_p=lambda_p,
        lambda_g=lambda_g,
        stiffness=stiffness,
        loaded_te_loa=loaded,
        unloaded_te_loa=unloaded,
        pairs=[0],
        per_pair={
            "load_share": ones,
            "sliding_velocity": sliding * ones,
            "pinion_rotation_radius": lambda_p * ones,
            "gear_rotation_radius": lambda_g * ones,
        },
        pairs_in_contact=np.full((2, n_t, n_angle), np.nan),
        attrs={
            "name": name,
            "gearset": gearset,
            "description": description,
            "references": "\n".join(str(r) for r in references),
            "source": "fourier",
            "te_kind": te_kind,
            "interpolation": interpolation,
            "effective_face_width_m": b_eff,
            "misalignment_json": "{}",
        },
    )


# --------------------------------------------------------------------------- CSV source

_PAIR_COLUMN = re.compile(r"^(?P<field>[a-z_]+?)_pair(?P<pair>[+-]?\d+)(?:_(?P<unit>.+))?$")

#: CSV columns with a unit suffix (base name -> quantity of the unit)
_CSV_BASES = {
    "pinion_angle": "angle",
    "torque": "torque",
    "mesh_stiffness": "stiffness",
    "loaded_te": "angle",
    "loaded_te_loa": "length",
    "unloaded_te": "angle",
    "unloaded_te_loa": "length",
}


@dataclass(frozen=True)
class _Column:
    index: int
    name: str
    factor: float = 1.0  # to SI


def _csv_columns(header: list[str], where: str) -> dict:
    """Map field keys to header columns.

    Keys are the base names of :data:`_CSV_BASES`, ``"flank"`` and, for per-pair
    columns, ``(field, pair)`` tuples. ``where`` names the file and header line.
    """
    accepted = [
        "flank",
        *(f"{b}_<unit>" for b in _CSV_BASES),
        "load_share_pair<j>",
        *(f"{p}_pair<j>_<unit>" for p in PAIR_SCALARS),
    ]
    columns: dict = {}
    for index, raw in enumerate(header):
        name = raw.strip()
        at = f"{where}, column {index + 1} {name!r}"
        base = max((b for b in _CSV_BASES if name.startswith(b + "_")), key=len, default=None)
        match = _PAIR_COLUMN.match(name)
        if name == "flank":
            key, factor = "flank", 1.0
        elif name in _CSV_BASES:
            raise SpecError(
                f"{at}: no unit; name the column {name}_<unit> with unit one of "
                f"{', '.join(units_of(_CSV_BASES[name]))}"
            )
        elif base is not None:
            key, factor = base, to_si(1.0, name[len(base) + 1 :], _CSV_BASES[base], where=at)
        elif match and match["field"] == "load_share":
            if match["unit"] is not None:
                raise SpecError(
                    f"{at}: load_share is dimensionless; name it load_share_pair{match['pair']}"
                )
            key, factor = ("load_share", int(match["pair"])), 1.0
        elif match and match["field"] in PAIR_SCALARS:
            quantity = _PAIR_QUANTITY[match["field"]]
            if match["unit"] is None:
                raise SpecError(
                    f"{at}: no unit; name the column {match['field']}_pair{match['pair']}"
                    f"_<unit> with unit one of {', '.join(units_of(quantity))}"
                )
            key = (match["field"], int(match["pair"]))
            factor = to_si(1.0, match["unit"], quantity, where=at)
        else:
            raise unknown_name_error("column", name, accepted, where=at)
        if key in columns:
            raise SpecError(f"{at}: repeats column {columns[key].index + 1} {columns[key].name!r}")
        columns[key] = _Column(index, name, factor)
    for required in ("flank", "pinion_angle", "torque", "mesh_stiffness"):
        if required not in columns:
            raise SpecError(
                f"{where}: missing column {required!r}"
                + ("" if required == "flank" else " (with a unit suffix)")
            )
    for te in ("loaded_te", "unloaded_te"):
        if te in columns and te + "_loa" in columns:
            raise SpecError(
                f"{where}: give {te} either in gear angle ({columns[te].name!r}) or "
                f"along the line of action ({columns[te + '_loa'].name!r}), not both"
            )
    if "loaded_te" not in columns and "loaded_te_loa" not in columns:
        raise SpecError(
            f"{where}: missing column 'loaded_te_<angle unit>' or 'loaded_te_loa_<length unit>'"
        )
    return columns


def _csv_dataset(
    path: Path,
    *,
    pinion_teeth: int,
    gear_teeth: int,
    lambda_p: float,
    lambda_g: float,
    gearset: str,
    effective_face_width: float,
    interpolation: str,
    misalignment: Mapping,
    description: str,
) -> xr.Dataset:
    where = str(path)
    for key, teeth in (("pinion_teeth", pinion_teeth), ("gear_teeth", gear_teeth)):
        if not isinstance(teeth, int | np.integer) or teeth < 1:
            raise SpecError(f"{where}: {key} = {teeth!r}; allowed: integer >= 1")
    if interpolation not in INTERPOLATIONS:
        raise unknown_name_error("interpolation", interpolation, INTERPOLATIONS, where=where)
    try:
        with path.open(newline="", encoding="utf-8") as stream:
            rows = [
                (number, row)
                for number, row in enumerate(csv.reader(stream), start=1)
                if any(cell.strip() for cell in row) and not row[0].lstrip().startswith("#")
            ]
    except FileNotFoundError as err:
        raise SpecError(f"{where}: CSV file not found") from err
    if len(rows) < 2:
        raise SpecError(f"{where}: needs a header line and data rows")
    header_line, header = rows[0]
    columns = _csv_columns(header, f"{where}, line {header_line}")
    te_key = "loaded_te" if "loaded_te" in columns else "loaded_te_loa"
    required = {"pinion_angle", "torque", "mesh_stiffness", te_key}
    required.update(k for k in columns if isinstance(k, tuple) and k[0] == "load_share")
    fields = [k for k in columns if k != "flank"]

    def number(line: int, row: list[str], key) -> float:
        column = columns[key]
        cell = row[column.index].strip()
        at = f"{where}, line {line}, column {column.index + 1} {column.name!r}"
        if key not in required and cell == "":
            return math.nan
        try:
            value = float(cell)
        except ValueError:
            raise SpecError(f"{at}: {cell!r} is not a number") from None
        if not math.isfinite(value) and (key in required or not math.isnan(value)):
            raise SpecError(f"{at}: {cell!r} is not a finite number")
        return value * column.factor

    # flank -> torque -> list of (line, {key: SI value}); rows grouped by flank, torque, angle
    blocks: dict[str, dict[float, list]] = {}
    for line, row in rows[1:]:
        if len(row) != len(header):
            raise SpecError(
                f"{where}, line {line}: {len(row)} fields, the header has {len(header)}"
            )
        flank = row[columns["flank"].index].strip()
        if flank not in FLANKS:
            raise unknown_name_error(
                "flank",
                flank,
                FLANKS,
                where=f"{where}, line {line}, column {columns['flank'].index + 1} 'flank'",
            )
        values = {key: number(line, row, key) for key in fields}
        if flank in blocks and flank != next(reversed(blocks)):
            raise SpecError(f"{where}, line {line}: rows of flank {flank!r} must be contiguous")
        levels = blocks.setdefault(flank, {})
        torque = values["torque"]
        if levels and torque < next(reversed(levels)):
            raise SpecError(
                f"{where}, line {line}, column {columns['torque'].index + 1} "
                f"{columns['torque'].name!r}: torque {torque!r} N·m follows the block at "
                f"{next(reversed(levels))!r} N·m; torque blocks must be strictly increasing"
            )
        block = levels.setdefault(torque, [])
        if block and values["pinion_angle"] <= block[-1][1]["pinion_angle"]:
            column = columns["pinion_angle"]
            raise SpecError(
                f"{where}, line {line}, column {column.index + 1} {column.name!r}: pinion "
                f"angle {values['pinion_angle']!r} rad is not greater than the previous "
                f"{block[-1][1]['pinion_angle']!r} rad (flank {flank!r}, torque {torque!r} N·m)"
            )
        block.append((line, values))

    for flank in FLANKS:
        if flank not in blocks:
            raise SpecError(f"{where}: no rows for the {flank!r} flank; both flanks are required")
    torques = list(blocks["drive"])
    if list(blocks["coast"]) != torques:
        raise SpecError(
            f"{where}: the coast-flank torques {list(blocks['coast'])} N·m differ from "
            f"the drive-flank torques {torques} N·m"
        )
    first = blocks["drive"][torques[0]]
    n_angle, step = len(first), 2 * math.pi / pinion_teeth / len(first)
    grid = np.array([values["pinion_angle"] for _, values in first])
    bad = angle_grid_violation(grid, 2 * math.pi / pinion_teeth)
    if bad is not None:
        raise SpecError(
            f"{where}, line {first[bad][0]}: pinion angle {float(grid[bad])!r} rad is off the "
            f"uniform grid i*{step!r} rad of the first block's {n_angle} samples on "
            f"[0, 2*pi/{pinion_teeth}) rad"
        )
    for flank in FLANKS:
        for torque, block in blocks[flank].items():
            angles = np.array([values["pinion_angle"] for _, values in block])
            if len(block) != n_angle:
                raise SpecError(
                    f"{where}, line {block[0][0]}: block (flank {flank!r}, torque "
                    f"{torque!r} N·m) has {len(block)} angles, the first block {n_angle}"
                )
            off = np.abs(angles - grid) > ANGLE_GRID_TOLERANCE * step
            if off.any():
                i = int(np.argmax(off))
                raise SpecError(
                    f"{where}, line {block[i][0]}: pinion angle {float(angles[i])!r} rad differs "
                    f"from the first block's {float(grid[i])!r} rad"
                )

    def gather(key) -> np.ndarray:
        return np.array([[[v[key] for _, v in blocks[f][t]] for t in torques] for f in FLANKS])

    def line_of(flank_index: int, torque_index: int, angle_index: int) -> int:
        return blocks[FLANKS[flank_index]][torques[torque_index]][angle_index][0]

    loaded = gather(te_key)
    if te_key == "loaded_te":
        loaded = te_to_loa(loaded, lambda_g)
    unloaded = np.full((2, n_angle), np.nan)
    for key in ("unloaded_te", "unloaded_te_loa"):
        if key in columns:
            values = gather(key)
            varies = np.abs(values - values[:, :1]) > 1e-6 * np.nanmax(np.abs(values), initial=0.0)
            if varies.any():
                f, t, i = np.argwhere(varies)[0]
                raise SpecError(
                    f"{where}, line {line_of(f, t, i)}: column {columns[key].name!r} differs "
                    "from the first torque level; unloaded TE does not depend on torque"
                )
            unloaded = te_to_loa(values[:, 0], lambda_g) if key == "unloaded_te" else values[:, 0]

    share_pairs = sorted(k[1] for k in columns if isinstance(k, tuple) and k[0] == "load_share")
    pairs = share_pairs or [0]
    stray = sorted({k[1] for k in columns if isinstance(k, tuple)} - set(pairs))
    if stray:
        raise SpecError(
            f"{where}, line {header_line}: per-pair columns of pair(s) {stray} need a "
            "load_share_pair<j> column each (without load shares only pair 0 is allowed)"
        )
    shape = (2, len(torques), n_angle)
    per_pair = {
        name: np.stack(
            [gather((name, p)) if (name, p) in columns else np.full(shape, np.nan) for p in pairs],
            axis=-1,
        )
        for name in ("load_share", *PAIR_SCALARS)
        if any((name, p) in columns for p in pairs)
    }
    if share_pairs:
        share = per_pair["load_share"]
        outside = (share < 0) | (share > 1)
        if outside.any():
            f, t, i, j = np.argwhere(outside)[0]
            raise SpecError(
                f"{where}, line {line_of(f, t, i)}: load_share_pair{pairs[j]} = "
                f"{float(share[f, t, i, j])!r}; allowed: [0, 1]"
            )
        off_sum = np.abs(share.sum(axis=-1) - 1) > LOAD_SHARE_SUM_TOLERANCE
        if off_sum.any():
            f, t, i = np.argwhere(off_sum)[0]
            raise SpecError(
                f"{where}, line {line_of(f, t, i)}: load shares sum to "
                f"{float(share[f, t, i].sum())!r}; allowed: 1 ± {LOAD_SHARE_SUM_TOLERANCE}"
            )
        pairs_in_contact = (share > 0).sum(axis=-1).astype(float)
    else:
        per_pair["load_share"] = np.ones((*shape, 1))
        pairs_in_contact = np.full(shape, np.nan)
    return _assemble(
        torque=torques,
        angle_samples=n_angle,
        pinion_teeth=pinion_teeth,
        gear_teeth=gear_teeth,
        lambda_p=lambda_p,
        lambda_g=lambda_g,
        stiffness=gather("mesh_stiffness"),
        loaded_te_loa=loaded,
        unloaded_te_loa=unloaded,
        pairs=pairs,
        per_pair=per_pair,
        pairs_in_contact=pairs_in_contact,
        attrs={
            "name": path.stem,
            "gearset": gearset,
            "description": description,
            "references": "",
            "source": "imported-csv",
            "interpolation": interpolation,
            "effective_face_width_m": float(effective_face_width),
            "misalignment_json": json.dumps(dict(misalignment), sort_keys=True),
        },
    )
