"""The agent a rule file declares: a meta policy (logic or neural) with a critic, over
primitive actions (flat) or over neural options, each an intra-option actor, critic and
terminator β(s). Everything is evaluated batched over environments and options."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import torch
from torch import nn
from torch.distributions import Categorical

from nudge_dsl import ast
from nudge_dsl.compiler import CompileOptions, TensorProgram, TypedProgram

from .networks import OptionMLPs, RunningNorm, mlp
from .policies import LogicPolicy, NeuralPolicy

OPTION_PARTS = ("actor", "critic", "terminator")


def sampler(logits: torch.Tensor) -> Categorical:
    """A categorical for sampling; logits come normalised, so skip torch's checks."""
    return Categorical(logits=logits, validate_args=False)


class AgentError(ValueError):
    """The rule file declares an agent the trainer cannot build; the message says why."""


@dataclass(frozen=True)
class OptionSpec:
    name: str
    hidden: tuple[int, ...]
    actions: tuple[int, ...]  # env action index of each choice
    checkpoint: str | None
    frozen: tuple[str, ...]


@dataclass(frozen=True)
class AgentSpec:
    meta: str  # "logic" or "neural"
    heads: tuple[str, ...]  # logic heads, in rule-file order
    head_targets: tuple[int, ...]  # the meta choice each head's probability goes to
    choices: tuple[str, ...]  # meta choices: option names, or env action names when flat
    options: tuple[OptionSpec, ...]
    observation_size: int
    action_count: int
    choice_actions: tuple[int, ...] = ()  # env action of each meta choice, when flat
    meta_hidden: tuple[int, ...] = (64, 64)

    @property
    def flat(self) -> bool:
        return not self.options


def describe(program: TypedProgram, meta: str, observation_size: int) -> AgentSpec:
    """Read the agent's shape from a checked rule program."""
    env = program.environment
    if env is None:
        raise AgentError(f"{program.source.name}: declare the environment with `:- env ...`")
    decls = program.program
    options = decls.of_kind(ast.OptionDecl)
    actions = decls.of_kind(ast.ActionDecl)
    if options and actions:
        raise AgentError(
            f"{program.source.name}: the trainer runs either options or action heads at the "
            "top level, not both"
        )
    if not options:
        heads = tuple(a.signature.name for a in actions)
        targets = tuple(env.actions.index(a.action.value) for a in actions)
        count = len(env.actions)
        return AgentSpec(
            meta, heads, targets, env.actions, (), observation_size, count, tuple(range(count))
        )
    names = [o.signature.name for o in options]
    specs = []
    for decl in options:
        over = [c.value for c in decl.choices]
        if any(c in names for c in over):
            raise AgentError(
                f"{program.source.name}:{decl.span.line}: option `{decl.signature.name}` "
                "chooses over options; the trainer runs one level of options over actions"
            )
        keywords = {k.name: k.value for k in decl.keywords}
        frozen = keywords.get("frozen", False)
        parts = (
            OPTION_PARTS
            if frozen is True
            else ()
            if frozen is False
            else tuple(p.value for p in frozen)
        )
        checkpoint = keywords.get("checkpoint")
        if checkpoint is not None:
            checkpoint = str((program.source.directory / checkpoint).resolve())
        specs.append(
            OptionSpec(
                decl.signature.name,
                tuple(keywords.get("hidden", (16, 16))),
                tuple(env.actions.index(a) for a in over),
                checkpoint,
                parts,
            )
        )
    shapes = {(s.hidden, len(s.actions)) for s in specs}
    if len(shapes) > 1:
        raise AgentError(
            f"{program.source.name}: all options need the same `hidden` sizes and number of "
            f"choices to run batched; found {sorted(shapes)}"
        )
    return AgentSpec(
        meta,
        tuple(names),
        tuple(range(len(names))),
        tuple(names),
        tuple(specs),
        observation_size,
        len(env.actions),
    )


class Agent(nn.Module):
    def __init__(
        self,
        spec: AgentSpec,
        program: TypedProgram,
        compile_options: CompileOptions,
        load_checkpoints: bool = True,
    ):
        super().__init__()
        self.spec = spec
        size = spec.observation_size
        self.obs_norm = RunningNorm(size)
        choices = len(spec.choices)
        if spec.meta == "logic":
            compiled = TensorProgram(program, compile_options)
            self.meta = LogicPolicy(compiled, list(spec.heads), list(spec.head_targets), choices)
        else:
            self.meta = NeuralPolicy(size, choices, spec.meta_hidden)
        self.meta_critic = mlp(size, spec.meta_hidden, 1)
        self.register_buffer(
            "choice_actions", torch.tensor(spec.choice_actions, dtype=torch.long), False
        )
        if spec.options:
            count, hidden = len(spec.options), spec.options[0].hidden
            width = len(spec.options[0].actions)
            # actors, critics and terminators of all options: 3K nets of one shape
            self.nets = OptionMLPs(len(OPTION_PARTS) * count, size, hidden, width)
            actions = torch.tensor([o.actions for o in spec.options], dtype=torch.long)
            self.register_buffer("option_actions", actions, False)
            for index, option in enumerate(spec.options):
                if option.checkpoint and load_checkpoints:
                    self.load_option(index, option.checkpoint)
                for part in option.frozen:
                    self.nets.freeze(self.net_index(part, index))

    def net_index(self, part: str, option: int) -> int:
        return OPTION_PARTS.index(part) * len(self.spec.options) + option

    # --- evaluation -------------------------------------------------------------------

    def features(self, obs: torch.Tensor) -> torch.Tensor:
        """The normalised observation every neural part reads; compute it once per batch."""
        return self.obs_norm(obs)

    def meta_inputs(self, obs: torch.Tensor) -> torch.Tensor:
        """What the meta policy reads: V0 for a logic policy, the raw observation otherwise."""
        return self.meta.inputs(obs)

    def meta_log_probs(self, inputs: torch.Tensor) -> torch.Tensor:
        """(B, choices) log-probabilities from `meta_inputs`."""
        if isinstance(self.meta, LogicPolicy):
            return self.meta.log_probs(inputs)  # the logic reads raw observations
        return self.meta.log_probs(self.obs_norm(inputs))

    def meta_distribution(self, obs: torch.Tensor) -> Categorical:
        return sampler(self.meta_log_probs(self.meta_inputs(obs)))

    def meta_value(self, features: torch.Tensor) -> torch.Tensor:
        return self.meta_critic(features).squeeze(-1)

    def option_outputs(self, features: torch.Tensor):
        """Every option on every observation: logits (B, K, A), values (B, K), β (B, K)."""
        out = self.nets(features)
        k = len(self.spec.options)
        return out[:, :k], out[:, k : 2 * k, 0], torch.sigmoid(out[:, 2 * k :, 0])

    # --- option checkpoints -----------------------------------------------------------

    def option_state(self, index: int) -> dict[str, torch.Tensor]:
        state = {}
        for part in OPTION_PARTS:
            for i, tensor in enumerate(self.nets.slices_of(self.net_index(part, index))):
                state[f"{part}.{i}"] = tensor.detach().clone()
        state["obs_norm.mean"] = self.obs_norm.mean.clone()
        state["obs_norm.var"] = self.obs_norm.var.clone()
        return state

    def load_option(self, index: int, path: str) -> None:
        option = self.spec.options[index].name
        try:
            state = torch.load(path, map_location="cpu", weights_only=True)
        except FileNotFoundError:
            raise AgentError(f"option `{option}`: no checkpoint at {path}") from None
        except Exception as error:
            raise AgentError(
                f"option `{option}`: {path} is not a readable checkpoint ({error})"
            ) from None
        for part in OPTION_PARTS:
            for i, parameter in enumerate(self.nets.slices_of(self.net_index(part, index))):
                tensor = state.get(f"{part}.{i}")
                if tensor is None or tensor.shape != parameter.shape:
                    raise AgentError(
                        f"option `{option}`: {path} does not match the option's shape "
                        f"(`{part}.{i}`: expected {tuple(parameter.shape)}, found "
                        f"{None if tensor is None else tuple(tensor.shape)})"
                    )
                with torch.no_grad():
                    parameter.copy_(tensor)
        if "obs_norm.mean" in state and state["obs_norm.mean"].shape == self.obs_norm.mean.shape:
            self.obs_norm.mean.copy_(state["obs_norm.mean"])
            self.obs_norm.var.copy_(state["obs_norm.var"])


def save_option(agent: Agent, index: int, path: Path) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    temporary = path.with_suffix(path.suffix + ".tmp")
    torch.save(agent.option_state(index), temporary)
    temporary.replace(path)
