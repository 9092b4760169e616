"""examples/rl/ppo.py learns: about 30 s of PPO (fixed seeds, one torch thread, one simulation
thread) on the thrust_rates hover task from a policy that starts 15 % short of the hover thrust
(so it sinks away from the target) raises the mean reward per step by at least 0.1 (of 1 for an
alive step at the target, 0.5 at 1 m). Skipped without python3-torch."""
import os
import sys

import numpy as np
import pytest

torch = pytest.importorskip("torch")
sys.path.insert(0, os.path.join(os.environ.get("ROTORFTC_SOURCE_DIR", "."), "examples", "rl"))
from ppo import Config, make_env, train  # noqa: E402


def test_ppo_raises_the_return_of_a_sinking_policy():
    cfg = Config(task="hover", num_envs=32, steps=50, duration_s=2.0, seconds=1e9,
                 max_updates=30, threads=1, seed=3, lr=1e-3, init_log_std=-1.6, init_bias=(-0.15, 0.0, 0.0, 0.0))
    agent, curve = train(cfg, log=lambda *_: None)
    r = np.array([c[2] for c in curve])
    assert len(r) == 30
    # the initial policy: 0.15 g down, about 1 m below after 2 s: reward/step ~0.6-0.75
    assert r[0] < 0.85
    assert r[-5:].mean() > r[0] + 0.1, r
    # what it learned is the thrust: the mean action at the start state is above -0.15
    obs, _ = make_env(cfg).reset(seed=0)
    assert agent.act(obs)[:, 0].mean() > -0.1
