"""The C back end: a linked program as portable C99 (`compile_program`), a harness that
replays recorded inputs (`harness`), and the native step function a Runtime runs with
`backend="c"` (`native`). docs/c-backend.md is its guide."""

from .program import CProgram, compile_program
from .types import Refused

__all__ = ["CProgram", "Refused", "compile_program"]
