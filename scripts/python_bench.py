"""Speed of the Python package against the Rust batch (scripts/python-bench).

* ik over 10^6 poses from Python, against `stewart bench`'s IK batch of 10^6 rows (the
  same library function, `rows::ik_batch`, called from Rust);
* fk over 10^5 rows from Python, against `stewart fk --batch` on the same rows (its
  solve_ns_per_item and wall_ns_per_item);
* a numpy-vectorized Newton FK written here, on the same rows, against stewart.fk.

Each figure is the best of `--repeat` runs. Prints one JSON document.
"""

from __future__ import annotations

import argparse
import json
import subprocess
import tempfile
import time
from pathlib import Path

import numpy as np

import stewart


def best(f, repeat):
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = f()
        times.append(time.perf_counter() - t0)
    return min(times), out


def random_poses(n, seed):
    """Random reachable poses of the built-in robot as (N, 7) rows."""
    rng = np.random.default_rng(seed)
    g = stewart.Geometry.builtin()
    out = []
    while sum(len(o) for o in out) < n:
        m = 2 * n
        t = np.column_stack([rng.uniform(-0.05, 0.05, (m, 2)), rng.uniform(0.55, 0.72, m)])
        axis = rng.normal(size=(m, 3))
        axis /= np.linalg.norm(axis, axis=1)[:, None]
        ang = np.radians(rng.uniform(0, 8, m))
        q = np.column_stack([np.cos(ang / 2), axis * np.sin(ang / 2)[:, None]])
        p = np.hstack([t, q])
        out.append(p[stewart.ik(g, p, details=False).within_limits])
    return np.vstack(out)[:n]


def rodrigues(w):
    th = np.linalg.norm(w, axis=1)[:, None, None]
    k = np.zeros((len(w), 3, 3))
    k[:, 0, 1], k[:, 0, 2], k[:, 1, 2] = -w[:, 2], w[:, 1], -w[:, 0]
    k[:, 1, 0], k[:, 2, 0], k[:, 2, 1] = w[:, 2], -w[:, 1], w[:, 0]
    safe = np.where(th > 1e-300, th, 1.0)
    a = np.where(th > 1e-12, np.sin(safe) / safe, 1.0)
    b = np.where(th > 1e-12, (1 - np.cos(safe)) / safe**2, 0.5)
    return np.eye(3) + a * k + b * (k @ k)


def numpy_newton(g, lengths, tol=1e-12, max_iter=50):
    """Newton–Raphson on the six leg equations, vectorized over the rows with numpy:
    the same equations and exact SO(3) update as stewart.fk's, all rows from home."""
    base, plat = g.base, g.platform
    n = len(lengths)
    t = np.tile(g.home[:3], (n, 1))
    r_mat = np.tile(np.eye(3), (n, 1, 1))
    active = np.ones(n, bool)
    for _ in range(max_iter):
        rb = np.einsum("nij,kj->nki", r_mat, plat)
        r = t[:, None, :] + rb - base[None]
        c = np.linalg.norm(r, axis=2)
        f = c - lengths
        active = np.abs(f).max(axis=1) > tol
        if not active.any():
            break
        u = r / c[..., None]
        jac = np.concatenate([u, np.cross(rb, u)], axis=2)
        d = np.linalg.solve(jac, -f[..., None])[..., 0]
        d[~active] = 0
        t = t + d[:, :3]
        r_mat = rodrigues(d[:, 3:]) @ r_mat
    return t, r_mat, ~active


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--stewart", required=True)
    ap.add_argument("--ik-poses", type=int, default=1_000_000)
    ap.add_argument("--fk-rows", type=int, default=100_000)
    ap.add_argument("--repeat", type=int, default=5)
    a = ap.parse_args()
    g = stewart.Geometry.builtin()
    report = {}

    # ik: the same 10^6-row batch through the library's `rows::ik_batch`, from Python
    # (into a preallocated `out`, as the Rust figure writes into its own) and from
    # `stewart bench` (its `ik_batch_ns`, 10^6 rows in memory). Both are the median of
    # five timed passes after a warm-up; the two alternate `--repeat` times, so that
    # both see the same state of the machine, and the ratio is taken per round.
    poses = random_poses(a.ik_poses, 1)
    buf = np.empty((a.ik_poses, 6))

    def median_pass(f):
        f()
        times = []
        for _ in range(5):
            t0 = time.perf_counter()
            f()
            times.append(time.perf_counter() - t0)
        return sorted(times)[2]

    rounds = []
    for _ in range(a.repeat):
        bench = json.loads(subprocess.check_output([a.stewart, "bench", "--json"]))
        t_py = median_pass(lambda: stewart.ik(g, poses, details=False, out=buf))
        rounds.append((1e9 * t_py / a.ik_poses, bench["ik_batch_ns"], bench["ik_ns"]))
    ratios = sorted(py / rust for py, rust, _ in rounds)
    report["ik_python_ns_per_pose"] = min(r[0] for r in rounds)
    report["ik_rust_batch_ns_per_pose"] = min(r[1] for r in rounds)
    report["ik_rust_bench_ns_per_pose"] = min(r[2] for r in rounds)
    report["ik_python_over_rust_rounds"] = ratios
    report["ik_python_over_rust"] = ratios[len(ratios) // 2]
    t_new, _ = best(lambda: stewart.ik(g, poses, details=False), a.repeat)
    report["ik_python_new_array_ns_per_pose"] = 1e9 * t_new / a.ik_poses
    t_ikd, _ = best(lambda: stewart.ik(g, poses[:100_000]), max(1, a.repeat // 2))
    report["ik_details_python_ns_per_pose"] = 1e9 * t_ikd / 100_000

    rows = random_poses(a.fk_rows, 2)
    lengths = stewart.ik(g, rows, details=False).lengths
    with tempfile.TemporaryDirectory() as d:
        np.save(Path(d) / "rows.npy", lengths)
        rust = []
        for _ in range(a.repeat):
            out = subprocess.run(
                [a.stewart, "fk", "--batch", f"{d}/rows.npy", "--out", f"{d}/o.npy", "--json"],
                check=True, capture_output=True, text=True,
            )
            rust.append(json.loads(out.stdout))
        want = np.load(f"{d}/o.npy")
    t_fk, sol = best(lambda: stewart.fk(g, lengths), a.repeat)
    assert sol.success.all()
    assert np.array_equal(sol.position, want[:, :3]), "fk differs from the binary"
    report["fk_python_ns_per_row"] = 1e9 * t_fk / a.fk_rows
    report["fk_rust_batch_solve_ns_per_item"] = min(r["solve_ns_per_item"] for r in rust)
    report["fk_rust_batch_wall_ns_per_item"] = min(r["wall_ns_per_item"] for r in rust)
    report["fk_rust_batch_threads"] = rust[0]["threads"]

    t_np, (t, r_mat, ok) = best(lambda: numpy_newton(g, lengths), max(1, a.repeat // 2))
    assert ok.all() and np.abs(t - sol.position).max() < 1e-9, "the numpy Newton is wrong"
    report["fk_numpy_newton_ns_per_row"] = 1e9 * t_np / a.fk_rows
    report["fk_numpy_over_stewart"] = t_np / t_fk
    report["fk_python_over_rust_wall"] = report["fk_python_ns_per_row"] / report["fk_rust_batch_wall_ns_per_item"]
    print(json.dumps(report, indent=2))


if __name__ == "__main__":
    main()
