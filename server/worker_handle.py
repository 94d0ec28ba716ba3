"""The server-side end of one worker process: its process, its two queues and the thread reading its messages."""

from __future__ import annotations

import logging
import multiprocessing as mp
import queue
import threading
from collections.abc import Callable

from server.messages import Command, Stop, WorkerMessage
from server.worker import WorkerConfig, run_worker

log = logging.getLogger(__name__)

READ_TIMEOUT_S = 0.2
"""How often the reader looks at whether the process is still alive when no message comes."""


class WorkerHandle:
    """Starts one spawned worker, forwards its messages to `on_message`, and reports its death to `on_exit`.

    `on_exit(exitcode)` is called once, from the reader thread, when the process ends without `stop()` —
    that is a crash (or a kill) as far as the lab is concerned.
    """

    def __init__(
        self,
        config: WorkerConfig,
        on_message: Callable[[WorkerMessage], None],
        on_exit: Callable[[int | None], None],
    ) -> None:
        # spawn, not fork: the server process holds threads (uvicorn, viser, this reader) that fork would copy
        # in an undefined state.
        ctx = mp.get_context("spawn")
        self.config = config
        self._on_message = on_message
        self._on_exit = on_exit
        self._commands = ctx.Queue()
        self._out = ctx.Queue()
        self._process = ctx.Process(
            target=run_worker, args=(config, self._commands, self._out), name="mlrl-worker", daemon=True
        )
        self._reader = threading.Thread(target=self._read, name="mlrl-worker-reader", daemon=True)
        self._stopping = threading.Event()

    def start(self) -> None:
        """Start the process and the reader thread."""
        self._process.start()
        self._reader.start()

    @property
    def pid(self) -> int | None:
        """Process id of the worker while it is alive, else None."""
        return self._process.pid if self.alive else None

    @property
    def alive(self) -> bool:
        """True while the worker process runs."""
        return self._process.is_alive()

    @property
    def exitcode(self) -> int | None:
        """The process's exit code once it has ended (negative: killed by that signal), else None."""
        return self._process.exitcode

    def send(self, command: Command) -> None:
        """Queue a command for the worker."""
        self._commands.put(command)

    def stop(self, timeout: float = 3.0) -> None:
        """Ask the worker to stop; terminate, then kill it if it does not within `timeout` seconds."""
        self._stopping.set()
        if self._process.is_alive():
            self.send(Stop())
            self._process.join(timeout)
        if self._process.is_alive():
            log.warning("worker %s did not stop in %.1f s; terminating it", self._process.pid, timeout)
            self._process.terminate()
            self._process.join(1.0)
        if self._process.is_alive():
            self._process.kill()
            self._process.join(1.0)
        self._reader.join(timeout=2.0)
        for q in (self._commands, self._out):
            q.close()
            q.cancel_join_thread()  # nothing will read these any more; do not wait for their buffers

    def _read(self) -> None:
        while True:
            try:
                msg = self._out.get(timeout=READ_TIMEOUT_S)
            except queue.Empty:
                if self._process.is_alive():
                    continue
                self._drain()  # what the worker flushed before it died, e.g. its Fatal message
                if not self._stopping.is_set():
                    self._on_exit(self._process.exitcode)
                return
            except (EOFError, OSError, ValueError):  # the queue was closed under us by stop()
                return
            self._deliver(msg)

    def _drain(self) -> None:
        while True:
            try:
                msg = self._out.get(timeout=0.05)
            except Exception:  # Empty, or a message cut short by a kill
                return
            self._deliver(msg)

    def _deliver(self, msg: WorkerMessage) -> None:
        try:
            self._on_message(msg)
        except Exception:  # a faulty listener must not stop the lab from hearing its worker
            log.exception("handling a worker message failed")
