"""Package exports imported on first use, so that importing a package does not import every
dependency of every module in it (``axislab contour`` never loads python-control or scipy.signal)."""

import importlib


def lazy_exports(package, exports):
    """``(__getattr__, __dir__)`` for a package whose names ``exports`` maps to their modules.

    Examples
    --------
    >>> getattr_, dir_ = lazy_exports("axislab", {"InputError": "axislab.exceptions"})
    >>> getattr_("InputError").__name__
    'InputError'
    """
    def __getattr__(name):
        module = exports.get(name)
        if module is None:
            raise AttributeError(f"module {package!r} has no attribute {name!r}")
        return getattr(importlib.import_module(module), name)

    def __dir__():
        return sorted(set(exports) | set(importlib.import_module(package).__dict__))

    return __getattr__, __dir__
