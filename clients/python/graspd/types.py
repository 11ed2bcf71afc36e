"""The answers of graspd as Python objects: each type takes the fields of its openapi.yaml
schema by name (``FIELDS``, kept equal to the schema by ``tests/test_openapi.py``), turns
poses and contacts into numpy arrays, and keeps the JSON it came from in ``raw``."""

from __future__ import annotations

from typing import Any, Iterator, Optional

import numpy as np


class ProblemError(Exception):
    """A request graspd refused: an RFC 9457 problem, with the JSON pointer of the field at
    fault (``""`` for the whole request)."""

    FIELDS = ("type", "title", "status", "detail", "pointer", "parameter", "code", "file", "location", "hint")

    def __init__(self, status: int, problem: dict):
        self.raw = problem
        self.status = int(problem.get("status", status))
        self.type = problem.get("type", "about:blank")
        self.title = problem.get("title", "")
        self.detail = problem.get("detail", "")
        self.pointer = problem.get("pointer", "")
        for name in ("parameter", "code", "file", "location", "hint"):
            setattr(self, name, problem.get(name))
        where = f" at {self.pointer}" if self.pointer else ""
        super().__init__(f"{self.status} {self.title}{where}: {self.detail}")


class _Fields:
    """An answer object whose attributes are its schema's fields (``None`` when absent)."""

    FIELDS: tuple = ()

    def __init__(self, raw: dict):
        self.raw = raw
        for name in self.FIELDS:
            setattr(self, name, self._convert(name, raw.get(name)))

    def _convert(self, name: str, value: Any) -> Any:
        return value

    def __repr__(self) -> str:
        shown = {k: self.raw[k] for k in list(self.raw)[:4]}
        return f"{type(self).__name__}({shown}...)"


class Pose(_Fields):
    """A pose in the planning frame it names: ``position`` (3,), ``quaternion`` (x, y, z, w)
    and ``matrix()``, the 4x4 homogeneous transform (a copy each call)."""

    FIELDS = ("frame_id", "position", "quaternion", "matrix")

    def __init__(self, raw: dict):
        self.raw = raw
        self.frame_id = raw.get("frame_id")
        self.position = np.asarray(raw["position"], dtype=float)
        self.quaternion = np.asarray(raw["quaternion"], dtype=float)
        self._matrix = np.asarray(raw["matrix"], dtype=float).reshape(4, 4)

    def matrix(self) -> np.ndarray:
        return self._matrix.copy()


class Contacts(_Fields):
    """A grasp's contacts: ``positions``, ``normals``, ``forces`` as n x 3 arrays (object
    frame, the answer's ``frame``), ``observed`` (on an object from a camera: whether each
    contact lies on seen surface; ``None`` for a mesh), and each contact's fields
    (``GraspContact``) by index."""

    FIELDS = (
        "position", "normal", "force", "optimal_force", "tan_phi_actual", "tan_phi_predicted",
        "margin", "normal_force", "torsion", "gamma", "friction_use", "patch", "observed",
    )

    def __init__(self, raw: list):
        self.raw = raw
        column = lambda k: np.array([c.get(k) or [np.nan] * 3 for c in raw], dtype=float).reshape(-1, 3)
        self.positions = column("position")
        self.normals = column("normal")
        self.forces = column("force")
        flags = [c.get("observed") for c in raw]
        self.observed = None if any(f is None for f in flags) else np.array(flags, dtype=bool)

    def __len__(self) -> int:
        return len(self.raw)

    def __getitem__(self, i: int) -> dict:
        return self.raw[i]

    def __iter__(self) -> Iterator[dict]:
        return iter(self.raw)


class Grasp(_Fields):
    """One ranked grasp of a search (schema ``Grasp``)."""

    FIELDS = (
        "rank", "score", "robustness", "scores", "status", "fingers", "strategy", "refined",
        "centroid", "contacts", "max_finger_force", "residual", "quality", "pose", "base_pose",
        "approach", "closing", "width", "open_width", "pre_grasp_approach",
        "post_grasp_retreat", "efforts", "fingertips", "moveit", "scene",
    )

    def _convert(self, name, value):
        if value is None:
            return None
        if name in ("pose", "base_pose"):
            return Pose(value)
        if name == "contacts":
            return Contacts(value)
        if name in ("centroid", "approach", "closing", "efforts"):
            return np.asarray(value, dtype=float)
        return value


class SearchResult(_Fields):
    """The answer of ``POST /v1/search`` (schema ``SearchResponse``): ``grasps`` ranked."""

    FIELDS = (
        "warnings", "object", "frame", "units", "wrench", "hand", "pose_frame", "objective",
        "quality", "grasps", "stats", "hint",
    )

    def _convert(self, name, value):
        if name == "grasps":
            return [Grasp(g) for g in value or []]
        return value


class EvaluateResult(_Fields):
    """The answer of ``POST /v1/evaluate`` on contacts (schema ``EvaluateResponse``)."""

    FIELDS = (
        "warnings", "status", "reason", "wrench_axis", "fingers", "max_finger_force",
        "max_interaction", "residual", "optimal", "method", "interaction", "safety",
        "interaction_rank", "normals_source", "object", "projections", "quality",
    )


class PoseCheckResult(_Fields):
    """The answer of the pose check (``POST /v1/evaluate`` with ``hand`` and ``poses``,
    schema ``PoseEvaluateResponse``): one result a pose, in order."""

    FIELDS = ("warnings", "object", "hand", "pose_frame", "quality", "wrench", "results", "counts")


class Job(_Fields):
    """A batch job (schema ``Job``). ``wait()`` polls until it ends; ``results()`` iterates
    its result lines (schema ``JobResultLine``) as dicts."""

    FIELDS = (
        "id", "status", "total", "done", "failed", "created", "started", "finished",
        "elapsed_s", "items_per_s", "eta_s", "error", "summary",
    )

    def __init__(self, raw: dict, client: Any = None):
        super().__init__(raw)
        self._client = client

    @property
    def finished_ok(self) -> Optional[bool]:
        """True when done, False when failed or cancelled, None while it runs."""
        return {"done": True, "failed": False, "cancelled": False}.get(self.status)
