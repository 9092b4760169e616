"""rotorftc from Python: fly scenarios, step the plant yourself, batch many flights.

    import rotorftc
    r = rotorftc.run("scenarios/paper/fault50_calm_mrac.yaml", {"duration_s": 20})
    r.status, r.metrics["position_rmse_m"], r.log["x_m"]

See docs/python.md. Units are SI with the unit in the name (rpm for rotor speeds); frames are
NED (world) and FRD (body) as everywhere in rotorftc.
"""
from __future__ import annotations

import csv
import json
import operator
import os
import tempfile
from typing import Any, Mapping, Optional, Sequence, Union

import numpy as np

from . import _rotorftc as _core

__all__ = [
    "InputError",
    "Result",
    "Scenario",
    "Simulation",
    "BatchSimulation",
    "run",
    "keys",
    "load_scenario",
    "campaign",
    "load_campaign",
    "draw_faults",
]

#: Raised for bad input (unknown key, value out of range, bad file); a ValueError whose message
#: is the one the CLI prints after "rotorftc: error: ".
InputError = _core.InputError
Scenario = _core.Scenario

ScenarioLike = Union[str, os.PathLike, Mapping[str, Any], "Scenario", None]


def _value_text(v: Any) -> str:
    """A Python value as the YAML text of a --set value."""
    if isinstance(v, (bool, np.bool_)):
        return "true" if v else "false"
    if isinstance(v, (int, float, np.integer, np.floating)):
        return repr(float(v)) if isinstance(v, (float, np.floating)) else str(int(v))
    if isinstance(v, str):
        return v
    if isinstance(v, np.ndarray):
        v = v.tolist()
    return json.dumps(v)


def _integer(value: Any, what: str, lo: int, hi: Optional[int], hint: str = "") -> int:
    """An integer in [lo, hi] (bool and fractions refused): ValueError naming `what` otherwise.
    Checked here so that nothing wraps (a seed of -1 is not 2^64 - 1) or is cut (1.7 is not 1)."""
    if isinstance(value, (bool, np.bool_)):
        raise TypeError(f"{what} = {value!r}: expected an integer")
    try:
        v = operator.index(value)
    except TypeError:
        raise TypeError(f"{what} = {value!r}: expected an integer") from None
    if v < lo or (hi is not None and v > hi):
        expected = f"from {lo} to {hi}" if hi is not None else f">= {lo}"
        raise ValueError(f"{what} = {v}: expected an integer {expected}{hint}")
    return v


#: The largest scenario seed (the `seed` key's range; docs/scenarios.md).
MAX_SEED: int = int(_core.MAX_SEED)


def _overrides(overrides: Optional[Mapping[str, Any]]) -> list:
    if overrides is None:
        return []
    if not isinstance(overrides, Mapping):
        raise TypeError("overrides: expected a dict of key -> value (as --set key=value)")
    return [f"{k}={_value_text(v)}" for k, v in overrides.items()]


def _absolute_paths(d: Mapping[str, Any]) -> dict:
    """A scenario dict with its `base` and `vehicle` files taken from the working directory."""
    out = dict(d)
    for key in ("base", "vehicle"):
        v = out.get(key)
        if isinstance(v, (str, os.PathLike)) and str(v) and not os.path.isabs(v):
            out[key] = os.path.abspath(v)
    return out


def load_scenario(scenario: ScenarioLike = None,
                  overrides: Optional[Mapping[str, Any]] = None) -> Scenario:
    """A checked scenario from a file path, a dict (the same keys as a scenario file), or None
    (the built-in defaults), with `overrides` applied as `--set` would."""
    sets = _overrides(overrides)
    if isinstance(scenario, Scenario):
        if sets:
            raise TypeError("overrides: pass a path or a dict to apply overrides")
        return scenario
    if scenario is None:
        return _core.load_scenario("", sets)
    if isinstance(scenario, Mapping):
        # JSON is YAML: the dict goes through the same loader, `base:` inheritance included.
        with tempfile.TemporaryDirectory(prefix="rotorftc_") as tmp:
            path = os.path.join(tmp, "scenario.yaml")
            with open(path, "w", encoding="utf-8") as f:
                json.dump(_absolute_paths(scenario), f, default=_json_default)
            return _core.load_scenario(path, sets)
    return _core.load_scenario(os.fspath(scenario), sets)


def _json_default(o: Any):
    if isinstance(o, np.ndarray):
        return o.tolist()
    if isinstance(o, (np.integer,)):
        return int(o)
    if isinstance(o, (np.floating,)):
        return float(o)
    raise TypeError(f"scenario: {o!r} is not a number, string, list or dict")


class Result:
    """One flight: `status` ("completed", "diverged", "crashed", "lost_control"), `metrics` (metrics.json as a
    dict), `log` (column name -> numpy array, one per log.csv column; None without a log),
    `events` (list of (t_s, kind, detail)), `end_time_s`, `message` (why it stopped)."""

    def __init__(self, raw: dict, log: Optional[dict]):
        self.status: str = raw["status"]
        self.end_time_s: float = raw["end_time_s"]
        self.message: str = raw["message"]
        self.metrics: dict = json.loads(raw["metrics_json"])
        self.events: list = list(raw["events"])
        self.log: Optional[dict] = log

    def __repr__(self) -> str:
        rmse = self.metrics.get("position_rmse_m")
        return f"Result(status={self.status!r}, end_time_s={self.end_time_s}, position_rmse_m={rmse})"


def read_log(path: str) -> dict:
    """A log.csv as a dict of column name -> float64 array (the exact doubles of the file)."""
    return dict(_core.read_log(os.fspath(path)))


def run(scenario: ScenarioLike = None, overrides: Optional[Mapping[str, Any]] = None,
        controller: Any = None, log: bool = True) -> Result:
    """Flies one scenario closed loop, as `rotorftc run` does (same metrics, same log).

    scenario: path, dict or Scenario (None: the defaults); overrides: key -> value, as --set.
    controller: None (the scenario's controller.type), a callable obs -> rotor commands (rpm),
    or an object with update(obs) (and optionally reset(obs)); it is called at
    controller.rate_hz with a dict (t_s, position_m, velocity_mps, quaternion_wxyz, euler_rad,
    gyro_radps, accel_mps2, rotor_speed_rpm (None unless sensors.rotor_speed.rate_hz > 0),
    ref_position_m, ref_velocity_mps, ref_acceleration_mps2, ref_yaw_rad, ref_yaw_rate_radps).
    log: read log.csv into Result.log (at the scenario's log.rate_hz)."""
    s = load_scenario(scenario, overrides)
    if not log or s.log_rate_hz <= 0:
        return Result(_core.run(s, "", controller), None)
    with tempfile.TemporaryDirectory(prefix="rotorftc_run_") as tmp:
        path = os.path.join(tmp, "log.csv")
        raw = _core.run(s, path, controller)
        return Result(raw, read_log(path))


def keys() -> list:
    """The scenario keys (the schema `rotorftc keys` prints): one dict per key with key, type,
    unit, default (YAML text), range, doc (and choices for enumerations)."""
    return list(_core.key_table())


def keys_markdown() -> str:
    """Exactly what `rotorftc keys` prints."""
    return _core.key_reference_markdown()


class Simulation:
    """One flight of a scenario, one control step per call: you give the rotor commands.

    reset(seed=None) -> obs; step(rotor_cmd_rpm) -> (obs, done). The flight run() flies (the
    same flight builder): initial state, flight rules (sim.*), faults, wind and sensors act as
    in run(); its controller does not fly (you are the controller). obs is a dict of numpy
    arrays: t_s, position_m, velocity_mps, quaternion_wxyz, euler_rad, rates_radps (the truth),
    rotor_speed_rpm, gyro_radps and accel_mps2 (the IMU as a controller gets it: noise, the
    gyro delay, gyro faults), effectiveness (1 - loss per rotor, the fault state) and wind_mps. dt_s is the control period (commands are held for
    dt_s / physics_dt_s physics steps)."""

    def __init__(self, scenario: ScenarioLike = None,
                 overrides: Optional[Mapping[str, Any]] = None):
        self.scenario = load_scenario(scenario, overrides)
        self._sim = _core.Simulation(self.scenario)
        self.dt_s: float = self._sim.dt_s
        self.physics_dt_s: float = self._sim.physics_dt_s
        self.n_rotors: int = self._sim.n_rotors
        #: The controller's model: mass, inertia, effectiveness matrix B (4 x n, per rpm^2),
        #: speed limits, hover speeds.
        self.vehicle: dict = self.scenario.vehicle

    def reset(self, seed: Optional[int] = None) -> dict:
        if seed is not None:
            seed = _integer(seed, "Simulation.reset: seed", 0, MAX_SEED)
        return self._sim.reset(seed)

    def step(self, rotor_cmd_rpm: Sequence[float]):
        return self._sim.step(np.asarray(rotor_cmd_rpm, dtype=np.float64))

    def step_attitude(self, thrust_N: float, euler_cmd_rad: Sequence[float]):
        """One control step flown by the scenario's inner loops (attitude P, robust MRAC --
        off for controller.type indi --, INDI, allocation, with the controller.* gains, built
        from the controller's model with model_error.* and fed the flight's sensors and
        estimate) towards a total thrust (N) and Euler angles [roll, pitch, yaw] (rad): your own
        outer loop."""
        return self._sim.step_attitude(float(thrust_N), np.asarray(euler_cmd_rad, dtype=np.float64))

    def step_rates(self, thrust_N: float, rates_cmd_radps: Sequence[float]):
        """As step_attitude, from a body-rate command [p, q, r] (rad/s): MRAC, INDI, allocation."""
        return self._sim.step_rates(float(thrust_N), np.asarray(rates_cmd_radps, dtype=np.float64))

    def observation(self) -> dict:
        return self._sim.observation()

    @property
    def status(self) -> str:
        return self._sim.status

    @property
    def message(self) -> str:
        return self._sim.message

    @property
    def t_s(self) -> float:
        return self._sim.t_s


class BatchSimulation:
    """n independent flights stepped together, on `threads` threads (default: every core) with
    the GIL released. The numbers are bit-identical to n Simulations of the same scenarios and
    seeds, for any number of threads.

    Three ways to make one:
    - BatchSimulation(scenario, n): n flights of one scenario; flight i has seed
      scenario.seed + i and the scenario's faults (or those given to reset).
    - BatchSimulation(scenario, n, sample={key: distribution, ...}): flight i flies the scenario
      with its own seed and its own values of the sampled keys, drawn from the ranges with the
      campaign file's `sample:` syntax (docs/campaigns.md), e.g.
          sample={"faults.0.rotor": {"integer": [1, 4]},
                  "faults.0.loss": {"uniform": [0.3, 1.0]},
                  "faults.0.t_start_s": {"uniform": [0.5, 2.0]}}
      Flight i is run i of the campaign {base: the scenario, seed: the scenario's seed,
      sample: {samples: 10^7, keys: sample}}: the same draws as `rotorftc campaign` makes.
    - BatchSimulation.from_campaign(path, n=None): flight i is run i of a campaign file (grid,
      samples, seeds), n defaulting to all its runs.
    In the last two, scenario_of(i) is flight i's whole scenario and run_overrides(i) the --set
    list that turns the base into it; every run must keep the base's sim.dt_s,
    controller.rate_hz and rotor count (the flights step together).

    reset(seed=None, faults=None, indices=None, runs=None) -> (obs, done)
        indices: the flights to reset (default: all); the others keep flying.
        seed: one scenario: flight i gets seed + i (default: the scenario's seed). From a
            campaign or sample=: the campaign seed, from which every run's seed and sampled
            values derive (default: the one it was made with).
        runs: from a campaign or sample=: the run each reset flight takes (default: its index),
            e.g. runs = indices + k * n for episode k.
        faults: None (each flight's own faults) or a dict of arrays, one entry per flight reset:
            rotor (1 to n_rotors, as in scenario files; anything else is refused), loss,
            t_start_s.
    step(rotor_cmd_rpm) -> (obs, done): commands of shape (n, n_rotors); flights that are done
    stay where they stopped. obs: the Simulation's arrays with a leading axis n, plus status
    (0 running, 1 completed, 2 diverged, 3 crashed, 4 lost_control)."""

    def __init__(self, scenario: ScenarioLike = None, n: int = 1, threads: Optional[int] = None,
                 overrides: Optional[Mapping[str, Any]] = None,
                 sample: Optional[Mapping[str, Any]] = None):
        base = load_scenario(scenario, overrides)
        n = _integer(n, "BatchSimulation: n", 1, 2**31 - 1)
        if threads is not None:
            threads = _integer(threads, "BatchSimulation: threads", 1, 2**31 - 1,
                               " (None: one per core; more than the cores are capped)")
        if sample is None:
            self._setup(base, _core.BatchSimulation(base, n, threads), None)
            return
        if not isinstance(sample, Mapping) or not sample:
            raise TypeError("sample: expected a dict of scenario key -> distribution, as in a "
                            "campaign's sample.keys (docs/campaigns.md)")
        with tempfile.TemporaryDirectory(prefix="rotorftc_batch_") as tmp:
            base_path = os.path.join(tmp, "scenario.yaml")
            with open(base_path, "w", encoding="utf-8") as f:
                f.write(base.to_yaml())
            path = os.path.join(tmp, "sample.yaml")
            with open(path, "w", encoding="utf-8") as f:
                json.dump({"name": base.name or "batch", "base": base_path, "seed": int(base.seed),
                           "sample": {"samples": _MAX_RUNS, "keys": dict(sample)}}, f,
                          default=_json_default)
            try:
                spec = _core.load_campaign(path)
                core = _core.BatchSimulation(spec, n, threads)
            except InputError as e:
                raise InputError(_relabel(str(e), path, "BatchSimulation(sample=...)")) from None
            except ValueError as e:
                raise ValueError(_relabel(str(e), path, "BatchSimulation(sample=...)")) from None
        self._setup(base, core, spec)

    @classmethod
    def from_campaign(cls, path: Union[str, os.PathLike], n: Optional[int] = None,
                      threads: Optional[int] = None) -> "BatchSimulation":
        """Flight i is run i of the campaign file (its scenario and seed); n: all runs."""
        spec = _core.load_campaign(os.fspath(path))
        n = _integer(spec.runs if n is None else n, "BatchSimulation.from_campaign: n", 1,
                     2**31 - 1)
        if threads is not None:
            threads = _integer(threads, "BatchSimulation.from_campaign: threads", 1, 2**31 - 1,
                               " (None: one per core; more than the cores are capped)")
        self = cls.__new__(cls)
        self._setup(spec.base, _core.BatchSimulation(spec, n, threads), spec)
        return self

    def _setup(self, scenario, core, spec):
        self.scenario = scenario
        self._b = core
        self._spec = spec
        self.n: int = core.n
        self.n_rotors: int = core.n_rotors
        self.threads: int = core.threads
        self.dt_s: float = core.dt_s
        self.physics_dt_s: float = core.physics_dt_s
        self.control_decimation: int = core.control_decimation
        self.vehicle: dict = scenario.vehicle
        #: From a campaign or sample=: the campaign seed of the last reset.
        self.campaign_seed: Optional[int] = None if spec is None else int(core.campaign_seed)
        #: Each flight's scenario seed (turbulence, IMU noise).
        if spec is None:
            self.seeds = np.asarray(scenario.seed + np.arange(self.n), dtype=np.uint64)
        else:
            self.seeds = np.asarray([core.scenario_of(i).seed for i in range(self.n)],
                                    dtype=np.uint64)

    @property
    def campaign_runs(self) -> Optional[int]:
        """Runs of the campaign behind the batch (None for one scenario)."""
        return None if self._spec is None else int(self._b.campaign_runs)

    def reset(self, seed: Optional[int] = None, faults: Optional[Mapping[str, Any]] = None,
              indices: Optional[Sequence[int]] = None, runs: Optional[Sequence[int]] = None):
        idx = np.arange(self.n) if indices is None else np.asarray(indices, dtype=np.int64)
        m = len(idx)
        table = np.zeros((m, 7))  # rotor (0-based), type, loss, t_start_s, ramp_s, period_s, duty
        table[:, 0] = -1  # -1: each flight's own faults
        table[:, 5:7] = (1.0, 0.5)
        if faults is not None:
            table[:, 0] = self._fault_rotors(faults, idx) - 1
            table[:, 1] = self._fault_types(faults, m)
            for col, key in ((2, "loss"), (3, "t_start_s"), (4, "ramp_s"), (5, "period_s"),
                             (6, "duty")):
                if key in faults:
                    table[:, col] = np.broadcast_to(np.asarray(faults[key], dtype=np.float64),
                                                    (m,))
        if self._spec is None:
            if runs is not None:
                raise ValueError("BatchSimulation.reset: runs are given only to a batch made "
                                 "from a campaign (BatchSimulation.from_campaign or sample=)")
            base = self.scenario.seed if seed is None else _integer(
                seed, "BatchSimulation.reset: seed", 0, MAX_SEED - (int(idx.max()) if m else 0),
                f" (flight i has seed + i, at most {MAX_SEED})")
            seeds = (base + idx).astype(np.uint64)
            self.seeds[idx] = seeds
            return self._b.reset([int(i) for i in idx], [int(s) for s in seeds], table)
        run_idx = idx if runs is None else np.broadcast_to(np.asarray(runs, dtype=np.int64), (m,))
        cseed = int(self._spec.seed) if seed is None else _integer(
            seed, "BatchSimulation.reset: seed (the campaign seed)", 0, 2**64 - 1)
        out = self._b.reset_runs([int(i) for i in idx], [int(r) for r in run_idx], cseed, table)
        self.campaign_seed = cseed
        for i in idx:
            self.seeds[i] = self._b.scenario_of(int(i)).seed
        return out

    def _fault_rotors(self, faults: Mapping[str, Any], idx: np.ndarray) -> np.ndarray:
        """faults["rotor"] for the flights `idx`: whole numbers from 1 to n_rotors, else
        ValueError naming the first bad one (0 or -1 is no rotor, not "no fault")."""
        if "rotor" not in faults:
            raise ValueError("BatchSimulation.reset: faults: expected a 'rotor' entry (1 to "
                             f"{self.n_rotors}; faults=None keeps each flight's own faults)")
        given = np.broadcast_to(np.asarray(faults["rotor"]), (len(idx),))
        r = given.astype(np.float64) if given.dtype.kind in "iuf" else np.full(len(idx), np.nan)
        bad = ~((r >= 1) & (r <= self.n_rotors) & (r == np.floor(r)))
        if bad.any():
            j = int(np.argmax(bad))
            raise ValueError(f"BatchSimulation.reset: faults['rotor'][{j}] = {given[j]!r} "
                             f"(flight {int(idx[j])}): expected a rotor number from 1 to "
                             f"{self.n_rotors} (faults=None keeps each flight's own faults)")
        return r.astype(np.int64)

    _FAULT_TYPES = ("step", "ramp", "intermittent")

    def _fault_types(self, faults: Mapping[str, Any], m: int) -> np.ndarray:
        """faults["type"] (default step) as 0 step, 1 ramp, 2 intermittent, one per flight."""
        given = np.broadcast_to(np.asarray(faults.get("type", "step"), dtype=object), (m,))
        out = np.zeros(m)
        for j, t in enumerate(given):
            if t not in self._FAULT_TYPES:
                raise ValueError(f"BatchSimulation.reset: faults['type'][{j}] = {t!r}: expected "
                                 "step, ramp or intermittent")
            out[j] = self._FAULT_TYPES.index(t)
        return out

    def step(self, rotor_cmd_rpm):
        return self._b.step(np.ascontiguousarray(rotor_cmd_rpm, dtype=np.float64))

    def step_setpoints(self, setpoints, attitude: bool = False):
        """Thrust (N) and body rates (rad/s), or with attitude=True Euler angles (rad), shape
        (n, 4), through each flight's inner loops (as Simulation.step_rates / step_attitude);
        enable_inner_loops() first."""
        return self._b.step_setpoints(np.ascontiguousarray(setpoints, dtype=np.float64),
                                      bool(attitude))

    def enable_inner_loops(self) -> None:
        """Builds the scenario's inner loops (attitude P, MRAC, INDI, allocation) beside every
        flight, started again at every reset, for step_setpoints."""
        self._b.enable_inner_loops()

    def set_expert(self, controller_type: str) -> None:
        """Flies the controller `controller_type` (a controller.type name) beside every flight,
        built from the flight's scenario (model_error.* applied) and reset with it; at every
        observation it is asked for its command, which obs["expert_rpm"] holds. Flying that
        command with step() is that controller's own flight."""
        self._b.set_expert(str(controller_type))

    def messages(self) -> list:
        """Why each flight stopped ("" while running or when completed)."""
        return list(self._b.messages())

    def scenario_of(self, i: int) -> Scenario:
        """Flight i's whole scenario (Simulation(b.scenario_of(i)) flies it alone)."""
        return self._b.scenario_of(int(i))

    def run_of(self, i: int) -> int:
        """From a campaign or sample=: the run flight i flies."""
        return int(self._b.run_of(int(i)))

    def run_overrides(self, i: int) -> list:
        """From a campaign or sample=: the --set list (key=value) that turns the base scenario
        into flight i's, its seed included; for a campaign file,
        `rotorftc run BASE --set ...` flies the same run."""
        return list(self._b.run_overrides(int(i)))


_MAX_RUNS = 10_000_000  # campaign::kMaxRuns


def _relabel(message: str, path: str, label: str) -> str:
    """A campaign message about a generated file, said of what the user passed."""
    import re
    return re.sub("^" + re.escape(path) + r"(:\d+)?: ", label + ": ", message).replace(path, label)


def draw_faults(n: int, n_rotors: int = 4, loss=(0.0, 0.5), t_start_s=(0.0, 0.0),
                seed: Optional[int] = None) -> dict:
    """n single-rotor faults for BatchSimulation.reset(faults=...): rotor uniform in
    1..n_rotors, loss uniform in `loss`, onset uniform in `t_start_s` (a number: fixed), from
    numpy's default_rng(seed)."""
    n_rotors = _integer(n_rotors, "draw_faults: n_rotors", 1, 2**31 - 1)
    if seed is not None:
        seed = _integer(seed, "draw_faults: seed", 0, None)
    rng = np.random.default_rng(seed)
    lo, hi = (loss, loss) if np.isscalar(loss) else loss
    t0, t1 = (t_start_s, t_start_s) if np.isscalar(t_start_s) else t_start_s
    return {"rotor": rng.integers(1, int(n_rotors) + 1, size=n),
            "loss": rng.uniform(lo, hi, size=n),
            "t_start_s": rng.uniform(t0, t1, size=n)}


def _location():
    import importlib
    return importlib.import_module("._paths", __name__)  # generated: build tree or install prefix


def cli_path() -> str:
    """The `rotorftc` binary built or installed with this module."""
    return _location().CLI


def data_dir() -> str:
    """The directory holding vehicles/, scenarios/ and campaigns/."""
    return _location().DATA_DIR


def campaign(path: Union[str, os.PathLike], out: Union[str, os.PathLike],
             jobs: Optional[int] = None, force: bool = False, resume: bool = False,
             plot: bool = False, quiet: bool = True, shard: str = "0/1",
             keep_logs: str = "none", style: str = "default",
             allow_large_log: bool = False) -> dict:
    """Flies a campaign file into `out`, in this process, as `rotorftc campaign` does (the same
    checks, runs.csv, summary.md, and figures when plot=True; the options are the CLI's).

    Returns {"out", "runs" (one dict per row of runs.csv), "flown", "resumed", "errors",
    "dropped", "shard_runs", "wall_s", "fly_s", "messages"}. A refused campaign raises InputError
    with the CLI's message, before anything is written; runs that failed have status "error"
    (counted in "errors"). Ctrl-C (KeyboardInterrupt) lets the runs in flight finish and keeps
    every row written: campaign(..., resume=True) finishes it."""
    try:
        r = _core.run_campaign(os.fspath(path), os.fspath(out), int(jobs or 0), bool(resume),
                               bool(force), bool(plot), not quiet, str(shard), str(keep_logs),
                               str(style), bool(allow_large_log))
    except KeyboardInterrupt:
        raise KeyboardInterrupt(
            f"campaign {os.fspath(path)} interrupted; the finished runs are in "
            f"{os.path.join(os.fspath(out), 'runs.csv')}, and "
            f"rotorftc.campaign(..., resume=True) flies the rest") from None
    runs_csv = os.path.join(os.fspath(out), "runs.csv")
    with open(runs_csv, newline="", encoding="utf-8") as f:
        runs = list(csv.DictReader(f))
    return {"out": os.fspath(out), "runs": runs, **dict(r)}


def load_campaign(path: Union[str, os.PathLike]):
    """A checked campaign file (name, seed, seeds, samples, runs, varied_keys, base)."""
    return _core.load_campaign(os.fspath(path))


from . import envs  # noqa: E402,F401  (rotorftc.envs; it uses the classes above)
