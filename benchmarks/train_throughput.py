"""End-to-end training steps per second on MeetingRoom 1×4, side by side in one run:
ω-NUDGE (at the default schedule and `--preset fast`), NUDGE flat and neural flat PPO
(this toolkit), and Stable-Baselines3 PPO (MLP 64×64, the thesis's update schedule: 512
steps per update, batches of 256, 6 epochs) on the same vector environment where the
`bench` extra (stable-baselines3) is installed; each against the thesis's own code as
quoted (it is not installed here).

    python benchmarks/train_throughput.py [--steps 60000] [--envs 64] [--rounds 3]

With `--env freeway` (or seaquest, kangaroo; the `[atari]` extra), the game's ω-NUDGE
rule file instead, as `nudge train` runs it with its defaults (evaluations included),
beside the same vector env stepping alone on random actions, and their ratio; each in
both vector modes:

    python benchmarks/train_throughput.py --env freeway [--steps 20000] [--rounds 2]
"""

from __future__ import annotations

import argparse
import statistics
import tempfile
import time
from pathlib import Path

import numpy as np
import torch

from nudge_dsl.envs.meetingroom.vector import MeetingRoomVector
from nudge_dsl.runtime import factories
from nudge_dsl.training import session as sessions
from nudge_dsl.training.config import load

ROOT = Path(__file__).resolve().parent.parent
THESIS = {"n_buildings": 1, "n_floors": 4}
BASELINE = "Stable-Baselines3 PPO (MLP 64)"
THESIS_CODE = 95.6  # steps/s of MaggiR/logic-options' logic agent, CPU, one thread, one env
THESIS_SOURCE = "MaggiR/logic-options on CPU with one thread, as issue 24 measured it"


def ours(
    rule_file: str, meta: str, preset: str | None, steps: int, envs: int, folder: Path
) -> float:
    chosen = {"num_envs": envs} if preset is None else {}  # a preset brings its own count
    settings = {"total_steps": steps, "meta": meta, "checkpoint_every": 10**9, **chosen}
    config = load(None, None, preset, **settings)
    run = sessions.create(ROOT / rule_file, config, folder)
    start = time.perf_counter()
    sessions.train(run)
    return run.trainer.steps / (time.perf_counter() - start)


def stable_baselines(steps: int, envs: int) -> float:
    from stable_baselines3 import PPO
    from stable_baselines3.common.vec_env import VecEnv

    class Adapter(VecEnv):
        """MeetingRoomVector under SB3's API (same-step autoreset, terminal_observation)."""

        def __init__(self, count: int) -> None:
            self.env = MeetingRoomVector(count, **THESIS)
            super().__init__(count, self.env.single_observation_space, self.env.single_action_space)

        def reset(self):
            return self.env.reset(seed=0)[0]

        def step_async(self, actions) -> None:
            self.actions = np.asarray(actions)

        def step_wait(self):
            obs, reward, terminated, truncated, _ = self.env.step(self.actions)
            done = terminated | truncated
            infos = [{} for _ in range(self.num_envs)]
            if done.any():
                rows = np.flatnonzero(done)
                for i in rows:
                    infos[i]["terminal_observation"] = obs[i].copy()
                    infos[i]["TimeLimit.truncated"] = bool(truncated[i])
                self.env._batch.reset_rows(rows)  # SB3 expects the reset in the same step
                self.env._autoreset[rows] = False
                obs = self.env._batch.observe()
            return obs, reward.astype(np.float32), done, infos

        def close(self) -> None: ...
        def get_attr(self, name, indices=None):
            return [None] * self.num_envs

        def set_attr(self, name, value, indices=None) -> None: ...
        def env_method(self, name, *args, indices=None, **kwargs):
            return [None] * self.num_envs

        def env_is_wrapped(self, wrapper, indices=None):
            return [False] * self.num_envs

    env = Adapter(envs)
    model = PPO(
        "MlpPolicy",
        env,
        n_steps=max(1, 512 // envs),
        batch_size=256,
        n_epochs=6,
        learning_rate=0.002,
        gamma=0.9,
        gae_lambda=0.0,
        ent_coef=0.1,
        vf_coef=0.05,
        policy_kwargs={"net_arch": [64, 64]},
        device="cpu",
        verbose=0,
        seed=0,
    )
    start = time.perf_counter()
    model.learn(total_timesteps=steps)
    return steps / (time.perf_counter() - start)


def atari_training(rule_file: Path, vector: str, steps: int, folder: Path) -> tuple[float, float]:
    """(training steps/s, wall steps/s) of `nudge train FILE --steps N` with its defaults."""
    config = load(None, None, total_steps=steps)
    run = sessions.create(rule_file, config, folder, {"vector": vector})
    try:
        start = time.perf_counter()
        sessions.train(run)
        wall = time.perf_counter() - start
    finally:
        run.close()
    return run.timing.steps_per_s, run.trainer.steps / wall


def atari_env_alone(rule_file: Path, vector: str, steps: int) -> float:
    """The same vector env (the default number of envs) on random actions, nothing else."""
    from nudge_dsl.compiler import lower_file

    program = lower_file(str(rule_file))
    envs = load(None, None).num_envs
    keywords = factories.environment_keywords(program, {"vector": vector})
    env = factories.make_vector_env(program, envs, keywords)
    try:
        env.reset(seed=0)
        rng = np.random.default_rng(0)
        count = env.single_action_space.n
        start, done = time.perf_counter(), 0
        while done < steps:
            env.step(rng.integers(0, count, envs))
            done += envs
        return done / (time.perf_counter() - start)
    finally:
        env.close()


def atari(game: str, steps: int, rounds: int) -> None:
    rule_file = ROOT / "rules" / f"{game}.pl"
    modes = ("async", "sync")
    rates = {(mode, what): [] for mode in modes for what in ("train", "wall", "env")}
    with tempfile.TemporaryDirectory() as folder:
        for _ in range(rounds):  # round-robin, so a noisy spell hits every contender
            for mode in modes:
                trained, wall = atari_training(rule_file, mode, steps, Path(folder))
                rates[mode, "train"].append(trained)
                rates[mode, "wall"].append(wall)
                rates[mode, "env"].append(atari_env_alone(rule_file, mode, steps))
    envs = load(None, None).num_envs
    print(
        f"{rule_file.name}, `nudge train --steps {steps:,}` defaults ({envs} envs, "
        f"evaluations as planned), 1 torch thread, {rounds} interleaved rounds; "
        "steps/s, median (best)"
    )
    print(f"{'vector':<7} {'training':>16} {'wall, with evals':>18} {'env alone':>16} {'ratio':>7}")
    for mode in modes:
        cells = [rates[mode, what] for what in ("train", "wall", "env")]
        shown = [f"{statistics.median(v):,.0f} ({max(v):,.0f})" for v in cells]
        ratio = statistics.median(cells[0]) / statistics.median(cells[2])
        print(f"{mode:<7} {shown[0]:>16} {shown[1]:>18} {shown[2]:>16} {ratio:>6.0%}")
    print("ratio: training steps/s over the env workers stepping alone (medians)")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=None, help="[60000; Atari: 20000]")
    parser.add_argument("--envs", type=int, default=64)
    parser.add_argument("--rounds", type=int, default=3, help="interleaved runs of each")
    parser.add_argument("--env", choices=("meetingroom", "freeway", "seaquest", "kangaroo"))
    args = parser.parse_args()
    torch.set_num_threads(1)  # the same for every contender; small nets gain nothing from two
    if args.env not in (None, "meetingroom"):
        atari(args.env, args.steps or 20_000, args.rounds)
        return
    steps, envs = args.steps or 60_000, args.envs
    contenders = {
        "ω-NUDGE (rules/meetingroom.pl)": ("rules/meetingroom.pl", "logic", None),
        "ω-NUDGE, --preset fast (256 envs)": ("rules/meetingroom.pl", "logic", "fast"),
        "NUDGE flat (meetingroom_flat.pl)": ("rules/meetingroom_flat.pl", "logic", None),
        "neural flat PPO (MLP 64)": ("rules/meetingroom_flat.pl", "neural", None),
    }
    try:
        import stable_baselines3  # noqa: F401

        contenders[BASELINE] = None
    except ImportError:
        print("stable-baselines3 is not installed: pip install 'nudge-dsl[bench]'")

    rates: dict[str, list[float]] = {name: [] for name in contenders}
    with tempfile.TemporaryDirectory() as folder:
        for _ in range(args.rounds):  # round-robin, so a noisy spell hits every contender
            for name, agent in contenders.items():
                rate = (
                    stable_baselines(steps, envs)
                    if agent is None
                    else ours(*agent, steps, envs, Path(folder))
                )
                rates[name].append(rate)
    best = {name: max(values) for name, values in rates.items()}
    baseline = best.get(BASELINE)
    print(
        f"MeetingRoom 1x4, {envs} envs (the fast preset: 256), {steps:,} steps each, "
        f"512/256/6 (fast: 2048/1024/4), 1 thread, {args.rounds} interleaved rounds; "
        f"{time.strftime('%Y-%m-%d')}"
    )
    print(f"{'agent':<36} {'best':>9} {'median':>9} {'vs SB3':>8} {'vs thesis':>10}")
    for name, values in rates.items():
        ratio = f"{best[name] / baseline:>7.1f}×" if baseline else ""
        thesis = f"{best[name] / THESIS_CODE:>9.0f}×"
        print(
            f"{name:<36} {best[name]:>9,.0f} {statistics.median(values):>9,.0f} {ratio:>8} {thesis}"
        )
    print("steps/s; vs SB3 compares the best runs (noise only ever slows a run down)")
    print(
        f"vs thesis: against the thesis's own code, {THESIS_CODE} steps/s on this CPU "
        f"({THESIS_SOURCE}); not run here"
    )


if __name__ == "__main__":
    main()
