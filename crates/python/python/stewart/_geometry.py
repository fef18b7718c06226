"""The robot: :class:`Geometry`."""

from __future__ import annotations

import os
from typing import Any, Mapping, Optional, Tuple, Union

from . import _native
from ._arrays import F64, as_f64
from ._args import shown
from .errors import InputError

__all__ = ["Geometry", "GeometryLike", "as_geometry"]


class Geometry:
    """A Stewart–Gough robot: six universal joints ``a_i`` on ring 1, six spherical
    joints ``b_i`` on ring 2 (metres), and optional actuator limits.

    Build one with :meth:`builtin`, :meth:`from_toml` (a geometry file, read as
    ``stewart --geometry`` reads it), :meth:`from_dict` (the same keys as a dict) or
    :meth:`from_joints` (two ``(6, 3)`` arrays).

    >>> import stewart
    >>> g = stewart.Geometry.builtin()
    >>> g.limits
    (0.45, 0.85)
    >>> g.base.shape
    (6, 3)
    >>> h = stewart.Geometry.from_dict({"rings": {"base_radius": 0.5,
    ...     "platform_radius": 0.5, "base_half_angle_deg": 15.0,
    ...     "platform_half_angle_deg": 15.0}, "actuators": {"min_length": 0.45,
    ...     "max_length": 0.85}})
    >>> bool(abs(h.base - g.base).max() < 1e-12)
    True
    """

    __slots__ = ("_native",)

    def __init__(self, native: _native.Geometry) -> None:
        self._native = native

    @classmethod
    def builtin(cls) -> "Geometry":
        """The built-in climbing robot (the binary's default)."""
        return cls(_native.Geometry.builtin())

    @classmethod
    def from_toml(cls, path: Union[str, "os.PathLike[str]"]) -> "Geometry":
        """A geometry file (``[joints]`` or ``[rings]``, ``[actuators]``): ``path`` is a
        ``str`` or an :class:`os.PathLike` (not bytes)."""
        return cls(_native.Geometry.from_toml(path))

    @classmethod
    def from_toml_str(cls, text: str, origin: str = "geometry text") -> "Geometry":
        """The text of a geometry file; ``origin`` names it in messages."""
        return cls(_native.Geometry.from_toml_str(text, origin))

    @classmethod
    def from_dict(cls, d: Mapping[str, Any], origin: str = "geometry dict") -> "Geometry":
        """The keys of a geometry file as a dict, read as the file is (the same checks and
        messages; the line numbers in a message are those of ``stewart.to_toml(d)``)."""
        if not isinstance(d, Mapping):
            raise InputError(f"d = {shown(d)} must be a dict, not {type(d).__name__}")
        return cls(_native.Geometry.from_dict(dict(d), origin))

    @classmethod
    def from_joints(
        cls,
        base: Any,
        platform: Any,
        min_length: Optional[float] = None,
        max_length: Optional[float] = None,
    ) -> "Geometry":
        """Two ``(6, 3)`` arrays of joints (m) and optional actuator limits (both or
        neither; numbers, m: not bools, not strings)."""
        return cls(
            _native.Geometry.from_joints(
                as_f64("base", base), as_f64("platform", platform), min_length, max_length
            )
        )

    @property
    def base(self) -> F64:
        """Ring 1's universal joints ``a_i``, ``(6, 3)``, m."""
        return self._native.base

    @property
    def platform(self) -> F64:
        """Ring 2's spherical joints ``b_i``, ``(6, 3)``, m."""
        return self._native.platform

    @property
    def limits(self) -> Optional[Tuple[float, float]]:
        """``(min_length, max_length)`` of the actuators, m, or ``None``."""
        return self._native.limits

    @property
    def home(self) -> F64:
        """The home pose, ``[x, y, z, qw, qx, qy, qz]``."""
        return self._native.home

    @property
    def characteristic_length(self) -> float:
        """The length that makes the Jacobian's rotation columns dimensionless, m."""
        return self._native.characteristic_length

    @property
    def origin(self) -> str:
        """Where the geometry came from."""
        return self._native.origin

    def to_toml(self) -> str:
        """The geometry as a geometry file's text (exact: it reads back the same)."""
        return self._native.to_toml()

    def __repr__(self) -> str:
        return self._native.__repr__()

    def __eq__(self, other: object) -> bool:
        return isinstance(other, Geometry) and bool(self._native == other._native)

    def __hash__(self) -> int:
        return hash(self.to_toml())

    def __reduce__(self) -> Tuple[Any, Tuple[str, str]]:
        return (Geometry.from_toml_str, (self.to_toml(), self.origin))


GeometryLike = Union[Geometry, str, "os.PathLike[str]", Mapping[str, Any], None]


def as_geometry(g: GeometryLike) -> Geometry:
    """A :class:`Geometry`, a geometry file's path, a dict of its keys, or ``None`` (the
    built-in robot)."""
    if g is None:
        return Geometry.builtin()
    if isinstance(g, Geometry):
        return g
    if isinstance(g, (str, os.PathLike)):
        return Geometry.from_toml(g)
    if isinstance(g, Mapping):
        return Geometry.from_dict(g)
    raise InputError(
        f"geometry: expected a stewart.Geometry, a path, a dict or None, got {type(g).__name__}"
    )

