"""Aerodynamics and flight dynamics of morphing aircraft, from Python.

The Rust library morph-dynamics with NumPy arrays in and out: AVL files through the vortex
lattice or the panel method, aircraft files with their morph parameters, coefficient databases
(whole, in shards, or on a Dask cluster: :mod:`morph_dynamics.cluster`), trim, linear models,
modes, flights through a morph, and LQR and pole placement.

>>> import morph_dynamics as md
>>> case = md.avl_case("examples/data/plane.avl", alpha=3.0)    # doctest: +SKIP
>>> glider = md.Aircraft.from_file("examples/data/aircraft/swept_glider.json")  # doctest: +SKIP
>>> trim = glider.trim(18.0)                                      # doctest: +SKIP
>>> [m.name for m in glider.modes(trim)]                          # doctest: +SKIP

Units are SI with angles in radians, except where a name says degrees (``alpha`` and ``beta`` of
:func:`avl_case`, as AVL takes them). Bad input raises :class:`MorphError` (a ``ValueError``)
with the library's message.
"""

from __future__ import annotations

import json
import os
import sys
from dataclasses import dataclass
from typing import Callable, Dict, List, Mapping, Optional, Sequence, Tuple, Union

import numpy as np

from . import _native
from ._native import INPUTS, STATES, MorphError, Trim

__all__ = [
    "Aircraft",
    "Database",
    "INPUTS",
    "LinearModel",
    "Mode",
    "MorphError",
    "STATES",
    "Trim",
    "avl_case",
    "lqr",
    "merge_shards",
    "place",
    "section_polar",
]

__version__: str = _native.__version__

#: A progress report: ``progress(done, total)`` after each node.
Progress = Callable[[int, int], None]


def avl_case(path: Union[str, os.PathLike], alpha: float = 0.0, beta: float = 0.0, method: str = "vlm") -> dict:
    """An AVL geometry file at ``alpha`` and ``beta`` (degrees) by ``method`` (``"vlm"`` or
    ``"panel"``): the dict of ``morph avl FILE --alpha A --beta B --method M``'s JSON, with exactly
    its keys (AVL's names) and units (per radian; undefined quantities ``None``)."""
    return json.loads(_native.avl_case_json(os.fspath(path), float(alpha), float(beta), method))


def section_polar(
    naca: Optional[str] = None,
    afile: Optional[Union[str, os.PathLike]] = None,
    re: float = 1e6,
    alpha_deg: Sequence[float] = tuple(range(-6, 13)),
    ncrit: float = 9.0,
) -> Dict[str, np.ndarray]:
    """A section's polar from the panel method coupled with an integral boundary layer
    (``morph polar``): the NACA 4-digit ``naca`` or the coordinate file ``afile`` at Reynolds
    number ``re``, transition criterion ``ncrit``, at the angles ``alpha_deg`` (degrees). Returns
    the columns ``alpha_deg``, ``cl``, ``cd``, ``cm``, ``x_tr_upper``, ``x_tr_lower`` and ``valid``
    (false where the layer separates ahead of the trailing edge or the coupling does not
    converge: the numbers there are not to be used)."""
    dat = None
    if afile is not None:
        try:
            with open(afile, encoding="utf-8") as f:
                dat = f.read()
        except OSError as e:
            raise MorphError(f"{os.fspath(afile)}: {e.strerror}") from e
    alphas = [np.radians(float(a)) for a in alpha_deg]
    columns = _native.section_polar(naca, dat, float(re), float(ncrit), alphas)
    names = ["alpha_deg", "cl", "cd", "cm", "x_tr_upper", "x_tr_lower", "valid"]
    out = {name: np.array(c) for name, c in zip(names, columns)}
    out["alpha_deg"] = np.degrees(out["alpha_deg"])
    return out


def merge_shards(texts: Sequence[str]) -> str:
    """The whole database file from the texts of its shard files (any order); refuses shards of
    another aircraft, grid or method, and a node missing or given twice."""
    return _native.merge_shards(list(texts))


def lqr(A, B, Q, R) -> Tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The continuous-time LQR: gain ``K`` (``u = -K x``), Riccati solution ``P`` and the
    closed-loop eigenvalues of ``A - B K``, as ``python-control``'s ``lqr`` returns them."""
    K, P, poles = _native.lqr(*(np.asarray(M, dtype=float) for M in (A, B, Q, R)))
    return K, P, np.array(poles, dtype=complex)


def place(A, B, poles: Sequence[complex], method: str = "bass-gura") -> np.ndarray:
    """The gain row ``K`` of a single-input system (``B`` one column) placing the eigenvalues of
    ``A - B K`` at ``poles`` (complex ones in conjugate pairs), by Bass–Gura or Ackermann
    (``method="ackermann"``); returned as a 1 × n array."""
    b = np.asarray(B, dtype=float)
    if b.ndim == 2:
        if b.shape[1] != 1:
            raise MorphError(f"B has {b.shape[1]} columns: pole placement here is single-input")
        b = b[:, 0]
    K, _ = _native.place(np.asarray(A, dtype=float), b, [complex(p) for p in poles], method)
    return K.reshape(1, -1)


@dataclass(frozen=True)
class Mode:
    """One eigenvalue of the rigid-body motion, named (``short_period``, ``phugoid``,
    ``dutch_roll``, ``roll``, ``spiral``; ``real`` or ``oscillatory`` where no name fits)."""

    name: str
    eigenvalue: complex
    natural_frequency: float
    damping_ratio: float
    period: Optional[float]
    time_to_half_or_double: Optional[float]

    @property
    def re(self) -> float:
        """The real part, 1/s."""
        return self.eigenvalue.real

    @property
    def im(self) -> float:
        """The imaginary part, rad/s."""
        return self.eigenvalue.imag


class LinearModel(tuple):
    """``(A, B)`` about a trim, with ``states`` and ``inputs`` naming their rows and columns:
    ``A, B = aircraft.linearize(trim)``."""

    states: List[str]
    inputs: List[str]

    def __new__(cls, A: np.ndarray, B: np.ndarray, states: List[str], inputs: List[str]):
        model = super().__new__(cls, (A, B))
        model.states, model.inputs = list(states), list(inputs)
        return model

    @property
    def A(self) -> np.ndarray:
        """The state matrix."""
        return self[0]

    @property
    def B(self) -> np.ndarray:
        """The input matrix."""
        return self[1]


@dataclass(frozen=True)
class Database:
    """Coefficient tables over the morph grid: ``axes`` maps each morph parameter to its grid
    values, ``coefficients`` each coefficient's name (``CL``, ``Cm_alpha``, …) to its values,
    shaped by the grid (one array axis a parameter, in the order of ``axes``)."""

    axes: Dict[str, np.ndarray]
    coefficients: Dict[str, np.ndarray]

    def __getitem__(self, name: str) -> np.ndarray:
        return self.coefficients[name]


def _stderr_progress(what: str) -> Progress:
    last = [-1]

    def report(done: int, total: int) -> None:
        percent = 100 * done // max(total, 1)
        if percent != last[0]:
            last[0] = percent
            end = "\n" if done == total else ""
            print(f"\r{what}: {done}/{total}", end=end, file=sys.stderr, flush=True)

    return report


class Aircraft:
    """An aircraft file: its morph parameters, surfaces and masses as the file gives them, its
    database (built on first use with the vortex lattice, or by :meth:`database`), trims, linear
    models, modes and flights."""

    def __init__(self, native: _native.Aircraft):
        self._native = native
        self._file = json.loads(native.to_json())

    @classmethod
    def from_json(cls, text: str) -> "Aircraft":
        """The aircraft of a file's JSON text."""
        return cls(_native.Aircraft.from_json(text))

    @classmethod
    def from_file(cls, path: Union[str, os.PathLike]) -> "Aircraft":
        """The aircraft of a file (docs/aircraft-file.md)."""
        try:
            with open(path, encoding="utf-8") as f:
                text = f.read()
        except OSError as e:
            raise MorphError(f"{os.fspath(path)}: {e.strerror}") from e
        try:
            return cls.from_json(text)
        except MorphError as e:
            raise MorphError(f"{os.fspath(path)}: {e}") from None

    @classmethod
    def default(cls) -> "Aircraft":
        """The built-in default aircraft: the variable-sweep, variable-span MAV of the thesis
        (``crates/geometry/data/thesis_mav.json``)."""
        return cls(_native.Aircraft.thesis_mav())

    def to_json(self) -> str:
        """The aircraft's file as JSON."""
        return self._native.to_json()

    @property
    def name(self) -> str:
        """The aircraft's name."""
        return self._file["name"]

    @property
    def parameters(self) -> List[dict]:
        """The morph parameters: ``name``, ``min``, ``max``, ``default`` and ``grid`` each."""
        return self._file["parameters"]

    @property
    def parameter_names(self) -> List[str]:
        """The morph parameters' names, in order."""
        return [p["name"] for p in self.parameters]

    @property
    def surfaces(self) -> List[dict]:
        """The lifting surfaces as the file describes them."""
        return self._file["surfaces"]

    @property
    def masses(self) -> List[dict]:
        """The masses as the file describes them."""
        return self._file["mass"]

    @property
    def cruise(self) -> dict:
        """The cruise condition: ``speed`` (m/s) and ``altitude`` (m)."""
        return self._file["cruise"]

    def warnings(self) -> List[str]:
        """What the file's checks noticed that is not an error."""
        return self._native.warnings()

    def database(self, method: str = "vlm", progress: Union[bool, Progress] = True) -> Database:
        """The coefficient database over the morph grid by ``method`` (``"vlm"`` or ``"panel"``),
        solved in parallel; later trims and flights use it. ``progress``: ``True`` for a count on
        stderr when it is a terminal or a notebook's, ``False`` for none, or a callable
        ``progress(done, total)``."""
        # A count on stderr where someone watches it: a terminal or a notebook, not a log.
        watched = sys.stderr.isatty() or "ipykernel" in sys.modules
        report = (_stderr_progress("database") if watched else None) if progress is True else (progress or None)
        axes, coefficients = self._native.database(method, report)
        return Database(dict(axes), dict(coefficients))

    def use_database(self, text: str) -> Database:
        """The database of a whole database file's text (``morph database``'s, merged shards', or
        :func:`morph_dynamics.cluster.database_file`'s), refused if it is of another aircraft;
        later trims and flights use it."""
        axes, coefficients = self._native.use_database(text)
        return Database(dict(axes), dict(coefficients))

    def database_shard(self, index: int, count: int, method: str = "vlm") -> str:
        """Shard ``index`` of ``count`` (0-based) of the database, as the text of its file: the
        file ``morph database --shard index --of count`` writes; ``(0, 1)`` is the whole."""
        return self._native.database_shard(int(index), int(count), method)

    def _shape(self, morph: Optional[Mapping[str, float]]) -> Optional[List[Tuple[str, float]]]:
        return None if morph is None else [(str(k), float(v)) for k, v in morph.items()]

    def trim(
        self, speed: Optional[float] = None, morph: Optional[Mapping[str, float]] = None, altitude: Optional[float] = None
    ) -> Trim:
        """Level flight at ``speed`` (m/s; default the file's cruise) and ``altitude`` (m; default
        the cruise's) in the shape ``morph`` (parameter values by name, the defaults for the
        rest), with every control trimmed, as ``morph study`` trims."""
        speed = self.cruise["speed"] if speed is None else float(speed)
        altitude = self.cruise["altitude"] if altitude is None else float(altitude)
        return self._native.trim(speed, altitude, self._shape(morph))

    def linearize(self, trim: Trim) -> LinearModel:
        """``(A, B)`` of the rigid-body motion about ``trim``, on :data:`STATES` (u, v, w, p, q, r,
        φ, θ) and :data:`INPUTS` (elevator, throttle, aileron, rudder)."""
        return LinearModel(*self._native.linearize(trim))

    def modes(self, trim: Trim) -> List[Mode]:
        """Every mode about ``trim``, named, both members of a complex pair."""
        return [Mode(*m) for m in self._native.modes(trim)]

    def simulate(
        self,
        duration: float,
        morph_schedule: Optional[Mapping[str, Union[float, Sequence]]] = None,
        controller: Optional[np.ndarray] = None,
        dt: float = 0.01,
        record_every: int = 10,
        trim: Optional[Trim] = None,
    ) -> Dict[str, np.ndarray]:
        """Flies ``duration`` s from ``trim`` (default: the cruise trim in the schedule's shape at
        t = 0) with the morph following ``morph_schedule``: per parameter a constant value, or
        ``(from, to, start, end)`` for a smooth-step change between the times ``start`` and
        ``end`` (s), or ``(from, to, start, end, profile)`` with ``profile`` one of ``"linear"``,
        ``"smoothstep"``, ``"quintic"``, ``"cosine"``. ``controller``: ``None`` holds the trim's
        controls; a gain ``K`` (4 × 8, from :func:`lqr` on :meth:`linearize`'s model) flies
        ``u = u_trim - K (x - x_trim)``. Fixed-step RK4 of ``dt`` s, a sample every
        ``record_every`` steps. Returns the time histories as a dict of columns (``t_s``,
        ``h_m``, ``V_mps``, ``alpha_rad``, …, and each morph parameter), which
        ``pandas.DataFrame(...)`` takes."""
        schedule = []
        start_shape = {}
        for name, spec in (morph_schedule or {}).items():
            if isinstance(spec, (int, float)):
                spec = (float(spec), float(spec), 0.0, 0.0, "constant")
            spec = tuple(spec)
            if len(spec) not in (4, 5):
                raise MorphError(f"morph_schedule[{name!r}]: a value, or (from, to, start, end[, profile])")
            profile = spec[4] if len(spec) == 5 else "smoothstep"
            schedule.append((str(name), str(profile), *(float(v) for v in spec[:4])))
            start_shape[name] = float(spec[0])
        if trim is None:
            trim = self.trim(morph=start_shape)
        gain = None if controller is None else np.asarray(controller, dtype=float)
        channels, rows = self._native.simulate(trim, float(duration), schedule, gain, float(dt), int(record_every))
        return {name: rows[:, k].copy() for k, name in enumerate(channels)}
