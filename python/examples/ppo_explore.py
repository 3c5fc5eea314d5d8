"""A baseline that learns to explore: independent PPO (IPPO) with one policy shared by every robot,
in the style of CleanRL's single-file ppo.py, trained on generated mazes that change every episode
(`maze?split=train`), on the CPU with PyTorch (`pip install './python[learn]'`).

    python python/examples/ppo_explore.py train [--minutes 14] [--out results/ppo]
    python python/examples/ppo_explore.py evaluate --out results/ppo [--episodes 100]

Each robot is an agent of `swarmex.pettingzoo.VectorParallelExplorationEnv`. It sees a window of
`2 view + 1` cells around itself (by default the whole maze from any cell): the shared map (unknown,
free, obstacle), the frontier, and its Self-Map and Others-Map there (the distances Tang-Jarvis
compares); the network reads the `2 near + 1` cells around the robot one by one and the rest averaged
over blocks, and picks one of the nine moves.
Its reward is the team's newly known cells, shared equally, times `known_reward`, minus its own
energy times `energy_cost`: the team's return is the map it explored, less what the moves cost.

`train` stops at `--total-steps` robot-steps or after `--minutes`, whichever comes first, and writes
into `--out`: `curve.csv` (robot-steps, minutes, mean return and known share of the episodes that
ended in each update, mean episode length), `policy.pt` and `args.json`. `evaluate` runs the policy
(its moves drawn from it, seeded; `--greedy` for its most likely move) on the first `--episodes` maps
of the `test` split and writes `evaluation.csv`:
for each map, the steps the policy took to know everything (SPEC 8) and to know 90%, beside
nearest-frontier's and Tang-Jarvis's from the same starts, and the known share at the step limit.
"""

from __future__ import annotations

import argparse
import csv
import json
import time
from pathlib import Path

import numpy as np
import torch
import torch.nn as nn
from torch.distributions import Categorical

import swarmex
from swarmex.gym import SPLITS
from swarmex.pettingzoo import VectorParallelExplorationEnv

CHANNELS = ("frontier", "self_map", "others_map")


def parse(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("mode", choices=["train", "evaluate"])
    ap.add_argument("--out", default="results/ppo")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--size", type=int, default=25, help="maze width and height in cells")
    ap.add_argument("--robots", type=int, default=4)
    ap.add_argument("--view", type=int, default=24, help="window radius (24 sees a 25 x 25 maze whole)")
    ap.add_argument("--near", type=int, default=7, help="radius of the window seen cell by cell")
    ap.add_argument("--max-steps", type=int, default=400, help="episode limit when training")
    ap.add_argument("--known-reward", type=float, default=0.1)
    ap.add_argument("--energy-cost", type=float, default=0.01)
    ap.add_argument("--num-envs", type=int, default=16)
    ap.add_argument("--num-steps", type=int, default=128, help="steps of each environment an update")
    ap.add_argument("--total-steps", type=int, default=20_000_000, help="robot-steps to train for")
    ap.add_argument("--minutes", type=float, default=14.0, help="wall-clock budget of training")
    ap.add_argument("--lr", type=float, default=2.5e-4)
    ap.add_argument("--gamma", type=float, default=0.99)
    ap.add_argument("--gae-lambda", type=float, default=0.95)
    ap.add_argument("--minibatches", type=int, default=4)
    ap.add_argument("--epochs", type=int, default=4)
    ap.add_argument("--clip", type=float, default=0.2)
    ap.add_argument("--ent-coef", type=float, default=0.01)
    ap.add_argument("--vf-coef", type=float, default=0.5)
    ap.add_argument("--max-grad-norm", type=float, default=0.5)
    ap.add_argument("--threads", type=int, default=0, help="torch and environment threads (0: all cores)")
    ap.add_argument("--episodes", type=int, default=100, help="test maps to evaluate on")
    ap.add_argument("--eval-steps", type=int, default=1000, help="episode limit when evaluating")
    ap.add_argument("--greedy", action="store_true", help="evaluate the most likely move, not a draw")
    args = ap.parse_args(argv)
    if not 0 <= args.near <= args.view:
        ap.error(f"--near {args.near}: expected 0 to --view ({args.view})")
    return args


def maps(split: str, size: int) -> str:
    return f"maze?split={split}&width={size}&height={size}"


def features(obs: dict, agents: list, view: int, scale: float) -> torch.Tensor:
    """Each robot's window as 6 planes: unknown, free, obstacle, frontier, Self-Map, Others-Map
    (distances over `scale`, at most 2, and 2 where no path reaches); robots of every environment
    stacked (environment-major)."""
    side = 2 * view + 1
    planes = []
    for a in agents:
        o = obs[a]
        m = o["map"]
        dist = [np.where(o[k] < 0, 2.0, np.minimum(o[k] / scale, 2.0)) for k in ("self_map", "others_map")]
        planes.append(np.stack([m == 0, m == 1, m == 2, o["frontier"], *dist], axis=1))
    x = np.stack(planes, axis=1).astype(np.float32)  # environments x robots x 6 x side x side
    return torch.from_numpy(x.reshape(-1, 6, side, side))


def layer(module: nn.Module, std: float = np.sqrt(2)) -> nn.Module:
    nn.init.orthogonal_(module.weight, std)
    nn.init.constant_(module.bias, 0.0)
    return module


def convolutions(side: int) -> tuple:
    """Two convolutions (3 x 3, then 3 x 3 at stride 2) over `side` x `side` planes, and their output's
    size."""
    after = (side - 2 - 3) // 2 + 1
    net = nn.Sequential(
        layer(nn.Conv2d(6, 16, 3)), nn.ReLU(),
        layer(nn.Conv2d(16, 32, 3, stride=2)), nn.ReLU(),
        nn.Flatten(),
    )
    return net, 32 * after * after


class Agent(nn.Module):
    """A small convolutional network with a policy head (9 moves) and a value head. It sees the
    `2 near + 1` cells around the robot one by one, and the whole window averaged over 4 x 4 blocks
    (where the unknown space, the frontier and the other robots are, far off)."""

    def __init__(self, view: int, near: int) -> None:
        super().__init__()
        side = 2 * view + 1
        self.crop = slice(view - near, view + near + 1)
        self.pool = 4 if side >= 16 else 1
        self.near, near_size = convolutions(2 * near + 1)
        self.far, far_size = convolutions(side // self.pool)
        self.joint = nn.Sequential(layer(nn.Linear(near_size + far_size, 128)), nn.ReLU())
        self.actor = layer(nn.Linear(128, 9), 0.01)
        self.critic = layer(nn.Linear(128, 1), 1.0)

    def body(self, x: torch.Tensor) -> torch.Tensor:
        near = self.near(x[:, :, self.crop, self.crop])
        far = self.far(nn.functional.avg_pool2d(x, self.pool))
        return self.joint(torch.cat([near, far], dim=1))

    def value(self, x: torch.Tensor) -> torch.Tensor:
        return self.critic(self.body(x)).squeeze(-1)

    def act(self, x: torch.Tensor, action: torch.Tensor | None = None):
        h = self.body(x)
        dist = Categorical(logits=self.actor(h))
        if action is None:
            action = dist.sample()
        return action, dist.log_prob(action), dist.entropy(), self.critic(h).squeeze(-1)


def make_env(args, split: str, num_envs: int, max_steps: int) -> VectorParallelExplorationEnv:
    return VectorParallelExplorationEnv(
        num_envs, map=maps(split, args.size), robots=args.robots, view=args.view, channels=CHANNELS,
        known_reward=args.known_reward, energy_cost=args.energy_cost, max_steps=max_steps,
        threads=args.threads,
    )


def train(args) -> Path:
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    torch.manual_seed(args.seed)
    if args.threads:
        torch.set_num_threads(args.threads)
    env = make_env(args, "train", args.num_envs, args.max_steps)
    agents, robots, n = env.possible_agents, args.robots, args.num_envs
    batch = n * robots
    agent = Agent(args.view, args.near)
    optimizer = torch.optim.Adam(agent.parameters(), lr=args.lr, eps=1e-5)
    side = 2 * args.view + 1
    obs_buf = torch.zeros(args.num_steps, batch, 6, side, side)
    act_buf = torch.zeros(args.num_steps, batch, dtype=torch.long)
    logp_buf = torch.zeros(args.num_steps, batch)
    rew_buf = torch.zeros(args.num_steps, batch)
    done_buf = torch.zeros(args.num_steps, batch)
    val_buf = torch.zeros(args.num_steps, batch)
    gen = torch.Generator().manual_seed(args.seed)

    obs, _ = env.reset(seed=args.seed * 1_000_003)
    x = features(obs, agents, args.view, args.size)
    done = torch.zeros(batch)
    returns = np.zeros(n)
    lengths = np.zeros(n, dtype=np.int64)
    start, steps, update = time.perf_counter(), 0, 0
    per_update = args.num_steps * batch
    rows = []
    while steps + per_update <= args.total_steps and time.perf_counter() - start < args.minutes * 60:
        update += 1
        finished = []
        for t in range(args.num_steps):
            obs_buf[t], done_buf[t] = x, done
            with torch.no_grad():
                action, logp, _, value = agent.act(x)
            act_buf[t], logp_buf[t], val_buf[t] = action, logp, value
            moves = action.numpy().reshape(n, robots)
            obs, rewards, ends, cuts, infos = env.step({a: moves[:, i] for i, a in enumerate(agents)})
            r = np.stack([rewards[a] for a in agents], axis=1)
            ended = ends[agents[0]] | cuts[agents[0]]
            # A step right after an end restarted its environment: not a step of either episode.
            restarted = done.numpy()[::robots] > 0
            returns += r.sum(axis=1)
            lengths += ~restarted
            for e in np.flatnonzero(ended):
                finished.append((returns[e], infos[agents[0]]["known_fraction"][e], lengths[e]))
                returns[e], lengths[e] = 0.0, 0
            rew_buf[t] = torch.from_numpy(r.reshape(-1).astype(np.float32))
            done = torch.from_numpy(np.repeat(ended, robots).astype(np.float32))
            x = features(obs, agents, args.view, args.size)
        steps += per_update

        with torch.no_grad():
            next_value = agent.value(x)
            advantages = torch.zeros_like(rew_buf)
            last = torch.zeros(batch)
            for t in reversed(range(args.num_steps)):
                if t == args.num_steps - 1:
                    nonterminal, following = 1.0 - done, next_value
                else:
                    nonterminal, following = 1.0 - done_buf[t + 1], val_buf[t + 1]
                delta = rew_buf[t] + args.gamma * following * nonterminal - val_buf[t]
                last = delta + args.gamma * args.gae_lambda * nonterminal * last
                advantages[t] = last
            targets = advantages + val_buf

        b_obs = obs_buf.reshape(-1, 6, side, side)
        b_act, b_logp = act_buf.reshape(-1), logp_buf.reshape(-1)
        b_adv, b_ret = advantages.reshape(-1), targets.reshape(-1)
        # The steps that restarted an environment (their observation the last one, their move unused)
        # teach nothing: leave them out.
        kept = torch.nonzero(done_buf.reshape(-1) == 0).squeeze(-1)
        size = kept.shape[0]
        mb = max(1, size // args.minibatches)
        for _ in range(args.epochs):
            order = kept[torch.randperm(size, generator=gen)]
            for k in range(0, size, mb):
                idx = order[k:k + mb]
                _, logp, entropy, value = agent.act(b_obs[idx], b_act[idx])
                ratio = (logp - b_logp[idx]).exp()
                adv = b_adv[idx]
                adv = (adv - adv.mean()) / (adv.std() + 1e-8)
                policy_loss = torch.max(-adv * ratio, -adv * ratio.clamp(1 - args.clip, 1 + args.clip)).mean()
                value_loss = 0.5 * ((value - b_ret[idx]) ** 2).mean()
                loss = policy_loss - args.ent_coef * entropy.mean() + args.vf_coef * value_loss
                optimizer.zero_grad()
                loss.backward()
                nn.utils.clip_grad_norm_(agent.parameters(), args.max_grad_norm)
                optimizer.step()

        minutes = (time.perf_counter() - start) / 60
        if finished:
            ret, known, length = (float(np.mean(v)) for v in zip(*finished))
            rows.append(dict(robot_steps=steps, minutes=round(minutes, 3), episodes=len(finished),
                             mean_return=round(ret, 4), mean_known=round(known, 4),
                             mean_length=round(length, 1)))
            print(f"update {update}: {steps:,} robot-steps, {minutes:.1f} min, {len(finished)} episodes, "
                  f"return {ret:.2f}, known {100 * known:.1f}%, length {length:.0f}", flush=True)
    with open(out / "curve.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=["robot_steps", "minutes", "episodes", "mean_return", "mean_known",
                                          "mean_length"])
        w.writeheader()
        w.writerows(rows)
    torch.save(agent.state_dict(), out / "policy.pt")
    (out / "args.json").write_text(json.dumps(vars(args), indent=2) + "\n")
    return out


def evaluate(args) -> Path:
    out = Path(args.out)
    trained = argparse.Namespace(**json.loads((out / "args.json").read_text()))
    agent = Agent(trained.view, trained.near)
    agent.load_state_dict(torch.load(out / "policy.pt"))
    agent.eval()
    lo = SPLITS["test"].start
    draws = torch.Generator().manual_seed(args.seed)
    rows = []
    for k in range(args.episodes):
        name = f"maze?seed={lo + k}&width={trained.size}&height={trained.size}"
        env = VectorParallelExplorationEnv(
            1, map=name, robots=trained.robots, view=trained.view, channels=CHANNELS,
            max_steps=args.eval_steps, threads=1,
        )
        obs, _ = env.reset(seed=k)
        agents = env.possible_agents
        starts = swarmex.Simulation(name, robots=trained.robots, seed=k, start_seed=k).positions
        assert np.array_equal(obs[agents[0]]["positions"][0], starts), "the strategies start where it does"
        steps, complete, t90 = 0, False, None
        while True:
            with torch.no_grad():
                logits = agent.actor(agent.body(features(obs, agents, trained.view, trained.size)))
            if args.greedy:
                moves = logits.argmax(-1).numpy()
            else:
                moves = torch.multinomial(logits.softmax(-1), 1, generator=draws).squeeze(-1).numpy()
            obs, _, ends, cuts, infos = env.step({a: moves[i : i + 1] for i, a in enumerate(agents)})
            steps += 1
            if t90 is None and infos[agents[0]]["known_fraction"][0] >= 0.9:
                t90 = steps
            if ends[agents[0]][0] or cuts[agents[0]][0]:
                known = float(infos[agents[0]]["known_fraction"][0])
                complete = bool(ends[agents[0]][0]) and known >= 1.0
                break
        row = dict(map=name, policy_steps=steps if complete else "", policy_known=round(known, 4),
                   policy_t90="" if t90 is None else t90)
        for strategy in ("nearest-frontier", "tang-jarvis"):
            report = swarmex.run(env=name, robots=trained.robots, seed=k, start_seed=k, strategy=strategy)
            row[strategy] = report["steps"] if report["complete"] else ""
            row[f"{strategy}_t90"] = "" if report["t90"] is None else report["t90"]
        rows.append(row)
        print(row, flush=True)
    with open(out / "evaluation.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    return out


def main(argv=None):
    args = parse(argv)
    if args.mode == "train":
        train(args)
    else:
        evaluate(args)


if __name__ == "__main__":
    main()
