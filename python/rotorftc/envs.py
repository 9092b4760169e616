"""Learning environments for fault-tolerant control, with Gymnasium's API.

RotorFailureEnv: hold a hover point while one rotor loses part of its effectiveness at a random
time. Gymnasium is optional (it is not packaged by Debian): without it the classes work the
same, with `observation_space` and `action_space` given as the small `Box` below; with it
RotorFailureEnv subclasses gymnasium.Env, both use gymnasium.spaces.Box, and RotorFailureEnv is
registered as "rotorftc/RotorFailure-v0" (gymnasium.make works). VectorRotorFailureEnv follows
gymnasium's vector API (num_envs, single_*_space, autoreset) without subclassing VectorEnv,
whose constructor differs between gymnasium versions. tests/python/test_gymnasium_path.py runs
this path against a stand-in gymnasium package.

Per episode (reset): the fault's rotor is drawn uniformly from 1..n, its loss uniformly from
`loss_range`, its onset uniformly from `onset_range_s`; the flight's seed (turbulence, IMU
noise) is drawn from the same generator.

Observation (float32, length 12 + 2 n): position error p - p_target (m, NED), velocity (m/s),
roll/pitch/yaw (rad), body rates (rad/s), rotor speeds scaled to [-1, 1] over their limits, and
the previous action.

Action: n values in [-1, 1], mapped linearly to each rotor's [min, max] speed (rpm); held for
one control period (the scenario's controller.rate_hz).

Reward per step:  r = 1 - |e_p|^2 - 0.1 |v|^2 - 0.01 |omega|^2   (e_p in m, v in m/s, omega in
rad/s): 1 for every step alive at the target, less for being away, moving, or spinning.
terminated: the flight crashed, diverged or lost control (sim.max_inverted_s), or |e_p| >
max_position_error_m (then r = -10 on that step); truncated: the scenario's duration is over.
The flights are the flight builder's (scenario::FlightBuilder, through BatchSimulation): every
key of the scenario acts as in `rotorftc run`.
"""
from __future__ import annotations

from typing import Any, Mapping, Optional

import numpy as np

from . import BatchSimulation, Simulation

try:  # optional
    import gymnasium as _gym
    from gymnasium import spaces as _spaces
except ImportError:  # pragma: no cover - depends on the machine
    _gym = None
    _spaces = None

__all__ = ["Box", "RotorFailureEnv", "VectorRotorFailureEnv", "HAVE_GYMNASIUM"]

HAVE_GYMNASIUM = _gym is not None

#: The task's default scenario: the built-in S500 holding a hover point, calm air, 10 s.
DEFAULT_OVERRIDES = {"trajectory.type": "hover", "duration_s": 10.0, "log.rate_hz": 0}


class Box:
    """A box of the real line (gymnasium.spaces.Box's fields and sample())."""

    def __init__(self, low, high, shape, dtype=np.float32, seed: Optional[int] = None):
        self.shape = tuple(shape)
        self.dtype = np.dtype(dtype)
        self.low = np.broadcast_to(np.asarray(low, dtype=self.dtype), self.shape).copy()
        self.high = np.broadcast_to(np.asarray(high, dtype=self.dtype), self.shape).copy()
        self._rng = np.random.default_rng(seed)

    def seed(self, seed: Optional[int] = None):
        self._rng = np.random.default_rng(seed)

    def sample(self):
        lo = np.where(np.isfinite(self.low), self.low, -1.0)
        hi = np.where(np.isfinite(self.high), self.high, 1.0)
        return self._rng.uniform(lo, hi).astype(self.dtype)

    def contains(self, x) -> bool:
        x = np.asarray(x)
        return x.shape == self.shape and bool(np.all(x >= self.low) and np.all(x <= self.high))

    def __repr__(self) -> str:
        return f"Box({self.low.min()}, {self.high.max()}, {self.shape}, {self.dtype})"


def _box(low, high, shape):
    if _spaces is not None:
        return _spaces.Box(low=low, high=high, shape=shape, dtype=np.float32)
    return Box(low, high, shape)


_EnvBase = _gym.Env if _gym is not None else object

REWARD_CRASH = -10.0


def _reward(e_p, v, w):
    return 1.0 - np.sum(e_p * e_p, axis=-1) - 0.1 * np.sum(v * v, axis=-1) - \
        0.01 * np.sum(w * w, axis=-1)


class _Task:
    """What the single and the vector environment share: spaces, fault draws, obs, reward."""

    def _setup(self, scenario, overrides, loss_range, onset_range_s, max_position_error_m):
        o = dict(DEFAULT_OVERRIDES) if scenario is None else {}
        o.update(overrides or {})
        self._scenario_arg, self._overrides = scenario, o
        self.loss_range = tuple(float(x) for x in loss_range)
        self.onset_range_s = tuple(float(x) for x in onset_range_s)
        self.max_position_error_m = float(max_position_error_m)

    def _spaces_for(self, vehicle):
        n = int(vehicle["n_rotors"])
        self.n_rotors = n
        self._lo = np.asarray(vehicle["speed_min_rpm"], dtype=np.float64)
        self._hi = np.asarray(vehicle["speed_max_rpm"], dtype=np.float64)
        self.observation_space = _box(-np.inf, np.inf, (12 + 2 * n,))
        self.action_space = _box(-1.0, 1.0, (n,))
        # The action that hovers the healthy vehicle (for baselines and tests).
        self.hover_action = self.rpm_to_action(np.asarray(vehicle["hover_speed_rpm"]))

    def action_to_rpm(self, a):
        a = np.clip(np.asarray(a, dtype=np.float64), -1.0, 1.0)
        return self._lo + 0.5 * (a + 1.0) * (self._hi - self._lo)

    def rpm_to_action(self, rpm):
        return (2.0 * (np.asarray(rpm) - self._lo) / (self._hi - self._lo) - 1.0).astype(np.float32)

    def _draw_fault(self, rng, size=None):
        rotor = rng.integers(1, self.n_rotors + 1, size=size)
        loss = rng.uniform(*self.loss_range, size=size)
        onset = rng.uniform(*self.onset_range_s, size=size)
        return rotor, loss, onset

    def _features(self, obs, target, last_action):
        e_p = obs["position_m"] - target
        rotors = 2.0 * (obs["rotor_speed_rpm"] - self._lo) / (self._hi - self._lo) - 1.0
        parts = [e_p, obs["velocity_mps"], obs["euler_rad"], obs["rates_radps"], rotors,
                 last_action]
        return np.concatenate(parts, axis=-1).astype(np.float32)


class RotorFailureEnv(_Task, _EnvBase):
    """One vehicle; Gymnasium's single-agent API (see the module's doc for obs, action, reward)."""

    metadata = {"render_modes": []}

    def __init__(self, scenario=None, overrides: Optional[Mapping[str, Any]] = None,
                 loss_range=(0.0, 0.5), onset_range_s=(0.5, 2.0), max_position_error_m=5.0):
        self._setup(scenario, overrides, loss_range, onset_range_s, max_position_error_m)
        self._sim = Simulation(scenario, self._overrides)
        self._spaces_for(self._sim.vehicle)
        self._rng = np.random.default_rng()
        self._target = None
        self._last_action = np.zeros(self.n_rotors, dtype=np.float32)
        self.fault = None

    def reset(self, *, seed: Optional[int] = None, options: Optional[Mapping[str, Any]] = None):
        if seed is not None:
            self._rng = np.random.default_rng(seed)
        options = dict(options or {})
        rotor, loss, onset = self._draw_fault(self._rng)
        rotor = int(options.get("rotor", rotor))
        loss = float(options.get("loss", loss))
        onset = float(options.get("t_start_s", onset))
        flight_seed = int(self._rng.integers(0, 2**48))
        # A one-flight batch so that the drawn fault replaces the scenario's (same numbers as a
        # Simulation of that scenario with this fault).
        if not hasattr(self, "_one"):
            self._one = BatchSimulation(self._sim.scenario, 1, threads=1)
        obs, _ = self._one.reset(seed=flight_seed,
                                 faults={"rotor": [rotor], "loss": [loss], "t_start_s": [onset]})
        obs = {k: v[0] for k, v in obs.items()}
        self._target = obs["position_m"].copy()
        self._last_action = np.zeros(self.n_rotors, dtype=np.float32)
        self.fault = {"rotor": rotor, "loss": loss, "t_start_s": onset}
        info = {"fault": dict(self.fault), "seed": flight_seed}
        return self._features(obs, self._target, self._last_action), info

    def step(self, action):
        if self._target is None:
            raise RuntimeError("RotorFailureEnv.step: call reset() first")
        a = np.clip(np.asarray(action, dtype=np.float32), -1.0, 1.0)
        obs, done = self._one.step(self.action_to_rpm(a)[None, :])
        obs = {k: v[0] for k, v in obs.items()}
        self._last_action = a
        e_p = obs["position_m"] - self._target
        status = int(obs["status"])
        # diverged, crashed or lost_control (status >= 2), as the vector environment counts it
        lost = status >= 2 or float(np.linalg.norm(e_p)) > self.max_position_error_m
        reward = REWARD_CRASH if lost else float(
            _reward(e_p, obs["velocity_mps"], obs["rates_radps"]))
        terminated = bool(lost)
        truncated = bool(done[0]) and not terminated
        info = {"t_s": float(obs["t_s"]), "status": status, "fault": dict(self.fault),
                "effectiveness": obs["effectiveness"].copy()}
        return self._features(obs, self._target, a), reward, terminated, truncated, info

    def close(self):
        pass


class VectorRotorFailureEnv(_Task):
    """num_envs vehicles on one BatchSimulation (threads inside, the GIL released), with
    Gymnasium's vector API: reset(seed, options) -> (obs, info), step(actions) -> (obs, rewards,
    terminated, truncated, info); arrays with a leading axis num_envs. Sub-environments that
    end are reset automatically in the same step (their returned obs is the new episode's first;
    info["final_observation"] holds the last one), as in gymnasium's SyncVectorEnv."""

    def __init__(self, num_envs: int, scenario=None, overrides=None, threads=None,
                 loss_range=(0.0, 0.5), onset_range_s=(0.5, 2.0), max_position_error_m=5.0):
        self._setup(scenario, overrides, loss_range, onset_range_s, max_position_error_m)
        self.num_envs = int(num_envs)
        self._batch = BatchSimulation(scenario, self.num_envs, threads, self._overrides)
        self._spaces_for(self._batch.vehicle)
        self.single_observation_space = self.observation_space
        self.single_action_space = self.action_space
        self.observation_space = _box(-np.inf, np.inf, (self.num_envs, 12 + 2 * self.n_rotors))
        self.action_space = _box(-1.0, 1.0, (self.num_envs, self.n_rotors))
        self._rng = np.random.default_rng()
        self._target = np.zeros((self.num_envs, 3))
        self._last_action = np.zeros((self.num_envs, self.n_rotors), dtype=np.float32)

    def _reset_some(self, idx):
        rotor, loss, onset = self._draw_fault(self._rng, size=len(idx))
        seed = int(self._rng.integers(0, 2**48))
        obs, _ = self._batch.reset(seed=seed, indices=idx,
                                   faults={"rotor": rotor, "loss": loss, "t_start_s": onset})
        self._target[idx] = obs["position_m"][idx]
        self._last_action[idx] = 0.0
        return obs

    def reset(self, *, seed: Optional[int] = None, options=None):
        if seed is not None:
            self._rng = np.random.default_rng(seed)
        obs = self._reset_some(np.arange(self.num_envs))
        return self._features(obs, self._target, self._last_action), {}

    def step(self, actions):
        a = np.clip(np.asarray(actions, dtype=np.float32), -1.0, 1.0)
        obs, done = self._batch.step(self.action_to_rpm(a))
        self._last_action = a
        e_p = obs["position_m"] - self._target
        status = obs["status"]
        lost = (status >= 2) | (np.linalg.norm(e_p, axis=1) > self.max_position_error_m)
        reward = np.where(lost, REWARD_CRASH, _reward(e_p, obs["velocity_mps"], obs["rates_radps"]))
        terminated = lost
        truncated = done & ~lost
        features = self._features(obs, self._target, a)
        info = {}
        ended = np.flatnonzero(terminated | truncated)
        if len(ended):
            info["final_observation"] = features[ended].copy()
            info["_final_observation"] = terminated | truncated
            new = self._reset_some(ended)
            features[ended] = self._features(new, self._target, self._last_action)[ended]
        return features, reward.astype(np.float64), terminated, truncated, info

    def close(self):
        pass


if _gym is not None:  # pragma: no cover - depends on the machine
    try:
        _gym.register(id="rotorftc/RotorFailure-v0", entry_point="rotorftc.envs:RotorFailureEnv")
    except Exception:  # already registered (module reloaded)
        pass
