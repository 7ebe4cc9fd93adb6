"""Which packages the wheel holds, and from which folders (metadata: pyproject.toml).

* ``screwzmp`` and its subpackages, from ``screwzmp/``, with ``screwzmp/data`` as package data;
* ``screwzmp.app`` (+ subpackages) from the repository's ``app/`` folder — installed under the
  project's own name, so no generic top-level module ``app`` lands in site-packages (inside
  ``app/`` every import of the app itself is relative);
* ``screwzmp.app.lessons_data`` from ``lessons/`` (the Markdown lessons) and
  ``screwzmp.data.urdf`` from ``urdf/`` (the seed bipeds' URDFs).

Subpackages are found, not listed, so a new one needs no edit here.
"""

from setuptools import find_packages, setup

lib = find_packages(include=["screwzmp", "screwzmp.*"])
app = ["screwzmp." + p for p in find_packages(include=["app", "app.*"])]
package_dir = {"screwzmp.app": "app", "screwzmp.app.lessons_data": "lessons", "screwzmp.data.urdf": "urdf"}
package_dir.update({p: p[len("screwzmp."):].replace(".", "/") for p in app})

setup(
    packages=lib + app + ["screwzmp.app.lessons_data", "screwzmp.data.urdf"],
    package_dir=package_dir,
    package_data={
        "screwzmp": ["data/**/*"],
        "screwzmp.app": ["static/**/*", "templates/**/*"],
        "screwzmp.app.lessons_data": ["*.md"],
        "screwzmp.data.urdf": ["*.urdf"],
    },
)
