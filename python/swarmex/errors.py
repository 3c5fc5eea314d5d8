"""The exceptions swarmex raises. Every one is a :class:`SwarmexError`; each also is the built-in
exception a Python user expects, so ``except ValueError`` catches a bad option value."""


class SwarmexError(Exception):
    """The base of every error swarmex raises. The message is the command line's, naming the key,
    value, file or line and what was expected."""


class SwarmexValueError(SwarmexError, ValueError):
    """A bad option, value, map or experiment."""


class SwarmexFileNotFoundError(SwarmexError, FileNotFoundError):
    """A map or experiment file that does not exist."""
