"""Compile time, index memory, forward memory and forward time as the object count grows,
side by side with NSFR's dense (C, G, S, L) encoding, plus the MeetingRoom program; then
what an unused valuation, a recursive rule in a 200-rule program and a transitive
closure cost.

    python benchmarks/compile_scaling.py            # n = 10, 100, 1,000, 10,000
    python benchmarks/compile_scaling.py --sizes 10 100 --batch 256

The program has a binary object relation, as NUDGE's Atari rule sets do: a player, n
enemies, `close(player, enemy)` and `alive(enemy)`. Forward memory is what autograd saves
for the backward pass (distinct storages, counted by a saved-tensor hook) plus the
output, with the observation requiring grad as neural valuations would. The dense
encoding runs where it fits in `--dense-limit` and is estimated (a lower bound) where it
does not; where both run, the dense forward is checked against `semantics="nsfr"`.
"""

from __future__ import annotations

import argparse
import statistics
import tempfile
import time
from pathlib import Path

import torch

from nudge_dsl.compiler import compile_file, lower_file
from nudge_dsl.compiler.cost import dense_nsfr_bytes, format_bytes, parse_size
from nudge_dsl.compiler.grounding import FALSE, TRUE, AtomTable, group_literals

ROOT = Path(__file__).resolve().parent.parent

VALUATIONS = """
import torch

def close(obs, player, enemy):
    return obs[:, enemy]

def alive(obs, enemy):
    return obs[:, enemy + obs.shape[1] // 2]

def calm(obs, player):
    return obs[:, :1] * 0 + 0.5

def aligned(obs, first, second):
    return obs[:, first] * obs[:, second]
"""

WIDE_VALUATIONS = """
def v(obs, x):
    return obs[:, x]

def e(obs, x, y):
    return obs[:, 20 + (x * 7 + y) % 20]
"""


def rule_file(directory: Path, objects: int, unused: bool = False) -> Path:
    """The N-enemy program; with `unused`, it also declares `aligned/2`, which no rule reads."""
    enemies = ", ".join(f"e{i}" for i in range(objects))
    text = f"""
:- type player = [p1].
:- type enemy = [{enemies}].
:- valuation close(player, enemy) = "vals.py".
:- valuation alive(enemy) = "vals.py".
:- valuation calm(player) = "vals.py".
{':- valuation aligned(enemy, enemy) = "vals.py".' if unused else ""}
danger(P) :- close(P, E), alive(E).
flee(P) :- danger(P).
collect(P) :- calm(P), not danger(P).
"""
    (directory / "vals.py").write_text(VALUATIONS)
    path = directory / f"enemies_{objects}{'_unused' if unused else ''}.pl"
    path.write_text(text)
    return path


def saved_bytes(function) -> tuple[int, object]:
    """Bytes of the distinct storages autograd saves while `function` runs, and its result."""
    storages: dict[int, int] = {}

    def pack(tensor: torch.Tensor) -> torch.Tensor:
        storage = tensor.untyped_storage()
        storages[storage.data_ptr()] = storage.nbytes()
        return tensor

    with torch.autograd.graph.saved_tensors_hooks(pack, lambda tensor: tensor):
        result = function()
    return sum(storages.values()) + result.numel() * result.element_size(), result


def timed(function, repeats: int = 5) -> float:
    function()
    samples = []
    for _ in range(repeats):
        start = time.perf_counter()
        function()
        samples.append(time.perf_counter() - start)
    return statistics.median(samples)


class DenseNSFR:
    """NSFR's encoding, for comparison: I of shape (C, G, S, L), one gather per clause."""

    def __init__(self, program, weights: torch.Tensor, gamma: float) -> None:
        atoms = AtomTable.build(program.program)
        self.atoms, self.weights, self.gamma = atoms, weights, gamma
        shapes = [group_literals(rule, program.program, False) for rule in program.program.rules]
        substitutions = max(s[0].rows_per_instance for s in shapes)
        length = max(max(len(rule.body), 1) for rule in program.program.rules)
        index = torch.full(
            (len(shapes), atoms.size, substitutions, length), FALSE, dtype=torch.long
        )
        (layer,) = program.layers  # NSFR mode lays every clause out in one layer
        heads = layer.head_atoms[layer.instance_slot]
        rows_per_group = torch.bincount(layer.row_group, minlength=layer.groups)
        starts = torch.cumsum(rows_per_group, 0) - rows_per_group
        for instance, rule in enumerate(layer.instance_rule.tolist()):
            group = layer.instance_groups[instance, 0].item()
            count, start = rows_per_group[group].item(), starts[group].item()
            rows = layer.row_atoms[start : start + count]
            padded = torch.full((count, length), TRUE, dtype=torch.long)
            padded[:, : rows.shape[1]] = rows[:, :length]
            index[rule, heads[instance], :count] = padded
        self.index = index

    def __call__(self, values: torch.Tensor) -> torch.Tensor:
        gamma = self.gamma
        mixing = torch.softmax(self.weights, dim=1)
        for _ in range(2):
            extended = torch.cat([values, 1 - values], dim=1)  # negated atoms sit at G + atom
            clauses = torch.stack(
                [
                    gamma * torch.logsumexp(extended[:, tensor].prod(dim=-1) / gamma, dim=2)
                    for tensor in self.index
                ]
            )
            rows = torch.einsum("mc,cbg->mbg", mixing, clauses)
            reasoned = gamma * torch.logsumexp(rows / gamma, dim=0)
            values = gamma * torch.logaddexp(values / gamma, reasoned / gamma)
        return values


def measure(objects: int, batch: int, dense_limit: int, directory: Path) -> dict:
    path = rule_file(directory, objects)
    start = time.perf_counter()
    program = compile_file(str(path))
    compile_seconds = time.perf_counter() - start
    index_bytes = sum(b.numel() * b.element_size() for b in program.buffers())
    obs = torch.rand(batch, 2 * objects, requires_grad=True)  # as with neural valuations
    forward_bytes, _ = saved_bytes(lambda: program(obs))
    forward_seconds = timed(lambda: program(obs))
    row = {
        "objects": objects,
        "compile_s": compile_seconds,
        "index_bytes": index_bytes,
        "forward_bytes": forward_bytes,
        "forward_s": forward_seconds,
    }
    dense_index, dense_activation = dense_nsfr_bytes(lower_file(str(path)), batch)
    row["dense_estimate"] = dense_index + dense_activation
    row["dense"] = None
    if row["dense_estimate"] <= dense_limit:
        nsfr = compile_file(str(path), semantics="nsfr")
        dense = DenseNSFR(nsfr, nsfr.nsfr_weights.detach(), nsfr.gamma)
        initial = nsfr.initial_values(obs)
        dense_forward, dense_out = saved_bytes(lambda: dense(initial))
        sparse_out = nsfr(obs)
        assert torch.allclose(dense_out, sparse_out, atol=1e-5), "dense and sparse NSFR disagree"
        row["dense"] = {
            "index_bytes": dense.index.numel() * dense.index.element_size(),
            "forward_bytes": dense_forward,
            "forward_s": timed(lambda: dense(initial), repeats=2),
        }
    return row


def meetingroom_forward(batch: int) -> tuple[float, float]:
    results = []
    for name in ("meetingroom.pl", "meetingroom_flat.pl"):
        program = compile_file(str(ROOT / "rules" / name))
        obs = torch.randint(-2, 3, (batch, 58)).float()
        obs[:, 9:] = torch.randint(0, 2, (batch, 49)).float()
        with torch.no_grad():
            results.append(timed(lambda program=program, obs=obs: program(obs), repeats=50))
    return results[0], results[1]


def unused_valuation(objects: int, batch: int, directory: Path) -> None:
    """The N-enemy program with and without an unused `aligned(enemy, enemy)`."""
    print(f"\nN = {objects:,} enemies, batch {batch}: an unused binary valuation")
    obs = torch.rand(batch, 2 * objects)
    for unused in (False, True):
        path = rule_file(directory, objects, unused)
        start = time.perf_counter()
        program = compile_file(str(path))
        compile_seconds = time.perf_counter() - start
        index = sum(b.numel() * b.element_size() for b in program.buffers())
        with torch.no_grad():
            forward = timed(lambda program=program: program(obs))
        label = "with aligned/2" if unused else "without"
        print(
            f"  {label:>15}: {program.atoms.size:,} atoms, compile {compile_seconds * 1e3:.1f} ms, "
            f"index {format_bytes(index)}, forward {forward * 1e3:.2f} ms"
        )


def wide_program(directory: Path, recursive: bool) -> Path:
    """200 rules over 20 objects in 40 predicates, 5 per predicate, 8 layers deep; with
    `recursive`, one more rule makes `p17` recursive."""
    objects = ", ".join(f"o{i}" for i in range(20))
    lines = [f":- type obj = [{objects}].", ':- valuation v(obj) = "wide.py".']
    lines.append(':- valuation e(obj, obj) = "wide.py".')
    for head in range(40):
        below = [f"p{b}" for b in range(max(0, head - 5 - head % 5), head - head % 5)]
        for k in range(5):
            reads = below[k % len(below)] if below else "v"
            if k % 2:
                lines.append(f"p{head}(X) :- e(X, Y), {reads}(Y).")
            else:
                lines.append(f"p{head}(X) :- v(X), {reads}(X).")
    if recursive:
        lines.append("p17(X) :- e(X, Y), p17(Y).")
    (directory / "wide.py").write_text(WIDE_VALUATIONS)
    path = directory / f"wide_{'recursive' if recursive else 'plain'}.pl"
    path.write_text("\n".join(lines) + "\n")
    return path


def recursive_rule(batch: int, directory: Path) -> None:
    """Forward time of a 200-rule program before and after one rule makes it recursive."""
    print(f"\n200-rule program, batch {batch}: one recursive rule added")
    obs = (torch.rand(batch, 40) > 0.5).float()
    results = {}
    for recursive in (False, True):
        program = compile_file(str(wide_program(directory, recursive)))
        with torch.no_grad():
            results[recursive] = timed(lambda program=program: program(obs), repeats=20)
            program(obs)
        rules = len(program.program.rules)
        print(
            f"  {rules} rules: {len(program.layers)} layers, passes {program.last_passes}, "
            f"forward {results[recursive] * 1e3:.2f} ms"
        )
    print(f"  after / before: {results[True] / results[False]:.2f}×")


def transitive_closure(length: int, directory: Path) -> None:
    """`d(X, Y) :- e(X, Y). d(X, Y) :- d(X, Z), d(Z, Y).` over a chain of `length` nodes."""
    nodes = ", ".join(f"c{i}" for i in range(length))
    (directory / "chain.py").write_text(f"def e(obs, x, y):\n    return obs[:, x * {length} + y]\n")
    path = directory / "chain.pl"
    path.write_text(
        f':- type n = [{nodes}].\n:- valuation e(n, n) = "chain.py".\n'
        "1.0 :: d(X, Y) :- e(X, Y).\n1.0 :: d(X, Y) :- d(X, Z), d(Z, Y).\n"
    )
    program = compile_file(str(path))
    obs = torch.zeros(1, length * length)
    for i in range(length - 1):
        obs[0, i * length + i + 1] = 1.0
    with torch.no_grad():
        seconds = timed(lambda: program(obs))
        closure = program.values_of(program(obs), "d").view(length, length) > 0.5
    expected = torch.triu(torch.ones(length, length, dtype=torch.bool), diagonal=1)
    verdict = "the least model" if torch.equal(closure, expected) else "NOT the least model"
    print(
        f"\ntransitive closure of a {length}-node chain: {seconds * 1e3:.1f} ms, passes "
        f"{program.last_passes} (cap {program.layers[-1].repeats:,}), "
        f"{int(closure.sum()):,} true atoms, {verdict}"
    )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sizes", type=int, nargs="+", default=[10, 100, 1_000, 10_000])
    parser.add_argument("--batch", type=int, default=1024)
    parser.add_argument("--dense-limit", default="6GiB", help="skip dense runs above this")
    args = parser.parse_args()
    torch.manual_seed(0)
    limit = parse_size(args.dense_limit)
    with tempfile.TemporaryDirectory() as folder:
        rows = [measure(n, args.batch, limit, Path(folder)) for n in args.sizes]
    threads = torch.get_num_threads()
    print(f"binary relation close(player, enemy), batch {args.batch}, {threads} threads")
    print(
        f"{'objects':>8} | {'compile':>8} {'index':>10} {'forward mem':>12} {'forward':>9} |"
        f" {'dense index':>12} {'dense fwd mem':>14} {'dense fwd':>10} | {'dense/sparse mem':>16}"
    )
    for row in rows:
        sparse_total = row["index_bytes"] + row["forward_bytes"]
        dense = row["dense"]
        if dense:
            dense_total = dense["index_bytes"] + dense["forward_bytes"]
            dense_text = (
                f"{format_bytes(dense['index_bytes']):>12} "
                f"{format_bytes(dense['forward_bytes']):>14} {dense['forward_s'] * 1e3:>8.1f}ms"
            )
        else:
            dense_total = row["dense_estimate"]
            dense_text = f"{'not run: needs ≥ ' + format_bytes(dense_total):>38}"
        print(
            f"{row['objects']:>8,} | {row['compile_s'] * 1e3:>6.1f}ms "
            f"{format_bytes(row['index_bytes']):>10} {format_bytes(row['forward_bytes']):>12} "
            f"{row['forward_s'] * 1e3:>7.2f}ms | {dense_text} | "
            f"{dense_total / sparse_total:>15,.0f}×"
        )
    by_size = {row["objects"]: row for row in rows}
    if 1_000 in by_size and 10_000 in by_size:
        small, large = by_size[1_000], by_size[10_000]
        growth = (large["index_bytes"] + large["forward_bytes"]) / (
            small["index_bytes"] + small["forward_bytes"]
        )
        print(f"memory growth from 1,000 to 10,000 objects: {growth:.2f}× (linear would be 10×)")
    meta, flat = meetingroom_forward(args.batch)
    print(
        f"MeetingRoom forward at batch {args.batch} (no grad): meetingroom.pl {meta * 1e3:.3f} ms, "
        f"meetingroom_flat.pl {flat * 1e3:.3f} ms"
    )
    with tempfile.TemporaryDirectory() as folder:
        unused_valuation(1_000, args.batch, Path(folder))
        recursive_rule(256, Path(folder))
        transitive_closure(40, Path(folder))


if __name__ == "__main__":
    main()
