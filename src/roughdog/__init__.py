"""roughdog: the Stanford LittleDog rough-terrain locomotion system on a MuJoCo LittleDog."""

__version__ = "0.1.0"


class RoughdogError(ValueError):
    """Bad input to the library: the message names what is wrong, in one line."""
