"""The exceptions softplan raises for bad input (docs/python.md, "Errors, pickling and threads").

They are defined in Python, not in the extension module, so that they behave as Python's own:
an OSError subclass has errno, strerror and filename, and every one of them survives pickling
(multiprocessing sends a worker's exception back to its parent), diagnostics included.
"""
import errno as _errno
import os as _os
from typing import Any, Iterable, Optional, Tuple


class SceneError(ValueError):
    """A scene (or an override) is invalid. A ValueError; .diagnostics lists the located
    messages ("file:line:col: error: key: message"), str() joins them with newlines."""

    def __init__(self, message: str, diagnostics: Iterable[str] = ()) -> None:
        super().__init__(message)
        self.diagnostics = list(diagnostics)

    def __str__(self) -> str:
        return str(self.args[0]) if self.args else ""

    def __reduce__(self) -> Tuple[Any, ...]:
        return (type(self), (str(self), self.diagnostics))


class _SceneFileError(SceneError):
    """A SceneError about one file (the scene's or a mesh's): .filename, .errno, .strerror."""

    _code = 0

    def __init__(self, message: str, diagnostics: Iterable[str] = (),
                 filename: Optional[str] = None) -> None:
        SceneError.__init__(self, message, diagnostics)
        self.errno = self._code
        self.strerror = _os.strerror(self._code)
        self.filename = filename

    def __reduce__(self) -> Tuple[Any, ...]:
        return (type(self), (str(self), self.diagnostics, self.filename))


class SceneFileNotFoundError(_SceneFileError, FileNotFoundError):
    """The scene file, or a mesh file it names, does not exist: both a SceneError (so a
    ValueError, with .diagnostics) and a FileNotFoundError (.filename is the missing path,
    .errno is ENOENT)."""

    _code = _errno.ENOENT


class SceneIsADirectoryError(_SceneFileError, IsADirectoryError):
    """A folder where the scene or a mesh file was expected: a SceneError and an
    IsADirectoryError (.filename is the folder, .errno is EISDIR)."""

    _code = _errno.EISDIR
