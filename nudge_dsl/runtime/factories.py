"""Making the environments a rule file declares: its keywords, one env to watch, a vector
env to train or evaluate on (in this process, or on worker processes), and the most steps
an episode can last."""

from __future__ import annotations

import functools
import multiprocessing
import operator

import gymnasium as gym

import nudge_dsl.envs.registration  # noqa: F401  (registers the environments)
from nudge_dsl import ast
from nudge_dsl.checks.declarations import plain_value
from nudge_dsl.checks.messages import NO_ENV_TO_TRAIN
from nudge_dsl.compiler import CompileError, TypedProgram
from nudge_dsl.diagnostics import Diagnostic
from nudge_dsl.environments import COMMON_KEYWORDS
from nudge_dsl.errors import UserError
from nudge_dsl.gym_adapter import Adapter, AdapterError

from .vector import EnvironmentFailure, GroupedVectorEnv, WorkerFailures, vector_mode, worker_count

# workers inherit the parent, so the rule file's classes need no pickling (where there is fork)
WORKER_START = "fork" if "fork" in multiprocessing.get_all_start_methods() else "spawn"


class EnvMakeError(UserError, RuntimeError):
    """The environment cannot be made as declared; the message names the rule file."""


def episode_limit(env) -> int | None:
    """The most steps an episode of this (single) env can last, where it says; else None.

    The least of what it declares: an `episode_limit` attribute (any wrapper's: Atari's
    `ObjectSlots` gives ALE's frame limit over the frame skip), gymnasium's time limit,
    and the env's own `max_steps`."""
    limits = []
    for read in (
        lambda: env.get_wrapper_attr("episode_limit"),
        lambda: env.spec.max_episode_steps,
        lambda: env.unwrapped.max_steps,
    ):
        try:
            value = read()
            limit = operator.index(value)  # numpy integers too; not floats
        except (AttributeError, TypeError):
            continue
        if limit > 0 and not isinstance(value, bool):
            limits.append(limit)
    return min(limits, default=None)


def environment_keywords(program, overrides: dict | None = None) -> dict:
    decl = program.program.of_kind(ast.EnvDecl)
    keywords = {k.name: plain_value(k.value) for k in decl[0].keywords} if decl else {}
    return keywords | (overrides or {})


def require_environment(program: TypedProgram) -> None:
    """Training needs an environment: a located E111 for a rule file that declares none."""
    if program.environment is not None:
        return
    source, message = program.source, NO_ENV_TO_TRAIN
    text, hint = message.format({})
    raise CompileError((Diagnostic(source, source.span_at(0, 0), message.code, text, hint),))


def env_constructor_keywords(info, keywords: dict) -> dict:
    """The keywords the environment's constructor takes: without those nudge reads itself."""
    own = {*info.nudge_keywords, *COMMON_KEYWORDS, "render_mode"}  # nudge sets the render mode
    return {name: value for name, value in keywords.items() if name not in own}


def make_vector_env(program, count: int, keywords: dict):
    """`count` environments of the rule file's kind, stepping as the `vector` keyword (or
    the kind's default) says; EnvMakeError when they refuse keywords."""
    info = program.environment
    made = env_constructor_keywords(info, keywords)
    try:
        mode = vector_mode(info, keywords)
        if info.gym_id is None and info.factory is None:
            raise EnvMakeError(
                f"{program.source.name}: environment `{info.name}` has no gymnasium id"
            )
        if mode == "async":
            fns = [functools.partial(_one_env, info, made) for _ in range(count)]
            workers = GroupedVectorEnv(fns, worker_count(count), WORKER_START)
            return WorkerFailures(workers, info.name)
        if info.gym_id is None:  # a class named in the rule file
            return gym.vector.SyncVectorEnv([functools.partial(_one_env, info, made)] * count)
        if info.adapter is not None:
            wrappers = [info.adapter]
            return gym.make_vec(
                info.gym_id, count, vectorization_mode="sync", wrappers=wrappers, **made
            )
        mode = "vector_entry_point" if gym.spec(info.gym_id).vector_entry_point else "sync"
        return gym.make_vec(info.gym_id, num_envs=count, vectorization_mode=mode, **made)
    except (AdapterError, EnvironmentFailure) as error:
        raise EnvMakeError(f"{program.source.name}: environment `{info.name}`: {error}") from None
    except (ValueError, TypeError) as error:
        raise EnvMakeError(
            f"{program.source.name}: environment `{info.name}` refused {made}: {error}"
        ) from None


def _one_env(info, made: dict) -> gym.Env:
    """One environment as a vector env's copy: flattened and adapted as gym ids are."""
    if info.gym_id is None:
        return Adapter(None, False)(info.factory(**made))
    env = gym.make(info.gym_id, **made)
    return info.adapter(env) if info.adapter is not None else env


def make_env(program, keywords: dict, render_mode: str | None = None):
    """One environment of the run's kind, for watching an episode."""
    info = program.environment
    made = env_constructor_keywords(info, keywords)
    if info.gym_id is None and info.factory is not None:
        try:
            env = info.factory(**made, render_mode=render_mode)
        except TypeError:  # a class without render modes
            env = info.factory(**made)
        return Adapter(None, False)(env)
    env = gym.make(info.gym_id, **made)
    if render_mode in env.metadata.get("render_modes", ()):  # else watched without pictures
        env.close()
        env = gym.make(info.gym_id, render_mode=render_mode, **made)
    return info.adapter(env) if info.adapter is not None else env
