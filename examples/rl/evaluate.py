#!/usr/bin/env python3
"""Evaluates the policies train_ppo.py wrote against the baselines, over the same 100 draws
(the environments' seed is fixed), and prints the comparison table (docs/python.md).

  PYTHONPATH=build/python /usr/bin/python3 examples/rl/evaluate.py --out out/rl

hover:    the trained thrust_rates policy against zero actions (hover thrust, no rates), the
          healthy vehicle; success = the full 10 s without termination.
residual: the trained residual policy on ftc_indi against ftc_indi alone (residual 0), 50-100 %
          loss of a random rotor at 0.5-2 s.
Settled error: mean |p - p_ref| over the last 5 s of the episodes that survived (m); the
policies see the truth observation, with no delay, at 50 Hz.
"""
import argparse
import os
import sys

import numpy as np
import torch

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from ppo import Agent, Config, evaluate  # noqa: E402


def load(path):
    saved = torch.load(path)
    cfg = Config(**saved["config"])
    state = saved["state"]
    obs_size = state["obs_scale"].shape[0]
    act_size = state["log_std"].shape[0]
    agent = Agent(obs_size, act_size, cfg.hidden, cfg.init_log_std)
    agent.load_state_dict(state)
    return cfg, agent


def row(name, survived, settled):
    ok = settled[survived]
    err = f"{np.mean(ok):.3f} [{np.min(ok):.3f}, {np.max(ok):.3f}]" if len(ok) else "-"
    return f"| {name} | {survived.sum()}/{len(survived)} | {err} |"


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    p.add_argument("--out", default="out/rl")
    p.add_argument("--episodes", type=int, default=100)
    p.add_argument("--seed", type=int, default=12345)
    a = p.parse_args()
    print("| policy | survived 10 s | settled error (m), mean [range] |")
    print("|---|---|---|")
    for task, baseline in (("hover", "zero action (hover thrust, no rates)"),
                           ("residual", "ftc_indi alone")):
        path = os.path.join(a.out, f"{task}.pt")
        if not os.path.exists(path):
            print(f"| {task}: {path} missing (train_ppo.py --task {task}) | | |")
            continue
        cfg, agent = load(path)
        s0, e0, _ = evaluate(cfg, None, a.episodes, a.seed)
        s1, e1, _ = evaluate(cfg, agent.act, a.episodes, a.seed)
        print(row(f"{task}: {baseline}", s0, e0))
        print(row(f"{task}: PPO ({cfg.task}, {cfg.seconds:.0f} s budget)", s1, e1))


if __name__ == "__main__":
    main()
