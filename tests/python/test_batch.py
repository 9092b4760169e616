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


# ---- Flights drawn from ranges (sample=) and from campaign files ----------------------------

SAMPLE = {"faults.0.rotor": {"integer": [1, 4]},
          "faults.0.loss": {"uniform": [0.3, 0.9]},
          "faults.0.t_start_s": {"uniform": [0.1, 0.4]}}


def _values(overrides):
    """The key=value list of run_overrides as a dict of text."""
    return dict(o.split("=", 1) for o in overrides)


def test_sampled_flights_draw_their_own_fault_and_seed_within_the_ranges():
    batch = rotorftc.BatchSimulation(None, 64, overrides=OVER, sample=SAMPLE)
    vals = [_values(batch.run_overrides(i)) for i in range(batch.n)]
    rotors = {int(v["faults.0.rotor"]) for v in vals}
    losses = np.array([float(v["faults.0.loss"]) for v in vals])
    onsets = np.array([float(v["faults.0.t_start_s"]) for v in vals])
    assert rotors == {1, 2, 3, 4}  # 64 draws of 4 rotors: each drawn (P(miss) < 4 * 0.75^64)
    assert losses.min() >= 0.3 and losses.max() < 0.9 and np.unique(losses).size == 64
    assert onsets.min() >= 0.1 and onsets.max() < 0.4
    assert np.unique(batch.seeds).size == 64
    # The flight's scenario holds what run_overrides says (the fault, 0-based rotor inside).
    for i in (0, 17, 63):
        s = batch.scenario_of(i)
        assert s.seed == int(vals[i]["seed"]) == batch.seeds[i]
        assert f"loss: {vals[i]['faults.0.loss']}" in s.to_yaml()


def test_sampled_batch_equals_single_simulations_of_its_runs():
    n, steps = 4, 300
    batch = rotorftc.BatchSimulation(None, n, threads=2, overrides=OVER, sample=SAMPLE)
    batch.reset()
    cmds = commands(batch, steps)
    history = [batch.step(c)[0] for c in cmds]
    for i in range(n):
        # Independent of the batch: the defaults with OVER and the run's values as --set text.
        v = _values(batch.run_overrides(i))
        seed = int(v.pop("seed"))
        sim = rotorftc.Simulation(None, {**OVER, **v})
        sim.reset(seed=seed)
        for k, c in enumerate(cmds):
            o, _ = sim.step(c[i])
            for key in KEYS:
                assert np.array_equal(o[key], history[k][key][i]), (i, k, key)
    # Every fault began within 0.4 s of the 0.6 s flown: each flight lost effectiveness.
    assert (history[-1]["effectiveness"].min(axis=1) < 0.71).all()


def test_sampled_draws_follow_the_campaign_seed():
    batch = rotorftc.BatchSimulation(None, 8, overrides=OVER, sample=SAMPLE)
    first = [batch.run_overrides(i) for i in range(8)]
    batch.reset(seed=12345)
    other = [batch.run_overrides(i) for i in range(8)]
    assert batch.campaign_seed == 12345 and other != first
    batch.reset(seed=batch.scenario.seed)
    assert [batch.run_overrides(i) for i in range(8)] == first
    # Episode k of flight i as run i + k n: new draws, the flight's index unchanged.
    batch.reset(indices=[2], runs=[2 + 8])
    assert batch.run_of(2) == 10 and batch.run_overrides(2) != first[2]
    assert batch.run_overrides(3) == first[3]


def test_from_campaign_flies_the_campaigns_runs(tmp_path, cli):
    camp = tmp_path / "c.yaml"
    camp.write_text(
        "name: c\nbase: " + rotorftc.data_dir() + "/scenarios/paper/fault50.yaml\nseed: 7\n"
        "seeds: 2\nset:\n  duration_s: 0.5\n  log.rate_hz: 0\n"
        "grid:\n  faults.0.rotor: [1, 3]\n"
        "sample:\n  samples: 3\n  keys:\n    faults.0.loss: {uniform: [0.2, 0.6]}\n")
    batch = rotorftc.BatchSimulation.from_campaign(camp)
    assert batch.n == 12 and batch.campaign_runs == 12
    cli("campaign", str(camp), "--out", str(tmp_path / "out"), "--no-plot", "--quiet")
    import csv
    rows = list(csv.DictReader(open(tmp_path / "out" / "runs.csv")))
    for i, row in enumerate(rows):
        v = _values(batch.run_overrides(i))
        assert v["seed"] == row["seed"]
        assert v["faults.0.rotor"] == row["faults.0.rotor"]
        assert v["faults.0.loss"] == row["faults.0.loss"]
    with pytest.raises(ValueError, match="has only 12 runs"):
        rotorftc.BatchSimulation.from_campaign(camp, n=13)


def test_sampled_threads_do_not_change_the_numbers():
    a = rotorftc.BatchSimulation(None, 6, threads=1, overrides=OVER, sample=SAMPLE)
    b = rotorftc.BatchSimulation(None, 6, threads=2, overrides=OVER, sample=SAMPLE)
    for c in commands(a, 200):
        oa, _ = a.step(c)
        ob, _ = b.step(c)
    for key in KEYS:
        assert np.array_equal(oa[key], ob[key])


def test_bad_sample_raises_with_the_campaign_message():
    with pytest.raises(rotorftc.InputError,
                       match=r"^BatchSimulation\(sample=\.\.\.\): sample: faults\.0\.loss\.uniform: "
                             r"empty range \[0\.4, 0\.4\]"):
        rotorftc.BatchSimulation(None, 2, sample={"faults.0.loss": {"uniform": [0.4, 0.4]}})
    with pytest.raises(rotorftc.InputError, match="unknown key 'faults.0.los'"):
        rotorftc.BatchSimulation(None, 2, sample={"faults.0.los": {"uniform": [0.1, 0.4]}})
    with pytest.raises(ValueError, match="the flights of a batch step together"):
        rotorftc.BatchSimulation(None, 4, sample={"sim.dt_s": {"choice": [0.001, 0.0005]}})
    with pytest.raises(TypeError, match="sample: expected a dict"):
        rotorftc.BatchSimulation(None, 2, sample=[("faults.0.loss", 0.3)])
    plain = rotorftc.BatchSimulation(None, 2, overrides=OVER)
    with pytest.raises(ValueError, match="runs are given only"):
        plain.reset(runs=[0, 1])
