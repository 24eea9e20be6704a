"""The kernel's process: ipykernel's application, with a shutdown that ends the process.

ipykernel (7.x) handles a shutdown_request on its control thread and stops the main
thread's loop from there; the control thread then still flushes stdout and stderr and
publishes its `idle` status through the IOPub thread. The main thread meanwhile returns
and exits, and its atexit hooks stop the IOPub thread, then join the control thread
without a timeout. When IOPub stops first, the control thread's flush waits 10 s for it
(`IOStream.flush timed out`), or blocks for ever sending on the event pipe IOPub no longer
reads, and the join with it: a kernel that answered its shutdown and never exits. So the
main thread lets the control and shell channel threads finish before it exits (while
IOPub still runs), and a watchdog ends the process if the teardown still takes longer
than TEARDOWN seconds.
"""

from __future__ import annotations

import os
import threading

from ipykernel.kernelapp import IPKernelApp
from traitlets.config.application import catch_config_error

TEARDOWN = 5.0
"""Seconds the process may take to exit once its loop has stopped (it takes about 0.1)."""

TEARDOWN_FAILED = 3
"""The exit status when the watchdog had to end the process."""


class GrlKernelApp(IPKernelApp):
    """IPKernelApp whose process exits promptly after a shutdown (see the module)."""

    @catch_config_error
    def initialize(self, argv: list[str] | None = None) -> None:
        # ipykernel sends what is written to fd 2 to the notebook, through IOPub: the
        # watchdog's last words go where the kernel's stderr went before that
        self._stderr_fd = os.dup(2)
        super().initialize(argv)

    def start(self) -> None:
        super().start()  # returns once the main loop is stopped: a shutdown, or Ctrl-C
        _watchdog(TEARDOWN, self._stderr_fd)
        for thread in (self.control_thread, self.shell_channel_thread):
            if thread is not None and thread.is_alive():
                thread.stop()  # after the message it is handling, if any
                thread.join(TEARDOWN)


def _watchdog(seconds: float, stderr_fd: int) -> None:
    """End the process in `seconds` unless it has exited by then (a daemon thread still
    runs while the atexit hooks do)."""

    def expire() -> None:
        try:
            os.write(stderr_fd, f"grl kernel: exit took over {seconds:g} s; ending it\n".encode())
        finally:
            os._exit(TEARDOWN_FAILED)

    timer = threading.Timer(seconds, expire)
    timer.daemon = True
    timer.name = "grl exit watchdog"
    timer.start()


def launch(kernel_class: type) -> None:
    """Run a kernel of `kernel_class` until it is shut down (argv as Jupyter gives it)."""
    GrlKernelApp.launch_instance(kernel_class=kernel_class)
