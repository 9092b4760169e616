#!/usr/bin/env python3
"""Evaluates the policies train_ppo.py wrote against the baselines, over the same 100 draws
(the environments' seed is fixed), and prints the comparison table (docs/python.md).

  PYTHONPATH=build/python /usr/bin/python3 examples/rl/evaluate.py --out out/rl

hover:    the trained thrust_rates policy against zero actions (hover thrust, no rates), the
          healthy vehicle; success = the full 10 s without termination.
residual: the trained residual policy on ftc_indi against ftc_indi alone (residual 0), 50-100 %
          loss of a random rotor at 0.5-2 s.
Errors over the episodes that survived: mean |p - p_ref| over the last 5 s (settled) and over
all 10 s (m), mean [range] over the episodes. The policies see the truth observation, with no
delay, at 50 Hz (each action held for 10 control periods); ftc_indi sees its own observation
(the truth estimator) at 500 Hz.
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


def stat(x):
    return f"{np.mean(x):.4f} [{np.min(x):.4f}, {np.max(x):.4f}]" if len(x) else "-"


def row(name, survived, settled, whole):
    return (f"| {name} | {survived.sum()}/{len(survived)} | {stat(settled[survived])} | "
            f"{stat(whole[survived])} |")


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    p.add_argument("--out", default="out/rl")
    p.add_argument("--episodes", type=int, default=100)
    p.add_argument("--seed", type=int, default=12345)
    a = p.parse_args()
    print("| policy | survived 10 s | settled error, last 5 s (m), mean [range] | "
          "mean error, whole episode (m) |")
    print("|---|---|---|---|")
    for task, baseline in (("hover", "zero action (hover thrust, no rates)"),
                           ("residual", "ftc_indi alone")):
        path = os.path.join(a.out, f"{task}.pt")
        if not os.path.exists(path):
            print(f"| {task}: {path} missing (train_ppo.py --task {task}) | | |")
            continue
        cfg, agent = load(path)
        print(row(f"{task}: {baseline}", *evaluate(cfg, None, a.episodes, a.seed)), flush=True)
        print(row(f"{task}: PPO ({cfg.seconds:.0f} s budget)",
                  *evaluate(cfg, agent.act, a.episodes, a.seed)), flush=True)


if __name__ == "__main__":
    main()
