"""Errors reported to users as one clear line (the CLI exits 2, nodes log and keep running).

Every message names the offending value and where it came from.
"""


class TreadgaitError(Exception):
    """Base of the errors a user can cause and fix."""


class InputError(TreadgaitError, ValueError):
    """A bad value: an argument, a setting, a schedule field, a bound."""


class ResourceError(TreadgaitError):
    """The machine ran out of something the work needs (disk space, a size quota); what was
    done before is kept. Not bad input: the same request may succeed with more room."""


class ModelError(TreadgaitError):
    """A model file that is missing, malformed, or uses an element we do not support."""
