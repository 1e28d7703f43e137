"""What counts as learned: a later move's record in a word, and why a held catch is not."""

from __future__ import annotations

from typing import Any

__all__ = ["move_outcome", "move_verdict", "outside_note"]


def move_verdict(move: dict[str, Any]) -> str:
    """A later move's record (result.json's ``moves``) in a word: "learned" only for a held
    catch with every index within its tolerance, "caught and held" for one outside it (or a
    record written before moves kept `within_tolerance`)."""
    if not move["success"]:
        return "not learned"
    return "learned" if move.get("within_tolerance") else "caught and held"


def outside_note(move: dict[str, Any]) -> str:
    """Why a held catch is not learned: the indices outside tolerance ("" when none)."""
    if not (move["success"] and move.get("outside_tolerance")):
        return ""
    return (f"not learned: {', '.join(move['outside_tolerance'])} outside tolerance at the "
            f"catch (cost {move['catch_cost']:.2f})")


def move_outcome(move: dict[str, Any]) -> str:
    """`move_verdict`, and `outside_note` when there is one."""
    note = outside_note(move)
    return f"{move_verdict(move)}, {note}" if note else move_verdict(move)

