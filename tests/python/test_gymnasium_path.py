"""rotorftc.envs with gymnasium importable. Gymnasium is not packaged by Debian, so a stand-in
package with the part of gymnasium's API the environments use (Env, spaces.Box, register, make)
is put on the path of a fresh interpreter: this checks the code path that subclasses
gymnasium.Env, builds gymnasium.spaces.Box and registers the environment."""
import os
import subprocess
import sys
import textwrap

STUB = textwrap.dedent('''
    import importlib
    import numpy as np
    from . import spaces
    _registry = {}

    class Env:
        metadata = {}
        def close(self):
            pass

    def register(id, entry_point, **kwargs):
        if id in _registry:
            raise ValueError(f"{id} is already registered")
        _registry[id] = entry_point

    def make(id, **kwargs):
        module, name = _registry[id].split(":")
        return getattr(importlib.import_module(module), name)(**kwargs)
''')

SPACES = textwrap.dedent('''
    import numpy as np

    class Box:
        def __init__(self, low, high, shape=None, dtype=np.float32, seed=None):
            self.dtype = np.dtype(dtype)
            self.shape = tuple(shape)
            self.low = np.broadcast_to(np.asarray(low, self.dtype), self.shape)
            self.high = np.broadcast_to(np.asarray(high, self.dtype), self.shape)
            self._rng = np.random.default_rng(seed)
        def seed(self, seed=None):
            self._rng = np.random.default_rng(seed)
        def sample(self):
            return self._rng.uniform(np.maximum(self.low, -1), np.minimum(self.high, 1)).astype(self.dtype)
        def contains(self, x):
            x = np.asarray(x)
            return x.shape == self.shape and bool(np.all(x >= self.low) and np.all(x <= self.high))
''')

CHECK = textwrap.dedent('''
    import gymnasium, numpy as np
    import rotorftc.envs as envs
    assert envs.HAVE_GYMNASIUM
    env = gymnasium.make("rotorftc/RotorFailure-v0")
    assert isinstance(env, gymnasium.Env) and isinstance(env, envs.RotorFailureEnv)
    assert isinstance(env.observation_space, gymnasium.spaces.Box)
    assert isinstance(env.action_space, gymnasium.spaces.Box)
    assert env.action_space.shape == (4,) and env.observation_space.shape == (20,)
    obs, info = env.reset(seed=3)
    assert env.observation_space.contains(np.zeros(20, np.float32)) and obs.dtype == np.float32
    obs, r, term, trunc, info = env.step(env.hover_action)
    assert obs.shape == (20,) and np.isfinite(r)
    venv = envs.VectorRotorFailureEnv(3)
    assert isinstance(venv.single_action_space, gymnasium.spaces.Box)
    assert venv.action_space.shape == (3, 4)
    obs, _ = venv.reset(seed=1)
    obs, r, term, trunc, info = venv.step(np.tile(venv.hover_action, (3, 1)))
    assert obs.shape == (3, 20) and r.shape == (3,)
    print("ok")
''')


def test_environments_with_gymnasium_importable(tmp_path):
    pkg = tmp_path / "gymnasium"
    pkg.mkdir()
    (pkg / "__init__.py").write_text(STUB)
    (pkg / "spaces.py").write_text(SPACES)
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join([str(tmp_path)] + [p for p in sys.path if p])
    p = subprocess.run([sys.executable, "-c", CHECK], capture_output=True, text=True, env=env)
    assert p.returncode == 0 and p.stdout.strip() == "ok", p.stderr
