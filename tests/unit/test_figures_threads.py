"""Figures drawn from several threads at once (the report's sections run side by side):
matplotlib's mathtext parser and pyplot's registry are shared, so making, laying out and
rendering go through paradrogue.figure_io, which serialises them."""

from __future__ import annotations

import threading

from paradrogue.figure_io import close_figure, new_figure, render, tight_layout


def _draw(k: int, errors: list[BaseException]) -> None:
    import io

    try:
        for i in range(4):
            fig, ax = new_figure(figsize=(3, 2))
            ax.loglog([1, 10, 100], [1, 5, 30])
            # a label never parsed before: the parser runs, not its cache
            ax.set_title(f"$x_{{{k}}}^{{{i}}} + \\alpha_{{{k * 100 + i}}}$")
            tight_layout(fig)
            buf = io.BytesIO()
            render(fig, buf, format="png", dpi=40, bbox_inches="tight")
            close_figure(fig)
            assert buf.getvalue()[:4] == b"\x89PNG"
    except BaseException as exc:  # noqa: BLE001 - reported by the test
        errors.append(exc)


def test_figures_from_four_threads() -> None:
    errors: list[BaseException] = []
    threads = [threading.Thread(target=_draw, args=(k, errors)) for k in range(4)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert not errors, errors[0]
