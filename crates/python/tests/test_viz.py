"""stewart.viz: recordings written, then read back with rerun's own reader."""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest

import stewart

rr = pytest.importorskip("rerun")
pytest.importorskip("datafusion")
import stewart.viz as viz  # noqa: E402


def read_back(path, index="time"):
    """Every entity's rows of the recording at `path`, through rerun's local server."""
    from rerun.server import Server

    server = Server(host="127.0.0.1", datasets={"run": [str(path)]})
    try:
        ds = server.client().get_dataset("run")
        return ds.reader(index=index).to_pandas()
    finally:
        server.shutdown()


def columns_of(df, entity):
    return [c for c in df.columns if c.startswith(entity + ":")]


def last_strips(df, entity):
    """The line strips `entity` holds at the recording's last time, as one array."""
    col = [c for c in columns_of(df, entity) if "LineStrips3D:strips" in c][0]
    last = df.sort_values("time")[col].dropna().iloc[-1]
    return np.array([[np.asarray(pt, dtype=float) for pt in strip] for strip in last])


def test_climb_recording_has_the_robot_and_its_legs(tmp_path) -> None:
    r = stewart.climb("pipe")
    path = tmp_path / "climb.rrd"
    viz.save(r, str(path))
    df = read_back(path)
    for entity in ["/world/ring1", "/world/ring2", "/world/legs", "/world/ring1/rays", "/legs/l1", "/errors/centering_m"]:
        assert columns_of(df, entity), (entity, list(df.columns)[:20])
    # The leg-length series is the commanded lengths, step by step.
    col = [c for c in columns_of(df, "/legs/l3") if "Scalars:scalars" in c][0]
    got = np.concatenate([np.atleast_1d(v) for v in df[col].dropna()])
    np.testing.assert_array_equal(np.unique(got), np.unique(r.poses["c3"]))
    # The legs at the last step join the joints of both rings as the poses place them.
    strips = last_strips(df, "/world/legs")
    assert strips.shape == (6, 2, 3)
    g = r.scene["geometry"]
    t1, r1 = viz._ring_poses({k: v[-1:] for k, v in r.poses.items() if k.startswith("ring")}, "ring1")
    t2, r2 = viz._ring_poses({k: v[-1:] for k, v in r.poses.items() if k.startswith("ring")}, "ring2")
    np.testing.assert_allclose(strips[:, 0], t1[0] + g.base @ r1[0].T, atol=1e-6)
    np.testing.assert_allclose(strips[:, 1], t2[0] + g.platform @ r2[0].T, atol=1e-6)
    # Each leg's drawn length is its commanded length at that step, to the climb's accuracy.
    drawn = np.linalg.norm(strips[:, 1] - strips[:, 0], axis=1)
    np.testing.assert_allclose(drawn, [r.poses[f"c{i + 1}"][-1] for i in range(6)], atol=2e-3)


def test_suspension_recording(tmp_path) -> None:
    r = stewart.suspension(controller="pd", duration=1.0)
    path = tmp_path / "s.rrd"
    viz.save(r, str(path))
    df = read_back(path)
    for entity in ["/world/robot/cabin", "/world/robot/receiver", "/world/robot/legs", "/receiver/position_error_mm", "/cabin/offset_m", "/forces/f1"]:
        assert columns_of(df, entity), entity
    # The receivers' error in millimetres, on its own axes (the cabin's, in metres, apart).
    col = [c for c in columns_of(df, "/receiver/position_error_mm") if "scalars" in c][0]
    got = np.concatenate([np.atleast_1d(v) for v in df[col].dropna()])
    want = 1e3 * np.linalg.norm(np.stack([r.timeseries[f"platform_e{c}_m"] for c in "xyz"], -1), axis=1)
    np.testing.assert_allclose(np.unique(got), np.unique(want), rtol=0, atol=1e-9)
    col = [c for c in columns_of(df, "/receiver/spec_mm") if "scalars" in c][0]
    assert set(np.concatenate([np.atleast_1d(v) for v in df[col].dropna()])) == {4.0}
    # The twelve cables, each ending at its anchor, drawn from the cabin's design position.
    view = r.view()
    strips = last_strips(df, "/world/cables")
    assert strips.shape == (12, 24, 3)
    ends = last_strips(df, "/world/robot/legs")
    drawn = np.linalg.norm(ends[:, 1] - ends[:, 0], axis=1)
    np.testing.assert_allclose(drawn, [r.timeseries[f"l{i + 1}_m"][-1] for i in range(6)], atol=1e-5)
    np.testing.assert_allclose(strips[:, -1], view["anchors"] - view["origin"], rtol=1e-6, atol=1e-3)
    np.testing.assert_allclose(strips, view["cables"][-1] - view["origin"], rtol=1e-6, atol=1e-3)


def test_the_view_places_the_legs_at_their_recorded_lengths() -> None:
    r = stewart.suspension(controller="fused", duration=2.0)
    v = r.view(points=12)
    n = len(r.timeseries["time_s"])
    assert v["ring1_joints"].shape == (n, 6, 3) and v["cables"].shape == (n, 12, 12, 3)
    drawn = np.linalg.norm(v["ring2_joints"] - v["ring1_joints"], axis=2)
    want = np.column_stack([r.timeseries[f"l{i + 1}_m"] for i in range(6)])
    np.testing.assert_allclose(drawn, want, rtol=0, atol=1e-9)
    # Every cable starts at the cabin and ends at its anchor; the suspension cables sag.
    np.testing.assert_allclose(v["cables"][:, :, -1], np.broadcast_to(v["anchors"], (n, 12, 3)), atol=1e-6)
    sag = [
        0.5 * (c[0, 2] + c[-1, 2]) - c[len(c) // 2, 2]
        for c, k in zip(v["cables"][0], v["cable_kinds"])
        if k == "suspension"
    ]
    assert len(sag) == 8 and min(sag) > 0.1, sag


def test_python_m_stewart_viz_reads_the_binary_files(binary, tmp_path) -> None:
    out = tmp_path / "run"
    r = binary.run("climb", "--scenario", "pipe", "--out", out)
    assert r.returncode == 0, r.stderr
    p = subprocess.run([sys.executable, "-m", "stewart.viz", str(out)], capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    df = read_back(out / "run.rrd")
    assert columns_of(df, "/world/legs") and columns_of(df, "/world/ring2/rays")
    assert columns_of(df, "/legs/l6")
    s_out = tmp_path / "suspension"
    r = binary.run("suspension", "--duration", "1", "--out", s_out)
    assert r.returncode == 0, r.stderr
    p = subprocess.run([sys.executable, "-m", "stewart.viz", str(s_out)], capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    df = read_back(s_out / "run.rrd")
    assert columns_of(df, "/world/cables") and columns_of(df, "/world/robot/receiver")
    p = subprocess.run([sys.executable, "-m", "stewart.viz", str(tmp_path / "nothing")], capture_output=True, text=True)
    assert p.returncode == 2 and p.stderr.startswith("error: ")


def test_a_tracked_run_is_drawn_on_its_path() -> None:
    r = stewart.suspension("fast-feed-tracking", duration=20.0)
    assert r.summary["tracking"]["target_distance_m"] > 0.03
    v = r.view(points=6)
    drawn = np.linalg.norm(v["ring2_joints"] - v["ring1_joints"], axis=2)
    want = np.column_stack([r.timeseries[f"l{i + 1}_m"] for i in range(6)])
    np.testing.assert_allclose(drawn, want, rtol=0, atol=1e-9)
    n = len(r.timeseries["time_s"])
    np.testing.assert_allclose(v["cables"][:, :, -1], np.broadcast_to(v["anchors"], (n, 12, 3)), atol=1e-6)


def test_a_long_run_draws_its_scene_at_most_max_scene_frames_times(tmp_path, monkeypatch) -> None:
    r = stewart.suspension(controller="pd", duration=1.0)
    n = len(r.timeseries["time_s"])
    monkeypatch.setattr(viz, "MAX_SCENE_FRAMES", 5)
    path = tmp_path / "s.rrd"
    viz.save(r, str(path))
    df = read_back(path)
    legs = [c for c in columns_of(df, "/world/robot/legs") if "strips" in c.lower()][0]
    frames = int(df[legs].notna().sum())
    assert 1 <= frames <= 5 < n, (frames, n)
    # The time series keep every row.
    col = [c for c in columns_of(df, "/legs/l1") if "scalars" in c][0]
    assert int(df[col].notna().sum()) == n
