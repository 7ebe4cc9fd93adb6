"""The HTML shell shared by the course pages (index and lessons): head, header, footer.

Scripts and styles are all served by this app: ``/static/...`` (``app/static``), plotly.js
from the installed plotly package (``/vendor/plotly.min.js``); the 3D viewer and its page
script ``/static/js/scene.js`` come with the scene hub. No CDN.
"""

from __future__ import annotations

from .mathtext import escape

__all__ = ["page"]


def page(title: str, body: str, *, scripts: tuple[str, ...] = (), body_class: str = "") -> str:
    """A whole HTML page (doctype, head with the course CSS, body) with ``title``, ``body``
    and the deferred ``scripts``."""
    tags = "\n".join(f'<script src="{escape(s)}" defer></script>' for s in scripts)
    return f"""<!doctype html>
<html lang="en">
<head>
<meta charset="utf-8">
<meta name="viewport" content="width=device-width, initial-scale=1">
<title>{escape(title)} · screwzmp</title>
<link rel="icon" href="data:,">
<link rel="stylesheet" href="/static/css/course.css">
{tags}
</head>
<body class="{escape(body_class)}">
<header class="site"><a class="brand" href="/">screwzmp</a>
<span class="tagline">the Zero-Moment Point, geometrically</span>
<nav><a href="/">Lessons</a> <a href="/docs">REST API</a></nav></header>
<main>
{body}
</main>
<footer class="site">Sources: G. van Oort &amp; S. Stramigioli, <i>Geometric interpretation of the
Zero-Moment Point</i>; M. Vukobratović et al., handbook chapter 27. SI units throughout.</footer>
</body>
</html>"""
