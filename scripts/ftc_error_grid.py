#!/usr/bin/env python3
"""The single-error grid of docs/ftc.md section 6a: one model error at a time, the loss of each
rotor, several seeds, flown with `rotorftc run` (2 flights at a time).

    python3 scripts/ftc_error_grid.py                         # complete loss, the default controller
    python3 scripts/ftc_error_grid.py --loss 0.5              # 50 % loss
    python3 scripts/ftc_error_grid.py -- controller.ftc.fdi.adapt_moment=true \
        controller.ftc.uncertainty.inertia=0.3 controller.ftc.uncertainty.mass=0.1 \
        controller.ftc.uncertainty.thrust_coefficient=0.1

Everything after `--` is passed to every flight as --set. One line per error: flights completed,
RMSE after the onset and settled RMSE (mean, max over the completed flights), the largest altitude
lost, the flights that isolated a healthy rotor (metrics.json `false_isolations` > 0) and those
with a false alarm (an isolation before the onset, `false_alarm`). The controller reads the true
state with no delay (the scenario's defaults) unless a --set says otherwise.
"""
import argparse
import concurrent.futures
import json
import os
import shutil
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
# "True X" of the issue: the controller's model / the truth is the inverse.
ERRORS = [
    ("none", ""),
    ("true inertia +30%", "model_error.inertia_scale=0.769"),
    ("true inertia -30%", "model_error.inertia_scale=1.4286"),
    ("true b -10%", "model_error.thrust_coeff_scale=1.1111"),
    ("true b +10%", "model_error.thrust_coeff_scale=0.9091"),
    ("true mass -10%", "model_error.mass_scale=1.1111"),
    ("true mass +10%", "model_error.mass_scale=0.9091"),
    ("motor 1.5x slower than modelled", "model_error.motor_bandwidth_scale=1.5"),
    ("motor 1.5x faster than modelled", "model_error.motor_bandwidth_scale=0.6667"),
    ("gyro 2 ms late, unknown", "model_error.gyro_delay_steps=1"),
    ("gyro 4 ms late, unknown", "model_error.gyro_delay_steps=2"),
]


def fly(binary, scenario, error, rotor, seed, loss, duration, extra):
    out = tempfile.mkdtemp(prefix="ftc_grid_")
    cmd = [binary, "run", scenario, "--no-plot", "--out", out, "--force",
           "--set", f"seed={seed}", "--set", f"duration_s={duration}",
           "--set", f"faults.0.rotor={rotor}", "--set", f"faults.0.loss={loss}"]
    if error:
        cmd += ["--set", error]
    for kv in extra:
        cmd += ["--set", kv]
    proc = subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    try:
        with open(os.path.join(out, "metrics.json")) as f:
            m = json.load(f)
    except OSError:
        shutil.rmtree(out, ignore_errors=True)
        sys.exit(f"ftc_error_grid: {' '.join(cmd)} failed: {proc.stderr.strip()}")
    shutil.rmtree(out, ignore_errors=True)
    return m


def stats(values):
    v = [x for x in values if isinstance(x, (int, float))]
    return f"{sum(v) / len(v):.3f} [max {max(v):.3f}]" if v else "-"


def main():
    argv = sys.argv[1:]
    extra = []
    if "--" in argv:
        extra = argv[argv.index("--") + 1:]
        argv = argv[:argv.index("--")]
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--scenario", default=os.path.join(ROOT, "scenarios/ftc/complete_loss.yaml"))
    p.add_argument("--loss", type=float, default=1.0)
    p.add_argument("--seeds", default="1,2,3,4,5")
    p.add_argument("--rotors", default="1,2,3,4")
    p.add_argument("--duration", type=float, default=40.0)
    p.add_argument("--binary", default=os.path.join(ROOT, "build/src/app/rotorftc"))
    a = p.parse_args(argv)
    seeds = [int(s) for s in a.seeds.split(",")]
    rotors = [int(r) for r in a.rotors.split(",")]
    jobs = [(name, err, r, s) for name, err in ERRORS for r in rotors for s in seeds]
    with concurrent.futures.ThreadPoolExecutor(2) as ex:
        res = list(ex.map(lambda j: fly(a.binary, a.scenario, j[1], j[2], j[3], a.loss,
                                        a.duration, extra), jobs))
    print("| error | completed | RMSE after onset (m) | settled RMSE (m) | altitude lost, max (m) "
          "| flights with a false isolation | false alarms |")
    print("|---|---|---|---|---|---|---|")
    for name, err in ERRORS:
        rows = [(j, r) for j, r in zip(jobs, res) if j[0] == name]
        done = [m for _, m in rows if m.get("status") == "completed"]
        drops = [m.get("max_altitude_loss_m") for _, m in rows]
        drops = [d for d in drops if isinstance(d, (int, float))]
        wrong = sum(1 for _, m in rows if m.get("false_isolations", 0) > 0)
        alarms = sum(1 for _, m in rows if m.get("false_alarm"))
        drop = f"{max(drops):.2f}" if drops else "-"
        print(f"| {name} | {len(done)}/{len(rows)} | "
              f"{stats([m.get('position_rmse_after_fault_m') for m in done])} | "
              f"{stats([m.get('position_rmse_settled_m') for m in done])} | {drop} | {wrong} | "
              f"{alarms} |")


if __name__ == "__main__":
    main()
