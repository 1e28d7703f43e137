"""The names of a run folder's files and folders (see `brachi.runs.folder`)."""

SETTINGS = "config.json"  # how the run was started: scenario file, overrides, learner, budget
RESOLVED = "resolved_config.json"  # the scenario and behaviour tree as the run used them
TRIALS = "trials.jsonl"
MOVES = "moves.jsonl"  # the later moves' trials, a line each as it ends
RESULT = "result.json"
LEARNED = "learned.yaml"
SKILLS = "skills.json"  # the skills the run's learned moves give
STATES = "states"
STATES_FILE = "states.json"
FIGURE_DIR = "figures"
HTML_FILE, MD_FILE = "report.html", "report.md"
REPLAY_DIR, REPLAY_FILE = "replay", "replay.json"
REPLAY_GIF, REPLAY_MP4 = "replay.gif", "replay.mp4"
STROBE_PNG, STROBE_TIMES = "strobe.png", "strobe_times.txt"
