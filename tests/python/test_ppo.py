"""examples/rl/ppo.py learns. 12 PPO updates (about 20 s of one core; fixed seeds, one torch
thread, one simulation thread) on the thrust_rates hover task, 1 s episodes, from a policy that
starts 15 % short of the hover thrust: it sinks about 0.7 m away from the target in an episode,
which scores a mean return of about 0.7 (of at most 1.0: 1 s alive at the target, 0.5 per second
1 m off). PPO must raise the mean return of the last three updates' episodes by at least 0.15
above the first update's, and move the policy's thrust up. Skipped without python3-torch."""
import os
import sys

import numpy as np
import pytest

torch = pytest.importorskip("torch")
sys.path.insert(0, os.path.join(os.environ.get("ROTORFTC_SOURCE_DIR", "."), "examples", "rl"))
from ppo import Config, make_env, train  # noqa: E402


def test_ppo_raises_the_return_of_a_sinking_policy():
    cfg = Config(task="hover", num_envs=32, steps=50, action_repeat=10, duration_s=1.0,
                 seconds=1e9, epochs=10, max_updates=12, threads=1, seed=3, lr=3e-3, gamma=0.95,
                 init_log_std=-1.6, init_bias=(-0.15, 0.0, 0.0, 0.0))
    agent, curve = train(cfg, log=lambda *_: None)
    ret = np.array([c[5] for c in curve])  # one 1 s episode per environment per update
    assert len(ret) == 12 and np.all(np.isfinite(ret))
    assert 0.5 < ret[0] < 0.85  # the sinking policy
    assert ret[-3:].mean() > ret[0] + 0.15, ret
    obs, _ = make_env(cfg).reset(seed=0)
    assert agent.act(obs)[:, 0].mean() > -0.1  # the thrust it learned, at the start state
