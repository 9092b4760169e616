#!/usr/bin/env python3
"""Env steps per second of rotorftc's learning environments (docs/python.md, "Learning
environments: speed"): RotorFailureEnv and VectorRotorFailureEnv(n), each action type, actions
held at the healthy hover (no vector episode ends while measured; the single environment, which
flies longer, is reset when its hover on rates alone has drifted 5 m; a step is one control
period, 2 physics steps), the observation, reward and infos included.

  PYTHONPATH=build/python /usr/bin/python3 bench/env_bench.py [--n 1024 4096] [--seconds 3]
"""
import argparse
import os
import time

import numpy as np

from rotorftc.envs import ACTION_TYPES, DEFAULT_OVERRIDES, RotorFailureEnv, VectorRotorFailureEnv


def rate(env, action, seconds, per_step):
    env.reset(seed=0)
    env.step(action)
    single = isinstance(env, RotorFailureEnv)
    k, t0 = 0, time.perf_counter()
    c0 = time.process_time()
    while time.perf_counter() - t0 < seconds:
        out = env.step(action)
        k += 1
        if single and (out[2] or out[3]):  # a long hover on rates alone drifts 5 m away
            env.reset()
    wall = time.perf_counter() - t0
    return k * per_step / wall, (time.process_time() - c0) / wall


class _Raw:
    def __init__(self, fn):
        self.fn = fn

    def reset(self, seed=None):
        pass

    def step(self, _):
        self.fn()


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--n", type=int, nargs="+", default=[1024, 4096])
    p.add_argument("--seconds", type=float, default=3.0)
    p.add_argument("--threads", type=int, default=None)
    a = p.parse_args()
    over = dict(DEFAULT_OVERRIDES, duration_s=1000.0)
    print(f"load average before: {os.getloadavg()[0]:.2f} (cores: {os.cpu_count()})")
    print("| environment | action_type | env steps/s (wall) | CPU cores used | env steps per CPU-second |")
    print("|---|---|---|---|---|")
    for at in ACTION_TYPES:
        kw = dict(action_type=at, loss_range=(0.0, 0.0), overrides=over)
        env = RotorFailureEnv(**kw)
        r, cpu = rate(env, env.hover_action, a.seconds, 1)
        print(f"| RotorFailureEnv | {at} | {r / 1e3:.1f} k | {cpu:.2f} | {r / cpu / 1e3:.1f} k |",
              flush=True)
        for n in a.n:
            venv = VectorRotorFailureEnv(n, threads=a.threads, **kw)
            act = np.tile(venv.hover_action, (n, 1)).astype(np.float32)
            r, cpu = rate(venv, act, a.seconds, n)
            print(f"| VectorRotorFailureEnv({n}) | {at} | {r / 1e6:.2f} M | {cpu:.2f} | "
                  f"{r / cpu / 1e6:.2f} M |", flush=True)
    # The same flights without the environment (BatchSimulation.step / step_setpoints alone), at
    # the same time: the share of the environment's own work (observation, reward, infos).
    for at in ("rotor_speed", "thrust_rates"):
        for n in a.n:
            venv = VectorRotorFailureEnv(n, threads=a.threads, action_type=at,
                                         loss_range=(0.0, 0.0), overrides=over)
            venv.reset(seed=0)
            b = venv._batch
            if at == "rotor_speed":
                cmd = np.tile(b.vehicle["hover_speed_rpm"], (n, 1))
                raw = _Raw(lambda: b.step(cmd))
            else:
                sp = np.tile([venv.hover_thrust_N, 0.0, 0.0, 0.0], (n, 1))
                raw = _Raw(lambda: b.step_setpoints(sp))
            r, cpu = rate(raw, None, a.seconds, n)
            print(f"| BatchSimulation({n}) alone | {at} | {r / 1e6:.2f} M | {cpu:.2f} | "
                  f"{r / cpu / 1e6:.2f} M |", flush=True)
    print(f"load average after: {os.getloadavg()[0]:.2f}")


if __name__ == "__main__":
    main()
