"""A model of the meshcat viewer's scene tree (meshcat 0.3.2, ``viewer/src/index.js``), to check in
Python what a page shows after a stream of scene messages.

It follows the viewer's ``SceneNode``: ``find`` creates missing nodes (groups at the identity,
visible); ``set_object`` puts the object on the ``<object>`` child of the path;
``set_transform`` sets the node's matrix; ``set_property`` sets one property of the node;
``delete`` removes the node and its subtree. :meth:`ViewerModel.visible` lists what a learner
sees: every object whose node and ancestors are all visible, with its world matrix (the product
of the matrices from the root), and every non-empty label (scene.js) with its world position.
"""

from __future__ import annotations

import numpy as np
import umsgpack


class _Node:
    __slots__ = ("children", "object", "matrix", "props")

    def __init__(self) -> None:
        self.children: dict[str, _Node] = {}
        self.object = None
        self.matrix = np.eye(4)
        self.props: dict = {}


def _split(path: str) -> list[str]:
    return [p for p in path.split("/") if p]


class ViewerModel:
    def __init__(self) -> None:
        self.root = _Node()
        self.animation = None
        self.applied = 0

    def _find(self, parts: list[str]) -> _Node:
        n = self.root
        for p in parts:
            n = n.children.setdefault(p, _Node())
        return n

    def apply(self, msg) -> None:
        cmd = umsgpack.unpackb(msg) if isinstance(msg, (bytes, bytearray)) else msg
        kind = cmd["type"]
        parts = _split(cmd.get("path", ""))
        if kind == "set_object":
            self._find(parts + ["<object>"]).object = cmd["object"]
        elif kind == "set_transform":
            # three.js: Matrix4.fromArray reads column-major
            self._find(parts).matrix = np.asarray(cmd["matrix"], float).reshape(4, 4).T
        elif kind == "set_property":
            self._find(parts).props[cmd["property"]] = cmd["value"]
        elif kind == "delete":
            if parts:
                parent = self._find(parts[:-1])
                parent.children.pop(parts[-1], None)
        elif kind == "set_animation":
            self.animation = cmd if cmd.get("animations") else None
        self.applied += 1

    def apply_all(self, msgs) -> "ViewerModel":
        for m in msgs:
            self.apply(m)
        return self

    def visible(self, root: str = "/meshcat") -> dict:
        """``{path: ("object", object dict, world 4x4) | ("label", text, world position)}`` of
        what is shown under ``root``."""
        out: dict = {}
        parts = _split(root)
        node, world = self.root, np.eye(4)
        for p in parts:
            node = node.children.get(p)
            if node is None:
                return out
            world = world @ node.matrix
            if node.props.get("visible", True) is False:
                return out

        def walk(n: _Node, path: str, w: np.ndarray) -> None:
            if n.props.get("visible", True) is False:
                return
            if n.object is not None:
                out[path] = ("object", n.object, w)
            text = n.props.get("label", "")
            if text:
                out[path + "#label"] = ("label", (text, n.props.get("label_color", "")), w[:3, 3])
            for name, c in n.children.items():
                walk(c, path + "/" + name, w @ c.matrix)

        # the root node itself was already entered above
        if node.object is not None:
            out[root] = ("object", node.object, world)
        for name, c in node.children.items():
            walk(c, root.rstrip("/") + "/" + name, world @ c.matrix)
        return out


def same_view(a: dict, b: dict, atol: float = 1e-9) -> list[str]:
    """Differences between two :meth:`ViewerModel.visible` results (empty if the same)."""
    diffs = []
    for k in sorted(set(a) | set(b)):
        if k not in a or k not in b:
            diffs.append(f"{k}: {'missing' if k not in a else 'extra'} in the incremental view")
            continue
        ka, va, wa = a[k]
        kb, vb, wb = b[k]
        if va != vb:
            diffs.append(f"{k}: a different {ka}")
        elif not np.allclose(wa, wb, atol=atol):
            diffs.append(f"{k}: placed differently")
    return diffs
