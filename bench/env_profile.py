#!/usr/bin/env python3
"""A fixed number of VectorRotorFailureEnv steps at the healthy hover (as bench/env_bench.py),
for valgrind: instructions per env step are the difference of two runs (--steps S and 2S)
divided by S n, so start-up cancels. Prints CPU microseconds per env step too.

  valgrind --tool=callgrind --callgrind-out-file=cg.%p PYTHONPATH=build/python \
    /usr/bin/python3 bench/env_profile.py --n 1024 --steps 20 --action-type rotor_speed
"""
import argparse
import time

import numpy as np

from rotorftc.envs import DEFAULT_OVERRIDES, VectorRotorFailureEnv


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--n", type=int, default=1024)
    p.add_argument("--steps", type=int, default=20)
    p.add_argument("--threads", type=int, default=1)
    p.add_argument("--action-type", default="rotor_speed")
    p.add_argument("--rounds", type=int, default=1)
    a = p.parse_args()
    over = dict(DEFAULT_OVERRIDES, duration_s=1000.0)
    venv = VectorRotorFailureEnv(a.n, threads=a.threads, action_type=a.action_type,
                                 loss_range=(0.0, 0.0), overrides=over)
    act = np.tile(venv.hover_action, (a.n, 1)).astype(np.float32)
    venv.reset(seed=0)
    venv.step(act)
    best = float("inf")
    for _ in range(a.rounds):
        c0 = time.process_time()
        for _ in range(a.steps):
            venv.step(act)
        best = min(best, (time.process_time() - c0) / (a.steps * a.n) * 1e6)
    print(f"{a.action_type} n={a.n} threads={a.threads}: best CPU {best:.3f} us per env step")


if __name__ == "__main__":
    main()
