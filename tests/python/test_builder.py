"""One flight builder: every scenario under scenarios/ and every vehicle under vehicles/ flown
through the CLI and through Python give the same metrics.json, key by key, and the same log,
column by column; a Simulation replaying the CLI's motor commands flies the CLI's states; and
Python flights honour sim.max_inverted_s, initial.*, model_error.* and the gyro delay."""
import glob
import json
import os

import numpy as np
import pytest

import rotorftc
from conftest import ROOT

SCENARIOS = sorted(os.path.relpath(p, ROOT)
                   for p in glob.glob(os.path.join(ROOT, "scenarios", "**", "*.yaml"),
                                      recursive=True))
VEHICLES = sorted(glob.glob(os.path.join(ROOT, "vehicles", "*.yaml")))
PAPER = os.path.join(ROOT, "scenarios", "paper", "fault50.yaml")
#: Long enough for the faults at 10 s, short enough to keep the suite quick.
DURATION_S = 12


def cases():
    for s in SCENARIOS:
        yield pytest.param(os.path.join(ROOT, s), {}, id=s)
    for v in VEHICLES:
        yield pytest.param(PAPER, {"vehicle": v}, id="vehicle:" + os.path.basename(v))


def sets_for(path, extra):
    s = rotorftc.load_scenario(path, extra)
    # One log row per control step, so that the log holds every motor command.
    return {**extra, "duration_s": min(DURATION_S, s.duration_s),
            "log.rate_hz": s.controller_rate_hz, "wind.dryden.enabled": True}


def same(a, b):
    """Equal doubles, NaN equal to NaN."""
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    return a.shape == b.shape and bool(np.all((a == b) | (np.isnan(a) & np.isnan(b))))


@pytest.mark.parametrize("path,extra", list(cases()))
def test_cli_and_python_fly_the_same_flight(cli, tmp_path, path, extra):
    sets = sets_for(path, extra)
    args = ["run", path, "--out", str(tmp_path / "cli"), "--no-plot"]
    for k, v in sets.items():
        args += ["--set", f"{k}={rotorftc._value_text(v)}"]
    p = cli(*args, check=False)  # a flight that crashes exits non-zero, its outputs written
    assert (tmp_path / "cli" / "metrics.json").exists(), p.stderr
    with open(tmp_path / "cli" / "metrics.json") as f:
        metrics = json.load(f)
    log = rotorftc.read_log(tmp_path / "cli" / "log.csv")

    r = rotorftc.run(path, sets)
    assert sorted(r.metrics) == sorted(metrics)
    for key in metrics:
        assert r.metrics[key] == metrics[key], key
    assert list(r.log) == list(log)
    for name in log:
        assert same(r.log[name], log[name]), name

    # The Python Simulation (the caller commands; no controller) given the CLI's commands,
    # row by row, flies the CLI's states: same plant, faults, wind, initial state and rules.
    # The log's commands are those that reached the motors, after the actuator stage's delay
    # (docs/file-formats.md): they are replayed without a second delay.
    sim = rotorftc.Simulation(path, {**sets, "actuator.delay_s": 0.0})
    n = sim.n_rotors
    obs = sim.reset()
    rows = len(log["t_s"])
    cols = {"position_m": ["x_m", "y_m", "z_m"], "velocity_mps": ["vx_mps", "vy_mps", "vz_mps"],
            "quaternion_wxyz": ["qw", "qx", "qy", "qz"],
            "rates_radps": ["p_radps", "q_radps", "r_radps"],
            "rotor_speed_rpm": [f"omega{i}_rpm" for i in range(1, n + 1)],
            "effectiveness": None}
    for k in range(rows):
        for field, names in cols.items():
            want = ([1.0 - log[f"fault{i}"][k] for i in range(1, n + 1)] if names is None
                    else [log[c][k] for c in names])
            assert same(obs[field], want), (field, k)
        # The last row of a completed flight is its final state; of a flight that stopped, the
        # last control step, whose command ends it.
        if k + 1 == rows and metrics["status"] == "completed":
            break
        cmd = [log[f"omega{i}_cmd_rpm"][k] for i in range(1, n + 1)]
        obs, done = sim.step(cmd)
    assert sim.status == metrics["status"]
    assert obs["t_s"] == pytest.approx(metrics["status_time_s"], abs=1e-9)


HOVER = {"trajectory.type": "hover", "duration_s": 3, "log.rate_hz": 0}
QUIET = {**HOVER, "sensors.gyro.noise_density_radps_rthz": 0,
         "sensors.accel.noise_density_mps2_rthz": 0}


def fly_hover(sim, steps=None):
    hover = sim.vehicle["hover_speed_rpm"]
    obs, done, out = sim.reset(), False, []
    out.append(obs)
    while not done and (steps is None or len(out) <= steps):
        obs, done = sim.step(hover)
        out.append(obs)
    return out


def test_simulation_honours_max_inverted_time():
    # Upside down from the start, no ground: lost_control once 0.05 s upside down in total, not
    # after the default 2 s.
    sim = rotorftc.Simulation(None, {**HOVER, "sim.max_inverted_s": 0.05,
                                     "sim.crash_altitude_m": "-.inf",
                                     "initial.euler_rad": [np.pi, 0, 0]})
    out = fly_hover(sim)
    assert sim.status == "lost_control"
    assert out[-1]["t_s"] == pytest.approx(0.05, abs=sim.dt_s)
    assert "max_inverted_s" in sim.message


def test_simulation_starts_at_the_initial_attitude_and_rates():
    sim = rotorftc.Simulation(None, {**HOVER, "initial.euler_rad": [0.2, -0.1, 0.3],
                                     "initial.rate_radps": [0.5, -0.4, 0.3]})
    obs = sim.reset()
    assert obs["euler_rad"] == pytest.approx([0.2, -0.1, 0.3], abs=1e-12)
    assert np.array_equal(obs["rates_radps"], [0.5, -0.4, 0.3])
    b = rotorftc.BatchSimulation(None, 1, 1, {**HOVER, "initial.euler_rad": [0.2, -0.1, 0.3],
                                              "initial.rate_radps": [0.5, -0.4, 0.3]})
    bobs, _ = b.reset()
    assert np.array_equal(bobs["quaternion_wxyz"][0], obs["quaternion_wxyz"])
    assert np.array_equal(bobs["rates_radps"][0], obs["rates_radps"])


def test_simulation_gyro_is_the_sensor_stage_with_its_delay():
    # Noise off: the gyro reads the true rates, k control steps late (the line starts at the
    # initial rates).
    k = 3
    sim = rotorftc.Simulation(None, {**QUIET, "model_error.gyro_delay_steps": k,
                                     "initial.rate_radps": [0.5, -0.2, 0.1]})
    out = fly_hover(sim, steps=40)
    for n, o in enumerate(out):
        want = out[n - k]["rates_radps"] if n >= k else [0.5, -0.2, 0.1]
        assert np.array_equal(o["gyro_radps"], want), n
    b = rotorftc.BatchSimulation(None, 1, 1, {**QUIET, "model_error.gyro_delay_steps": k,
                                              "initial.rate_radps": [0.5, -0.2, 0.1]})
    bobs, _ = b.reset()
    hover = b.vehicle["hover_speed_rpm"]
    for n in range(1, 10):
        bobs, _ = b.step(hover[None, :])
        assert np.array_equal(bobs["gyro_radps"][0], out[n]["gyro_radps"]), n


def test_inner_loops_fly_on_the_controllers_model():
    # model_error.thrust_coeff_scale = 2: the inner loops believe each rpm gives twice the
    # thrust, so for the weight they command about 1/sqrt(2) of the hover speeds and the
    # vehicle, which really has half the thrust it asks for, falls at about g / 2.
    def sink(over):
        sim = rotorftc.Simulation(None, {**QUIET, **over})
        v = sim.vehicle
        obs = sim.reset()
        z0 = obs["position_m"][2]
        for _ in range(round(0.5 / sim.dt_s)):
            obs, _ = sim.step_attitude(v["mass_kg"] * v["gravity_mps2"], [0.0, 0.0, 0.0])
        return obs["position_m"][2] - z0, obs

    healthy, _ = sink({})
    wrong, obs = sink({"model_error.thrust_coeff_scale": 2.0})
    assert abs(healthy) < 0.01
    g = 9.81
    # Half the weight unbalanced for 0.5 s less the rotors' spin-down: between g/8 and g/2 * t^2/2.
    assert 0.25 * 0.5 * g * 0.5**2 < wrong < 0.5 * 0.5 * g * 0.5**2 + 0.01
    assert np.all(obs["rotor_speed_rpm"] < sink({})[1]["rotor_speed_rpm"])
