"""Long work stopped by the user: Ctrl-C, or SIGTERM (which the CLI turns into ``SystemExit(143)``),
caught so that what finished is kept and reported; the exit code a shell would report is kept."""


class Interruption:
    """A context that ends its block on Ctrl-C or SIGTERM and keeps the exit code in ``code`` (0 if not
    interrupted, 130 for Ctrl-C: 128 + SIGINT, 143 for SIGTERM); any other exception passes.

    Examples
    --------
    >>> with Interruption() as stop:
    ...     raise KeyboardInterrupt
    >>> stop.code
    130
    """

    def __init__(self):
        self.code = 0

    def __enter__(self):
        return self

    def __exit__(self, kind, error, traceback):
        if kind is not None and issubclass(kind, KeyboardInterrupt):
            self.code = 130
            return True
        if kind is not None and issubclass(kind, SystemExit) and isinstance(error.code, int) and error.code >= 128:
            self.code = error.code
            return True
        return False
