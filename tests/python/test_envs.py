"""rotorftc.envs: Gymnasium-API environments (gymnasium itself is optional)."""
import numpy as np

from rotorftc.envs import RotorFailureEnv, VectorRotorFailureEnv


def test_random_policy_episode():
    env = RotorFailureEnv()
    obs, info = env.reset(seed=1)
    assert obs.shape == env.observation_space.shape == (12 + 2 * 4,)
    assert obs.dtype == np.float32
    assert env.action_space.shape == (4,)
    assert 1 <= info["fault"]["rotor"] <= 4 and 0 <= info["fault"]["loss"] <= 0.5
    env.action_space.seed(2)
    total, steps = 0.0, 0
    while True:
        obs, r, terminated, truncated, info = env.step(env.action_space.sample())
        assert np.isfinite(r) and np.all(np.isfinite(obs))
        total += r
        steps += 1
        if terminated or truncated:
            break
    # Random rotor speeds cannot hold a hover for 10 s: the episode ends by termination.
    assert terminated and not truncated
    assert steps < 10 * 500


def test_hover_action_without_fault_survives_the_episode():
    env = RotorFailureEnv(overrides={"trajectory.type": "hover", "duration_s": 1.0,
                                     "log.rate_hz": 0}, loss_range=(0.0, 0.0))
    obs, info = env.reset(seed=3)
    steps, rewards = 0, []
    while True:
        obs, r, terminated, truncated, info = env.step(env.hover_action)
        rewards.append(r)
        steps += 1
        if terminated or truncated:
            break
    assert truncated and not terminated
    assert steps == 500
    # Hovering still at the target: reward 1 per step (up to the float32 rounding of the action).
    assert min(rewards) > 0.99


def test_same_seed_same_episode():
    env = RotorFailureEnv()
    a0, ia = env.reset(seed=11)
    ra = [env.step(env.hover_action)[:2] for _ in range(200)]
    b0, ib = env.reset(seed=11)
    rb = [env.step(env.hover_action)[:2] for _ in range(200)]
    assert ia == ib
    assert np.array_equal(a0, b0)
    for (oa, xa), (ob, xb) in zip(ra, rb):
        assert np.array_equal(oa, ob) and xa == xb


def test_a_fault_makes_the_hover_action_fail():
    env = RotorFailureEnv(loss_range=(0.5, 0.5), onset_range_s=(0.1, 0.1))
    env.reset(seed=0)
    while True:
        _, r, terminated, truncated, info = env.step(env.hover_action)
        if terminated or truncated:
            break
    assert terminated and r == -10.0
    assert info["effectiveness"].min() == 0.5


def test_vector_env_runs_and_resets_itself():
    venv = VectorRotorFailureEnv(8, threads=2)
    obs, _ = venv.reset(seed=5)
    assert obs.shape == (8, 20)
    rng = np.random.default_rng(0)
    ended = 0
    for _ in range(5000):  # at most 10 s: random rotor speeds cannot hover that long
        obs, r, term, trunc, info = venv.step(rng.uniform(-1, 1, (8, 4)))
        assert obs.shape == (8, 20) and r.shape == (8,)
        ended += int((term | trunc).sum())
        if "final_observation" in info:
            assert info["final_observation"].shape[1] == 20
            # The restarted environments begin at their target, at rest.
            restarted = np.flatnonzero(term | trunc)
            assert np.allclose(obs[restarted, :6], 0.0)
            break
    assert ended > 0  # random actions end episodes, which restart in place
