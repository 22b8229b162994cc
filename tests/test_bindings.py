from __future__ import annotations

from pathlib import Path

from nudge_dsl import bindings


def test_parse_binding_forms() -> None:
    assert bindings.parse_binding(None, "p", "pkg.vals") == bindings.Binding("pkg.vals", "p", False)
    assert bindings.parse_binding(None, "p", None) is None
    assert bindings.parse_binding("m.n:f", "p", None) == bindings.Binding("m.n", "f", False)
    assert bindings.parse_binding("m.n", "p", None) == bindings.Binding("m.n", "p", False)
    assert bindings.parse_binding("v.py", "p", None) == bindings.Binding("v.py", "p", True)
    assert bindings.parse_binding("d/v.py:g", "p", None) == bindings.Binding("d/v.py", "g", True)


def test_resolve_a_file_next_to_the_rule_file(tmp_path: Path) -> None:
    (tmp_path / "vals.py").write_text("def close(obs, a, b):\n    return obs\n")
    found = bindings.resolve(bindings.Binding("vals.py", "close", True), tmp_path)
    assert found.function is not None and found.function.__name__ == "close"
    missing = bindings.resolve(bindings.Binding("vals.py", "clse", True), tmp_path)
    assert missing.problem == "`vals.py` has no function `clse`"
    assert missing.hint == "did you mean `close`?"


def test_user_module_errors_are_reported_not_raised(tmp_path: Path) -> None:
    (tmp_path / "broken.py").write_text("def f(:\n")
    (tmp_path / "raises.py").write_text("raise RuntimeError('no GPU here')\n")
    broken = bindings.resolve(bindings.Binding("broken.py", "f", True), tmp_path)
    assert broken.problem.startswith("`broken.py` does not compile: ")
    raises = bindings.resolve(bindings.Binding("raises.py", "f", True), tmp_path)
    assert raises.problem == "importing `raises.py` raised RuntimeError: no GPU here"


def test_arity_rules() -> None:
    def one(obs, agent): ...
    def flexible(obs, *args): ...
    def defaults(obs, a, b=1): ...

    assert bindings.arity_problem(one, 1) is None
    assert bindings.arity_problem(one, 2) == "takes 2 positional parameters"
    assert bindings.arity_problem(flexible, 3) is None
    assert bindings.arity_problem(defaults, 1) is None
    assert bindings.arity_problem(defaults, 2) is None
    assert bindings.arity_problem(defaults, 0) == "takes 3 positional parameters"
