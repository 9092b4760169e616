"""rotorftc.run against the CLI, the key schema, and bad input."""
import json
import os

import numpy as np
import pytest

import rotorftc
from conftest import scenario_path


def read_csv(path):
    with open(path) as f:
        header = f.readline().strip().split(",")
    data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    return {h: data[:, i] for i, h in enumerate(header)}


def test_run_equals_cli(cli, tmp_path):
    # The paper's 50% fault, turbulence on (so the seeded noise matters), shortened.
    path = scenario_path("paper/fault50.yaml")
    sets = {"duration_s": 12, "wind.dryden.enabled": True}
    out = tmp_path / "cli"
    cli("run", path, "--set", "duration_s=12", "--set", "wind.dryden.enabled=true",
        "--out", str(out), "--no-plot")
    r = rotorftc.run(path, sets)
    with open(out / "metrics.json") as f:
        assert r.metrics == json.load(f)
    log = read_csv(out / "log.csv")
    assert list(r.log) == list(log)
    for name, col in log.items():
        assert np.array_equal(r.log[name], col), name
    assert r.status == "completed"
    assert r.metrics["status"] == r.status


def test_dict_scenario_equals_file():
    path = scenario_path("paper/fault50.yaml")
    a = rotorftc.run(path, {"duration_s": 3}, log=False)
    b = rotorftc.run({"base": os.path.relpath(path), "duration_s": 3}, log=False)
    assert a.metrics == b.metrics
    assert b.log is None


def test_overrides_of_every_kind():
    s = rotorftc.load_scenario(None, {"duration_s": 2.5, "seed": 9, "sensors.rotor_speed.rate_hz": 500,
                                      "initial.offset_m": [0.1, 0, 0], "trajectory.type": "hover"})
    assert s.duration_s == 2.5 and s.seed == 9
    y = s.to_yaml()
    assert "rotor_speed:\n    rate_hz: 500" in y


def test_keys_match_cli(cli):
    table = rotorftc.keys()
    md = cli("keys").stdout
    assert rotorftc.keys_markdown() == md
    rows = [line for line in md.splitlines() if line.startswith("| `")]
    names = [row.split("`")[1] for row in rows]
    assert [k["key"] for k in table] == names
    by_name = {k["key"]: k for k in table}
    assert by_name["duration_s"]["unit"] == "s"
    assert by_name["faults[].loss"]["range"] == "[0, 1]"
    for k in table:
        assert {"key", "type", "unit", "default", "range", "doc"} <= set(k)


def cli_error(cli, *args):
    p = cli(*args, check=False)
    assert p.returncode != 0
    prefix = "rotorftc: error: "
    line = [l for l in p.stderr.splitlines() if l.startswith(prefix)]
    assert line, p.stderr
    return line[0][len(prefix):]


@pytest.mark.parametrize("sets", [{"no_such_key": 1}, {"duration_s": -1},
                                  {"faults.0.loss": 2}, {"controller.type": "magic"}])
def test_bad_input_raises_the_cli_message(cli, tmp_path, sets):
    path = scenario_path("paper/fault50.yaml")
    args = [a for k, v in sets.items() for a in ("--set", f"{k}={v}")]
    expected = cli_error(cli, "run", path, *args, "--out", str(tmp_path / "o"), "--no-plot")
    with pytest.raises(rotorftc.InputError) as e:
        rotorftc.run(path, sets)
    assert str(e.value) == expected
    assert isinstance(e.value, ValueError)
    key = next(iter(sets)).split(".")[0]
    assert key in str(e.value)


def test_missing_file_raises_the_cli_message(cli, tmp_path):
    expected = cli_error(cli, "run", "no/such.yaml", "--out", str(tmp_path / "o"))
    with pytest.raises(rotorftc.InputError) as e:
        rotorftc.run("no/such.yaml")
    assert str(e.value) == expected


class PD:
    """A geometric PD controller (Lee et al. 2010) written here, in Python, with the
    pseudo-inverse of the effectiveness matrix as its mixer."""

    def __init__(self, vehicle, kp=4.0, kd=4.0, kr=64.0, kw=14.0):
        self.m = vehicle["mass_kg"]
        self.g = vehicle["gravity_mps2"]
        self.J = vehicle["inertia_kgm2"]
        self.P = np.linalg.pinv(vehicle["effectiveness_matrix"])
        self.lo = vehicle["speed_min_rpm"] ** 2
        self.hi = vehicle["speed_max_rpm"] ** 2
        self.kp, self.kd, self.kr, self.kw = kp, kd, kr, kw
        self.calls = 0

    def reset(self, obs):
        self.calls = 0

    def update(self, o):
        self.calls += 1
        w, x, y, z = o["quaternion_wxyz"]
        R = np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
                      [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
                      [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]])
        a = (o["ref_acceleration_mps2"] - self.kp * (o["position_m"] - o["ref_position_m"])
             - self.kd * (o["velocity_mps"] - o["ref_velocity_mps"]))
        f = self.m * (a - np.array([0.0, 0.0, self.g]))
        thrust = max(0.0, -f @ R[:, 2])
        zd = -f / np.linalg.norm(f)
        psi = o["ref_yaw_rad"]
        yd = np.cross(zd, [np.cos(psi), np.sin(psi), 0.0])
        yd /= np.linalg.norm(yd)
        Rd = np.column_stack([np.cross(yd, zd), yd, zd])
        E = 0.5 * (Rd.T @ R - R.T @ Rd)
        eR = np.array([E[2, 1], E[0, 2], E[1, 0]])
        om = o["gyro_radps"]
        M = self.J * (-self.kr * eR - self.kw * om) + np.cross(om, self.J * om)
        w2 = np.clip(self.P @ np.concatenate([[thrust], M]), self.lo, self.hi)
        return np.sqrt(w2)


def test_python_pd_controller_completes_the_healthy_helix():
    path = scenario_path("paper/healthy.yaml")
    s = rotorftc.load_scenario(path)
    pd = PD(s.vehicle)
    r = rotorftc.run(path, controller=pd)
    assert r.status == "completed"
    # Controller at 500 Hz over 40 s: one call per control step.
    assert pd.calls == 40 * 500
    # A PD law with acceleration feed-forward on a 1 m/s helix: centimetres, not metres.
    assert r.metrics["position_rmse_m"] < 0.1
    builtin = rotorftc.run(path, {"duration_s": 1}, log=False)
    assert set(r.metrics) == set(builtin.metrics)


def test_controller_as_plain_callable_and_its_errors():
    s = rotorftc.load_scenario(scenario_path("paper/healthy.yaml"), {"duration_s": 0.5})
    hover = s.vehicle["hover_speed_rpm"]
    r = rotorftc.run(s, controller=lambda obs: hover, log=False)
    assert r.status == "completed"
    with pytest.raises(ValueError, match="4 rotor speed commands"):
        rotorftc.run(s, controller=lambda obs: [1.0, 2.0])
    with pytest.raises(ZeroDivisionError):
        rotorftc.run(s, controller=lambda obs: 1 / 0)
