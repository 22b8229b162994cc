"""`nudge new NAME --env ID`: a rule file, a valuation module and a flat baseline for any
gymnasium id, which check, lint and train as they are and are meant to be edited."""

from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path

import gymnasium as gym

from .errors import UserError
from .formatter import format_text
from .gym_adapter import Adapter, environment_from_gym_id

MINIGRID_FEATURES = "nudge_dsl.envs.minigrid:ObjectView"
MAX_FEATURES = 8  # rules over the first few observation values; more would be noise to edit


class ScaffoldError(UserError, ValueError):
    """The env cannot be scaffolded, or the files would overwrite something."""


@dataclass(frozen=True)
class Scaffold:
    files: dict[str, str]  # file name → text


def scaffold(name: str, env_id: str, directory: Path) -> Scaffold:
    if not re.fullmatch(r"[a-z][a-z0-9_]*", name):
        raise ScaffoldError(f"`{name}`: a name is lowercase letters, digits and _, e.g. `demo`")
    keywords = {"features": MINIGRID_FEATURES} if env_id.startswith("MiniGrid-") else {}
    lookup = environment_from_gym_id(env_id, keywords, directory)
    if lookup.info is None and "no names" in (lookup.problem or ""):
        count = gym.make(env_id).action_space.n
        keywords["actions"] = tuple(f"a{i}" for i in range(count))
        lookup = environment_from_gym_id(env_id, keywords, directory)
    if lookup.info is None:
        raise ScaffoldError(f"environment `{env_id}`: {lookup.problem}")
    actions = tuple(_atom_name(a) for a in lookup.info.actions)
    if "actions" in keywords or actions != lookup.info.actions:
        keywords["actions"] = actions
    adapter = lookup.info.adapter or Adapter(None, False)  # with the features it resolved
    env = adapter(gym.make(env_id))
    size = int(env.observation_space.shape[0])
    env.close()
    features = [f"f{i}" for i in range(min(size, MAX_FEATURES))]
    env_line = _env_line(env_id, keywords)
    return Scaffold(
        {
            f"{name}.pl": _canonical(_rule_file(name, env_id, env_line, actions, features, size)),
            f"{name}_valuations.py": _valuations(name),
            f"{name}_flat.pl": _canonical(_flat_file(name, env_id, env_line, actions)),
        }
    )


def _canonical(text: str) -> str:
    """In `nudge fmt`'s layout, so the first `fmt --check` passes."""
    formatted = format_text(text)
    if formatted is None:
        raise AssertionError(f"the scaffold does not parse:\n{text}")
    return formatted


def write(scaffold_: Scaffold, directory: Path) -> list[Path]:
    paths = [directory / file for file in scaffold_.files]
    existing = [str(p) for p in paths if p.exists()]
    if existing:
        raise ScaffoldError(f"{', '.join(existing)} already exist; pick another name")
    directory.mkdir(parents=True, exist_ok=True)
    for path in paths:
        path.write_text(scaffold_.files[path.name], encoding="utf-8")
    return paths


def _atom_name(action: str) -> str:
    name = re.sub(r"[^a-z0-9_]", "_", action.lower())
    return name if re.match(r"[a-z]", name) else f"a_{name}"


def _env_line(env_id: str, keywords: dict) -> str:
    parts = []
    if "features" in keywords:
        parts.append(f'features = "{keywords["features"]}"')
    if "actions" in keywords:
        parts.append(f"actions = [{', '.join(keywords['actions'])}]")
    with_part = f"\n    with {', '.join(parts)}" if parts else ""
    return f':- env gym("{env_id}"){with_part}.'


def _rule_file(name, env_id, env_line, actions, features, size) -> str:
    rules = "\n".join(
        f"{action}(X) :- {sign}(X, {feature})."
        for action in actions
        for feature in features
        for sign in ("high", "low")
    )
    shown = f"the first {len(features)} of its {size}" if size > len(features) else f"its {size}"
    declarations = "\n".join(f":- action {a}(agent) = {a}." for a in actions)
    return f"""% {name}: a logic policy for {env_id}, made by `nudge new`. Edit it:
% name the actions, write valuations that say what matters in {name}_valuations.py,
% and rules that choose actions from them. `nudge check-env {name}.pl` tests the env.
% Success is `info["is_success"]`, else a positive last reward at termination; where an
% episode's end is a failure (CartPole), add `success = "survival"` to the env's keywords.
{env_line}

:- type agent = [agent].
% {shown} observation values, by position
:- type feature = [{", ".join(features)}].

:- valuation high(agent, feature) = "{name}_valuations.py".
:- valuation low(agent, feature) = "{name}_valuations.py".

{declarations}

% every action from every feature's sign: training weighs them
{rules}
"""


def _flat_file(name, env_id, env_line, actions) -> str:
    declarations = "\n".join(f":- action {a}(agent) = {a}." for a in actions)
    return f"""% {name}_flat: the flat baseline for {env_id}, made by `nudge new`: one head per
% action. Train it with `nudge train {name}_flat.pl --meta neural` (flat PPO on the same
% observation); `nudge lint --meta neural {name}_flat.pl` passes.
{env_line}

:- type agent = [agent].

{declarations}
"""


def _valuations(name: str) -> str:
    return f'''"""Valuations for {name}.pl. Each takes the observation batch (B, D), then one index
tensor per predicate argument (the positions of its constants in their type), and returns
truth values in [0, 1]: shape (B, K) for K groundings. Replace these with predicates
that say what matters in the task (docs/environments.md)."""

from __future__ import annotations

import torch

SHARPNESS = 4.0  # how fast a value's truth turns from 0 to 1 around zero


def high(obs: torch.Tensor, agent: torch.Tensor, feature: torch.Tensor) -> torch.Tensor:
    """`high(agent, F)`: observation value F is above zero, softly."""
    return torch.sigmoid(SHARPNESS * obs[:, feature])


def low(obs: torch.Tensor, agent: torch.Tensor, feature: torch.Tensor) -> torch.Tensor:
    """`low(agent, F)`: observation value F is below zero, softly."""
    return torch.sigmoid(-SHARPNESS * obs[:, feature])
'''
