"""rotorftc.BatchSimulation equals single simulations."""
import numpy as np
import pytest

import rotorftc

OVER = {"trajectory.type": "hover", "duration_s": 2, "log.rate_hz": 0,
        "wind.dryden.enabled": True}
KEYS = ["t_s", "position_m", "velocity_mps", "quaternion_wxyz", "rates_radps",
        "rotor_speed_rpm", "gyro_radps", "accel_mps2", "effectiveness"]


def commands(batch, steps, seed=1):
    rng = np.random.default_rng(seed)
    hover = batch.vehicle["hover_speed_rpm"]
    return hover * (1 + 0.003 * rng.standard_normal((steps, batch.n, batch.n_rotors)))


def test_batch_equals_single_simulations_with_drawn_faults():
    n, steps = 6, 400  # 0.8 s of control steps at 500 Hz: every fault has begun
    batch = rotorftc.BatchSimulation(None, n, threads=2, overrides=OVER)
    rng = np.random.default_rng(0)
    faults = {"rotor": rng.integers(1, 5, n), "loss": rng.uniform(0, 0.6, n),
              "t_start_s": rng.uniform(0.1, 0.5, n)}
    batch.reset(seed=100, faults=faults)
    cmds = commands(batch, steps)
    history = []
    for c in cmds:
        obs, done = batch.step(c)
        history.append(obs)
    for i in range(n):
        one = dict(OVER)
        one["faults"] = [{"rotor": int(faults["rotor"][i]), "loss": float(faults["loss"][i]),
                          "t_start_s": float(faults["t_start_s"][i])}]
        sim = rotorftc.Simulation(None, one)
        sim.reset(seed=100 + i)
        for k, c in enumerate(cmds):
            o, _ = sim.step(c[i])
            for key in KEYS:
                assert np.array_equal(o[key], history[k][key][i]), (i, k, key)


def test_threads_do_not_change_the_numbers():
    a = rotorftc.BatchSimulation(None, 5, threads=1, overrides=OVER)
    b = rotorftc.BatchSimulation(None, 5, threads=2, overrides=OVER)
    a.reset()
    b.reset()
    for c in commands(a, 50):
        oa, _ = a.step(c)
        ob, _ = b.step(c)
    for key in KEYS:
        assert np.array_equal(oa[key], ob[key])
    # Different seeds: different turbulence, so different flights.
    assert not np.array_equal(oa["position_m"][0], oa["position_m"][1])


def test_finished_flights_stop_and_can_be_reset():
    batch = rotorftc.BatchSimulation(None, 3, overrides={**OVER, "duration_s": 0.02})
    obs, done = batch.reset()
    assert not done.any()
    hover = np.tile(batch.vehicle["hover_speed_rpm"], (3, 1))
    while not done.all():
        obs, done = batch.step(hover)
    assert np.allclose(obs["t_s"], 0.02)
    assert (obs["status"] == 1).all()
    obs2, done = batch.step(hover)  # nothing moves any more
    assert np.array_equal(obs2["t_s"], obs["t_s"])
    obs, done = batch.reset(indices=[1])
    assert list(done) == [True, False, True]
    assert obs["t_s"][1] == 0.0


def test_bad_shapes_and_faults_raise():
    batch = rotorftc.BatchSimulation(None, 2, overrides=OVER)
    with pytest.raises(ValueError, match=r"shape \(2, 4\)"):
        batch.step(np.zeros((3, 4)))
    with pytest.raises(ValueError, match="rotor"):
        batch.reset(faults={"rotor": [9, 1], "loss": [0.5, 0.5], "t_start_s": [0, 0]})


def test_draw_faults_within_their_ranges_and_reproducible():
    f = rotorftc.draw_faults(1000, 6, loss=(0.2, 0.4), t_start_s=(1.0, 2.0), seed=3)
    assert set(np.unique(f["rotor"])) == {1, 2, 3, 4, 5, 6}
    assert f["loss"].min() >= 0.2 and f["loss"].max() < 0.4
    assert f["t_start_s"].min() >= 1.0 and f["t_start_s"].max() < 2.0
    g = rotorftc.draw_faults(1000, 6, loss=(0.2, 0.4), t_start_s=(1.0, 2.0), seed=3)
    assert all(np.array_equal(f[k], g[k]) for k in f)
    batch = rotorftc.BatchSimulation(None, 4, overrides=OVER)
    obs, _ = batch.reset(faults=rotorftc.draw_faults(4, loss=0.5, t_start_s=0.0, seed=1))
    # Onset at t = 0: the drawn rotor is at half effectiveness from the first observation.
    assert np.allclose(np.sort(obs["effectiveness"], axis=1), [[0.5, 1, 1, 1]] * 4)
