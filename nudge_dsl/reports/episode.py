"""Watching one episode: the map, the active option and the action at every step, and
at each meta decision the choice probabilities and, for a logic policy, the ground rule
instances behind each choice's value."""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass

import numpy as np
import torch

from nudge_dsl.compiler.explain import AtomExplanation, explain
from nudge_dsl.runtime.agent import sample
from nudge_dsl.runtime.factories import make_env
from nudge_dsl.runtime.hierarchy import Hierarchy
from nudge_dsl.runtime.policies import LogicPolicy
from nudge_dsl.training.session import Session


@dataclass(frozen=True)
class Frame:
    step: int
    picture: str | None  # the environment's text rendering before the action
    decided: bool  # the meta policy chose at this step
    choice: str  # the options in force, top level first (or, flat, the meta choice)
    probabilities: tuple[tuple[str, float], ...]  # the meta distribution, at decisions
    action: str
    reward: float
    explanations: tuple[AtomExplanation, ...] = ()
    endings: tuple[str, ...] = ()  # the options that ended after this step, and why


@torch.no_grad()
def episode(session: Session, seed: int, explain_decisions: bool = False) -> Iterator[Frame]:
    """Run one episode with the trained agent (sampling, as in training, seeded by `seed`)."""
    torch.manual_seed(seed)
    agent, program = session.trainer.agent, session.program
    env = make_env(program, session.env_keywords, render_mode="ansi")
    actions = program.environment.actions
    names = agent.spec.choices
    options = [o.name for o in agent.spec.options]
    hierarchy = Hierarchy(agent, 1) if options else None
    obs, _ = env.reset(seed=seed)
    choice, needs, step, done = 0, True, 0, False
    while not done:
        picture = _picture(env, obs)
        batch = torch.as_tensor(obs).unsqueeze(0)
        if hierarchy is not None:
            needs = bool(hierarchy.meta_needed[0])
        decided, probabilities, explanations = needs, (), ()
        if needs:
            inputs = agent.meta_inputs(batch)
            log_probs = agent.meta_log_probs(inputs)
            choice = int(sample(log_probs))
            probabilities = tuple(zip(names, log_probs.exp()[0].tolist(), strict=True))
            if explain_decisions and isinstance(agent.meta, LogicPolicy):
                explanations = _explain(agent.meta, inputs)
        if hierarchy is not None:
            logits, _, _ = agent.option_outputs(agent.features(batch))
            taken = hierarchy.act(torch.tensor([choice]), logits)
            action = int(taken.action[0])
            running = " › ".join(options[i] for i in taken.option[0].tolist())
        else:
            action, running = int(agent.choice_actions[choice]), names[choice]
        obs, reward, terminated, truncated, _ = env.step(action)
        done = bool(terminated or truncated)
        endings = ()
        if hierarchy is not None:
            seen = torch.as_tensor(obs).unsqueeze(0)
            _, _, beta = agent.option_outputs(agent.features(seen))
            running_now, elapsed = hierarchy.option[0].tolist(), hierarchy.elapsed[0].tolist()
            ending = hierarchy.stop(beta, torch.tensor([done]), agent.goals_reached(seen))
            endings = tuple(
                f"{options[o]} ended after {n} step{'s' if n != 1 else ''}: {why}"
                for level, (o, n) in enumerate(zip(running_now, elapsed, strict=True))
                if (why := _why(ending, level, float(beta[0, o])))
            )
        yield Frame(
            step, picture, decided, running, probabilities, actions[action], float(reward),
            explanations, endings,
        )  # fmt: skip
        step += 1
    env.close()


def _picture(env, obs) -> str:
    """The env's `ansi` rendering, a wrapper's `render_text()`, or else the observation."""
    if getattr(env, "render_mode", None) == "ansi":
        return env.render()
    try:
        return env.get_wrapper_attr("render_text")()
    except AttributeError:
        values = np.asarray(obs).ravel()
        shown = np.array2string(values[:16], precision=3, suppress_small=True)
        return f"observation {shown}" + (f" … ({values.size} values)" if values.size > 16 else "")


def _why(ending, level: int, beta: float) -> str:
    """Why the option at `level` ended after this step, or "" when it runs on."""
    if ending.goal[0, level]:
        return "its goal holds"
    if ending.timed_out[0, level]:
        return "it timed out"
    if ending.learned[0, level]:
        return f"its terminator stopped it (β = {beta:.2f})"
    if ending.ended[0, level]:
        return "the episode or the option above it ended"
    return ""


def _explain(policy: LogicPolicy, inputs: torch.Tensor) -> tuple[AtomExplanation, ...]:
    program = policy.program
    values = program.reason(inputs)[0]
    atoms = [atom for head in policy.heads for atom in program.atoms.atoms_of(head)]
    return tuple(explain(program, values, atoms))


def frame_text(frame: Frame, kind: str = "option") -> str:
    lines = [frame.picture.rstrip("\n")] if frame.picture else []
    if frame.decided:
        shares = "  ".join(f"{name} {p:.2f}" for name, p in frame.probabilities)
        lines.append(f"meta decision: {shares}")
        for explanation in frame.explanations:
            lines += ["  " + line for line in explanation.lines()]
    doing = f"{kind} {frame.choice} → action {frame.action}"
    lines.append(f"step {frame.step}: {doing}  reward {frame.reward:+.2f}")
    lines += [f"  {ending}" for ending in frame.endings]
    return "\n".join(lines)
