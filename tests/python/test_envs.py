"""rotorftc.envs: the learning environments' task, reward, expert, actions and observations
(the Gymnasium contracts are in test_env_contracts.py)."""
import numpy as np
import pytest

import rotorftc
from rotorftc.envs import (DEFAULT_OVERRIDES, REWARDS, RotorFailureEnv, VectorRotorFailureEnv,
                           reward_survival)

G = 9.81  # the built-in S500's gravity_mps2 is checked below


def episode_returns(venv, policy, seed):
    """Return of the first episode of every sub-environment, and whether each stayed within
    1 m of its target throughout and was never terminated."""
    obs, info = venv.reset(seed=seed)
    n = venv.num_envs
    ret, alive, near = np.zeros(n), np.ones(n, dtype=bool), np.ones(n, dtype=bool)
    survived = np.zeros(n, dtype=bool)
    while alive.any():
        obs, r, term, trunc, info = venv.step(policy(obs, info))
        ret[alive] += r[alive]
        e = obs[:, :3] if "final_obs" not in info else np.stack(
            [info["final_obs"][i] if info["_final_obs"][i] else obs[i]
             for i in range(n)])[:, :3]
        near &= ~alive | (np.linalg.norm(e, axis=1) <= 1.0)
        survived |= alive & trunc
        alive &= ~(term | trunc)
    return ret, near & survived


def test_survival_dominates_over_50_fault_draws():
    """Over the same 50 fault draws (loss 0-1, step faults), ftc_indi and pid flown as policies
    (their expert_action) against zero and random actions: every episode that stays within 1 m
    for the whole 10 s scores more than every episode that crashes."""
    kw = dict(expert="ftc_indi", threads=2)
    venv = VectorRotorFailureEnv(50, **kw)
    ftc, ftc_ok = episode_returns(venv, lambda o, i: i["expert_action"], seed=7)
    pid_env = VectorRotorFailureEnv(50, threads=2, expert="pid")
    pid, pid_ok = episode_returns(pid_env, lambda o, i: i["expert_action"], seed=7)
    zero, zero_ok = episode_returns(venv, lambda o, i: np.zeros((50, 4)), seed=7)
    rng = np.random.default_rng(0)
    rand, rand_ok = episode_returns(venv, lambda o, i: rng.uniform(-1, 1, (50, 4)), seed=7)
    # zero action is mid-range speed (well above hover): it climbs out of the 5 m limit;
    # random speeds tumble. Neither survives any draw.
    assert not zero_ok.any() and not rand_ok.any()
    good = np.concatenate([ftc[ftc_ok], pid[pid_ok]])
    bad = np.concatenate([zero, rand])
    assert ftc_ok.sum() >= 40  # ftc_indi holds most draws, complete losses included
    assert good.min() > bad.max()
    # every survivor's return is at least 0.25 s per second flown, every crash's below 0
    assert good.min() >= 0.25 * 10.0 - 1e-9 and bad.max() < 0


def test_default_reward_ignores_the_spin_of_a_spinning_hover():
    d = {"position_error_m": np.array([[0.1, 0.0, 0.0]] * 2), "velocity_mps": np.zeros((2, 3)),
         "euler_rad": np.zeros((2, 3)), "rates_radps": np.array([[0, 0, 0], [1.0, -1.0, 13.0]]),
         "action": np.zeros((2, 4)), "terminated": np.array([False, False]), "dt_s": 0.002,
         "duration_s": 10.0}
    r = reward_survival(d)
    assert r[0] == r[1] == pytest.approx(0.002 * (1 - 0.05))
    for name, fn in REWARDS.items():  # bounded: an alive step in [0, dt], a terminal -D
        d["position_error_m"] = np.array([[1e6, 0, 0], [0, 0, 0]])
        d["velocity_mps"] = np.array([[1e6, 0, 0], [0, 0, 0]])
        alive = fn(d)
        assert np.all((alive >= 0) & (alive <= 0.002)), name
        d["terminated"] = np.array([True, False])
        assert fn(d)[0] == -10.0, name
        d["terminated"] = np.array([False, False])


def test_default_task_hover_point_and_loss_range():
    env = RotorFailureEnv()
    assert env.loss_range == (0.0, 1.0)
    env.reset(seed=0)
    obs = env._obs
    assert np.allclose(obs["ref_position_m"][0], [0, 0, -10]) and obs["position_m"][0][2] == -10
    assert DEFAULT_OVERRIDES["trajectory.hover.position_m"] == [0.0, 0.0, -10.0]
    losses = [env.reset(seed=s)[1]["fault"]["loss"] for s in range(40)]
    assert max(losses) > 0.9 and min(losses) < 0.1


@pytest.mark.parametrize("controller,loss", [("ftc_indi", 1.0), ("pid", 0.3)])
def test_flying_the_expert_action_is_the_controllers_own_flight(controller, loss):
    """Rotor 2 loses `loss` at 1 s (ftc_indi: a complete loss): the expert's action flown as the
    policy gives the controller's own flight (rotorftc.run) within 1e-9 m at every control
    step."""
    env = RotorFailureEnv(expert=controller, overrides=dict(DEFAULT_OVERRIDES, duration_s=3.0))
    obs, info = env.reset(seed=5, options={"rotor": 2, "loss": loss, "t_start_s": 1.0})
    path = [env._obs["position_m"][0].copy()]
    while True:
        obs, r, term, trunc, info = env.step(info["expert_action"])
        path.append(env._obs["position_m"][0].copy())
        if term or trunc:
            break
    s = dict(DEFAULT_OVERRIDES, duration_s=3.0, **{
        "controller.type": controller, "seed": int(info["seed"]), "log.rate_hz": 500,
        "faults.0.rotor": 2, "faults.0.loss": loss, "faults.0.t_start_s": 1.0})
    ref = rotorftc.run(None, s)
    assert trunc and not term and ref.status == "completed"
    own = np.stack([ref.log["x_m"], ref.log["y_m"], ref.log["z_m"]], axis=1)
    path = np.asarray(path)
    m = min(len(own), len(path))
    assert m == 1501  # 3 s at 500 Hz, and the start
    assert np.max(np.abs(own[:m] - path[:m])) < 1e-9


def test_residual_with_zero_action_is_the_expert_and_scale_shifts_the_command():
    kw = dict(expert="ftc_indi", overrides=dict(DEFAULT_OVERRIDES, duration_s=1.0))
    a = RotorFailureEnv(**kw)
    b = RotorFailureEnv(residual=True, residual_scale=0.1, **kw)
    _, ia = a.reset(seed=3)
    b.reset(seed=3)
    for _ in range(200):
        _, _, _, _, ia = a.step(ia["expert_action"])
        b.step(np.zeros(4))
    assert np.max(np.abs(a._obs["position_m"] - b._obs["position_m"])) < 1e-9
    # a residual of +1 on rotor 1 raises its command by 0.1 of half its speed range: held, the
    # rotor settles that far above the expert's command (first-order motor model)
    c = RotorFailureEnv(residual=True, residual_scale=0.1, fault_rotor=1, loss_range=(0, 0),
                        **kw)
    c.reset(seed=3)
    for _ in range(10):
        c.step(np.array([1.0, 0, 0, 0]))
    lo, hi = c._lo[0], c._hi[0]
    cmd = c._obs["expert_rpm"][0][0]
    with pytest.raises(ValueError, match="residual"):
        RotorFailureEnv(residual=True)
    assert c._obs["rotor_speed_rpm"][0][0] > cmd + 0.5 * 0.1 * 0.5 * (hi - lo)


def test_thrust_rates_maps_thrust_and_rates_through_the_inner_loops():
    over = dict(DEFAULT_OVERRIDES, duration_s=2.0, **{"sensors.gyro.noise_density_radps_rthz": 0,
                                                      "sensors.accel.noise_density_mps2_rthz": 0})
    env = RotorFailureEnv(action_type="thrust_rates", loss_range=(0, 0), overrides=over)
    assert env.action_space.shape == (4,) and env.observation_space.shape == (12 + 4 + 4,)
    assert env._batch.vehicle["gravity_mps2"] == pytest.approx(G)
    env.reset(seed=0)
    # 20% more than the hover thrust: up at 0.2 g once the rotors have spun up (NED: v_z < 0)
    for _ in range(100):  # 0.2 s
        obs, *_ = env.step(np.array([0.2, 0, 0, 0]))
    vz = obs[5]
    assert -0.2 * G * 0.2 * 1.05 < vz < -0.2 * G * (0.2 - 0.06)
    # a roll rate of 1/5 of the 5 rad/s limit: 1 rad/s after the INDI loop's rise
    env.reset(seed=0)
    for _ in range(100):
        obs, *_ = env.step(np.array([0.0, 0.2, 0, 0]))
    assert obs[9] == pytest.approx(1.0, abs=0.05) and abs(obs[10]) < 0.05
    assert obs[6] == pytest.approx(1.0 * 0.2, abs=0.05)  # roll angle ~ 1 rad/s x 0.2 s


def test_thrust_attitude_holds_the_commanded_roll():
    env = RotorFailureEnv(action_type="thrust_attitude", loss_range=(0, 0))
    env.reset(seed=0)
    for _ in range(500):  # 1 s
        obs, *_ = env.step(np.array([0.0, 0.1 / 0.6, 0, 0]))
    assert obs[6] == pytest.approx(0.1, abs=0.01) and abs(obs[7]) < 0.01


def test_sensed_observation_is_the_estimate_and_the_imu():
    env_t = RotorFailureEnv(loss_range=(0, 0))
    env_s = RotorFailureEnv(loss_range=(0, 0), observation="sensed")
    assert env_s.observation_space.shape == (15 + 4,)
    ot, _ = env_t.reset(seed=2)
    os_, _ = env_s.reset(seed=2)
    for _ in range(50):
        ot, *_ = env_t.step(env_t.hover_action)
        os_, *_ = env_s.step(env_s.hover_action)
    # the truth estimator: the estimate is the true position, velocity and attitude
    np.testing.assert_allclose(os_[:9], ot[:9], atol=1e-6)
    # the gyro is noisy (1e-3 rad/s/sqrt(Hz) at 1 kHz: ~0.03 rad/s per sample)
    g = env_s._obs["gyro_radps"][0] - env_s._obs["rates_radps"][0]
    assert 1e-4 < np.abs(g).max() < 0.3
    np.testing.assert_allclose(os_[9:12], env_s._obs["gyro_radps"][0], rtol=1e-6)
    # without accelerometer noise it reads the specific force: f_z = dv_z/dt - g (NED, level)
    quiet = RotorFailureEnv(loss_range=(0, 0), observation="sensed", overrides=dict(
        DEFAULT_OVERRIDES, **{"sensors.accel.noise_density_mps2_rthz": 0}))
    quiet.reset(seed=2)
    for _ in range(50):
        o1, *_ = quiet.step(quiet.hover_action)
    o2, *_ = quiet.step(quiet.hover_action)
    f_z = (o2[5] - o1[5]) / quiet.dt_s - G
    assert o2[14] == pytest.approx(f_z, abs=0.05) and abs(o2[14] + G) < 1.5


def test_fault_types_ramp_and_intermittent():
    env = RotorFailureEnv(fault_type="ramp", ramp_s=(1.0, 1.0), loss_range=(0.6, 0.6),
                          onset_range_s=(0.5, 0.5), fault_rotor=3, expert="ftc_indi")
    _, info = env.reset(seed=1)
    assert info["fault"]["type"] == "ramp" and info["fault"]["rotor"] == 3
    eff = []
    for _ in range(600):
        _, _, _, _, info = env.step(info["expert_action"])
        eff.append(info["effectiveness"][2])
    # t = 1.0 s (step 500): halfway up the ramp from 0 to 0.6 loss
    assert eff[499] == pytest.approx(1 - 0.3, abs=0.01) and eff[100] == 1.0
    env = RotorFailureEnv(fault_type="intermittent", period_s=(0.4, 0.4), duty=(0.5, 0.5),
                          loss_range=(0.3, 0.3), onset_range_s=(0.5, 0.5), expert="ftc_indi")
    _, info = env.reset(seed=1)
    eff = []
    for _ in range(1000):
        _, _, _, _, info = env.step(info["expert_action"])
        eff.append(info["effectiveness"].min())
    e = np.asarray(eff[300:])
    assert set(np.round(np.unique(e), 6)) == {0.7, 1.0}  # on and off, half the time each
    assert 0.4 < np.mean(e == 1.0) < 0.6


def test_domain_randomisation_through_sample():
    venv = VectorRotorFailureEnv(8, threads=1, sample={"vehicle_overrides.mass_kg": {"uniform": [1.2, 1.8]}})
    venv.reset(seed=4)
    m1 = [venv._batch.scenario_of(i).vehicle["mass_kg"] for i in range(8)]
    assert len(set(m1)) == 8 and all(1.2 <= m <= 1.8 for m in m1)
    venv.reset(seed=5)
    m2 = [venv._batch.scenario_of(i).vehicle["mass_kg"] for i in range(8)]
    assert set(m1).isdisjoint(m2)
    venv.reset(seed=4)
    assert [venv._batch.scenario_of(i).vehicle["mass_kg"] for i in range(8)] == m1


def test_bad_settings_are_refused():
    for kw, what in [({"action_type": "rpm"}, "action_type"), ({"observation": "x"}, "observation"),
                     ({"reward": "x"}, "reward"), ({"fault_type": "spike"}, "fault_type"),
                     ({"loss_range": (0.5, 1.5)}, "loss_range"), ({"expert": "nope"}, "expert"),
                     ({"action_repeat": 0}, "action_repeat")]:
        with pytest.raises(ValueError, match=what):
            RotorFailureEnv(**kw)


@pytest.mark.parametrize("observation,reward", [("truth", "survival"), ("sensed", "tracking"),
                                                ("truth", "sparse")])
def test_observation_and_reward_are_the_documented_functions_of_the_flight(observation, reward):
    # The features, rewards and outcome are computed beside each flight's step; here they are
    # recomputed with numpy from the flight's observation (BatchSimulation.step's dict) as the
    # module's doc defines them, and must agree exactly (the rewards to an ulp of exp()).
    over = dict(DEFAULT_OVERRIDES, duration_s=5.0)
    venv = VectorRotorFailureEnv(6, overrides=over, observation=observation, reward=reward,
                                 action_type="thrust_rates", max_position_error_m=0.05)
    venv.reset(seed=3)
    rng = np.random.default_rng(0)
    lo, hi = venv._lo, venv._hi
    seen_far = False
    for _ in range(150):
        a = (0.3 * rng.standard_normal((6, 4))).astype(np.float32)
        obs, r, term, trunc, info = venv.step(a)
        o = venv._obs  # every flight now; the ended ones have restarted
        ended = term | trunc
        if observation == "truth":
            rotors = 2.0 * (o["rotor_speed_rpm"] - lo) / (hi - lo) - 1.0
            parts = [o["position_m"] - o["ref_position_m"], o["velocity_mps"], o["euler_rad"],
                     o["rates_radps"], rotors]
        else:
            parts = [o["est_position_m"] - o["ref_position_m"], o["est_velocity_mps"],
                     o["est_euler_rad"], o["gyro_radps"], o["accel_mps2"]]
        last = np.where(ended[:, None], 0.0, np.clip(a, -1, 1))
        want = np.concatenate(parts + [last], axis=1).astype(np.float32)
        np.testing.assert_array_equal(obs, want)
        live = ~ended  # their observation is the state that the reward and outcome judge
        e_p = o["position_m"] - o["ref_position_m"]
        d = {"position_error_m": e_p, "velocity_mps": o["velocity_mps"],
             "euler_rad": o["euler_rad"], "rates_radps": o["rates_radps"], "action": a,
             "terminated": np.zeros(6, dtype=bool), "dt_s": venv.dt_s,
             "duration_s": venv.duration_s}
        # exp() is libm's in the module and numpy's (often a SIMD one) here: equal to an ulp,
        # not always to the bit (1 ulp apart on this machine's numpy)
        np.testing.assert_allclose(r[live], REWARDS[reward](d)[live], rtol=1e-13, atol=0)
        for i in np.flatnonzero(ended):
            f = info["final_obs"][i]
            far = np.linalg.norm(f[:3]) > 0.05 if observation == "truth" else None
            assert r[i] == -venv.duration_s and term[i]
            if far is not None:
                assert far
            seen_far = True
    assert seen_far  # 5 cm: some flights wander past it and are ended
