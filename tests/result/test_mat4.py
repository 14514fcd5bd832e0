"""MAT v4 reader/writer: round trips, cross-checks with scipy.io, error messages."""

import struct

import numpy as np
import pytest
import scipy.io

from acausal.result import Mat4Error, read_mat4, write_mat4
from acausal.result.mat4 import mat4_strings, mat4_text


def test_round_trip_keeps_types_shapes_and_bits(tmp_path):
    rng = np.random.default_rng(1)
    a = rng.standard_normal((7, 3)) * 10.0 ** rng.integers(-300, 300, (7, 3))
    a[0, 0], a[1, 0], a[2, 0] = -0.0, np.inf, 5e-324
    items = [("a", a),
             ("single", np.float32([[1.5, -2.25], [3e38, 1e-45]])),
             ("ints", np.int32([[2**31 - 1, -2**31, 0]])),
             ("vec", np.arange(4.0)),
             ("scalar", 2.5),
             ("empty", np.zeros((0, 3))),
             ("text", ["Atrajectory", "1.1", "", "binTrans"])]
    path = tmp_path / "x.mat"
    write_mat4(path, items)
    m = read_mat4(path)
    assert list(m) == [n for n, _ in items]
    assert m["a"].dtype == np.float64 and m["a"].shape == (7, 3)
    assert m["a"].tobytes() == a.tobytes()          # every bit, including -0.0
    assert np.array_equal(m["single"], np.float32([[1.5, -2.25], [3e38, 1e-45]]).astype(float))
    assert m["ints"].tolist() == [[2**31 - 1, -2**31, 0]]
    assert m["vec"].shape == (1, 4)                 # 1-D -> row vector
    assert m["scalar"].shape == (1, 1) and m["scalar"][0, 0] == 2.5
    assert m["empty"].shape == (0, 3)
    assert m["text"].dtype == np.dtype("<U1") and m["text"].shape == (4, 11)
    assert mat4_strings(m["text"]) == ["Atrajectory", "1.1", "", "binTrans"]


def test_stored_type_codes_and_layout(tmp_path):
    path = tmp_path / "x.mat"
    write_mat4(path, [("m", np.array([[1.0, 2.0, 3.0], [4.0, 5.0, 6.0]])),
                      ("i", np.int32([[7]])), ("s", np.float32([[1]])), ("t", ["ab"])])
    raw = path.read_bytes()
    # header of 'm': type 0000, 2 rows, 3 cols, real, name length 2
    assert struct.unpack("<5i", raw[:20]) == (0, 2, 3, 0, 2)
    assert raw[20:22] == b"m\0"
    assert np.frombuffer(raw[22:22 + 48], "<f8").tolist() == [1, 4, 2, 5, 3, 6]  # column-major
    pos = 22 + 48
    assert struct.unpack("<5i", raw[pos:pos + 20]) == (20, 1, 1, 0, 2)   # P=2 int32
    pos += 22 + 4
    assert struct.unpack("<5i", raw[pos:pos + 20]) == (10, 1, 1, 0, 2)   # P=1 float32
    pos += 22 + 4
    assert struct.unpack("<5i", raw[pos:pos + 20]) == (51, 1, 2, 0, 2)   # P=5 T=1 text
    assert raw[pos + 22:] == b"ab"


def test_scipy_reads_what_we_write(tmp_path):
    a = np.random.default_rng(2).standard_normal((5, 4))
    path = tmp_path / "x.mat"
    write_mat4(path, [("a", a), ("i", np.int32([[1, 2], [3, 4]])), ("names", ["time", "x.y"]),
                      ("z", np.array([[1 + 2j, -3j]]))])
    m = scipy.io.loadmat(str(path))
    assert m["a"].tobytes() == a.tobytes()
    assert m["i"].dtype == np.int32 and m["i"].tolist() == [[1, 2], [3, 4]]
    assert [s.rstrip("\0") for s in m["names"]] == ["time", "x.y"]
    assert m["z"].tolist() == [[1 + 2j, -3j]]


def test_we_read_what_scipy_writes(tmp_path):
    a = np.random.default_rng(3).standard_normal((6, 2))
    path = tmp_path / "s.mat"
    scipy.io.savemat(str(path), {"tab": a, "f": np.float32([[0.1, 0.2]]),
                                 "k": np.int32([[5, -6]]), "u": np.uint8([[250]]),
                                 "h": np.int16([[-7]]), "w": np.uint16([[65535]]),
                                 "txt": np.array(["abc", "de "])}, format="4")
    m = read_mat4(path)
    assert m["tab"].tobytes() == a.tobytes()
    assert m["f"].tolist() == np.float32([[0.1, 0.2]]).astype(float).tolist()
    assert m["k"].tolist() == [[5, -6]] and m["u"].tolist() == [[250]]
    assert m["h"].tolist() == [[-7]] and m["w"].tolist() == [[65535]]
    assert mat4_strings(m["txt"]) == ["abc", "de"]
    assert list(read_mat4(path, names=["tab"])) == ["tab"]


def test_big_endian_file(tmp_path):
    # hand-built: type 1000 (big-endian double), 2x1 matrix 'b'
    raw = struct.pack(">5i", 1000, 2, 1, 0, 2) + b"b\0" + struct.pack(">2d", 1.25, -3.5)
    path = tmp_path / "be.mat"
    path.write_bytes(raw)
    assert read_mat4(path)["b"].tolist() == [[1.25], [-3.5]]


def test_text_helpers_utf8_and_columns():
    names = ["time", "Ω.x", "a[1,2]"]
    m = mat4_text(names)
    assert m.shape == (3, 6) and m.dtype == np.dtype("<U1")
    assert mat4_strings(m) == names
    assert mat4_strings(np.ascontiguousarray(m.T).T) == names
    assert mat4_strings(np.array([[104, 105, 32, 0]])) == ["hi"]     # numeric codes
    assert mat4_strings(np.zeros((2, 0))) == ["", ""]


def test_text_matrix_transposed_as_in_result_files(tmp_path):
    path = tmp_path / "n.mat"
    write_mat4(path, [("name", mat4_text(["time", "body.w"]).T)])
    stored = read_mat4(path)["name"]
    assert stored.shape == (6, 2)
    assert mat4_strings(stored.T) == ["time", "body.w"]


def _matrix(mtype, rows, cols, name=b"x\0", payload=b""):
    return struct.pack("<5i", mtype, rows, cols, 0, len(name)) + name + payload


@pytest.mark.parametrize("raw, words", [
    (b"", ["empty file"]),
    (_matrix(0, 2, 2, payload=b"\0" * 16)[:10], ["truncated matrix header at byte 0"]),
    (_matrix(0, 2, 2, payload=b"\0" * 24), ["'x'", "byte 0", "truncated", "needs 32"]),
    (_matrix(0, 1, 1, payload=b"\0" * 8) + _matrix(70, 1, 1, b"y\0", b"\0" * 8),
     ["byte 30", "unknown type code 0070"]),
    (_matrix(2, 1, 1, payload=b"\0" * 24), ["'x'", "sparse"]),
    (_matrix(2000, 1, 1, payload=b"\0" * 8), ["VAX/Cray"]),
    (b"MATLAB 5.0 MAT-file, Platform: x" + b"\0" * 100, ["MATLAB v5/v7", "-v4"]),
    (_matrix(0, -1, 1), ["invalid header", "mrows=-1"]),
    (struct.pack("<5i", 0, 1, 1, 0, 40) + b"x\0", ["truncated matrix name"]),
])
def test_malformed_files_name_file_matrix_and_offset(tmp_path, raw, words):
    path = tmp_path / "bad.mat"
    path.write_bytes(raw)
    with pytest.raises(Mat4Error) as err:
        read_mat4(path)
    msg = str(err.value)
    assert str(path) in msg
    for w in words:
        assert w in msg
    assert isinstance(err.value, ValueError)


def test_write_rejects_what_v4_cannot_hold(tmp_path):
    path = tmp_path / "w.mat"
    with pytest.raises(Mat4Error, match="3 dimensions"):
        write_mat4(path, [("a", np.zeros((2, 2, 2)))])
    with pytest.raises(Mat4Error, match="invalid matrix name"):
        write_mat4(path, [("", np.zeros(1))])
    with pytest.raises(Mat4Error, match="exactly"):
        write_mat4(path, [("a", np.array([2**60], dtype=np.int64))])
    with pytest.raises(Mat4Error, match="one character per"):
        write_mat4(path, [("a", np.array([["ab"]]))])
    with pytest.raises(Mat4Error, match="dtype object"):
        write_mat4(path, [("a", np.array([None, 1], dtype=object))])
    assert not path.exists()            # nothing half-written
    assert list(tmp_path.iterdir()) == []


def test_write_converts_other_numeric_types(tmp_path):
    path = tmp_path / "w.mat"
    write_mat4(path, [("i64", np.array([[3, -4]], dtype=np.int64)),
                      ("b", np.array([[True, False]]))])
    raw = path.read_bytes()
    assert struct.unpack("<i", raw[:4])[0] == 0        # int64 -> float64
    m = read_mat4(path)
    assert m["i64"].tolist() == [[3, -4]] and m["b"].tolist() == [[1, 0]]
