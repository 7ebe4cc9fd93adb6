r"""Markdown with LaTeX math, rendered on the server to HTML + MathML (no JavaScript, offline).

* ``$...$`` is inline math, ``$$...$$`` (may span lines) is display math; ``\$`` is a dollar.
* Math is cut out before Markdown runs (so ``_`` and ``*`` inside formulas are safe), converted
  with :mod:`latex2mathml` and put back. Chromium renders MathML natively.
* Raw HTML in the Markdown is not passed through (``html=False``): lesson text cannot inject
  scripts.

A formula latex2mathml cannot read raises :class:`MathError` naming the formula, so a broken
lesson fails its test instead of showing garbage.
"""

from __future__ import annotations

import functools
import html
import re

import latex2mathml.converter
from markdown_it import MarkdownIt

__all__ = ["MathError", "render_inline", "render_markdown", "tex"]


class MathError(ValueError):
    """A lesson's math (``$...$``) that cannot be rendered to MathML."""

    pass


_DISPLAY = re.compile(r"\$\$(.+?)\$\$", re.S)
_INLINE = re.compile(r"(?<![\\$])\$(?!\$)([^\n$]+?)(?<!\\)\$")
_TOKEN = "ZZMATH{}QQ"
_TOKEN_RE = re.compile(r"ZZMATH(\d+)QQ")

_md = MarkdownIt("commonmark", {"html": False, "typographer": False}).enable("table")


@functools.lru_cache(maxsize=4096)
def tex(latex: str, display: bool = False) -> str:
    """LaTeX → a ``<math>`` element (string)."""
    try:
        return latex2mathml.converter.convert(latex.strip(), display="block" if display else "inline")
    except Exception as exc:  # latex2mathml raises assorted exceptions
        raise MathError(f"cannot render the formula ${latex}$: {exc}") from None


def _protect(text: str) -> tuple[str, list[str]]:
    pieces: list[str] = []

    def keep(m: re.Match, display: bool) -> str:
        pieces.append(tex(m.group(1), display))
        token = _TOKEN.format(len(pieces) - 1)
        return f"\n\n{token}\n\n" if display else token

    text = _DISPLAY.sub(lambda m: keep(m, True), text)
    text = _INLINE.sub(lambda m: keep(m, False), text)
    return text.replace("\\$", "$"), pieces


def _restore(rendered: str, pieces: list[str]) -> str:
    def put(m: re.Match) -> str:
        piece = pieces[int(m.group(1))]
        if 'display="block"' in piece:
            return f'<div class="math-display">{piece}</div>'
        return piece

    out = _TOKEN_RE.sub(put, rendered)
    # a display formula alone in a paragraph: drop the <p> around the block
    return re.sub(r"<p>\s*(<div class=\"math-display\">.*?</div>)\s*</p>", r"\1", out, flags=re.S)


@functools.lru_cache(maxsize=1024)
def render_markdown(text: str) -> str:
    """Block Markdown with math → HTML."""
    protected, pieces = _protect(text)
    return _restore(_md.render(protected), pieces)


@functools.lru_cache(maxsize=4096)
def render_inline(text: str) -> str:
    """One line of Markdown with math (a label, a hint) → HTML without the ``<p>``."""
    protected, pieces = _protect(text)
    return _restore(_md.renderInline(protected), pieces)


def escape(text: str) -> str:
    return html.escape(str(text), quote=True)
