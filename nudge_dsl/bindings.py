"""Resolving a valuation declaration to the Python function that computes it.

A declaration binds by one of:
- nothing: the function of the same name in the environment's valuation module;
- `"package.module:function"` or `"package.module"` (function named like the predicate);
- `"file.py:function"` or `"file.py"`, a file found relative to the rule file.

A valuation function takes the observation batch, then one argument per predicate
argument, so a predicate of arity k needs a function of k + 1 positional parameters.
"""

from __future__ import annotations

import hashlib
import importlib
import importlib.util
import inspect
import sys
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from types import ModuleType

from .suggest import did_you_mean

FILE_MODULE_PREFIX = "nudge_dsl_valuations_"  # modules loaded from files next to a rule file


@dataclass(frozen=True)
class Binding:
    """Where a valuation's function lives: a module (or file) and a function name."""

    module: str
    function: str
    is_file: bool

    def describe(self) -> str:
        return f"{self.module}:{self.function}"


@dataclass(frozen=True)
class Resolution:
    function: Callable | None
    problem: str | None = None
    hint: str | None = None


def parse_binding(text: str | None, predicate: str, default_module: str | None) -> Binding | None:
    """Split a binding string into module and function; None when nothing names a module."""
    if text is None:
        return Binding(default_module, predicate, False) if default_module else None
    module, _, function = text.rpartition(":") if ":" in text else (text, "", "")
    return Binding(module, function or predicate, module.endswith(".py"))


def resolve(binding: Binding, base_directory: Path, what: str = "function") -> Resolution:
    module, problem = _load_module(binding, base_directory)
    if module is None:
        return Resolution(None, problem, _module_hint(binding))
    function = getattr(module, binding.function, None)
    if function is None:
        candidates = [name for name, value in vars(module).items() if callable(value)]
        return Resolution(
            None,
            f"`{binding.module}` has no {what} `{binding.function}`",
            did_you_mean(binding.function, candidates),
        )
    if not callable(function):
        return Resolution(None, f"`{binding.describe()}` is not callable")
    return Resolution(function)


def arity_problem(function: Callable, arity: int) -> str | None:
    """Why `function` cannot be called as `function(obs, *args)` with `arity` args, if it can't."""
    try:
        parameters = inspect.signature(function).parameters.values()
    except (TypeError, ValueError):
        return None  # builtins without a signature are taken on trust
    positional = [p for p in parameters if p.kind in (p.POSITIONAL_ONLY, p.POSITIONAL_OR_KEYWORD)]
    accepts_any = any(p.kind is p.VAR_POSITIONAL for p in parameters)
    required = sum(p.default is p.empty for p in positional)
    wanted = arity + 1
    if required <= wanted and (accepts_any or wanted <= len(positional)):
        return None
    noun = "parameter" if len(positional) == 1 else "parameters"
    return f"takes {len(positional)} positional {noun}"


def _load_module(binding: Binding, base_directory: Path) -> tuple[ModuleType | None, str | None]:
    try:
        if binding.is_file:
            return _load_file(base_directory / binding.module), None
        return importlib.import_module(binding.module), None
    except FileNotFoundError:
        return None, f"no file `{binding.module}` next to the rule file"
    except ModuleNotFoundError as error:
        return None, f"no module named `{error.name or binding.module}`"
    except SyntaxError as error:
        where = f"{error.filename}:{error.lineno}:{error.offset}"
        return None, f"`{binding.module}` does not compile: {where}: {error.msg}"
    except Exception as error:  # user code may raise anything while importing
        return None, f"importing `{binding.module}` raised {type(error).__name__}: {error}"


_loaded_files: dict[tuple[Path, float], ModuleType] = {}


def _load_file(path: Path) -> ModuleType:
    path = path.resolve()
    key = (path, path.stat().st_mtime)
    if key not in _loaded_files:
        digest = hashlib.sha1(str(path).encode()).hexdigest()[:12]
        name = f"{FILE_MODULE_PREFIX}{path.stem}_{digest}"
        spec = importlib.util.spec_from_file_location(name, path)
        if spec is None or spec.loader is None:
            raise ModuleNotFoundError(name=str(path))
        module = importlib.util.module_from_spec(spec)
        sys.modules[name] = module  # dataclasses and pickling look modules up here
        try:
            spec.loader.exec_module(module)
        except BaseException:
            del sys.modules[name]
            raise
        _loaded_files[key] = module
    return _loaded_files[key]


def _module_hint(binding: Binding) -> str:
    if binding.is_file:
        return "the path is relative to the rule file's folder"
    return 'bind with `= "package.module:function"` or `= "file.py"` next to the rule file'


def anchor_bindings(program, directory: Path):
    """The program with every file it names by relative path (`"valuations.py"`, an env
    class, a `features` file, option checkpoints) made absolute from `directory`: the
    printed program then reads from wherever it is saved."""
    from dataclasses import replace

    from . import ast

    def anchored(text: str) -> str:
        if text.endswith(".pt"):  # an option checkpoint
            return text if Path(text).is_absolute() else str((directory / text).resolve())
        binding = parse_binding(text, "", None)
        if binding is None or not binding.is_file or Path(binding.module).is_absolute():
            return text
        path = (directory / binding.module).resolve()
        return f"{path}:{binding.function}" if ":" in text else str(path)

    def keyword(k):
        is_file = k.name in ("features", "checkpoint") and isinstance(k.value, str)
        return replace(k, value=anchored(k.value)) if is_file else k

    clauses = []
    for clause in program.clauses:
        if isinstance(clause, ast.ValuationDecl) and clause.binding is not None:
            clause = replace(clause, binding=anchored(clause.binding))
        elif isinstance(clause, ast.EnvDecl):
            name = anchored(clause.name) if clause.is_reference else clause.name
            keywords = tuple(keyword(k) for k in clause.keywords) if clause.is_gym_id else None
            clause = replace(clause, name=name, keywords=keywords or clause.keywords)
        elif isinstance(clause, ast.OptionDecl):
            clause = replace(clause, keywords=tuple(keyword(k) for k in clause.keywords))
        clauses.append(clause)
    return replace(program, clauses=tuple(clauses))
