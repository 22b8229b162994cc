"""Stage 3, tensorisation: ground rules → per-layer sparse index buffers.

Rules are evaluated in layers, one per depth of the predicate dependency DAG, so a
non-recursive program needs exactly that many steps. The recursive rules of each
recursive component form a layer of their own that repeats until its fixpoint; rules
that only read lower components run once. Within a layer every buffer is a flat
COO-style index list:

- `row_atoms (R, L)`: the body atoms of each row (index + G for a negated literal,
  TRUE as padding), multiplied together (soft-and);
- `row_group (R,)`: the group each row belongs to, soft-or reduced;
- `instance_groups (I, K)`: the groups of each instance (padding points at a 1),
  multiplied together and by the rule's weight;
- `instance_slot (I,)` into `head_atoms (H,)`: instances sharing a head are soft-or
  reduced into that head atom.
"""

from __future__ import annotations

from collections import defaultdict
from dataclasses import dataclass

import numpy as np

from nudge_dsl.graphs import strongly_connected_components

from .grounding import TRUE, AtomTable, GroundRule
from .ir import Rule, TypedProgram


@dataclass(frozen=True)
class LayerPlan:
    """Rules evaluated together. A recursive plan holds the recursive rules of one
    component; it repeats until its head atoms stop changing, at most `repeats` times,
    and soft-ors its new instances with the heads' values from before the loop (`carry`).
    """

    rules: tuple[Rule, ...]
    repeats: int
    recursive: bool


@dataclass(frozen=True)
class LayerBuffers:
    rule_indices: tuple[int, ...]
    repeats: int
    recursive: bool
    row_atoms: np.ndarray
    row_group: np.ndarray
    groups: int
    single_row_groups: bool
    instance_groups: np.ndarray
    instance_rule: np.ndarray
    instance_slot: np.ndarray
    head_atoms: np.ndarray
    uses_negation: bool

    def arrays(self) -> dict[str, np.ndarray]:
        names = ("row_atoms", "row_group", "instance_groups", "instance_rule", "instance_slot")
        return {name: getattr(self, name) for name in (*names, "head_atoms")}

    @property
    def index_bytes(self) -> int:
        return sum(array.nbytes for array in self.arrays().values())


def plan_layers(program: TypedProgram, recursion_steps: int | None = None) -> list[LayerPlan]:
    """Plans in dependency order: per depth of the DAG of predicate components, one plan
    with every rule whose body reads no predicate of its own component (run once), then
    one repeating plan per recursive component holding its recursive rules."""
    heads = {rule.head.predicate for rule in program.rules}
    edges: dict[str, set[str]] = defaultdict(set)
    for rule in program.rules:
        edges[rule.head.predicate] |= {lit.predicate for lit in rule.body if lit.predicate in heads}
    component = strongly_connected_components({h: edges[h] for h in heads})
    members: dict[int, set[str]] = defaultdict(set)
    for predicate, number in component.items():
        members[number].add(predicate)
    depth: dict[int, int] = {}
    for number in sorted(members):  # Tarjan numbers a component after all it reads
        below = {component[b] for p in members[number] for b in edges[p]} - {number}
        depth[number] = 1 + max((depth[b] for b in below), default=0)
    once: dict[int, list[Rule]] = defaultdict(list)
    looping: dict[tuple[int, int], list[Rule]] = defaultdict(list)
    for rule in program.rules:
        number = component[rule.head.predicate]
        if any(component.get(lit.predicate) == number for lit in rule.body):
            looping[depth[number], number].append(rule)
        else:
            once[depth[number]].append(rule)
    atoms = AtomTable.build(program)
    plans = []
    for level in sorted(set(once) | {level for level, _ in looping}):
        if once[level]:
            plans.append(LayerPlan(tuple(once[level]), 1, False))
        for (at, number), rules in sorted(looping.items()):
            if at == level:
                # each pass derives an atom or confirms the fixpoint, so this bounds crisp inputs
                bound = sum(atoms.count(p) for p in members[number]) + 1
                plans.append(LayerPlan(tuple(rules), recursion_steps or bound, True))
    return plans


def tensorize_layer(plan: LayerPlan, ground: list[GroundRule], atoms: AtomTable) -> LayerBuffers:
    size = atoms.size
    row_blocks, group_blocks = [], []
    instance_group_lists: list[np.ndarray] = []
    instance_rules, instance_heads = [], []
    groups = 0
    width = max((g.atoms.shape[1] for gr in ground for g in gr.groups), default=1) or 1
    depth = max((len(gr.groups) for gr in ground), default=1) or 1
    uses_negation = False
    single_row = True
    for grounded in ground:
        count = grounded.instances
        per_instance = []
        for group in grounded.groups:
            matrix = group.atoms + size * np.asarray(group.negated, np.int64)
            uses_negation |= any(group.negated)
            single_row &= group.rows_per_instance == 1
            padded = np.full((matrix.shape[0], width), TRUE, np.int64)
            padded[:, : matrix.shape[1]] = matrix
            row_blocks.append(padded)
            ids = groups + np.arange(count, dtype=np.int64)
            group_blocks.append(np.repeat(ids, group.rows_per_instance))
            per_instance.append(ids)
            groups += count
        columns = np.full((count, depth), -1, np.int64)
        for k, ids in enumerate(per_instance):
            columns[:, k] = ids
        instance_group_lists.append(columns)
        instance_rules.append(np.full(count, grounded.rule.index, np.int64))
        instance_heads.append(grounded.heads)
    empty = np.zeros(0, np.int64)  # a program without rules (a flat baseline) has no instances
    instance_groups = np.concatenate([np.zeros((0, depth), np.int64), *instance_group_lists])
    instance_groups[instance_groups < 0] = groups  # the padding column holds a 1
    heads = np.concatenate([empty, *instance_heads])
    head_atoms, slots = np.unique(heads, return_inverse=True)
    return LayerBuffers(
        tuple(r.index for r in plan.rules),
        plan.repeats,
        plan.recursive,
        np.concatenate(row_blocks) if row_blocks else np.zeros((0, width), np.int64),
        np.concatenate(group_blocks) if group_blocks else np.zeros(0, np.int64),
        groups,
        single_row,
        instance_groups,
        np.concatenate([empty, *instance_rules]),
        slots.astype(np.int64),
        head_atoms.astype(np.int64),
        uses_negation,
    )
