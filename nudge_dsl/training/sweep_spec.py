"""A sweep file: which trials a sweep runs. Pure data, read with `tomllib`.

    rules = ["rules/meetingroom.pl", "rules/meetingroom_flat.pl"]   # relative to this file
    seeds = [0, 1, 2]
    steps = 300000
    eval_episodes = 200               # the final evaluation of each trial's best checkpoint

    [set]                             # settings every trial shares (`--set` keys)
    num_envs = 32

    [grid]                            # the cross product of these, for every rule file
    "meta_logic.learning_rate" = [1e-3, 3e-3]

    [[variant]]                       # or variants listed one by one, beside or instead
    name = "neural flat"
    rule = "rules/meetingroom_flat.pl"
    set = { meta = "neural" }

A variant is a rule file with its settings; a trial is a variant at one seed.
"""

from __future__ import annotations

import itertools
import re
from dataclasses import dataclass
from pathlib import Path

from .config import ConfigError, load, read_toml, toml_value

KEYS = ("rules", "seeds", "steps", "eval_episodes", "set", "grid", "variant")
OWN = {"seed": "seeds = [...]", "total_steps": "steps = N"}  # settings the sweep sets itself
SCALAR = (bool, int, float, str)


@dataclass(frozen=True)
class Variant:
    name: str
    rule_file: Path
    settings: tuple[tuple[str, object], ...]  # `--set` keys and values, in order

    @property
    def slug(self) -> str:
        """A folder-safe form of the name."""
        return re.sub(r"[^\w.=]+", "-", self.name).strip("-") or "variant"


@dataclass(frozen=True)
class Trial:
    index: int
    variant: Variant
    seed: int

    @property
    def name(self) -> str:
        return f"{self.index:03d}-{self.variant.slug}-seed{self.seed}"


@dataclass(frozen=True)
class SweepSpec:
    variants: tuple[Variant, ...]
    seeds: tuple[int, ...]
    steps: int
    eval_episodes: int

    def trials(self) -> list[Trial]:
        pairs = itertools.product(self.variants, self.seeds)
        return [Trial(i, variant, seed) for i, (variant, seed) in enumerate(pairs)]

    def to_toml(self) -> str:
        """The resolved sweep, every variant spelt out: what `--resume` reads back."""
        lines = [
            f"seeds = {toml_value(list(self.seeds))}",
            f"steps = {self.steps}",
            f"eval_episodes = {self.eval_episodes}",
        ]
        for variant in self.variants:
            settings = ", ".join(f"{_key(k)} = {toml_value(v)}" for k, v in variant.settings)
            lines += [
                "",
                "[[variant]]",
                f"name = {toml_value(variant.name)}",
                f"rule = {toml_value(str(variant.rule_file))}",
                f"set = {{ {settings} }}" if settings else "set = {}",
            ]
        return "\n".join(lines) + "\n"


def read_sweep(path: Path, check_files: bool = True) -> SweepSpec:
    """The sweep file at `path`; ConfigError naming the file and the key at fault. With
    `check_files=False` the rule files need not exist (reading a moved sweep's results)."""
    data = read_toml(path)
    where = str(path)
    unknown = sorted(set(data) - set(KEYS))
    if unknown:
        raise ConfigError(
            f"{where}: unknown key `{unknown[0]}`; a sweep file has {', '.join(KEYS)}"
        )
    base = path.resolve().parent
    shared = _settings(data.get("set", {}), f"{where}: [set]")
    variants = [
        _listed_variant(entry, base, shared, f"{where}: [[variant]] {i + 1}", check_files)
        for i, entry in enumerate(_list(data.get("variant", []), f"{where}: [[variant]]"))
    ]
    listed = _list(data.get("rules", []), where)
    rules = [_rule_path(r, base, f"{where}: rules", check_files) for r in listed]
    grid = data.get("grid", {})
    if not isinstance(grid, dict):
        raise ConfigError(f"{where}: [grid] is a table of setting = [values]")
    choices = []
    for key, values in grid.items():
        if not isinstance(values, list) or not values or not all(_scalar(v) for v in values):
            raise ConfigError(f'{where}: [grid] "{key}" takes a non-empty list of values')
        _not_own(key, f'{where}: [grid] "{key}"')
        choices.append([(key, value) for value in values])
    for rule_file in rules:
        for combination in itertools.product(*choices):
            name = " ".join([rule_file.stem, *(f"{k}={v}" for k, v in combination)])
            variants.append(Variant(name, rule_file, _merged(shared, combination)))
    if not variants:
        raise ConfigError(f"{where}: no trials; give `rules = [...]` or [[variant]] tables")
    names = [v.name for v in variants]
    repeated = sorted({n for n in names if names.count(n) > 1})
    if repeated:
        raise ConfigError(f"{where}: two variants are named `{repeated[0]}`; name each apart")
    seeds = _list(data.get("seeds", [0]), f"{where}: seeds")
    if not seeds or not all(
        isinstance(s, int) and not isinstance(s, bool) and s >= 0 for s in seeds
    ):
        raise ConfigError(f"{where}: seeds takes a list of whole numbers ≥ 0, e.g. [0, 1, 2]")
    if len(set(seeds)) != len(seeds):
        raise ConfigError(f"{where}: seeds lists a seed twice; each trial needs its own")
    spec = SweepSpec(
        tuple(variants),
        tuple(seeds),
        _count(data.get("steps", 300_000), f"{where}: steps", 1),
        _count(data.get("eval_episodes", 200), f"{where}: eval_episodes", 0),
    )
    for variant in spec.variants:  # a bad setting stops the sweep before any trial runs
        try:
            load(None, dict(variant.settings), total_steps=spec.steps, seed=max(spec.seeds))
        except ConfigError as error:
            raise ConfigError(f"{where}: variant `{variant.name}`: {error}") from None
    return spec


def _listed_variant(entry, base: Path, shared, where: str, check_files: bool) -> Variant:
    if not isinstance(entry, dict) or "rule" not in entry:
        raise ConfigError(f'{where}: needs `rule = "FILE.pl"` (and may give `name`, `set`)')
    extra = sorted(set(entry) - {"name", "rule", "set"})
    if extra:
        raise ConfigError(f"{where}: unknown key `{extra[0]}`; a variant has name, rule, set")
    rule_file = _rule_path(entry["rule"], base, f"{where}: rule", check_files)
    own = _settings(entry.get("set", {}), f"{where}: set")
    settings = _merged(shared, own)
    default = " ".join([rule_file.stem, *(f"{k}={v}" for k, v in own)])
    name = entry.get("name", default)
    if not isinstance(name, str) or not name.strip():
        raise ConfigError(f"{where}: `name` takes a non-empty string")
    return Variant(name, rule_file, settings)


def _rule_path(value, base: Path, where: str, check_files: bool = True) -> Path:
    if not isinstance(value, str):
        raise ConfigError(f'{where}: a rule file is a string, e.g. "rules/meetingroom.pl"')
    path = (base / value).resolve()
    if check_files and not path.is_file():
        raise ConfigError(f"{where}: no rule file {path}")
    return path


def _settings(table, where: str) -> tuple[tuple[str, object], ...]:
    if not isinstance(table, dict):
        raise ConfigError(f'{where}: a table of settings, e.g. {{ "option.entropy" = 0.03 }}')
    flat: list[tuple[str, object]] = []
    for key, value in table.items():
        if isinstance(value, dict):  # `[set.option]` tables nest one level
            flat += [(f"{key}.{k}", v) for k, v in value.items()]
        else:
            flat.append((key, value))
    bad = [key for key, value in flat if not _scalar(value)]
    if bad:
        raise ConfigError(f"{where}: `{bad[0]}` takes a number, a string or true/false")
    for key, _ in flat:
        _not_own(key, f"{where}: `{key}`")
    return tuple(flat)


def _not_own(key: str, where: str) -> None:
    if key in OWN:
        raise ConfigError(f"{where}: the sweep sets `{key}` itself; write `{OWN[key]}`")


def _merged(shared, own) -> tuple[tuple[str, object], ...]:
    """Shared settings, then the variant's own: a key given again takes the later value."""
    merged = dict(shared)
    merged.update(own)
    return tuple(merged.items())


def _list(value, where: str) -> list:
    if not isinstance(value, list):
        raise ConfigError(f"{where}: expected a list")
    return value


def _count(value, where: str, least: int) -> int:
    if not isinstance(value, int) or isinstance(value, bool) or value < least:
        raise ConfigError(f"{where}: expected a whole number ≥ {least}")
    return value


def _scalar(value) -> bool:
    return isinstance(value, SCALAR)


def _key(key: str) -> str:
    return key if re.fullmatch(r"[A-Za-z0-9_-]+", key) else toml_value(key)
