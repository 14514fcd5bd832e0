"""Simulation results: the :class:`Result` container and its CSV / MAT files.

A result is a table of trajectories sampled at common time points plus a set
of parameters (time-invariant values).  Time is non-decreasing; an event
instant appears twice in a row (left limit, then right limit), as Dymola and
OpenModelica write it, and a reader that asks for "the value at t" gets the
right limit (post-event value).

Files
-----
CSV (``to_csv`` / ``from_csv``)
    The MSL reference-result layout: a header of double-quoted names,
    ``"time"`` first, then one row per time point, comma separated, every
    number written with ``repr`` (shortest string that reads back to the same
    float, so a round trip is bit-exact).  Parameters are not written (a CSV
    holds trajectories only).  Reading also accepts unquoted headers and
    ``;`` or tab separators.

MAT (``to_mat`` / ``from_mat``)
    The Dymola/OpenModelica result format, MAT v4 with these matrices
    (binTrans orientation: one column per variable in ``name``,
    ``description`` and ``dataInfo``, one row per variable in ``data_i``):

    ``Aclass``       text rows ``Atrajectory``, ``1.1``, ``""``, ``binTrans``
    ``name``         text, (max name length) x nvar, variable 1 is ``time``
    ``description``  text, same layout; ``"comment [unit]"`` when a unit is known
    ``dataInfo``     int32 4 x nvar: for variable i
                     (1,i) matrix: 0 = time (abscissa of all data matrices),
                     1 = ``data_1``, 2 = ``data_2``;
                     (2,i) column of that matrix (1-based), negative when the
                     variable is the negated column (a negated alias);
                     (3,i) 0 = linear interpolation;
                     (4,i) -1 = undefined outside the time range (time and
                     trajectories), 0 = constant outside (parameters)
    ``data_1``       float64, (1 + nparam) x 2: row 1 the start and stop time,
                     then each parameter's value at start and stop
    ``data_2``       float64, (1 + ncol) x n: row 1 time, then the trajectories

    Trajectories that are bit-identical to another one, or to its negation,
    are written once and referenced through ``dataInfo`` as aliases (Modelica
    models are full of them), which DyMat, ModelicaRes, OMPython and Dymola
    all resolve.  Reading accepts binTrans and binNormal, versions 1.1 and
    1.0.

``status``, ``message``, ``model_name`` and ``events`` are run information
kept in memory only; neither file format has a place for them.
"""

from __future__ import annotations

import csv
import difflib
import hashlib
import os
import re
import warnings
from typing import Iterable, Mapping, Sequence

import numpy as np

from .mat4 import mat4_strings, mat4_text, read_mat4, write_mat4

__all__ = ["Result", "ResultFileError", "UnknownVariableError", "interpolate"]

STATUSES = ("ok", "terminated", "failed")
_CSV_BLOCK_VALUES = 1 << 20      # numbers formatted per CSV block (bounded memory)
_DELIMITERS = (",", ";", "\t")
_ALIAS_BLOCK = 256               # columns transposed at a time by _alias_columns


class ResultFileError(ValueError):
    """A result file (CSV or MAT) is malformed; the message names the file and,
    where it applies, the line and column (CSV) or the matrix (MAT)."""


class UnknownVariableError(KeyError):
    """A variable name is not in the result; the message lists close matches.

    A ``KeyError``, so ``except KeyError`` and ``name in result`` idioms work;
    ``str()`` gives the plain message (not the quoted repr KeyError uses).
    """

    def __str__(self) -> str:
        return str(self.args[0]) if self.args else ""


def interpolate(time: np.ndarray, values: np.ndarray, t) -> np.ndarray:
    """Linear interpolation of sampled trajectories, right limit at events.

    ``time`` (n,) non-decreasing, possibly with repeated instants;
    ``values`` (n,) or (n, k); ``t`` scalar or (m,).  Returns values at ``t``
    with shape ``np.shape(t) + values.shape[1:]``.  Where ``t`` equals a
    repeated time stamp the last sample of that instant (post-event value) is
    used; outside [time[0], time[-1]] the first/last value is held.  Exact at
    the sample points (no rounding of ``y0 + (y1 - y0)``).
    """
    time = np.asarray(time, dtype=float)
    values = np.asarray(values, dtype=float)
    x = np.asarray(t, dtype=float)
    if len(time) == 0:
        raise ValueError("cannot interpolate a result with no time points")
    if len(time) == 1:
        return np.broadcast_to(values[0], x.shape + values.shape[1:]).copy()
    i = np.clip(np.searchsorted(time, x, side="right") - 1, 0, len(time) - 2)
    t0, t1 = time[i], time[i + 1]
    span = t1 - t0
    with np.errstate(divide="ignore", invalid="ignore"):
        w = np.clip(np.where(span > 0, (x - t0) / np.where(span > 0, span, 1.0), 1.0), 0.0, 1.0)
    w = w.reshape(w.shape + (1,) * (values.ndim - 1))
    return (1.0 - w) * values[i] + w * values[i + 1]


def _close_matches(name: str, candidates: Sequence[str], n: int = 5) -> list[str]:
    """Names similar to ``name``: difflib matches, then same last component or substring."""
    found = difflib.get_close_matches(name, candidates, n=n, cutoff=0.6)
    last = name.rsplit(".", 1)[-1].lower()
    low = name.lower()
    for c in candidates:
        if len(found) >= n:
            break
        if c not in found and (c.rsplit(".", 1)[-1].lower() == last or low in c.lower()):
            found.append(c)
    return found


def _read_only(a: np.ndarray) -> np.ndarray:
    view = a.view()
    view.flags.writeable = False
    return view


class Result:
    """Trajectories and parameters of one simulation run.

    Parameters
    ----------
    time : (n,) array, finite and non-decreasing (an event instant appears
        twice: left and right limit).
    names : the trajectory names (full dotted Modelica names such as
        ``"boxBody1.frame_a.r_0[1]"``), unique, without ``"time"``.
    data : (n, len(names)) array; column j is ``names[j]``.
    units, descriptions : name -> unit string / description text, for
        trajectories, parameters or ``"time"``.
    parameters : name -> value of time-invariant quantities.
    model_name : the simulated model.
    status : ``"ok"``; ``"terminated"`` when ``terminate()`` ended the run
        cleanly; ``"failed"`` when the solver failed (the data then hold what
        was computed up to the failure).
    message : solver or termination message.
    events : (time, description) of the events that occurred.

    The arrays are not copied; the result keeps read-only views of them, and
    ``result[name]`` returns read-only views too (``.copy()`` to modify).
    """

    def __init__(self, time, names: Sequence[str], data, *,
                 units: Mapping[str, str] | None = None,
                 descriptions: Mapping[str, str] | None = None,
                 parameters: Mapping[str, float] | None = None,
                 model_name: str = "", status: str = "ok", message: str = "",
                 events: Iterable[tuple[float, str]] | None = None):
        time = np.asarray(time, dtype=np.float64)
        if time.ndim != 1:
            raise ValueError(f"time must be 1-D, got shape {time.shape}")
        if not np.all(np.isfinite(time)):
            k = int(np.argmax(~np.isfinite(time)))
            raise ValueError(f"time[{k}] is {time[k]}: time must be finite")
        back = np.flatnonzero(np.diff(time) < 0)
        if back.size:
            k = int(back[0])
            raise ValueError(f"time must be non-decreasing: time[{k + 1}] = {time[k + 1]!r} "
                             f"follows time[{k}] = {time[k]!r}")
        names = list(names)
        for nm in names:
            if not isinstance(nm, str) or not nm:
                raise ValueError(f"variable names must be non-empty strings, got {nm!r}")
        data = np.asarray(data, dtype=np.float64)
        if data.ndim != 2 or data.shape != (len(time), len(names)):
            raise ValueError(f"data must have shape (len(time), len(names)) = "
                             f"({len(time)}, {len(names)}), got {data.shape}")
        index = {nm: j for j, nm in enumerate(names)}
        if len(index) != len(names) or "time" in index:
            dup = "time" if "time" in index else next(
                nm for j, nm in enumerate(names) if index[nm] != j)
            raise ValueError(f"variable name {dup!r} is "
                             + ("reserved for the time column" if dup == "time"
                                else "given twice"))
        params = {}
        for nm, value in (parameters or {}).items():
            if nm in index or nm == "time":
                raise ValueError(f"parameter {nm!r} is also a trajectory name")
            params[str(nm)] = float(value)
        known = set(index) | set(params) | {"time"}
        for label, mapping in (("units", units), ("descriptions", descriptions)):
            unknown = sorted(set(mapping or {}) - known)
            if unknown:
                raise ValueError(f"{label} given for unknown variable(s): {', '.join(unknown[:5])}")
        if status not in STATUSES:
            raise ValueError(f"status must be one of {', '.join(STATUSES)}; got {status!r}")

        self._time = _read_only(time)
        self._data = _read_only(data)
        self._names = names
        self._index = index
        self._parameters = params
        self._units = {k: str(v) for k, v in (units or {}).items()}
        self._descriptions = {k: str(v) for k, v in (descriptions or {}).items()}
        self.model_name = model_name
        self.status = status
        self.message = message
        self.events = [(float(t), str(d)) for t, d in (events or [])]

    # ------------------------------------------------------------------ access

    @property
    def time(self) -> np.ndarray:
        """The (n,) time points (read-only)."""
        return self._time

    @property
    def names(self) -> list[str]:
        """Trajectory names in column order (without ``"time"`` and parameters)."""
        return list(self._names)

    @property
    def parameters(self) -> dict[str, float]:
        """Parameter name -> value."""
        return dict(self._parameters)

    @property
    def units(self) -> dict[str, str]:
        """Name -> unit for the variables whose unit is known."""
        return dict(self._units)

    @property
    def descriptions(self) -> dict[str, str]:
        """Name -> description text for the variables that have one."""
        return dict(self._descriptions)

    @property
    def data(self) -> np.ndarray:
        """The (n, len(names)) trajectory matrix (read-only)."""
        return self._data

    def __len__(self) -> int:
        """Number of time points (rows)."""
        return len(self._time)

    def __contains__(self, name) -> bool:
        return name == "time" or name in self._index or name in self._parameters

    def __getitem__(self, name: str) -> np.ndarray:
        """``result["x"]``: the (n,) values of a trajectory, of ``"time"``, or of a
        parameter (a constant array).  Unknown names raise
        :class:`UnknownVariableError` (a ``KeyError``) listing close matches."""
        if not isinstance(name, str):
            raise TypeError(f"variable names are strings, got {type(name).__name__}")
        if name == "time":
            return self._time
        j = self._index.get(name)
        if j is not None:
            return self._data[:, j]
        if name in self._parameters:
            return _read_only(np.full(len(self._time), self._parameters[name]))
        raise self._unknown(name)

    def close_matches(self, name: str, n: int = 5) -> list[str]:
        """Up to ``n`` known names that resemble ``name`` (for error messages)."""
        return _close_matches(name, ["time"] + self._names + list(self._parameters), n)

    def _unknown(self, name: str) -> UnknownVariableError:
        hint = self.close_matches(name)
        where = f" in result of {self.model_name}" if self.model_name else ""
        msg = f"unknown variable {name!r}{where}"
        if hint:
            msg += "; close matches: " + ", ".join(hint)
        else:
            msg += (f"; the result has {len(self._names)} trajectories and "
                    f"{len(self._parameters)} parameters")
        return UnknownVariableError(msg)

    def value(self, name: str, t):
        """Value of ``name`` at time(s) ``t`` by linear interpolation.

        At an event instant (repeated time stamp) the post-event value is
        returned.  ``t`` must lie in [time[0], time[-1]] (ValueError
        otherwise).  Scalar ``t`` gives a float, an array gives an array.
        """
        y = self[name]
        x = np.asarray(t, dtype=float)
        if len(self._time) == 0:
            raise ValueError("the result has no time points")
        if np.any(x < self._time[0]) or np.any(x > self._time[-1]) or np.any(np.isnan(x)):
            raise ValueError(f"t outside the result's time range "
                             f"[{self._time[0]!r}, {self._time[-1]!r}]: {t!r}")
        out = interpolate(self._time, y, x)
        return float(out) if out.ndim == 0 else out

    def filter(self, patterns: str | Iterable[str]) -> "Result":
        """A new result with the trajectories and parameters whose name matches.

        ``patterns`` is one regular expression or a list of them (a name is
        kept when ``re.search`` finds any of them in it).  Time is always
        kept; units, descriptions and run information follow.  An invalid
        expression raises ValueError naming it.
        """
        regexes = _compile(patterns)

        def keep(nm):
            return any(r.search(nm) for r in regexes)

        cols = [j for j, nm in enumerate(self._names) if keep(nm)]
        names = [self._names[j] for j in cols]
        params = {k: v for k, v in self._parameters.items() if keep(k)}
        kept = set(names) | set(params) | {"time"}
        return Result(self._time, names,
                      self._data if len(cols) == len(self._names) else self._data[:, cols],
                      units={k: v for k, v in self._units.items() if k in kept},
                      descriptions={k: v for k, v in self._descriptions.items() if k in kept},
                      parameters=params, model_name=self.model_name, status=self.status,
                      message=self.message, events=self.events)

    def __repr__(self) -> str:
        span = (f"t={self._time[0]:g}..{self._time[-1]:g}" if len(self._time) else "empty")
        model = f"{self.model_name!r}, " if self.model_name else ""
        return (f"<Result {model}{len(self._names)} trajectories, {len(self._parameters)} "
                f"parameters, {len(self._time)} rows, {span}, status={self.status!r}>")

    # ------------------------------------------------------------------ files

    def write(self, path, filter=None) -> None:
        """Write to ``path``: CSV or MAT by its suffix (``.csv`` / ``.mat``)."""
        kind = _kind(path)
        (self.to_csv if kind == "csv" else self.to_mat)(path, filter=filter)

    @classmethod
    def read(cls, path) -> "Result":
        """Read a result file: CSV or MAT by its suffix (``.csv`` / ``.mat``)."""
        return cls.from_csv(path) if _kind(path) == "csv" else cls.from_mat(path)

    def to_csv(self, path, filter=None) -> None:
        """Write time and the trajectories (optionally ``filter``-ed, see
        :meth:`filter`) as CSV in the MSL reference layout; see the module
        docstring.  Formatting is done in blocks of about a million numbers,
        so memory stays bounded for large results."""
        res = self.filter(filter) if filter is not None else self
        ncol = 1 + len(res._names)
        header = ",".join('"' + nm.replace('"', '""') + '"' for nm in ["time"] + res._names)
        rows_per_block = max(1, _CSV_BLOCK_VALUES // ncol)
        line = ",".join(["%r"] * ncol) + "\n"          # %r of a float: shortest exact form
        with open(path, "w", encoding="utf-8", newline="") as f:
            f.write(header + "\n")
            for start in range(0, len(res._time), rows_per_block):
                stop = min(start + rows_per_block, len(res._time))
                block = np.empty((stop - start, ncol))
                block[:, 0] = res._time[start:stop]
                block[:, 1:] = res._data[start:stop]
                f.write((line * (stop - start)) % tuple(block.ravel().tolist()))

    @classmethod
    def from_csv(cls, path) -> "Result":
        """Read a CSV result (any of the layouts described in the module
        docstring).  The time column is the one named ``time`` (any case),
        else the first column.  Raises :class:`ResultFileError` naming file,
        line and column for malformed input."""
        path = os.fspath(path)
        header, delim = _read_csv_header(path)
        it = _time_column(header)
        try:
            values = _load_numbers_fast(path, delim, len(header))
        except ValueError:
            values = None
        if values is None or not _time_ok(values[:, it]):
            values = _load_numbers_checked(path, delim, header)   # raises with line and column
        names = header[:it] + header[it + 1:]
        data = np.delete(values, it, axis=1) if it else values[:, 1:]
        return cls(values[:, it], names, data)

    def to_mat(self, path, filter=None) -> None:
        """Write a Dymola/OpenModelica MAT result (binTrans, version 1.1) with
        time, trajectories and parameters (optionally ``filter``-ed); see the
        module docstring for the layout."""
        res = self.filter(filter) if filter is not None else self
        n = len(res._time)
        params = list(res._parameters)
        names = ["time"] + res._names + params
        descriptions = [res._describe(nm) for nm in names]

        source, sign = _alias_columns(res._data)
        unique = np.flatnonzero(source == np.arange(len(source)))
        position = np.empty(len(source), dtype=np.int64)
        position[unique] = np.arange(2, 2 + len(unique))   # data_2 row (1-based) of each unique column

        info = np.zeros((4, len(names)), dtype=np.int32)
        info[:, 0] = (0, 1, 0, -1)
        k = len(res._names)
        info[0, 1:1 + k] = 2
        info[1, 1:1 + k] = sign * position[source]
        info[3, 1:1 + k] = -1
        info[0, 1 + k:] = 1
        info[1, 1 + k:] = np.arange(2, 2 + len(params))

        t0, t1 = (float(res._time[0]), float(res._time[-1])) if n else (0.0, 0.0)
        data_1 = np.empty((1 + len(params), 2))
        data_1[0] = (t0, t1)
        data_1[1:, :] = np.array([res._parameters[p] for p in params]).reshape(-1, 1)
        rows = np.empty((n, 1 + len(unique)))            # C order = data_2 column-major
        rows[:, 0] = res._time
        rows[:, 1:] = res._data[:, unique]
        write_mat4(path, [
            ("Aclass", ["Atrajectory", "1.1", "", "binTrans"]),
            ("name", mat4_text(names).T),
            ("description", mat4_text(descriptions).T),
            ("dataInfo", info),
            ("data_1", data_1),
            ("data_2", rows.T),
        ])

    def _describe(self, name: str) -> str:
        text = self._descriptions.get(name, "Simulation time" if name == "time" else "")
        unit = self._units.get(name, "s" if name == "time" else "")
        return f"{text} [{unit}]" if unit else text

    @classmethod
    def from_mat(cls, path) -> "Result":
        """Read a Dymola/OpenModelica MAT result (binTrans or binNormal,
        version 1.1 or 1.0).  Variables stored in ``data_1`` become
        parameters, those in ``data_2`` trajectories; units are taken from a
        trailing ``[unit]`` or ``[unit|displayUnit]`` in the description.
        Raises :class:`ResultFileError` when the matrices do not fit together
        (and :class:`Mat4Error` for a damaged MAT container)."""
        path = os.fspath(path)
        m = read_mat4(path)

        def need(key):
            if key not in m:
                raise ResultFileError(f"{path}: not a Dymola/OpenModelica result file: "
                                      f"matrix '{key}' is missing")
            return m[key]

        aclass = mat4_strings(need("Aclass"))
        if aclass[0] != "Atrajectory":
            raise ResultFileError(f"{path}: Aclass is {aclass[0]!r}, not 'Atrajectory' "
                                  f"(not a simulation result)")
        version = aclass[1] if len(aclass) > 1 else "1.0"
        trans = len(aclass) > 3 and aclass[3] == "binTrans"
        if len(aclass) > 3 and aclass[3] not in ("binTrans", "binNormal"):
            raise ResultFileError(f"{path}: unknown orientation {aclass[3]!r} in Aclass "
                                  f"(expected binTrans or binNormal)")

        def matrix(key):
            a = need(key)
            return a.T if trans else a

        if version == "1.0":
            names = mat4_strings(matrix("names"))
            data = matrix("data")
            if data.shape[1] != len(names) or not names:
                raise ResultFileError(f"{path}: 'data' has {data.shape[1]} columns "
                                      f"for {len(names)} names")
            return cls(data[:, 0], names[1:], data[:, 1:])
        if version != "1.1":
            raise ResultFileError(f"{path}: result file version {version!r} is not supported "
                                  f"(1.0 and 1.1 are)")

        names = mat4_strings(matrix("name"))
        descriptions = mat4_strings(matrix("description"))
        info = need("dataInfo")
        info = info if trans else info.T
        if info.shape[0] < 2 or info.shape[1] != len(names) or len(descriptions) != len(names):
            raise ResultFileError(f"{path}: {len(names)} names, {len(descriptions)} "
                                  f"descriptions and dataInfo of shape {need('dataInfo').shape} "
                                  f"do not match")
        channel = info[0].astype(int)
        column = info[1].astype(int)
        data_2 = matrix("data_2")
        data_1 = matrix("data_1") if np.any(channel == 1) else np.zeros((1, 1))
        for ch, mat, label in ((1, data_1, "data_1"), (2, data_2, "data_2")):
            sel = channel == ch
            bad = sel & ((column == 0) | (np.abs(column) > mat.shape[1]))
            if np.any(bad):
                i = int(np.argmax(bad))
                raise ResultFileError(f"{path}: variable {names[i]!r} refers to column "
                                      f"{column[i]} of {label}, which has {mat.shape[1]}")
        odd = ~np.isin(channel, (0, 1, 2))
        if np.any(odd):
            i = int(np.argmax(odd))
            raise ResultFileError(f"{path}: variable {names[i]!r} is stored in data_{channel[i]}; "
                                  f"only data_1 and data_2 are supported")
        if data_2.shape[1] < 1:
            raise ResultFileError(f"{path}: data_2 has no time column")

        traj = np.flatnonzero(channel == 2)
        values = data_2[:, np.abs(column[traj]) - 1]
        values[:, column[traj] < 0] *= -1.0
        params = {names[i]: float(np.copysign(1.0, column[i]) * data_1[0, abs(column[i]) - 1])
                  for i in np.flatnonzero(channel == 1)}
        units, texts = {}, {}
        for i, desc in enumerate(descriptions):
            key = "time" if channel[i] == 0 else names[i]    # Dymola calls it "Time"
            text, unit = _split_unit(desc)
            if unit:
                units[key] = unit
            if text:
                texts[key] = text
        return cls(data_2[:, 0], [names[i] for i in traj], values, parameters=params,
                   units=units, descriptions=texts)


# ---------------------------------------------------------------------- helpers

def _compile(patterns) -> list[re.Pattern]:
    if isinstance(patterns, str):
        patterns = [patterns]
    out = []
    for p in patterns:
        try:
            out.append(re.compile(p))
        except (re.error, TypeError) as e:
            raise ValueError(f"invalid variable filter regex {p!r}: {e}") from None
    return out


def _kind(path) -> str:
    suffix = os.path.splitext(os.fspath(path))[1].lower()
    if suffix not in (".csv", ".mat"):
        raise ValueError(f"{os.fspath(path)}: unknown result file type {suffix!r} "
                         f"(use .csv or .mat)")
    return suffix[1:]


def _split_unit(description: str) -> tuple[str, str]:
    """'Angle of flange [rad|deg]' -> ('Angle of flange', 'rad')."""
    m = re.fullmatch(r"(.*?)\s*\[([^\[\]]*)\]\s*", description)
    if not m:
        return description.strip(), ""
    return m.group(1), m.group(2).split("|", 1)[0].strip()


def _alias_columns(data: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """For every column j: (source[j], sign[j]) with data[:, j] == sign * data[:, source]
    bit for bit, source[j] <= j being the first such column.

    Each column is brought to a canonical sign (first non-zero element
    positive; for all-zero columns, a clear sign bit on the first element) and
    hashed with 128-bit BLAKE2 (collisions are out of practical reach).
    Negation only flips the sign bit, so a negated alias reads back exactly;
    but multiplication does not reliably flip the sign of a NaN, so columns
    holding NaN keep their sign and match only identical copies.  The loop is
    over columns, never rows, and columns are transposed in blocks.
    """
    ncol = data.shape[1]
    source = np.arange(ncol)
    sign = np.ones(ncol, dtype=np.int64)
    seen: dict[bytes, tuple[int, int]] = {}
    for first in range(0, ncol, _ALIAS_BLOCK):
        block = data[:, first:first + _ALIAS_BLOCK].T.copy()   # C order, writable
        if block.shape[1] == 0:
            flip = np.zeros(len(block), dtype=bool)
        else:
            nonzero = block != 0
            lead = block[np.arange(len(block)), np.argmax(nonzero, axis=1)]
            flip = np.where(nonzero.any(axis=1), lead < 0, np.signbit(block[:, 0]))
            flip &= ~np.isnan(block).any(axis=1)
        np.negative(block, out=block, where=flip[:, None])
        for j, (col, flipped) in enumerate(zip(block, flip), start=first):
            s = -1 if flipped else 1
            key = hashlib.blake2b(col, digest_size=16).digest()
            if key in seen:
                i, s_i = seen[key]
                source[j], sign[j] = i, s * s_i
            else:
                seen[key] = (j, s)
    return source, sign


def _read_csv_header(path: str) -> tuple[list[str], str]:
    try:
        with open(path, encoding="utf-8-sig", newline="") as f:
            line = f.readline()
    except UnicodeDecodeError:
        raise ResultFileError(f"{path}: not a UTF-8 text (CSV) file") from None
    line = line.rstrip("\r\n")
    if not line.strip():
        raise ResultFileError(f"{path}, line 1: empty header (a CSV result starts with "
                              f"a row of names)")
    outside = re.sub(r'"[^"]*"', "", line)      # separators inside quotes do not count
    outside = re.sub(r"\[[^\]]*\]", "", outside)  # nor inside array subscripts a[1,2]
    delim = max(_DELIMITERS, key=outside.count)
    if not outside.count(delim):
        delim = ","
    names = [_unquote(nm) for nm in _split_header(line, delim)]
    if len(names) > 1 and names[-1] == "":
        names.pop()                               # trailing separator
    for k, nm in enumerate(names):
        if not nm:
            raise ResultFileError(f"{path}, line 1, column {k + 1}: empty variable name")
    seen = set()
    for k, nm in enumerate(names):
        if nm in seen:
            raise ResultFileError(f"{path}, line 1, column {k + 1}: variable {nm!r} "
                                  f"appears twice in the header")
        seen.add(nm)
    return names, delim


def _split_header(line: str, delim: str) -> list[str]:
    """Split on ``delim`` outside double quotes and outside [...] subscripts,
    so that ``"a[1,2]"`` and unquoted ``a[1,2]`` both stay one name."""
    out, cur, quoted, depth = [], [], False, 0
    for ch in line:
        if ch == '"':
            quoted = not quoted
        elif not quoted:
            depth += (ch == "[") - (ch == "]")
            if ch == delim and depth <= 0:
                out.append("".join(cur))
                cur = []
                continue
        cur.append(ch)
    out.append("".join(cur))
    return out


def _unquote(field: str) -> str:
    field = field.strip()
    if len(field) >= 2 and field[0] == field[-1] == '"':
        field = field[1:-1].replace('""', '"')
    return field


def _time_column(header: list[str]) -> int:
    return next((k for k, nm in enumerate(header) if nm.lower() == "time"), 0)


def _time_ok(t: np.ndarray) -> bool:
    return bool(np.all(np.isfinite(t)) and np.all(np.diff(t) >= 0))


def _load_numbers_fast(path: str, delim: str, ncol: int) -> np.ndarray:
    """numpy's C parser for the well-formed case; ValueError on anything odd."""
    with open(path, encoding="utf-8-sig", newline="") as f:
        f.readline()
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", UserWarning)   # "input contained no data"
            values = np.loadtxt(f, delimiter=delim, comments=None, ndmin=2, dtype=np.float64)
    if values.size == 0:
        values = values.reshape(0, ncol)
    if values.shape[1] != ncol:
        raise ValueError("column count differs from the header")
    return values


def _load_numbers_checked(path: str, delim: str, header: list[str]) -> np.ndarray:
    """Line-by-line parse that accepts a trailing separator and reports the
    first problem with its line and column."""
    ncol = len(header)
    it = _time_column(header)
    rows = []
    last_t, last_line = None, 0
    with open(path, encoding="utf-8-sig", newline="") as f:
        reader = csv.reader(f, delimiter=delim)
        next(reader)
        for row in reader:
            lineno = reader.line_num
            if not row or all(not c.strip() for c in row):
                continue
            if len(row) == ncol + 1 and not row[-1].strip():
                row = row[:-1]
            if len(row) != ncol:
                raise ResultFileError(f"{path}, line {lineno}: {len(row)} values, "
                                      f"the header has {ncol} columns")
            try:
                values = [float(c) for c in row]
            except ValueError:
                k = next(k for k, c in enumerate(row) if not _is_float(c))
                raise ResultFileError(f"{path}, line {lineno}, column {k + 1} "
                                      f"({header[k]!r}): not a number: {row[k].strip()!r}"
                                      ) from None
            t = values[it]
            if not np.isfinite(t):
                raise ResultFileError(f"{path}, line {lineno}: time is {row[it].strip()!r}")
            if last_t is not None and t < last_t:
                raise ResultFileError(f"{path}, line {lineno}: time {t!r} is smaller than "
                                      f"{last_t!r} on line {last_line}; rows must be sorted "
                                      f"by time (equal times at events are fine)")
            last_t, last_line = t, lineno
            rows.append(values)
    return np.array(rows, dtype=np.float64).reshape(len(rows), ncol)


def _is_float(s: str) -> bool:
    try:
        float(s)
        return True
    except ValueError:
        return False
