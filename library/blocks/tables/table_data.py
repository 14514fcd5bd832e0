"""Reading, writing and validating the tables of CombiTimeTable / CombiTable1Ds.

This module is the data side of the table blocks (the numerical side is
``interpolation.py``).  It is pure numpy; the only project import is
``acausal.result.mat4.read_mat4`` (imported lazily, for MAT-files).

Sources of a table, as in MSL 4.0.0 (``tableOnFile`` semantics, see
:func:`load_table`):

* a matrix given as a parameter (``table``), or
* a matrix stored under ``tableName`` in the file ``fileName``:

  - the *Modelica text format* of ModelicaStandardTables
    (:func:`read_modelica_text_table`), the default for any extension
    other than ``.mat`` and ``.csv``;
  - a MATLAB v4 MAT-file (:func:`read_mat_table`);
  - a CSV file (:func:`read_csv_table`; not an MSL format, offered for
    convenience: the whole file is the table and ``tableName`` is ignored).

The Modelica text format (MSL ``CombiTimeTable`` documentation,
``ModelicaIO.c: readTxtTable``)::

    #1
    double tab1(6,2)   # comment line
      0   0
      1   0
      1   1
      2   4
      3   9
      4  16
    double tab2(2,2)   // another comment
      0 0, 1 1

* The first non-empty line starts with ``#1`` (format version 1).  An
  optional UTF-8 byte order mark is ignored.  (MSL demands ``#1`` as the
  very first two characters; blank lines before it are accepted here.)
* Each matrix is declared by ``double name(rows,cols)`` or
  ``float name(rows,cols)`` (both read as float64), optionally followed by
  a comment, and followed by exactly ``rows*cols`` numbers in row-major
  order.  A matrix row may span several lines and need not start at the
  beginning of a line.
* Numbers use C syntax (``2.3``, ``-2``, ``+2.e4``, ``.5E-3``); only finite
  decimal numbers are accepted (no ``inf``/``nan``/hex).  Separators are
  blanks, tabs, commas and semicolons.
* Comments start with ``#`` or ``//`` and run to the end of the line; they
  may appear anywhere (MSL itself knows only ``#``).
* Several matrices may follow each other.  Unlike MSL, which skips any
  line it does not understand outside a matrix and ignores extra numbers,
  this reader is strict: every line outside a matrix must be empty, a
  comment or a matrix header, a matrix must hold exactly ``rows*cols``
  numbers, and a name may be declared only once.  Every problem raises
  :class:`TableFileError` with the file, the 1-based line and what was
  expected.
"""

from __future__ import annotations

import math
import os
import re
from typing import Mapping, Optional, Sequence, Union

import numpy as np

__all__ = [
    "TableFileError",
    "read_modelica_text_table",
    "read_modelica_text_tables",
    "write_modelica_text_table",
    "read_csv_table",
    "read_mat_table",
    "load_table",
    "validate_time_table",
    "is_valid_name",
    "is_nearly_equal",
]

PathLike = Union[str, "os.PathLike[str]"]

#: relative tolerance of ModelicaStandardTables.c (``_EPSILON``) used to
#: decide whether two abscissa values are "nearly equal" (a jump).
EPSILON = 1e-10


class TableFileError(ValueError):
    """A table could not be read, or its data are not a valid table.

    Attributes
    ----------
    path : str or None
        The file (or a description of the table source) concerned.
    line : int or None
        1-based line number in ``path`` where the problem was found.
    row : int or None
        1-based table row concerned (validation errors), if any.
    reason : str
        The message without the location prefix.
    """

    def __init__(self, reason: str, path: Optional[PathLike] = None,
                 line: Optional[int] = None, row: Optional[int] = None):
        self.reason = str(reason)
        self.path = None if path is None else os.fspath(path)
        self.line = None if line is None else int(line)
        self.row = None if row is None else int(row)
        super().__init__(self._format())

    def _format(self) -> str:
        if self.path is None and self.line is None:
            return self.reason
        loc = self.path if self.path is not None else "<table>"
        if self.line is not None:
            loc += f":{self.line}"
        return f"{loc}: {self.reason}"

    def __reduce__(self):  # keep the attributes through pickling
        return (type(self), (self.reason, self.path, self.line, self.row))


# ---------------------------------------------------------------------------
# small helpers


def is_valid_name(name: Optional[str]) -> bool:
    """MSL ``isValidName``: not None, not ``"NoName"`` and not only blanks."""
    return name is not None and name != "NoName" and str(name).strip() != ""


def is_nearly_equal(x, y):
    """MSL ``isNearlyEqual`` (elementwise).

    ``|x - y| < EPSILON * max(|x|, |y|, EPSILON)`` with ``EPSILON = 1e-10``.
    Two consecutive table times that are nearly equal form a jump.
    """
    x = np.asarray(x, dtype=float)
    y = np.asarray(y, dtype=float)
    cmp = np.maximum(np.maximum(np.abs(x), np.abs(y)), EPSILON) * EPSILON
    with np.errstate(over="ignore", invalid="ignore"):
        return np.abs(y - x) < cmp


#: C-syntax finite decimal number (the subset of strtod the format allows)
_NUMBER_RE = re.compile(r"[+-]?(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?\Z")
_SPLIT_RE = re.compile(r"[ \t\r\f\v,;]+")
_HEADER_RE = re.compile(
    r"\s*(double|float)\s+([^\s(),;#/]+)\s*\(\s*([+-]?\d+)\s*,\s*([+-]?\d+)\s*\)\s*\Z")
_NAME_RE = re.compile(r"[^\s(),;#/]+\Z")


def _strip_comment(text: str) -> str:
    """Drop a ``#`` or ``//`` comment (whichever comes first)."""
    cut = len(text)
    i = text.find("#")
    if i >= 0:
        cut = i
    j = text.find("//")
    if 0 <= j < cut:
        cut = j
    return text[:cut]


def _tokens(text: str) -> list:
    return [tok for tok in _SPLIT_RE.split(text) if tok]


def _parse_number(tok: str) -> Optional[float]:
    """float of a C decimal token, or None if it is not one (or not finite)."""
    if not _NUMBER_RE.match(tok):
        return None
    value = float(tok)
    if not math.isfinite(value):
        return None
    return value


def _short(text: str, limit: int = 60) -> str:
    """The text for a message: stripped, shortened, invisible characters
    escaped (a NUL or a form feed in a number would otherwise not show)."""
    text = text.strip()
    if len(text) > limit:
        text = text[:limit - 3] + "..."
    return "".join(c if c.isprintable() or c == " " else
                   repr(c)[1:-1] for c in text)


def _read_text(path: PathLike) -> str:
    """The file decoded as UTF-8 (BOM dropped); errors as TableFileError."""
    try:
        with open(path, "rb") as fh:
            raw = fh.read()
    except OSError as exc:
        raise TableFileError(
            f"cannot open table file: {exc.strerror or exc}", path) from exc
    if raw.startswith(b"\xef\xbb\xbf"):
        raw = raw[3:]
    try:
        return raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        line = raw.count(b"\n", 0, exc.start) + 1
        raise TableFileError(
            "file is not UTF-8 (or ASCII) text: undecodable byte "
            f"0x{raw[exc.start]:02x}", path, line) from exc


def _lines(text: str) -> list:
    # split on "\n" only (as fgets does), dropping a trailing "\r"
    return [ln[:-1] if ln.endswith("\r") else ln for ln in text.split("\n")]


# ---------------------------------------------------------------------------
# Modelica text format


class _Block:
    """The matrix being read: name, dimensions, values, per-line counts."""

    def __init__(self, name, nrow, ncol, line):
        self.name = name
        self.nrow = nrow
        self.ncol = ncol
        self.line = line            # line of the header
        self.values = []
        self.counts = []            # (line number, number of values on it)

    @property
    def label(self):
        return f"{self.name}({self.nrow},{self.ncol})"

    @property
    def expected(self):
        return self.nrow * self.ncol

    def bad_row_hint(self, path):
        """Locate the culprit if the data are laid out one row per line.

        Returns (line, text) for the first line whose number of values
        differs from ``ncol`` when the other lines hold exactly ``ncol``,
        else None.
        """
        if not self.counts:
            return None
        bad = [(ln, n) for ln, n in self.counts if n != self.ncol]
        if len(bad) == 1 or (bad and len(bad) < len(self.counts) / 2):
            ln, n = bad[0]
            start = 0
            for l2, n2 in self.counts:
                if l2 == ln:
                    break
                start += n2
            row = start // self.ncol + 1
            return ln, (f"row {row} (line {ln}) has {n} value"
                        f"{'s' if n != 1 else ''}, expected {self.ncol}")
        return None


def _too_few(block: _Block, path, at_line, what):
    got = len(block.values)
    full, part = divmod(got, block.ncol)
    state = (f"{full} complete row{'s' if full != 1 else ''}"
             + (f" and {part} value{'s' if part != 1 else ''} of row {full + 1}"
                if part else ""))
    msg = (f"too few values for table {block.label}: {what} after {got} of "
           f"{block.expected} values ({state})")
    hint = block.bad_row_hint(path)
    if hint is not None:
        raise TableFileError(f"{msg}; {hint[1]}", path, hint[0])
    raise TableFileError(msg, path, at_line)


def _too_many(block: _Block, path, at_line, extra):
    msg = (f"too many values for table {block.label}: {extra} extra "
           f"item{'s' if extra != 1 else ''} on line {at_line} after the "
           f"declared {block.nrow} rows x {block.ncol} columns = "
           f"{block.expected} values")
    hint = block.bad_row_hint(path)
    if hint is not None and hint[0] != at_line:
        raise TableFileError(f"{msg}; {hint[1]}", path, hint[0])
    if hint is not None:
        msg = f"{msg}; {hint[1]}"
    raise TableFileError(msg, path, at_line)


def read_modelica_text_tables(path: PathLike) -> dict:
    """Read every matrix of a Modelica text-format table file.

    Returns ``{name: ndarray (rows, cols) float64}`` in file order.  The
    whole file is checked (see the module docstring for the format); any
    problem raises :class:`TableFileError` with ``path`` and ``line``.
    """
    text = _read_text(path)
    lines = _lines(text)
    if not any(ln.strip() for ln in lines):
        raise TableFileError(
            'empty file: expected "#1" and at least one table '
            '"double name(rows,cols)"', path)

    first = next(i for i, ln in enumerate(lines) if ln.strip())
    head = lines[first].strip()
    if not head.startswith("#1"):
        raise TableFileError(
            'missing format header: the first line must be "#1", found '
            f'"{_short(head, 20)}"', path, first + 1)

    tables: dict = {}
    declared_at: dict = {}
    block: Optional[_Block] = None      # matrix being filled
    done: Optional[_Block] = None       # last completed matrix

    for idx in range(first + 1, len(lines)):
        lineno = idx + 1
        content = _strip_comment(lines[idx])
        toks = _tokens(content)
        if not toks:
            continue

        if toks[0] in ("double", "float"):
            if block is not None:
                _too_few(block, path, lineno,
                         f'the next table header starts on line {lineno}')
            m = _HEADER_RE.match(content)
            if m is None:
                raise TableFileError(
                    "malformed table header: expected "
                    f'"{toks[0]} name(rows,cols)", found "{_short(content)}"',
                    path, lineno)
            _, name, srow, scol = m.groups()
            nrow, ncol = int(srow), int(scol)
            if nrow <= 0 or ncol <= 0:
                raise TableFileError(
                    f"table {name}({nrow},{ncol}): dimensions must be "
                    "positive", path, lineno)
            if name in declared_at:
                raise TableFileError(
                    f'table "{name}" is declared twice (first on line '
                    f"{declared_at[name]})", path, lineno)
            declared_at[name] = lineno
            block = _Block(name, nrow, ncol, lineno)
            done = None
            continue

        if block is None:
            if done is not None and _parse_number(toks[0]) is not None:
                _too_many(done, path, lineno, len(toks))
            raise TableFileError(
                "unexpected text outside a table: expected a table header "
                f'"double name(rows,cols)" or a comment, found '
                f'"{_short(content)}"', path, lineno)

        start = len(block.values)
        remaining = block.expected - start
        block.counts.append((lineno, len(toks)))
        for pos, tok in enumerate(toks[:remaining]):
            value = _parse_number(tok)
            if value is None:
                row, col = divmod(start + pos, block.ncol)
                kind = ("non-finite or out-of-range number"
                        if _NUMBER_RE.match(tok) else "non-numeric value")
                raise TableFileError(
                    f'{kind} "{_short(tok, 30)}" in table {block.label} at '
                    f"row {row + 1}, column {col + 1} (expected a finite "
                    "decimal number)", path, lineno)
            block.values.append(value)
        if len(toks) > remaining:
            _too_many(block, path, lineno, len(toks) - remaining)
        if len(block.values) == block.expected:
            tables[block.name] = np.array(block.values, dtype=float).reshape(
                block.nrow, block.ncol)
            done, block = block, None

    if block is not None:
        last = max(i + 1 for i, ln in enumerate(lines) if ln.strip())
        _too_few(block, path, last, "the file ends")
    return tables


def read_modelica_text_table(path: PathLike, table_name: str) -> np.ndarray:
    """Read matrix ``table_name`` from a Modelica text-format table file.

    Returns an ndarray of shape ``(rows, cols)`` (float64).  The whole file
    must be valid (see :func:`read_modelica_text_tables`); if the name is
    not declared, the error lists the names that are.
    """
    tables = read_modelica_text_tables(path)
    if table_name not in tables:
        present = ", ".join(f'"{n}"' for n in tables) or "none"
        raise TableFileError(
            f'table "{table_name}" not found; tables in this file: {present}',
            path)
    return tables[table_name]


def _format_number(x: float) -> str:
    # repr gives the shortest string that round-trips exactly
    return repr(float(x))


def write_modelica_text_table(path: PathLike,
                              tables: Mapping[str, "np.typing.ArrayLike"],
                              comment: Optional[str] = None) -> None:
    """Write matrices in the Modelica text format (readable by MSL tools).

    ``tables`` maps names to 2-D arrays (written row by row, one matrix row
    per line, values in shortest round-trip form so they read back
    bit-identical).  ``comment`` (may span lines) is written as ``#``
    comment lines after ``#1``.  Raises ValueError for invalid names or
    non-finite, non-2-D or empty arrays; nothing is written then.
    """
    out = ["#1"]
    if comment:
        for ln in str(comment).splitlines() or [""]:
            out.append(("# " + ln).rstrip())
    if not tables:
        raise ValueError("write_modelica_text_table: no tables given")
    for name, data in tables.items():
        if not isinstance(name, str) or not _NAME_RE.match(name):
            raise ValueError(
                f"invalid table name {name!r}: it must be non-empty and free "
                "of blanks, parentheses, commas, semicolons, '#' and '/'")
        arr = np.asarray(data, dtype=float)
        if arr.ndim != 2 or arr.shape[0] == 0 or arr.shape[1] == 0:
            raise ValueError(
                f"table {name!r} must be a non-empty 2-D array, got shape "
                f"{arr.shape}")
        if not np.all(np.isfinite(arr)):
            r, c = np.argwhere(~np.isfinite(arr))[0]
            raise ValueError(
                f"table {name!r} has a non-finite value at row {r + 1}, "
                f"column {c + 1}")
        out.append(f"double {name}({arr.shape[0]},{arr.shape[1]})")
        for row in arr:
            out.append(" ".join(_format_number(v) for v in row))
    with open(path, "w", encoding="utf-8", newline="\n") as fh:
        fh.write("\n".join(out) + "\n")


# ---------------------------------------------------------------------------
# CSV


def _csv_fields(text: str, delimiter: Optional[str]) -> list:
    if delimiter is None:
        fields = text.split()
    else:
        fields = [f.strip() for f in text.split(delimiter)]
        if fields and fields[-1] == "" and len(fields) > 1:
            fields = fields[:-1]        # tolerate one trailing delimiter
    return [f[1:-1].strip() if len(f) >= 2 and f[0] == f[-1] == '"' else f
            for f in fields]


def read_csv_table(path: PathLike, delimiter: Optional[str] = None,
                   skip_header: Union[int, str] = "auto") -> np.ndarray:
    """Read a numeric table from a CSV (or whitespace separated) file.

    * ``delimiter``: ``None`` detects it from the first data line (``,``,
      then ``;``, then tab, else runs of blanks); otherwise the given
      single character.
    * ``skip_header``: ``"auto"`` skips the leading lines that are not all
      numeric (column titles such as Dymola's ``"time","y"``); an int skips
      exactly that many leading non-empty lines.
    * Empty lines and lines starting with ``#`` are ignored; fields may be
      double-quoted.

    Returns a 2-D float64 array; ragged rows, non-numeric or non-finite
    cells and files without data raise :class:`TableFileError`.
    """
    if delimiter is not None and (not isinstance(delimiter, str)
                                  or len(delimiter) != 1):
        raise ValueError(f"delimiter must be one character or None, got "
                         f"{delimiter!r}")
    if not (skip_header == "auto" or (isinstance(skip_header, int)
                                      and skip_header >= 0)):
        raise ValueError(f"skip_header must be 'auto' or an int >= 0, got "
                         f"{skip_header!r}")
    lines = _lines(_read_text(path))
    content = [(i + 1, ln) for i, ln in enumerate(lines)
               if ln.strip() and not ln.lstrip().startswith("#")]
    if not content:
        raise TableFileError("empty file: no data lines", path)

    def numeric(fields):
        vals = [_parse_number(f) for f in fields]
        return None if (not vals or any(v is None for v in vals)) else vals

    if skip_header == "auto":
        start = 0
        while start < len(content):
            d = delimiter if delimiter is not None else _guess_delim(
                content[start][1])
            if numeric(_csv_fields(content[start][1], d)) is not None:
                break
            start += 1
        if start == len(content):
            raise TableFileError("no numeric data line found (only header "
                                 "or non-numeric lines)", path,
                                 content[0][0])
    else:
        start = skip_header
        if start >= len(content):
            raise TableFileError(
                f"no data left after skipping {skip_header} header line(s)",
                path)
    data = content[start:]
    delim = delimiter if delimiter is not None else _guess_delim(data[0][1])

    rows = []
    width = None
    width_line = None
    for lineno, ln in data:
        fields = _csv_fields(ln, delim)
        vals = [_parse_number(f) for f in fields]
        for col, (f, v) in enumerate(zip(fields, vals)):
            if v is None:
                raise TableFileError(
                    f'non-numeric value "{_short(f, 30)}" in column '
                    f"{col + 1} (expected a finite decimal number)",
                    path, lineno)
        if width is None:
            width, width_line = len(vals), lineno
        elif len(vals) != width:
            raise TableFileError(
                f"line has {len(vals)} fields, expected {width} (as on line "
                f"{width_line})", path, lineno)
        rows.append(vals)
    return np.array(rows, dtype=float)


def _guess_delim(line: str) -> Optional[str]:
    for d in (",", ";", "\t"):
        if d in line:
            return d
    return None


# ---------------------------------------------------------------------------
# MAT-file


def read_mat_table(path: PathLike, table_name: str) -> np.ndarray:
    """Read the 2-D real matrix ``table_name`` from a MATLAB v4 MAT-file.

    Uses ``acausal.result.mat4.read_mat4``.  Raises :class:`TableFileError`
    if the file cannot be read (``Mat4Error`` is chained), the name is
    missing (the names present are listed) or the matrix is not a 2-D
    numeric (real) matrix.
    """
    from acausal.result.mat4 import Mat4Error, read_mat4

    def read(names):
        try:
            return read_mat4(path, names=names)
        except Mat4Error as exc:
            raise TableFileError(
                f"cannot read MAT-file (only MATLAB v4 MAT-files are "
                f"supported, e.g. save -v4): {exc}", path) from exc
        except OSError as exc:
            raise TableFileError(
                f"cannot open table file: {exc.strerror or exc}", path) from exc

    data = read([table_name])
    if table_name not in data:
        data = read(None)       # once more, to list the names present
        present = ", ".join(f'"{n}"' for n in data) or "none"
        raise TableFileError(
            f'matrix "{table_name}" not found; matrices in this file: '
            f"{present}", path)
    arr = np.asarray(data[table_name])
    if arr.dtype.kind not in "iuf":
        raise TableFileError(
            f'matrix "{table_name}" is not a real numeric matrix (dtype '
            f"{arr.dtype})", path)
    if arr.ndim != 2:
        raise TableFileError(
            f'matrix "{table_name}" is not 2-D (shape {arr.shape})', path)
    return np.array(arr, dtype=float)


# ---------------------------------------------------------------------------
# choosing the source, validation


def load_table(table=None, fileName: Optional[PathLike] = None,
               tableName: Optional[str] = None, *,
               tableOnFile: Optional[bool] = None) -> np.ndarray:
    """The table matrix as an MSL table block would see it.

    MSL (``CombiTimeTable``/``CombiTable1Ds``) reads the matrix ``tableName``
    from ``fileName`` if ``tableOnFile`` is true and otherwise uses the
    parameter ``table``.  Names are "given" in the sense of MSL's
    ``isValidName`` (not None, not ``"NoName"``, not only blanks).

    * ``tableOnFile=None`` (default) infers it: true when ``fileName`` or
      ``tableName`` is given.  Giving a non-empty ``table`` *and* a file
      is then ambiguous and raises (pass ``tableOnFile`` explicitly; MSL
      ignores the other source).
    * ``tableOnFile=True``: needs ``tableName`` ("tableOnFile = true and
      no table name given", except for ``.csv`` files, which hold one
      table) and ``fileName`` (tables compiled into ``usertab.c`` are not
      supported).  ``.mat`` -> :func:`read_mat_table`, ``.csv`` ->
      :func:`read_csv_table`, anything else -> the Modelica text format.
    * ``tableOnFile=False``: ``table`` must be a non-empty 2-D matrix
      ("tableOnFile = false and parameter table is an empty matrix").

    Returns a float64 array of shape (rows, cols); raises
    :class:`TableFileError`.  The values are not validated here (see
    :func:`validate_time_table`).
    """
    file_given = fileName is not None and is_valid_name(os.fspath(fileName))
    name_given = is_valid_name(tableName)
    table_given = table is not None and np.size(table) > 0
    if tableOnFile is None:
        tableOnFile = file_given or name_given
        if tableOnFile and table_given:
            raise TableFileError(
                "both a table matrix and a table file are given; pass "
                "tableOnFile=True or False to choose")
    if tableOnFile:
        if not file_given:
            if name_given:
                raise TableFileError(
                    f'table name "{tableName}" given but no fileName (tables '
                    "defined in usertab.c are not supported)")
            raise TableFileError("tableOnFile = true and no fileName given")
        fname = os.fspath(fileName)
        ext = os.path.splitext(fname)[1].lower()
        if ext == ".csv":
            return read_csv_table(fname)
        if not name_given:
            raise TableFileError("tableOnFile = true and no table name given",
                                 fname)
        if ext == ".mat":
            return read_mat_table(fname, tableName)
        return read_modelica_text_table(fname, tableName)

    if not table_given:
        raise TableFileError(
            "tableOnFile = false and parameter table is an empty matrix")
    try:
        arr = np.array(table, dtype=float)
    except (TypeError, ValueError) as exc:
        raise TableFileError(f"parameter table is not a numeric matrix: "
                             f"{exc}") from exc
    if arr.ndim != 2:
        raise TableFileError(
            f"parameter table must be a 2-D matrix, got shape {arr.shape}")
    return arr


def validate_time_table(table, source: Optional[str] = None) -> np.ndarray:
    """Check a CombiTimeTable matrix; return it as a float64 array.

    Conditions (MSL ``isValidCombiTimeTable`` plus finiteness):

    * 2-D with at least one row and at least two columns (time + data);
    * all values finite;
    * first column (time) non-decreasing: ``t[i+1] >= t[i]``;
    * at most two consecutive equal times: a repeated time is a jump (the
      value changes from the first to the second row at that instant);
      "equal" means MSL's :func:`is_nearly_equal` (relative 1e-10).

    ``source`` (file name, "file.txt:tab1", ...) is used as the error's
    ``path``.  Raises :class:`TableFileError` naming the offending row
    (1-based, also in ``.row``).
    """
    what = f"table {source}" if source else "table"
    try:
        arr = np.array(table, dtype=float)
    except (TypeError, ValueError) as exc:
        raise TableFileError(f"{what} is not a numeric matrix: {exc}",
                             source) from exc
    if arr.ndim != 2:
        raise TableFileError(f"{what} must be a 2-D matrix, got shape "
                             f"{arr.shape}", source)
    nrow, ncol = arr.shape
    if nrow < 1 or ncol < 2:
        raise TableFileError(
            f"{what} ({nrow}x{ncol}) does not have appropriate dimensions for "
            "time interpolation: need at least one row and two columns",
            source)
    bad = ~np.isfinite(arr)
    if bad.any():
        r, c = np.argwhere(bad)[0]
        raise TableFileError(
            f"{what}: non-finite value {arr[r, c]} at row {r + 1}, column "
            f"{c + 1}", source, row=r + 1)
    t = arr[:, 0]
    if nrow > 1:
        dec = np.nonzero(t[1:] < t[:-1])[0]
        if dec.size:
            i = int(dec[0])
            raise TableFileError(
                f"{what}: time decreases at row {i + 2} (t = {t[i + 1]!r} < "
                f"{t[i]!r} in row {i + 1}); the first column must be "
                "non-decreasing", source, row=i + 2)
        eq = is_nearly_equal(t[:-1], t[1:])
        triple = np.nonzero(eq[:-1] & eq[1:])[0]
        if triple.size:
            i = int(triple[0])
            raise TableFileError(
                f"{what}: time {t[i]!r} appears in three consecutive rows "
                f"({i + 1} to {i + 3}); a jump is given by exactly two rows "
                "with the same time", source, row=i + 3)
    return arr
