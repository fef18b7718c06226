"""climb, suspension and export_mjcf against the binary on the same scenarios."""

from __future__ import annotations

import csv
import json
import shutil

import numpy as np
import pytest

import stewart
from conftest import ROOT, Bin

STRAIGHT = {"name": "short", "structure": {"kind": "straight", "length": 2.0, "radius": 0.15}}


def printed(values):
    """The CSV cells as numbers (an empty cell, a missing reading, as NaN) and, for each,
    half a unit of its last printed digit."""
    x = np.array([float(v) if v != "" else np.nan for v in values], float)
    dec = np.array([len(v.split(".")[1]) if "." in v else 0 for v in values])
    return x, 0.5 * 10.0 ** (-dec) * (1 + 1e-9) + 1e-15


def assert_printed(got, cells, name):
    x, tol = printed(cells)
    g = np.asarray(got, float)
    missing = np.isnan(x) & np.isnan(g)
    bad = ~missing & ~(np.abs(g - x) <= tol)
    assert not bad.any(), f"{name}: {g[bad][:3]} vs {x[bad][:3]}"


def read_csv(path):
    with open(path) as f:
        rows = list(csv.reader(f))
    return rows[0], rows[1:]


@pytest.mark.parametrize("scenario", ["pipe", "palm"])
def test_climb_equals_the_binary(binary: Bin, tmp_path, scenario) -> None:
    out = tmp_path / "out"
    want = binary.json("climb", "--scenario", scenario, "--out", out)
    got = stewart.climb(scenario)
    assert got.summary == want == json.loads((out / "summary.json").read_text())
    header, rows = read_csv(out / "poses.csv")
    assert list(got.poses) == header or set(got.poses) == set(header)
    assert len(rows) == len(got.poses["time_s"])
    for c, name in enumerate(header):
        col = [r[c] for r in rows]
        if name in ("correction", "phase", "recovery"):
            assert list(got.poses[name]) == col
        else:
            assert_printed(got.poses[name], col, name)
    header, rows = read_csv(out / "commands.csv")
    assert set(got.commands) == set(header)
    for c, name in enumerate(header):
        if name == "phase":
            assert list(got.commands[name]) == [r[c] for r in rows]
        else:
            assert_printed(got.commands[name], [r[c] for r in rows], name)
    log = (out / "log.txt").read_text().splitlines()
    assert len(log) == len(got.events)


def test_climb_from_a_file_a_dict_and_overrides_agree(binary: Bin, tmp_path) -> None:
    path = tmp_path / "short.toml"
    path.write_text(stewart.to_toml(STRAIGHT))
    a = stewart.climb(STRAIGHT, seed=4, fk="constraints", predictor="paper")
    b = stewart.climb(str(path), seed=4, fk="constraints", predictor="paper")
    r = binary.run("climb", "--scenario", path, "--seed", 4, "--fk", "constraints", "--predictor", "paper", "--json")
    want = json.loads(r.stdout)
    # The binary's exit code is the mission's outcome; Python returns the run either way.
    assert r.returncode == (0 if want["reached_top"] else 1), r.stderr
    assert a.summary == b.summary == want
    assert a.summary["fk"] == "constraints" and a.summary["seed"] == 4
    for k in a.poses:
        np.testing.assert_array_equal(a.poses[k], b.poses[k])
    s = stewart.climb("pipe", structure={"kind": "straight", "length": 1.5, "radius": 0.15})
    assert s.summary["structure_length_m"] == pytest.approx(1.5)


def test_climb_errors_have_the_binary_messages(binary: Bin, tmp_path) -> None:
    bad = tmp_path / "bad.toml"
    bad.write_text('[structure]\nkind = "straight"\nlenght = 3\n')
    for arg in ["no-such-builtin", str(bad), str(tmp_path / "missing.toml")]:
        r = binary.run("climb", "--scenario", arg)
        assert r.returncode == 2
        with pytest.raises(stewart.InputError) as e:
            stewart.climb(arg)
        # The binary names its option, Python the keyword argument.
        want = r.stderr.strip().removeprefix("error: ").replace("--scenario: ", "scenario = ")
        assert str(e.value) == want
    with pytest.raises(stewart.InputError, match=r"^scenario dict: line \d+: unknown key"):
        stewart.climb({"structure": {"kind": "straight", "lenght": 3}})
    with pytest.raises(stewart.InputError, match="fk = euler must be newton or constraints"):
        stewart.climb("pipe", fk="euler")
    with pytest.raises(stewart.InputError, match="has no TOML form"):
        stewart.climb({"name": object()})


def test_suspension_equals_the_binary(binary: Bin, tmp_path) -> None:
    out = tmp_path / "out"
    want = binary.json("suspension", "--controller", "pd-predict", "--duration", 3, "--out", out)
    got = stewart.suspension(controller="pd-predict", duration=3)
    assert got.summary == want
    header, rows = read_csv(out / "timeseries.csv")
    assert list(got.timeseries) == header
    for c, name in enumerate(header):
        assert_printed(got.timeseries[name], [r[c] for r in rows], name)
    r = binary.run("suspension", "--controller", "magic")
    with pytest.raises(stewart.InputError) as e:
        stewart.suspension(controller="magic")
    assert str(e.value) == r.stderr.strip().removeprefix("error: ").replace("--controller", "controller")
    with pytest.raises(stewart.InputError, match=r"duration = -1 must be a finite number in \(0, 1e6\] s"):
        stewart.suspension(duration=-1)


def test_suspension_from_a_dict_is_the_file() -> None:
    import tomllib

    d = tomllib.loads((ROOT / "scenarios" / "fast-feed.toml").read_text())
    a = stewart.suspension(d, controller="none", duration=1.0)
    b = stewart.suspension("fast-feed", controller="none", duration=1.0)
    assert {k: v for k, v in a.summary.items()} == b.summary
    np.testing.assert_array_equal(a.timeseries["platform_ex_m"], b.timeseries["platform_ex_m"])


def test_export_mjcf_is_the_binary_output(binary: Bin, tmp_path) -> None:
    r = binary.run("export", "mjcf")
    assert r.returncode == 0
    assert stewart.export_mjcf() == r.stdout
    r = binary.run("export", "mjcf", "--scenario", "fast-feed", "--actuators", "force", "--base", "springs")
    assert stewart.export_mjcf(scenario="fast-feed", actuators="force", base="springs") == r.stdout
    with pytest.raises(stewart.InputError, match=r"kp = -1 must be a finite number in \(0, 1e12\] N/m"):
        stewart.export_mjcf(kp=-1)


def test_mujoco_loads_the_export() -> None:
    mujoco = pytest.importorskip("mujoco")
    g = stewart.Geometry.builtin()
    m = mujoco.MjModel.from_xml_string(stewart.export_mjcf(g))
    assert m.nu == 6
    m2 = mujoco.MjModel.from_xml_string(stewart.export_mjcf(scenario="fast-feed"))
    assert m2.neq >= 6
