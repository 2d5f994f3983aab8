"""Errors of the bag layer; every message names the bag or topic at fault."""


class BagError(Exception):
    """A bag cannot be read or written as asked."""


class UnknownMessageTypeError(BagError):
    """A message type is not installed in this Python environment."""
