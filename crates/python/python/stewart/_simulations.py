"""The simulations and the export: :func:`climb`, :func:`suspension`, :func:`export_mjcf`.

A scenario is ``None`` (the built-in default), the name of a built-in scenario, a
scenario file's path (a string containing a path separator or ending in ``.toml``, or
an :class:`os.PathLike`), or a dict of the file's keys (written as TOML and read as the
file is, with the same checks and messages).
"""

from __future__ import annotations

import json
import os
from dataclasses import dataclass, field
from typing import Any, Dict, List, Mapping, Optional, Tuple, Union

import numpy as np
import numpy.typing as npt

from . import _native
from ._args import fspath, shown
from ._arrays import F64
from ._geometry import Geometry, GeometryLike, as_geometry
from .errors import InputError

__all__ = [
    "ClimbResult",
    "SuspensionResult",
    "Scenario",
    "climb",
    "suspension",
    "export_mjcf",
    "to_toml",
]

Scenario = Union[str, "os.PathLike[str]", Mapping[str, Any], None]
Columns = Dict[str, Any]


def to_toml(d: Mapping[str, Any]) -> str:
    """The TOML text the package reads for a dict given in place of a file (keys whose
    value is ``None`` are left out; numpy arrays and scalars become lists and numbers).

    >>> import stewart
    >>> print(stewart.to_toml({"name": "x", "structure": {"kind": "straight", "length": 3.0}}))
    name = "x"
    <BLANKLINE>
    [structure]
    kind = "straight"
    length = 3.0
    <BLANKLINE>
    """
    if not isinstance(d, Mapping):
        raise InputError(f"d = {shown(d)} must be a dict, not {type(d).__name__}")
    return _native.to_toml(dict(d))


def _source(scenario: Scenario, what: str) -> Tuple[str, Optional[str], Optional[str]]:
    if scenario is None:
        return ("default", None, None)
    if isinstance(scenario, os.PathLike):
        path = fspath(what, scenario)
        # A PathLike always names a file, even without a separator.
        if os.sep not in path and not path.endswith(".toml"):
            path = os.path.join(".", path)
        return ("arg", path, None)
    if isinstance(scenario, str):
        return ("arg", scenario, None)
    if isinstance(scenario, Mapping):
        return ("text", to_toml(scenario), f"{what} dict")
    raise InputError(
        f"{what} = {shown(scenario)} must be a built-in name, a path (a str or an "
        f"os.PathLike[str]), a dict or None, not {type(scenario).__name__}"
    )


def _table(columns: Columns) -> Any:
    try:
        import pandas as pd  # type: ignore[import-untyped, unused-ignore]
    except ImportError as e:
        raise ImportError(
            "a table needs pandas, which is not installed: pip install pandas"
        ) from e
    return pd.DataFrame(columns)


@dataclass(frozen=True)
class ClimbResult:
    """A climb: ``summary`` (the keys of ``stewart climb``'s ``summary.json``, with
    its sizing table), ``commands``, ``poses`` and ``forces`` (the columns of
    ``commands.csv``, ``poses.csv`` and ``forces.csv`` as numpy arrays), ``events``
    (``(time_s, semicycle, message)``, the lines of ``log.txt``) and ``scene`` (the
    structure's axis and radius and the robot, for a viewer)."""

    summary: Dict[str, Any]
    commands: Columns
    poses: Columns
    events: List[Tuple[float, int, str]] = field(default_factory=list)
    scene: Dict[str, Any] = field(default_factory=dict)
    forces: Columns = field(default_factory=dict)

    def table(self, name: str = "poses") -> Any:
        """``commands``, ``poses`` or ``forces`` as a pandas DataFrame (pandas must be
        installed: without it this raises :class:`ImportError`)."""
        tables = {"commands": self.commands, "poses": self.poses, "forces": self.forces}
        if not isinstance(name, str) or name not in tables:
            raise InputError(f"name = {shown(name)} must be 'commands', 'poses' or 'forces'")
        return _table(tables[name])

    def __reduce__(self) -> Any:
        scene = dict(self.scene)
        return (
            ClimbResult,
            (self.summary, self.commands, self.poses, self.events, scene, self.forces),
        )


@dataclass(frozen=True)
class SuspensionResult:
    """A suspension run: ``summary`` (the keys of ``stewart suspension``'s
    ``summary.json``) and ``timeseries`` (the columns of ``timeseries.csv`` as numpy
    arrays), with ``scene`` (the robot) for a viewer."""

    summary: Dict[str, Any]
    timeseries: Columns
    scene: Dict[str, Any] = field(default_factory=dict)

    def table(self) -> Any:
        """``timeseries`` as a pandas DataFrame (pandas must be installed: without it this
        raises :class:`ImportError`)."""
        return _table(self.timeseries)

    def view(self, points: int = 24) -> Dict[str, Any]:
        """The 3D scene at every row of ``timeseries``, global coordinates in metres:
        ``ring1_joints`` and ``ring2_joints`` ``(T, 6, 3)`` (the legs run between them),
        ``cables`` ``(T, C, points, 3)`` (each cable's elastic catenary from the cabin
        to its anchor; NaN where it has no solution), ``anchors`` ``(C, 3)``,
        ``cable_kinds`` and ``origin``, the cabin's design position (3,).

        >>> import numpy as np, stewart
        >>> r = stewart.suspension(controller="fused", duration=0.5)
        >>> v = r.view(points=8)
        >>> v["cables"].shape[1:], np.allclose(v["cables"][0, :, -1], v["anchors"])
        ((12, 8, 3), True)
        """
        src = self.scene.get("source")
        if src is None:
            raise InputError("view: this result does not say which scenario it ran")
        ts = self.timeseries

        def cols(names: List[str]) -> F64:
            return np.ascontiguousarray(np.column_stack([np.asarray(ts[n], dtype=float) for n in names]))

        kind, value, origin = src
        return dict(
            _native.suspension_view(
                kind,
                value,
                origin,
                cols(["base_dx_m", "base_dy_m", "base_dz_m"]),
                cols(["base_rx_deg", "base_ry_deg", "base_rz_deg"]),
                cols(["platform_ex_m", "platform_ey_m", "platform_ez_m"]),
                cols(["platform_rx_deg", "platform_ry_deg", "platform_rz_deg"]),
                points,
                np.ascontiguousarray(np.asarray(ts["time_s"], dtype=float)),
            )
        )


def _wrap_scene(scene: Dict[str, Any]) -> Dict[str, Any]:
    if "geometry" in scene:
        scene["geometry"] = Geometry(scene["geometry"])
    return scene


def climb(
    scenario: Scenario = None,
    *,
    structure: Union[str, "os.PathLike[str]", Mapping[str, Any], None] = None,
    seed: Optional[int] = None,
    fk: Optional[str] = None,
    predictor: Optional[str] = None,
) -> ClimbResult:
    """Runs the climbing robot on a structure it does not know, as ``stewart climb``
    does: ``scenario`` (``palm``, ``pipe``, ``elbow``, ``helix``, ``random-palm``, a
    file or a dict), ``structure`` replacing the scenario's (a structure file or dict),
    ``seed`` (an integer in [0, 2**64 - 1]), ``fk`` (``newton`` or ``constraints``)
    and ``predictor`` (``axis`` or ``paper``) overriding the scenario's. An argument of
    the wrong type or out of range is an :class:`~stewart.InputError` naming it
    (``seed = -1 must be an integer in [0, 18446744073709551615]``).

    >>> import stewart
    >>> r = stewart.climb({"name": "short", "structure": {"kind": "straight",
    ...     "length": 2.0, "radius": 0.15}})
    >>> r.summary["reached_top"], r.summary["scenario"]
    (True, 'short')
    >>> r.poses["ring2_z"].shape == r.poses["time_s"].shape
    True
    >>> r.summary["sizing"]["robot_weight_n"] == 38.0 * 9.81
    True
    >>> bool((r.forces["phase"] == "holding").sum() == r.summary["steps"])
    True
    """
    kind, value, origin = _source(scenario, "scenario")
    s_kind: Optional[str] = None
    s_value: Optional[str] = None
    if isinstance(structure, Mapping):
        s_kind, s_value = "text", to_toml(structure)
    elif isinstance(structure, (str, os.PathLike)):
        s_kind, s_value = "path", fspath("structure", structure)
    elif structure is not None:
        raise InputError(
            f"structure = {shown(structure)} must be a structure file's path (a str or an "
            f"os.PathLike[str]), a dict or None, not {type(structure).__name__}"
        )
    d = _native.climb(kind, value, origin, s_kind, s_value, seed, fk, predictor)
    return ClimbResult(
        summary=json.loads(d["summary_json"]),
        commands=d["commands"],
        poses={k: (np.array(v) if isinstance(v, list) else v) for k, v in d["poses"].items()},
        events=[(float(t), int(s), str(m)) for t, s, m in d["events"]],
        scene=_wrap_scene(d["scene"]),
        forces={k: (np.array(v) if isinstance(v, list) else v) for k, v in d["forces"].items()},
    )


def suspension(
    scenario: Scenario = None,
    *,
    controller: Optional[str] = None,
    seed: Optional[int] = None,
    duration: Optional[float] = None,
) -> SuspensionResult:
    """Runs the receiver platform on the cable-suspended cabin in the wind, as
    ``stewart suspension`` does: ``scenario`` (``fast-feed``, ``fast-feed-tracking``,
    ``fast-feed-chain``, a file or a dict), ``controller`` (``none``, ``pd``,
    ``pd-predict``, ``kalman`` or ``fused``), ``seed`` (an integer in [0, 2**64 - 1])
    and ``duration`` (a number of seconds, not a string or a bool) overriding the
    scenario's; anything else is an :class:`~stewart.InputError` naming the argument.

    >>> import stewart
    >>> r = stewart.suspension(controller="pd-predict", duration=2.0)
    >>> r.summary["controller"], bool(r.timeseries["time_s"][-1] <= 2.0)
    ('pd-predict', True)
    """
    kind, value, origin = _source(scenario, "scenario")
    d = _native.suspension(kind, value, origin, controller, seed, duration)
    scene = _wrap_scene(d["scene"])
    scene["source"] = (kind, value, origin)
    return SuspensionResult(
        summary=json.loads(d["summary_json"]),
        timeseries=d["timeseries"],
        scene=scene,
    )


def export_mjcf(
    geometry: GeometryLike = None,
    *,
    scenario: Optional[Union[str, "os.PathLike[str]"]] = None,
    actuators: str = "position",
    kp: Optional[float] = None,
    kv: Optional[float] = None,
    base: str = "fixed",
    timestep: float = 0.0005,
) -> str:
    """The robot as a MuJoCo model (MJCF XML), as ``stewart export mjcf``: a geometry
    (with default masses) or a suspension ``scenario`` (``fast-feed`` or a file), position
    servos (``kp``, ``kv``) or force actuators on the legs, ring 1 ``fixed`` or on
    ``springs``.

    >>> import stewart
    >>> xml = stewart.export_mjcf(stewart.Geometry.builtin())
    >>> xml.lstrip().startswith("<mujoco")
    True
    """
    g = None if scenario is not None and geometry is None else as_geometry(geometry)
    return _native.export_mjcf(
        None if g is None else g._native,
        scenario,
        actuators,
        kp,
        kv,
        base,
        timestep,
    )


