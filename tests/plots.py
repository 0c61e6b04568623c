"""Plot checks shared by the tests: every axis that carries numbers names its unit.

:func:`saved_figures` records each figure as it is saved (after the draw, so tick labels are
final) with the axes that show numbers but no ``[unit]`` in their label. An axis with
categorical ticks (names, as in the confusion matrix) needs no unit; an axis
whose tick labels are hidden (the inner panels of a shared x axis) is labelled by its
neighbour. It also records every title, label, tick label and legend text that the saved
image cuts off (drawn past the figure's edge).
"""

from __future__ import annotations

import re
from collections.abc import Iterator
from contextlib import contextmanager
from typing import Any

import pytest

UNIT = re.compile(r"\[[^\]]+\]")


def axes_without_unit(fig: Any) -> list[str]:
    """``<title or panel>: <x|y> label '<label>'`` for each numeric axis with no unit."""
    bad = []
    for k, ax in enumerate(fig.axes):
        for axis, label in ((ax.xaxis, ax.get_xlabel()), (ax.yaxis, ax.get_ylabel())):
            shown = [t.get_text() for t in axis.get_ticklabels() if t.get_visible() and t.get_text()]
            if not axis.get_visible() or not any(map(_is_number, shown)):
                continue
            if not UNIT.search(label):
                bad.append(f"{ax.get_title() or f'panel {k}'}: {axis.axis_name} label {label!r}")
    return bad


def clipped_texts(fig: Any) -> list[str]:
    """``clipped: '<text>'`` for each drawn title, label, tick label or legend text of ``fig``
    that reaches past its edges."""
    fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    texts = [*fig.texts]
    for ax in fig.axes:
        texts += [ax.title, ax._left_title, ax._right_title, ax.xaxis.label, ax.yaxis.label]
        for axis in (ax.xaxis, ax.yaxis):
            lo, hi = sorted(axis.get_view_interval())
            locs = axis.get_majorticklocs()
            texts += [t for t, x in zip(axis.get_ticklabels(), locs) if lo <= x <= hi]
        legend = ax.get_legend()
        if legend is not None:
            texts += list(legend.get_texts())
    width, height = fig.bbox.width, fig.bbox.height
    bad = []
    for text in texts:
        if not text.get_visible() or not str(text.get_text()).strip():
            continue
        box = text.get_window_extent(renderer)
        if box.x0 < -1 or box.y0 < -1 or box.x1 > width + 1 or box.y1 > height + 1:
            bad.append(f"clipped: {text.get_text()!r}")
    return bad


def _is_number(text: str) -> bool:
    try:
        float(text.replace("\N{MINUS SIGN}", "-"))
    except ValueError:
        return False
    return True


@contextmanager
def saved_figures(monkeypatch: pytest.MonkeyPatch) -> Iterator[dict[str, list[str]]]:
    """Inside the block, every ``Figure.savefig`` is recorded: file name -> axes without unit
    and texts cut off."""
    from pathlib import Path

    from matplotlib.figure import Figure

    seen: dict[str, list[str]] = {}
    save = Figure.savefig

    def savefig(self: Any, fname: Any, *args: Any, **kwargs: Any) -> Any:
        out = save(self, fname, *args, **kwargs)
        name = re.sub(r"^\.(.+)\.\d+\.tmp\.png$", r"\1", Path(str(fname)).name)  # atomic writes
        seen[name] = axes_without_unit(self) + clipped_texts(self)
        return out

    with monkeypatch.context() as m:
        m.setattr(Figure, "savefig", savefig)
        yield seen
