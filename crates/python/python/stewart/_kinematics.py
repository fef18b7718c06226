"""Kinematics on numpy arrays: :func:`ik`, :func:`fk`, :func:`fk_all`, :func:`jacobian`,
:func:`conditioning`, :func:`joint_angles`, :func:`phi_q`.

Poses are ``(N, 7)`` rows ``[x, y, z, qw, qx, qy, qz]`` (position in metres, unit
quaternion ``[w, x, y, z]``) or ``(N, 4, 4)`` homogeneous matrices: ring 2's frame in
ring 1's. Leg lengths are ``(N, 6)`` rows, metres. Every function takes any array that
converts to float64 (copied when it is not already C-contiguous float64), returns
arrays with the same ``N`` (``N = 0`` gives empty arrays) and runs with the GIL
released, in parallel blocks.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Dict, List, Optional, Tuple

import numpy as np
import numpy.typing as npt

from . import _native
from ._arrays import F64, as_f64
from ._geometry import GeometryLike, as_geometry
from .errors import InputError

__all__ = [
    "IkResult",
    "FkResult",
    "FkAllResult",
    "LIMITS",
    "DEFAULT_SINGULAR_CONDITION",
    "ik",
    "fk",
    "fk_all",
    "jacobian",
    "conditioning",
    "joint_angles",
    "phi_q",
]

#: The limits of a pose, in the order of their codes in :attr:`IkResult.binding`.
LIMITS: Tuple[str, ...] = ("stroke", "joint_angle", "interference", "singularity")

#: The dimensionless condition number above which a pose counts as near-singular.
DEFAULT_SINGULAR_CONDITION: float = _native.DEFAULT_SINGULAR_CONDITION

I64 = npt.NDArray[np.int64]
Bool = npt.NDArray[np.bool_]


@dataclass(frozen=True)
class IkResult:
    """What :func:`ik` returns; every array has ``N`` rows.

    ``margins`` maps each checked limit (``stroke`` and ``interference`` in m,
    ``joint_angle`` in degrees, ``singularity`` as ``ln(max_condition / condition)``) to
    its margin, negative when violated; ``relative_margins`` divides each by the limit's
    scale; ``binding`` is the code in :data:`LIMITS` of the limit with the smallest
    relative margin (``-1`` when none is checked). With ``details=False`` only
    ``lengths`` and ``within_limits`` are computed and the rest is ``None``.
    """

    lengths: F64
    within_limits: Bool
    feasible: Optional[Bool] = None
    binding: Optional[npt.NDArray[np.int8]] = None
    margins: Optional[Dict[str, F64]] = None
    relative_margins: Optional[Dict[str, F64]] = None
    condition_number: Optional[F64] = None
    universal_joint_angles_deg: Optional[F64] = None
    spherical_joint_angles_deg: Optional[F64] = None

    def binding_names(self) -> List[Optional[str]]:
        """The binding limit of each pose by name (``None`` when no limit is checked)."""
        if self.binding is None:
            raise InputError("binding: computed only with details=True")
        return [LIMITS[int(b)] if b >= 0 else None for b in self.binding]


@dataclass(frozen=True)
class FkResult:
    """What :func:`fk` returns; every array has ``N`` rows.

    ``success[k]`` tells whether row ``k`` was solved. A failed row is never a wrong
    pose: its ``pose``, ``matrix`` and ``residual`` are NaN, its ``iterations`` ``-1``,
    and ``failures`` lists it as ``(row, message)``.
    """

    pose: F64
    matrix: F64
    residual: F64
    iterations: I64
    success: Bool
    failures: List[Tuple[int, str]] = field(default_factory=list)
    method: str = "newton"

    @property
    def position(self) -> F64:
        """``(N, 3)`` positions, m."""
        return self.pose[:, :3]

    @property
    def quaternion(self) -> F64:
        """``(N, 4)`` unit quaternions ``[w, x, y, z]``, ``w ≥ 0``."""
        return self.pose[:, 3:]


@dataclass(frozen=True)
class FkAllResult:
    """What :func:`fk_all` returns: every real assembly mode of every row, one per line.

    ``row`` and ``mode`` (from 0) say which row and which of its modes a line is;
    ``modes[k]`` and ``finite_solutions[k]`` count row ``k``'s real modes and its finite
    solutions (real and complex, at most 40); rows with no real mode are in ``failures``.
    """

    row: I64
    mode: I64
    pose: F64
    matrix: F64
    residual: F64
    iterations: I64
    modes: I64
    finite_solutions: I64
    failures: List[Tuple[int, str]] = field(default_factory=list)


def ik(
    geometry: GeometryLike,
    poses: Any,
    *,
    details: bool = True,
    max_joint_angle_deg: Optional[float] = None,
    leg_radius: Optional[float] = None,
    max_condition: float = DEFAULT_SINGULAR_CONDITION,
    out: Optional[F64] = None,
) -> IkResult:
    """Leg lengths of ``(N, 7)`` or ``(N, 4, 4)`` poses (seed eqs. 2–3), with the
    actuator-limit mask and, unless ``details=False``, the margins to every limit
    (as ``stewart ik`` reports them, with its defaults), the condition number and the
    joint angles. ``max_joint_angle_deg`` and ``leg_radius`` left out (``None``) are the
    geometry's own design limits (a file's ``[actuators]``; the built-in robot's 40° joints
    and 0.025 m legs), else 90° and 0.025 m, as for ``stewart ik``.

    ``out``, when given, is a writable, C-contiguous float64 ``(N, 6)`` array that
    receives the lengths and is returned as ``lengths``: repeated calls over large
    batches then allocate no new array for them. ``details`` is ``True`` or ``False``;
    the limits are numbers (not bools, not strings): anything else is an
    :class:`~stewart.InputError` naming the argument.

    >>> import numpy as np, stewart
    >>> g = stewart.Geometry.builtin()
    >>> buf = np.empty((2, 6))
    >>> poses = np.array([[0.0, 0.0, 0.62, 1.0, 0.0, 0.0, 0.0]] * 2)
    >>> stewart.ik(g, poses, details=False, out=buf).lengths is buf
    True

    >>> import numpy as np, stewart
    >>> g = stewart.Geometry.builtin()
    >>> r = stewart.ik(g, np.array([[0.0, 0.0, 0.62, 1.0, 0.0, 0.0, 0.0]]))
    >>> r.lengths.shape, bool(r.within_limits[0]), r.binding_names()
    ((1, 6), True, ['joint_angle'])
    """
    g = as_geometry(geometry)
    d = _native.ik(
        g._native,
        as_f64("poses", poses),
        details,
        max_joint_angle_deg,
        leg_radius,
        max_condition,
        _out_array("out", out),
    )
    return IkResult(**d)


def _out_array(name: str, out: Any) -> Optional[F64]:
    """``out`` checked to be written in place: no conversion, which would write a copy."""
    if out is None:
        return None
    if not isinstance(out, np.ndarray) or out.dtype != np.float64:
        kind = type(out).__name__ if not isinstance(out, np.ndarray) else f"dtype {out.dtype}"
        raise InputError(f"{name}: {kind} is not a float64 numpy array (numpy.empty((N, 6)))")
    if not out.flags.c_contiguous or not out.flags.writeable:
        raise InputError(f"{name}: the array must be C-contiguous and writable (numpy.empty((N, 6)))")
    return out


def fk(
    geometry: GeometryLike,
    lengths: Any,
    guess: Any = None,
    method: str = "newton",
    *,
    max_iterations: int = 50,
    tolerance: float = 1e-12,
) -> FkResult:
    """Poses from ``(N, 6)`` leg lengths, warm-started row by row as
    ``stewart fk --batch`` solves its rows.

    ``method`` is ``"newton"`` (Newton–Raphson on the six leg equations) or
    ``"constraints"`` (the seed's 49 constraint equations). ``guess`` is ``None`` (the
    home pose), one pose (``(7,)`` or ``(4, 4)``) for the first row, or one per row
    (``(N, 7)`` or ``(N, 4, 4)``). The rows go in blocks of 1024, each cut into
    warm-started sequences of 256 consecutive rows solved side by side (at most 256 rows
    are one sequence):
    each sequence's first row starts from ``guess``, each later row from its own guess, else from the
    extrapolation of the two solutions before it when they are close (kept when the
    result lies near it), else from the previous row's solution; a failed warm start is
    retried once from home. Lengths outside the
    actuator limits, NaN or ``≤ 0`` are bad input (:class:`~stewart.InputError`), as is
    a ``max_iterations`` that is not an integer in [1, 10000] (a float or a bool is
    refused) or a ``tolerance`` that is not a finite number > 0.

    >>> import numpy as np, stewart
    >>> g = stewart.Geometry.builtin()
    >>> truth = np.array([[0.01, -0.02, 0.62, 1.0, 0.0, 0.0, 0.0]])
    >>> sol = stewart.fk(g, stewart.ik(g, truth, details=False).lengths)
    >>> bool(sol.success[0]), bool(abs(sol.pose - truth).max() < 1e-10)
    (True, True)
    """
    g = as_geometry(geometry)
    gs = None if guess is None else as_f64("guess", guess)
    d = _native.fk(g._native, as_f64("lengths", lengths), gs, method, max_iterations, tolerance)
    return FkResult(method=method, **d)


def fk_all(geometry: GeometryLike, lengths: Any) -> FkAllResult:
    """Every real assembly mode of each row of ``(N, 6)`` leg lengths (parameter
    homotopy, as ``stewart fk --method all``).

    >>> import numpy as np, stewart
    >>> g = stewart.Geometry.builtin()
    >>> l = stewart.ik(g, g.home[None, :], details=False).lengths
    >>> r = stewart.fk_all(g, l)
    >>> bool(np.any(np.all(abs(r.pose - g.home) < 1e-9, axis=1)))
    True
    """
    g = as_geometry(geometry)
    return FkAllResult(**_native.fk_all(g._native, as_f64("lengths", lengths)))


def jacobian(geometry: GeometryLike, poses: Any) -> F64:
    """The ``(N, 6, 6)`` leg Jacobians: row ``i`` is ``[u_iᵀ, (R b_i × u_i)ᵀ]`` with
    ``u_i`` the unit vector of leg ``i`` (leg-length rates from the platform's linear
    and angular velocity)."""
    g = as_geometry(geometry)
    return _native.jacobian(g._native, as_f64("poses", poses))


def conditioning(geometry: GeometryLike, poses: Any) -> Dict[str, F64]:
    """``determinant`` (m³) and the dimensionless ``condition_number`` of the leg
    Jacobian at each pose; above :data:`DEFAULT_SINGULAR_CONDITION` a pose counts as
    near-singular.

    >>> import stewart
    >>> g = stewart.Geometry.builtin()
    >>> c = stewart.conditioning(g, g.home[None, :])
    >>> bool(1 < c["condition_number"][0] < 100)
    True
    """
    g = as_geometry(geometry)
    return _native.conditioning(g._native, as_f64("poses", poses))


def joint_angles(geometry: GeometryLike, poses: Any) -> Dict[str, F64]:
    """How far each leg leans from its ring's normal, degrees: ``universal_deg`` at
    ring 1's joints and ``spherical_deg`` at ring 2's, ``(N, 6)`` each."""
    g = as_geometry(geometry)
    return _native.joint_angles(g._native, as_f64("poses", poses))


def phi_q(geometry: GeometryLike, poses: Any) -> Dict[str, F64]:
    """Singularity measures of the 49×49 constraint Jacobian φ_q of the seed's 7-body
    model (seed eq. 4) at each pose: ``determinant``, ``log10_abs_det``,
    ``condition_number`` (lengths in metres), ``scaled_condition_number`` (lengths in
    units of the robot's size) and ``min_singular_value``."""
    g = as_geometry(geometry)
    return _native.phi_q(g._native, as_f64("poses", poses))
