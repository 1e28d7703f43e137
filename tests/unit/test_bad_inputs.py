"""A corpus of bad inputs: each is rejected with its exact ``file:line:col: path: message``,
through the library and through the command line (exit 2, no traceback); and mutated YAML and
``--set`` values never end in anything but a ConfigError.

The corpus lives in tests/data/bad/ (see its README): each file's ``# expect:`` lines are the
problems it must produce, its ``# set:`` lines the overrides it is loaded with.
"""

from __future__ import annotations

from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from brachi.config import ConfigError, load_behaviour, load_scenario, load_yaml
from brachi.config.sweep import load_sweep

ROOT = Path(__file__).resolve().parents[2]
BAD = Path(__file__).parents[1] / "data" / "bad"
CORPUS = sorted(BAD.glob("*.yaml"))
SHIPPED = [ROOT / "scenarios" / "overhand.yaml", ROOT / "behaviours" / "overhand.yaml"]
FUZZED = [*SHIPPED, ROOT / "scenarios" / "sweeps" / "overhand-robustness.yaml",
          *sorted((ROOT / "scenarios" / "ladders").glob("*.yaml"))[:1]]  # every kind of file



def header(path: Path, key: str) -> list[str]:
    """The values of the ``# key: value`` lines at the top of a corpus file."""
    lines = path.read_bytes().decode("utf-8", "replace").splitlines()
    return [line.split(": ", 1)[1] for line in lines if line.startswith(f"# {key}: ")]


def expected(path: Path) -> list[str]:
    """The problems a corpus file must produce, with their full file names."""
    out = []
    for line in header(path, "expect"):
        line = line.replace("{here}", str(BAD)).replace("{root}", str(ROOT))
        if line.startswith("@"):
            out.append(str(BAD / line[1:]))
        elif line.startswith("--set:"):
            out.append(line)
        else:
            out.append(f"{path}:{line}")
    return out


def load_any(path: Path, overrides: list[str] | None = None) -> None:
    """What ``brachi check`` does: a sweep (it has 'axes:'), a scenario ('behaviour:') or a
    behaviour file."""
    data = load_yaml(path).data
    if isinstance(data, dict) and "axes" in data:
        load_sweep(path)
    elif overrides or (isinstance(data, dict) and "behaviour" in data):
        load_scenario(path, overrides or ())
    else:
        load_behaviour(path)


def test_the_corpus_is_big_enough() -> None:
    assert len(CORPUS) >= 30
    assert all(header(p, "expect") for p in CORPUS), "every corpus file says what it expects"


@pytest.mark.parametrize("path", CORPUS, ids=lambda p: p.stem)
def test_library_reports_exact_problems(path: Path) -> None:
    with pytest.raises(ConfigError) as info:
        load_any(path, header(path, "set"))
    assert [str(p) for p in info.value.problems] == expected(path)


@pytest.mark.parametrize("path", CORPUS, ids=lambda p: p.stem)
def test_cli_reports_exact_problems_with_exit_2(invoke, path: Path) -> None:
    overrides = [arg for o in header(path, "set") for arg in ("--set", o)]
    # a bad override is reported alike by learn and trial; a bad file by check
    commands = [["learn", path, *overrides], ["trial", path, *overrides]] if overrides else [
        ["check", path]]
    for command in commands:
        result = invoke(*[str(a) for a in command])
        assert result.exit_code == 2, result.output
        assert result.stderr.splitlines() == expected(path)
        assert result.stdout == ""
        assert "Traceback" not in result.output


def test_oversized_document(invoke, tmp_path: Path) -> None:
    path = tmp_path / "big.yaml"
    path.write_text("name: big\ndescription: " + "x" * 1_000_000 + "\n")
    result = invoke(*["check", str(path)])
    assert result.exit_code == 2, result.output
    assert result.stderr == f"{path}:1:1: file is over 1 MB (1000024 bytes)\n"


def test_the_size_limit_answers_before_the_file_is_read_whole(tmp_path: Path,
                                                              monkeypatch) -> None:
    import builtins

    from brachi.config.yamldoc import MAX_BYTES

    path = tmp_path / "huge.yaml"
    with open(path, "wb") as handle:  # sparse: 50 MB of nothing, cheap to make
        handle.truncate(50 * MAX_BYTES)
    sizes: list[int] = []
    real_open = builtins.open

    class Watched:
        def __init__(self, handle) -> None:
            self.handle = handle

        def __enter__(self):
            return self

        def __exit__(self, *exc) -> None:
            self.handle.close()

        def __getattr__(self, name: str):
            return getattr(self.handle, name)

        def read(self, n: int = -1) -> bytes:
            sizes.append(n)
            return self.handle.read(n)

    def watched(*args, **kwargs):
        handle = real_open(*args, **kwargs)
        return Watched(handle) if str(args[0]) == str(path) else handle

    monkeypatch.setattr(builtins, "open", watched)
    with pytest.raises(ConfigError, match=r"huge.yaml:1:1: file is over 1 MB \(50000000 bytes"):
        load_yaml(path)
    assert sizes == [MAX_BYTES + 1]


def test_an_option_that_is_an_override_is_blamed_as_itself(invoke, tmp_path: Path) -> None:
    result = invoke("learn", SHIPPED[0], "--set", "seed=1", "--learner", "nope", "--out",
                    tmp_path / "run")
    assert result.exit_code == 2
    assert result.stderr.startswith("--learner:1:1: learning.learner: must be 'newton', ")
    result = invoke("learn", SHIPPED[0], "--set", "robot.mass_scale=1", "--set",
                    "ladder.spacing=wide", "--seed", "2", "--out", tmp_path / "run")
    assert result.stderr == "--set:2:16: ladder.spacing: must be a number, got 'wide'\n"
    assert not (tmp_path / "run").exists()


@pytest.mark.parametrize(("option", "key"), [("--seed", "seed"),
                                             ("--learner", "learning.learner"),
                                             ("--max-steps", "learning.max_steps")])
def test_an_option_and_a_set_of_the_same_value_are_refused(invoke, tmp_path: Path,
                                                           option: str, key: str) -> None:
    value = {"--seed": "2", "--learner": "cma", "--max-steps": "3"}[option]
    result = invoke("learn", SHIPPED[0], "--set", f"{key}=1", option, value, "--out",
                    tmp_path / "run")
    assert result.exit_code == 2, result.output
    assert result.stderr == (f"{option}:1:1: {key}: also given as --set '{key}=1': one of the "
                             "two would be ignored; give it once\n")
    assert not (tmp_path / "run").exists()


def test_trial_and_learn_report_bad_files_alike(invoke, tmp_path: Path) -> None:
    path = BAD / "bool_as_number.yaml"
    for command in ("learn", "trial", "model"):
        extra = ["--xml", str(tmp_path / "m.xml")] if command == "model" else []
        result = invoke(*[command, str(path), *extra])
        assert result.exit_code == 2, result.output
        assert result.stderr.splitlines() == expected(path)
    assert not (tmp_path / "m.xml").exists()


# --------------------------------------------------------------------------- fuzzing

TEXTS = {p: p.read_text() for p in FUZZED}
KEYS = ["name", "behaviour", "ladder", "spacing", "indices", "of", "learning", "coefficients",
        "joint_groups", "coordinators", "behaviours", "knots", "start", "end", "release",
        "group", "amplitude", "timing", "extends", "tracker", "markers", "t", "axes", "seeds",
        "scenario", "num", "bars", "y"]
JUNK = list(":-[]{},&*!|>'\"#%@`\t\n ?0123456789.eE+") + ["on", "yes", "~", "1e3", ".inf",
                                                        "<<", "!!python/name:os.system", "&a",
                                                        "*a", "\x00", "\u00e9", "\ufeff"]


@st.composite
def mutated(draw: st.DrawFn) -> tuple[Path, str]:
    """One of the shipped files, after a few random edits."""
    path = draw(st.sampled_from(FUZZED))
    text = TEXTS[path]
    for _ in range(draw(st.integers(1, 4))):
        kind = draw(st.sampled_from(["char", "delete_line", "rename_key", "duplicate_line"]))
        lines = text.split("\n")
        i = draw(st.integers(0, len(lines) - 1))
        if kind == "char":
            at = draw(st.integers(0, len(text)))
            junk = draw(st.sampled_from(JUNK))
            cut = draw(st.integers(0, 3))
            text = text[:at] + junk + text[at + cut:]
        elif kind == "delete_line":
            del lines[i]
            text = "\n".join(lines)
        elif kind == "duplicate_line":
            lines.insert(i, lines[i])
            text = "\n".join(lines)
        else:
            old, new = draw(st.sampled_from(KEYS)), draw(st.sampled_from(KEYS + ["x", "spacin"]))
            text = text.replace(f"{old}:", f"{new}:", draw(st.integers(1, 3)))
    return path, text


OVERRIDE_KEYS = ["ladder.spacing", "ladder.count", "ladder.target", "robot.mass_scale",
                 "robot.free_hand", "seed", "tracker.noise", "tracker.markers.0",
                 "indices.d_hand.of", "indices.theta_body.of.1", "learning.coefficients.0",
                 "learning.bounds.0", "learning.max_steps", "coefficients.t3", "trial.hold",
                 "behaviour", "ladder", "nowhere.x", "ladder.spacing.x", "indices.x_hand.axes"]
VALUES = st.one_of(
    st.sampled_from(["0.4", "1e3", "true", "on", "'0.4'", ".nan", "-1", "3", "[1]", "{a: 1}",
                     "", "~", "left", "hand_r", "cog", "&a x", "*a", "!!str 1", "0x10", "r3"]),
    st.text(max_size=8),
)


def _isolated(tmp_path: Path, path: Path, text: str) -> Path:
    """``text`` written beside a copy of the shipped behaviour file, so relative paths hold."""
    (tmp_path / "behaviours").mkdir(exist_ok=True)
    (tmp_path / "scenarios").mkdir(exist_ok=True)
    behaviour = tmp_path / "behaviours" / "overhand.yaml"
    behaviour.write_text(TEXTS[ROOT / "behaviours" / "overhand.yaml"])
    (tmp_path / "scenarios" / "overhand.yaml").write_text(TEXTS[SHIPPED[0]])  # a sweep's base
    out = tmp_path / path.relative_to(ROOT)
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_bytes(text.encode("utf-8", "surrogatepass"))
    return out


FUZZ = settings(max_examples=60, deadline=None, derandomize=True,
                suppress_health_check=[HealthCheck.function_scoped_fixture])


@pytest.mark.slow  # about 8 s of generated files
@FUZZ
@given(mutated())
def test_mutated_files_raise_only_config_errors(invoke,
                                                tmp_path: Path, case: tuple[Path, str]) -> None:
    from brachi.config.kinds import check_file

    path = _isolated(tmp_path, *case)
    try:
        check_file(path)
    except ConfigError as err:
        assert err.problems and all(str(p).startswith(str(tmp_path)) for p in err.problems)
    result = invoke(*["check", str(path)])
    assert result.exit_code in (0, 2), result.output
    assert "Traceback" not in result.output
    assert result.exception is None or isinstance(result.exception, SystemExit)


@FUZZ
@given(st.lists(st.tuples(st.sampled_from(OVERRIDE_KEYS), VALUES), min_size=1, max_size=3))
def test_random_overrides_raise_only_config_errors(pairs: list[tuple[str, str]]) -> None:
    try:
        load_scenario(SHIPPED[0], [f"{k}={v}" for k, v in pairs])
    except ConfigError as err:
        assert err.problems


@settings(max_examples=25, deadline=None, derandomize=True,
          suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(st.lists(st.tuples(st.sampled_from(OVERRIDE_KEYS), VALUES), min_size=1, max_size=2))
def test_random_overrides_through_the_cli(invoke,
                                          tmp_path: Path, pairs: list[tuple[str, str]]) -> None:
    """``brachi model`` loads like learn and trial, and stops soon after: exit 0 (a good
    override, the model written) or 2 (a bad one, nothing written), never a traceback."""
    out = tmp_path / "m.xml"
    out.unlink(missing_ok=True)
    args = [arg for k, v in pairs for arg in ("--set", f"{k}={v}")]
    result = invoke(*["model", str(SHIPPED[0]), "--xml", str(out), *args])
    assert result.exit_code in (0, 2), result.output
    assert "Traceback" not in result.output
    assert result.exception is None or isinstance(result.exception, SystemExit)
    assert out.exists() == (result.exit_code == 0)
    if result.exit_code == 2:
        assert result.stderr.startswith(("--set:", str(SHIPPED[0]))), result.stderr
