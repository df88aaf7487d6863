"""Exceptions of axislab.

Every exception subclasses :class:`AxislabError` and the builtin it refines, so that
``except ValueError`` keeps working for bad input.
"""


class AxislabError(Exception):
    """Base class of every error axislab raises on purpose."""


class InputError(AxislabError, ValueError):
    """A value outside its domain, named with its key, its value and what was expected.

    Parameters
    ----------
    key : str
        The quantity or scenario key, e.g. ``axis[1].inertia``.
    value : object
        The offending value.
    expected : str
        What would have been accepted.
    """

    def __init__(self, key, value, expected, *, message=None):
        self.key, self.value, self.expected = key, value, expected
        super().__init__(message or f"{key} = {value!r}: expected {expected}")

    @classmethod
    def from_core(cls, error):
        """The compiled core's error as an InputError.

        The core raises :class:`axislab._core.CoreInputError`, already an InputError with ``key``,
        ``value`` and ``expected``: it is returned unchanged. Any other ``ValueError`` whose text reads
        ``name = value: expected ...`` is parsed into an InputError of this class.

        Examples
        --------
        >>> InputError.from_core(ValueError("period = 0: expected a finite number > 0")).key
        'period'
        >>> e = InputError("samples", 0, "at least 1")
        >>> InputError.from_core(e) is e
        True
        """
        if isinstance(error, InputError):
            return error
        key, _, rest = str(error).partition(" = ")
        value, _, expected = rest.partition(": expected ")
        return cls(key, value, expected, message=str(error))


class ScenarioError(InputError):
    """An error in a scenario file; ``key`` is the dotted path of the key in the file."""
