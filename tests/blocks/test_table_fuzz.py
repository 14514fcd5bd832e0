"""Property tests: valid table files parse exactly; mutated ones fail cleanly.

Hypothesis writes random valid Modelica text-format files (several tables,
"double"/"float", all separators, rows spread over lines, comments,
CRLF, BOM), checks that they read back exactly, and then applies random
mutations (deleted, duplicated or garbled lines, changed dimensions,
injected non-numeric tokens, a removed or altered "#1", renamed tables,
byte-level damage, decreasing times).  Whatever comes out, the readers,
the validation and the interpolation may only raise TableFileError (and
TableRangeError for NoExtrapolation).  Runs in a few seconds.
"""

import tempfile
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

ROOT = Path(__file__).resolve().parents[2]


from acausal.library.blocks.tables import table_data as td  # noqa: E402
from acausal.library.blocks.tables import interpolation as ip  # noqa: E402

SETTINGS = dict(deadline=None, database=None, derandomize=True,
                suppress_health_check=[HealthCheck.too_slow])


@pytest.fixture(scope="module")
def workdir():
    with tempfile.TemporaryDirectory(prefix="table_fuzz_") as d:
        yield Path(d)


# ---------------------------------------------------------------------------
# valid files


names = st.from_regex(r"[A-Za-z_][A-Za-z0-9_.]{0,7}", fullmatch=True)
finite = st.floats(allow_nan=False, allow_infinity=False)
number_token = st.one_of(
    st.integers(-10**6, 10**6).map(str),
    finite.map(repr),
    st.floats(-1e6, 1e6).map(lambda v: f"{v:.4e}"),
    st.floats(-1e3, 1e3).map(lambda v: f"{v:+.6g}"),
    st.floats(0, 1).map(lambda v: f"{v:.3f}".lstrip("0") or "0"),
)
separator = st.sampled_from([" ", "  ", "\t", ",", ", ", ";", " ; ", "\t,"])
comment = st.sampled_from(["", "", " # c", "\t// c++ comment", " #", " # 1 2 3 double x(1,1)"])


@st.composite
def time_column(draw, nrow):
    """Non-decreasing times with isolated jumps (never three equal)."""
    steps = draw(st.lists(st.integers(0, 5), min_size=nrow, max_size=nrow))
    times, t, prev_zero = [], draw(st.integers(-5, 5)), True
    for i, s in enumerate(steps):
        if i > 0:
            if s == 0 and prev_zero:
                s = 1
            prev_zero = s == 0
            t += s
        times.append(t)
    fmt = draw(st.sampled_from(["{}", "{}.0", "{}e0", "{}.00E+00"]))
    return [fmt.format(v) for v in times]


@st.composite
def table_spec(draw):
    nrow = draw(st.integers(1, 6))
    ncol = draw(st.integers(1, 4))
    tokens = [[draw(number_token) for _ in range(ncol)] for _ in range(nrow)]
    if ncol >= 2 and draw(st.booleans()):
        for row, t in zip(tokens, draw(time_column(nrow))):
            row[0] = t
    return nrow, ncol, tokens


@st.composite
def table_file(draw):
    """(lines, expected {name: array}, the time-table names)."""
    specs = draw(st.lists(st.tuples(names, table_spec()), min_size=1, max_size=3,
                          unique_by=lambda x: x[0]))
    lines = [""] * draw(st.integers(0, 2))
    lines.append("#1" + draw(st.sampled_from(["", " version 1", "\t# header"])))
    expected = {}
    for name, (nrow, ncol, tokens) in specs:
        for _ in range(draw(st.integers(0, 1))):
            lines.append(draw(st.sampled_from(["", "# between", "  // between", "\t"])))
        kw = draw(st.sampled_from(["double", "float"]))
        sp = draw(st.sampled_from(["", " ", "\t"]))
        lines.append(f"{kw} {name}{sp}({nrow},{sp}{ncol}){draw(comment)}")
        flat = [tok for row in tokens for tok in row]
        if draw(st.booleans()):
            chunks = [row for row in tokens]                    # one row per line
        else:
            chunks, i = [], 0
            while i < len(flat):
                k = draw(st.integers(1, 5))
                chunks.append(flat[i:i + k])
                i += k
        for chunk in chunks:
            sep = draw(separator)
            lead = draw(st.sampled_from(["", "  ", "\t"]))
            lines.append(lead + sep.join(chunk) + draw(comment))
            if draw(st.integers(0, 9)) == 0:
                lines.append(draw(st.sampled_from(["", "# inside", "   "])))
        expected[name] = np.array([float(t) for t in flat]).reshape(nrow, ncol)
    return lines, expected


def render(lines, draw_crlf=False, bom=False):
    text = ("\r\n" if draw_crlf else "\n").join(lines) + "\n"
    return (b"\xef\xbb\xbf" if bom else b"") + text.encode("utf-8")


def check_downstream(tables):
    """Validation and interpolation of whatever was read: only our errors."""
    for arr in tables.values():
        try:
            tab = td.validate_time_table(arr, "fuzz")
        except td.TableFileError:
            continue
        for smoothness, extrapolation in (("LinearSegments", "Periodic"),
                                          ("ContinuousDerivative", "LastTwoPoints"),
                                          ("ConstantSegments", "NoExtrapolation"),
                                          ("MonotoneContinuousDerivative2", "HoldLastPoint")):
            try:
                tt = ip.TimeTable(tab, smoothness=smoothness, extrapolation=extrapolation,
                                  startTime=-np.inf, shiftTime=0.0)
            except td.TableFileError:
                continue
            ts = np.concatenate([tab[:, 0], [tab[0, 0] - 1.0, tab[-1, 0] + 0.5]])
            ts = ts[np.isfinite(ts)]
            for t in ts:
                try:
                    tt.evaluate([t], 1)
                    tt.evaluate_left([t])
                    tt.piece(t)
                except ip.TableRangeError:
                    pass


@settings(max_examples=150, **SETTINGS)
@given(table_file(), st.booleans(), st.booleans())
def test_valid_files_parse_exactly(workdir, spec, crlf, bom):
    lines, expected = spec
    path = workdir / "valid.txt"
    path.write_bytes(render(lines, crlf, bom))
    got = td.read_modelica_text_tables(path)
    assert list(got) == list(expected)
    for name, arr in expected.items():
        np.testing.assert_array_equal(got[name], arr)
        np.testing.assert_array_equal(td.read_modelica_text_table(path, name), arr)
    check_downstream(got)


@settings(max_examples=60, **SETTINGS)
@given(st.dictionaries(names, st.integers(1, 5).flatmap(
    lambda r: st.lists(st.lists(finite, min_size=2, max_size=3), min_size=r, max_size=r)
    .filter(lambda rows: len({len(x) for x in rows}) == 1)), min_size=1, max_size=3))
def test_write_read_round_trip(workdir, tables):
    path = workdir / "written.txt"
    td.write_modelica_text_table(path, tables, comment="fuzz")
    got = td.read_modelica_text_tables(path)
    assert list(got) == list(tables)
    for name, rows in tables.items():
        np.testing.assert_array_equal(got[name], np.array(rows))


# ---------------------------------------------------------------------------
# mutations


GARBAGE = st.lists(st.sampled_from(
    list("0123456789.eE+-#/(),; \tabcxyz_") + ["\u00e9", "\u2028", "\x00", "\x0c", "double",
                                               "float", "nan", "inf", "//", "#1"]),
    min_size=1, max_size=6).map("".join)
BAD_TOKENS = st.sampled_from(["abc", "1.2.3", "nan", "-inf", "0x1F", "1e", "--1", "\u00e9",
                              "1,5e", "(", ")", "1e999", "+", ".", "e5", "1_0", "TRUE"])


@st.composite
def mutation(draw, nlines):
    kind = draw(st.sampled_from(["delete", "duplicate", "garble", "dims", "inject",
                                 "version", "rename", "truncate", "swap", "bytes"]))
    return kind, draw(st.integers(0, max(nlines - 1, 0))), draw(st.integers(0, 10**6))


def apply_mutation(lines, raw_ops, draw):
    lines = list(lines)
    byte_ops = []
    for kind, i, seed in raw_ops:
        if not lines:
            break
        i = i % len(lines)
        rnd = np.random.default_rng(seed)
        if kind == "delete":
            del lines[i]
        elif kind == "duplicate":
            lines.insert(i, lines[i])
        elif kind == "garble":
            s = lines[i]
            pos = int(rnd.integers(0, len(s) + 1))
            cut = int(rnd.integers(0, 3))
            lines[i] = s[:pos] + draw(GARBAGE) + s[pos + cut:]
        elif kind == "dims":
            heads = [j for j, ln in enumerate(lines) if ln.lstrip().startswith(("double", "float"))]
            if heads:
                j = heads[i % len(heads)]
                r, c = (int(v) for v in rnd.integers(-2, 9, 2))
                name = lines[j].split()[1].split("(")[0]
                lines[j] = f"double {name}({r},{c})"
        elif kind == "inject":
            toks = lines[i].split(" ")
            toks.insert(int(rnd.integers(0, len(toks) + 1)), draw(BAD_TOKENS))
            lines[i] = " ".join(toks)
        elif kind == "version":
            j = next((k for k, ln in enumerate(lines) if ln.startswith("#1")), None)
            if j is not None:
                new = draw(st.sampled_from([None, "#2", "1#", "# 1", "", "double x(1,1)"]))
                if new is None:
                    del lines[j]
                else:
                    lines[j] = new
        elif kind == "rename":
            heads = [j for j, ln in enumerate(lines) if ln.lstrip().startswith(("double", "float"))]
            if heads:
                j = heads[i % len(heads)]
                parts = lines[j].split(None, 1)
                if len(parts) == 2 and "(" in parts[1]:
                    rest = parts[1][parts[1].index("("):]
                    lines[j] = f"{parts[0]} {draw(names)}{rest}"
        elif kind == "swap":
            j = (i + 1) % len(lines)
            lines[i], lines[j] = lines[j], lines[i]
        else:
            byte_ops.append((kind, seed))
    data = render(lines)
    for kind, seed in byte_ops:
        rnd = np.random.default_rng(seed)
        if not data:
            break
        pos = int(rnd.integers(0, len(data)))
        if kind == "truncate":
            data = data[:pos]
        else:
            data = data[:pos] + bytes([int(rnd.integers(0, 256))]) + data[pos + 1:]
    return data


@settings(max_examples=300, **SETTINGS)
@given(table_file(), st.lists(mutation(30), min_size=1, max_size=3), st.data())
def test_mutated_files_raise_only_table_file_error(workdir, spec, ops, data):
    lines, expected = spec
    path = workdir / "mutated.txt"
    path.write_bytes(apply_mutation(lines, ops, data.draw))
    try:
        tables = td.read_modelica_text_tables(path)
    except td.TableFileError as exc:
        assert exc.path == str(path)
        assert exc.line is None or exc.line >= 1
        assert str(exc)
        return
    for name in expected:
        try:
            td.read_modelica_text_table(path, name)
        except td.TableFileError as exc:
            assert "not found" in str(exc)
    check_downstream(tables)


@settings(max_examples=100, **SETTINGS)
@given(st.integers(2, 8), st.data())
def test_decreasing_times_are_reported(workdir, nrow, data):
    times = sorted(data.draw(st.lists(st.integers(-50, 50), min_size=nrow, max_size=nrow,
                                      unique=True)))
    i = data.draw(st.integers(0, nrow - 2))
    times[i], times[i + 1] = times[i + 1], times[i]          # one decrease at row i+2
    lines = ["#1", f"double tab({nrow},2)"] + [f"{t} {k}" for k, t in enumerate(times)]
    path = workdir / "decreasing.txt"
    path.write_bytes(render(lines))
    arr = td.read_modelica_text_table(path, "tab")
    with pytest.raises(td.TableFileError) as info:
        td.validate_time_table(arr, str(path))
    assert info.value.row == i + 2 and f"row {i + 2}" in str(info.value)
    with pytest.raises(td.TableFileError):
        ip.TimeTable(arr)


@settings(max_examples=150, **SETTINGS)
@given(st.lists(st.lists(number_token, min_size=2, max_size=2), min_size=1, max_size=5),
       st.sampled_from([",", ";", "\t", " "]), st.lists(mutation(8), max_size=3), st.data())
def test_csv_mutations_raise_only_table_file_error(workdir, rows, sep, ops, data):
    lines = ['"time"' + sep + '"y"'] + [sep.join(r) for r in rows]
    path = workdir / "fuzz.csv"
    path.write_bytes(apply_mutation(lines, ops, data.draw))
    try:
        arr = td.read_csv_table(path)
    except td.TableFileError:
        return
    assert arr.ndim == 2 and np.all(np.isfinite(arr))
    if not ops:
        np.testing.assert_array_equal(arr, [[float(v) for v in r] for r in rows])
