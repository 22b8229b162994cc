"""Any registered gymnasium id as a nudge environment: `:- env gym("CartPole-v1").`

The id's env is wrapped so that training sees what every nudge environment gives: a flat
float32 `Box` observation and a `Discrete` action space with named actions. A `features`
keyword names either a function of one observation or a `gymnasium.ObservationWrapper`
class (which may list `action_names` and name a `valuation_module`); anything else that is
not a flat float vector is flattened by gymnasium's `FlattenObservation`.
"""

from __future__ import annotations

import enum
import functools
import importlib
import re
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import gymnasium as gym
import numpy as np
from gymnasium.wrappers import DtypeObservation, FlattenObservation

from . import bindings
from .environments import EnvironmentInfo, EnvironmentLookup, KeywordSpec
from .errors import UserError
from .suggest import did_you_mean

FEATURES, ACTIONS = "features", "actions"  # keywords nudge reads; the rest go to gymnasium.make
ACTION_NAME = re.compile(r"[a-z][A-Za-z0-9_]*")
EXTRAS_PREFIX = "nudge_dsl.envs."  # features shipped with an optional extra (minigrid, atari)


class AdapterError(UserError, ValueError):
    """The env's observations cannot become a flat vector, or its features function failed."""


class FeatureObservation(gym.ObservationWrapper):
    """The observation as `features(observation)`, a 1-D float32 vector."""

    def __init__(self, env: gym.Env, features: Callable):
        super().__init__(env)
        self.features = features
        size = np.asarray(features(env.observation_space.sample()), dtype=np.float32).size
        self.observation_space = gym.spaces.Box(-np.inf, np.inf, (size,), np.float32)

    def observation(self, observation):
        return np.asarray(self.features(observation), dtype=np.float32).reshape(-1)


@dataclass(frozen=True)
class Adapter:
    """How one sub-environment is wrapped: picklable, so async vector envs can take it."""

    features: Callable | None
    is_wrapper: bool

    def __call__(self, env: gym.Env) -> gym.Env:
        if self.features is not None:
            name = getattr(self.features, "__qualname__", repr(self.features))
            try:
                if self.is_wrapper:
                    env = self.features(env)
                else:
                    env = FeatureObservation(env, self.features)
            except Exception as error:  # the user's features code
                raise AdapterError(
                    f"features `{name}` raised {type(error).__name__}: {error}"
                ) from error
        space = env.observation_space
        if not (isinstance(space, gym.spaces.Box) and len(space.shape) == 1):
            try:
                env = FlattenObservation(env)
            except NotImplementedError:  # gymnasium cannot flatten it (MiniGrid's MissionSpace)
                raise AdapterError(
                    f"gymnasium cannot flatten the observation space {space}; give a "
                    '`features = "file.py:function"` keyword that makes a vector of it'
                ) from None
        if env.observation_space.dtype != np.float32:
            env = DtypeObservation(env, np.float32)
        return env


def environment_from_gym_id(env_id: str, keywords: dict, base_directory: Path) -> EnvironmentLookup:
    """Make the id's env once, to learn its actions and to try the rule file's keywords."""
    try:
        frozen = tuple(sorted((name, _hashable(value)) for name, value in keywords.items()))
        return _lookup(env_id, frozen, base_directory.resolve())
    except TypeError:  # an unhashable keyword value: look it up uncached
        return _lookup.__wrapped__(env_id, tuple(keywords.items()), base_directory.resolve())


@functools.lru_cache(maxsize=32)
def _lookup(env_id: str, keywords: tuple, base_directory: Path) -> EnvironmentLookup:
    given = dict(keywords)
    adapter, features_info, problem = _features(given.get(FEATURES), base_directory)
    if problem is not None:
        return EnvironmentLookup(None, problem)
    problem = _registered(env_id)
    if problem is not None:
        return EnvironmentLookup(None, problem)
    env_keywords = {k: v for k, v in given.items() if k not in (FEATURES, ACTIONS)}
    if "render_mode" in env_keywords:
        return EnvironmentLookup(None, "`render_mode` is nudge's to set (`play` asks for ansi)")
    problem = actions_problem(given.get(ACTIONS))
    if problem is not None:
        return EnvironmentLookup(None, problem)
    try:
        made = gym.make(env_id, **env_keywords)
    except Exception as error:  # the env's own constructor: any error is the keywords' fault
        detail = str(error) or type(error).__name__
        return EnvironmentLookup(None, f"gymnasium.make refused {env_keywords}: {detail}")
    try:
        env = adapter(made)
        env.reset(seed=0)  # a features function meets a real observation here, not in training
    except AdapterError as error:
        made.close()
        return EnvironmentLookup(None, str(error))
    except Exception as error:  # reset itself failed
        made.close()
        return EnvironmentLookup(None, f"reset raised {type(error).__name__}: {error}")
    try:
        space = env.action_space
        if not isinstance(space, gym.spaces.Discrete):
            return EnvironmentLookup(
                None, f"its action space is {space}; nudge agents choose among Discrete actions"
            )
        actions, problem = _action_names(env, features_info, given.get(ACTIONS), int(space.n))
    finally:
        env.close()
    if problem is not None:
        return EnvironmentLookup(None, problem)
    specs = [KeywordSpec(FEATURES, str, "the features function or wrapper class")]
    specs += [KeywordSpec(ACTIONS, tuple, "the actions' names, in order")]
    specs += [KeywordSpec(name, (int, float, bool, str, tuple)) for name in env_keywords]
    return EnvironmentLookup(
        EnvironmentInfo(
            env_id,
            actions,
            getattr(features_info, "valuation_module", None),
            tuple(specs),
            gym_id=env_id,
            adapter=adapter,
            nudge_keywords=(FEATURES, ACTIONS),
        )
    )


def actions_problem(given) -> str | None:
    if given is None:
        return None
    if not isinstance(given, tuple):
        return "`actions` takes a list of names in the env's order, e.g. `actions = [left, right]`"
    bad = [
        str(name) for name in given if not (isinstance(name, str) and ACTION_NAME.fullmatch(name))
    ]
    if bad:
        return f"`actions`: `{bad[0]}` is not a name; action names start with a lowercase letter"
    repeated = sorted({name for name in given if given.count(name) > 1})
    if repeated:
        return f"`actions` names `{repeated[0]}` twice; each action needs a name of its own"
    return None


def _features(text, base_directory: Path) -> tuple[Adapter, object, str | None]:
    if text is None:
        return Adapter(None, False), None, None
    if not isinstance(text, str):
        return Adapter(None, False), None, '`features` takes a string: "file.py:function"'
    binding = bindings.parse_binding(text, "features", None)
    resolution = bindings.resolve(binding, base_directory, what="features function")
    if resolution.function is None:
        hint = f"; {resolution.hint}" if resolution.hint else ""
        if binding.module.startswith(EXTRAS_PREFIX) and "no module named" in resolution.problem:
            extra = binding.module.removeprefix(EXTRAS_PREFIX).split(".")[0]
            hint = f"; it is the [{extra}] extra: `pip install 'nudge-dsl[{extra}]'`"
        return Adapter(None, False), None, f"features `{text}`: {resolution.problem}{hint}"
    found = resolution.function
    is_wrapper = isinstance(found, type) and issubclass(found, gym.Wrapper)
    return Adapter(found, is_wrapper), found, None


def _registered(env_id: str) -> str | None:
    module, _, name = env_id.rpartition(":")
    if module:
        try:
            importlib.import_module(module)
        except ImportError as error:
            return f"cannot import `{module}` for `{name}`: {error}"
    if name in gym.registry:
        return None
    hint = did_you_mean(name, list(gym.registry))
    if hint is None and name.startswith("MiniGrid-"):
        hint = (
            "MiniGrid ids come with the [minigrid] extra; name its features, "
            '`features = "nudge_dsl.envs.minigrid:ObjectView"`, which registers them'
        )
    if hint is None and name.startswith("ALE/"):
        hint = (
            "Atari ids come with the [atari] extra; name its features, "
            '`features = "nudge_dsl.envs.atari:ObjectSlots"`, which registers them'
        )
    return f"gymnasium has no environment `{name}`" + (f"; {hint}" if hint else "")


def _action_names(env, features_info, given, count: int) -> tuple[tuple[str, ...], str | None]:
    """From `actions = [...]`, the wrapper's `action_names`, or the env's action enum."""
    if given is not None:
        names = tuple(str(name) for name in given)
        if len(names) != count:
            return (), f"`actions` names {len(names)} actions; the env has {count}"
        return names, None
    for names in (getattr(features_info, "action_names", None), _wrapper_attr(env, "action_names")):
        if isinstance(names, tuple | list) and len(names) == count:
            return tuple(names), None
    actions = getattr(env.unwrapped, "actions", None)
    if isinstance(actions, type) and issubclass(actions, enum.Enum) and len(actions) == count:
        return tuple(member.name for member in actions), None
    example = ", ".join(f"a{i}" for i in range(count))
    return (), f"its {count} actions have no names; name them in order: `actions = [{example}]`"


def _wrapper_attr(env, name: str):
    """The attribute of the outermost wrapper (or the env itself) that has it, else None."""
    try:
        return env.get_wrapper_attr(name)
    except AttributeError:
        return None


def _hashable(value):
    return tuple(_hashable(v) for v in value) if isinstance(value, list | tuple) else value
