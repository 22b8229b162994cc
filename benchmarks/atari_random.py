"""The random agent's score on the Atari games, the floor every result is measured against.

    python benchmarks/atari_random.py [--episodes 8] [--seeds 0 1 2] [--action up] [GAME ...]

A seeded uniform random policy over each game's actions (or, with `--action`, one action
held throughout: `--action up` is Freeway's simplest script), through the same adapter
and ALE v5 defaults (frameskip 4, sticky actions 0.25) as training. Prints each seed's
mean score, and the mean and standard deviation over seeds. Needs the `[atari]` extra.
"""

from __future__ import annotations

import argparse
import time

import gymnasium as gym
import numpy as np

import nudge_dsl.envs.atari as atari


def random_scores(game: str, episodes: int, seed: int, action: str | None = None) -> list[float]:
    env = getattr(atari, game)(gym.make(f"ALE/{game}-v5"))
    rng = np.random.default_rng(seed)
    held = None if action is None else env.action_names.index(action)
    scores = []
    for episode in range(episodes):
        env.reset(seed=seed * 1_000 + episode)
        done, info = False, {}
        while not done:
            choice = held if held is not None else int(rng.integers(env.action_space.n))
            _, _, terminated, truncated, info = env.step(choice)
            done = terminated or truncated
        scores.append(info["score"])
    env.close()
    return scores


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("games", nargs="*", default=["Freeway", "Seaquest", "Kangaroo"])
    parser.add_argument("--episodes", type=int, default=8)
    parser.add_argument("--seeds", type=int, nargs="+", default=[0, 1, 2])
    parser.add_argument("--action", help="hold this action instead of random ones")
    args = parser.parse_args()
    policy = f"`{args.action}` held" if args.action else "uniform random actions"
    print(f"{policy}, {args.episodes} episodes per seed")
    print(f"{'game':<10} {'per seed':<28} {'mean ± sd':>14} {'wall':>8}")
    for game in args.games:
        start = time.perf_counter()
        means = [
            float(np.mean(random_scores(game, args.episodes, s, args.action))) for s in args.seeds
        ]
        spread = f"{np.mean(means):.1f} ± {np.std(means):.1f}"
        per_seed = " / ".join(f"{m:.1f}" for m in means)
        print(f"{game:<10} {per_seed:<28} {spread:>14} {time.perf_counter() - start:>7.0f}s")


if __name__ == "__main__":
    main()
