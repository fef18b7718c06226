"""Kinematics from Python against the binary on the same inputs, round trips and a
finite-difference Jacobian."""

from __future__ import annotations

import numpy as np
import pytest

import stewart
from conftest import Bin, csv_pose, poses_from_xyzrpy, random_xyzrpy, reachable_xyzrpy

G = stewart.Geometry.builtin()


def test_ik_matches_the_binary(binary: Bin) -> None:
    rows = random_xyzrpy(6)
    rows[0] = [0.0, 0.0, 0.62, 0.0, 0.0, 0.0]
    rows[1] = [0.0, 0.0, 0.84, 0.0, 0.0, 30.0]  # past the stroke: infeasible
    p7, h = poses_from_xyzrpy(rows)
    a = stewart.ik(G, p7)
    b = stewart.ik(G, h)
    # The two layouts describe the same poses.
    np.testing.assert_allclose(a.lengths, b.lengths, rtol=0, atol=1e-14)
    for k, row in enumerate(rows):
        want = binary.json("ik", "--pose", csv_pose(row))
        np.testing.assert_allclose(a.lengths[k], want["lengths"], rtol=0, atol=1e-13)
        assert bool(a.within_limits[k]) == want["within_limits"]
        assert a.feasible is not None and bool(a.feasible[k]) == want["feasible"]
        assert a.binding_names()[k] == want["binding_limit"]
        assert a.condition_number is not None
        assert a.condition_number[k] == pytest.approx(want["condition_number"], rel=1e-12)
        assert a.universal_joint_angles_deg is not None and a.spherical_joint_angles_deg is not None
        np.testing.assert_allclose(a.universal_joint_angles_deg[k], want["universal_joint_angles_deg"], atol=1e-10)
        np.testing.assert_allclose(a.spherical_joint_angles_deg[k], want["spherical_joint_angles_deg"], atol=1e-10)
        assert a.margins is not None and set(a.margins) == set(want["margins"])
        for name, m in want["margins"].items():
            assert a.margins[name][k] == pytest.approx(m["margin"], rel=1e-9, abs=1e-12), name


def test_fk_equals_the_binary_batch_bit_for_bit(binary: Bin, tmp_path) -> None:
    rows = reachable_xyzrpy(2500, seed=11)  # three blocks of warm-started rows
    p7, _ = poses_from_xyzrpy(rows)
    lengths = stewart.ik(G, p7, details=False).lengths
    np.save(tmp_path / "rows.npy", lengths)
    for method in ("newton", "constraints"):
        out = tmp_path / f"{method}.npy"
        r = binary.run("fk", "--batch", tmp_path / "rows.npy", "--method", method, "--out", out)
        assert r.returncode == 0, r.stderr
        want = np.load(out)
        got = stewart.fk(G, lengths, method=method)
        assert got.success.all() and want[:, 12].all()
        np.testing.assert_array_equal(got.position, want[:, 0:3])
        np.testing.assert_array_equal(got.quaternion, want[:, 6:10])
        np.testing.assert_array_equal(got.residual, want[:, 10])
        np.testing.assert_array_equal(got.iterations, want[:, 11])
        # And the poses are the ones the lengths came from.
        np.testing.assert_allclose(got.pose, p7, atol=1e-9)


def test_fk_with_guesses_per_row_equals_the_binary(binary: Bin, tmp_path) -> None:
    rows = reachable_xyzrpy(50, seed=3)
    p7, h = poses_from_xyzrpy(rows)
    lengths = stewart.ik(G, p7, details=False).lengths
    guesses = rows + np.array([0.005, -0.005, 0.01, 1.0, -1.0, 2.0])
    g7, gh = poses_from_xyzrpy(guesses)
    np.save(tmp_path / "rows.npy", np.hstack([lengths, guesses]))
    r = binary.run("fk", "--batch", tmp_path / "rows.npy", "--out", tmp_path / "o.npy")
    assert r.returncode == 0, r.stderr
    want = np.load(tmp_path / "o.npy")
    got = stewart.fk(G, lengths, guess=gh)
    np.testing.assert_allclose(got.position, want[:, 0:3], atol=1e-15)
    np.testing.assert_array_equal(got.iterations, want[:, 11])
    np.testing.assert_allclose(stewart.fk(G, lengths, guess=g7).pose, got.pose, atol=1e-15)


def test_unreachable_rows_fail_visibly_as_in_the_binary(binary: Bin, tmp_path) -> None:
    ok = stewart.ik(G, G.home[None, :], details=False).lengths[0]
    bad = np.array([0.45, 0.85, 0.45, 0.85, 0.45, 0.85])  # within the stroke, unreachable
    lengths = np.array([ok, bad, ok])
    np.save(tmp_path / "rows.npy", lengths)
    r = binary.run("fk", "--batch", tmp_path / "rows.npy", "--out", tmp_path / "o.npy")
    want = np.load(tmp_path / "o.npy")
    got = stewart.fk(G, lengths)
    assert list(got.success) == [bool(s) for s in want[:, 12]] == [True, False, True]
    assert np.isnan(got.pose[1]).all() and np.isnan(got.residual[1]) and got.iterations[1] == -1
    assert [k for k, _ in got.failures] == [1]
    assert r.returncode == 0


def test_fk_all_matches_the_binary(binary: Bin) -> None:
    rows = reachable_xyzrpy(2, seed=5)
    p7, _ = poses_from_xyzrpy(rows)
    lengths = stewart.ik(G, p7, details=False).lengths
    got = stewart.fk_all(G, lengths)
    for k in range(2):
        want = binary.json("fk", "--lengths", csv_pose(lengths[k]), "--method", "all")
        mine = got.pose[got.row == k]
        assert len(mine) == len(want["solutions"]) == got.modes[k]
        theirs = np.array([s["position"] + s["quaternion"] for s in want["solutions"]])
        for p in theirs:
            assert np.abs(mine - p).max(axis=1).min() < 1e-9
        # The generating pose is among the modes.
        assert np.abs(mine - p7[k]).max(axis=1).min() < 1e-9


def test_jacobian_is_the_derivative_of_the_lengths() -> None:
    p7, h = poses_from_xyzrpy(random_xyzrpy(4, seed=2))
    j = stewart.jacobian(G, h)
    eps = 1e-7
    for k in range(4):
        for axis in range(6):
            dh = h[k].copy()
            if axis < 3:
                dh[axis, 3] += eps
            else:
                w = np.zeros(3)
                w[axis - 3] = eps
                wx = np.array([[0, -w[2], w[1]], [w[2], 0, -w[0]], [-w[1], w[0], 0]])
                u, _, vt = np.linalg.svd((np.eye(3) + wx + wx @ wx / 2) @ h[k, :3, :3])
                dh[:3, :3] = u @ vt
            l1 = stewart.ik(G, dh[None], details=False).lengths[0]
            l0 = stewart.ik(G, h[k][None], details=False).lengths[0]
            np.testing.assert_allclose((l1 - l0) / eps, j[k][:, axis], atol=1e-5)


def test_conditioning_and_phi_q() -> None:
    p7, _ = poses_from_xyzrpy(random_xyzrpy(5, seed=9))
    c = stewart.conditioning(G, p7)
    assert (c["condition_number"] >= 1).all()
    np.testing.assert_allclose(c["determinant"], np.linalg.det(stewart.jacobian(G, p7)), rtol=1e-10)
    # The scaled condition number of φ_q is the same for a copy ten times the size.
    big = stewart.Geometry.from_joints(10 * G.base, 10 * G.platform)
    q10 = p7.copy()
    q10[:, :3] *= 10
    a = stewart.phi_q(G, p7)
    b = stewart.phi_q(big, q10)
    np.testing.assert_allclose(a["scaled_condition_number"], b["scaled_condition_number"], rtol=1e-8)
    assert not np.allclose(a["condition_number"], b["condition_number"], rtol=1e-3)


def test_joint_angles_at_home_are_the_closed_form() -> None:
    a = stewart.joint_angles(G, G.home[None])
    chord = 2 * 0.5 * np.sin(np.radians(15))
    want = np.degrees(np.arctan2(chord, G.home[2]))
    np.testing.assert_allclose(a["universal_deg"], want, atol=1e-12)
    np.testing.assert_allclose(a["spherical_deg"], want, atol=1e-12)


def test_geometry_sources_agree(binary: Bin, tmp_path) -> None:
    path = tmp_path / "g.toml"
    path.write_text(G.to_toml())
    assert stewart.Geometry.from_toml(path) == G
    import pickle

    assert pickle.loads(pickle.dumps(G)) == G
    j = stewart.Geometry.from_joints(G.base.tolist(), np.asfortranarray(G.platform), 0.45, 0.85)
    assert j == G
    pose = "0.01,0.02,0.63,1,2,3"
    want = binary.json("ik", "--geometry", path, "--pose", pose)
    p7, _ = poses_from_xyzrpy([[0.01, 0.02, 0.63, 1, 2, 3]])
    np.testing.assert_allclose(stewart.ik(path, p7).lengths[0], want["lengths"], atol=1e-13)


def test_ik_writes_into_out_the_lengths_it_returns() -> None:
    p7, h = poses_from_xyzrpy(reachable_xyzrpy(3000, seed=5))  # three parallel blocks
    want = stewart.ik(G, p7, details=False)
    buf = np.full((3000, 6), np.nan)
    got = stewart.ik(G, h, details=False, out=buf)
    assert got.lengths is buf
    np.testing.assert_allclose(buf, want.lengths, rtol=0, atol=1e-14)
    np.testing.assert_array_equal(got.within_limits, want.within_limits)
    # With the details too, and reused for a second batch.
    again = stewart.ik(G, p7, out=buf)
    assert again.lengths is buf and again.feasible is not None
    np.testing.assert_array_equal(buf, want.lengths)
