"""Train a small policy on ``diffdrive/GoToPose-v0`` with a policy gradient written in numpy.

The policy is linear in four features of the observation, in the polar coordinates of the
pose-regulation literature: the distance ``rho`` times ``cos(alpha)`` (how much of the way
is straight ahead), the goal's bearing ``alpha``, the angle ``beta = heading error - alpha``
still to turn after arriving, and a constant. Actions are Gaussian about ``W @ features``
(then clipped to [-1, 1] by the environment). It learns with REINFORCE: discounted
returns-to-go, a per-step baseline (the batch mean), normalised advantages, and Adam.

Each iteration runs ``--envs`` robots of the compiled vector environment for one episode
length (300 steps of 0.1 s) and reports the fraction of the episodes that ended in it at
the goal, which rises from zero (the untrained policy is noise) as the policy learns to
drive to the pose. (Episodes run on across iterations, autoreset; the first iteration's
episodes all time out, the second counts only those that end early.) The exit status is 0
when the last iteration's success rate is above the first's.

Usage: ``python docs/examples/train_gotopose.py [--iterations N] [--envs N] [--seed S]``
(``--quick`` for a short run). Needs ``pip install 'diffdrive[gym]'``.
"""

from __future__ import annotations

import argparse
import sys
import time

import gymnasium as gym
import numpy as np

import diffdrive.gym  # noqa: F401  (registers the environments)


def features(obs: np.ndarray) -> np.ndarray:
    """``(n, 4)`` features ``[rho cos(alpha), alpha, beta, 1]`` of observations ``(n, D)``."""
    rho, ca, sa, ce, se = obs[:, 0], obs[:, 1], obs[:, 2], obs[:, 3], obs[:, 4]
    alpha = np.arctan2(sa, ca)
    beta = np.arctan2(se * ca - ce * sa, ce * ca + se * sa)  # heading error - alpha, wrapped
    return np.stack([rho * ca * 10.0, alpha, beta, np.ones_like(rho)], axis=1)


class Adam:
    """The Adam update for one parameter array (ascent)."""

    def __init__(self, shape: tuple[int, ...], lr: float) -> None:
        self.m = np.zeros(shape)
        self.v = np.zeros(shape)
        self.t = 0
        self.lr = lr

    def step(self, grad: np.ndarray) -> np.ndarray:
        """The change to add to the parameters for gradient ``grad``."""
        self.t += 1
        self.m = 0.9 * self.m + 0.1 * grad
        self.v = 0.999 * self.v + 0.001 * grad**2
        mh = self.m / (1 - 0.9**self.t)
        vh = self.v / (1 - 0.999**self.t)
        return self.lr * mh / (np.sqrt(vh) + 1e-8)


def train(iterations: int, n_envs: int, seed: int, sigma: float = 0.4) -> list[float]:
    """Run the policy gradient; return each iteration's success rate."""
    envs = gym.make_vec("diffdrive/GoToPose-v0", num_envs=n_envs)
    horizon = envs.unwrapped.task.n_steps // envs.unwrapped.task.control_every
    rng = np.random.default_rng(seed)
    w = np.zeros((2, 4))
    opt = Adam(w.shape, lr=0.05)
    gamma = 0.98
    obs, _ = envs.reset(seed=seed)
    rates = []
    print(f"{'iteration':>9} {'episodes':>8} {'success':>8} {'mean reward':>12} {'time [s]':>8}")
    for it in range(iterations):
        t0 = time.perf_counter()
        feats = np.zeros((horizon, n_envs, 4))
        noise = np.zeros((horizon, n_envs, 2))
        rewards = np.zeros((horizon, n_envs))
        live = np.zeros((horizon, n_envs), dtype=bool)  # a real step (not an autoreset)
        ends = np.zeros((horizon, n_envs), dtype=bool)
        restart = np.zeros(n_envs, dtype=bool)
        done = success = 0
        for k in range(horizon):
            f = features(obs)
            eps = rng.standard_normal((n_envs, 2))
            actions = (f @ w.T + sigma * eps).astype(np.float32)
            obs, r, term, trunc, info = envs.step(actions)
            feats[k], noise[k], rewards[k] = f, eps, r
            live[k] = ~restart
            ends[k] = term | trunc
            done += int(np.sum(ends[k]))
            success += int(np.sum(info["is_success"] & info["_is_success"]))
            restart = ends[k]
        # discounted returns-to-go within each episode
        ret = np.zeros((horizon, n_envs))
        acc = np.zeros(n_envs)
        for k in range(horizon - 1, -1, -1):
            acc = np.where(ends[k], 0.0, acc)
            acc = rewards[k] + gamma * acc
            ret[k] = acc
        adv = ret - ret.mean(axis=1, keepdims=True)
        adv = np.where(live, adv, 0.0)
        adv /= adv[live].std() + 1e-8
        # d log pi / d W = (a - mu) / sigma^2 * features = eps / sigma * features
        grad = np.einsum("kn,kni,knj->ij", adv, noise, feats) / (sigma * live.sum())
        w += opt.step(grad)
        rate = success / max(done, 1)
        rates.append(rate)
        print(
            f"{it:9d} {done:8d} {rate:8.1%} {rewards[live].mean():12.4f} "
            f"{time.perf_counter() - t0:8.2f}",
            flush=True,
        )
    envs.close()
    print("learned W (rows v, omega; columns rho cos alpha, alpha, beta, 1):")
    print(np.array2string(w, precision=3))
    return rates


def main(argv: list[str] | None = None) -> int:
    """Command line: train, print the progress, exit 0 if the success rate rose."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--iterations", type=int, default=40)
    ap.add_argument("--envs", type=int, default=256)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--quick", action="store_true", help="10 iterations of 128 robots")
    args = ap.parse_args(argv)
    if args.quick:
        args.iterations, args.envs = 10, 128
    if args.iterations < 2 or args.envs < 1:
        print("train_gotopose: need --iterations >= 2 and --envs >= 1", file=sys.stderr)
        return 2
    rates = train(args.iterations, args.envs, args.seed)
    first, last = rates[0], rates[-1]
    print(f"success rate: first iteration {first:.1%}, last iteration {last:.1%}")
    return 0 if last > first else 1


if __name__ == "__main__":
    sys.exit(main())
