"""Errors raised by taskhier, each naming the module or instance path at fault."""


class HierarchyError(ValueError):
    """A hierarchy definition is inconsistent; raised when the hierarchy is built."""


class ExecutionError(RuntimeError):
    """Something went wrong while ticking an engine; the message names the instance path."""
