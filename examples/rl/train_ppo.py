#!/usr/bin/env python3
"""Trains a PPO policy on rotorftc's vector environment (docs/python.md, "Learning").

  PYTHONPATH=build/python /usr/bin/python3 examples/rl/train_ppo.py --task hover --out out/rl
  PYTHONPATH=build/python /usr/bin/python3 examples/rl/train_ppo.py --task residual --out out/rl

hover:    action_type thrust_rates (collective thrust and body rates through the INDI inner
          loop, rate limit 2 rad/s), the healthy vehicle holding the hover point 10 m up.
residual: ftc_indi as the expert, the policy adds residual_scale x its action to ftc_indi's
          rotor commands; 50-100 % loss of a random rotor at 0.5-2 s; ESC telemetry on (ftc_indi
          measures the speeds flown); every 25 updates the deterministic policy is flown over
          100 validation draws (seed 777) and the best checkpoint, the initial one included, is
          kept (OUT/residual_validation.csv; OUT/residual_last.pt is the last).
The policy acts at 50 Hz (action_repeat 10 control periods of 2 ms) and sees the truth
observation (no estimator or sensor delay). Writes OUT/<task>.pt (the agent) and
OUT/<task>_curve.csv (env steps, wall s, mean reward per policy step, episodes ended,
terminations per update). evaluate.py compares the result with the baselines.
"""
import argparse
import copy
import csv
import os
import sys
import time

import numpy as np
import torch

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from ppo import Config, evaluate, train  # noqa: E402


class Validation:
    """Checkpoint selection on a validation set of fault draws (environment seed val_seed, which
    evaluate.py's draws never use): the initial policy (update 0) and every `every` updates
    are flown deterministically over `episodes` 10 s draws; the best (most survivors, then the
    lowest mean settled error of the survivors) is kept."""

    def __init__(self, cfg, every, episodes, seed):
        self.cfg, self.every, self.episodes, self.seed = cfg, every, episodes, seed
        self.rows, self.best, self.best_key, self.t0 = [], None, None, time.time()

    def __call__(self, update, agent, env_steps):
        if update % self.every:
            return
        t = time.time()
        surv, settled, _ = evaluate(self.cfg, agent.act, self.episodes, self.seed)
        mean = float(np.mean(settled[surv])) if surv.any() else float("inf")
        key = (-int(surv.sum()), mean)
        if self.best_key is None or key < self.best_key:
            self.best_key, self.best = key, (update, copy.deepcopy(agent.state_dict()))
        self.rows.append((update, env_steps, time.time() - self.t0, int(surv.sum()), mean,
                          float(np.max(settled[surv])) if surv.any() else float("nan")))
        print(f"validation (seed {self.seed}): update {update:4d}  survived {surv.sum()}/"
              f"{len(surv)}  settled mean {mean:.4f} m  ({time.time() - t:.1f} s)", flush=True)


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    p.add_argument("--task", choices=["hover", "residual"], default="hover")
    p.add_argument("--out", default="out/rl")
    p.add_argument("--seconds", type=float, default=None, help="training budget (wall s)")
    p.add_argument("--num-envs", type=int, default=None)
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--threads", type=int, default=2)
    p.add_argument("--val-every", type=int, default=None,
                   help="validate every N updates and keep the best (residual default 25; 0: "
                        "no validation, keep the last policy)")
    p.add_argument("--val-seed", type=int, default=777,
                   help="environment seed of the validation draws (evaluate.py uses 12345 and "
                        "54321)")
    p.add_argument("--val-episodes", type=int, default=100)
    p.add_argument("--set", action="append", default=[], metavar="FIELD=VALUE",
                   help="a Config field of ppo.py, e.g. --set lr=3e-4 (repeatable)")
    a = p.parse_args()
    cfg = Config(task=a.task, seed=a.seed, threads=a.threads)
    if a.task == "residual":
        # whole 10 s episodes, a small residual; the policy starts as ftc_indi (docs/python.md,
        # "Learning: PPO", for what each setting is and what was tried)
        cfg.lr, cfg.init_log_std, cfg.num_envs, cfg.steps, cfg.duration_s = 3e-4, -1.6, 128, 32, 10.0
        cfg.residual_scale, cfg.reward, cfg.yaw_features = 0.05, "linear", True
        cfg.telemetry_hz, cfg.prev_action_scale = 500.0, 0.0
    if a.seconds is not None:
        cfg.seconds = a.seconds
    if a.num_envs is not None:
        cfg.num_envs = a.num_envs
    for kv in a.set:
        key, _, value = kv.partition("=")
        if not hasattr(cfg, key) or key in ("extra", "init_bias"):
            p.error(f"--set {kv}: expected FIELD=VALUE with a numeric field of ppo.Config")
        kind = type(getattr(cfg, key))
        setattr(cfg, key, value in ("1", "true", "True") if kind is bool else kind(value))
    if a.val_seed in (12345, 54321):
        p.error("--val-seed: 12345 and 54321 are evaluate.py's draws")
    every = a.val_every if a.val_every is not None else (25 if a.task == "residual" else 0)
    os.makedirs(a.out, exist_ok=True)
    val = Validation(cfg, every, a.val_episodes, a.val_seed) if every > 0 else None
    agent, curve = train(cfg, on_update=val)
    saved = {"config": cfg.__dict__, "state": agent.state_dict(), "updates": len(curve),
             "env_steps": curve[-1][0] if curve else 0,
             "wall_s": curve[-1][1] if curve else 0.0}
    torch.save(dict(saved, selected_update=len(curve)),
               os.path.join(a.out, f"{a.task}_last.pt"))
    if val is not None:
        update, state = val.best
        saved.update(state=state, selected_update=update, val_seed=a.val_seed)
        print(f"selected on validation: update {update} (survived {-val.best_key[0]}, settled "
              f"mean {val.best_key[1]:.4f} m){'  = the initial policy, ftc_indi alone' if update == 0 else ''}")
        with open(os.path.join(a.out, f"{a.task}_validation.csv"), "w", newline="") as f:
            w = csv.writer(f)
            w.writerow(["update", "env_steps", "wall_s", "survived", "settled_mean_m",
                        "settled_max_m"])
            w.writerows(val.rows)
    torch.save(saved, os.path.join(a.out, f"{a.task}.pt"))
    with open(os.path.join(a.out, f"{a.task}_curve.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["env_steps", "wall_s", "mean_reward_per_step", "episodes_ended",
                    "terminated", "mean_episode_return"])
        w.writerows(curve)
    print(f"wrote {a.out}/{a.task}.pt and {a.task}_curve.csv ({len(curve)} updates, "
          f"{curve[-1][1]:.0f} s)")


if __name__ == "__main__":
    main()
