#!/usr/bin/env python3
"""Hashes of environment rollouts, to show that a speed change changes no number: every action
type, both observations, rewards and a reward_fn, an expert and the residual, action_repeat,
both autoreset modes, sample=, on 1 and 2 threads; plus BatchSimulation.step's arrays. Random
actions (seeded), faults drawn as in training, so episodes end and reset. Run under two builds
and compare the output:

  PYTHONPATH=build/python /usr/bin/python3 bench/env_hash.py [--steps 600] > hashes.txt

from the repository root (the realistic configurations read scenarios/realistic/fault50.yaml).
"""
import argparse
import hashlib

import numpy as np

from rotorftc import BatchSimulation
from rotorftc.envs import RotorFailureEnv, VectorRotorFailureEnv


def _put(h, x):
    if isinstance(x, dict):
        for k in sorted(x):
            h.update(k.encode())
            _put(h, x[k])
    elif isinstance(x, np.ndarray) and x.dtype == object:
        for v in x:
            _put(h, v if v is not None else np.zeros(0))
    elif isinstance(x, (list, tuple)):
        for v in x:
            _put(h, v)
    else:
        a = np.ascontiguousarray(np.asarray(x))
        h.update(str(a.dtype).encode() + str(a.shape).encode())
        h.update(a.tobytes())


CONFIGS = {
    "rotor_speed/truth": dict(),
    "rotor_speed/sensed": dict(observation="sensed"),
    "thrust_rates/truth": dict(action_type="thrust_rates"),
    "thrust_rates/sensed": dict(action_type="thrust_rates", observation="sensed"),
    "thrust_attitude/truth": dict(action_type="thrust_attitude"),
    "thrust_attitude/sensed": dict(action_type="thrust_attitude", observation="sensed"),
    "expert+residual": dict(expert="ftc_indi", residual=True, residual_scale=0.1),
    "expert/thrust_rates": dict(expert="ftc_indi", action_type="thrust_rates"),
    "tracking": dict(reward="tracking"),
    "sparse/ramp+intermittent": dict(reward="sparse", fault_type=["ramp", "intermittent"]),
    "reward_fn": dict(reward_fn=lambda d: -np.abs(d["euler_rad"]).sum(-1) * d["dt_s"]
                      + d["rates_radps"][:, 2] * 1e-3 - d["action"].sum(-1) * 1e-4
                      - d["terminated"] * 1.0 + np.linalg.norm(d["position_error_m"], axis=-1)
                      + d["velocity_mps"].sum(-1)),
    "action_repeat3": dict(action_repeat=3),
    "next_step": dict(autoreset_mode="next_step"),
    "sample": dict(sample={"faults.0.rotor": {"integer": [1, 4]},
                           "faults.0.loss": {"uniform": [0.3, 1.0]},
                           "faults.0.t_start_s": {"uniform": [0.1, 0.5]},
                           "vehicle_overrides.mass_kg": {"uniform": [1.4, 1.8]}},
                   draw_faults=False),
    "realistic/sensed": dict(scenario="scenarios/realistic/fault50.yaml", observation="sensed",
                             action_type="thrust_rates",
                             overrides={"log.rate_hz": 0, "duration_s": 2.0}),
    "short/rotor_speed": dict(overrides={"duration_s": 0.3}),
    "realistic/rotor_speed/truth": dict(scenario="scenarios/realistic/fault50.yaml",
                                        overrides={"log.rate_hz": 0, "duration_s": 0.5}),
}


SHORT = {"duration_s": 0.9}  # episodes end within the rollout (truncated), some earlier


def _short(kw):
    kw = dict(kw)
    kw.setdefault("max_position_error_m", 0.4)  # terminations too
    if "scenario" not in kw:
        kw["overrides"] = dict(SHORT, **kw.get("overrides", {}))
    return kw


def vector(name, kw, threads, n, steps):
    kw = _short(kw)
    mode = kw.pop("autoreset_mode", "same_step")
    venv = VectorRotorFailureEnv(n, threads=threads, autoreset_mode=mode, **kw)
    rng = np.random.default_rng(1)
    h = hashlib.sha256()
    obs, info = venv.reset(seed=3)
    _put(h, obs)
    _put(h, info)
    base = np.tile(venv.hover_action, (n, 1))
    ends = 0
    for k in range(steps):
        if "expert_action" in info and not venv.residual and k % 2 == 0:
            act = info["expert_action"].astype(np.float32)
        else:
            act = base + rng.normal(0.0, 0.15, (n, venv.action_size))
            act[: n // 3] += 0.6  # a third climbs away (terminated: too far) or tumbles
            act = act.astype(np.float32)
        if k % 50 == 7:
            act = act.astype(np.float64) * 1.3  # out of [-1, 1], float64
        obs, r, term, trunc, info = venv.step(act)
        ends += int((term | trunc).sum())
        for x in (obs, r, term, trunc, info):
            _put(h, x)
    return h.hexdigest()[:16], ends


def single(kw, steps):
    kw = {k: v for k, v in _short(kw).items() if k != "autoreset_mode"}
    env = RotorFailureEnv(**kw)
    rng = np.random.default_rng(2)
    h = hashlib.sha256()
    obs, info = env.reset(seed=5)
    _put(h, obs)
    _put(h, {k: v for k, v in info.items() if k != "fault"})
    _put(h, [info["fault"][k] for k in sorted(info["fault"])])
    ends = 0
    for _ in range(steps):
        a = (env.hover_action + rng.normal(0.0, 0.15, env.action_size)
             + (0.6 if ends % 2 else 0.0)).astype(np.float32)
        obs, r, term, trunc, info = env.step(a)
        _put(h, obs)
        _put(h, np.array([r, term, trunc]))
        _put(h, {k: v for k, v in info.items() if k != "fault"})
        if term or trunc:
            ends += 1
            obs, info = env.reset()
            _put(h, obs)
    return h.hexdigest()[:16], ends


def batch(threads, n, steps):
    b = BatchSimulation(None, n, threads, {"trajectory.type": "hover", "log.rate_hz": 0,
                                           "trajectory.hover.position_m": [0, 0, -10]})
    h = hashlib.sha256()
    _put(h, b.reset(seed=1, faults={"rotor": np.arange(n) % 4 + 1, "loss": np.linspace(0, 1, n),
                                    "t_start_s": np.full(n, 0.05)}))
    rng = np.random.default_rng(3)
    hover = np.asarray(b.vehicle["hover_speed_rpm"])
    for _ in range(steps):
        _put(h, b.step(hover + rng.normal(0, 200, (n, len(hover)))))
    return h.hexdigest()[:16]


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--steps", type=int, default=600)
    p.add_argument("--n", type=int, default=37)
    a = p.parse_args()
    for name, kw in CONFIGS.items():
        for threads in (1, 2):
            d, ends = vector(name, kw, threads, a.n, a.steps)
            print(f"VectorRotorFailureEnv {name} threads={threads}: {d} (episodes ended: {ends})",
                  flush=True)
        if "sample" not in kw:
            d, ends = single(kw, a.steps)
            print(f"RotorFailureEnv {name}: {d} (episodes ended: {ends})", flush=True)
    for threads in (1, 2):
        print(f"BatchSimulation.step threads={threads}: {batch(threads, a.n, a.steps)}",
              flush=True)


if __name__ == "__main__":
    main()
