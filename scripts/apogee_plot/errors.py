"""The one error a user's input gives: a file that cannot be read or drawn (exit 2, file named)."""


class InputError(Exception):
    """A file (or option) scripts/plot cannot draw; the message names it and says why."""
