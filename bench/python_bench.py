#!/usr/bin/env python3
"""Speed of the Python module (docs/performance.md, docs/python.md).

    PYTHONPATH=build/python /usr/bin/python3 bench/python_bench.py [--n 1024] [--seconds 5]

1. BatchSimulation: n rotor-command flights (the S500 hovering, calm air, IMU noise on, RK4 at
   1 kHz, commands at 500 Hz so each step() call is 2 physics steps per flight), stepped from
   Python with hover commands plus noise; reports physics steps per second = flights x physics
   steps / wall time, including the numpy observation arrays built at every call.
2. Single Simulation stepped from Python, for comparison.
3. rotorftc.run on the 40 s paper scenario (log at 100 Hz) against `rotorftc run --no-plot`.
"""
import argparse
import os
import statistics
import subprocess
import sys
import tempfile
import time

import numpy as np

import rotorftc

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), ".."))
HOVER = {"trajectory.type": "hover", "duration_s": 1000, "log.rate_hz": 0}


def batch(n, threads, seconds):
    b = rotorftc.BatchSimulation(None, n, threads=threads, overrides=HOVER)
    b.reset()
    rng = np.random.default_rng(0)
    # Hover speeds with 1e-6 relative noise: the vehicles stay airborne for the whole
    # measurement (a flight that crashes stops costing anything; the count below uses the
    # flights' own clocks, so it would not be flattered).
    cmds = b.vehicle["hover_speed_rpm"] * (1 + 1e-6 * rng.standard_normal((64, n, b.n_rotors)))
    for k in range(20):  # warm up
        obs, _ = b.step(cmds[k % 64])
    t_start = obs["t_s"].copy()
    calls, t0, c0 = 0, time.perf_counter(), time.process_time()
    while time.perf_counter() - t0 < seconds:
        for k in range(50):
            obs, done = b.step(cmds[k % 64])
        calls += 50
    wall, cpu = time.perf_counter() - t0, time.process_time() - c0
    steps = float(np.sum(np.round((obs["t_s"] - t_start) / b.physics_dt_s)))
    assert not done.any(), "a flight stopped during the measurement"
    return steps / wall, calls, wall, steps / cpu


def single(seconds):
    s = rotorftc.Simulation(None, HOVER)
    s.reset()
    hover = s.vehicle["hover_speed_rpm"]
    calls, t0 = 0, time.perf_counter()
    while time.perf_counter() - t0 < seconds:
        for _ in range(200):
            s.step(hover)
        calls += 200
    wall = time.perf_counter() - t0
    return calls * round(s.dt_s / s.physics_dt_s) / wall


def run_vs_cli(cli, repeats=9):
    """Median wall time of rotorftc.run and of `rotorftc run --no-plot` on the 40 s paper
    scenario (log at 100 Hz), flown alternately `repeats` times each: one flight takes well
    under 0.1 s, so a single pair is at the mercy of the scheduler."""
    path = os.path.join(ROOT, "scenarios/paper/fault50.yaml")
    rotorftc.run(path)  # warm: the first call pays for imports and page faults
    py, c = [], []
    with tempfile.TemporaryDirectory() as tmp:
        for _ in range(repeats):
            t0 = time.perf_counter()
            rotorftc.run(path)
            py.append(time.perf_counter() - t0)
            t0 = time.perf_counter()
            subprocess.run([cli, "run", path, "--out", tmp, "--force", "--no-plot"], check=True,
                           capture_output=True)
            c.append(time.perf_counter() - t0)
    return statistics.median(py), statistics.median(c), (min(py), max(py)), (min(c), max(c))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--n", type=int, default=1024)
    ap.add_argument("--threads", type=int, default=None)
    ap.add_argument("--seconds", type=float, default=5.0)
    ap.add_argument("--cli", default=None)
    a = ap.parse_args()
    cli = a.cli or rotorftc.cli_path()
    print(f"load average before: {os.getloadavg()[0]:.1f} on {os.cpu_count()} cores")
    rate, calls, wall, per_cpu = batch(a.n, a.threads, a.seconds)
    print(f"BatchSimulation n={a.n} threads={a.threads or os.cpu_count()}: "
          f"{rate / 1e6:.2f} M physics steps/s wall ({calls} step() calls in {wall:.2f} s); "
          f"{per_cpu / 1e6:.2f} M physics steps per CPU-second")
    rate1, _, _, per_cpu1 = batch(a.n, 1, a.seconds / 2)
    print(f"BatchSimulation n={a.n} threads=1: {rate1 / 1e6:.2f} M physics steps/s wall; "
          f"{per_cpu1 / 1e6:.2f} M per CPU-second")
    print(f"Simulation (one flight, one step() per control step): {single(a.seconds / 2) / 1e3:.1f} k physics steps/s")
    if os.path.exists(cli):
        py, c, py_range, c_range = run_vs_cli(cli)
        print(f"run(paper fault50, 40 s, log 100 Hz), median of 9: {py * 1e3:.1f} ms "
              f"[{py_range[0] * 1e3:.1f}, {py_range[1] * 1e3:.1f}]; CLI --no-plot: {c * 1e3:.1f} ms "
              f"[{c_range[0] * 1e3:.1f}, {c_range[1] * 1e3:.1f}]; ratio {py / c:.2f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
