"""Why an atom has its value: the ground rule instances behind it, with their body values.

Read from the compiled index buffers, so an explanation shows exactly what the forward
pass combined. A group with several rows (a body-only variable) shows its best row, the
substitution the soft-or is dominated by.
"""

from __future__ import annotations

from dataclasses import dataclass

import torch

from .grounding import TRUE
from .reasoner import TensorProgram


@dataclass(frozen=True)
class BodyAtom:
    atom: str
    value: float  # of the atom itself, before negation
    negated: bool = False

    @property
    def literal_value(self) -> float:
        """What the rule multiplies: the atom's value, or 1 − it under `not`."""
        return 1.0 - self.value if self.negated else self.value

    def __str__(self) -> str:
        return f"{'not ' if self.negated else ''}{self.atom} {self.literal_value:.2f}"


@dataclass(frozen=True)
class Derivation:
    rule_index: int
    rule_text: str
    weight: float
    value: float  # weight × the product of the body's (best-row) values
    body: tuple[BodyAtom, ...]


@dataclass(frozen=True)
class AtomExplanation:
    atom: str
    value: float
    derivations: tuple[Derivation, ...]  # strongest first

    def lines(self) -> list[str]:
        if not self.derivations:
            return [f"{self.atom} {self.value:.2f}  (no rule instance derives it)"]
        out = []
        for i, d in enumerate(self.derivations):
            lead = (
                f"{self.atom} {self.value:.2f}"
                if i == 0
                else " " * len(f"{self.atom} {self.value:.2f}")
            )
            body = ", ".join(str(b) for b in d.body) or "true"
            out.append(
                f"{lead} ← {d.weight:.2f} × ({body})  [rule {d.rule_index + 1}: {d.rule_text}]"
            )
        return out


def explain(
    program: TensorProgram, values: torch.Tensor, atoms: list[int]
) -> list[AtomExplanation]:
    """Explanations of `atoms` from one sample's reasoned values V, shape (G,)."""
    values = values.detach().double()
    size = program.atoms.size
    extended = torch.cat([values, 1 - values])
    weights = program.rule_weights.detach().double()
    texts = {rule.index: rule.text for rule in program.program.rules}
    found: dict[int, list[Derivation]] = {atom: [] for atom in atoms}
    for layer in program.layers:
        heads = layer.head_atoms[layer.instance_slot]
        for instance in torch.nonzero(torch.isin(heads, torch.tensor(atoms))).flatten().tolist():
            rule = int(layer.instance_rule[instance])
            body: list[BodyAtom] = []
            value = float(weights[rule])
            for group in layer.instance_groups[instance].tolist():
                if group == layer.groups:  # the padding column
                    continue
                rows = torch.nonzero(layer.row_group == group).flatten()
                row_values = extended[layer.row_atoms[rows]].prod(dim=1)
                best = int(rows[int(row_values.argmax())])
                value *= float(row_values.max())
                for index in layer.row_atoms[best].tolist():
                    if index == TRUE:  # padding
                        continue
                    atom = index % size
                    body.append(
                        BodyAtom(program.atoms.name(atom), float(values[atom]), index >= size)
                    )
            found[int(heads[instance])].append(
                Derivation(rule, texts[rule], float(weights[rule]), value, tuple(body))
            )
    return [
        AtomExplanation(
            program.atoms.name(atom),
            float(values[atom]),
            tuple(sorted(found[atom], key=lambda d: -d.value)),
        )
        for atom in atoms
    ]
