"""Tests of library/blocks/tables/table_data.py (reading and validating tables)."""

import pickle
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[2]
DATA = Path(__file__).resolve().parent / "data"


from acausal.library.blocks.tables import table_data as td  # noqa: E402
TableFileError = td.TableFileError


def write(tmp_path, text, name="t.txt", binary=False):
    p = tmp_path / name
    if binary:
        p.write_bytes(text)
    else:
        p.write_text(text, encoding="utf-8", newline="")
    return p


def error_of(func, *args, **kw):
    with pytest.raises(TableFileError) as info:
        func(*args, **kw)
    return info.value


# ---------------------------------------------------------------------------
# Modelica text format: valid files


def test_msl_documentation_example():
    tables = td.read_modelica_text_tables(DATA / "msl_tables.txt")
    assert list(tables) == ["tab1", "tab2", "tab3"]
    np.testing.assert_array_equal(
        tables["tab1"], [[0, 0], [1, 0], [1, 1], [2, 4], [3, 9], [4, 16]])
    np.testing.assert_array_equal(
        tables["tab2"], [[0, 0], [2, 0], [2, 2], [4, 8], [6, 18], [8, 32]])
    np.testing.assert_array_equal(
        tables["tab3"], [[0, 1.5, 2e4], [0.5, -2, -0.025], [3, 4, 5]])
    tab = td.read_modelica_text_table(DATA / "msl_tables.txt", "tab2")
    assert tab.dtype == np.float64 and tab.shape == (6, 2)


def test_bom_crlf_leading_blank_lines_and_comments(tmp_path):
    text = ("\r\n   \r\n#1 version line comment\r\n"
            "  // leading comment\r\n"
            "double a(2,2) // c\r\n"
            "# full-line comment inside the data\r\n"
            "1 2 # trailing\r\n"
            "3 4// trailing c++\r\n")
    p = write(tmp_path, b"\xef\xbb\xbf" + text.encode(), binary=True)
    np.testing.assert_array_equal(td.read_modelica_text_table(p, "a"),
                                  [[1, 2], [3, 4]])


def test_row_major_over_lines_and_header_spacing(tmp_path):
    p = write(tmp_path, "#1\ndouble  m ( 2 , 3 )\n1\n2 3 4\n\n5,6\n")
    np.testing.assert_array_equal(td.read_modelica_text_table(p, "m"),
                                  [[1, 2, 3], [4, 5, 6]])


def test_number_syntax(tmp_path):
    toks = ["0", "-2", "+2.e4", ".5", "5.", "1e-3", "-1.25E+2", "007"]
    p = write(tmp_path, "#1\ndouble n(1,8)\n" + " ".join(toks) + "\n")
    np.testing.assert_array_equal(td.read_modelica_text_table(p, "n")[0],
                                  [float(t) for t in toks])


# ---------------------------------------------------------------------------
# Modelica text format: errors


def test_missing_version_line(tmp_path):
    e = error_of(td.read_modelica_text_table,
                 write(tmp_path, "\ndouble a(1,1)\n1\n"), "a")
    assert e.line == 2 and '"#1"' in str(e) and "double a(1,1)" in str(e)
    assert e.path == str(tmp_path / "t.txt")


@pytest.mark.parametrize("text", ["", "\n\n  \n", "\r\n"])
def test_empty_file(tmp_path, text):
    e = error_of(td.read_modelica_text_table, write(tmp_path, text), "a")
    assert e.line is None and "empty file" in str(e)


def test_table_not_found_lists_names():
    e = error_of(td.read_modelica_text_table, DATA / "msl_tables.txt", "tab9")
    assert '"tab9" not found' in str(e)
    for name in ("tab1", "tab2", "tab3"):
        assert f'"{name}"' in str(e)


def test_table_not_found_in_file_without_tables(tmp_path):
    e = error_of(td.read_modelica_text_table, write(tmp_path, "#1\n# nix\n"), "a")
    assert "none" in str(e)


@pytest.mark.parametrize("header", [
    "double a(2,2", "double a 2,2)", "double (2,2)", "double a(2;2)",
    "double a(2,2) 1 2 3 4", "double a(2.0,2)", "float a(x,2)", "double",
])
def test_malformed_header(tmp_path, header):
    e = error_of(td.read_modelica_text_table,
                 write(tmp_path, f"#1\n{header}\n1 2\n3 4\n"), "a")
    assert e.line == 2 and "malformed table header" in str(e)


@pytest.mark.parametrize("dims", ["0,2", "2,0", "-1,2"])
def test_non_positive_dimension(tmp_path, dims):
    e = error_of(td.read_modelica_text_table,
                 write(tmp_path, f"#1\ndouble a({dims})\n1 2\n"), "a")
    assert e.line == 2 and "must be positive" in str(e)


def test_too_few_values_at_end_of_file(tmp_path):
    p = write(tmp_path, "#1\ndouble a(3,2)\n0 0\n1 1\n2\n\n")
    e = error_of(td.read_modelica_text_table, p, "a")
    assert "too few values" in str(e) and "5 of 6" in str(e)
    assert "row 3 (line 5) has 1 value, expected 2" in str(e)
    assert e.line == 5


def test_too_few_values_before_next_header(tmp_path):
    p = write(tmp_path, "#1\ndouble a(3,2)\n0 0\n1 1\ndouble b(1,1)\n7\n")
    e = error_of(td.read_modelica_text_table, p, "b")   # any table: whole file
    assert "too few values for table a(3,2)" in str(e) and "line 5" in str(e)
    assert e.line == 5


def test_too_few_values_names_the_short_row(tmp_path):
    p = write(tmp_path, "#1\ndouble a(3,2)\n0 0\n1\n2 2\n")
    e = error_of(td.read_modelica_text_table, p, "a")
    assert e.line == 4 and "row 2 (line 4) has 1 value" in str(e)


def test_too_many_values_on_the_last_line(tmp_path):
    p = write(tmp_path, "#1\ndouble a(2,2)\n0 0\n1 1 5\n")
    e = error_of(td.read_modelica_text_table, p, "a")
    assert e.line == 4 and "too many values" in str(e)
    assert "row 2 (line 4) has 3 values, expected 2" in str(e)


def test_too_many_values_names_the_long_row(tmp_path):
    p = write(tmp_path, "#1\ndouble a(3,2)\n0 0\n1 1 5\n2 2\n3 3\n")
    e = error_of(td.read_modelica_text_table, p, "a")
    assert e.line == 4 and "row 2 (line 4) has 3 values" in str(e)


def test_too_many_values_on_a_following_line(tmp_path):
    p = write(tmp_path, "#1\ndouble a(2,2)\n0 0\n1 1\n2 2\n")
    e = error_of(td.read_modelica_text_table, p, "a")
    assert e.line == 5 and "too many values for table a(2,2)" in str(e)


@pytest.mark.parametrize("token", ["x", "1.2.3", "nan", "inf", "0x10", "1e",
                                   "--1", "1_000", "\u00e9"])
def test_non_numeric_cell(tmp_path, token):
    p = write(tmp_path, f"#1\ndouble a(2,2)\n0 0\n1 {token}\n")
    e = error_of(td.read_modelica_text_table, p, "a")
    assert e.line == 4 and f'"{token}"' in str(e)
    assert "row 2, column 2" in str(e)


def test_out_of_range_number(tmp_path):
    p = write(tmp_path, "#1\ndouble a(1,2)\n0 1e999\n")
    e = error_of(td.read_modelica_text_table, p, "a")
    assert e.line == 3 and "out-of-range" in str(e)


def test_text_outside_a_table(tmp_path):
    p = write(tmp_path, "#1\nhello world\ndouble a(1,1)\n1\n")
    e = error_of(td.read_modelica_text_table, p, "a")
    assert e.line == 2 and "expected a table header" in str(e)


def test_table_declared_twice(tmp_path):
    p = write(tmp_path, "#1\ndouble a(1,1)\n1\ndouble a(1,1)\n2\n")
    e = error_of(td.read_modelica_text_table, p, "a")
    assert e.line == 4 and "declared twice" in str(e) and "line 2" in str(e)


def test_not_utf8(tmp_path):
    p = write(tmp_path, b"#1\ndouble a(1,1)\n\xff\n", binary=True)
    e = error_of(td.read_modelica_text_table, p, "a")
    assert e.line == 3 and "UTF-8" in str(e)


def test_missing_file(tmp_path):
    e = error_of(td.read_modelica_text_table, tmp_path / "nope.txt", "a")
    assert e.line is None and "cannot open" in str(e)


def test_error_attributes_and_pickling(tmp_path):
    e = TableFileError("boom", tmp_path / "f.txt", 3, row=2)
    assert isinstance(e, ValueError)
    assert str(e) == f"{tmp_path / 'f.txt'}:3: boom"
    e2 = pickle.loads(pickle.dumps(e))
    assert (e2.reason, e2.path, e2.line, e2.row) == ("boom", e.path, 3, 2)
    assert str(TableFileError("plain")) == "plain"


# ---------------------------------------------------------------------------
# writing


def test_write_read_round_trip_is_bit_exact(tmp_path):
    rng = np.random.default_rng(1)
    tables = {
        "traj": np.column_stack([np.linspace(0, 1, 7),
                                 rng.normal(size=(7, 3)) * 10.0 ** rng.integers(-300, 300, (7, 3))]),
        "one": [[0.1, 1e-320, -0.0]],
        "q_1.x": np.array([[1.0, 2.0]]),
    }
    p = tmp_path / "out.txt"
    td.write_modelica_text_table(p, tables, comment="generated\nby a test")
    text = p.read_text()
    assert text.startswith("#1\n# generated\n# by a test\ndouble traj(7,4)\n")
    back = td.read_modelica_text_tables(p)
    assert list(back) == list(tables)
    for name, arr in tables.items():
        np.testing.assert_array_equal(back[name], np.asarray(arr, float))
        assert np.array_equal(np.signbit(back[name]), np.signbit(np.asarray(arr, float)))


@pytest.mark.parametrize("tables", [
    {"bad name": [[1.0]]}, {"a(b)": [[1.0]]}, {"": [[1.0]]}, {"a#": [[1.0]]},
    {"a": [1.0, 2.0]}, {"a": np.zeros((0, 2))}, {"a": [[np.nan, 1.0]]},
    {"a": [[np.inf]]}, {},
])
def test_write_rejects_invalid_input(tmp_path, tables):
    p = tmp_path / "out.txt"
    with pytest.raises(ValueError):
        td.write_modelica_text_table(p, tables)
    assert not p.exists()


# ---------------------------------------------------------------------------
# CSV


@pytest.mark.parametrize("sep", [",", ";", "\t", " ", "  "])
def test_csv_delimiters_and_header(tmp_path, sep):
    lines = ['"time"{0}"y[1]"{0}"y[2]"'.format(sep),
             sep.join(["0", "1.5", "-2"]), sep.join(["1", "2e3", ".5"])]
    p = write(tmp_path, "\n".join(lines) + "\n", name="t.csv")
    np.testing.assert_array_equal(td.read_csv_table(p),
                                  [[0, 1.5, -2], [1, 2000, 0.5]])


def test_csv_explicit_options_and_comments(tmp_path):
    p = write(tmp_path, "# comment\nname;value\n0;1\n\n1;2;\n", name="t.csv")
    np.testing.assert_array_equal(
        td.read_csv_table(p, delimiter=";", skip_header=1), [[0, 1], [1, 2]])
    e = error_of(td.read_csv_table, p, delimiter=";", skip_header=0)
    assert e.line == 2 and '"name"' in str(e)


def test_csv_errors(tmp_path):
    e = error_of(td.read_csv_table, write(tmp_path, "a,b\n0,1\n1,2,3\n", name="r.csv"))
    assert e.line == 3 and "3 fields, expected 2" in str(e)
    e = error_of(td.read_csv_table, write(tmp_path, "0,1\n1,x\n", name="x.csv"))
    assert e.line == 2 and '"x"' in str(e)
    e = error_of(td.read_csv_table, write(tmp_path, "a,b\nc,d\n", name="h.csv"))
    assert "no numeric data" in str(e)
    e = error_of(td.read_csv_table, write(tmp_path, "\n# only comments\n", name="e.csv"))
    assert "empty" in str(e)
    with pytest.raises(ValueError):
        td.read_csv_table(tmp_path / "e.csv", delimiter=",,")


# ---------------------------------------------------------------------------
# MAT-file (via acausal.result.mat4)


@pytest.fixture
def mat4():
    from acausal.result import mat4
    return mat4


def test_mat_table(tmp_path, mat4):
    p = tmp_path / "tables.mat"
    tab = np.array([[0.0, 1.0], [1.0, 3.0], [2.0, -1.0]])
    mat4.write_mat4(p, [("tab1", tab), ("other", np.eye(3)),
                        ("vec", np.arange(3.0)), ("cplx", np.array([[1 + 2j]])),
                        ("txt", mat4.mat4_text(["abc"]))])
    got = td.read_mat_table(p, "tab1")
    np.testing.assert_array_equal(got, tab)
    assert got.dtype == np.float64
    e = error_of(td.read_mat_table, p, "nope")
    assert '"nope" not found' in str(e) and '"tab1"' in str(e) and '"other"' in str(e)
    assert "not a real numeric" in str(error_of(td.read_mat_table, p, "cplx"))
    assert "not a real numeric" in str(error_of(td.read_mat_table, p, "txt"))
    np.testing.assert_array_equal(td.load_table(fileName=str(p), tableName="tab1"), tab)


def test_mat_table_bad_file(tmp_path, mat4):
    p = write(tmp_path, b"not a mat file at all, just text....", name="x.mat",
              binary=True)
    e = error_of(td.read_mat_table, p, "a")
    assert isinstance(e.__cause__, mat4.Mat4Error) and "v4" in str(e)
    e = error_of(td.read_mat_table, tmp_path / "missing.mat", "a")
    assert "cannot open" in str(e)


# ---------------------------------------------------------------------------
# load_table (tableOnFile semantics)


def test_load_table_sources(tmp_path):
    np.testing.assert_array_equal(td.load_table([[0, 1], [1, 2]]), [[0, 1], [1, 2]])
    np.testing.assert_array_equal(
        td.load_table(fileName=str(DATA / "msl_tables.txt"), tableName="tab2"),
        td.read_modelica_text_table(DATA / "msl_tables.txt", "tab2"))
    # explicit tableOnFile: the other source is ignored, as in MSL
    np.testing.assert_array_equal(
        td.load_table([[9, 9]], DATA / "msl_tables.txt", "tab1", tableOnFile=True)[0], [0, 0])
    np.testing.assert_array_equal(
        td.load_table([[9, 9]], DATA / "msl_tables.txt", "tab1", tableOnFile=False), [[9, 9]])
    # "NoName" and blanks are no names (MSL isValidName)
    np.testing.assert_array_equal(td.load_table([[1, 2]], "NoName", "  "), [[1, 2]])
    csv = write(tmp_path, "t,y\n0,1\n1,2\n", name="a.csv")
    np.testing.assert_array_equal(td.load_table(fileName=csv), [[0, 1], [1, 2]])


@pytest.mark.parametrize("kwargs, message", [
    (dict(), "empty matrix"),
    (dict(table=np.zeros((0, 2))), "empty matrix"),
    (dict(table=[1.0, 2.0]), "2-D"),
    (dict(table=[[0, 1]], fileName="f.txt", tableName="a"), "tableOnFile=True or False"),
    (dict(tableName="a"), "usertab"),
    (dict(fileName="f.txt"), "no table name given"),
    (dict(tableOnFile=True), "no fileName"),
    (dict(table=[["a", "b"]]), "not a numeric matrix"),
])
def test_load_table_errors(kwargs, message):
    e = error_of(td.load_table, **kwargs)
    assert message in str(e)


# ---------------------------------------------------------------------------
# validate_time_table


def test_validate_accepts_jumps_and_returns_float_copy():
    tab = [[0, 0], [1, 0], [1, 1], [2, 1]]
    out = td.validate_time_table(tab)
    assert out.dtype == np.float64
    np.testing.assert_array_equal(out, tab)
    single = td.validate_time_table([[0.5, 1, 2]])
    assert single.shape == (1, 3)


def test_validate_decreasing_time_names_the_row():
    e = error_of(td.validate_time_table, [[0, 0], [1, 0], [0.5, 1]], "f.txt:tab")
    assert e.row == 3 and "row 3" in str(e) and "decreases" in str(e)
    assert e.path == "f.txt:tab"


def test_validate_three_equal_times():
    e = error_of(td.validate_time_table, [[0, 0], [1, 0], [1, 1], [1, 2]])
    assert e.row == 4 and "three consecutive rows" in str(e)
    # nearly equal (relative 1e-10, MSL isNearlyEqual) counts as equal
    e = error_of(td.validate_time_table, [[1, 0], [1 + 1e-13, 1], [1 + 2e-13, 2]])
    assert "three consecutive" in str(e)


@pytest.mark.parametrize("table, message", [
    (np.zeros((0, 2)), "at least one row"),
    ([[0.0], [1.0]], "two columns"),
    ([0.0, 1.0], "2-D"),
    ([[0, 1], [1, np.nan]], "row 2, column 2"),
    ([[0, 1], [np.inf, 1]], "row 2, column 1"),
])
def test_validate_errors(table, message):
    assert message in str(error_of(td.validate_time_table, table))


def test_is_nearly_equal_matches_msl():
    assert td.is_nearly_equal(1.0, 1.0 + 5e-11)
    assert not td.is_nearly_equal(1.0, 1.0 + 2e-10)
    assert td.is_nearly_equal(0.0, 5e-21)      # absolute floor EPSILON**2
    assert not td.is_nearly_equal(0.0, 2e-20)
    assert td.is_valid_name("tab1") and not td.is_valid_name("NoName")
    assert not td.is_valid_name("   ") and not td.is_valid_name(None)
