"""rotorftc.envs against Gymnasium 1.x's documented API (gymnasium/core.py Env.step/reset,
gymnasium/vector/vector_env.py VectorEnv and its _add_info, gymnasium/vector/sync_vector_env.py
autoreset modes), written from its source: gymnasium itself cannot be installed here."""
import numpy as np
import pytest

from rotorftc.envs import DEFAULT_OVERRIDES, RotorFailureEnv, VectorRotorFailureEnv

STATUS = {"crashed": 3, "lost_control": 4, "diverged": 2, "running": 0, "completed": 1}

# How each ending is provoked, with the action held (rotor_speed actions in [-1, 1]):
ENDINGS = {
    # rotors at their minimum: it falls the 10 m to the ground
    "crashed": (dict(max_position_error_m=1e9), -1.0),
    # upside down from the start, hover speeds: it is inverted for longer than 0.1 s
    "lost_control": (dict(overrides=dict(DEFAULT_OVERRIDES, **{
        "initial.euler_rad": [3.0, 0.0, 0.0], "sim.max_inverted_s": 0.1})), None),
    # a vehicle of almost no inertia at full speed on every rotor: the slightest torque spins
    # it past the simulator's 1000 rad/s rate limit in the first step
    "diverged": (dict(max_position_error_m=1e9, overrides=dict(DEFAULT_OVERRIDES, **{
        "vehicle_overrides.inertia_kgm2": [1e-6, 1e-6, 1e-6]})), (1.0, -1.0, -1.0, 1.0)),
    # the same, with a 0.5 m position limit: terminated by the environment (still flying)
    "running": (dict(max_position_error_m=0.5), 1.0),
}


def held(env, value):
    return env.hover_action if value is None else np.broadcast_to(value, (4,)).astype(float)


@pytest.mark.parametrize("ending", sorted(ENDINGS))
def test_termination_is_the_same_in_both_environments(ending):
    kw, value = ENDINGS[ending]
    kw = dict(kw, loss_range=(0.0, 0.0))
    env = RotorFailureEnv(**kw)
    env.reset(seed=1)
    steps = 0
    while True:
        obs, r, term, trunc, info = env.step(held(env, value))
        steps += 1
        if term or trunc:
            break
    assert term and not trunc and info["status"] == STATUS[ending]
    assert r == -env.duration_s  # the terminal step's reward
    with pytest.raises(RuntimeError, match="reset"):
        env.step(held(env, value))  # after the end: refused until reset
    venv = VectorRotorFailureEnv(2, threads=1, **kw)
    venv.reset(seed=1)
    for k in range(steps):
        vobs, vr, vterm, vtrunc, vinfo = venv.step(np.tile(held(env, value), (2, 1)))
        if k < steps - 1:
            assert not (vterm | vtrunc).any()
    # sub-environment 0 is the single environment's episode (the same seed, the same draws)
    assert vterm[0] and not vtrunc[0] and vr[0] == r
    assert vinfo["final_info"]["status"][0] == STATUS[ending] and vinfo["_final_info"][0]
    assert np.array_equal(vinfo["final_obs"][0], obs)


def test_truncated_only_at_the_time_limit():
    over = dict(DEFAULT_OVERRIDES, duration_s=0.5)
    env = RotorFailureEnv(expert="ftc_indi", overrides=over, loss_range=(0.0, 0.0))
    _, info = env.reset(seed=0)
    for k in range(250):
        obs, r, term, trunc, info = env.step(info["expert_action"])
        assert not term and trunc == (k == 249)
    assert info["t_s"] == pytest.approx(0.5) and info["status"] == STATUS["completed"]


def test_vector_infos_same_step_autoreset_and_cleanrl_indexing():
    n = 6
    over = dict(DEFAULT_OVERRIDES, duration_s=0.2)
    venv = VectorRotorFailureEnv(n, threads=2, overrides=over, max_position_error_m=0.05)
    assert venv.metadata["autoreset_mode"] in ("same_step", getattr(
        venv.metadata["autoreset_mode"], "value", None) and venv.metadata["autoreset_mode"])
    obs, infos = venv.reset(seed=3)
    for k, v in infos.items():
        if not k.startswith("_"):
            assert infos["_" + k].shape == (n,) and infos["_" + k].all() and len(v) == n
    # envs 0-2 climb at full speed (out of the 5 cm limit), 3-5 hover to the 0.2 s limit
    a = np.tile(venv.hover_action, (n, 1)).astype(np.float64)
    a[:3] = 1.0
    seen_term = seen_trunc = False
    for _ in range(100):
        obs, r, term, trunc, infos = venv.step(a)
        ended = term | trunc
        if ended.any():
            assert infos["final_obs"].shape == (n,) and infos["final_obs"].dtype == object
            assert np.array_equal(infos["_final_obs"], ended)
            assert np.array_equal(infos["_final_info"], ended)
            for i in range(n):  # CleanRL's loop over the sub-environments
                if infos["_final_obs"][i]:
                    fo = infos["final_obs"][i]
                    assert fo.shape == venv.single_observation_space.shape
                    if term[i]:  # it ended out of the limit
                        assert np.linalg.norm(fo[:3]) > 0.05
                        seen_term = True
                    else:
                        assert infos["final_info"]["t_s"][i] == pytest.approx(0.2)
                        seen_trunc = True
                    # it restarted at its target, at rest, at t = 0
                    assert np.allclose(obs[i, :6], 0.0) and infos["t_s"][i] == 0.0
                else:
                    assert infos["final_obs"][i] is None
    assert seen_term and seen_trunc


def test_next_step_autoreset():
    over = dict(DEFAULT_OVERRIDES, duration_s=0.02)
    venv = VectorRotorFailureEnv(2, threads=1, overrides=over, autoreset_mode="next_step")
    assert venv.metadata["autoreset_mode"] in ("next_step", getattr(
        venv.metadata["autoreset_mode"], "value", None) and venv.metadata["autoreset_mode"])
    venv.reset(seed=0)
    a = np.tile(venv.hover_action, (2, 1))
    for _ in range(10):
        obs, r, term, trunc, infos = venv.step(a)
    assert trunc.all() and "final_obs" not in infos and infos["t_s"][0] == pytest.approx(0.02)
    obs, r, term, trunc, infos = venv.step(np.ones((2, 4)))  # ignored: this step resets
    assert np.all(r == 0) and not (term | trunc).any() and np.all(infos["t_s"] == 0)
    assert np.allclose(obs[:, :6], 0.0)


@pytest.mark.parametrize("make", [lambda: RotorFailureEnv(),
                                  lambda: VectorRotorFailureEnv(3, threads=1)])
def test_step_before_reset_raises(make):
    env = make()
    with pytest.raises(RuntimeError, match="reset"):
        env.step(env.action_space.sample())


def test_bad_actions_are_refused_naming_the_expected_shape():
    env = RotorFailureEnv()
    env.reset(seed=0)
    for bad in [np.array([np.nan, 0, 0, 0]), np.array([0, np.inf, 0, 0]), np.zeros(1),
                np.zeros(5), np.zeros((1, 4)), 0.5, ["a", "b", "c", "d"]]:
        with pytest.raises(ValueError, match=r"\(4,\)"):
            env.step(bad)
    venv = VectorRotorFailureEnv(3, threads=1, action_type="thrust_rates")
    venv.reset(seed=0)
    for bad in [np.zeros(4), np.zeros((3, 3)), np.zeros((2, 4)), np.full((3, 4), np.nan)]:
        with pytest.raises(ValueError, match=r"\(3, 4\)"):
            venv.step(bad)
    # a refused action changes nothing: the next good step is the episode's first
    obs, *_ = venv.step(np.zeros((3, 4)))
    assert venv._obs["t_s"][0] == pytest.approx(venv.dt_s)


def run_episode(env, seed, steps=300):
    obs, info = env.reset(seed=seed)
    out = [obs]
    for _ in range(steps):
        obs, r, term, trunc, info = env.step(env.hover_action)
        out.append(np.append(obs, r))
    return np.stack([np.resize(o, out[-1].shape) for o in out]), info


def test_same_seed_identical_episodes_different_seeds_different_noise_and_turbulence():
    over = dict(DEFAULT_OVERRIDES, **{"wind.dryden.enabled": True, "wind.dryden.w20_mps": 5.0})
    env = RotorFailureEnv(observation="sensed", overrides=over, loss_range=(0.0, 0.0))
    a, ia = run_episode(env, 11)
    b, ib = run_episode(env, 11)
    assert np.array_equal(a, b) and ia["seed"] == ib["seed"]
    c, ic = run_episode(env, 12)
    assert ic["seed"] != ia["seed"]
    assert not np.array_equal(a[1, 9:12], c[1, 9:12])  # the gyro's noise differs at once
    # turbulence: different seeds, different gusts, so the paths part (> 1 mm in 0.6 s)
    assert np.abs(a[-1, :3] - c[-1, :3]).max() > 1e-3
    # and the vector environment: the same seed, the same numbers, on 1 or 2 threads
    v1 = VectorRotorFailureEnv(4, threads=1, overrides=over)
    v2 = VectorRotorFailureEnv(4, threads=2, overrides=over)
    o1, _ = v1.reset(seed=9)
    o2, _ = v2.reset(seed=9)
    rng = np.random.default_rng(0)
    for _ in range(50):
        act = rng.uniform(-0.2, 0.2, (4, 4)) + v1.hover_action
        r1 = v1.step(act)
        r2 = v2.step(act)
        assert np.array_equal(r1[0], r2[0]) and np.array_equal(r1[1], r2[1])
    # sub-environments differ from one another (their own noise and faults)
    assert not np.array_equal(r1[0][0], r1[0][1])


@pytest.mark.parametrize("make", [lambda: RotorFailureEnv(),
                                  lambda: VectorRotorFailureEnv(2, threads=1)])
def test_env_attributes_without_gymnasium(make):
    env = make()
    assert env.unwrapped is env and env.spec is None and env.render() is None
    env.reset(seed=5)
    assert isinstance(env.np_random, np.random.Generator)
    env.reset(seed=5)  # reset(seed) reseeds the generator: the same draws follow
    y = env.np_random.random()
    env.reset(seed=5)
    assert env.np_random.random() == y
    assert "render_modes" in env.metadata
    env.close()
