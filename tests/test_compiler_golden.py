"""Golden snapshots of the compiled index buffers (shapes and hashes) of the shipped rule
files, and of their cost reports, so a refactor that changes the program is visible.

After a deliberate change: `NUDGE_BLESS=1 pytest tests/test_compiler_golden.py`.
"""

from __future__ import annotations

import hashlib
import json
import os
from pathlib import Path

import pytest
import torch

from conftest import ALL_SHIPPED_RULES, with_extras
from nudge_dsl.compiler import compile_file, estimate, lower_file
from nudge_dsl.compiler.cost import render

GOLDEN = Path(__file__).parent / "golden" / "compiled"


def snapshot(path: Path, semantics: str) -> dict:
    program = compile_file(str(path), semantics=semantics)
    buffers = {}
    for name, buffer in program.named_buffers():
        data = buffer.contiguous().numpy().tobytes()
        buffers[name] = [
            list(buffer.shape),
            str(buffer.dtype),
            hashlib.sha256(data).hexdigest()[:16],
        ]
    parameters = {
        name: [list(p.shape), [round(v, 6) for v in p.detach().flatten().tolist()[:8]]]
        for name, p in program.named_parameters()
    }
    return {"atoms": list(program.atom_names()), "buffers": buffers, "parameters": parameters}


@pytest.mark.parametrize("semantics", ["default", "nsfr"])
@pytest.mark.parametrize("path", with_extras(ALL_SHIPPED_RULES))
def test_compiled_buffers_match_the_snapshot(path: Path, semantics: str) -> None:
    golden = GOLDEN / f"{path.stem}.{semantics}.json"
    actual = snapshot(path, semantics)
    if os.environ.get("NUDGE_BLESS"):
        golden.write_text(json.dumps(actual, indent=1) + "\n")
    assert actual == json.loads(golden.read_text())


@pytest.mark.parametrize("path", with_extras(ALL_SHIPPED_RULES))
def test_cost_report_matches_the_snapshot(path: Path) -> None:
    golden = GOLDEN / f"{path.stem}.cost.txt"
    rendered = render(estimate(lower_file(str(path))), 1024) + "\n"
    actual = rendered.replace(str(path), f"rules/{path.name}")  # the same on every checkout
    if os.environ.get("NUDGE_BLESS"):
        golden.write_text(actual)
    assert actual == golden.read_text()


def test_estimated_index_bytes_match_the_buffers(tmp_path: Path) -> None:
    text = (
        ":- type p = [p1, p2].\n:- type e = [e1, e2, e3].\n"
        ':- valuation close(p, e) = "vals.py".\n:- valuation alive(e) = "vals.py".\n'
        ':- valuation calm(p) = "vals.py".\n'
        "danger(P) :- close(P, E), alive(E).\nsafe(P) :- calm(P), not danger(P).\n"
        "watch(P) :- close(P, E), close(P, F), alive(E), calm(P), alive(F).\n"
    )
    (tmp_path / "vals.py").write_text(
        "def close(obs, p, e):\n    return obs[:, :6]\n"
        "def alive(obs, e):\n    return obs[:, :3]\n"
        "def calm(obs, p):\n    return obs[:, :2]\n"
    )
    path = tmp_path / "program.pl"
    path.write_text(text)
    report = estimate(lower_file(str(path)))
    program = compile_file(str(path))
    actual = sum(b.numel() * b.element_size() for b in program.buffers())
    assert report.index_bytes == actual
    assert [cost.rows for cost in report.rules] == [6 + 0, 2, 2 + 3 * 2 + 3 * 2]
    assert program(torch.rand(4, 6)).shape == (4, program.atoms.size)


@pytest.mark.parametrize("semantics", ["default", "nsfr"])
def test_estimated_index_bytes_match_the_buffers_of_recursion_and_nsfr(
    tmp_path: Path, semantics: str
) -> None:
    text = (
        ":- type n = [a, b, c, d].\n"
        ':- valuation edge(n, n) = "vals.py".\n:- valuation unused(n, n) = "vals.py".\n'
        "path(X, Y) :- edge(X, Y).\npath(X, Y) :- edge(X, Z), path(Z, Y).\n"
        "far(X) :- path(X, Y), not edge(X, Y).\n"
    )
    (tmp_path / "vals.py").write_text(
        "def edge(obs, x, y):\n    return obs[:, x * 4 + y]\n"
        "def unused(obs, x, y):\n    raise AssertionError('a valuation no rule reads is called')\n"
    )
    path = tmp_path / "program.pl"
    path.write_text(text)
    report = estimate(lower_file(str(path)), semantics)
    program = compile_file(str(path), semantics=semantics)
    actual = sum(b.numel() * b.element_size() for b in program.buffers())
    assert report.index_bytes == actual
    assert report.atoms == program.atoms.size == 2 + 16 + 16 + 4  # no `unused` atoms
    assert program(torch.rand(3, 16)).shape == (3, program.atoms.size)
