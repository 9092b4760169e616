#!/usr/bin/env python3
"""Evaluates the policies train_ppo.py wrote against the baselines, over the same 100 draws
(the environments' seed is fixed), and prints the comparison table (docs/python.md).

  PYTHONPATH=build/python /usr/bin/python3 examples/rl/evaluate.py --out out/rl
  PYTHONPATH=build/python /usr/bin/python3 examples/rl/evaluate.py --out out/rl \
      --task residual --seed 12345 --seed 54321 --draws out/rl/draws.csv

hover:    the trained thrust_rates policy against zero actions (hover thrust, no rates), the
          healthy vehicle; success = the full 10 s without termination.
residual: the trained residual policy on ftc_indi against ftc_indi alone (residual 0), 50-100 %
          loss of a random rotor at 0.5-2 s.
Errors over the episodes that survived: mean |p - p_ref| over the last 5 s (settled) and over
all 10 s (m), mean [range] over the episodes. The policies see the truth observation, with no
delay, at 50 Hz (each action held for 10 control periods); ftc_indi sees its own observation
(the truth estimator) at 500 Hz.
The draws: environment seed 12345 (the evaluation set) and 54321 (the second set); train_ppo.py
selects its residual checkpoint on seed 777 (validation) and refuses these two.
--draws writes every draw's fault and settled error per policy (CSV).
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
    state = saved.pop("state")
    obs_size = state["obs_scale"].shape[0]
    act_size = state["log_std"].shape[0]
    agent = Agent(obs_size, act_size, cfg.hidden, cfg.init_log_std, cfg.yaw_features)
    agent.load_state_dict(state)
    return cfg, agent, saved


def stat(x):
    return f"{np.mean(x):.4f} [{np.min(x):.4f}, {np.max(x):.4f}]" if len(x) else "-"


def row(name, seed, survived, settled, whole):
    return (f"| {name} | {len(survived)} ({seed}) | {survived.sum()}/{len(survived)} | {stat(settled[survived])} | "
            f"{stat(whole[survived])} |")


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    p.add_argument("--out", default="out/rl")
    p.add_argument("--episodes", type=int, default=100)
    p.add_argument("--seed", type=int, action="append", default=None,
                   help="environment seed of the draws (repeatable; default 12345)")
    p.add_argument("--task", choices=["hover", "residual"], action="append", default=None)
    p.add_argument("--draws", default=None, help="CSV of every draw (fault, settled error)")
    a = p.parse_args()
    seeds = a.seed or [12345]
    print("| policy | draws (seed) | survived 10 s | settled error, last 5 s (m), mean [range] | "
          "mean error, whole episode (m) |")
    print("|---|---|---|---|---|")
    rows = []
    for task, baseline in (("hover", "zero action (hover thrust, no rates)"),
                           ("residual", "ftc_indi alone")):
        if a.task and task not in a.task:
            continue
        path = os.path.join(a.out, f"{task}.pt")
        if not os.path.exists(path):
            print(f"| {task}: {path} missing (train_ppo.py --task {task}) | | | |")
            continue
        cfg, agent, saved = load(path)
        what = (f"PPO ({cfg.seconds:.0f} s budget, {saved.get('updates', '?')} updates, "
                f"{saved.get('env_steps', '?')} env steps, selected update "
                f"{saved.get('selected_update', '?')})")
        for seed in seeds:
            for name, policy in ((baseline, None), (what, agent.act)):
                res = evaluate(cfg, policy, a.episodes, seed, faults=True)
                print(row(f"{task}: {name}", seed, *res[:3]), flush=True)
                rows.append((task, name, seed, res))
    if a.draws:
        import csv
        with open(a.draws, "w", newline="") as f:
            w = csv.writer(f)
            w.writerow(["task", "policy", "seed", "draw", "rotor", "loss", "t_start_s",
                        "survived", "settled_m", "whole_m"])
            for task, name, seed, (surv, settled, whole, faults) in rows:
                for i in range(len(surv)):
                    w.writerow([task, name, seed, i, int(faults["rotor"][i]),
                                f"{faults['loss'][i]:.4f}", f"{faults['t_start_s'][i]:.3f}",
                                int(surv[i]), f"{settled[i]:.5f}", f"{whole[i]:.5f}"])


if __name__ == "__main__":
    main()
