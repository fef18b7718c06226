"""``python -m stewart.viz DIR``: a rerun recording of the files of a ``stewart climb
--out DIR`` or ``stewart suspension --out DIR`` run.

The run's kind is told by its files (``poses.csv`` for a climb, ``timeseries.csv`` for a
suspension run); the scenario, for the structure and the robot, is the one its
``summary.json`` names (a built-in one), or ``--scenario FILE``. Saves ``DIR/run.rrd``
(or ``--out FILE``); ``--serve`` opens the web viewer instead.
"""

from __future__ import annotations

import argparse
import csv
import json
import sys
from pathlib import Path
from typing import Any, Dict, List, Optional

import numpy as np

from .. import _native
from .._geometry import Geometry
from .._simulations import ClimbResult, SuspensionResult, _source
from ..errors import StewartError
from . import _rr, blueprint, log_climb, log_suspension


def _columns(path: Path) -> Dict[str, Any]:
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    header, body = rows[0], rows[1:]
    out: Dict[str, Any] = {}
    for c, name in enumerate(header):
        cells = [r[c] for r in body]
        try:
            out[name] = np.array(cells, dtype=float)
        except ValueError:
            out[name] = np.array(cells)
    return out


def load(directory: Path, scenario: Optional[str] = None) -> Any:
    """The result of the run whose files are in ``directory``."""
    summary = json.loads((directory / "summary.json").read_text())
    name = scenario if scenario is not None else str(summary.get("scenario", ""))
    kind, value, origin = _source(name or None, "scenario")
    if (directory / "poses.csv").exists():
        scene = _native.climb_scene(kind, value, origin)
        scene["geometry"] = Geometry(scene["geometry"])
        commands = _columns(directory / "commands.csv")
        poses = _columns(directory / "poses.csv")
        return ClimbResult(summary=summary, commands=commands, poses=poses, scene=scene)
    if (directory / "timeseries.csv").exists():
        g = Geometry(_native.suspension_geometry(kind, value, origin))
        return SuspensionResult(
            summary=summary,
            timeseries=_columns(directory / "timeseries.csv"),
            scene={"geometry": g, "source": (kind, value, origin)},
        )
    raise StewartError(f"{directory}: neither poses.csv (a climb) nor timeseries.csv (a suspension run)")


def main(argv: Optional[List[str]] = None) -> int:
    ap = argparse.ArgumentParser(prog="python -m stewart.viz", description=__doc__)
    ap.add_argument("dir", type=Path, help="the --out directory of a climb or suspension run")
    ap.add_argument("--scenario", help="the run's scenario file (default: the built-in one its summary names)")
    ap.add_argument("--out", type=Path, help="the recording to write (default: DIR/run.rrd)")
    ap.add_argument("--serve", action="store_true", help="serve the web viewer instead of saving")
    a = ap.parse_args(argv)
    try:
        result = load(a.dir, a.scenario)
    except (OSError, StewartError) as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    rr = _rr()
    climb = isinstance(result, ClimbResult)
    rec = rr.RecordingStream("stewart-climb" if climb else "stewart-suspension")
    out = a.out if a.out is not None else a.dir / "run.rrd"
    if a.serve:
        rec.serve_web_viewer()
    else:
        rec.save(str(out))
    rec.send_blueprint(blueprint(climb))
    if climb:
        log_climb(result, recording=rec)
    else:
        log_suspension(result, recording=rec)
    rec.flush()
    if a.serve:
        input("serving the viewer; press Enter to stop\n")
    else:
        print(out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
