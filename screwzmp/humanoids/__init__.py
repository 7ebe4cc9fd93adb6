"""Real humanoids: URDFs of example-robot-data (Talos, Unitree G1) with a free-flyer base and
named sole frames, loaded with pinocchio; the multibody ZMP by two routes, the support polygon
from the soles' contact geometry, the CoP / imaginary ZMP and the balance margin.

Modules: ``robots`` (which robots, where example-robot-data keeps them), ``humanoid``
(:class:`Humanoid`, :func:`load_humanoid`; any other humanoid URDF with
:func:`load_urdf_humanoid`), ``postures`` (squat, lean, push on Talos).
"""

from screwzmp.humanoids.humanoid import (
    GRAVITY,
    SOLE_LAYER,
    Humanoid,
    load_humanoid,
    load_urdf_humanoid,
    rpy_quaternion,
)
from screwzmp.humanoids.robots import HUMANOIDS, HumanoidSpec, humanoid_names, robots_dir

__all__ = [
    "GRAVITY",
    "HUMANOIDS",
    "SOLE_LAYER",
    "Humanoid",
    "HumanoidSpec",
    "humanoid_names",
    "load_humanoid",
    "load_urdf_humanoid",
    "robots_dir",
    "rpy_quaternion",
]
