"""Progress for long work: a tqdm bar on a terminal, plain periodic lines anywhere else.

A bar redraws itself with carriage returns, which a log file keeps as hundreds of ``\\r``
fragments; so a bar is drawn only when its stream is a terminal. Elsewhere (a pipe, a file,
CI) one plain line is written at most every ``interval`` seconds and one at the end::

    calibration: 8/16 (50%), 3.1 s elapsed, ETA 3.1 s

>>> import io
>>> out = io.StringIO()
>>> with progress_bar(total=4, desc="runs", file=out, interval=0.0) as bar:
...     for _ in range(4):
...         bar.update(1)
>>> "\\r" in out.getvalue(), out.getvalue().splitlines()[-1].startswith("runs: 4/4 (100%)")
(False, True)
"""

from __future__ import annotations

import sys
import time
from collections.abc import Iterable, Iterator
from typing import Any, TextIO

#: Seconds between two plain progress lines.
INTERVAL = 10.0


def is_terminal(file: TextIO | None = None) -> bool:
    """Whether ``file`` (default: stderr) is an interactive terminal."""
    f = sys.stderr if file is None else file
    try:
        return bool(f.isatty())
    except (AttributeError, ValueError):
        return False


class PlainProgress:
    """The tqdm subset the package uses (``update``, ``set_postfix``, ``close``, iteration),
    written as plain lines."""

    def __init__(
        self,
        iterable: Iterable[Any] | None = None,
        *,
        total: int | None = None,
        desc: str = "",
        unit: str = "it",
        initial: int = 0,
        file: TextIO | None = None,
        interval: float = INTERVAL,
        delay: float = 0.0,
        disable: bool | None = False,
    ) -> None:
        self.iterable = iterable
        if total is None and iterable is not None and hasattr(iterable, "__len__"):
            total = len(iterable)  # type: ignore[arg-type]
        self.total, self.desc, self.unit = total, desc, unit
        self.n = self.initial = initial
        self.file = file
        self.interval = interval
        self.delay = delay
        self.disable = disable is None or disable  # tqdm's None: only on a terminal
        self.postfix = ""
        self._start = self._last = time.perf_counter()
        self._closed = False

    def __enter__(self) -> PlainProgress:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def __iter__(self) -> Iterator[Any]:
        for item in self.iterable or ():
            yield item
            self.update(1)
        self.close()

    def update(self, n: int = 1) -> None:
        self.n += n
        now = time.perf_counter()
        if now - self._last >= self.interval:
            self._last = now
            self._write(now)

    def set_postfix(self, ordered_dict: Any = None, refresh: bool = True, **kwargs: Any) -> None:
        items = {**(ordered_dict or {}), **kwargs}
        self.postfix = ", ".join(f"{k}={v}" for k, v in items.items())

    def set_description(self, desc: str | None = None, refresh: bool = True) -> None:
        self.desc = desc or ""

    def refresh(self) -> None:
        pass

    def reset(self, total: int | None = None) -> None:
        """Start over (a new phase of the same work), after a last line for the phase done."""
        if self.n != self.initial:
            self._write(time.perf_counter())
        self.n = self.initial = 0
        self.total = total
        self._start = self._last = time.perf_counter()

    def close(self) -> None:
        if not self._closed:
            self._closed = True
            if self.n != self.initial or self.total == 0:
                self._write(time.perf_counter())

    def _write(self, now: float) -> None:
        elapsed = now - self._start
        if self.disable or elapsed < self.delay:
            return
        done = self.n - self.initial
        text = f"{self.desc}: {self.n}"
        if self.total:
            text += f"/{self.total} ({100 * self.n / self.total:.0f}%)"
        text += f" {self.unit}, {elapsed:.1f} s elapsed"
        if self.total and 0 < done and self.n < self.total:
            text += f", ETA {elapsed / done * (self.total - self.n):.1f} s"
        if self.postfix:
            text += f" [{self.postfix}]"
        print(text, file=self.file or sys.stderr, flush=True)


def progress_bar(iterable: Iterable[Any] | None = None, *, file: TextIO | None = None, **kwargs: Any) -> Any:
    """A tqdm bar when ``file`` (default: stderr) is a terminal, else :class:`PlainProgress`.

    Takes tqdm's keywords (``total``, ``desc``, ``unit``, ``initial``, ``delay``,
    ``disable``, ...); on a terminal they go to tqdm unchanged. ``disable=None`` means what
    it means to tqdm: nothing unless on a terminal.
    """
    if is_terminal(file):
        from tqdm import tqdm

        return tqdm(iterable, file=file or sys.stderr, **kwargs)
    names = ("total", "desc", "unit", "initial", "disable", "interval", "delay")
    keep = {k: kwargs[k] for k in names if k in kwargs}
    return PlainProgress(iterable, file=file, **keep)
