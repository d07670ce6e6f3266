#!/usr/bin/env python3
"""The same robots in Watchmaker and in MuJoCo, side by side, at matched honesty.

For each genome file: `watchmaker export --mjcf` writes its MuJoCo model, and
`watchmaker effort --solver rule` runs it alone (adopted, it is robot 1 of generation 1) in Watchmaker for the given seconds. MuJoCo
then runs the model with the oscillator's square wave (each hinge's servo towards -pi/3 for
3 s, then +pi/3, from t = 5 s; every third hinge inverted) at timesteps of 1/60 s, 1/120 s,
... with MuJoCo's default soft stops and with stiff ones (`solreflimit` at twice the
timestep, the least MuJoCo advises, and `solimplimit` 0.99 to 0.999), and keeps the
cheapest run in which every hinge stays within 0.05 rad of its stops, the tolerance past
which Watchmaker flags a robot. It prints, per robot, microseconds of wall
time per 1/60 s of motion in each engine, how far past a stop each let a hinge go, and how
far each robot went from t = 5 s.

    pip install mujoco
    cargo build --release
    python3 scripts/mujoco_compare.py GENOME... [--seconds 20] [--json FILE]

Only MuJoCo's stepping is timed (`mj_step`, one thread); Watchmaker's time is its world's
whole step, controller and checks included, as `effort` measures it.
"""

import argparse
import json
import math
import os
import subprocess
import sys
import tempfile
import time

import mujoco

LIMIT_RAD = math.pi / 3
TOLERANCE_RAD = 0.05
SETTLE_S = 5.0
CYCLE_S = 6.0
TIMESTEPS = [1 / 60, 1 / 120, 1 / 240, 1 / 480, 1 / 960, 1 / 1920]
STOPS = ["default", "stiff"]


def square_wave(t, hinge):
    """The oscillator's target for hinge `hinge` (birth order) at time t."""
    if t < SETTLE_S:
        return 0.0
    target = -LIMIT_RAD if (t - SETTLE_S) % CYCLE_S < CYCLE_S / 2 else LIMIT_RAD
    return -target if hinge % 3 == 2 else target


def watchmaker_run(binary, genome, seconds):
    """Watchmaker's own run of the robot: `effort`'s row for it at the rule."""
    out = subprocess.run(
        [binary, "effort", genome, "--robot", "1.1", "--seconds", str(seconds),
         "--solver", "rule", "--json"],
        check=True, capture_output=True, text=True).stdout
    row = json.loads(out)[0]
    return {
        "blocks": row["blocks"],
        "joints": row["joints"],
        "solver": row["solver"],
        "us_per_step": row["wall_ms"] * 1e3 / (seconds * 60),
        "stop_excess_rad": row["worst_stop_excess_rad"],
        "distance_m": row["displacement_m"],
    }


def mujoco_run(path, seconds, timestep, stops):
    """The model alone for `seconds` at `timestep`, its stops MuJoCo's default or stiff:
    wall time, worst stop excess, distance."""
    model = mujoco.MjModel.from_xml_path(path)
    model.opt.timestep = timestep
    if stops == "stiff":
        for j in range(model.njnt):
            model.jnt_solref[j] = [2 * timestep, 1.0]
            model.jnt_solimp[j][:3] = [0.99, 0.999, 0.001]
    data = mujoco.MjData(model)
    hinges = [j for j in range(model.njnt) if model.jnt_type[j] == mujoco.mjtJoint.mjJNT_HINGE]
    addresses = [model.jnt_qposadr[j] for j in hinges]
    servos = [int(mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_ACTUATOR, a).split("_")[1])
              for a in range(model.nu)]
    root = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, "segment_0")
    steps = round(seconds / timestep)
    settle_step = round(SETTLE_S / timestep)
    worst, start, wall = 0.0, None, 0.0
    for step in range(steps):
        t = step * timestep
        for a, hinge in enumerate(servos):
            data.ctrl[a] = square_wave(t, hinge)
        began = time.perf_counter()
        mujoco.mj_step(model, data)
        wall += time.perf_counter() - began
        for q in addresses:
            worst = max(worst, abs(data.qpos[q]) - LIMIT_RAD)
        if step + 1 == settle_step:
            start = data.subtree_com[root][:2].copy()
    end = data.subtree_com[root][:2]
    distance = math.dist(start, end) if start is not None else 0.0
    return {
        "timestep_s": timestep,
        "stops": stops,
        "us_per_step": wall * 1e6 / (seconds * 60),
        "stop_excess_rad": max(worst, 0.0),
        "distance_m": distance,
        "stable": bool(all(math.isfinite(v) for v in data.qpos)),
    }


def honest_mujoco(path, seconds):
    """MuJoCo's cheapest run, of the timesteps and stops tried from the largest timestep
    down, that keeps the hinges within the tolerance."""
    tried, held = [], []
    for timestep in TIMESTEPS:
        for stops in STOPS:
            run = mujoco_run(path, seconds, timestep, stops)
            tried.append(run)
            if run["stable"] and run["stop_excess_rad"] <= TOLERANCE_RAD:
                held.append(run)
        if held:
            return min(held, key=lambda r: r["us_per_step"]), tried
    return None, tried


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("genomes", nargs="+")
    parser.add_argument("--seconds", type=float, default=20.0)
    parser.add_argument("--watchmaker", default=os.path.join("target", "release", "watchmaker"),
                        help="the watchmaker binary (default target/release/watchmaker)")
    parser.add_argument("--json", help="also write every run as JSON here")
    args = parser.parse_args()
    rows = []
    print("robot | blocks | joints | watchmaker us/step | past stop | distance | "
          "MuJoCo timestep | us/step | past stop | distance | MuJoCo / ours")
    with tempfile.TemporaryDirectory() as folder:
        for genome in args.genomes:
            ours = watchmaker_run(args.watchmaker, genome, args.seconds)
            written = subprocess.run(
                [args.watchmaker, "export", genome, "--out", folder, "--mjcf"],
                check=True, capture_output=True, text=True).stdout.strip()
            theirs, tried = honest_mujoco(written, args.seconds)
            rows.append({"genome": genome, "watchmaker": ours, "mujoco": theirs, "tried": tried})
            name = os.path.basename(genome)
            if theirs is None:
                print(f"{name} | {ours['blocks']} | {ours['joints']} | {ours['us_per_step']:.0f} | "
                      f"{ours['stop_excess_rad']:.3f} | {ours['distance_m']:.3f} | "
                      f"none of {len(tried)} held (best {min(t['stop_excess_rad'] for t in tried):.3f} rad "
                      f"past a stop) | | | |")
                continue
            print(f"{name} | {ours['blocks']} | {ours['joints']} | {ours['us_per_step']:.0f} | "
                  f"{ours['stop_excess_rad']:.3f} | {ours['distance_m']:.3f} | "
                  f"1/{round(1 / theirs['timestep_s'])} s, {theirs['stops']} stops | "
                  f"{theirs['us_per_step']:.0f} | "
                  f"{theirs['stop_excess_rad']:.3f} | {theirs['distance_m']:.3f} | "
                  f"{theirs['us_per_step'] / ours['us_per_step']:.2f}")
            sys.stdout.flush()
    if args.json:
        with open(args.json, "w") as f:
            json.dump(rows, f, indent=1)


if __name__ == "__main__":
    main()
