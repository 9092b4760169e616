"""Learning environments for fault-tolerant control, with Gymnasium 1.x's API (docs/python.md).

RotorFailureEnv (one vehicle) and VectorRotorFailureEnv (num_envs vehicles on one
BatchSimulation) fly the same task through the same code (_Task): hold the scenario's reference
(by default a hover point 10 m up, for 10 s) while a rotor fails at a random time.

Gymnasium is optional (Debian does not package it). Without it the classes work the same, with
the module's own Box for their spaces, and still offer `unwrapped`, `np_random`, `spec = None`,
`metadata` and `render()`. With it RotorFailureEnv subclasses gymnasium.Env, the spaces are
gymnasium.spaces.Box, and "rotorftc/RotorFailure-v0" is registered.

Per episode (reset): unless draw_faults=False, one fault replaces the scenario's: its rotor
uniform over 1..n (or `fault_rotor`), its type drawn uniformly from `fault_type` (step, ramp,
intermittent), its loss uniform in `loss_range` (default 0-1: up to a complete loss), its onset
uniform in `onset_range_s`; ramp faults ramp from 0 over `ramp_s`, intermittent ones switch
with `period_s` and `duty`. With `sample=` (the campaign `sample:` syntax of
BatchSimulation) every episode is a fresh run of that campaign: any scenario key randomised.
The flight's seed (turbulence, IMU noise) is drawn from the environment's generator.

Actions (`action_type`), each a vector in [-1, 1] held for one control period:
  rotor_speed      n values, mapped linearly to each rotor's [min, max] speed (rpm);
  thrust_rates     collective thrust T = T_hover (1 + a0) (N, clipped to [0, 2 T_hover]) and
                   body rates a1..a3 times rate_limit_radps, flown by the scenario's inner loops
                   (MRAC when on, INDI, allocation: Simulation.step_rates);
  thrust_attitude  the same thrust and roll, pitch, yaw a1..a3 times attitude_limit_rad
                   (Simulation.step_attitude).
`action_repeat` (default 1) holds each action for that many control periods (one env step;
rewards summed). Values outside [-1, 1] are clipped; a non-finite action or one of the wrong shape is refused
(ValueError naming the expected shape).
With `expert="ftc_indi"` (any controller.type) that controller flies beside the vehicle, seeing
what it would see in its own flight; info["expert_action"] is its rotor command for the current
observation, as a rotor_speed action (float64, unclipped), and info["expert_rpm"] the same in
rpm. Flying expert_action as the action (action_type rotor_speed) is that controller's flight.
With residual=True (rotor_speed only) the flown command is the expert's plus
residual_scale * a (in action units, i.e. residual_scale * a * (max - min) / 2 rpm).

Observation (float32), `observation`:
  truth   position error p - p_ref (m, NED), velocity (m/s), roll/pitch/yaw (rad), true body
          rates (rad/s), rotor speeds scaled to [-1, 1] over their limits, the previous action:
          12 + n + action size values;
  sensed  what the flight's estimator gives (position error, velocity, Euler angles of the
          estimate) and its IMU as a controller sees it (gyro, accelerometer: noise, bias,
          delay), and the previous action: 15 + action size values.

Reward (`reward`): per step, bounded; every built-in variant gives an alive step a reward in
[0, dt] (dt the control period, so a whole episode earns at most its duration D in seconds)
and the terminating step -D: any episode that terminates scores below 0 and any that survives
scores at least 0, so survival dominates.
  survival (default)  dt (1 - 0.5 min(|e_p| / 1 m, 1) - 0.25 min(|v| / 1 m/s, 1)): at least
                      0.25 dt while alive; no term on the body rates, so a spinning hover
                      (ftc_indi after a complete loss) is not punished for its yaw rate;
  tracking            dt exp(-|e_p|^2 / (0.5 m)^2);
  sparse              dt.
`reward_fn(d)` replaces it: d holds arrays with a leading axis num_envs (position_error_m,
velocity_mps, euler_rad, rates_radps, action, terminated) and dt_s, duration_s; it returns one
finite number per environment.

terminated: the flight crashed, diverged, lost control (sim.max_inverted_s) or |e_p| >
max_position_error_m (true position); truncated: only at the scenario's duration, when not
terminated. Both environments alike.
"""
from __future__ import annotations

from typing import Any, Mapping, Optional

import numpy as np

from . import BatchSimulation

try:  # optional
    import gymnasium as _gym
    from gymnasium import spaces as _spaces
except ImportError:  # pragma: no cover - depends on the machine
    _gym = None
    _spaces = None

__all__ = ["Box", "RotorFailureEnv", "VectorRotorFailureEnv", "HAVE_GYMNASIUM", "REWARDS",
           "ACTION_TYPES", "OBSERVATIONS", "DEFAULT_OVERRIDES"]

HAVE_GYMNASIUM = _gym is not None

#: The task's default scenario: the built-in S500 holding a hover point 10 m up, calm air, 10 s.
DEFAULT_OVERRIDES = {"trajectory.type": "hover", "trajectory.hover.position_m": [0.0, 0.0, -10.0],
                     "duration_s": 10.0, "log.rate_hz": 0}

ACTION_TYPES = ("rotor_speed", "thrust_rates", "thrust_attitude")
OBSERVATIONS = ("truth", "sensed")
FAULT_TYPES = ("step", "ramp", "intermittent")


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


# ---------------------------------------------------------------------------------------------
# Rewards: d holds arrays with a leading axis num_envs, and dt_s, duration_s.

def _terminal(d, alive):
    return np.where(d["terminated"], -d["duration_s"], alive)


def reward_survival(d):
    e = np.minimum(np.linalg.norm(d["position_error_m"], axis=-1), 1.0)
    v = np.minimum(np.linalg.norm(d["velocity_mps"], axis=-1), 1.0)
    return _terminal(d, d["dt_s"] * (1.0 - 0.5 * e - 0.25 * v))


def reward_tracking(d):
    e2 = np.sum(d["position_error_m"] ** 2, axis=-1)
    return _terminal(d, d["dt_s"] * np.exp(-e2 / 0.25))


def reward_sparse(d):
    return _terminal(d, np.full(len(d["terminated"]), d["dt_s"]))


REWARDS: dict = {"survival": reward_survival, "tracking": reward_tracking,
                 "sparse": reward_sparse}


def _range(x, what):
    lo, hi = (float(x), float(x)) if np.isscalar(x) else (float(x[0]), float(x[1]))
    if not (np.isfinite(lo) and np.isfinite(hi) and lo <= hi):
        raise ValueError(f"{what} = {x!r}: expected a number or a range (low, high), low <= high")
    return lo, hi


class _Task:
    """What both environments are: one BatchSimulation, fault draws, actions, observations,
    rewards, termination, per sub-environment."""

    def _setup(self, num_envs, scenario, overrides, threads, *, action_type="rotor_speed",
               observation="truth", reward="survival", reward_fn=None, expert=None,
               residual=False, residual_scale=0.2, loss_range=(0.0, 1.0),
               onset_range_s=(0.5, 2.0), fault_type="step", fault_rotor=None, ramp_s=(0.5, 2.0),
               period_s=(0.2, 1.0), duty=(0.3, 0.7), draw_faults=True, sample=None,
               max_position_error_m=5.0, rate_limit_radps=(5.0, 5.0, 5.0),
               attitude_limit_rad=(0.6, 0.6, np.pi), action_repeat=1):
        if action_type not in ACTION_TYPES:
            raise ValueError(f"action_type = {action_type!r}: expected one of {ACTION_TYPES}")
        if observation not in OBSERVATIONS:
            raise ValueError(f"observation = {observation!r}: expected one of {OBSERVATIONS}")
        if reward_fn is None:
            if reward not in REWARDS:
                raise ValueError(f"reward = {reward!r}: expected one of {tuple(REWARDS)} "
                                 "(or reward_fn=callable)")
            reward_fn = REWARDS[reward]
        elif not callable(reward_fn):
            raise TypeError("reward_fn: expected a callable d -> one reward per environment")
        if residual and (expert is None or action_type != "rotor_speed"):
            raise ValueError("residual=True: needs expert=<controller type> and "
                             "action_type='rotor_speed'")
        types = (fault_type,) if isinstance(fault_type, str) else tuple(fault_type)
        if not types or any(t not in FAULT_TYPES for t in types):
            raise ValueError(f"fault_type = {fault_type!r}: expected one of {FAULT_TYPES} or a "
                             "list of them (drawn uniformly)")
        self.action_type, self.observation_type = action_type, observation
        self.reward_fn = reward_fn
        self.expert, self.residual = expert, bool(residual)
        self.residual_scale = float(residual_scale)
        self.loss_range = _range(loss_range, "loss_range")
        if not (0.0 <= self.loss_range[0] and self.loss_range[1] <= 1.0):
            raise ValueError(f"loss_range = {loss_range!r}: expected a range within [0, 1]")
        self.onset_range_s = _range(onset_range_s, "onset_range_s")
        self.ramp_s, self.period_s = _range(ramp_s, "ramp_s"), _range(period_s, "period_s")
        self.duty = _range(duty, "duty")
        self.fault_types, self.fault_rotor = types, fault_rotor
        self.draw_faults = bool(draw_faults)
        self.max_position_error_m = float(max_position_error_m)
        if not (isinstance(action_repeat, (int, np.integer)) and 1 <= action_repeat <= 10000):
            raise ValueError(f"action_repeat = {action_repeat!r}: expected a whole number of "
                             "control periods from 1 to 10000")
        self.action_repeat = int(action_repeat)
        self.rate_limit_radps = np.broadcast_to(np.asarray(rate_limit_radps, float), (3,)).copy()
        self.attitude_limit_rad = np.broadcast_to(np.asarray(attitude_limit_rad, float),
                                                  (3,)).copy()
        o = dict(DEFAULT_OVERRIDES) if scenario is None else {}
        o.update(overrides or {})
        self.num_envs = int(num_envs)
        self._batch = BatchSimulation(scenario, self.num_envs, threads, o, sample=sample)
        self._sampled = sample is not None
        self._next_run = 0
        if action_type != "rotor_speed":
            self._batch.enable_inner_loops()
        if expert is not None:
            self._batch.set_expert(expert)
        self.dt_s = float(self._batch.dt_s)
        self.duration_s = float(self._batch.scenario.duration_s)
        self._spaces_for(self._batch.vehicle)
        # The observation features, the built-in rewards, the outcome and the infos' arrays are
        # computed in C++ on the batch's threads, each flight right after its step, with the
        # numpy code's operations in its order (bit-identical); a reward_fn gets the arrays of d.
        builtin = {reward_survival: 0, reward_tracking: 1, reward_sparse: 2}
        self._core = self._batch._b
        self._core.set_env(self.observation_type == "sensed", builtin.get(reward_fn, -1),
                           self.action_size, self.max_position_error_m, self.dt_s,
                           self.duration_s, [float(x) for x in self._lo],
                           [float(x) for x in self._hi])
        # The action mapping too (_fly): clipped and mapped per flight on the batch's threads.
        lim = self.rate_limit_radps if action_type == "thrust_rates" else self.attitude_limit_rad
        self._core.set_actions(ACTION_TYPES.index(action_type), self.residual,
                               self.residual_scale, self.hover_thrust_N,
                               [float(x) for x in lim])
        self._rng = np.random.default_rng()
        self._view = None  # the last step's arrays (features, outcome, infos); None before reset
        self._last_action = np.zeros((self.num_envs, self.action_size), dtype=np.float32)

    def _spaces_for(self, vehicle):
        n = int(vehicle["n_rotors"])
        self.n_rotors = n
        self._lo = np.asarray(vehicle["speed_min_rpm"], dtype=np.float64)
        self._hi = np.asarray(vehicle["speed_max_rpm"], dtype=np.float64)
        self.hover_thrust_N = float(vehicle["mass_kg"]) * float(vehicle["gravity_mps2"])
        self.action_size = n if self.action_type == "rotor_speed" else 4
        size = (12 + n if self.observation_type == "truth" else 15) + self.action_size
        self.single_observation_space = _box(-np.inf, np.inf, (size,))
        self.single_action_space = _box(-1.0, 1.0, (self.action_size,))
        #: The action that hovers the healthy vehicle, for baselines and tests.
        if self.action_type == "rotor_speed":
            self.hover_action = self.rpm_to_action(np.asarray(vehicle["hover_speed_rpm"]))
        else:
            self.hover_action = np.zeros(4, dtype=np.float32)

    # -- actions ---------------------------------------------------------------------------
    def action_to_rpm(self, a):
        a = np.clip(np.asarray(a, dtype=np.float64), -1.0, 1.0)
        return self._lo + 0.5 * (a + 1.0) * (self._hi - self._lo)

    def rpm_to_action(self, rpm):
        return (2.0 * (np.asarray(rpm) - self._lo) / (self._hi - self._lo) - 1.0).astype(np.float32)

    def _check_action(self, action, shape):
        a = np.asarray(action)
        if a.shape != shape or a.dtype.kind not in "iuf":
            raise ValueError(f"{type(self).__name__}.step: action of shape {a.shape} and dtype "
                             f"{a.dtype}: expected numbers of shape {shape}")
        a = np.ascontiguousarray(a, dtype=np.float64 if a.dtype == np.float64 else np.float32)
        if not np.isfinite(a).all():
            raise ValueError(f"{type(self).__name__}.step: non-finite action {action!r}: "
                             f"expected finite numbers of shape {shape} in [-1, 1]")
        return a

    def _fly(self, a, last_action):
        """a: (num_envs, action_size), finite, float32 or float64; last_action: a float32 array
        of that shape, which gets the clipped actions (the features' action columns). One
        control step of every flight; returns its arrays (features, outcome, infos).
        In C++ (BatchSimulation.env_act), per flight with these operations in this order:
        c = clip(a as float64, -1, 1); rotor_speed: rpm = lo + 0.5 (c + 1) (hi - lo), or with
        the residual expert_rpm + residual_scale c (0.5 (hi - lo)); otherwise thrust
        T_hover (1 + c0) and c1..c3 times the rate or attitude limits."""
        return self._core.env_act(a, last_action)

    def _advance(self, a, last_action):
        """One environment step: the action held for action_repeat control periods; rewards
        summed over them, an environment that ends keeps its last observation."""
        if self.action_repeat == 1:
            v = self._fly(a, last_action)
            self._view = v
            r, t, tr = self._outcome(v, a)
            return v, r + 0.0, t.copy(), tr.copy()  # as 0 + r below (-0.0 -> 0.0)
        n = self.num_envs
        total = np.zeros(n)
        term = np.zeros(n, dtype=bool)
        trunc = np.zeros(n, dtype=bool)
        final = None
        for _ in range(self.action_repeat):
            v = self._fly(a, last_action)
            self._view = v  # the residual's expert command is the latest
            r, t, tr = self._outcome(v, a)
            active = ~(term | trunc)
            total[active] += r[active]
            if final is None:
                final = dict(v)
            else:
                for k, x in v.items():
                    final[k][active] = x[active]
            term |= t & active
            trunc |= tr & active
            if (term | trunc).all():
                break
        return final, total, term, trunc

    # -- episodes --------------------------------------------------------------------------
    def _reset_flights(self, idx):
        m = len(idx)
        rng = self._rng
        faults = None
        if self.draw_faults:
            rotor = rng.integers(1, self.n_rotors + 1, size=m) if self.fault_rotor is None \
                else np.full(m, int(self.fault_rotor))
            kinds = np.asarray(self.fault_types, dtype=object)[
                rng.integers(0, len(self.fault_types), size=m)]
            faults = {"rotor": rotor, "type": kinds, "loss": rng.uniform(*self.loss_range, m),
                      "t_start_s": rng.uniform(*self.onset_range_s, m),
                      "ramp_s": rng.uniform(*self.ramp_s, m),
                      "period_s": rng.uniform(*self.period_s, m),
                      "duty": rng.uniform(*self.duty, m)}
        if self._sampled:
            runs = (self._next_run + np.arange(m)) % self._batch.campaign_runs
            self._next_run += m
            seed = int(self._campaign_seed)
            self._batch.reset(seed=seed, faults=faults, indices=idx, runs=runs)
        else:
            seed = int(rng.integers(0, 2**40))
            # flight i gets seed + i: distinct streams within the batch
            self._batch.reset(seed=seed, faults=faults, indices=idx)
        self._last_action[idx] = 0.0
        self._faults = getattr(self, "_faults", {})
        if faults is not None:
            for k in ("rotor", "loss", "t_start_s"):
                arr = self._faults.setdefault(k, np.zeros(self.num_envs))
                arr[idx] = faults[k]
            kinds = self._faults.setdefault("type", np.full(self.num_envs, "step", dtype=object))
            kinds[idx] = faults["type"]
        return self._core.env_view(self._last_action)

    def _begin(self, seed):
        if seed is not None:
            self._rng = np.random.default_rng(seed)
        elif not hasattr(self, "_seeded"):
            self._rng = np.random.default_rng()
        self._seeded = True
        self._campaign_seed = int(self._rng.integers(0, 2**63))
        self._next_run = 0
        self._view = self._reset_flights(np.arange(self.num_envs))

    @property
    def _obs(self):
        """Every flight's observation now (BatchSimulation.step's dict; None before reset)."""
        return None if self._view is None else self._core.observation()[0]

    @staticmethod
    def _features(view):
        """The observation (float32): truth: p - p_ref, v, Euler angles, body rates, rotor
        speeds scaled to [-1, 1], the last action; sensed: the estimate's p - p_ref, v, Euler
        angles, the IMU's gyro and accelerometer, the last action (written by C++)."""
        return view["features"]

    def _outcome(self, view, a):
        """rewards, terminated, truncated of the step that led to view (a: the action):
        terminated when diverged, crashed, lost control (status >= 2) or |p - p_ref| >
        max_position_error_m; truncated at the time limit (status 1) when not terminated."""
        terminated, truncated = view["terminated"], view["truncated"]
        if "reward" in view:  # a built-in reward, computed with the outcome
            r = view["reward"]
        else:
            d = {"position_error_m": view["position_error_m"],
                 "velocity_mps": view["velocity_mps"], "euler_rad": view["euler_rad"],
                 "rates_radps": view["rates_radps"], "action": a, "terminated": terminated,
                 "dt_s": self.dt_s, "duration_s": self.duration_s}
            r = np.asarray(self.reward_fn(d), dtype=np.float64)
        if r.shape != (self.num_envs,) or not np.isfinite(r).all():
            raise ValueError(f"reward_fn returned {r.shape} values: expected {self.num_envs} "
                             "finite numbers, one per environment")
        return r, terminated, truncated

    def _infos(self, obs, idx=None):
        """Per-environment infos as arrays (rows idx, default all)."""
        sel = slice(None) if idx is None else idx
        info = {"t_s": obs["t_s"][sel], "status": obs["status"][sel],
                "effectiveness": obs["effectiveness"][sel],
                "seed": self._batch.seeds[sel].astype(np.int64)}
        for k, v in getattr(self, "_faults", {}).items():
            info["fault_" + k] = v[sel].copy()
        if self.expert is not None:
            rpm = obs["expert_rpm"][sel]
            info["expert_rpm"] = rpm.copy()
            info["expert_action"] = 2.0 * (rpm - self._lo) / (self._hi - self._lo) - 1.0
        return info

    # -- what Gymnasium's Env has -----------------------------------------------------------
    @property
    def unwrapped(self):
        return self

    @property
    def np_random(self) -> np.random.Generator:
        """The generator of the episodes' draws (faults, flight seeds)."""
        return self._rng

    def render(self):
        """No render modes (render_mode is None): returns None."""
        return None

    def close(self):
        pass


def _masked(info, n):
    out = {}
    masks = np.ones((len(info), n), dtype=bool)  # one array per key (rows of one block)
    for (k, v), m in zip(info.items(), masks):
        out[k] = v
        out["_" + k] = m
    return out


class RotorFailureEnv(_Task, _EnvBase):
    """One vehicle; Gymnasium's Env API. See the module's doc for actions, observations,
    rewards and faults; keyword arguments as VectorRotorFailureEnv's."""

    metadata = {"render_modes": []}
    render_mode = None
    spec = None

    def __init__(self, scenario=None, overrides: Optional[Mapping[str, Any]] = None, **kw):
        self._setup(1, scenario, overrides, 1, **kw)
        self.observation_space = self.single_observation_space
        self.action_space = self.single_action_space
        self._ended = False

    @property
    def fault(self):
        f = getattr(self, "_faults", {})
        return {k: (v[0].item() if hasattr(v[0], "item") else v[0]) for k, v in f.items()}

    def reset(self, *, seed: Optional[int] = None, options: Optional[Mapping[str, Any]] = None):
        """options: rotor, loss, t_start_s, type fix this episode's fault."""
        options = dict(options or {})
        fixed = {k: options.pop(k) for k in ("rotor", "loss", "t_start_s", "type")
                 if k in options}
        if options:
            raise ValueError(f"RotorFailureEnv.reset: options {sorted(options)}: expected "
                             "rotor, loss, t_start_s, type")
        if fixed and not self.draw_faults:
            raise ValueError("RotorFailureEnv.reset: options fix the drawn fault, and "
                             "draw_faults=False draws none")
        self._begin(seed)
        if fixed:
            self._fixed_reset(fixed)
        self._ended = False
        view = self._view
        info = {k: v[0] for k, v in self._infos(view).items()}
        info["fault"] = self.fault
        return self._features(view)[0], info

    def _fixed_reset(self, fixed):
        f = {k: np.asarray([v[0]]) for k, v in self._faults.items()}
        for k, v in fixed.items():
            f[k] = np.asarray([v])
        f["ramp_s"], f["period_s"], f["duty"] = ([np.mean(self.ramp_s)],
                                                 [np.mean(self.period_s)],
                                                 [np.mean(self.duty)])
        seed = int(self._batch.seeds[0])
        self._batch.reset(seed=seed, faults=f, indices=[0])
        self._view = self._core.env_view(self._last_action)
        for k in ("rotor", "loss", "t_start_s", "type"):
            self._faults[k][0] = f[k][0]

    def step(self, action):
        if self._view is None:
            raise RuntimeError("RotorFailureEnv.step: call reset() first")
        if self._ended:
            raise RuntimeError("RotorFailureEnv.step: the episode has ended (terminated or "
                               "truncated): call reset()")
        a = self._check_action(action, self.single_action_space.shape)[None, :]
        last = np.empty(a.shape, dtype=np.float32)  # the clipped action (written by _fly)
        view, r, term, trunc = self._advance(a, last)
        self._last_action = last
        self._view = view
        self._ended = bool(term[0] or trunc[0])
        info = {k: v[0] for k, v in self._infos(view).items()}
        info["fault"] = self.fault
        return (self._features(view)[0], float(r[0]), bool(term[0]), bool(trunc[0]), info)


class VectorRotorFailureEnv(_Task):
    """num_envs vehicles on one BatchSimulation (its threads, the GIL released), with
    Gymnasium 1.x's VectorEnv API: reset(seed, options) -> (obs, infos), step(actions) -> (obs,
    rewards, terminated, truncated, infos), arrays with a leading axis num_envs; infos a dict
    of arrays, each key with a boolean mask "_key".

    autoreset_mode (metadata["autoreset_mode"]):
      "same_step" (default): a sub-environment that ends is reset in the same step; the
          returned observation is its new episode's first, infos["final_obs"] (an object array
          of num_envs entries, None where nothing ended) holds its last observation and
          infos["final_info"] its last infos (a dict of arrays with masks), "_final_obs" and
          "_final_info" mark which ended. The other infos are the new episode's.
      "next_step": it is reset at the next step(), whose action for it is ignored; that step
          returns its first observation, reward 0, terminated = truncated = False.
    """

    metadata = {"render_modes": [], "autoreset_mode": "same_step"}
    render_mode = None
    spec = None

    def __init__(self, num_envs: int, scenario=None, overrides=None, threads=None,
                 autoreset_mode: str = "same_step", **kw):
        if autoreset_mode not in ("same_step", "next_step"):
            raise ValueError(f"autoreset_mode = {autoreset_mode!r}: expected same_step or "
                             "next_step")
        self._setup(num_envs, scenario, overrides, threads, **kw)
        self.autoreset_mode = autoreset_mode
        self.metadata = dict(self.metadata, autoreset_mode=self._mode_value(autoreset_mode))
        n = self.num_envs
        self.observation_space = _box(-np.inf, np.inf,
                                      (n,) + self.single_observation_space.shape)
        self.action_space = _box(-1.0, 1.0, (n, self.action_size))
        self._pending = np.zeros(n, dtype=bool)  # next_step: reset at the next step

    @staticmethod
    def _mode_value(mode):
        modes = getattr(getattr(_gym, "vector", None), "AutoresetMode", None)
        if modes is None:
            return mode
        return modes.SAME_STEP if mode == "same_step" else modes.NEXT_STEP

    def reset(self, *, seed: Optional[int] = None, options=None):
        if options:
            raise ValueError(f"VectorRotorFailureEnv.reset: options {options!r}: none expected")
        self._begin(seed)
        self._pending[:] = False
        return (self._features(self._view), _masked(self._infos(self._view), self.num_envs))

    def step(self, actions):
        if self._view is None:
            raise RuntimeError("VectorRotorFailureEnv.step: call reset() first")
        n = self.num_envs
        a = self._check_action(actions, (n, self.action_size))
        pending = np.flatnonzero(self._pending)
        last = np.empty(a.shape, dtype=np.float32)  # the clipped actions (written by _fly)
        obs, r, term, trunc = self._advance(a, last)
        self._last_action = last
        if len(pending):  # next_step: these restart now, their action unused
            obs = self._reset_flights(pending)
            r[pending], term[pending], trunc[pending] = 0.0, False, False
            self._pending[:] = False
        features = self._features(obs)
        infos = _masked(self._infos(obs), n)
        ended = np.flatnonzero(term | trunc)
        if self.autoreset_mode == "next_step":
            self._pending[ended] = True
        elif len(ended):
            mask = term | trunc
            final_obs = np.full(n, None, dtype=object)
            for i in ended:
                final_obs[i] = features[i].copy()
            final_info = {}
            for k, v in self._infos(obs).items():
                final_info[k] = v
                final_info["_" + k] = mask.copy()
            obs = self._reset_flights(ended)
            new = self._features(obs)
            features[ended] = new[ended]
            infos = _masked(self._infos(obs), n)
            infos.update({"final_obs": final_obs, "_final_obs": mask,
                          "final_info": final_info, "_final_info": mask.copy()})
        self._view = obs
        return features, r, term, trunc, infos


if _gym is not None:  # pragma: no cover - depends on the machine
    try:
        _gym.register(id="rotorftc/RotorFailure-v0", entry_point="rotorftc.envs:RotorFailureEnv")
    except Exception:  # already registered (module reloaded)
        pass
