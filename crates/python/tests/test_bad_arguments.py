"""Every public function with arguments of the wrong type or out of range: each is a
stewart.InputError (never an OverflowError, a TypeError or a plain ValueError) whose
message names the keyword argument; messages in Python's terms (no command-line flags);
bounded dicts; and the ImportError of a table without pandas."""

from __future__ import annotations

import builtins
import math
import time
from pathlib import Path
from typing import Any, Callable

import numpy as np
import pytest

import stewart

G = stewart.Geometry.builtin()
HOME = G.home[None, :]
L = stewart.ik(G, HOME, details=False).lengths


def refused(f: Callable[[], Any], keyword: str) -> str:
    """Runs `f`, which must raise exactly an InputError whose message starts with the
    keyword argument (`keyword = ...`); returns the message."""
    with pytest.raises(Exception) as e:
        f()
    assert type(e.value) is stewart.InputError, f"{type(e.value).__name__}: {e.value}"
    message = str(e.value)
    assert message.startswith(f"{keyword} = ") or message.startswith(f"{keyword}: "), message
    assert "--" not in message, message
    return message


# Values that no number argument takes: strings (never coerced), bools (a subclass of
# int, refused on purpose), None where None means nothing, containers, complex numbers.
NOT_NUMBERS = ["5", b"5", "x", True, False, np.bool_(True), [1.0], {}, 1j, object()]
# Values that no integer argument takes: all of the above, and floats (even 5.0).
NOT_INTEGERS = [*NOT_NUMBERS, 5.0, np.float64(5.0), math.nan]


@pytest.mark.parametrize("value", NOT_NUMBERS)
@pytest.mark.parametrize(
    "keyword, call",
    [
        ("max_joint_angle_deg", lambda v: stewart.ik(G, HOME, max_joint_angle_deg=v)),
        ("leg_radius", lambda v: stewart.ik(G, HOME, leg_radius=v)),
        ("max_condition", lambda v: stewart.ik(G, HOME, max_condition=v)),
        ("tolerance", lambda v: stewart.fk(G, L, tolerance=v)),
        ("duration", lambda v: stewart.suspension(duration=v)),
        ("kp", lambda v: stewart.export_mjcf(G, kp=v)),
        ("kv", lambda v: stewart.export_mjcf(G, kv=v)),
        ("timestep", lambda v: stewart.export_mjcf(G, timestep=v)),
        ("min_length", lambda v: stewart.Geometry.from_joints(G.base, G.platform, v, 0.85)),
        ("max_length", lambda v: stewart.Geometry.from_joints(G.base, G.platform, 0.45, v)),
    ],
)
def test_a_number_argument_refuses_anything_else(keyword: str, call: Any, value: Any) -> None:
    message = refused(lambda: call(value), keyword)
    assert "must be a number" in message


@pytest.mark.parametrize("value", NOT_INTEGERS)
@pytest.mark.parametrize(
    "keyword, call",
    [
        ("seed", lambda v: stewart.climb("pipe", seed=v)),
        ("seed", lambda v: stewart.suspension(seed=v, duration=0.5)),
        ("max_iterations", lambda v: stewart.fk(G, L, max_iterations=v)),
    ],
)
def test_an_integer_argument_refuses_anything_else(keyword: str, call: Any, value: Any) -> None:
    message = refused(lambda: call(value), keyword)
    assert "must be an integer" in message


@pytest.mark.parametrize("seed", [-1, 2**64, -(2**70), 10**30])
def test_seeds_out_of_range_are_input_errors(seed: int) -> None:
    for f in (lambda: stewart.climb("pipe", seed=seed), lambda: stewart.suspension(seed=seed)):
        message = refused(f, "seed")
        assert message == f"seed = {seed} must be an integer in [0, 18446744073709551615]"


def test_the_extreme_seeds_and_numpy_integers_are_taken() -> None:
    structure = {"kind": "straight", "length": 1.0, "radius": 0.15}
    assert stewart.climb("pipe", structure=structure, seed=2**64 - 1).summary["seed"] == 2**64 - 1
    assert stewart.climb("pipe", structure=structure, seed=np.uint64(7)).summary["seed"] == 7
    assert stewart.suspension(seed=0, duration=0.5).summary is not None
    assert stewart.fk(G, L, max_iterations=np.int32(20)).success.all()


def test_numbers_of_every_real_type_are_taken() -> None:
    want = stewart.ik(G, HOME, leg_radius=0.02).lengths
    for v in (0.02, np.float32(0.02), np.float64(0.02)):
        np.testing.assert_allclose(stewart.ik(G, HOME, leg_radius=v).lengths, want)
    assert stewart.ik(G, HOME, max_joint_angle_deg=90).lengths.shape == (1, 6)  # an int
    assert stewart.ik(G, HOME, max_condition=math.inf).lengths.shape == (1, 6)  # no check


@pytest.mark.parametrize(
    "keyword, call, message",
    [
        ("max_iterations", lambda: stewart.fk(G, L, max_iterations=0), "must be an integer in [1, 10000]"),
        ("max_iterations", lambda: stewart.fk(G, L, max_iterations=10**20), "must be an integer in [1, 10000]"),
        ("tolerance", lambda: stewart.fk(G, L, tolerance=math.nan), "must be a finite number > 0"),
        ("tolerance", lambda: stewart.fk(G, L, tolerance=math.inf), "must be a finite number > 0"),
        ("leg_radius", lambda: stewart.ik(G, HOME, leg_radius=math.inf), "must be a finite number in [0, 1] m"),
        ("max_condition", lambda: stewart.ik(G, HOME, max_condition=math.nan), "must be a finite number in [1, 1e15], or inf for no limit"),
        ("max_joint_angle_deg", lambda: stewart.ik(G, HOME, max_joint_angle_deg=math.nan), "must be a finite number in [0.1, 180] deg"),
        ("duration", lambda: stewart.suspension(duration=math.nan), "must be a finite number in (0, 1e6] s"),
        ("duration", lambda: stewart.suspension(duration=math.inf), "must be a finite number in (0, 1e6] s"),
        ("kp", lambda: stewart.export_mjcf(G, kp=math.inf), "must be a finite number in (0, 1e12] N/m"),
        ("min_length", lambda: stewart.Geometry.from_joints(G.base, G.platform, math.nan, 0.85), "must be a finite number > 0"),
        ("max_length", lambda: stewart.Geometry.from_joints(G.base, G.platform, 0.45, 0.3), "must be a finite number > min_length"),
        ("points", lambda: stewart.suspension(duration=0.5).view(points=1), "must be an integer in [2, 1000]"),
    ],
)
def test_values_out_of_range_name_the_argument(keyword: str, call: Any, message: str) -> None:
    assert message in refused(call, keyword)


@pytest.mark.parametrize(
    "keyword, call",
    [
        ("details", lambda: stewart.ik(G, HOME, details=1)),
        ("details", lambda: stewart.ik(G, HOME, details="yes")),
        ("details", lambda: stewart.ik(G, HOME, details=None)),
        ("method", lambda: stewart.fk(G, L, method=3)),
        ("method", lambda: stewart.fk(G, L, method=None)),
        ("fk", lambda: stewart.climb("pipe", fk=1)),
        ("predictor", lambda: stewart.climb("pipe", predictor=b"axis")),
        ("controller", lambda: stewart.suspension(controller=["pd"])),
        ("actuators", lambda: stewart.export_mjcf(G, actuators=None)),
        ("base", lambda: stewart.export_mjcf(G, base=0)),
        ("points", lambda: stewart.suspension(duration=0.5).view(points=24.0)),
        ("points", lambda: stewart.suspension(duration=0.5).view(points="24")),
        ("origin", lambda: stewart.Geometry.from_toml_str(G.to_toml(), origin=3)),
        ("text", lambda: stewart.Geometry.from_toml_str(G.to_toml().encode())),
        ("origin", lambda: stewart.Geometry.from_dict({}, origin=None)),
        ("d", lambda: stewart.Geometry.from_dict([("joints", {})])),
        ("d", lambda: stewart.to_toml("name = 'x'")),
        ("name", lambda: stewart.climb({"structure": {"kind": "straight", "length": 1.0, "radius": 0.15}}).table(["poses"])),
        ("jobs", lambda: stewart.sweep(3)),
        ("executor", lambda: stewart.sweep([], executor="pool")),
    ],
)
def test_strings_flags_and_others_of_the_wrong_type(keyword: str, call: Any) -> None:
    refused(call, keyword)


class BytesPath:
    def __fspath__(self) -> bytes:
        return b"robot.toml"


@pytest.mark.parametrize(
    "keyword, call",
    [
        ("path", lambda p: stewart.Geometry.from_toml(p)),
        ("scenario", lambda p: stewart.climb(p)),
        ("scenario", lambda p: stewart.suspension(p)),
        ("structure", lambda p: stewart.climb("pipe", structure=p)),
        ("scenario", lambda p: stewart.export_mjcf(scenario=p)),
    ],
)
@pytest.mark.parametrize("path", [b"robot.toml", BytesPath(), 3, 2.5])
def test_paths_that_are_not_text_are_input_errors(keyword: str, call: Any, path: Any) -> None:
    refused(lambda: call(path), keyword)


def test_a_geometry_of_the_wrong_type_names_the_argument() -> None:
    refused(lambda: stewart.ik(b"robot.toml", HOME), "geometry")  # type: ignore[arg-type]


def test_paths_as_path_objects_still_work(tmp_path: Path) -> None:
    (tmp_path / "robot.toml").write_text(G.to_toml())
    assert stewart.Geometry.from_toml(tmp_path / "robot.toml") == G
    assert stewart.Geometry.from_toml(str(tmp_path / "robot.toml")) == G


# -- messages in Python's terms ------------------------------------------------------


@pytest.mark.parametrize(
    "call, name",
    [
        (lambda: stewart.climb("no-such-builtin"), "no-such-builtin"),
        (lambda: stewart.suspension("palm"), "palm"),
        (lambda: stewart.climb("fast-feed"), "fast-feed"),
        (lambda: stewart.export_mjcf(scenario="pipe"), "pipe"),
    ],
)
def test_unknown_scenarios_name_the_keyword_not_the_flag(call: Any, name: str) -> None:
    message = refused(call, "scenario")
    assert message.startswith(f'scenario = "{name}" is not a built-in'), message


def test_a_name_that_is_also_a_file_names_the_keyword(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    (tmp_path / "pipe").write_text("")
    monkeypatch.chdir(tmp_path)
    message = refused(lambda: stewart.climb("pipe"), "scenario")
    assert 'scenario = "pipe" is both a built-in scenario and a file' in message


# -- bounded dicts and lists -----------------------------------------------------------


def test_a_three_million_joint_dict_is_refused_at_once() -> None:
    joints = [[0.5, 0.0, 0.0]] * 3_000_000
    start = time.perf_counter()
    with pytest.raises(stewart.InputError) as e:
        stewart.Geometry.from_dict({"joints": {"base": joints, "platform": joints}})
    elapsed = time.perf_counter() - start
    assert str(e.value).startswith("joints.base: a list of 3000000 entries, longer than any")
    assert "at most 10000" in str(e.value)
    # Refused on its length, before any entry is read: far below a second (not timed
    # strictly, so that a loaded machine does not fail the test).
    assert elapsed < 10, elapsed


def test_huge_numpy_arrays_are_refused_before_tolist() -> None:
    big = np.zeros((3_000_000, 3))
    with pytest.raises(stewart.InputError, match=r"^joints.base: a list of 3000000 entries"):
        stewart.Geometry.from_dict({"joints": {"base": big}})
    wide = np.zeros((600, 600))
    with pytest.raises(stewart.InputError, match=r"^joints.base: an array of 360000 values"):
        stewart.Geometry.from_dict({"joints": {"base": wide}})


def test_many_values_in_short_lists_are_refused() -> None:
    # No list longer than a file allows, but more values in all than a 1 MiB file holds.
    rows = [[float(i)] * 30 for i in range(10_000)]
    with pytest.raises(stewart.InputError, match=r"holds more than 262144 values"):
        stewart.to_toml({"a": rows})
    with pytest.raises(stewart.InputError, match=r"holds more than 262144 values"):
        stewart.to_toml({f"k{i}": 1 for i in range(300_000)})
    with pytest.raises(stewart.InputError, match=r"more than 1048576 characters"):
        stewart.to_toml({"name": "x" * (2 << 20)})


def test_the_longest_list_a_file_has_is_taken() -> None:
    n = 10_000
    centerline = np.column_stack([np.zeros(n), np.zeros(n), np.linspace(0.0, 5.0, n)])
    text = stewart.to_toml({"structure": {"kind": "polyline", "centerline": centerline, "radii": np.full(n, 0.15)}})
    assert text.count("\n") >= 3


def test_deep_nesting_is_refused() -> None:
    deep: Any = 1.0
    for _ in range(40):
        deep = [deep]
    with pytest.raises(stewart.InputError, match="nested more than 32 levels deep"):
        stewart.to_toml({"a": deep})
    loop: list = []
    loop.append(loop)
    with pytest.raises(stewart.InputError, match="nested more than 32 levels deep"):
        stewart.to_toml({"a": loop})
    with pytest.raises(stewart.InputError, match="nested more than 32 levels deep"):
        stewart.to_toml({"a": [[np.zeros((1,) * 30)]]})


# -- a table without pandas ------------------------------------------------------------


def test_a_table_without_pandas_is_an_import_error(monkeypatch: pytest.MonkeyPatch) -> None:
    r = stewart.climb({"structure": {"kind": "straight", "length": 1.0, "radius": 0.15}})
    s = stewart.suspension(duration=0.5)
    real = builtins.__import__

    def no_pandas(name: str, *args: Any, **kwargs: Any) -> Any:
        if name == "pandas" or name.startswith("pandas."):
            raise ImportError("No module named 'pandas'")
        return real(name, *args, **kwargs)

    monkeypatch.setattr(builtins, "__import__", no_pandas)
    for f in (lambda: r.table("poses"), s.table):
        with pytest.raises(ImportError, match="pip install pandas") as e:
            f()
        assert not isinstance(e.value, stewart.StewartError)
    # A bad table name is still bad input, with or without pandas.
    refused(lambda: r.table("legs"), "name")
