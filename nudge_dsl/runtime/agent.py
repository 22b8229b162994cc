"""The agent a rule file declares: a meta policy (logic or neural) with a critic, over
primitive actions (flat) or over neural options, each an intra-option actor, critic and
terminator β(s). Everything is evaluated batched over environments and options."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import torch
from torch import nn

from nudge_dsl import ast
from nudge_dsl.checks import GOAL_KEYWORDS, OPTION_PARTS
from nudge_dsl.compiler import CompileOptions, TensorProgram, TypedProgram
from nudge_dsl.compiler.goals import GoalProgram
from nudge_dsl.errors import UserError
from nudge_dsl.files import atomic_write

from .networks import OptionMLPs, RunningNorm, mlp
from .policies import LogicPolicy, NeuralPolicy

MASKED_LOGIT = -1e9  # finite, so p·log p stays 0 for a padded choice
DEFAULT_HIDDEN = (16, 16)  # an option's hidden layers where the rule file sets none


def sample(log_probs: torch.Tensor) -> torch.Tensor:
    """One draw per row from (B, C) log-probabilities, by inverting the cumulative sum;
    a choice of probability 0 is never drawn (the search skips flat steps)."""
    cumulative = log_probs.exp().cumsum(dim=1)
    uniform = torch.rand(len(cumulative), 1, dtype=cumulative.dtype) * cumulative[:, -1:]
    return torch.searchsorted(cumulative, uniform, right=True).squeeze(1)


class AgentError(UserError, ValueError):
    """The rule file declares an agent the trainer cannot build; the message says why."""


@dataclass(frozen=True)
class OptionSpec:
    name: str
    hidden: tuple[int, ...]
    actions: tuple[int, ...]  # env action index of each choice, for an option over actions
    checkpoint: str | None
    frozen: tuple[str, ...]
    children: tuple[int, ...] = ()  # option index of each choice, for an option over options
    level: int = 0  # 0: chosen by the meta policy; level + 1: chosen by an option of `level`
    has_goal: bool = False  # `until ...`: ends on its goal and learns from its own reward
    timeout: int = 0  # `within N`: ends after N steps (0: no time-out)
    reward: tuple[tuple[str, float], ...] = ()  # `bonus`, `step_cost`, `extrinsic` given here

    def reward_setting(self, name: str, default: float) -> float:
        return dict(self.reward).get(name, default)

    @property
    def choices(self) -> tuple[int, ...]:
        return self.children or self.actions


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

    @property
    def depth(self) -> int:
        """Levels of options between the meta policy and the actions (0 when flat)."""
        return 1 + max((o.level for o in self.options), default=-1)


def describe(program: TypedProgram, meta: str, observation_size: int) -> AgentSpec:
    """Read the agent's shape from a checked rule program."""
    env = program.environment
    if env is None:
        raise AgentError(f"{program.source.name}: declare the environment with `:- env ...`")
    decls = program.program
    options = decls.of_kind(ast.OptionDecl)
    actions = decls.of_kind(ast.ActionDecl)
    if not options and not actions:
        raise AgentError(
            f"{program.source.name}: nothing to choose among; declare action heads "
            "(`:- action north(agent) = north.`) or options"
        )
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
    where = {o.signature.name: f"{program.source.name}:{o.span.line}" for o in options}
    over = {o.signature.name: [c.value for c in o.choices] for o in options}
    levels = _option_levels(over, where)
    specs = []
    for decl in options:
        name = decl.signature.name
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
        inner = over[name][0] in names
        specs.append(
            OptionSpec(
                name,
                tuple(keywords.get("hidden", DEFAULT_HIDDEN)),
                () if inner else tuple(env.actions.index(a) for a in over[name]),
                checkpoint,
                parts,
                tuple(names.index(c) for c in over[name]) if inner else (),
                levels[name],
                bool(decl.goal),
                decl.timeout or 0,
                tuple((k, float(v)) for k, v in keywords.items() if k in GOAL_KEYWORDS),
            )
        )
    if len({s.hidden for s in specs}) > 1:
        sizes = ", ".join(f"{s.name} {list(s.hidden)}" for s in specs)
        raise AgentError(
            f"{program.source.name}: all options need the same `hidden` sizes to run batched "
            f"({sizes}; the default is {list(DEFAULT_HIDDEN)}): give each option the same "
            "`with hidden = [...]`"
        )
    roots = [s.name for s in specs if s.level == 0]  # the checker refuses rules for the rest
    return AgentSpec(
        meta,
        tuple(roots),
        tuple(range(len(roots))),
        tuple(roots),
        tuple(specs),
        observation_size,
        len(env.actions),
    )


def _option_levels(over: dict[str, list[str]], where: dict[str, str]) -> dict[str, int]:
    """Each option's level; every path from the meta policy to an action must be as long."""
    for name, choices in over.items():
        kinds = {c in over for c in choices}
        if len(kinds) > 1:
            raise AgentError(
                f"{where[name]}: option `{name}` chooses among both options and actions; "
                "give it only options or only actions (wrap the actions in an option)"
            )
    parents: dict[str, str] = {}
    for name, choices in over.items():
        for child in (c for c in choices if c in over):
            if child in parents:
                raise AgentError(
                    f"{where[child]}: option `{child}` is chosen by both `{parents[child]}` "
                    f"and `{name}`; an option has one parent (declare a copy for the other)"
                )
            parents[child] = name
    levels: dict[str, int] = {}
    for name in over:
        chain, node = [name], name
        while node in parents:
            node = parents[node]
            if node in chain:
                raise AgentError(
                    f"{where[name]}: options choose each other in a cycle: "
                    + " → ".join([*chain, node])
                )
            chain.append(node)
        levels[name] = len(chain) - 1
    leaves = {levels[n] for n, choices in over.items() if choices[0] not in over}
    if len(leaves) > 1:
        deepest = max(levels, key=levels.get)
        shallow = min((n for n in over if over[n][0] not in over), key=levels.get)
        raise AgentError(
            f"{where[shallow]}: option `{shallow}` reaches actions after {levels[shallow] + 1} "
            f"level(s) of options, `{deepest}` after {levels[deepest] + 1}; every path from the "
            "meta policy to the actions must pass the same number of options"
        )
    return levels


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
            if not any(rule.head.predicate in spec.heads for rule in program.rules):
                raise AgentError(
                    f"{program.source.name}: the logic meta policy has no rule to read (no "
                    f"rule has one of the heads {', '.join(sorted(spec.heads))}); write rules "
                    "for them, or train the neural baseline with `--meta neural`"
                )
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
            width = max(len(o.choices) for o in spec.options)
            # actors, critics and terminators of all options: 3K nets of one shape
            self.nets = OptionMLPs(len(OPTION_PARTS) * count, size, hidden, width)
            padded = [list(o.choices) + [0] * (width - len(o.choices)) for o in spec.options]
            mask = [[i < len(o.choices) for i in range(width)] for o in spec.options]
            # each option's choices: env actions, or child options for an option over options
            self.register_buffer("option_actions", torch.tensor(padded), False)
            self.register_buffer("choice_mask", torch.tensor(mask), False)
            names = [o.name for o in spec.options]
            roots = [names.index(choice) for choice in spec.choices]  # meta choice → option
            self.register_buffer("root_options", torch.tensor(roots), False)
            self.masked = not all(all(row) for row in mask)
            self.goals = GoalProgram(program, names)
            timeouts = [o.timeout for o in spec.options]
            self.register_buffer("option_timeout", torch.tensor(timeouts), False)
            self.register_buffer("option_has_goal", self.goals.has_goal.clone(), False)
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

    def meta_value(self, features: torch.Tensor) -> torch.Tensor:
        return self.meta_critic(features).squeeze(-1)

    def option_outputs(self, features: torch.Tensor):
        """Every option on every observation: logits (B, K, A), values (B, K), β (B, K)."""
        out = self.nets(features)
        k = len(self.spec.options)
        return self._masked(out[:, :k]), out[:, k : 2 * k, 0], torch.sigmoid(out[:, 2 * k :, 0])

    def own_option_policies(self, features: torch.Tensor, option: torch.Tensor):
        """Each row's own option's actor and critic: logits (B, A), values (B,)."""
        k = len(self.spec.options)
        out = self.nets.own(features, option, slice(0, 2 * k), parts=2)
        return self._masked(out[:, 0], self.choice_mask[option]), out[:, 1, 0]

    def own_option_terminations(self, features: torch.Tensor, option: torch.Tensor):
        """Each row's own option's β: (B,)."""
        k = len(self.spec.options)
        return torch.sigmoid(self.nets.own(features, option, slice(2 * k, 3 * k), parts=1)[:, 0, 0])

    def goals_reached(self, obs: torch.Tensor) -> torch.Tensor | None:
        """(B, K) bool: which options' goals hold on raw observations; None without goals."""
        return self.goals.reached(obs) if self.goals.any else None

    def _masked(self, logits: torch.Tensor, mask: torch.Tensor | None = None) -> torch.Tensor:
        """Options with fewer choices than the widest: their padding is never chosen."""
        if self.masked:
            logits = logits.masked_fill(~(self.choice_mask if mask is None else mask), MASKED_LOGIT)
        return logits

    # --- option checkpoints -----------------------------------------------------------

    def _output_slices(self) -> set[int]:
        """Positions in `slices_of` of the output layer's weight and bias (the padded ones)."""
        layers = len(self.nets.weights)
        return {layers - 1, 2 * layers - 1}

    def option_state(self, index: int) -> dict[str, torch.Tensor]:
        """One option's weights, its own width only, so it loads into any bank."""
        state, width = {}, len(self.spec.options[index].choices)
        for part in OPTION_PARTS:
            for i, tensor in enumerate(self.nets.slices_of(self.net_index(part, index))):
                kept = tensor[..., :width] if i in self._output_slices() else tensor
                state[f"{part}.{i}"] = kept.detach().clone()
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
        width = len(self.spec.options[index].choices)
        for part in OPTION_PARTS:
            for i, parameter in enumerate(self.nets.slices_of(self.net_index(part, index))):
                tensor = state.get(f"{part}.{i}")
                padded = i in self._output_slices()  # the bank may be wider than the option
                fits = tensor is not None and (
                    tensor.shape[:-1] == parameter.shape[:-1] and tensor.shape[-1] >= width
                    if padded
                    else tensor.shape == parameter.shape
                )
                if not fits:
                    expected = (*parameter.shape[:-1], width) if padded else parameter.shape
                    raise AgentError(
                        f"option `{option}`: {path} does not match the option's shape "
                        f"(`{part}.{i}`: expected {tuple(expected)}, found "
                        f"{None if tensor is None else tuple(tensor.shape)})"
                    )
                with torch.no_grad():
                    if padded:
                        parameter.zero_()
                        columns = min(tensor.shape[-1], parameter.shape[-1])
                        parameter[..., :columns] = tensor[..., :columns]
                    else:
                        parameter.copy_(tensor)
        if "obs_norm.mean" in state and state["obs_norm.mean"].shape == self.obs_norm.mean.shape:
            self.obs_norm.set_statistics(state["obs_norm.mean"], state["obs_norm.var"])


def save_option(agent: Agent, index: int, path: Path) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    with atomic_write(path, "wb") as handle:
        torch.save(agent.option_state(index), handle)
