"""The random ladders' side of `brachi envelope`: a ladder that stops on an error is a row of
the study, not the study's end; the summary counts the moves by their place along the ladder."""

import json

from brachi.jobs import envelope as job
from brachi.jobs.errors import JobError
from brachi.studies.envelope import EnvelopeSpec, ladders_summary


def test_a_ladder_stopped_by_an_error_is_a_row_and_runs_again_on_resume(tmp_path,
                                                                          monkeypatch):
    calls = []

    def refuse(spec, seed, file, run_dir):
        calls.append(seed)
        raise JobError(f"{file}:1:1: ladder: refused for this test")

    monkeypatch.setattr(job, "_learn_ladder", refuse)
    spec = EnvelopeSpec(scenario="random_ladders", gaps=(), rises=(), ladders=2, bars=3)
    out = tmp_path / "study"
    done = job.envelope_job(spec, out, workers=1)
    assert calls == [0, 1]  # the first error did not end the study
    assert [r["error"].endswith("refused for this test") for r in done.ladders] == [True, True]
    assert not any(r["learned"] or r["crossed"] for r in done.ladders)
    assert done.doc["ladders"]["summary"]["errors"] == 2
    assert (out / "envelope.png").is_file()
    rows = [json.loads(line) for line in (out / "envelope.jsonl").read_text().splitlines()]
    assert len(rows) == 2 and all("error" in r for r in rows)

    job.envelope_job(spec, out, workers=1, resume=True)
    assert calls == [0, 1, 0, 1]  # an error row is not a finished ladder


def test_the_ladders_summary_counts_moves_by_their_place_along_the_ladder():
    def move(k, learned, trials):
        return {"move": k, "gap": 0.4, "rise": 0.0, "learned": learned, "trials": trials,
                "rails": 0}

    rows = [{"ladder": 0, "learned": False, "crossed": False,
             "moves": [move(0, True, 9), move(1, True, 10), move(2, False, 67)]},
            {"ladder": 1, "learned": True, "crossed": True,
             "moves": [move(0, True, 7), move(1, True, 30), move(2, True, 45)]}]
    by = ladders_summary(rows)["by_move"]
    assert [(m["move"], m["moves"], m["learned"]) for m in by] == [(0, 2, 2), (1, 2, 2),
                                                                   (2, 2, 1)]
    assert by[1]["trials"]["median"] == 20 and by[2]["trials"]["worst"] == 45
