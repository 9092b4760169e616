"""rotorftc.Simulation: open-loop physics, determinism, and equality with run()."""
import numpy as np
import pytest

import rotorftc
from conftest import scenario_path

HOVER = {"trajectory.type": "hover", "duration_s": 5, "log.rate_hz": 0}


def test_open_loop_hover_stays_put():
    sim = rotorftc.Simulation(None, HOVER)
    obs = sim.reset()
    p0 = obs["position_m"].copy()
    hover = sim.vehicle["hover_speed_rpm"]
    # Weight m g shared by four rotors at sqrt(m g / 4 b): about 4408 rpm for the S500.
    b = sim.vehicle["effectiveness_matrix"][0]
    assert hover @ (b * hover) == pytest.approx(sim.vehicle["mass_kg"] * sim.vehicle["gravity_mps2"])
    assert np.allclose(obs["rotor_speed_rpm"], hover)
    done = False
    steps = 0
    while not done:
        obs, done = sim.step(hover)
        steps += 1
    assert sim.status == "completed"
    assert steps == round(5 / sim.dt_s)
    assert obs["t_s"] == pytest.approx(5.0)
    assert np.linalg.norm(obs["position_m"] - p0) < 1e-6
    assert np.linalg.norm(obs["velocity_mps"]) < 1e-6
    assert np.linalg.norm(obs["rates_radps"]) < 1e-6
    # The accelerometer reads the specific force: -g along z_B at hover (noise aside).
    assert obs["accel_mps2"][2] == pytest.approx(-sim.vehicle["gravity_mps2"], abs=0.5)


def test_more_thrust_climbs_as_newton_says():
    sim = rotorftc.Simulation(None, HOVER)
    p0 = sim.reset()["position_m"].copy()
    cmd = 1.1 * sim.vehicle["hover_speed_rpm"]  # 21% more thrust: a = 0.21 g upwards
    for _ in range(round(1.0 / sim.dt_s)):
        obs, _ = sim.step(cmd)
    climb = -(obs["position_m"][2] - p0[2])
    ideal = 0.5 * 0.21 * sim.vehicle["gravity_mps2"] * 1.0**2
    # Less than the ideal 1.03 m: the rotors take ~1/30 s to spin up, and drag.
    assert 0.75 * ideal < climb < ideal
    assert abs(obs["position_m"][0] - p0[0]) < 1e-6 and abs(obs["position_m"][1] - p0[1]) < 1e-6


def random_commands(sim, n, seed):
    rng = np.random.default_rng(seed)
    hover = sim.vehicle["hover_speed_rpm"]
    return hover * (1 + 0.002 * rng.standard_normal((n, sim.n_rotors)))


def fly(sim, cmds, seed=None):
    sim.reset(seed)
    out = []
    for c in cmds:
        obs, done = sim.step(c)
        out.append(np.concatenate([obs["position_m"], obs["quaternion_wxyz"], obs["gyro_radps"]]))
    return np.array(out)


def test_same_seed_same_numbers_other_seed_other_noise():
    sim = rotorftc.Simulation(None, {**HOVER, "wind.dryden.enabled": True})
    cmds = random_commands(sim, 300, 5)
    a, b = fly(sim, cmds, 3), fly(sim, cmds, 3)
    assert np.array_equal(a, b)
    c = fly(sim, cmds, 4)
    assert not np.array_equal(a, c)


def test_faults_act_as_in_the_scenario():
    sim = rotorftc.Simulation(scenario_path("paper/fault50.yaml"),
                              {"faults.0.t_start_s": 0.5, "duration_s": 1})
    obs = sim.reset()
    assert np.array_equal(obs["effectiveness"], [1, 1, 1, 1])
    hover = sim.vehicle["hover_speed_rpm"]
    while obs["t_s"] < 0.5 - 1e-9:
        obs, _ = sim.step(hover)
    assert np.array_equal(obs["effectiveness"], [0.5, 1, 1, 1])
    # Rotor 1 (right arm, +y) lost half its thrust: the vehicle rolls right (positive roll).
    for _ in range(50):
        obs, _ = sim.step(hover)
    assert obs["rates_radps"][0] > 0.1


def test_stepping_equals_run_with_the_same_commands():
    # A deterministic hover law written against the observation (altitude, attitude and rate
    # feedback, mixed with the pseudo-inverse of B); flown by run() as a Python controller and
    # by Simulation step by step, with turbulence, IMU noise and a fault: the final states must
    # be the same doubles.
    over = {"duration_s": 3, "wind.dryden.enabled": True, "faults.0.t_start_s": 1.0,
            "faults.0.loss": 0.2, "log.rate_hz": 100}
    s = rotorftc.load_scenario(scenario_path("paper/fault50.yaml"), over)
    v = s.vehicle
    P = np.linalg.pinv(v["effectiveness_matrix"])
    lo, hi = v["speed_min_rpm"] ** 2, v["speed_max_rpm"] ** 2

    def law(o, z_ref):
        thrust = v["mass_kg"] * (v["gravity_mps2"] + 4.0 * (o["position_m"][2] - z_ref)
                                 + 3.0 * o["velocity_mps"][2])
        e = o["euler_rad"] * np.array([1.0, 1.0, 0.0])
        moment = v["inertia_kgm2"] * (-64.0 * e - 14.0 * o["gyro_radps"])
        return np.sqrt(np.clip(P @ np.concatenate([[thrust], moment]), lo, hi))

    z_ref = {}

    def controller(o):
        z_ref.setdefault("z", o["position_m"][2])
        return law(o, z_ref["z"])

    r = rotorftc.run(s, controller=controller)
    sim = rotorftc.Simulation(s)
    obs = sim.reset()
    z0 = obs["position_m"][2]
    done = False
    while not done:
        obs, done = sim.step(law(obs, z0))
    assert r.status == sim.status == "completed"
    assert np.array_equal(obs["effectiveness"], [0.8, 1, 1, 1])
    last = {k: v[-1] for k, v in r.log.items()}
    assert last["t_s"] == obs["t_s"]
    assert np.array_equal([last["x_m"], last["y_m"], last["z_m"]], obs["position_m"])
    assert np.array_equal([last["qw"], last["qx"], last["qy"], last["qz"]], obs["quaternion_wxyz"])
    assert np.array_equal([last[f"omega{i}_rpm"] for i in range(1, 5)], obs["rotor_speed_rpm"])
    # The turbulence moved it: a law that ignores the noise would not end at the start.
    assert np.linalg.norm(obs["position_m"][:2]) > 1e-4


def test_bad_command_shape_raises():
    sim = rotorftc.Simulation(None, HOVER)
    sim.reset()
    with pytest.raises(ValueError, match="4 rotor speed commands"):
        sim.step([1.0, 2.0, 3.0])


def test_own_outer_loop_on_the_builtin_inner_loops():
    # A position P-D loop written here commanding thrust and attitude; the scenario's INDI +
    # MRAC inner loops fly it. From 0.5 m off the hover point it must come back.
    sim = rotorftc.Simulation(None, {**HOVER, "initial.offset_m": [0.5, -0.3, 0.2]})
    obs = sim.reset()
    v = sim.vehicle
    target = obs["position_m"] - np.array([0.5, -0.3, 0.2])
    m, g = v["mass_kg"], v["gravity_mps2"]
    done = False
    while not done:
        e, vel = obs["position_m"] - target, obs["velocity_mps"]
        a = -2.0 * e - 2.5 * vel  # desired acceleration, NED
        thrust = m * (g - a[2]) / (np.cos(obs["euler_rad"][0]) * np.cos(obs["euler_rad"][1]))
        # Small angles, yaw 0: pitch forward (negative) to accelerate north, roll right to go east.
        euler = np.clip([a[1] / g, -a[0] / g, 0.0], -0.3, 0.3)
        obs, done = sim.step_attitude(thrust, euler)
    assert sim.status == "completed"
    assert np.linalg.norm(obs["position_m"] - target) < 0.05
    # Rates: hold the attitude level with zero rate commands and hover thrust.
    sim.reset()
    for _ in range(500):
        obs, _ = sim.step_rates(m * g, [0.0, 0.0, 0.0])
    assert np.linalg.norm(obs["rates_radps"]) < 0.05
