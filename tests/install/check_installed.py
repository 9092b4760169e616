"""Run by install_test.cmake with PYTHONPATH=<prefix>/lib/python3/dist-packages: the installed
module imports from the prefix, finds the installed CLI and data, and flies a scenario."""
import os

import rotorftc

assert os.path.exists(rotorftc.cli_path()), rotorftc.cli_path()
data = rotorftc.data_dir()
assert os.path.isdir(os.path.join(data, "scenarios")), data
r = rotorftc.run(os.path.join(data, "scenarios", "paper", "healthy.yaml"), {"duration_s": 2})
assert r.status == "completed", r.status
print(os.path.dirname(rotorftc.__file__))
