#!/usr/bin/env python3
"""rotorftc from Python, end to end (walkthrough.md explains each step):

1. fly the paper's 50% fault with its controller and print the metrics;
2. sweep the fault level and see where the vehicle stops holding the helix;
3. fly a controller written here (a geometric PD law) on the healthy helix;
4. a Monte Carlo batch: 512 hovering vehicles, each with its own random fault, flown together
   by a vectorised numpy controller;
5. plot with matplotlib when it is installed (apt-get install python3-matplotlib).

    PYTHONPATH=build/python /usr/bin/python3 examples/python/fly.py [--out figures_dir]
"""
import argparse
import os
import time

import numpy as np

import rotorftc

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
FAULT50 = os.path.join(ROOT, "scenarios", "paper", "fault50.yaml")
HEALTHY = os.path.join(ROOT, "scenarios", "paper", "healthy.yaml")


class GeometricPd:
    """Position PD with acceleration feed-forward, attitude PD on SO(3) (Lee et al. 2010),
    mixer = pseudo-inverse of the effectiveness matrix, rotor speeds clipped to the limits."""

    def __init__(self, vehicle, kp=4.0, kd=4.0, kr=64.0, kw=14.0):
        self.m, self.g, self.J = vehicle["mass_kg"], vehicle["gravity_mps2"], vehicle["inertia_kgm2"]
        self.P = np.linalg.pinv(vehicle["effectiveness_matrix"])
        self.lo, self.hi = vehicle["speed_min_rpm"] ** 2, vehicle["speed_max_rpm"] ** 2
        self.kp, self.kd, self.kr, self.kw = kp, kd, kr, kw

    def reset(self, obs):
        pass

    def update(self, o):
        w, x, y, z = o["quaternion_wxyz"]
        R = np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
                      [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
                      [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]])
        a = (o["ref_acceleration_mps2"] - self.kp * (o["position_m"] - o["ref_position_m"])
             - self.kd * (o["velocity_mps"] - o["ref_velocity_mps"]))
        f = self.m * (a - np.array([0.0, 0.0, self.g]))  # NED: gravity along +z
        thrust = max(0.0, -f @ R[:, 2])                   # rotors push along -z_B
        zd = -f / np.linalg.norm(f)
        psi = o["ref_yaw_rad"]
        yd = np.cross(zd, [np.cos(psi), np.sin(psi), 0.0])
        yd /= np.linalg.norm(yd)
        Rd = np.column_stack([np.cross(yd, zd), yd, zd])
        E = 0.5 * (Rd.T @ R - R.T @ Rd)
        om = o["gyro_radps"]
        M = self.J * (-self.kr * np.array([E[2, 1], E[0, 2], E[1, 0]]) - self.kw * om) \
            + np.cross(om, self.J * om)
        return np.sqrt(np.clip(self.P @ np.concatenate([[thrust], M]), self.lo, self.hi))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--out", default=None, help="directory for the PNG figures (needs matplotlib)")
    args = ap.parse_args()

    # 1. The paper's experiment.
    r = rotorftc.run(FAULT50)
    m = r.metrics
    print(f"fault50: {r.status}, position RMSE {m['position_rmse_m']:.3f} m, "
          f"after the fault {m['position_rmse_after_fault_m']:.3f} m, "
          f"rotor 1 saturated {100 * m['rotor_saturation_fraction'][0]:.1f}% of the time")

    # 2. A sweep of the loss, 20 s flights.
    sweep = []
    for loss in (0.0, 0.2, 0.4, 0.5, 0.55, 0.6):
        s = rotorftc.run(FAULT50, {"faults.0.loss": loss, "duration_s": 20}, log=False)
        sweep.append((loss, s.status, s.metrics["position_rmse_m"]))
        print(f"  loss {loss:.2f}: {s.status:9s} RMSE {s.metrics['position_rmse_m']:.3f} m")

    # 3. Your own controller, flown like a built-in one (same metrics, same log).
    vehicle = rotorftc.load_scenario(HEALTHY).vehicle
    pd = rotorftc.run(HEALTHY, {"duration_s": 20}, controller=GeometricPd(vehicle))
    print(f"geometric PD on the healthy helix: {pd.status}, "
          f"RMSE {pd.metrics['position_rmse_m']:.3f} m")

    # 4. Monte Carlo: 512 hovering vehicles, a random rotor loses U(0, 0.6) of its
    #    effectiveness at U(0.5, 1.5) s. All are flown together by one vectorised numpy law
    #    (altitude and attitude PD, yaw left free, pseudo-inverse mixer): which losses does
    #    such a simple controller survive for 5 s?
    n = 512
    b = rotorftc.BatchSimulation(None, n, overrides={"trajectory.type": "hover", "duration_s": 5,
                                                     "log.rate_hz": 0})
    v = b.vehicle
    rng = np.random.default_rng(0)
    faults = {"rotor": rng.integers(1, 5, n), "loss": rng.uniform(0, 0.6, n),
              "t_start_s": rng.uniform(0.5, 1.5, n)}
    obs, done = b.reset(seed=1, faults=faults)
    z_ref = obs["position_m"][:, 2].copy()
    P = np.linalg.pinv(v["effectiveness_matrix"])
    lo, hi = v["speed_min_rpm"] ** 2, v["speed_max_rpm"] ** 2
    t0 = time.perf_counter()
    while not done.all():
        thrust = v["mass_kg"] * (v["gravity_mps2"] + 4.0 * (obs["position_m"][:, 2] - z_ref)
                                 + 3.0 * obs["velocity_mps"][:, 2])
        e = obs["euler_rad"] * np.array([1.0, 1.0, 0.0])       # yaw free
        moment = v["inertia_kgm2"] * (-64.0 * e - 14.0 * obs["gyro_radps"])
        moment[:, 2] = 0.0                                     # no yaw moment asked for
        wrench = np.column_stack([thrust, moment])             # (n, 4)
        obs, done = b.step(np.sqrt(np.clip(wrench @ P.T, lo, hi)))
    wall = time.perf_counter() - t0
    survived = obs["status"] == 1
    print(f"batch of {n}: 5 s in {wall:.2f} s wall; survived {survived.sum()} of {n}")
    for a, c in ((0.0, 0.2), (0.2, 0.4), (0.4, 0.5), (0.5, 0.6)):
        sel = (faults["loss"] >= a) & (faults["loss"] < c)
        print(f"  loss {a:.1f}-{c:.1f}: {survived[sel].mean():5.0%} of {sel.sum()} survive")

    # 5. Figures.
    if args.out:
        try:
            import matplotlib
            matplotlib.use("Agg")
            import matplotlib.pyplot as plt
        except ImportError:
            print("matplotlib is not installed: apt-get install python3-matplotlib")
            return
        os.makedirs(args.out, exist_ok=True)
        log = r.log
        fig, ax = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
        for i in range(1, 5):
            ax[0].plot(log["t_s"], log[f"omega{i}_rpm"], label=f"rotor {i}")
        ax[0].set_ylabel("rotor speed (rpm)")
        ax[0].legend()
        ax[1].plot(log["t_s"], -log["z_m"], label="altitude")
        ax[1].plot(pd.log["t_s"], -pd.log["z_m"], label="altitude, geometric PD, healthy")
        ax[1].set_xlabel("t (s)")
        ax[1].set_ylabel("altitude -z (m)")
        ax[1].legend()
        fig.savefig(os.path.join(args.out, "fault50.png"), dpi=100)
        fig, ax = plt.subplots(figsize=(6, 4))
        ax.scatter(faults["loss"], obs["t_s"], s=8, c=survived, cmap="coolwarm_r")
        ax.set_xlabel("loss of effectiveness")
        ax.set_ylabel("time flown (s)")
        fig.savefig(os.path.join(args.out, "monte_carlo.png"), dpi=100)
        print(f"wrote {args.out}/fault50.png, {args.out}/monte_carlo.png")


if __name__ == "__main__":
    main()
