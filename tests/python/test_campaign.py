"""rotorftc.campaign runs the CLI's campaign and reads runs.csv."""
import pytest

import rotorftc
from conftest import ROOT


def test_quick_campaign(tmp_path):
    out = tmp_path / "quick"
    res = rotorftc.campaign(f"{ROOT}/campaigns/quick.yaml", out, jobs=2)
    assert len(res["runs"]) == 12
    assert {r["status"] for r in res["runs"]} <= {"completed", "crashed", "diverged"}
    assert (out / "runs.csv").exists()


def test_bad_campaign_raises(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("name: bad\nbase: nowhere.yaml\n")
    with pytest.raises(rotorftc.InputError, match="nowhere.yaml"):
        rotorftc.campaign(bad, tmp_path / "o")
