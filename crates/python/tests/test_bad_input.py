"""Every function with bad arrays: wrong shapes, dtypes, NaN, non-contiguous, empty, huge;
and bad files with the binary's messages."""

from __future__ import annotations

import math

import numpy as np
import pytest

import stewart
from conftest import Bin, poses_from_xyzrpy, reachable_xyzrpy

G = stewart.Geometry.builtin()
P7, H = poses_from_xyzrpy(reachable_xyzrpy(20, seed=1))
L = stewart.ik(G, P7, details=False).lengths

POSE_FUNCTIONS = [
    lambda p: stewart.ik(G, p).lengths,
    lambda p: stewart.jacobian(G, p),
    lambda p: stewart.conditioning(G, p)["condition_number"],
    lambda p: stewart.joint_angles(G, p)["universal_deg"],
    lambda p: stewart.phi_q(G, p)["determinant"],
]
LENGTH_FUNCTIONS = [
    lambda l: stewart.fk(G, l).pose,
    lambda l: stewart.fk(G, l, method="constraints").pose,
    lambda l: stewart.fk_all(G, l).modes,
]


@pytest.mark.parametrize("f", POSE_FUNCTIONS)
@pytest.mark.parametrize("shape", [(7,), (4, 4), (3, 6), (3, 8), (3, 4, 3), (2, 4, 4, 1), ()])
def test_pose_shapes_are_refused(f, shape) -> None:
    with pytest.raises(stewart.InputError, match=r"^poses: shape \(.*\) must be \(N, 7\)"):
        f(np.zeros(shape))


@pytest.mark.parametrize("f", LENGTH_FUNCTIONS)
@pytest.mark.parametrize("shape", [(6,), (3, 7), (3, 6, 1), ()])
def test_length_shapes_are_refused(f, shape) -> None:
    with pytest.raises(stewart.InputError, match=r"^lengths: shape .* must be \(N, 6\)"):
        f(np.full(shape, 0.6))


@pytest.mark.parametrize("f", POSE_FUNCTIONS)
def test_dtypes(f) -> None:
    want = f(P7)
    np.testing.assert_array_equal(f(P7.tolist()), want)
    np.testing.assert_allclose(f(P7.astype(np.float32)), want, rtol=1e-5, atol=1e-5)
    for bad in (P7.astype(complex), P7 > 0, P7.astype(str), P7.astype(object)):
        with pytest.raises(stewart.InputError, match=r"^poses: dtype .* is not a real number type"):
            f(bad)
    with pytest.raises(stewart.InputError, match="not an array of numbers"):
        f([[1.0, 2.0], [3.0]])


def test_integer_arrays_convert() -> None:
    ints = np.array([[0, 0, 1, 1, 0, 0, 0]], dtype=np.int32)
    np.testing.assert_array_equal(stewart.ik(G, ints).lengths, stewart.ik(G, ints.astype(float)).lengths)


@pytest.mark.parametrize("f", POSE_FUNCTIONS)
def test_non_contiguous_poses_give_the_same_answers(f) -> None:
    np.testing.assert_array_equal(f(P7[::2]), f(np.ascontiguousarray(P7[::2])))
    np.testing.assert_array_equal(f(np.asfortranarray(P7)), f(P7))
    np.testing.assert_array_equal(f(H.transpose(0, 2, 1).copy().transpose(0, 2, 1)), f(H))


@pytest.mark.parametrize("f", LENGTH_FUNCTIONS[:2])
def test_non_contiguous_lengths(f) -> None:
    np.testing.assert_array_equal(f(np.asfortranarray(L)), f(L))
    np.testing.assert_array_equal(f(L[::3]), f(L[::3].copy()))


@pytest.mark.parametrize("f", POSE_FUNCTIONS)
def test_empty_poses(f) -> None:
    assert f(np.zeros((0, 7))).shape[0] == 0
    assert f(np.zeros((0, 4, 4))).shape[0] == 0


def test_empty_lengths() -> None:
    r = stewart.fk(G, np.zeros((0, 6)))
    assert r.pose.shape == (0, 7) and r.matrix.shape == (0, 4, 4) and r.success.shape == (0,)
    a = stewart.fk_all(G, np.zeros((0, 6)))
    assert a.pose.shape == (0, 7) and a.modes.shape == (0,)
    i = stewart.ik(G, np.zeros((0, 7)))
    assert i.lengths.shape == (0, 6) and i.margins is not None and i.margins["stroke"].shape == (0,)


@pytest.mark.parametrize("f", POSE_FUNCTIONS)
@pytest.mark.parametrize(
    "col,value,message",
    [
        (2, np.nan, r"^poses: row 3: z = NaN must be a finite number$"),
        (0, np.inf, r"^poses: row 3: x = inf must be a finite number$"),
        (4, -np.inf, r"^poses: row 3: qx = -inf must be a finite number$"),
        (1, 1e300, r"^poses: row 3: y = 1e300 must be of magnitude at most 1e6$"),
        (3, 2.0, r"^poses: row 3: quaternion \[qw, qx, qy, qz\] has norm .*, not 1"),
    ],
)
def test_bad_values_name_the_row_and_column(f, col, value, message) -> None:
    p = P7.copy()
    p[3, col] = value
    with pytest.raises(stewart.InputError, match=message):
        f(p)


def test_bad_matrices() -> None:
    h = H.copy()
    h[2, 3, 0] = 0.5
    with pytest.raises(stewart.InputError, match=r"^poses: row 2: the last row .* must be \[0, 0, 0, 1\]"):
        stewart.ik(G, h)
    h = H.copy()
    h[1, :3, :3] *= 1.01
    with pytest.raises(stewart.InputError, match=r"^poses: row 1: the upper-left 3x3 block is not a rotation"):
        stewart.ik(G, h)
    h = H.copy()
    h[0, :3, 0] *= -1  # a reflection
    with pytest.raises(stewart.InputError, match="not a rotation"):
        stewart.jacobian(G, h)
    h = H.copy()
    h[5, 1, 1] = np.nan
    with pytest.raises(stewart.InputError, match=r"^poses: row 5: \[1, 1\] = NaN must be a finite number"):
        stewart.conditioning(G, h)


def test_bad_lengths_have_the_binary_messages(binary: Bin, tmp_path) -> None:
    for k, col, value in [(4, 1, 0.9), (2, 0, -0.5), (7, 5, np.nan), (0, 3, np.inf), (1, 2, 0.0)]:
        l = L.copy()
        l[k, col] = value
        np.save(tmp_path / "rows.npy", l)
        r = binary.run("fk", "--batch", tmp_path / "rows.npy")
        assert r.returncode == 2
        theirs = r.stderr.strip().split(f"rows.npy: ", 1)[1]
        for f in LENGTH_FUNCTIONS:
            with pytest.raises(stewart.InputError) as e:
                f(l)
            assert str(e.value) == f"lengths: {theirs}"


def test_huge_batches_work() -> None:
    n = 300_000
    p = np.tile(G.home, (n, 1))
    r = stewart.ik(G, p, details=False)
    assert r.lengths.shape == (n, 6) and r.within_limits.all()
    s = stewart.fk(G, r.lengths[:20_000])
    assert s.success.all() and np.abs(s.pose - G.home).max() < 1e-12


def test_bad_arguments() -> None:
    with pytest.raises(stewart.InputError, match='method = "all" must be newton or constraints'):
        stewart.fk(G, L, method="all")
    with pytest.raises(stewart.InputError, match="guess: 3 poses for 20 rows"):
        stewart.fk(G, L, guess=P7[:3])
    with pytest.raises(stewart.InputError, match=r"^guess: row 0: z = NaN"):
        stewart.fk(G, L, guess=np.array([0, 0, np.nan, 1, 0, 0, 0.0]))
    with pytest.raises(stewart.InputError, match=r"max_joint_angle_deg = 0 must be a finite number in \[0.1, 180\] deg"):
        stewart.ik(G, P7, max_joint_angle_deg=0)
    with pytest.raises(stewart.InputError, match=r"leg_radius = -1 must be a finite number in \[0, 1\] m"):
        stewart.ik(G, P7, leg_radius=-1)
    with pytest.raises(stewart.InputError, match="geometry: expected a stewart.Geometry"):
        stewart.ik(3, P7)  # type: ignore[arg-type]


def test_geometry_errors_have_the_binary_messages(binary: Bin, tmp_path) -> None:
    cases = {
        "unknown.toml": "[joints]\nbase = [[0,0,0]]\nlenght = 3\n",
        "short.toml": "[joints]\nbase = [[0.5, 0, 0]]\nplatform = [[0.5, 0, 0]]\n",
        "limits.toml": G.to_toml().replace("min_length = 0.45", "min_length = 0.95"),
        "syntax.toml": "[joints\n",
    }
    for name, text in cases.items():
        path = tmp_path / name
        path.write_text(text)
        r = binary.run("ik", "--geometry", path, "--pose", "0,0,0.6,0,0,0")
        assert r.returncode == 2, name
        want = r.stderr.strip().removeprefix("error: ")
        with pytest.raises(stewart.InputError) as e:
            stewart.Geometry.from_toml(path)
        assert str(e.value) == want
    missing = tmp_path / "missing.toml"
    r = binary.run("ik", "--geometry", missing, "--pose", "0,0,0.6,0,0,0")
    with pytest.raises(stewart.InputError) as e:
        stewart.Geometry.from_toml(missing)
    assert str(e.value) == r.stderr.strip().removeprefix("error: ")
    with pytest.raises(stewart.InputError, match=r"^base: shape \[5, 3\] must be \(6, 3\)"):
        stewart.Geometry.from_joints(np.zeros((5, 3)), np.zeros((6, 3)))
    with pytest.raises(stewart.InputError, match="give both min_length and max_length"):
        stewart.Geometry.from_joints(G.base, G.platform, 0.4)
    with pytest.raises(stewart.InputError, match=r"^geometry dict: line 3: unknown key joints.lenght in \[joints\]"):
        stewart.Geometry.from_dict({"joints": {"base": G.base, "platform": G.platform, "lenght": 1}})


@pytest.mark.parametrize(
    "out, message",
    [
        (np.empty((3, 6)), r"out: shape \(3, 6\) must be \(2, 6\)"),
        (np.empty((2, 6), dtype=np.float32), "out: dtype float32 is not a float64 numpy array"),
        ([[0.0] * 6] * 2, "out: list is not a float64 numpy array"),
        (np.empty((6, 2)).T, "out: the array must be C-contiguous and writable"),
    ],
)
def test_bad_out_arrays_are_refused(out, message) -> None:
    poses = np.array([[0.0, 0.0, 0.62, 1.0, 0.0, 0.0, 0.0]] * 2)
    with pytest.raises(stewart.InputError, match=message):
        stewart.ik(G, poses, out=out)


def test_a_read_only_out_array_is_refused() -> None:
    out = np.empty((1, 6))
    out.flags.writeable = False
    with pytest.raises(stewart.InputError, match="writable"):
        stewart.ik(G, np.array([[0.0, 0.0, 0.62, 1.0, 0.0, 0.0, 0.0]]), out=out)


@pytest.mark.parametrize(
    "keyword, flag, values",
    [
        ("leg_radius", "--leg-radius", [-1.0, 0.0, 0.03, 1.0, 1.5, 1e300, -1e-300, math.inf, math.nan]),
        ("max_joint_angle_deg", "--max-joint-angle-deg", [0.0, 0.05, 0.1, 40.0, 180.0, 181.0, 1e300, math.nan]),
        ("max_condition", "--max-condition", [0.5, 1.0, 1e3, 1e15, 1e16, math.inf, -math.inf, math.nan]),
    ],
)
def test_python_and_the_command_line_give_one_verdict(binary: Bin, keyword: str, flag: str, values: list) -> None:
    # One declared range: the same values taken, the same refused with the same words.
    for v in values:
        text = "inf" if v == math.inf else "-inf" if v == -math.inf else "NaN" if math.isnan(v) else repr(v)
        r = binary.run("ik", "--pose", "0,0,0.6,0,0,0", f"{flag}={text}")
        try:
            stewart.ik(G, P7[:1], **{keyword: v})
            python = None
        except stewart.InputError as e:
            python = str(e)
        if r.returncode == 0:
            assert python is None, (v, python)
        else:
            assert r.returncode == 2, (v, r.stderr)
            assert python is not None, (v, r.stderr)
            cli = r.stderr.strip().removeprefix("error: ")
            assert cli.startswith(f"{flag} = "), cli
            assert python == keyword + cli[len(flag):], (python, cli)
