"""The package as it installs: its packages, the shipped files inside it, a shipped scenario
by name, the examples command's copy, and no other package's private parts."""

from __future__ import annotations

import re
import tomllib
from pathlib import Path

import pytest

from brachi.assets import copy_examples, scenario_file, shipped_files, shipped_scenario
from brachi.config import load_scenario

ROOT = Path(__file__).resolve().parents[2]
PYPROJECT = tomllib.loads((ROOT / "pyproject.toml").read_text())


def test_every_package_folder_is_listed_and_the_shipped_files_are_mapped_into_it() -> None:
    setuptools = PYPROJECT["tool"]["setuptools"]
    folders = {".".join(p.parent.relative_to(ROOT).parts)
               for p in (ROOT / "brachi").rglob("__init__.py")}
    mapped = setuptools["package-dir"]
    assert mapped == {"brachi.assets.behaviours": "behaviours",
                      "brachi.assets.scenarios": "scenarios"}
    assert set(setuptools["packages"]) == folders | set(mapped)


def test_every_shipped_yaml_file_is_package_data() -> None:
    in_clone = sorted(p.relative_to(ROOT).as_posix() for kind in ("behaviours", "scenarios")
                      for p in (ROOT / kind).rglob("*.yaml"))
    assert [name for name, _ in shipped_files()] == in_clone
    globs = PYPROJECT["tool"]["setuptools"]["package-data"]["brachi.assets.scenarios"]
    assert {str(Path(name).parent.relative_to("scenarios")) for name in in_clone
            if name.startswith("scenarios/")} == {str(Path(g).parent) for g in globs}


def test_a_shipped_scenario_runs_by_name_and_a_path_stays_a_path(tmp_path: Path) -> None:
    assert shipped_scenario("overhand") == ROOT / "scenarios" / "overhand.yaml"
    scenario, tree = load_scenario("overhand")
    assert scenario.name == "overhand" and tree.name == "overhand"
    assert scenario_file("nothing-of-that-name") == "nothing-of-that-name"
    (tmp_path / "overhand").write_text("")  # a file of that name is the file
    assert scenario_file(tmp_path / "overhand") == str(tmp_path / "overhand")
    with pytest.raises(FileNotFoundError, match="the shipped ones: continuous, irregular"):
        shipped_scenario("nothing")


def test_the_examples_copy_runs_as_it_is_and_is_never_overwritten(tmp_path: Path) -> None:
    written = copy_examples(tmp_path / "mine")
    assert len(written) == len(shipped_files())
    scenario, _ = load_scenario(tmp_path / "mine" / "scenarios" / "sidehand.yaml")
    assert scenario.name == "sidehand"
    before = (tmp_path / "mine" / "behaviours" / "overhand.yaml").read_bytes()
    (tmp_path / "mine" / "behaviours" / "overhand.yaml").write_text("# mine\n")
    with pytest.raises(FileExistsError, match="overhand.yaml exists"):
        copy_examples(tmp_path / "mine")
    assert (tmp_path / "mine" / "behaviours" / "overhand.yaml").read_text() == "# mine\n"
    assert before != b"# mine\n"


@pytest.mark.parametrize("private", ["_sigtools", "_run_exitfuncs", "os._exit", "meta_path"])
def test_no_other_packages_private_parts(private: str) -> None:
    found = [str(p.relative_to(ROOT)) for p in (ROOT / "brachi").rglob("*.py")
             if private in p.read_text()]
    assert found == []


def test_the_readme_is_a_newcomers_page() -> None:
    readme = (ROOT / "README.md").read_text()
    assert len(readme.encode()) <= 12_000
    assert not re.search(r"\b(commit|at) [0-9a-f]{7,40}\b", readme)
    assert "pip install -e '.[test]' && python -m pytest" in readme  # what .ci/run runs
