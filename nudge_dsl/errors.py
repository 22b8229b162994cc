"""The base of every error a user can fix: its message names the object at fault and the fix."""


class UserError(Exception):
    """Bad input (a file, a setting, a run directory): the CLI prints it as one line."""
