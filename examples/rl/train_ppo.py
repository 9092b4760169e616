#!/usr/bin/env python3
"""Trains a PPO policy on rotorftc's vector environment (docs/python.md, "Learning").

  PYTHONPATH=build/python /usr/bin/python3 examples/rl/train_ppo.py --task hover --out out/rl
  PYTHONPATH=build/python /usr/bin/python3 examples/rl/train_ppo.py --task residual --out out/rl

hover:    action_type thrust_rates (collective thrust and body rates through the INDI inner
          loop, rate limit 2 rad/s), the healthy vehicle holding the hover point 10 m up.
residual: ftc_indi as the expert, the policy adds residual_scale x its action to ftc_indi's
          rotor commands; 50-100 % loss of a random rotor at 0.5-2 s.
The policy acts at 50 Hz (action_repeat 10 control periods of 2 ms) and sees the truth
observation (no estimator or sensor delay). Writes OUT/<task>.pt (the agent) and
OUT/<task>_curve.csv (env steps, wall s, mean reward per policy step, episodes ended,
terminations per update). evaluate.py compares the result with the baselines.
"""
import argparse
import csv
import os
import sys

import torch

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from ppo import Config, train  # noqa: E402


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    p.add_argument("--task", choices=["hover", "residual"], default="hover")
    p.add_argument("--out", default="out/rl")
    p.add_argument("--seconds", type=float, default=None, help="training budget (wall s)")
    p.add_argument("--num-envs", type=int, default=None)
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--threads", type=int, default=2)
    p.add_argument("--set", action="append", default=[], metavar="FIELD=VALUE",
                   help="a Config field of ppo.py, e.g. --set lr=3e-4 (repeatable)")
    a = p.parse_args()
    cfg = Config(task=a.task, seed=a.seed, threads=a.threads)
    if a.task == "residual":
        # whole 10 s episodes (the settled spinning hover is where ftc_indi can be improved),
        # a small residual and slow steps: the policy starts as ftc_indi and must not lose it
        cfg.lr, cfg.init_log_std, cfg.num_envs, cfg.duration_s = 1e-4, -1.6, 64, 10.0
        cfg.residual_scale = 0.05
    if a.seconds is not None:
        cfg.seconds = a.seconds
    if a.num_envs is not None:
        cfg.num_envs = a.num_envs
    for kv in a.set:
        key, _, value = kv.partition("=")
        if not hasattr(cfg, key) or key in ("extra", "init_bias"):
            p.error(f"--set {kv}: expected FIELD=VALUE with a numeric field of ppo.Config")
        setattr(cfg, key, type(getattr(cfg, key))(value))
    os.makedirs(a.out, exist_ok=True)
    agent, curve = train(cfg)
    torch.save({"config": cfg.__dict__, "state": agent.state_dict()},
               os.path.join(a.out, f"{a.task}.pt"))
    with open(os.path.join(a.out, f"{a.task}_curve.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["env_steps", "wall_s", "mean_reward_per_step", "episodes_ended",
                    "terminated", "mean_episode_return"])
        w.writerows(curve)
    print(f"wrote {a.out}/{a.task}.pt and {a.task}_curve.csv ({len(curve)} updates, "
          f"{curve[-1][1]:.0f} s)")


if __name__ == "__main__":
    main()
