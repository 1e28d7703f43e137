"""The run folder: every file name, the records (the one list of each file's fields), and
the one module that reads and writes it (`brachi.runs.folder`)."""

from brachi.runs.atomic import write_atomic, write_json
from brachi.runs.folder import (
    RunFolder,
    RunFolderError,
    RunSettings,
    config_doc,
    fresh_folder,
    open_source,
)
from brachi.runs.replay import ReplayFolder
from brachi.runs.resume import Resumed, clear_leftovers, resume_run
from brachi.runs.trials import TrialLog

__all__ = ["ReplayFolder", "Resumed", "RunFolder", "RunFolderError", "RunSettings", "TrialLog",
           "clear_leftovers", "config_doc", "fresh_folder", "open_source", "resume_run",
           "write_atomic", "write_json"]
