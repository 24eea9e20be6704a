"""The GRL Jupyter kernel: cells are evaluated as the REPL evaluates its inputs.

A cell's forms are one transaction (all of them or none); lines that start with `,`
are meta-commands, run in order with the forms around them. The control loop keeps
running in the background between cells. A mistake in a program is an `error` reply
with its located one-sentence message and the excerpt, never a Python traceback;
Ctrl-C (an interrupt) undoes the evaluation it stops and leaves the kernel running.
The kernelspec `grl-c` (`grl kernel install --backend c`) runs the session on the C back
end; without a C compiler it runs on Python and its first cell says why.
"""

from __future__ import annotations

import os
import warnings

from ipykernel.kernelbase import Kernel

from grl import FallbackWarning, GrlError
from grl.interactive import Quit, run_command
from grl.kernel import inspection
from grl.kernel.frontend import CellFrontend, Outcome, cell_session, split_cell
from grl.kernel.install import BACKEND

VERSION = "0.1.0"


class GrlKernel(Kernel):
    implementation = "grl"
    implementation_version = VERSION
    language = "grl"
    language_version = VERSION
    language_info = {
        "name": "grl",
        "mimetype": "text/x-scheme",
        "file_extension": ".grl",
        "codemirror_mode": "scheme",
        "pygments_lexer": "scheme",
    }
    banner = "GRL, the Generic Robot Language (,help lists the meta-commands)"

    def __init__(self, **kwargs) -> None:
        super().__init__(**kwargs)
        self.frontend = CellFrontend(write=self._say, write_error=self._warn, display=self._show)
        backend = "c" if os.environ.get(BACKEND) == "c" else "python"
        self._untold = ""  # why the C kernel runs on Python: said by the first cell
        try:
            self.grl = cell_session(self.frontend, backend=backend)
        except GrlError as e:  # no C compiler: a kernel that starts, on Python
            self._untold = f"{e.sentence()}: this kernel runs on the Python back end"
            self.grl = cell_session(self.frontend)
        if self.grl.backend == "c":
            self.banner = self.banner + " on the C back end"
            self._tell_fallbacks()

    def _tell_fallbacks(self) -> None:
        """A program the C back end refuses (it runs on Python) is said in the output of
        the cell that made it so, once, as a line of stderr: the kernel's process is its
        own, so its warnings are shown this way (the logger's go to the kernel's log)."""
        shown = warnings.showwarning

        def show(message, category, filename, lineno, file=None, line=None) -> None:
            if issubclass(category, FallbackWarning):
                self._warn(str(message))
            else:
                shown(message, category, filename, lineno, file, line)

        warnings.showwarning = show
        warnings.simplefilter("always", FallbackWarning)  # the back end says it once

    # --- output ----------------------------------------------------------------------

    def _stream(self, name: str, text: str) -> None:
        self.send_response(self.iopub_socket, "stream", {"name": name, "text": text + "\n"})

    def _say(self, text: str) -> None:
        self._stream("stdout", text)

    def _warn(self, text: str) -> None:
        self._stream("stderr", text)

    def _show(self, data: dict) -> None:
        self.send_response(self.iopub_socket, "display_data", {"data": data, "metadata": {}})

    # --- the messages ----------------------------------------------------------------

    async def do_execute(
        self,
        code: str,
        silent: bool,
        store_history: bool = True,
        user_expressions: dict | None = None,
        allow_stdin: bool = False,
        **kwargs,
    ) -> dict:
        s = self.grl
        outcome = self.frontend.begin_cell()
        payload: list[dict] = []
        if self._untold:
            self._warn(self._untold)
            self._untold = ""
        try:
            for part in split_cell(code):
                if part.command:
                    run_command(s, part.text[1:])
                else:  # blank lines first, so a location is the cell's own line
                    s.evaluate("\n" * part.first_line + part.text)
                if outcome.errors:
                    break
        except KeyboardInterrupt:
            outcome.errors.append(GrlError("interrupted: the cell's evaluation was undone"))
        except Quit:
            payload.append({"source": "ask_exit", "keepkernel": False})
        except Exception as e:  # a bug of grl's must not end the kernel
            outcome.errors.append(
                GrlError(f"internal error in grl, please report: {type(e).__name__}: {e}")
            )
        finally:
            self.frontend.end_cell()
        return self._reply(outcome, payload, silent)

    def _reply(self, outcome: Outcome, payload: list[dict], silent: bool) -> dict:
        if outcome.errors:
            e = outcome.errors[0]
            content = {
                "ename": type(e).__name__,
                "evalue": e.sentence(),
                "traceback": e.format().splitlines(),
            }
            if not silent:
                self.send_response(self.iopub_socket, "error", content)
            return {"status": "error", "execution_count": self.execution_count, **content}
        if outcome.result is not None and not silent:
            self.send_response(
                self.iopub_socket,
                "execute_result",
                {
                    "execution_count": self.execution_count,
                    "data": {"text/plain": outcome.result},
                    "metadata": {},
                },
            )
        return {
            "status": "ok",
            "execution_count": self.execution_count,
            "payload": payload,
            "user_expressions": {},
        }

    async def do_complete(self, code: str, cursor_pos: int) -> dict:
        return inspection.complete(self.grl, code, cursor_pos)

    async def do_inspect(
        self, code: str, cursor_pos: int, detail_level: int = 0, omit_sections: object = ()
    ) -> dict:
        return inspection.inspect(self.grl, code, cursor_pos)

    async def do_is_complete(self, code: str) -> dict:
        if self.grl.is_complete(code.rsplit("\n,", 1)[0]):
            return {"status": "complete"}
        return {"status": "incomplete", "indent": "  "}

    async def do_shutdown(self, restart: bool) -> dict:
        # closing the session stops the loop; a host driving a robot sends it the zero
        # command as it closes (SPEC §10.1)
        self.grl.close()
        return {"status": "ok", "restart": restart}


def main() -> None:
    """Start the kernel (Jupyter runs `python -P -m grl.kernel -f CONNECTION_FILE`)."""
    from grl.kernel.app import launch

    launch(GrlKernel)
