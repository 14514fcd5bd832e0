"""Result container, CSV and MAT files: access, filters, bit-exact round trips,
the binTrans layout cross-checked with scipy.io.loadmat, error messages."""

import importlib

import numpy as np
import pytest
import scipy.io

from acausal.result import Result, ResultFileError, read_mat4, write_mat4
from acausal.result.mat4 import mat4_text

from shared_data import shared_path  # noqa: E402


def _event_result():
    """Four rows with an event at t=0.5 (written twice), a negated alias, a parameter."""
    t = np.array([0.0, 0.5, 0.5, 1.0])
    data = np.array([[1.0, 2.0, -1.0],
                     [2.0, 3.0, -2.0],
                     [5.0, 6.0, -5.0],
                     [7.0, 8.0, -7.0]])
    return Result(t, ["a.x", "a.y", "b"], data, units={"a.x": "m", "k": "N/m"},
                  descriptions={"a.x": "Position", "k": "Spring constant"},
                  parameters={"k": 3.0}, model_name="M")


def _awkward_result(n=257, seed=0):
    """Values spanning the float range, negative zero, huge/tiny numbers, NaN and inf,
    repeated time stamps, aliases, and names that need quoting."""
    rng = np.random.default_rng(seed)
    t = np.sort(rng.uniform(0, 3, n))
    t[10] = t[11]
    t[-2] = t[-1]
    a = rng.standard_normal(n) * 10.0 ** rng.integers(-300, 300, n)
    a[0] = -0.0
    a[1] = 5e-324
    a[2] = 1.7976931348623157e308
    b = rng.standard_normal(n) / 3
    c = b.copy()
    c[5] = np.nan
    c[6] = np.inf
    data = np.column_stack([a, b, -b, b, c, np.zeros(n), -np.zeros(n), 0.1 * np.arange(n)])
    names = ["body.frame_a.r_0[1]", "J.w", "J.neg", "J.copy", "x.with_nan",
             "T[1,2]", "minus_zero", 'quoted"name']
    return Result(t, names, data, parameters={"p.c": 1e4, "p.tiny": 2.5e-310, "p.neg": -0.0})


# ---------------------------------------------------------------------- access

def test_getitem_time_parameters_and_contains():
    r = _event_result()
    assert r["time"].tolist() == [0, 0.5, 0.5, 1]
    assert r["a.y"].tolist() == [2, 3, 6, 8]
    assert r["k"].tolist() == [3.0] * 4
    assert r.names == ["a.x", "a.y", "b"] and r.parameters == {"k": 3.0}
    assert "a.x" in r and "time" in r and "k" in r and "a.z" not in r
    assert len(r) == 4
    with pytest.raises(ValueError):
        r["a.x"][0] = 9.0                         # read-only view


def test_unknown_name_lists_close_matches():
    r = _event_result()
    with pytest.raises(KeyError) as err:
        r["a.z"]
    msg = str(err.value)
    assert "unknown variable 'a.z'" in msg and "a.x" in msg and "a.y" in msg
    with pytest.raises(KeyError, match="close matches: k"):
        r["K"]


def test_value_interpolates_and_takes_post_event_value():
    r = _event_result()
    assert r.value("a.x", 0.25) == 1.5
    assert r.value("a.x", 0.5) == 5.0             # right limit at the event
    assert r.value("a.x", 0.75) == 6.0
    assert r.value("a.x", 1.0) == 7.0
    assert r.value("a.x", 0.0) == 1.0
    assert r.value("k", 0.3) == 3.0
    assert r.value("a.y", [0.0, 0.25, 0.5, 1.0]).tolist() == [2.0, 2.5, 6.0, 8.0]
    with pytest.raises(ValueError, match="outside"):
        r.value("a.x", 1.5)


def test_constructor_validation():
    t = np.array([0.0, 1.0])
    with pytest.raises(ValueError, match="non-decreasing"):
        Result(np.array([0.0, 1.0, 0.5]), ["x"], np.zeros((3, 1)))
    with pytest.raises(ValueError, match="finite"):
        Result(np.array([0.0, np.nan]), ["x"], np.zeros((2, 1)))
    with pytest.raises(ValueError, match="shape"):
        Result(t, ["x", "y"], np.zeros((2, 1)))
    with pytest.raises(ValueError, match="twice"):
        Result(t, ["x", "x"], np.zeros((2, 2)))
    with pytest.raises(ValueError, match="reserved"):
        Result(t, ["time"], np.zeros((2, 1)))
    with pytest.raises(ValueError, match="also a trajectory"):
        Result(t, ["x"], np.zeros((2, 1)), parameters={"x": 1})
    with pytest.raises(ValueError, match="status"):
        Result(t, ["x"], np.zeros((2, 1)), status="crashed")
    with pytest.raises(ValueError, match="unknown variable"):
        Result(t, ["x"], np.zeros((2, 1)), units={"y": "m"})
    failed = Result(t, ["x"], np.zeros((2, 1)), status="failed", message="IDAS: too much work",
                    events=[(0.5, "x > 1")])
    assert failed.status == "failed" and failed.events == [(0.5, "x > 1")]


def test_filter_regex_union_and_errors():
    r = _event_result()
    f = r.filter(r"^a\.")
    assert f.names == ["a.x", "a.y"] and f.parameters == {}
    assert f["a.y"].tolist() == r["a.y"].tolist() and f["time"].tolist() == r["time"].tolist()
    assert f.units == {"a.x": "m"} and f.model_name == "M"
    g = r.filter([r"y$", r"^k$", r"^b"])
    assert g.names == ["a.y", "b"] and g.parameters == {"k": 3.0}
    assert r.filter("nothing").names == []
    with pytest.raises(ValueError, match=r"invalid variable filter regex '\(a'"):
        r.filter(["x", "(a"])


# ---------------------------------------------------------------------- CSV

def test_csv_layout_matches_msl_reference_files(tmp_path):
    path = tmp_path / "r.csv"
    _event_result().to_csv(path)
    assert path.read_text() == ('"time","a.x","a.y","b"\n'
                                "0.0,1.0,2.0,-1.0\n0.5,2.0,3.0,-2.0\n"
                                "0.5,5.0,6.0,-5.0\n1.0,7.0,8.0,-7.0\n")


def test_csv_round_trip_is_bit_exact(tmp_path):
    r = _awkward_result()
    path = tmp_path / "r.csv"
    r.to_csv(path)
    q = Result.from_csv(path)
    assert q.names == r.names
    assert q.time.tobytes() == r.time.tobytes()
    assert q.data.tobytes() == r.data.tobytes()  # every bit, NaN and -0.0 included


def test_csv_blocks_do_not_change_the_text(tmp_path, monkeypatch):
    module = importlib.import_module("acausal.result.result")
    r = _awkward_result(n=50)
    r.to_csv(tmp_path / "one.csv")
    monkeypatch.setattr(module, "_CSV_BLOCK_VALUES", 7)      # one row per block
    r.to_csv(tmp_path / "many.csv")
    assert (tmp_path / "one.csv").read_bytes() == (tmp_path / "many.csv").read_bytes()


def test_csv_with_filter_and_write_dispatch(tmp_path):
    r = _event_result()
    r.write(tmp_path / "f.csv", filter=["y$"])
    q = Result.read(tmp_path / "f.csv")
    assert q.names == ["a.y"] and q["a.y"].tolist() == [2, 3, 6, 8]
    with pytest.raises(ValueError, match="unknown result file type '.txt'"):
        r.write(tmp_path / "f.txt")


@pytest.mark.parametrize("text", [
    'time,x,y[1,2]\n0,1,2\n1,3,4\n',
    '"time";"x";"y[1,2]"\n0;1;2\n1;3;4\n',
    'time\tx\ty[1,2]\r\n0\t1\t2\r\n1\t3\t4\r\n',
    '"time","x","y[1,2]",\n0,1,2,\n\n1,3,4,\n',            # trailing separators, blank line
    '\ufeff"time" , "x" , "y[1,2]"\n0, 1, 2\n1, 3, 4\n',   # BOM, blanks around fields
    '"x","time","y[1,2]"\n1,0,2\n3,1,4\n',                 # time not first
])
def test_csv_reader_accepts_common_variants(tmp_path, text):
    path = tmp_path / "v.csv"
    path.write_text(text, encoding="utf-8")
    q = Result.from_csv(path)
    assert q.names == ["x", "y[1,2]"]
    assert q["time"].tolist() == [0, 1] and q["x"].tolist() == [1, 3]
    assert q["y[1,2]"].tolist() == [2, 4]


def test_csv_header_only_is_an_empty_result(tmp_path):
    path = tmp_path / "e.csv"
    path.write_text('"time","x"\n')
    q = Result.from_csv(path)
    assert len(q) == 0 and q.names == ["x"]


@pytest.mark.parametrize("text, words", [
    ('"time","x"\n0,1\n1,abc\n', ["line 3", "column 2", "'x'", "'abc'"]),
    ('"time","x"\n0,1\n1,2,3\n', ["line 3", "3 values", "2 columns"]),
    ('"time","x"\n0,1\n2,1\n1,1\n', ["line 4", "smaller than", "line 3"]),
    ('"time","x"\n0,1\nnan,1\n', ["line 3", "time is 'nan'"]),
    ('\n0,1\n', ["line 1", "empty header"]),
    ('"time","x","x"\n0,1,1\n', ["line 1", "column 3", "twice"]),
    ('"time",,"x"\n0,1,1\n', ["line 1", "column 2", "empty variable name"]),
])
def test_csv_errors_name_file_line_and_column(tmp_path, text, words):
    path = tmp_path / "bad.csv"
    path.write_text(text)
    with pytest.raises(ResultFileError) as err:
        Result.from_csv(path)
    msg = str(err.value)
    assert str(path) in msg
    for w in words:
        assert w in msg


def test_reads_msl_reference_csv_exactly(tmp_path):
    FIRST_CSV = shared_path("reference", "msl", "First", "reference.csv")
    r = Result.from_csv(FIRST_CSV)
    assert r.names == ["damper.phi_rel", "damper.w_rel", "inertia3.phi", "inertia3.w"]
    assert len(r) == 2002 and r["time"][-1] == r["time"][-2] == 1.0
    # second data line, as written by Dymola with 17 significant digits
    assert r["damper.w_rel"][1] == -3.2719416883949524e-05
    assert r["time"][1] == 0.00050000000000000001
    r.to_csv(tmp_path / "again.csv")
    q = Result.from_csv(tmp_path / "again.csv")
    assert q.data.tobytes() == r.data.tobytes() and q.time.tobytes() == r.time.tobytes()


# ---------------------------------------------------------------------- MAT

def test_mat_round_trip_is_bit_exact_with_units_and_parameters(tmp_path):
    r = _awkward_result()
    path = tmp_path / "r.mat"
    r.to_mat(path)
    q = Result.from_mat(path)
    assert q.names == r.names
    assert q.time.tobytes() == r.time.tobytes()
    assert q.data.tobytes() == r.data.tobytes()
    assert {k: np.float64(v).tobytes() for k, v in q.parameters.items()} == \
        {k: np.float64(v).tobytes() for k, v in r.parameters.items()}
    e = _event_result()
    e.to_mat(path)
    q = Result.from_mat(path)
    assert q.units == {"time": "s", "a.x": "m", "k": "N/m"}
    assert q.descriptions == {"time": "Simulation time", "a.x": "Position",
                              "k": "Spring constant"}
    assert q.data.tobytes() == e.data.tobytes() and q.parameters == {"k": 3.0}


def test_mat_layout_read_by_scipy(tmp_path):
    """scipy.io.loadmat is an independent MAT v4 reader: check the binTrans layout."""
    r = _event_result()
    path = tmp_path / "r.mat"
    r.to_mat(path)
    m = scipy.io.loadmat(str(path), chars_as_strings=False)

    def columns(chars):                      # binTrans: one string per column
        return ["".join(col).rstrip("\0 ") for col in chars.T]

    assert ["".join(row).rstrip("\0") for row in m["Aclass"]] == \
        ["Atrajectory", "1.1", "", "binTrans"]
    assert columns(m["name"]) == ["time", "a.x", "a.y", "b", "k"]
    assert columns(m["description"]) == ["Simulation time [s]", "Position [m]", "", "",
                                         "Spring constant [N/m]"]
    assert m["dataInfo"].dtype == np.int32
    # time; a.x, a.y in data_2 rows 2, 3; b = -a.x stored once; k in data_1 row 2
    assert m["dataInfo"].tolist() == [[0, 2, 2, 2, 1],
                                      [1, 2, 3, -2, 2],
                                      [0, 0, 0, 0, 0],
                                      [-1, -1, -1, -1, 0]]
    assert m["data_1"].tolist() == [[0.0, 1.0], [3.0, 3.0]]
    assert m["data_2"].tolist() == [[0.0, 0.5, 0.5, 1.0],
                                    [1.0, 2.0, 5.0, 7.0],
                                    [2.0, 3.0, 6.0, 8.0]]
    assert list(m)[-6:] == ["Aclass", "name", "description", "dataInfo", "data_1", "data_2"]


def test_mat_aliases_resolve_for_a_generic_reader(tmp_path):
    """Resolve every variable through dataInfo with scipy, as DyMat/ModelicaRes do."""
    r = _awkward_result()
    path = tmp_path / "r.mat"
    r.to_mat(path)
    m = scipy.io.loadmat(str(path), chars_as_strings=False)
    names = ["".join(col).rstrip("\0") for col in m["name"].T]
    info = m["dataInfo"]
    assert m["data_2"].shape[0] == 1 + 5       # J.neg, J.copy, minus_zero stored as aliases
    for i, nm in enumerate(names):
        which, col = info[0, i], info[1, i]
        matrix = m["data_2"] if which in (0, 2) else m["data_1"]
        values = np.sign(col) * matrix[abs(col) - 1]
        expect = r[nm] if which != 1 else np.full(2, r.parameters[nm])
        np.testing.assert_array_equal(values, expect)


def test_mat_filter_and_dispatch(tmp_path):
    r = _event_result()
    r.write(tmp_path / "f.mat", filter=[r"\.y$", "^k$"])
    q = Result.read(tmp_path / "f.mat")
    assert q.names == ["a.y"] and q.parameters == {"k": 3.0}


def test_mat_large_result_round_trip(tmp_path):
    rng = np.random.default_rng(5)
    data = rng.standard_normal((2000, 3000))
    data[:, 1::3] = -data[:, ::3][:, :1000]            # a third are negated aliases
    r = Result(np.linspace(0, 1, 2000), [f"v{i}" for i in range(3000)], data)
    r.to_mat(tmp_path / "big.mat")
    assert read_mat4(tmp_path / "big.mat", names=["data_2"])["data_2"].shape == (2001, 2000)
    q = Result.from_mat(tmp_path / "big.mat")
    assert q.data.tobytes() == data.tobytes()


def _write_result_matrices(path, trans, names, descriptions, info, data_1, data_2):
    """A Dymola-style file built by hand (binTrans or binNormal orientation)."""
    def orient(a):
        return a if trans else a.T
    write_mat4(path, [
        ("Aclass", ["Atrajectory", "1.1", "", "binTrans" if trans else "binNormal"]),
        ("name", orient(mat4_text(names).T)),
        ("description", orient(mat4_text(descriptions).T)),
        ("dataInfo", orient(np.array(info, dtype=np.int32))),
        ("data_1", orient(np.array(data_1, dtype=float))),
        ("data_2", orient(np.array(data_2, dtype=float))),
    ])


@pytest.mark.parametrize("trans", [True, False])
def test_reads_dymola_style_files_both_orientations(tmp_path, trans):
    path = tmp_path / "d.mat"
    _write_result_matrices(
        path, trans,
        ["Time", "J.phi", "J.w", "J.J", "flange.tau"],
        ["Time in [s]", "Absolute rotation angle [rad|deg]", "Absolute angular velocity",
         "Moment of inertia [kg.m2]", "Cut torque [N.m]"],
        [[0, 2, 2, 1, 2], [1, 2, 3, 2, -3], [0, 0, 0, 0, 0], [-1, -1, -1, 0, -1]],
        [[0.0, 2.0], [0.5, 0.5]],
        [[0.0, 1.0, 2.0], [0.1, 0.2, 0.3], [1.0, -1.0, 4.0]])
    q = Result.from_mat(path)
    assert q.names == ["J.phi", "J.w", "flange.tau"]
    assert q["time"].tolist() == [0.0, 1.0, 2.0]
    assert q["J.phi"].tolist() == [0.1, 0.2, 0.3]
    assert q["flange.tau"].tolist() == [-1.0, 1.0, -4.0]
    assert q.parameters == {"J.J": 0.5}
    assert q.units == {"time": "s", "J.phi": "rad", "J.J": "kg.m2", "flange.tau": "N.m"}
    assert q.descriptions["time"] == "Time in"
    assert q.descriptions["J.w"] == "Absolute angular velocity"


def test_reads_version_1_0(tmp_path):
    path = tmp_path / "v10.mat"
    write_mat4(path, [("Aclass", ["Atrajectory", "1.0", "", "binNormal"]),
                      ("names", ["time", "x"]),
                      ("data", np.array([[0.0, 1.0], [1.0, 3.0]]))])
    q = Result.from_mat(path)
    assert q.names == ["x"] and q["x"].tolist() == [1.0, 3.0]


@pytest.mark.parametrize("items, words", [
    ([("x", np.zeros((1, 1)))], ["matrix 'Aclass' is missing"]),
    ([("Aclass", ["AlinearSystem", "1.1", "", "binTrans"])], ["not 'Atrajectory'"]),
    ([("Aclass", ["Atrajectory", "2.0", "", "binTrans"])], ["version '2.0'"]),
    ([("Aclass", ["Atrajectory", "1.1", "", "binWeird"])], ["orientation 'binWeird'"]),
])
def test_mat_errors(tmp_path, items, words):
    path = tmp_path / "bad.mat"
    write_mat4(path, items)
    with pytest.raises(ResultFileError) as err:
        Result.from_mat(path)
    for w in [str(path)] + words:
        assert w in str(err.value)


def test_mat_error_for_column_out_of_range(tmp_path):
    path = tmp_path / "bad.mat"
    _write_result_matrices(path, True, ["time", "x"], ["", ""],
                           [[0, 2], [1, 5], [0, 0], [-1, -1]], [[0.0, 1.0]],
                           [[0.0, 1.0], [2.0, 3.0]])
    with pytest.raises(ResultFileError, match="'x' refers to column 5 of data_2, which has 2"):
        Result.from_mat(path)


def test_dymat_reads_our_files(tmp_path):
    """DyMat (an independent Dymola/OpenModelica result reader) resolves every
    variable, alias and parameter of our MAT files; skipped when not installed."""
    dymat = pytest.importorskip("DyMat")
    r = _awkward_result()
    r.to_mat(tmp_path / "r.mat")
    d = dymat.DyMatFile(str(tmp_path / "r.mat"))
    assert sorted(d.names()) == sorted(r.names + list(r.parameters))
    for nm in r.names:
        np.testing.assert_array_equal(d.data(nm), r[nm])
        np.testing.assert_array_equal(d.abscissa(nm, valuesOnly=True), r.time)
    for nm, value in r.parameters.items():
        assert d.data(nm).tolist() == [value, value]
