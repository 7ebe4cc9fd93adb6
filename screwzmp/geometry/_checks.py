"""Deprecated location of :mod:`screwzmp.checks` (kept so that older imports still work)."""

from screwzmp.checks import *  # noqa: F403
from screwzmp.checks import __all__  # noqa: F401
