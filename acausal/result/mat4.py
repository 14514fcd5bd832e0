"""MATLAB v4 ("Level 1.0") MAT files: read and write.

This is the container format of Dymola and OpenModelica result files and of
the tables that Modelica's CombiTimeTable / CombiTable1D read (``tableOnFile``).
A v4 file is a plain sequence of matrices, each stored as

    header   5 x int32: type, mrows, ncols, imagf, namlen
    name     namlen bytes, the last one NUL
    real     mrows * ncols elements, column-major (Fortran order)
    imag     the same again when imagf == 1

``type`` is the decimal number MOPT:

    M  byte order: 0 little-endian IEEE, 1 big-endian IEEE (2-4: VAX/Cray,
       not supported)
    O  always 0
    P  element type: 0 float64, 1 float32, 2 int32, 3 int16, 4 uint16, 5 uint8
    T  0 numeric matrix, 1 text matrix (character codes), 2 sparse (not
       supported)

Reading accepts both IEEE byte orders and every element type; writing is
always little-endian.

Text matrices are represented in Python as 2-D numpy arrays of single
characters (dtype ``'<U1'``), one element per stored character code, in the
stored shape; :func:`mat4_strings` turns the rows of such a matrix into
``str`` and :func:`mat4_text` builds one from a list of ``str``.  Result files
store names one per *column* ("binTrans"), so there you use
``mat4_strings(matrix.T)`` and ``mat4_text(names).T``.  Strings are UTF-8
encoded, one byte per character code, and padded with NUL bytes (as
OpenModelica does; readers strip trailing NULs and blanks).
"""

from __future__ import annotations

import os
import struct
import tempfile
from typing import Iterable, Sequence

import numpy as np

__all__ = ["Mat4Error", "read_mat4", "write_mat4", "mat4_strings", "mat4_text"]

_HEADER = 20  # bytes: five int32
_ELEMENT_TYPES = {0: "f8", 1: "f4", 2: "i4", 3: "i2", 4: "u2", 5: "u1"}
_P_OF_DTYPE = {np.dtype(v).newbyteorder("<"): k for k, v in _ELEMENT_TYPES.items()}


class Mat4Error(ValueError):
    """A MAT v4 file is malformed or holds something this module cannot handle.

    The message names the file and, for problems inside the file, the matrix
    and the byte offset of its header.
    """


# --------------------------------------------------------------------------
# Reading
# --------------------------------------------------------------------------

def read_mat4(path: str | os.PathLike, names: Iterable[str] | None = None
              ) -> dict[str, np.ndarray]:
    """Read the matrices of a MATLAB v4 file.

    Returns ``{name: array}`` in file order.  Numeric matrices come back as
    float64 arrays (complex128 when they have an imaginary part) of the
    stored shape (mrows, ncols); text matrices as ``'<U1'`` character arrays
    of the stored shape (see :func:`mat4_strings`).  When a name occurs twice
    the later matrix wins, as with MATLAB's ``load``.

    ``names``: read only these matrices and skip the data of all others
    (useful to pick one table out of a large file); missing ones are simply
    absent from the result.

    Raises :class:`Mat4Error` for a truncated file, an unknown type code, a
    sparse matrix or a VAX/Cray byte order, and ``OSError`` when the file
    cannot be opened.
    """
    path = os.fspath(path)
    wanted = None if names is None else set(names)
    out: dict[str, np.ndarray] = {}
    with open(path, "rb") as f:
        size = os.fstat(f.fileno()).st_size
        if size == 0:
            raise Mat4Error(f"{path}: empty file, not a MAT v4 file")
        pos = 0
        while pos < size:
            name, shape, dtype, imag, text = _read_header(f, path, pos, size)
            start = f.tell()
            count = shape[0] * shape[1]
            nbytes = count * dtype.itemsize * (2 if imag else 1)
            if start + nbytes > size:
                raise Mat4Error(
                    f"{path}: matrix '{name}' (header at byte {pos}) is truncated: "
                    f"{shape[0]}x{shape[1]} {dtype.name} needs {nbytes} bytes of data "
                    f"from byte {start}, but only {size - start} follow")
            if wanted is not None and name not in wanted:
                f.seek(nbytes, os.SEEK_CUR)
            else:
                out[name] = _read_data(f, shape, dtype, imag, text)
            pos = start + nbytes
    return out


def _read_header(f, path, pos, size):
    """Parse the header and name at ``pos``; leave ``f`` at the first data byte."""
    if size - pos < _HEADER:
        raise Mat4Error(f"{path}: truncated matrix header at byte {pos} "
                        f"({size - pos} bytes left, a header has {_HEADER})")
    raw = f.read(_HEADER)
    order = "<"
    mtype = struct.unpack("<i", raw[:4])[0]
    if not 0 <= mtype < 1000:
        big = struct.unpack(">i", raw[:4])[0]
        if 1000 <= big < 2000:
            order, mtype = ">", big - 1000
        elif 2000 <= mtype < 5000:
            raise Mat4Error(f"{path}: byte {pos}: type code {mtype}: VAX/Cray number "
                            f"formats are not supported, only IEEE")
        else:
            hint = (" (it looks like a MATLAB v5/v7 file: save it with '-v4')"
                    if pos == 0 and raw[:6] == b"MATLAB" else "")
            raise Mat4Error(f"{path}: byte {pos}: type code {mtype} is not a little- or "
                            f"big-endian IEEE MAT v4 matrix header{hint}")
    mrows, ncols, imagf, namlen = struct.unpack(order + "4i", raw[4:])
    o, p, t = mtype // 100, (mtype // 10) % 10, mtype % 10
    where = f"{path}: matrix header at byte {pos}"
    if o != 0 or p not in _ELEMENT_TYPES or t not in (0, 1, 2):
        raise Mat4Error(f"{where}: unknown type code {mtype:04d} "
                        f"(expected MOPT with O=0, P in 0..5, T in 0..2)")
    if mrows < 0 or ncols < 0 or imagf not in (0, 1) or namlen < 1:
        raise Mat4Error(f"{where}: invalid header (mrows={mrows}, ncols={ncols}, "
                        f"imagf={imagf}, namlen={namlen})")
    if pos + _HEADER + namlen > size:
        raise Mat4Error(f"{where}: truncated matrix name "
                        f"({namlen} bytes announced, {size - pos - _HEADER} left)")
    name = f.read(namlen).split(b"\0", 1)[0].decode("latin-1")
    where = f"{path}: matrix '{name}' (header at byte {pos})"
    if t == 2:
        raise Mat4Error(f"{where}: sparse matrices are not supported")
    if t == 1 and imagf:
        raise Mat4Error(f"{where}: a text matrix cannot have an imaginary part")
    dtype = np.dtype(_ELEMENT_TYPES[p]).newbyteorder(order)
    return name, (mrows, ncols), dtype, bool(imagf), t == 1


def _read_data(f, shape, dtype, imag, text):
    count = shape[0] * shape[1]

    def part():
        values = np.fromfile(f, dtype=dtype, count=count) if count else np.empty(0, dtype)
        # column-major on disk: (ncols, mrows) in C order, transposed to the stored shape
        return values.reshape(shape[1], shape[0]).T

    real = part()
    if text:
        return _codes_to_chars(real)
    if imag:
        return real.astype(np.float64) + 1j * part().astype(np.float64)
    return real.astype(np.float64, copy=False)


def _codes_to_chars(codes: np.ndarray) -> np.ndarray:
    """Numeric character codes -> '<U1' array of the same shape."""
    as_int = codes.astype(np.int64)
    if codes.size and (np.any(as_int != codes) or as_int.min() < 0 or as_int.max() > 0x10FFFF):
        raise Mat4Error("text matrix holds values that are not character codes")
    return np.ascontiguousarray(as_int.astype("<u4")).view("<U1")


def mat4_strings(matrix: np.ndarray) -> list[str]:
    """The rows of a text matrix as ``str``, trailing NULs and blanks removed.

    ``matrix`` is a 2-D ``'<U1'`` array as returned by :func:`read_mat4`, or
    a 2-D array of numeric character codes.  When every code fits a byte the
    bytes are decoded as UTF-8 (Latin-1 if they are not valid UTF-8);
    larger codes are taken as Unicode code points.  For matrices that store
    one string per column (binTrans result files) pass ``matrix.T``.
    """
    matrix = np.asarray(matrix)
    if matrix.ndim != 2:
        raise ValueError(f"a text matrix must be 2-D, got shape {matrix.shape}")
    if matrix.dtype.kind == "U":
        if matrix.dtype.itemsize != 4:
            raise ValueError("text matrix must hold one character per element (dtype <U1)")
        codes = np.ascontiguousarray(matrix, dtype="<U1").view("<u4")
    elif matrix.dtype.kind == "S":
        codes = np.ascontiguousarray(matrix, dtype="S1").view(np.uint8)
    else:
        codes = matrix
    if codes.size == 0:
        return [""] * matrix.shape[0]
    if codes.max() < 256:
        rows = np.ascontiguousarray(codes, dtype=np.uint8)
        return [_decode(bytes(r)) for r in rows]
    return ["".join(map(chr, r)).rstrip("\0 ") for r in codes.astype(np.int64).tolist()]


def _decode(raw: bytes) -> str:
    raw = raw.rstrip(b"\0 ")
    try:
        return raw.decode("utf-8")
    except UnicodeDecodeError:
        return raw.decode("latin-1")


def mat4_text(strings: Sequence[str]) -> np.ndarray:
    """A text matrix with one string per row: ``'<U1'`` array (len(strings), width).

    Each string is UTF-8 encoded (one element per byte) and padded with NULs
    to the longest one; the width is at least 1.  Inverse of
    :func:`mat4_strings`.
    """
    encoded = [s.encode("utf-8") for s in strings]
    width = max([1] + [len(e) for e in encoded])
    buf = b"".join(e.ljust(width, b"\0") for e in encoded)
    codes = np.frombuffer(buf, dtype=np.uint8).reshape(len(encoded), width)
    return codes.astype("<u4").view("<U1")


# --------------------------------------------------------------------------
# Writing
# --------------------------------------------------------------------------

def write_mat4(path: str | os.PathLike,
               items: Iterable[tuple[str, object]]) -> None:
    """Write matrices to a little-endian MATLAB v4 file, in the given order.

    Each item is ``(name, value)`` where value is

    * a list/tuple of ``str``: a text matrix, one string per row
      (see :func:`mat4_text`), or a 1-D numpy string array (the same);
    * a 2-D ``'<U1'`` or ``'S1'`` numpy array: a text matrix of that shape;
    * anything else numpy turns into a numeric array of at most 2
      dimensions: float64, float32, int32, int16, uint16 and uint8 keep
      their type, bool is written as uint8, other integers and floats as
      float64 (integers must then be exact in float64), complex as a
      float64 pair.  A scalar is a 1x1 matrix and a 1-D array a 1 x n row
      vector (the MATLAB/scipy convention).

    Arrays are written without copying when they are already float64 (or
    another supported type) and Fortran-contiguous, which is what a result
    writer needs for a 5000 x 10000 trajectory matrix.  The file is written
    to a temporary name and renamed, so a failed write leaves no partial
    file behind.  Raises :class:`Mat4Error` for values it cannot store.
    """
    path = os.fspath(path)
    prepared = [(_check_name(path, name), _prepare(path, name, value))
                for name, value in items]
    directory = os.path.dirname(os.path.abspath(path))
    fd, tmp = tempfile.mkstemp(prefix=".tmp-", suffix=".mat", dir=directory)
    try:
        with os.fdopen(fd, "wb") as f:
            for name, (mtype, parts) in prepared:
                mrows, ncols = parts[0].shape
                raw_name = name.encode("ascii") + b"\0"
                f.write(struct.pack("<5i", mtype, mrows, ncols, len(parts) - 1, len(raw_name)))
                f.write(raw_name)
                for part in parts:
                    # column-major: the C-order bytes of the transpose
                    np.ascontiguousarray(part.T).tofile(f)
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


def _check_name(path, name):
    if not isinstance(name, str) or not name or "\0" in name or not name.isascii():
        raise Mat4Error(f"{path}: invalid matrix name {name!r} (non-empty ASCII, no NUL)")
    return name


def _prepare(path, name, value):
    """-> (type code, [real part, imaginary part?]) with 2-D little-endian parts."""
    if isinstance(value, (list, tuple)) and value and all(isinstance(v, str) for v in value):
        value = mat4_text(value)
    arr = np.asarray(value)
    if arr.dtype.kind in "US" and arr.ndim == 1:
        arr = mat4_text([str(s) for s in arr.tolist()] if arr.dtype.kind == "U"
                        else [s.decode("latin-1") for s in arr.tolist()])
    if arr.ndim == 0:
        arr = arr.reshape(1, 1)
    elif arr.ndim == 1:
        arr = arr.reshape(1, -1)
    elif arr.ndim > 2:
        raise Mat4Error(f"{path}: matrix '{name}' has {arr.ndim} dimensions, MAT v4 holds 2")

    kind = arr.dtype.kind
    if kind in "US":
        if arr.dtype.itemsize != (4 if kind == "U" else 1):
            raise Mat4Error(f"{path}: text matrix '{name}' must hold one character per "
                            f"element (dtype <U1); build it with mat4_text(list_of_str)")
        codes = (np.asarray(arr, dtype="<U1").view("<u4") if kind == "U"
                 else np.asarray(arr, dtype="S1").view(np.uint8))
        if codes.size and codes.max() > 255:
            raise Mat4Error(f"{path}: text matrix '{name}' holds characters above U+00FF; "
                            f"encode the strings with mat4_text (UTF-8 bytes)")
        return 51, [codes.astype(np.uint8, copy=False)]
    if kind == "b":
        arr = arr.astype(np.uint8)
    elif kind == "c":
        arr = arr.astype(np.complex128, copy=False)
        return 0, [arr.real, arr.imag]
    elif kind in "iuf" and arr.dtype.newbyteorder("<") not in _P_OF_DTYPE:
        if kind in "iu" and arr.size and not (-2**53 <= arr.min() and arr.max() <= 2**53):
            raise Mat4Error(f"{path}: matrix '{name}' holds integers that float64 cannot "
                            f"represent exactly (dtype {arr.dtype})")
        arr = arr.astype(np.float64)
    elif kind not in "iuf":
        raise Mat4Error(f"{path}: matrix '{name}': cannot store dtype {arr.dtype} in MAT v4")
    little = arr.dtype.newbyteorder("<")
    return 10 * _P_OF_DTYPE[little], [arr.astype(little, copy=False)]
