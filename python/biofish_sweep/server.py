"""The FMU host process: one per Dask worker process, holding that worker's FMU instance.

A worker runs its points through a child process (``python -m
biofish_sweep.server FMU``) that instantiates the FMU once and runs the points it
is sent one by one (length-prefixed pickles on a pipe). The worker waits for
each answer with the point's time limit plus a grace period: a point that
overruns is stopped by the host itself between steps (status ``timeout``), and a
host that does not answer (an FMI call that never returns) is killed and
replaced by a fresh one for the next point, so no point can stall the sweep. The
host's stdout is the protocol pipe; anything the FMU prints goes to stderr.
"""

from __future__ import annotations

import os
import pickle
import select
import struct
import subprocess
import sys
import time
from typing import IO, Any, Mapping

#: Extra time past a point's own limit before its host is killed, s.
GRACE = 10.0


def _send(f: IO[bytes], obj: Any) -> None:
    data = pickle.dumps(obj)
    f.write(struct.pack("<Q", len(data)) + data)
    f.flush()


def _read_exactly(f: IO[bytes], n: int) -> bytes:
    buf = b""
    while len(buf) < n:
        chunk = f.read(n - len(buf))
        if not chunk:
            raise EOFError("the FMU host closed its pipe")
        buf += chunk
    return buf


def _recv(f: IO[bytes]) -> Any:
    (n,) = struct.unpack("<Q", _read_exactly(f, 8))
    return pickle.loads(_read_exactly(f, n))


class Host:
    """The worker's side: starts the host on first use, restarts it after a kill."""

    def __init__(self, fmu_path: str, grace: float = GRACE) -> None:
        self.fmu_path = fmu_path
        self.grace = grace
        self.proc: subprocess.Popen[bytes] | None = None
        self.restarts = 0

    def _start(self) -> subprocess.Popen[bytes]:
        if self.proc is None or self.proc.poll() is not None:
            if self.proc is not None:
                self.restarts += 1
            self.proc = subprocess.Popen(
                [sys.executable, "-m", "biofish_sweep.server", self.fmu_path],
                stdin=subprocess.PIPE,
                stdout=subprocess.PIPE,
            )
        return self.proc

    def kill(self) -> None:
        """Kills the host (the next point starts a new one)."""
        if self.proc is not None and self.proc.poll() is None:
            self.proc.kill()
            self.proc.wait()

    def run(self, payload: Mapping[str, Any]) -> dict[str, Any]:
        """Runs a point in the host; a host that does not answer in time is killed."""
        proc = self._start()
        assert proc.stdin is not None and proc.stdout is not None
        started = time.perf_counter()
        limit = float(payload["timeout"]) + self.grace
        try:
            _send(proc.stdin, dict(payload))
            ready, _, _ = select.select([proc.stdout], [], [], limit)
            if ready:
                reply: dict[str, Any] = _recv(proc.stdout)
                return reply
            self.kill()
            error = f"timeout: the FMU host did not answer within {limit:.4g} s and was killed (a new one serves the next point)"
        except (EOFError, BrokenPipeError, OSError) as e:
            self.kill()
            code = proc.returncode
            error = f"error: the FMU host died ({e}; exit status {code}); a new one serves the next point"
            return {"key": payload["key"], "status": "error", "error": error, "seconds": time.perf_counter() - started}
        return {"key": payload["key"], "status": "timeout", "error": error, "seconds": time.perf_counter() - started}

    def close(self) -> None:
        """Stops the host."""
        if self.proc is not None and self.proc.poll() is None:
            assert self.proc.stdin is not None
            self.proc.stdin.close()
            try:
                self.proc.wait(timeout=5)
            except subprocess.TimeoutExpired:
                self.kill()


def main(argv: list[str]) -> int:
    """The host: ``python -m biofish_sweep.server FMU``."""
    from .fmu import FmuRunner

    # The protocol owns the original stdout; the FMU's and fmpy's prints go to stderr.
    pipe_out = os.fdopen(os.dup(1), "wb")
    os.dup2(2, 1)
    pipe_in = os.fdopen(os.dup(0), "rb")
    runner = FmuRunner(argv[0])
    try:
        while True:
            try:
                payload = _recv(pipe_in)
            except EOFError:
                return 0
            _send(pipe_out, runner.run(payload))
    finally:
        runner.close()


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
