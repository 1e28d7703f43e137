"""The error a job raises for settings that do not go together."""

from brachi.runs import RunFolderError

__all__ = ["JobError"]


class JobError(RunFolderError):
    """A job cannot start as asked (settings that do not go together); the message says why."""
