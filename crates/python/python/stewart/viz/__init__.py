"""A 3D view of a run with rerun (``pip install stewart[viz]``).

:func:`log_climb` draws a climb on a ``time`` timeline: the structure (its axis and
circles of its surface), both rings (their joint hexagons and openings, the clamped one in
red), the six legs, the three ultrasonic rays of each ring, and the commanded leg lengths
and the centring error as time series. :func:`log_suspension` draws the cabin (ring 1)
moved by the wind, the six legs, the receiver platform (ring 2) with its position and
orientation errors, and the twelve cables as the elastic catenaries they hang in between
the cabin and their anchors (:meth:`stewart.SuspensionResult.view`), with the leg
lengths, the leg forces (tension positive) and the smallest cable tension as time series,
the receivers' errors in millimetres and degrees against the specification (4 mm, 0.1°)
and the cabin's motion in metres and degrees, each on axes of its own. The scene of a long
run is drawn at most 1500 times (every row of the time series is kept), so that a 600 s
recording opens in seconds. Each leg has one colour everywhere. Both log to the current
rerun recording, or to ``recording``; :func:`save` writes one to an ``.rrd`` file.

``python -m stewart.viz DIR`` does the same from the files of a ``stewart climb --out
DIR`` or ``stewart suspension --out DIR`` run, saving ``DIR/run.rrd`` (``--out``) or
opening the viewer (``--serve``).
"""

from __future__ import annotations

from typing import Any, Dict, List

import numpy as np

from .._arrays import F64
from .._simulations import ClimbResult, SuspensionResult

__all__ = ["log_climb", "log_suspension", "save", "blueprint", "climb_recording", "suspension_recording"]

RED = [230, 60, 50]
BLUE = [60, 120, 230]
GREY = [150, 150, 150]
ORANGE = [240, 160, 40]
# One colour per leg, the same in the 3D view, the time series and the SVG plots
# (the binary's `plot::PALETTE`).
LEG_COLORS = [[31, 119, 180], [255, 127, 14], [44, 160, 44], [214, 39, 40], [148, 103, 189], [140, 86, 75]]


def _leg_series(rr: Any, rec: Any, prefixes: List[str]) -> None:
    """Each leg's series drawn in its own colour, named by its leg."""
    for prefix in prefixes:
        for i in range(6):
            rr.log(
                f"{prefix}{i + 1}",
                rr.SeriesLines(colors=[LEG_COLORS[i]], names=[f"leg {i + 1}"]),
                static=True,
                recording=rec,
            )


def _rr() -> Any:
    try:
        import rerun as rr
    except ImportError:
        from ..errors import InputError

        raise InputError("stewart.viz needs rerun: pip install 'stewart[viz]'") from None
    return rr


def _rot(q: F64) -> F64:
    """Rotation matrices of (N, 4) quaternions [w, x, y, z]."""
    w, x, y, z = q[:, 0], q[:, 1], q[:, 2], q[:, 3]
    return np.stack(
        [
            np.stack([1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)], -1),
            np.stack([2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)], -1),
            np.stack([2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)], -1),
        ],
        1,
    )


def _circle(center: F64, rot: F64, radius: float, n: int = 48) -> F64:
    a = np.linspace(0, 2 * np.pi, n + 1)
    local = np.stack([radius * np.cos(a), radius * np.sin(a), np.zeros_like(a)], -1)
    return np.asarray(center + local @ rot.T)


def _ring_poses(cols: Dict[str, Any], ring: str) -> tuple[F64, F64]:
    t = np.stack([cols[f"{ring}_{c}"] for c in "xyz"], -1)
    q = np.stack([cols[f"{ring}_{c}"] for c in ("qw", "qx", "qy", "qz")], -1)
    return t, _rot(q)


def log_climb(result: ClimbResult, recording: Any = None) -> None:
    """Logs a climb (see the module's description)."""
    rr = _rr()
    rec = recording
    _leg_series(rr, rec, ["legs/l"])
    scene = result.scene
    geometry = scene["geometry"]
    axis = np.asarray(scene["axis"])
    radius = np.asarray(scene["radius"])
    arc = np.asarray(scene["arc_length"])
    rr.log("world/structure/axis", rr.LineStrips3D([axis], colors=[GREY]), static=True, recording=rec)
    circles: List[F64] = []
    for k in range(0, len(axis), 4):
        d = axis[min(k + 1, len(axis) - 1)] - axis[max(k - 1, 0)]
        z = d / np.linalg.norm(d)
        ref = np.array([1.0, 0, 0]) if abs(z[0]) < 0.9 else np.array([0, 1.0, 0])
        x = ref - z * ref.dot(z)
        x /= np.linalg.norm(x)
        circles.append(_circle(axis[k], np.column_stack([x, np.cross(z, x), z]), float(radius[k]), 24))
    rr.log(
        "world/structure/surface",
        rr.LineStrips3D(circles, colors=[[120, 90, 60]], radii=0.002),
        static=True,
        recording=rec,
    )
    p = result.poses
    t1, r1 = _ring_poses(p, "ring1")
    t2, r2 = _ring_poses(p, "ring2")
    base, plat = geometry.base, geometry.platform
    inner = float(scene["ring_inner_radius"])
    mount = float(scene["ranger_mount_radius"])
    az = np.radians(np.asarray(scene["ranger_azimuths_deg"]))
    dirs = np.stack([np.cos(az), np.sin(az), np.zeros_like(az)], -1)
    moving = np.asarray(p["moving_ring"])
    for k, time in enumerate(np.asarray(p["time_s"])):
        rr.set_time("time", duration=float(time), recording=rec)
        a = t1[k] + base @ r1[k].T
        b = t2[k] + plat @ r2[k].T
        for name, pts, t, r, s, number in (
            ("ring1", a, t1[k], r1[k], p["ring1_s_m"][k], 1),
            ("ring2", b, t2[k], r2[k], p["ring2_s_m"][k], 2),
        ):
            clamped = moving[k] != number
            color = RED if clamped else BLUE
            rr.log(
                f"world/{name}",
                rr.LineStrips3D(
                    [np.vstack([pts, pts[:1]]), _circle(t, r, inner)], colors=[color, color], radii=0.004
                ),
                recording=rec,
            )
            local_r = float(np.interp(s, arc, radius))
            start = t + mount * dirs @ r.T
            end = t + local_r * dirs @ r.T
            rr.log(
                f"world/{name}/rays",
                rr.LineStrips3D(np.stack([start, end], 1), colors=[ORANGE], radii=0.002),
                recording=rec,
            )
        rr.log(
            "world/legs",
            rr.LineStrips3D(np.stack([a, b], 1), colors=LEG_COLORS, radii=0.01),
            recording=rec,
        )
        for i in range(6):
            rr.log(f"legs/l{i + 1}", rr.Scalars(float(p[f"c{i + 1}"][k])), recording=rec)
        rr.log("errors/centering_m", rr.Scalars(float(p["centering_error_m"][k])), recording=rec)


def log_suspension(result: SuspensionResult, recording: Any = None) -> None:
    """Logs a suspension run (see the module's description)."""
    rr = _rr()
    rec = recording
    _leg_series(rr, rec, ["legs/l", "forces/f"])
    ts = result.timeseries
    view = result.view()
    origin = view["origin"]
    # Coordinates from the cabin's design position: the scene spans hundreds of metres
    # and the viewer stores single precision.
    anchors = view["anchors"] - origin
    kinds = view["cable_kinds"]
    cable_colors = [ORANGE if k == "suspension" else GREY for k in kinds]
    rr.log(
        "world/anchors",
        rr.Points3D(anchors, colors=cable_colors, radii=rr.Radius.ui_points(6.0)),
        static=True,
        recording=rec,
    )
    ring1 = view["ring1_joints"] - origin
    ring2 = view["ring2_joints"] - origin
    cables = view["cables"] - origin
    times = np.asarray(ts["time_s"], dtype=float)
    # The scene at most MAX_SCENE_FRAMES times (a 600 s run at 20 Hz has 12,000 rows):
    # a long recording opens in seconds; the time series keep every row.
    stride = max(1, -(-len(times) // MAX_SCENE_FRAMES))
    for k in range(0, len(times), stride):
        rr.set_time("time", duration=float(times[k]), recording=rec)
        a, b = ring1[k], ring2[k]
        rr.log("world/robot/cabin", rr.LineStrips3D([np.vstack([a, a[:1]])], colors=[RED], radii=0.02), recording=rec)
        rr.log(
            "world/robot/receiver",
            rr.LineStrips3D([np.vstack([b, b[:1]])], colors=[BLUE], radii=0.02),
            recording=rec,
        )
        rr.log("world/robot/legs", rr.LineStrips3D(np.stack([a, b], 1), colors=LEG_COLORS, radii=0.03), recording=rec)
        rr.log(
            "world/cables",
            rr.LineStrips3D(list(cables[k]), colors=cable_colors, radii=rr.Radius.ui_points(2.0)),
            recording=rec,
        )
    _log_suspension_series(rr, rec, ts, times)


# The most times the 3D scene of a suspension run is logged at.
MAX_SCENE_FRAMES = 1500
# The specification the receivers are held to (the seed: 4 mm and 0.1°).
SPEC_MM, SPEC_DEG = 4.0, 0.1


def _series(rr: Any, rec: Any, path: str, times: F64, values: Any) -> None:
    """One scalar series in a single message (every row, fast to log and to load)."""
    rr.send_columns(
        path,
        indexes=[rr.TimeColumn("time", duration=times)],
        columns=rr.Scalars.columns(scalars=np.asarray(values, dtype=float)),
        recording=rec,
    )


def _log_suspension_series(rr: Any, rec: Any, ts: Dict[str, Any], times: F64) -> None:
    """The receivers' errors in mm and degrees with the specification, the cabin's motion
    in m and degrees, each on its own axes; leg lengths and forces; the smallest tension."""

    def norm(prefix: str, suffix: str) -> Any:
        return np.linalg.norm(np.stack([np.asarray(ts[f"{prefix}{c}{suffix}"]) for c in "xyz"], -1), axis=1)

    _series(rr, rec, "receiver/position_error_mm", times, 1e3 * norm("platform_e", "_m"))
    _series(rr, rec, "receiver/orientation_error_deg", times, norm("platform_r", "_deg"))
    ends = np.array([times[0], times[-1]]) if len(times) else np.array([])
    _series(rr, rec, "receiver/spec_mm", ends, [SPEC_MM] * len(ends))
    _series(rr, rec, "receiver/spec_deg", ends, [SPEC_DEG] * len(ends))
    for name in ["spec_mm", "spec_deg"]:
        rr.log(f"receiver/{name}", rr.SeriesLines(colors=[[0, 0, 0]], names=["spec"]), static=True, recording=rec)
    _series(rr, rec, "cabin/offset_m", times, norm("base_d", "_m"))
    _series(rr, rec, "cabin/rotation_deg", times, norm("base_r", "_deg"))
    for i in range(6):
        _series(rr, rec, f"legs/l{i + 1}", times, ts[f"l{i + 1}_m"])
        _series(rr, rec, f"forces/f{i + 1}", times, ts[f"f{i + 1}_n"])
    _series(rr, rec, "cables/min_tension_n", times, ts["min_cable_tension_n"])


def blueprint(climb: bool) -> Any:
    """The layout of a run's recording: the 3D view beside the leg lengths and the errors."""
    import rerun.blueprint as rrb

    # A suspension run spans the towers, hundreds of metres: the robot gets a view of its
    # own beside the whole scene with its cables.
    views = (
        rrb.Spatial3DView(origin="/world", name="robot")
        if climb
        else rrb.Vertical(
            rrb.Spatial3DView(origin="/world/robot", name="cabin, legs and receivers"),
            rrb.Spatial3DView(origin="/world", name="cabin and cables"),
        )
    )
    return rrb.Blueprint(
        rrb.Horizontal(
            views,
            rrb.Vertical(
                rrb.TimeSeriesView(origin="/legs", name="leg lengths, m"),
                *(
                    [rrb.TimeSeriesView(origin="/errors", name="errors")]
                    if climb
                    else [
                        rrb.TimeSeriesView(
                            origin="/receiver",
                            contents=["/receiver/position_error_mm", "/receiver/spec_mm"],
                            name="receivers' position error, mm (spec 4)",
                        ),
                        rrb.TimeSeriesView(
                            origin="/receiver",
                            contents=["/receiver/orientation_error_deg", "/receiver/spec_deg"],
                            name="receivers' orientation error, deg (spec 0.1)",
                        ),
                        rrb.TimeSeriesView(origin="/cabin", name="cabin's offset m, rotation deg"),
                        rrb.TimeSeriesView(origin="/forces", name="leg forces (tension +), N"),
                    ]
                ),
            ),
            column_shares=[3, 2],
        ),
        collapse_panels=True,
    )


def climb_recording(result: ClimbResult, application_id: str = "stewart-climb") -> Any:
    """A new rerun recording holding :func:`log_climb` of ``result``."""
    rr = _rr()
    rec = rr.RecordingStream(application_id)
    rec.send_blueprint(blueprint(True))
    log_climb(result, recording=rec)
    return rec


def suspension_recording(result: SuspensionResult, application_id: str = "stewart-suspension") -> Any:
    """A new rerun recording holding :func:`log_suspension` of ``result``."""
    rr = _rr()
    rec = rr.RecordingStream(application_id)
    rec.send_blueprint(blueprint(False))
    log_suspension(result, recording=rec)
    return rec


def save(result: Any, path: str) -> None:
    """Writes the recording of a climb or suspension result to ``path`` (``.rrd``)."""
    rr = _rr()
    rec = rr.RecordingStream("stewart-climb" if isinstance(result, ClimbResult) else "stewart-suspension")
    rec.save(path)
    rec.send_blueprint(blueprint(isinstance(result, ClimbResult)))
    if isinstance(result, ClimbResult):
        log_climb(result, recording=rec)
    else:
        log_suspension(result, recording=rec)
    rec.flush()
    rec.disconnect()


