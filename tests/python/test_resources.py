"""Resources and numbers a Python caller can no longer get wrong (issue 23, item 6): a batch too
large for the memory is refused before it is allocated, threads are at least 1 and at most the
cores, seeds are never negative (they wrapped to 2^64 - 1), and a fault names a rotor 1..n
(rotor 0 or -1 silently meant no fault)."""
import os
import resource

import numpy as np
import pytest

import rotorftc

OVER = {"trajectory.type": "hover", "duration_s": 1, "log.rate_hz": 0}


def test_a_batch_too_large_for_the_memory_is_refused_before_it_is_allocated():
    before = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss  # kB
    # 10^9 flights of about 2.5 kB each: 2.5 TB. It grew to 21 GB until the kernel killed it.
    with pytest.raises(ValueError, match=r"n = 1000000000: the flights need about .* GB of "
                                         r"memory .* more than the .* GB available"):
        rotorftc.BatchSimulation(None, 10**9, threads=1, overrides=OVER)
    grown_mb = (resource.getrusage(resource.RUSAGE_SELF).ru_maxrss - before) / 1024
    assert grown_mb < 200, f"grew by {grown_mb:.0f} MB before refusing"
    with pytest.raises(ValueError, match="n = 100000000000"):
        rotorftc.BatchSimulation(None, 10**11, overrides=OVER)  # past a C int, not a TypeError
    with pytest.raises(ValueError, match="n = 0"):
        rotorftc.BatchSimulation(None, 0, overrides=OVER)


def test_a_batch_that_fits_is_still_made():
    b = rotorftc.BatchSimulation(None, 64, threads=1, overrides=OVER)
    assert b.n == 64


@pytest.mark.parametrize("threads", [0, -3])
def test_threads_below_one_are_refused(threads):
    with pytest.raises(ValueError, match=f"threads = {threads}: expected an integer from 1"):
        rotorftc.BatchSimulation(None, 4, threads=threads, overrides=OVER)


def test_threads_are_capped_at_the_cores_and_the_flights():
    cores = os.cpu_count()
    b = rotorftc.BatchSimulation(None, 4096, threads=10**6, overrides=OVER)
    assert 1 <= b.threads <= cores
    assert rotorftc.BatchSimulation(None, 1, threads=8, overrides=OVER).threads == 1


def test_negative_or_too_large_seeds_are_refused():
    b = rotorftc.BatchSimulation(None, 4, threads=1, overrides=OVER)
    with pytest.raises(ValueError, match="seed = -1"):
        b.reset(seed=-1)
    assert b.seeds.tolist() == [b.scenario.seed + i for i in range(4)]  # untouched
    with pytest.raises(ValueError, match="seed"):
        b.reset(seed=rotorftc.MAX_SEED)  # flight 3 would have MAX_SEED + 3
    b.reset(seed=rotorftc.MAX_SEED - 3)
    assert int(b.seeds[3]) == rotorftc.MAX_SEED
    s = rotorftc.Simulation(None, overrides=OVER)
    with pytest.raises(ValueError, match="seed = -1"):
        s.reset(seed=-1)
    with pytest.raises(TypeError, match="integer"):
        s.reset(seed=1.5)


@pytest.mark.parametrize("rotor", [0, -1, 5, 1.5, np.nan])
def test_a_fault_on_a_rotor_outside_one_to_n_is_refused(rotor):
    b = rotorftc.BatchSimulation(None, 2, threads=1, overrides=OVER)
    with pytest.raises(ValueError, match=r"faults\['rotor'\]\[1\] .* expected a rotor number "
                                         r"from 1 to 4"):
        b.reset(faults={"rotor": [2, rotor], "loss": [0.5, 0.5], "t_start_s": [0, 0]})
    b.reset(faults={"rotor": [2, 4], "loss": [0.5, 0.5], "t_start_s": [0, 0]})
    obs, _ = b.reset(faults={"rotor": [2, 4], "loss": [0.5, 0.5], "t_start_s": [0, 0]})
    hover = b.vehicle["hover_speed_rpm"]
    obs, _ = b.step(np.tile(hover, (2, 1)))
    assert obs["effectiveness"][1][3] == pytest.approx(0.5)  # rotor 4 of flight 1 lost half


def test_the_core_refuses_a_rotor_below_its_own_faults_marker():
    # The module's internal protocol: rotor -1 (0-based) keeps the flight's faults, nothing less.
    core = rotorftc.BatchSimulation(None, 1, threads=1, overrides=OVER)._b
    with pytest.raises(ValueError, match="rotor -1: expected a rotor number from 1 to 4"):
        # faults: rotor (0-based), type, loss, t_start_s, ramp_s, period_s, duty
        core.reset([0], [1], np.array([[-2, 0, 0.5, 0.0, 0.0, 1.0, 0.5]]))


def test_a_campaign_out_that_is_a_file_is_bad_input(tmp_path):
    f = tmp_path / "file"
    f.write_text("mine")
    quick = os.path.join(os.environ.get("ROTORFTC_SOURCE_DIR", "."), "campaigns", "quick.yaml")
    with pytest.raises(rotorftc.InputError, match="not a directory"):
        rotorftc.campaign(quick, str(f))
    assert f.read_text() == "mine"
