"""A compact PPO (clipped surrogate, GAE, Gaussian policy) on rotorftc's vector environment,
with Debian's python3-torch. Used by train_ppo.py, evaluate.py and tests/python/test_ppo.py.

The policy sees the environment's observation; the reward it learns from is the environment's
reward divided by the step's length (so an alive step is worth 0.25-1 and a termination
-duration / step), with terminations clipped to TERMINAL_CLIP to keep the value targets in range.
"""
from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np
import torch
from torch import nn

TERMINAL_CLIP = -50.0


@dataclass
class Config:
    task: str = "hover"          # hover: thrust_rates, healthy; residual: ftc_indi + residual
    num_envs: int = 128
    steps: int = 64              # rollout length per update (policy steps)
    action_repeat: int = 10      # control periods per policy step (500 Hz / 10 = 50 Hz)
    gamma: float = 0.99
    lam: float = 0.95
    lr: float = 1e-3
    epochs: int = 4
    minibatches: int = 4
    clip: float = 0.2
    ent_coef: float = 0.0
    vf_coef: float = 0.5
    init_log_std: float = -1.6      # std 0.2 of the action range
    hidden: int = 64
    seconds: float = 540.0       # wall-clock budget of the training
    max_updates: int = 100000
    seed: int = 0
    threads: int = 2
    residual_scale: float = 0.1
    duration_s: float = 3.0      # training episodes (bootstrapped at truncation)
    eval_duration_s: float = 10.0
    init_bias: tuple = ()        # the initial mean action (default 0: hover / the expert)
    reward: str = ""             # "": the task's default (hover_reward; survival); a name of
                                 # REWARD_FNS below, or of rotorftc.envs.REWARDS
    yaw_features: bool = False   # the network sees sin and cos of the yaw angle (and the yaw
                                 # rate at scale 0.1) instead of yaw at scale 10: see obs_scale
    telemetry_hz: float = 0.0    # > 0: the scenario's ESC telemetry (sensors.rotor_speed.rate_hz;
                                 # exact, undelayed), so that the expert measures the rotor speeds
                                 # the residual changes instead of assuming its own command
    prev_action_scale: float = 5.0  # the network's input scale of the previous action (0: the
                                    # policy does not see its own last action)
    reward_from_s: float = 0.0   # > 0: the alive reward of a step before this episode time is
                                 # replaced by its maximum (terminations still count): only the
                                 # settled flight is scored (the evaluation's last 5 s)
    extra: dict = field(default_factory=dict)


def hover_reward(d):
    """The environment's survival reward, less 0.25 dt min(|yaw|, 1 rad) (a reward_fn): the
    hover task's policy must also hold its heading, which survival leaves free (a policy that
    lets the heading drift meets a yaw it never saw in its 3 s training episodes)."""
    from rotorftc.envs import reward_survival
    yaw = np.abs(np.angle(np.exp(1j * d["euler_rad"][:, 2])))
    r = reward_survival(d)
    return np.where(d["terminated"], r, r - 0.25 * d["dt_s"] * np.minimum(yaw, 1.0))


def linear_reward(d):
    """dt (1 - min(|e_p|, 5 m) / 5 m) alive, -duration at a termination (a reward_fn): the
    position error itself, unsaturated up to the 5 m termination, so that every centimetre counts
    the same at 2 m as at 2 cm (survival saturates at 1 m, tracking is flat beyond ~1 m and at
    centimetres); the evaluation's settled error is the mean of |e_p|."""
    e = np.minimum(np.linalg.norm(d["position_error_m"], axis=-1), 5.0)
    return np.where(d["terminated"], -d["duration_s"], d["dt_s"] * (1.0 - e / 5.0))


REWARD_FNS = {"hover": hover_reward, "linear": linear_reward}


def make_env(cfg: Config, num_envs=None, duration_s=None, **kw):
    from rotorftc.envs import DEFAULT_OVERRIDES, VectorRotorFailureEnv
    over = dict(DEFAULT_OVERRIDES, duration_s=duration_s or cfg.duration_s)
    if cfg.telemetry_hz > 0:
        over["sensors.rotor_speed.rate_hz"] = float(cfg.telemetry_hz)
    if cfg.task == "hover":
        args = dict(action_type="thrust_rates", loss_range=(0.0, 0.0),
                    rate_limit_radps=(2.0, 2.0, 2.0), reward_fn=hover_reward)
    elif cfg.task == "residual":
        args = dict(action_type="rotor_speed", expert="ftc_indi", residual=True,
                    residual_scale=cfg.residual_scale, loss_range=(0.5, 1.0))
    else:
        raise ValueError(f"task = {cfg.task!r}: expected hover or residual")
    if cfg.reward in REWARD_FNS:
        args["reward_fn"] = REWARD_FNS[cfg.reward]
    elif cfg.reward:
        args.pop("reward_fn", None)
        args["reward"] = cfg.reward
    args["action_repeat"] = cfg.action_repeat
    args.update(cfg.extra)
    args.update(kw)
    return VectorRotorFailureEnv(num_envs or cfg.num_envs, overrides=over, threads=cfg.threads,
                                 **args)


class Agent(nn.Module):
    def __init__(self, obs_size, act_size, hidden, init_log_std, yaw_features=False):
        super().__init__()
        self.yaw_features = bool(yaw_features)
        inputs = obs_size + (1 if self.yaw_features else 0)
        self.actor = nn.Sequential(nn.Linear(inputs, hidden), nn.Tanh(),
                                   nn.Linear(hidden, hidden), nn.Tanh(),
                                   nn.Linear(hidden, act_size))
        self.critic = nn.Sequential(nn.Linear(inputs, hidden), nn.Tanh(),
                                    nn.Linear(hidden, hidden), nn.Tanh(), nn.Linear(hidden, 1))
        # the initial mean action is 0: hover thrust and no rates, or exactly the expert
        nn.init.zeros_(self.actor[-1].weight)
        nn.init.zeros_(self.actor[-1].bias)
        self.log_std = nn.Parameter(torch.full((act_size,), float(init_log_std)))
        self.obs_scale = nn.Parameter(torch.ones(obs_size), requires_grad=False)

    def features(self, obs):
        """The network's input: the observation times obs_scale; with yaw_features the yaw
        angle (entry 8) as sin(yaw) and, appended, cos(yaw) (while spinning the yaw sweeps
        through +-pi twice a second: at scale 10 it saturated the first layer and jumped at
        the wrap)."""
        x = obs * self.obs_scale
        if self.yaw_features:
            yaw = obs[..., 8:9]
            x = torch.cat([x[..., :8], torch.sin(yaw), x[..., 9:], torch.cos(yaw)], dim=-1)
        return x

    def dist(self, obs):
        mean = self.actor(self.features(obs))
        return torch.distributions.Normal(mean, self.log_std.exp())

    def value(self, obs):
        return self.critic(self.features(obs)).squeeze(-1)

    def act(self, obs_np):
        """The deterministic policy (the mean), for evaluation."""
        with torch.no_grad():
            return self.actor(self.features(torch.as_tensor(obs_np))).numpy().astype(np.float64)


def obs_scale(env, yaw_features=False, prev_action_scale=5.0):
    """Input scale per observation entry: hovering, the errors are centimetres and the angles
    hundredths of a radian, which a tanh network barely sees at scale 1. With yaw_features (the
    spinning hover after a rotor loss: yaw rate about 13 rad/s, yaw sweeping +-pi) the yaw
    rate at 0.1 (1.3 instead of 39), roll and pitch rates at 1 and the yaw entry unscaled
    (Agent.features takes its sine and cosine)."""
    n = env.single_observation_space.shape[0]
    s = np.ones(n)
    s[0:6] = 4.0      # position error (m), velocity (m/s)
    s[6:9] = 10.0     # roll, pitch, yaw (rad)
    s[9:12] = 3.0     # body rates (rad/s)
    if yaw_features:
        s[8], s[9:11], s[11] = 1.0, 1.0, 0.1
    s[n - env.action_size:] = prev_action_scale  # the previous action
    return s


def train(cfg: Config, log=print, on_update=None):
    """Trains; returns (agent, curve) with curve rows (env steps, wall s, mean training reward
    per policy step of the rollout, episodes ended, terminations, mean return of the episodes
    that ended (the environment's reward, NaN if none ended)). on_update(update, agent,
    env_steps), if given, is called before the first update (update 0: the initial policy) and
    after every update (1, 2, ...); its time counts in the budget."""
    torch.manual_seed(cfg.seed)
    torch.set_num_threads(1)
    env = make_env(cfg)
    obs, _ = env.reset(seed=cfg.seed)
    n, T = env.num_envs, cfg.steps
    agent = Agent(obs.shape[1], env.action_size, cfg.hidden, cfg.init_log_std, cfg.yaw_features)
    with torch.no_grad():  # errors of centimetres and milliradians: magnify them
        agent.obs_scale[:] = torch.as_tensor(obs_scale(env, cfg.yaw_features,
                                                       cfg.prev_action_scale),
                                             dtype=torch.float32)
        if cfg.init_bias:
            agent.actor[-1].bias[:] = torch.as_tensor(cfg.init_bias, dtype=torch.float32)
    opt = torch.optim.Adam(agent.parameters(), lr=cfg.lr, eps=1e-5)
    step_s = env.dt_s * cfg.action_repeat
    buf_o = torch.zeros((T, n, obs.shape[1]))
    buf_a = torch.zeros((T, n, env.action_size))
    buf_lp, buf_r, buf_v = torch.zeros((T, n)), torch.zeros((T, n)), torch.zeros((T, n))
    buf_done, buf_term = torch.zeros((T, n)), torch.zeros((T, n))
    buf_next_v = torch.zeros((T, n))
    curve, t0, env_steps = [], time.time(), 0
    if on_update is not None:
        on_update(0, agent, 0)
    ep_ret = np.zeros(n)   # the environment's own reward, summed over the running episode
    ep_t = np.zeros(n)     # policy steps into the running episode
    finished = []          # returns of the episodes that ended since the last curve row
    for update in range(cfg.max_updates):
        if time.time() - t0 > cfg.seconds:
            break
        ended = terms = 0
        for t in range(T):
            o = torch.as_tensor(obs)
            with torch.no_grad():
                d = agent.dist(o)
                a = d.sample()
                buf_lp[t] = d.log_prob(a).sum(-1)
                buf_v[t] = agent.value(o)
            obs, r, term, trunc, info = env.step(a.numpy().astype(np.float64))
            env_steps += n * cfg.action_repeat
            ep_ret += r
            ep_t += 1
            if cfg.reward_from_s > 0:
                early = ~term & (ep_t * step_s <= cfg.reward_from_s + 1e-9)
                r = np.where(early, step_s, r)
            for i in np.flatnonzero(term | trunc):
                finished.append(ep_ret[i])
                ep_ret[i] = 0.0
                ep_t[i] = 0
            r = np.maximum(r / step_s, TERMINAL_CLIP)
            buf_o[t], buf_a[t], buf_r[t] = o, a, torch.as_tensor(r, dtype=torch.float32)
            done = term | trunc
            buf_done[t] = torch.as_tensor(done, dtype=torch.float32)
            buf_term[t] = torch.as_tensor(term, dtype=torch.float32)
            # the value after the step: of the final observation where an episode ended by
            # truncation (it bootstraps), 0 where it terminated
            nv = np.zeros(n, dtype=np.float32)
            if done.any():
                idx = np.flatnonzero(trunc)
                if len(idx):
                    fo = torch.as_tensor(np.stack([info["final_obs"][i] for i in idx]))
                    with torch.no_grad():
                        nv[idx] = agent.value(fo).numpy()
            buf_next_v[t] = torch.as_tensor(nv)
            ended += int(done.sum())
            terms += int(term.sum())
        with torch.no_grad():
            last_v = agent.value(torch.as_tensor(obs))
        adv = torch.zeros((T, n))
        gae = torch.zeros(n)
        for t in reversed(range(T)):
            v_next = last_v if t == T - 1 else buf_v[t + 1]
            v_next = torch.where(buf_done[t] > 0, buf_next_v[t], v_next)
            delta = buf_r[t] + cfg.gamma * v_next - buf_v[t]
            gae = delta + cfg.gamma * cfg.lam * (1.0 - buf_done[t]) * gae
            adv[t] = gae
        ret = adv + buf_v
        bo, ba = buf_o.reshape(T * n, -1), buf_a.reshape(T * n, -1)
        blp, badv, bret = buf_lp.reshape(-1), adv.reshape(-1), ret.reshape(-1)
        mb = T * n // cfg.minibatches
        g = torch.Generator().manual_seed(cfg.seed * 100003 + update)
        for _ in range(cfg.epochs):
            perm = torch.randperm(T * n, generator=g)
            for k in range(cfg.minibatches):
                j = perm[k * mb:(k + 1) * mb]
                d = agent.dist(bo[j])
                lp = d.log_prob(ba[j]).sum(-1)
                ratio = (lp - blp[j]).exp()
                a_ = badv[j]
                a_ = (a_ - a_.mean()) / (a_.std() + 1e-8)
                pg = -torch.min(ratio * a_, ratio.clamp(1 - cfg.clip, 1 + cfg.clip) * a_).mean()
                vl = 0.5 * ((agent.value(bo[j]) - bret[j]) ** 2).mean()
                loss = pg + cfg.vf_coef * vl - cfg.ent_coef * d.entropy().sum(-1).mean()
                opt.zero_grad()
                loss.backward()
                nn.utils.clip_grad_norm_(agent.parameters(), 0.5)
                opt.step()
        mean_r = float(buf_r.mean())
        mean_ret = float(np.mean(finished)) if finished else float("nan")
        curve.append((env_steps, time.time() - t0, mean_r, ended, terms, mean_ret))
        finished = []
        if on_update is not None:
            on_update(update + 1, agent, env_steps)
        if update % 10 == 0:
            log(f"update {update:4d}  env steps {env_steps:10d}  {time.time() - t0:6.1f} s  "
                f"mean reward/step {mean_r:8.3f}  episodes ended {ended:4d} (terminated {terms}, "
                f"mean return {mean_ret:7.3f})"
                f"  std {agent.log_std.exp().detach().numpy().round(3)}  value loss {float(vl):.2f}")
    env.close()
    return agent, curve


def evaluate(cfg: Config, policy, episodes=100, seed=12345, faults=False):
    """Runs the deterministic `policy(obs) -> actions` (None: zero actions) on `episodes`
    environments with action_repeat 1 over one episode each (the same draws for any policy:
    the environments' seed is fixed). Returns, per environment: survived (the full episode),
    the mean |e_p| over the last half of the episode (settled error, m) and over all of it, and
    with faults=True the draws' faults (rotor, loss, t_start_s, type) too."""
    env = make_env(cfg, num_envs=episodes, duration_s=cfg.eval_duration_s, action_repeat=1)
    obs, info = env.reset(seed=seed)
    n = env.num_envs
    alive = np.ones(n, dtype=bool)
    survived = np.zeros(n, dtype=bool)
    steps = int(round(cfg.eval_duration_s / env.dt_s))
    err = np.zeros((steps, n))
    repeat = cfg.action_repeat
    a = np.zeros((n, env.action_size))
    for t in range(steps):
        if t % repeat == 0 and policy is not None:
            a = policy(obs)
        obs, r, term, trunc, info = env.step(a)
        e = np.linalg.norm(env._obs["position_m"] - env._obs["ref_position_m"], axis=1)
        err[t] = np.where(alive & ~(term | trunc), e, np.nan)
        survived |= alive & trunc
        alive &= ~(term | trunc)
        if not alive.any():
            break
    half = steps // 2
    with np.errstate(all="ignore"):
        settled = np.nanmean(err[half:], axis=0)
        whole = np.nanmean(err, axis=0)
    if faults:
        return survived, settled, whole, {k: np.copy(v) for k, v in env._faults.items()}
    return survived, settled, whole
