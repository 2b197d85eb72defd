"""A child process that talks JSON lines on stdin/stdout (the multi-process tests)."""

from __future__ import annotations

import asyncio
import json
import sys
from typing import Any


class Child:
    """A ``python -m MODULE ARGS...`` process: send lines, read one JSON object a line."""

    def __init__(self, process: asyncio.subprocess.Process) -> None:
        self.process = process

    @classmethod
    async def start(cls, module: str, *args: str) -> Child:
        process = await asyncio.create_subprocess_exec(
            sys.executable,
            "-m",
            module,
            *args,
            stdin=asyncio.subprocess.PIPE,
            stdout=asyncio.subprocess.PIPE,
            stderr=asyncio.subprocess.PIPE,
        )
        return cls(process)

    async def read(self, timeout_s: float = 120.0) -> dict[str, Any]:
        """The next message; the child's stderr as the failure when it ended instead."""
        assert self.process.stdout is not None
        line = await asyncio.wait_for(self.process.stdout.readline(), timeout=timeout_s)
        if not line:
            assert self.process.stderr is not None
            raise AssertionError((await self.process.stderr.read()).decode()[-3000:])
        message: dict[str, Any] = json.loads(line)
        return message

    def send(self, text: str) -> None:
        assert self.process.stdin is not None
        self.process.stdin.write(text.encode() + b"\n")

    async def ask(self, text: str) -> dict[str, Any]:
        self.send(text)
        return await self.read()

    async def end(self) -> None:
        """Kill the child if it still runs, and reap it."""
        if self.process.returncode is None:
            self.process.kill()
        await self.process.wait()
