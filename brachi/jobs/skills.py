"""Skills in a learn job: the skills of other runs it starts from (`--skills RUN_DIR`), the
first move's prediction, and the skills.json each run leaves."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

from brachi.config import BehaviourTree, Scenario
from brachi.learning.move_trials import move_scenario
from brachi.learning.session import first_situation
from brachi.learning.skills import (
    Prediction,
    SkillBook,
    skill_from_record,
    skill_record,
    skills_of,
    within_bounds,
)
from brachi.runs import RunFolder

__all__ = ["first_prediction", "kinds", "read_skill_book", "write_skills"]


def kinds(scenario: Scenario) -> tuple[tuple[list[str], list[str]], tuple[list[str], list[str]]]:
    """(coefficients learned, indices) of the scenario's first move and of its later ones."""
    later = move_scenario(scenario)
    return ((list(scenario.learning.coefficients), list(scenario.indices)),
            (list(later.learning.coefficients), list(later.indices)))


def read_skill_book(folders: Sequence[Path], seed: int = 0) -> SkillBook:
    """The skills of these run folders' skills.json files (each checked: a ConfigError at
    the place of what is wrong, before any work)."""
    skills = [skill_from_record(record, str(Path(folder).resolve())) for folder in folders
              for record in RunFolder(folder).read_skills()["skills"]]
    return SkillBook(skills, seed)


def first_prediction(book: SkillBook, scenario: Scenario,
                     tree: BehaviourTree) -> Prediction | None:
    """The skills' prediction for the scenario's first move (from rest), its coefficients
    kept inside the learning's bounds; None without a skill of its kind or when it is
    flagged (too far from every skill to take)."""
    (names, indices), _ = kinds(scenario)
    prediction = book.predict("first", names, indices, first_situation(scenario))
    if prediction is None or prediction.flagged:
        return None
    return within_bounds(prediction, scenario, tree)


def write_skills(run_dir: Path, scenario: Scenario) -> int:
    """skills.json of a run folder, from its result.json: the skill of every move it
    learned; how many."""
    folder = RunFolder(run_dir)
    result = folder.read_result()
    first, later = kinds(scenario)
    skills = skills_of(result, first, later if scenario.continuous.moves > 1 else None)
    folder.write_skills({"fingerprint": result["fingerprint"],
                         "skills": [skill_record(s) for s in skills]})
    return len(skills)
