#!/usr/bin/env python3
"""Cross-check of the MJCF export and of our kinematics and dynamics against MuJoCo.

For each robot (the built-in climbing robot with the default masses, and the fast-feed
scenario) the `stewart` binary exports three MuJoCo models (position servos on a fixed
base, force actuators on a fixed base, force actuators on a base held by springs) and our
reference numbers (`stewart export mjcf --reference`). Then, with numpy and mujoco only:

* kinematics: MuJoCo's position servos drive the legs from the home pose to our inverse
  kinematics lengths of random poses (gravity off, so that servo compliance does not
  enter) and the mechanism settles; the settled pose of ring 2 is compared with ours;
* accelerations: at our states (joint positions and velocities) and under our leg forces,
  mj_forward's accelerations of ring 2 (and of a spring-held ring 1) are compared with
  ours, both as computed (soft loop closures) and extrapolated to hard constraints;
* trajectories: from the same state under the same constant leg forces, MuJoCo (RK4)
  and our RK4 with projection are compared over the trajectory.

The bounds are stated below (and in docs/mujoco.md); the script prints a table, writes
it to the output directory and exits with status 1 when any deviation exceeds its bound.
"""

import argparse
import json
import math
import os
import subprocess
import sys

import mujoco
import numpy as np

# ---- Bounds -----------------------------------------------------------------------
# Kinematics: settled pose of ring 2 against ours. Both sides solve the same closed
# loops to rounding (deviations about 1e-11), so the bound is 1e-9: a joint misplaced by a
# micrometre in the export fails it (the looser 1e-4 m / 1e-3 rad would not).
KIN_POSITION_M = 1e-9
KIN_ROTATION_RAD = 1e-9
# Accelerations from mj_forward, relative to the part of the ring's acceleration that the
# constraints produce (|qacc - qacc_smooth|). MuJoCo's loop closures are soft: with
# impedance d the constraint forces are regularized by R = (1 - d)/d diag(A), which
# predicts a relative deviation of order (1 - d)/d = 1e-4 at d = 0.9999 (the stiffest
# MuJoCo allows). Bound: ten times that.
ACC_SOFT_RELATIVE = 1e-3
# The same extrapolated to hard constraints (Richardson on (1 - d)/d from d = 0.9999 and
# 0.9998; the remainder is of order ((1 - d)/d)^2 = 1e-8).
ACC_HARD_RELATIVE = 1e-6
# Trajectories: MuJoCo RK4 at 0.1 ms against our RK4 at 2 ms (truncation errors near
# 1e-11 m and 1e-9 m over 0.5 s); in a motion the soft loop closures settle at an offset
# R f / k of order 1e-9 m. Bound: a thousand times that.
TRAJ_POSITION_M = 1e-6
TRAJ_ROTATION_RAD = 1e-6

# ---- MuJoCo settings of the check -------------------------------------------------
SETTLE_RAMP_S = 0.3  # servo targets move from home to the IK lengths (cosine ramp)
SETTLE_TOTAL_S = 3.0  # then hold until this time
RAMP_HOLD_STEPS = 10  # the ramp's targets change every this many steps
IMPEDANCES = (0.9999, 0.9998)
TRAJ_TIMESTEP_S = 1e-4

ROBOTS = {
    "builtin": [],
    "fast-feed": ["--scenario", "fast-feed"],
}


def run(cmd):
    """Runs a command, failing loudly with its stderr."""
    p = subprocess.run(cmd, capture_output=True, text=True)
    if p.returncode != 0:
        sys.exit(f"mujoco-check: {' '.join(cmd)} failed ({p.returncode}): {p.stderr.strip()}")
    return p.stdout


def export(stewart, source, out_dir, name, extra):
    path = os.path.join(out_dir, name)
    run([stewart, "export", "mjcf", *source, *extra, "--out", path])
    return mujoco.MjModel.from_xml_path(path)


def set_state(m, d, joints):
    """Writes our joint state (by joint name) into qpos and qvel."""
    for name, values in joints["qpos"].items():
        a = m.jnt_qposadr[m.joint(name).id]
        d.qpos[a:a + len(values)] = values
    for name, values in joints["qvel"].items():
        a = m.jnt_dofadr[m.joint(name).id]
        d.qvel[a:a + len(values)] = values


def rotation_angle(q1, q2):
    """Angle of the rotation between two unit quaternions [w, x, y, z], rad."""
    w1, v1 = q1[0], np.asarray(q1[1:])
    w2, v2 = q2[0], np.asarray(q2[1:])
    # q1 * conj(q2)
    w = w1 * w2 + v1 @ v2
    v = -w1 * v2 + w2 * v1 - np.cross(v1, v2)
    return 2.0 * math.atan2(np.linalg.norm(v), abs(w))


def slide_positions(m, d):
    return np.array([d.qpos[m.jnt_qposadr[m.joint(f"leg{i + 1}_slide").id]] for i in range(6)])


def check_kinematics(m, cases):
    """Drives the servos to the IK lengths of each pose and compares the settled pose."""
    m.opt.gravity[:] = 0.0
    d = mujoco.MjData(m)
    ring2 = m.body("ring2").id
    dt = m.opt.timestep
    steps = int(round(SETTLE_TOTAL_S / dt))
    rows = []
    for case in cases:
        mujoco.mj_resetData(m, d)
        mujoco.mj_forward(m, d)
        home = slide_positions(m, d)
        target = np.array(case["lengths"])
        ramp = int(round(SETTLE_RAMP_S / dt))
        for k in range(0, ramp, RAMP_HOLD_STEPS):
            s = k / ramp
            d.ctrl[:] = home + (0.5 - 0.5 * math.cos(math.pi * s)) * (target - home)
            mujoco.mj_step(m, d, nstep=RAMP_HOLD_STEPS)
        d.ctrl[:] = target
        mujoco.mj_step(m, d, nstep=max(steps - ramp, 1))
        mujoco.mj_forward(m, d)
        rows.append({
            "position_m": float(np.linalg.norm(d.xpos[ring2] - case["position"])),
            "rotation_rad": rotation_angle(d.xquat[ring2], case["quaternion"]),
            "length_m": float(np.abs(slide_positions(m, d) - target).max()),
            "loop_closure_m": float(np.abs(d.efc_pos).max()) if d.nefc else 0.0,
        })
    return rows


def ring_acceleration(m, d, body, joint, field):
    """Origin and angular acceleration (model frame) of a free ring from qacc-like data."""
    a = m.jnt_dofadr[m.joint(joint).id]
    rot = d.xmat[m.body(body).id].reshape(3, 3)
    x = getattr(d, field)
    return x[a:a + 3].copy(), rot @ x[a + 3:a + 6]


def check_accelerations(m, cases, rings):
    """mj_forward at our states, soft and extrapolated to hard constraints."""
    m.opt.tolerance = 0.0
    m.opt.iterations = 1000
    d = mujoco.MjData(m)
    rows = []
    for case in cases:
        runs = []
        for imp in IMPEDANCES:
            m.eq_solimp[:, 0] = imp
            m.eq_solimp[:, 1] = imp
            set_state(m, d, case["joints"])
            d.ctrl[:] = case["leg_forces"]
            mujoco.mj_forward(m, d)
            runs.append({
                ring: (
                    ring_acceleration(m, d, body, joint, "qacc"),
                    ring_acceleration(m, d, body, joint, "qacc_smooth"),
                )
                for ring, (body, joint) in rings.items()
            })
        e1, e2 = [(1.0 - imp) / imp for imp in IMPEDANCES]
        for ring in rings:
            ours = case[ring]
            for k, key in enumerate(("linear_acceleration", "angular_acceleration")):
                a1 = runs[0][ring][0][k]
                a2 = runs[1][ring][0][k]
                scale = np.linalg.norm(a1 - runs[0][ring][1][k])
                hard = (e2 * a1 - e1 * a2) / (e2 - e1)
                ref = np.array(ours[key])
                rows.append({
                    "ring": ring,
                    "quantity": key.split("_")[0],
                    "magnitude": float(np.linalg.norm(ref)),
                    "constraint_part": float(scale),
                    "soft": float(np.linalg.norm(a1 - ref) / scale),
                    "hard": float(np.linalg.norm(hard - ref) / scale),
                })
    return rows


def check_trajectory(m, traj, rings):
    """Integrates MuJoCo (RK4) from our initial state and compares the ring poses."""
    m.opt.integrator = mujoco.mjtIntegrator.mjINT_RK4
    m.opt.timestep = TRAJ_TIMESTEP_S
    m.eq_solref[:, 0] = 2.0 * TRAJ_TIMESTEP_S
    d = mujoco.MjData(m)
    set_state(m, d, traj["joints"])
    d.ctrl[:] = traj["leg_forces"]
    mujoco.mj_forward(m, d)
    worst = {ring: [0.0, 0.0] for ring in rings}
    for i, t in enumerate(traj["times"]):
        n = int(round((t - d.time) / TRAJ_TIMESTEP_S))
        if n > 0:
            mujoco.mj_step(m, d, nstep=n)
        for ring, (body, _) in rings.items():
            b = m.body(body).id
            ours = traj[ring]
            w = worst[ring]
            w[0] = max(w[0], float(np.linalg.norm(d.xpos[b] - ours["position"][i])))
            w[1] = max(w[1], rotation_angle(d.xquat[b], ours["quaternion"][i]))
    travel = {
        ring: float(np.linalg.norm(np.subtract(traj[ring]["position"][-1], traj[ring]["position"][0])))
        for ring in rings
    }
    return [
        {"ring": ring, "position_m": w[0], "rotation_rad": w[1], "travel_m": travel[ring],
         "duration_s": traj["times"][-1]}
        for ring, w in worst.items()
    ]


def line(cells, widths):
    return "| " + " | ".join(str(c).ljust(w) for c, w in zip(cells, widths)) + " |"


def table(header, rows):
    widths = [max(len(str(r[k])) for r in [header, *rows]) for k in range(len(header))]
    out = [line(header, widths), "|" + "|".join("-" * (w + 2) for w in widths) + "|"]
    out += [line(r, widths) for r in rows]
    return "\n".join(out)


def verdict(value, bound):
    return "ok" if value <= bound else "FAIL"


def check_robot(stewart, name, source, out_dir, seed):
    ref_path = os.path.join(out_dir, "reference.json")
    run([stewart, "export", "mjcf", *source, "--seed", str(seed), "--reference", ref_path,
         "--out", os.path.join(out_dir, "reference-model.xml")])
    with open(ref_path) as f:
        ref = json.load(f)
    position = export(stewart, source, out_dir, "position.xml", ["--actuators", "position"])
    fixed = export(stewart, source, out_dir, "force-fixed.xml", ["--actuators", "force"])
    springs = export(stewart, source, out_dir, "force-springs.xml",
                     ["--actuators", "force", "--base", "springs"])

    rows = []  # (robot, check, measured, bound, verdict)
    kin = check_kinematics(position, ref["kinematics"])
    worst_p = max(r["position_m"] for r in kin)
    worst_r = max(r["rotation_rad"] for r in kin)
    rows.append((name, f"kinematics, {len(kin)} poses: ring 2 position (m)",
                 f"{worst_p:.2e}", f"{KIN_POSITION_M:.0e}", verdict(worst_p, KIN_POSITION_M)))
    rows.append((name, f"kinematics, {len(kin)} poses: ring 2 rotation (rad)",
                 f"{worst_r:.2e}", f"{KIN_ROTATION_RAD:.0e}", verdict(worst_r, KIN_ROTATION_RAD)))

    ring2 = {"ring2": ("ring2", "ring2_free")}
    both = {"ring2": ("ring2", "ring2_free"), "ring1": ("ring1", "ring1_free")}
    details = {"kinematics": kin}
    for base, model, rings in (("fixed", fixed, ring2), ("springs", springs, both)):
        acc = check_accelerations(model, ref[base]["states"], rings)
        details[f"accelerations_{base}"] = acc
        n = len(ref[base]["states"])
        for ring in rings:
            for qty in ("linear", "angular"):
                sel = [r for r in acc if r["ring"] == ring and r["quantity"] == qty]
                soft = max(r["soft"] for r in sel)
                hard = max(r["hard"] for r in sel)
                what = f"{base} base, {n} states: {ring} {qty} acceleration"
                rows.append((name, what + ", soft (rel.)", f"{soft:.2e}",
                             f"{ACC_SOFT_RELATIVE:.0e}", verdict(soft, ACC_SOFT_RELATIVE)))
                rows.append((name, what + ", hard limit (rel.)", f"{hard:.2e}",
                             f"{ACC_HARD_RELATIVE:.0e}", verdict(hard, ACC_HARD_RELATIVE)))
        traj = check_trajectory(model, ref[base]["trajectory"], rings)
        details[f"trajectory_{base}"] = traj
        for r in traj:
            what = f"{base} base, {r['duration_s']:.2f} s trajectory ({r['travel_m']:.3f} m): {r['ring']}"
            rows.append((name, what + " position (m)", f"{r['position_m']:.2e}",
                         f"{TRAJ_POSITION_M:.0e}", verdict(r["position_m"], TRAJ_POSITION_M)))
            rows.append((name, what + " rotation (rad)", f"{r['rotation_rad']:.2e}",
                         f"{TRAJ_ROTATION_RAD:.0e}", verdict(r["rotation_rad"], TRAJ_ROTATION_RAD)))
    return rows, details


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--stewart", default="target/release/stewart", help="the stewart binary")
    parser.add_argument("--out", default="target/mujoco-check", help="working directory")
    parser.add_argument("--seed", type=int, default=5, help="seed of the reference cases")
    parser.add_argument("--robot", choices=sorted(ROBOTS), action="append",
                        help="robot to check (repeatable; default: all)")
    args = parser.parse_args()
    robots = args.robot or list(ROBOTS)
    rows, details = [], {}
    for name in robots:
        out_dir = os.path.join(args.out, name)
        os.makedirs(out_dir, exist_ok=True)
        r, det = check_robot(args.stewart, name, ROBOTS[name], out_dir, args.seed)
        rows += r
        details[name] = det
    text = (f"MuJoCo {mujoco.__version__}, seed {args.seed}\n\n"
            + table(("robot", "check", "max deviation", "bound", ""), rows))
    print(text)
    failed = [r for r in rows if r[4] != "ok"]
    os.makedirs(args.out, exist_ok=True)
    with open(os.path.join(args.out, "deviations.md"), "w") as f:
        f.write(text + "\n")
    with open(os.path.join(args.out, "deviations.json"), "w") as f:
        json.dump({"mujoco": mujoco.__version__, "seed": args.seed, "rows": rows,
                   "details": details}, f, indent=1)
    if failed:
        print(f"mujoco-check: {len(failed)} deviation(s) beyond their bound", file=sys.stderr)
        return 1
    print("mujoco-check: all deviations within their bounds")
    return 0


if __name__ == "__main__":
    sys.exit(main())
