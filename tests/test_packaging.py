"""One import namespace: compiler/, envs/ and cli/ install as nudge_dsl subpackages."""

from __future__ import annotations

import importlib
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent


@pytest.mark.parametrize(
    "package, folder",
    [
        ("nudge_dsl.compiler", "compiler"),
        ("nudge_dsl.envs", "envs"),
        ("nudge_dsl.cli", "cli"),
    ],
)
def test_subpackages_map_to_top_level_folders(package: str, folder: str) -> None:
    module = importlib.import_module(package)
    assert Path(module.__file__).resolve().parent.name == folder


def test_grammar_ships_as_package_data() -> None:
    from importlib import resources

    assert "clause:" in resources.files("nudge_dsl").joinpath("grammar.lark").read_text()


def test_meetingroom_is_registered_without_importing_torch() -> None:
    import subprocess
    import sys

    code = (
        "import sys; from nudge_dsl.environments import find_environment;"
        "info = find_environment('meetingroom').info;"
        "assert info.actions == ('north', 'east', 'south', 'west', 'next', 'prev');"
        "assert 'torch' not in sys.modules"
    )
    subprocess.run([sys.executable, "-c", code], check=True)


def test_every_package_folder_is_listed_for_installation() -> None:
    """A folder missing from `packages` works in an editable install and is absent otherwise."""
    import tomllib

    setup = tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["setuptools"]
    found = {
        ".".join((package, *init.parent.relative_to(ROOT / folder).parts))
        for package, folder in setup["package-dir"].items()
        for init in (ROOT / folder).rglob("__init__.py")
    }
    assert found == set(setup["packages"])
