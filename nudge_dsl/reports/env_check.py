"""`nudge check-env`: does the rule file's environment keep the contract of
docs/environments.md? Builds it, runs gymnasium's `check_env`, and calls every valuation
on real observations, checking shape, dtype and range."""

from __future__ import annotations

import warnings
from dataclasses import dataclass

import numpy as np
import torch
from gymnasium.utils.env_checker import check_env

from nudge_dsl.compiler import TypedProgram
from nudge_dsl.compiler.valuation import ValuationCall, valuation_call
from nudge_dsl.runtime.factories import environment_keywords, make_env, make_vector_env


@dataclass(frozen=True)
class ValuationRow:
    """One valuation's figures over the observations, or what is wrong with it."""

    name: str
    groundings: int
    shape: str
    dtype: str
    low: float = float("nan")
    high: float = float("nan")
    true_share: float = float("nan")  # of values above 0.5
    problem: str | None = None  # an error: the contract is broken
    note: str | None = None  # a doubt: legal, but likely a mistake


@dataclass(frozen=True)
class EnvReport:
    environment: str
    observations: int
    observation_size: int
    actions: tuple[str, ...]
    problems: tuple[str, ...]  # located errors, each a line
    notes: tuple[str, ...]  # gymnasium's warnings and other doubts
    valuations: tuple[ValuationRow, ...]

    @property
    def ok(self) -> bool:
        return not self.problems and all(row.problem is None for row in self.valuations)


def check_environment(program: TypedProgram, steps: int = 256, seed: int = 0) -> EnvReport:
    """Run `steps` random steps from `seed` and judge the env and its valuations on them."""
    info, where = program.environment, program.source.name
    keywords = environment_keywords(program)
    problems, notes = [], []
    try:
        env = make_env(program, keywords)
    except Exception as error:  # the env's own constructor or its wrappers
        return _broken(info, f"{where}: making the env raised {type(error).__name__}: {error}")
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        try:
            check_env(env.unwrapped, skip_render_check=True)  # the env itself, not nudge's wrappers
        except Exception as error:  # gymnasium's checker asserts: each is a broken contract
            problems.append(f"{where}: gymnasium's check_env: {error}")
    notes += sorted({f"gymnasium: {_plain(w.message)}" for w in caught})
    try:
        observations = _observations(env, steps, seed)
    except Exception as error:  # reset or step: the contract broken where training would break
        return _broken(info, f"{where}: reset or step raised {type(error).__name__}: {error}")
    finally:
        env.close()
    problems += _observation_problems(where, env, observations, len(info.actions))
    try:
        vector = make_vector_env(program, 2, keywords)
    except Exception as error:
        problems.append(f"{where}: the vector env: {type(error).__name__}: {error}")
    else:
        shape = vector.single_observation_space.shape
        if shape != env.observation_space.shape:
            problems.append(
                f"{where}: the vector env's observations have shape {shape}, one env's "
                f"{env.observation_space.shape}"
            )
        vector.close()
    batch = torch.as_tensor(observations)
    rows = tuple(_judge(call, batch) for call in _every_valuation(program))
    return EnvReport(
        info.name,
        len(observations),
        int(observations.shape[1]),
        info.actions,
        tuple(problems),
        tuple(notes),
        rows,
    )


def _broken(info, problem: str) -> EnvReport:
    """The report of an env that could not even run: no valuation was called."""
    return EnvReport(info.name, 0, 0, info.actions, (problem,), (), ())


def _observations(env, steps: int, seed: int) -> np.ndarray:
    env.action_space.seed(seed)
    obs, _ = env.reset(seed=seed)
    seen = [np.asarray(obs)]
    for _ in range(steps - 1):
        obs, _, terminated, truncated, _ = env.step(env.action_space.sample())
        if terminated or truncated:
            obs, _ = env.reset()
        seen.append(np.asarray(obs))
    return np.stack(seen)


def _observation_problems(where, env, observations: np.ndarray, actions: int) -> list[str]:
    space, found = env.observation_space, []
    if observations.ndim != 2:
        found.append(
            f"{where}: observations have shape {observations.shape[1:]}; nudge needs "
            "a flat vector (a `features` function or gymnasium's FlattenObservation)"
        )
    if observations.dtype != np.float32:
        found.append(f"{where}: observations are {observations.dtype}; nudge needs float32")
    if not np.isfinite(observations).all():
        found.append(f"{where}: some observations hold NaN or infinity")
    if getattr(env.action_space, "n", actions) != actions:
        found.append(
            f"{where}: the env has {env.action_space.n} actions, the rule file's env {actions}"
        )
    low, high = getattr(space, "low", None), getattr(space, "high", None)
    if low is not None and ((observations < low) | (observations > high)).any():
        column = int(np.flatnonzero(((observations < low) | (observations > high)).any(0))[0])
        found.append(f"{where}: observation value {column} leaves the observation space's bounds")
    return found


def _every_valuation(program: TypedProgram) -> list[ValuationCall]:
    """Every declared valuation over all its groundings, read by a rule or not."""
    return [
        valuation_call(program, p, tuple(program.domain_size(t) for t in p.arg_types))
        for p in program.of_kind("valuation")
    ]


def _judge(call: ValuationCall, obs: torch.Tensor) -> ValuationRow:
    name, k = call.predicate.indicator, call.groundings
    arguments = tuple(torch.as_tensor(a) for a in call.arguments)
    try:
        if call.names is None:
            result = call.function(obs, *arguments)
        else:
            result = call.function(obs, *arguments, names=call.names)
    except Exception as error:  # a user's function: say where it failed and why
        return ValuationRow(
            name, k, "-", "-", problem=f"{call.describe()} raised {type(error).__name__}: {error}"
        )
    if not isinstance(result, torch.Tensor):
        kind = type(result).__name__
        return ValuationRow(
            name, k, "-", kind, problem=f"{call.describe()} returned {kind}, not a tensor"
        )
    shape, dtype = str(tuple(result.shape)), str(result.dtype).removeprefix("torch.")
    batch = obs.shape[0]
    if result.shape == (batch,) and k == 1:
        result = result.unsqueeze(1)
    if result.shape != (batch, k):
        expected = f"({batch}, {k})" + (f" or ({batch},)" if k == 1 else "")
        return ValuationRow(
            name,
            k,
            shape,
            dtype,
            problem=f"{call.describe()} returned shape "
            f"{shape}, expected {expected}: one value per observation and "
            "grounding",
        )
    if not (result.dtype.is_floating_point or result.dtype == torch.bool):
        return ValuationRow(
            name,
            k,
            shape,
            dtype,
            problem=f"{call.describe()} returned {dtype}; return floats in [0, 1] or bools",
        )
    values = result.double()
    if torch.isnan(values).any():
        return ValuationRow(name, k, shape, dtype, problem=f"{call.describe()} returned NaN")
    low, high = float(values.min()), float(values.max())
    share = float((values > 0.5).double().mean())
    problem = None
    if low < -1e-6 or high > 1 + 1e-6:
        problem = (
            f"{call.describe()} returned values in [{low:.4g}, {high:.4g}], outside "
            "[0, 1]; truth values must be probabilities"
        )
    constant = [i for i in range(k) if bool((values[:, i] == values[0, i]).all())]
    note = None
    if problem is None and len(constant) == k:
        note = f"{low:g} on all {batch} observations (fine for a rare event, e.g. a goal)"
    return ValuationRow(name, k, shape, dtype, low, high, share, problem, note)


def _plain(message) -> str:
    text = str(message)
    for code in ("\x1b[33m", "\x1b[0m", "WARN: "):
        text = text.replace(code, "")
    return text
