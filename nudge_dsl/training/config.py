"""Training configuration: thesis Table 4.1 by default, overridable from TOML and the CLI."""

from __future__ import annotations

import dataclasses
import json
import math
from dataclasses import dataclass, field, fields, replace
from pathlib import Path

import tomllib

from nudge_dsl.errors import UserError

from .limits import MAX_SEED, MAX_THREADS


class ConfigError(UserError, ValueError):
    """A configuration value or file is wrong; the message names it."""


@dataclass(frozen=True)
class Role:
    """Hyperparameters of one trained part: the meta policy, or the options."""

    learning_rate: float
    clip: float
    entropy: float
    value: float
    half_life: float  # of the exponential learning-rate decay, as a fraction of training

    def __post_init__(self) -> None:
        if not (_positive(self.learning_rate) and _positive(self.clip)):
            raise ConfigError("learning_rate and clip must be finite and above 0")
        if not _positive(self.half_life):
            raise ConfigError("half_life must be finite and above 0 (a fraction of training)")
        if not (_finite(self.entropy) and _finite(self.value)) or min(self.entropy, self.value) < 0:
            raise ConfigError("entropy and value coefficients must be finite and at least 0")


@dataclass(frozen=True)
class OptionRole(Role):
    """The options' hyperparameters, with the intrinsic reward of an option with a goal:
    `goal_bonus` on reaching it, `step_cost` per step, and `extrinsic`, the share of the
    environment reward it also receives (each overridable per option in the rule file).
    `relabel` weighs what each option with a goal learns from the other options' steps
    (hindsight, off-policy; 0: only from its own)."""

    goal_bonus: float = 1.0
    step_cost: float = 0.0
    extrinsic: float = 0.0
    relabel: float = 0.0

    def __post_init__(self) -> None:
        super().__post_init__()
        if not (_finite(self.goal_bonus) and _finite(self.step_cost)):
            raise ConfigError("goal_bonus and step_cost must be finite")
        if min(self.goal_bonus, self.step_cost) < 0:
            raise ConfigError("goal_bonus and step_cost must be at least 0")
        if not 0 <= self.extrinsic <= 1:
            raise ConfigError("extrinsic is a share of the environment reward: in [0, 1]")
        if not (_finite(self.relabel) and self.relabel >= 0):
            raise ConfigError("relabel is the weight of the relabelled loss: finite and ≥ 0")


@dataclass(frozen=True)
class TrainConfig:
    total_steps: int = 300_000
    num_envs: int = 64
    steps_per_update: int = 512
    epochs: int = 6
    batch_size: int = 256
    gamma: float = 0.9
    gae_lambda: float = 0.0
    meta_logic: Role = field(default_factory=lambda: Role(0.001, 0.2, 0.00001, 0.0025, 0.25))
    meta_neural: Role = field(default_factory=lambda: Role(0.002, 0.2, 0.1, 0.05, 0.25))
    # options learn from scratch: a slower decay and less entropy than Table 4.1's pretrained
    option: OptionRole = field(default_factory=lambda: OptionRole(0.003, 0.1, 0.03, 0.05, 1.0))
    termination_entropy: float = 0.1
    termination_regularizer: float = -0.2  # ξ, added to the terminators' advantage
    deliberation_cost: float = 0.0  # η (Harb et al. 2018): paid in the options' values per stop
    normalize_rewards: bool = True
    normalize_advantages: bool = True
    max_grad_norm: float = 0.5
    seed: int = 0
    device: str = "cpu"
    meta: str = "logic"  # or "neural": the neural baselines over the same choices
    checkpoint_every: int = 10  # updates
    checkpoint_seconds: float = 30.0  # and at least this often, so a kill loses little
    # the evaluations that choose `best.pt`: spread over the run, plus one at the end; unset
    # (None), they are chosen to cost at most `eval_budget` of the training steps
    evaluations: int | None = None
    eval_episodes: int | None = None  # fresh episodes per evaluation
    eval_budget: float = 0.05
    threads: int = 1  # torch intra-op threads: tiny networks lose to contention with more

    def __post_init__(self) -> None:
        problems = []
        if self.num_envs < 1 or self.steps_per_update < self.num_envs:
            problems.append("steps_per_update must be at least num_envs, and num_envs ≥ 1")
        if self.batch_size < 1 or self.batch_size > self.steps_per_update:
            problems.append("batch_size must lie in [1, steps_per_update]")
        if not 0 <= self.gae_lambda <= 1 or not 0 < self.gamma <= 1:
            problems.append("gamma must lie in (0, 1] and gae_lambda in [0, 1]")
        if self.meta not in ("logic", "neural"):
            problems.append("meta must be `logic` or `neural`")
        if self.total_steps < 1 or self.epochs < 1:
            problems.append("total_steps and epochs must be at least 1")
        if not _positive(self.max_grad_norm):
            problems.append("max_grad_norm must be finite and above 0")
        if not (_finite(self.termination_entropy) and _finite(self.termination_regularizer)):
            problems.append("termination_entropy and termination_regularizer must be finite")
        if not (_finite(self.deliberation_cost) and self.deliberation_cost >= 0):
            problems.append("deliberation_cost must be finite and at least 0")
        if not 0 <= self.seed <= MAX_SEED:
            problems.append(f"seed must lie in [0, 2**63 - 1] (got {self.seed})")
        if not 1 <= self.threads <= MAX_THREADS:
            problems.append(f"threads must lie in [1, {MAX_THREADS}] (got {self.threads})")
        if self.checkpoint_every < 1 or not self.checkpoint_seconds > 0:
            problems.append("checkpoint_every must be at least 1 and checkpoint_seconds above 0")
        if (self.evaluations is not None and self.evaluations < 0) or (
            self.eval_episodes is not None and self.eval_episodes < 1
        ):
            problems.append("evaluations must be at least 0 and eval_episodes at least 1")
        if not (_finite(self.eval_budget) and 0 <= self.eval_budget <= 1):
            problems.append("eval_budget is a share of the training steps: in [0, 1]")
        if self.device != "cpu":
            problems.append("device must be `cpu`: training on CUDA is not built yet")
        if problems:
            raise ConfigError("; ".join(problems))

    @property
    def rollout_length(self) -> int:
        return self.steps_per_update // self.num_envs

    @property
    def updates(self) -> int:
        return max(1, self.total_steps // (self.rollout_length * self.num_envs))


def _finite(value: float) -> bool:
    return math.isfinite(value)


def _positive(value: float) -> bool:
    return math.isfinite(value) and value > 0


# Named schedules: settings over the defaults, under a config file and `--set`.
PRESETS: dict[str, dict[str, object]] = {
    # 4× the envs and the steps per update, fewer and larger minibatches: MeetingRoom 1×4
    # solves in 40% of the default's wall time, in as many steps (benchmarks/time_to_solve.py)
    "fast": {"num_envs": 256, "steps_per_update": 2048, "epochs": 4, "batch_size": 1024},
    # thesis Table 4.1 as written, its option settings (tuned for pretrained options) too
    "thesis": {
        "num_envs": 64,
        "steps_per_update": 512,
        "epochs": 6,
        "batch_size": 256,
        "option.learning_rate": 0.002,
        "option.entropy": 0.1,
        "option.half_life": 0.1,
    },
}


def load(
    path: Path | None,
    overrides: dict[str, str] | None = None,
    preset: str | None = None,
    **direct,
) -> TrainConfig:
    """Defaults, then a preset, then a TOML file, then `key=value` overrides
    (`option.clip=0.2`), then the command line's own options."""
    config = TrainConfig()
    if preset is not None:
        if preset not in PRESETS:
            raise ConfigError(f"unknown preset `{preset}`: use {' or '.join(PRESETS)}")
        config = _apply(config, PRESETS[preset], f"preset `{preset}`")
    if path is not None:
        data = read_toml(path)
        data.pop("run", None)  # a run directory's own record, not a setting
        environment_keywords(data, path)  # checked here, read by `environment_table`
        data.pop("environment", None)
        config = _apply(config, _flatten(data), str(path))
    config = _apply(config, dict(overrides or {}), "--set")
    return _apply(config, {k: v for k, v in direct.items() if v is not None}, "the command line")


def environment_table(path: Path | None) -> dict:
    """A config file's `[environment]` table: keywords that override the rule file's `env`."""
    if path is None:
        return {}
    return environment_keywords(read_toml(path), path)


def read_toml(path: Path) -> dict:
    """A TOML file as data; ConfigError naming the file for unreadable, non-UTF-8 or bad TOML."""
    try:
        raw = path.read_bytes()
    except OSError as error:
        raise ConfigError(f"{path}: cannot read it ({error.strerror})") from None
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as error:
        line = raw.count(b"\n", 0, error.start) + 1
        raise ConfigError(
            f"{path}:{line}: byte 0x{raw[error.start]:02x} is not UTF-8; save the file as UTF-8"
        ) from None
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as error:
        raise ConfigError(f"{path}: not valid TOML ({error})") from None


def environment_keywords(data: dict, path: Path) -> dict:
    """The `[environment]` table of parsed config data, lists as tuples."""
    table = data.get("environment", {})
    if not isinstance(table, dict):
        raise ConfigError(
            f"{path}: `environment` must be a table of env keywords, e.g. "
            f"`[environment]` then `n_floors = 2`; got {_describe(table)}"
        )
    return {k: tuple(v) if isinstance(v, list) else v for k, v in table.items()}


def _describe(value) -> str:
    return f"the {type(value).__name__} {value!r}"


def _flatten(data: dict, prefix: str = "") -> dict:
    flat = {}
    for key, value in data.items():
        if isinstance(value, dict):
            flat |= _flatten(value, f"{prefix}{key}.")
        else:
            flat[f"{prefix}{key}"] = value
    return flat


def _apply(config: TrainConfig, values: dict, origin: str) -> TrainConfig:
    names = {f.name: f for f in fields(TrainConfig)}
    for key, value in values.items():
        top, _, sub = key.partition(".")
        if top not in names:
            raise ConfigError(f"{origin}: unknown setting `{key}`; known: {', '.join(names)}")
        current = getattr(config, top)
        try:
            if sub:
                if not dataclasses.is_dataclass(current) or sub not in {
                    f.name for f in fields(current)
                }:
                    raise ConfigError(f"{origin}: unknown setting `{key}`")
                inner = replace(current, **{sub: _coerce(value, type(getattr(current, sub)))})
                config = replace(config, **{top: inner})
            elif top in OPTIONAL:
                config = replace(config, **{top: _optional(value, OPTIONAL[top])})
            else:
                config = replace(config, **{top: _coerce(value, type(current))})
        except (TypeError, ValueError, OverflowError) as error:
            raise ConfigError(f"{origin}: `{key}` = {value!r}: {error}") from None
    return config


OPTIONAL = {"evaluations": int, "eval_episodes": int}  # None (unset) is chosen at run time
AUTO = "auto"  # what sets an optional setting back to unset


def _optional(value, kind: type):
    if value is None or value == AUTO:
        return None
    return _coerce(value, kind)


def _coerce(value, kind: type):
    if isinstance(value, bool) and kind is not bool:  # True is an int to Python, not to us
        raise TypeError(f"expected {kind.__name__}, got {str(value).lower()}")
    if isinstance(value, str) and kind is not str:
        if kind is bool:
            if value.lower() not in ("true", "false"):
                raise ValueError("expected true or false")
            return value.lower() == "true"
        return kind(value)
    if kind is float and isinstance(value, int):
        return float(value)
    if not isinstance(value, kind):
        raise TypeError(f"expected {kind.__name__}")
    return value


def to_toml(config: TrainConfig) -> str:
    lines, tables = [], []
    for f in fields(config):
        value = getattr(config, f.name)
        if value is None:  # TOML has no null: an unset setting is left out, and reads back unset
            continue
        if dataclasses.is_dataclass(value):
            tables.append((f.name, value))
        else:
            lines.append(f"{f.name} = {toml_value(value)}")
    for name, role in tables:
        lines += ["", f"[{name}]"] + [
            f"{g.name} = {toml_value(getattr(role, g.name))}" for g in fields(role)
        ]
    return "\n".join(lines) + "\n"


def toml_value(value) -> str:
    if isinstance(value, tuple | list):
        return "[" + ", ".join(toml_value(v) for v in value) + "]"
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, str):  # a JSON string is a TOML basic string, controls escaped
        return json.dumps(value, ensure_ascii=False)
    return repr(value)
