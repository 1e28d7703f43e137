"""report.html (self-contained: figures embedded as base64 PNG) and report.md (figures as
files under figures/) of a run folder, built from its saved results alone."""

from __future__ import annotations

import base64
import html
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from brachi.learning.verdicts import move_outcome
from brachi.report.drawing import draw_pngs
from brachi.report.figures import FIGURES, FigureSpec
from brachi.report.move_figures import pace_totals
from brachi.report.run import Run, read_run
from brachi.runs import RunFolder
from brachi.runs.records import trials_run


@dataclass
class BuiltFigure:
    name: str
    title: str
    caption: str
    file: str  # relative to the run folder
    png: bytes = field(repr=False)


@dataclass
class Report:
    """What `build_report` wrote: the two pages, the figures, and the figures it skipped
    (name -> why, with what to install or run to get them)."""

    html: Path
    markdown: Path
    figures: list[BuiltFigure]
    skipped: dict[str, str]


def build_report(folder: Path, workers: int | None = None,
                 drawn: dict[str, bytes] | None = None) -> Report:
    """Draw every figure the run folder has the data for, and write report.html and
    report.md beside result.json. Raises ReportError when `folder` is not a run folder.
    workers: figures drawn at once (default: the cores; the figures do not depend on it).
    drawn: figures already drawn from this folder's files (name -> PNG), not drawn again."""
    drawn = drawn or {}
    run = read_run(folder)
    files = RunFolder(folder)
    wanted: list[FigureSpec] = []
    skipped: dict[str, str] = {}
    for spec in FIGURES:
        if not spec.applies(run):  # e.g. the moves figure of a run of one move
            files.remove_figure(spec.name)
            continue
        reason = run.missing.get(spec.needs)
        if reason is not None:
            skipped[spec.name] = reason
            files.remove_figure(spec.name)  # a stale figure would contradict the page
            continue
        wanted.append(spec)
    todo = [spec for spec in wanted if spec.name not in drawn]
    pngs = {**drawn, **dict(zip([s.name for s in todo], draw_pngs(run, todo, workers),
                                strict=True))}
    built: list[BuiltFigure] = []
    for spec in wanted:
        png = pngs[spec.name]
        file = files.write_figure(spec.name, png)
        caption = " ".join((spec.draw.__doc__ or spec.title).split())
        built.append(BuiltFigure(spec.name, spec.title, caption, file, png))
    page = _Page(run, built, skipped)
    html_file, md_file = files.write_report(page.html(), page.markdown())
    return Report(html_file, md_file, built, skipped)


def _num(value: Any, fmt: str = "+.3f") -> str:
    if value is None or (isinstance(value, float) and not math.isfinite(value)):
        return "-"
    return format(value, fmt)


class _Page:
    """The report's content once, written out as HTML or Markdown."""

    def __init__(self, run: Run, figures: list[BuiltFigure], skipped: dict[str, str]) -> None:
        self.run, self.figures, self.skipped = run, figures, skipped
        self.titles = {spec.name: spec.title for spec in FIGURES}

    # -- content ---------------------------------------------------------------------------
    def title(self) -> str:
        return f"brachi report: {self.run.result.get('scenario', self.run.scenario['name'])}"

    def summary(self) -> list[tuple[str, str]]:
        r = self.run.result
        b2b = r.get("bar_to_bar")
        rows = [
            ("outcome", ("success: " if r["success"] else "no success: ") + r.get("message", "")),
            ("learning steps", str(r["steps"])),
            ("trials", str(r["n_trials"])),
            ("bar to bar", "-" if b2b is None else f"{b2b:.3f} s"),
            ("wall time of learning", f"{r.get('wall_time', float('nan')):.1f} s"),
            ("learned coefficients", ", ".join(f"{k} = {v:.4f}"
                                               for k, v in r["coefficients"].items())),
        ]
        rows += [("note", note) for note in r.get("notes", [])]
        return rows

    def meta(self) -> list[tuple[str, str]]:
        meta = self.run.result.get("meta")
        if not meta:
            return [("metadata", "result.json has no meta (not written by `brachi learn`)")]
        labels = {"brachi": "brachi version", "git_revision": "git revision",
                  "git_dirty": "uncommitted changes", "mujoco": "MuJoCo", "dm_control":
                  "dm_control", "numpy": "numpy", "python": "Python", "seed": "seed",
                  "config_sha256": "config sha256", "created": "created (UTC)"}
        rows = [(labels.get(k, k), "unknown" if v is None else str(v)) for k, v in meta.items()
                if k != "config_file"]
        if "config_file" in meta:
            rows.append(("resolved config", f"{meta['config_file']} in the run folder"))
        return rows

    def reproduction(self) -> list[str]:
        lines = []
        for trial in self.run.trials.values():
            what = (f"The {trial.label} trial (trial {trial.index}, step {trial.step}) was run "
                    "again from its recorded coefficients and seed for these figures: ")
            if trial.exact:
                lines.append(what + "its performance, catch and hold equal the recorded "
                             "trial's exactly.")
            else:
                diffs = "; ".join(f"{k}: recorded {a}, re-run {b}"
                                  for k, (a, b) in trial.differences.items())
                lines.append(what + f"WARNING, it differs from the recorded trial: {diffs}.")
        return lines

    def steps_table(self) -> tuple[list[str], list[list[str]]]:
        names = list(self.run.scenario["indices"])
        head = ["step", "trial", "caught", "held", *(f"{n}: p (e)" for n in names)]
        rows = []
        for t in self.run.current:
            cells = [f"{_num(t['performance'][n])} ({_num(t['error'][n])})"
                     + ("" if t["within_tolerance"][n] else " ✗") for n in names]
            rows.append([str(t["step"]), str(t["index"]), "yes" if t["caught"] else "no",
                         "yes" if t["held"] else "no", *cells])
        return head, rows

    def moves_table(self) -> tuple[list[str], list[list[str]]]:
        head = ["move", "bars", "hand", "gap (m)", "rise (m)", "outcome", "trials", "steps",
                "started from", "rails", "bar to bar (s)", "catch to catch (s)",
                "speed (m/s)", "positive work (J)", "cost of transport (J/(kg m))"]
        rows = [[str(m["move"]), f"{m['from_bar']} -> {m['to_bar']}", m["free_hand"],
                 f"{m['gap']:.3f}", f"{m['rise']:+.3f}", move_outcome(m),
                 str(trials_run(m)), str(m["steps"]),
                 f"move {m['start_from']} ({m['start_why']})", str(m["rail_events"]),
                 _num(m["bar_to_bar"], ".3f"), _num(m.get("catch_to_catch"), ".3f"),
                 _num(m.get("speed"), ".3f"), _num(m.get("positive_work"), ".1f"),
                 _num(m.get("cost_of_transport"), ".2f")]
                for m in self.run.result.get("moves", [])]
        return head, rows

    def pace_rows(self) -> list[tuple[str, str]]:
        """The later moves' pace and energy in total (`pace_totals`)."""
        t = pace_totals(self.run.result.get("moves") or [])
        if t is None:
            return []
        return [("later moves", f"{t['moves']}, {t['distance']:.2f} m in {t['time']:.2f} s "
                 "(catch to catch, summed)"),
                ("catch to catch", f"median {t['median']:.3f} s, {t['min']:.3f}-"
                 f"{t['max']:.3f} s"),
                ("speed along the ladder", f"{t['speed']:.3f} m/s"),
                ("servos' positive work", f"{t['positive_work']:.1f} J"),
                ("cost of transport", f"{t['cost_of_transport']:.2f} J/(kg m)")]

    def indices_table(self) -> tuple[list[str], list[list[str]]]:
        head = ["index", "kind", "of", "target p*", "tolerance"]
        rows = [[n, s["kind"], str(s["of"]), _num(s["target"]), _num(s["tolerance"], ".3f")]
                for n, s in self.run.scenario["indices"].items()]
        return head, rows

    # -- html ------------------------------------------------------------------------------
    def html(self) -> str:
        e = html.escape
        parts = [
            "<!DOCTYPE html>", '<html lang="en"><head><meta charset="utf-8">',
            f"<title>{e(self.title())}</title>", f"<style>{_CSS}</style></head><body>",
            f"<h1>{e(self.title())}</h1>",
            _html_pairs(self.summary()),
            "<h2>Run</h2>", _html_pairs(self.meta()),
        ]
        for line in self.reproduction():
            parts.append(f"<p>{e(line)}</p>")
        parts += ["<h2>Learning steps</h2>",
                  "<p>p: performance index (m or rad) of the step's first trial; e = p* - p; "
                  "✗: outside its tolerance.</p>",
                  _html_table(*self.steps_table()), _html_table(*self.indices_table())]
        if self.run.result.get("moves"):
            parts += ["<h2>Later moves</h2>", f"<p>{e(MOVES_TEXT)}</p>",
                      _html_table(*self.moves_table())]
            if self.pace_rows():
                parts += [f"<p>{e(PACE_TEXT)}</p>", _html_pairs(self.pace_rows())]
        if self.skipped:
            parts.append('<h2>Skipped figures</h2><ul class="skipped">')
            parts += [f"<li><b>{e(self.titles[n])}</b> ({e(n)}.png): {e(why)}</li>"
                      for n, why in self.skipped.items()]
            parts.append("</ul>")
        parts.append("<h2>Figures</h2>")
        for fig in self.figures:
            data = base64.b64encode(fig.png).decode("ascii")
            parts.append(f'<figure id="{e(fig.name)}"><img alt="{e(fig.title)}" '
                         f'src="data:image/png;base64,{data}"><figcaption><b>{e(fig.title)}'
                         f"</b>. {e(fig.caption)}</figcaption></figure>")
        parts.append("</body></html>")
        return "\n".join(parts) + "\n"

    # -- markdown --------------------------------------------------------------------------
    def markdown(self) -> str:
        lines = [f"# {self.title()}", "", *_md_table(["", ""], self.summary()), "",
                 "## Run", "", *_md_table(["", ""], self.meta()), ""]
        for line in self.reproduction():
            lines += [line, ""]
        lines += ["## Learning steps", "",
                  "p: performance index (m or rad) of the step's first trial; e = p* - p; "
                  "✗: outside its tolerance.", "", *_md_table(*self.steps_table()), "",
                  *_md_table(*self.indices_table()), ""]
        if self.run.result.get("moves"):
            lines += ["## Later moves", "", MOVES_TEXT, "", *_md_table(*self.moves_table()), ""]
            if self.pace_rows():
                lines += [PACE_TEXT, "", *_md_table(["", ""], self.pace_rows()), ""]
        if self.skipped:
            lines += ["## Skipped figures", ""]
            lines += [f"- **{self.titles[n]}** ({n}.png): {why}" for n, why in
                      self.skipped.items()]
            lines.append("")
        lines += ["## Figures", ""]
        for fig in self.figures:
            lines += [f"### {fig.title}", "", f"![{fig.title}]({fig.file})", "", fig.caption, ""]
        return "\n".join(lines)


MOVES_TEXT = ("Each later move's trials start from the state the move before left the robot "
              "in (continuous.gait hang: the rear hand just let go; swing: at the sensed "
              "catch); its learning ends at its success rule, a held "
              "catch (continuous.success). A move is learned when that catch has every index "
              "within its tolerance; 'caught and held' names the indices it had outside. Its "
              "notes are in result.json's moves.")

PACE_TEXT = ("Pace and energy of the later moves' catches (the learned or held trial of "
             "each): catch to catch, from the move before's sensed catch to its own; the "
             "servos' positive mechanical work over that time; cost of transport, that work "
             "per kg of robot per m along the ladder. `brachi replay` gives them with move 0 "
             "and in total from rest (replay.json's `pace`).")

_CSS = ("body{font-family:system-ui,sans-serif;max-width:1100px;margin:2em auto;padding:0 1em;"
        "color:#222}table{border-collapse:collapse;margin:1em 0;font-size:0.9em}"
        "td,th{border:1px solid #ccc;padding:3px 8px;text-align:left}th{background:#f3f3f3}"
        "figure{margin:2em 0}img{max-width:100%}figcaption{font-size:0.9em;color:#444}"
        ".skipped li{color:#a33}")


def _html_pairs(rows: list[tuple[str, str]]) -> str:
    e = html.escape
    return "<table>" + "".join(f"<tr><th>{e(k)}</th><td>{e(v)}</td></tr>" for k, v in rows) \
        + "</table>"


def _html_table(head: list[str], rows: list[list[str]]) -> str:
    e = html.escape
    return ("<table><tr>" + "".join(f"<th>{e(h)}</th>" for h in head) + "</tr>"
            + "".join("<tr>" + "".join(f"<td>{e(c)}</td>" for c in row) + "</tr>"
                      for row in rows) + "</table>")


def _md_cell(text: str) -> str:
    return text.replace("|", "\\|").replace("\n", " ")


def _md_table(head: list[str], rows: list) -> list[str]:
    out = ["| " + " | ".join(_md_cell(h) for h in head) + " |",
           "|" + "---|" * len(head)]
    out += ["| " + " | ".join(_md_cell(str(c)) for c in row) + " |" for row in rows]
    return out
