# Stubs of the extension module `stewart._native` (crates/python/src).
#
# The module extracts its number, integer, string and path arguments itself: any other
# type (a bool for a number, a str for a number, a float for an integer, a bytes path)
# and any out-of-range integer is a stewart.InputError naming the argument. The options
# the Python wrappers give defaults for are required here.
import os
from typing import Any, Dict, List, Optional, Tuple, Union

import numpy as np
import numpy.typing as npt

_F64 = npt.NDArray[np.float64]

DEFAULT_SINGULAR_CONDITION: float
MAX_SIZE: float
VERSION: str

class Geometry:
    @staticmethod
    def builtin() -> Geometry: ...
    @staticmethod
    def from_toml(path: Union[str, os.PathLike[str]]) -> Geometry: ...
    @staticmethod
    def from_toml_str(text: str, origin: str) -> Geometry: ...
    @staticmethod
    def from_dict(d: Dict[str, Any], origin: str) -> Geometry: ...
    @staticmethod
    def from_joints(
        base: _F64,
        platform: _F64,
        min_length: Optional[float] = ...,
        max_length: Optional[float] = ...,
    ) -> Geometry: ...
    @property
    def base(self) -> _F64: ...
    @property
    def platform(self) -> _F64: ...
    @property
    def limits(self) -> Optional[Tuple[float, float]]: ...
    @property
    def home(self) -> _F64: ...
    @property
    def characteristic_length(self) -> float: ...
    @property
    def origin(self) -> str: ...
    def to_toml(self) -> str: ...
    def __eq__(self, other: object) -> bool: ...

def ik(
    geometry: Geometry,
    poses: _F64,
    details: bool,
    max_joint_angle_deg: Optional[float],
    leg_radius: Optional[float],
    max_condition: float,
    out: Optional[_F64] = ...,
) -> Dict[str, Any]: ...
def fk(
    geometry: Geometry,
    lengths: _F64,
    guess: Optional[_F64],
    method: str,
    max_iterations: int,
    tolerance: float,
) -> Dict[str, Any]: ...
def fk_all(geometry: Geometry, lengths: _F64) -> Dict[str, Any]: ...
def jacobian(geometry: Geometry, poses: _F64) -> _F64: ...
def conditioning(geometry: Geometry, poses: _F64) -> Dict[str, _F64]: ...
def joint_angles(geometry: Geometry, poses: _F64) -> Dict[str, _F64]: ...
def phi_q(geometry: Geometry, poses: _F64) -> Dict[str, _F64]: ...
def climb(
    kind: str,
    value: Optional[str] = ...,
    origin: Optional[str] = ...,
    structure_kind: Optional[str] = ...,
    structure_value: Optional[str] = ...,
    seed: Optional[int] = ...,
    fk: Optional[str] = ...,
    predictor: Optional[str] = ...,
) -> Dict[str, Any]: ...
def suspension(
    kind: str,
    value: Optional[str] = ...,
    origin: Optional[str] = ...,
    controller: Optional[str] = ...,
    seed: Optional[int] = ...,
    duration: Optional[float] = ...,
) -> Dict[str, Any]: ...
def export_mjcf(
    geometry: Optional[Geometry],
    scenario: Optional[Union[str, os.PathLike[str]]],
    actuators: str,
    kp: Optional[float],
    kv: Optional[float],
    base: str,
    timestep: float,
) -> str: ...
def to_toml(d: Dict[str, Any]) -> str: ...
def climb_scene(
    kind: str,
    value: Optional[str] = ...,
    origin: Optional[str] = ...,
    structure_kind: Optional[str] = ...,
    structure_value: Optional[str] = ...,
) -> Dict[str, Any]: ...
def suspension_geometry(
    kind: str, value: Optional[str] = ..., origin: Optional[str] = ...
) -> Geometry: ...
def suspension_view(
    kind: str,
    value: Optional[str],
    origin: Optional[str],
    base_offset: _F64,
    base_rotation_deg: _F64,
    platform_error: _F64,
    platform_rotation_error_deg: _F64,
    points: int,
    time: Optional[_F64] = ...,
) -> Dict[str, Any]: ...
