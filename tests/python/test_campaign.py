"""rotorftc.campaign flies a campaign in this process, as `rotorftc campaign` does."""
import os
import signal
import threading
import time

import pytest

import rotorftc
from conftest import ROOT


def test_quick_campaign(tmp_path):
    out = tmp_path / "quick"
    res = rotorftc.campaign(f"{ROOT}/campaigns/quick.yaml", out, jobs=2)
    assert len(res["runs"]) == 12 and res["flown"] == 12 and res["errors"] == 0
    assert {r["status"] for r in res["runs"]} <= {"completed", "crashed", "diverged"}
    assert (out / "runs.csv").exists() and (out / "summary.md").exists()


def test_same_runs_csv_as_the_cli(tmp_path, cli):
    rotorftc.campaign(f"{ROOT}/campaigns/quick.yaml", tmp_path / "py", jobs=1)
    cli("campaign", f"{ROOT}/campaigns/quick.yaml", "--out", str(tmp_path / "cli"), "--jobs", "2",
        "--no-plot", "--quiet")
    assert (tmp_path / "py" / "runs.csv").read_bytes() == (tmp_path / "cli" / "runs.csv").read_bytes()


def test_bad_campaign_raises(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("name: bad\nbase: nowhere.yaml\n")
    with pytest.raises(rotorftc.InputError, match="nowhere.yaml"):
        rotorftc.campaign(bad, tmp_path / "o")
    assert not (tmp_path / "o").exists()  # refused before anything was written
    with pytest.raises(rotorftc.InputError, match="--shard 3/2"):
        rotorftc.campaign(f"{ROOT}/campaigns/quick.yaml", tmp_path / "o", shard="3/2")
    with pytest.raises(rotorftc.InputError, match="exclude each other"):
        rotorftc.campaign(f"{ROOT}/campaigns/quick.yaml", tmp_path / "o", force=True, resume=True)


def test_existing_output_is_not_overwritten(tmp_path):
    out = tmp_path / "mine"
    out.mkdir()
    (out / "notes.txt").write_text("keep me")
    with pytest.raises(rotorftc.InputError, match="not empty"):
        rotorftc.campaign(f"{ROOT}/campaigns/quick.yaml", out)
    assert (out / "notes.txt").read_text() == "keep me"


def test_ctrl_c_keeps_the_rows_and_resume_finishes(tmp_path):
    camp = tmp_path / "long.yaml"
    runs = 1000
    camp.write_text(f"name: long\nbase: {ROOT}/scenarios/paper/fault50.yaml\nseeds: {runs}\n"
                    "set:\n  duration_s: 20\n  log.rate_hz: 0\n")
    out = tmp_path / "out"
    csv_path = out / "runs.csv"

    def interrupt_after_some_rows():  # Ctrl-C once a few runs are written, however fast or slow
        while True:
            try:
                if csv_path.read_text().count("\n") > 5:
                    break
            except FileNotFoundError:
                pass
            time.sleep(0.005)
        os.kill(os.getpid(), signal.SIGINT)

    watcher = threading.Thread(target=interrupt_after_some_rows, daemon=True)
    watcher.start()
    with pytest.raises(KeyboardInterrupt, match="resume=True"):
        rotorftc.campaign(camp, out, jobs=2)
    watcher.join()
    with open(csv_path) as f:
        kept = sum(1 for _ in f) - 1
    assert 0 < kept < runs  # stopped part way, with what was flown kept
    res = rotorftc.campaign(camp, out, jobs=2, resume=True)
    assert res["resumed"] == kept and res["flown"] == runs - kept
    # The resumed campaign is the one flown straight through.
    rotorftc.campaign(camp, tmp_path / "straight", jobs=2)
    assert (out / "runs.csv").read_bytes() == (tmp_path / "straight" / "runs.csv").read_bytes()
