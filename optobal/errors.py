"""One exception root for optobal; narrow errors say what was expected."""


class OptobalError(Exception):
    """Base class of every error optobal raises on purpose."""


class ConfigError(OptobalError, ValueError):
    """A parameter is out of its allowed range; the message names it and the range."""


class RecordingFailed(OptobalError):
    """A recording cannot be written or read; the message names the file (and line)."""


class SceneError(OptobalError):
    """A scene or robot file is missing, unreadable or does not compile."""


class RenderBackendError(OptobalError, RuntimeError):
    """No headless OpenGL backend works; the message says what to install."""


def invalid(name: str, value: object, allowed: str) -> ConfigError:
    """The error for parameter `name` set to `value`; `allowed` says what is allowed."""
    return ConfigError(f"{name}={value!r}: {allowed}")
