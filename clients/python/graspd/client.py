"""``Client`` (blocking) and ``AsyncClient`` (asyncio) over httpx. Both build the same
requests (``_Calls``) and read the same answers; only the sending differs."""

from __future__ import annotations

import asyncio
import json
import os
import time
from pathlib import Path
from typing import Any, Iterable, Iterator, Optional, Union

import httpx

from .types import EvaluateResult, Job, PoseCheckResult, ProblemError, SearchResult

#: A 429 or 503 is retried this many times by default, after its Retry-After.
RETRIES = 3
#: Longest wait for one Retry-After (s): a server asking for more is answered with the error.
MAX_RETRY_AFTER = 30.0

_MESH_SUFFIXES = {
    ".stl": "stl", ".obj": "obj", ".ply": "ply", ".dae": "dae", ".glb": "glb", ".gltf": "gltf",
}


def _drop_none(d: dict) -> dict:
    return {k: v for k, v in d.items() if v is not None}


def _retry_after(r: httpx.Response) -> Optional[float]:
    """The seconds a 429 or 503 asks to wait, or None when it is not worth retrying."""
    if r.status_code not in (429, 503):
        return None
    try:
        wait = float(r.headers.get("retry-after", "1"))
    except ValueError:
        wait = 1.0
    return wait if 0 <= wait <= MAX_RETRY_AFTER else None


def _problem(r: httpx.Response) -> ProblemError:
    try:
        body = r.json()
    except ValueError:
        body = {}
    if not isinstance(body, dict):
        body = {}
    body.setdefault("status", r.status_code)
    body.setdefault("title", r.reason_phrase)
    body.setdefault("detail", r.text[:500])
    return ProblemError(r.status_code, body)


def _mesh_body(mesh: Any, format: Optional[str]) -> tuple:
    """(bytes, format) of a path, bytes or a trimesh.Trimesh (exported as binary STL)."""
    if isinstance(mesh, (bytes, bytearray, memoryview)):
        return bytes(mesh), format
    if isinstance(mesh, (str, os.PathLike)):
        path = Path(mesh)
        return path.read_bytes(), format or _MESH_SUFFIXES.get(path.suffix.lower())
    export = getattr(mesh, "export", None)
    if callable(export):  # a trimesh.Trimesh
        return export(file_type="stl"), format or "stl"
    raise TypeError(f"upload_mesh takes a path, bytes or a trimesh.Trimesh, not {type(mesh).__name__}")


def _urdf_files(source: Union[str, os.PathLike, dict, Iterable]) -> list:
    """The multipart parts of a URDF bundle: each file named by its path in the bundle."""
    if isinstance(source, dict):
        items = source.items()
    elif isinstance(source, (str, os.PathLike)) and Path(source).is_dir():
        root = Path(source)
        items = [(p.relative_to(root).as_posix(), p) for p in sorted(root.rglob("*")) if p.is_file()]
    else:
        paths = [Path(p) for p in ([source] if isinstance(source, (str, os.PathLike)) else source)]
        items = [(p.name, p) for p in paths]
    parts = []
    for name, content in items:
        data = Path(content).read_bytes() if isinstance(content, (str, os.PathLike)) else bytes(content)
        parts.append((name, (name, data, "application/octet-stream")))
    return parts


class _Calls:
    """What each method sends: (method, path, httpx keyword arguments, answer reader)."""

    @staticmethod
    def search(object, hand, load, search, filters, quality, object_pose, scene, extra):
        if isinstance(hand, (str, dict)) and not (isinstance(hand, dict) and "gripper" in hand):
            hand = {"gripper": hand}
        body = _drop_none({
            "object": object, "hand": hand, "load": load, "search": search, "filters": filters,
            "quality": quality, "object_pose": object_pose, "scene": scene, **extra,
        })
        return "POST", "/v1/search", {"json": body}, lambda r: SearchResult(r.json())

    @staticmethod
    def evaluate(body):
        return "POST", "/v1/evaluate", {"json": _drop_none(body)}, lambda r: EvaluateResult(r.json())

    @staticmethod
    def check_poses(object, hand, poses, extra):
        body = _drop_none({"object": object, "hand": hand, "poses": list(poses), **extra})
        return "POST", "/v1/evaluate", {"json": body}, lambda r: PoseCheckResult(r.json())

    @staticmethod
    def upload_mesh(mesh, format, units, name):
        data, fmt = _mesh_body(mesh, format)
        params = _drop_none({"format": fmt, "units": units, "name": name})
        return "POST", "/v1/objects", {
            "params": params, "content": data,
            "headers": {"content-type": "application/octet-stream"},
        }, lambda r: r.json()

    @staticmethod
    def upload_urdf(source, name, surface):
        params = _drop_none({"format": "urdf", "name": name, "surface": surface})
        return "POST", "/v1/objects", {"params": params, "files": _urdf_files(source)}, lambda r: r.json()

    @staticmethod
    def put_hand(description):
        if isinstance(description, dict):
            return "POST", "/v1/hands", {"json": description}, lambda r: r.json()
        text = description
        if isinstance(description, os.PathLike) or (isinstance(description, str) and "\n" not in description and Path(description).is_file()):
            text = Path(description).read_text()
        return "POST", "/v1/hands", {
            "content": text.encode(), "headers": {"content-type": "application/yaml"},
        }, lambda r: r.json()


class Client:
    """A blocking client of one graspd service."""

    def __init__(self, base_url: str = "http://127.0.0.1:8080", token: Optional[str] = None,
                 timeout: float = 60, retries: int = RETRIES, transport: Optional[httpx.BaseTransport] = None):
        headers = {"authorization": f"Bearer {token}"} if token else {}
        self._http = httpx.Client(base_url=base_url, timeout=timeout, headers=headers, transport=transport)
        self.retries = retries

    def close(self) -> None:
        self._http.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def _send(self, method: str, path: str, **kw) -> httpx.Response:
        for attempt in range(self.retries + 1):
            r = self._http.request(method, path, **kw)
            wait = _retry_after(r)
            if wait is None or attempt == self.retries:
                break
            time.sleep(wait)
        if r.is_error:
            raise _problem(r)
        return r

    def _call(self, spec):
        method, path, kw, read = spec
        return read(self._send(method, path, **kw))

    def search(self, object, hand, load=None, search=None, filters=None, quality=None,
               object_pose=None, scene=None, **extra) -> SearchResult:
        """``POST /v1/search``: ranked grasps of ``object`` (an id) with ``hand`` (an id,
        a description dict, or ``None`` for no hand model)."""
        return self._call(_Calls.search(object, hand, load, search, filters, quality, object_pose, scene, extra))

    def evaluate(self, **request) -> EvaluateResult:
        """``POST /v1/evaluate`` on the request's fields (``object``, ``contacts``, ``load``, ...)."""
        return self._call(_Calls.evaluate(request))

    def check_poses(self, object, hand, poses, **extra) -> PoseCheckResult:
        """The pose check: ``poses`` (each as a search's pose, with ``contacts`` for a
        multi-finger hand) checked on ``object`` with ``hand``."""
        return self._call(_Calls.check_poses(object, hand, poses, extra))

    def upload_mesh(self, path_or_bytes_or_trimesh, format=None, units="m", name=None) -> dict:
        """``POST /v1/objects`` with one mesh file; the format from the suffix, else the bytes."""
        return self._call(_Calls.upload_mesh(path_or_bytes_or_trimesh, format, units, name))

    def upload_urdf(self, directory_or_files, name=None, surface=None) -> dict:
        """``POST /v1/objects?format=urdf``: a directory (every file in it, by its path
        there), a list of paths, or a dict of bundle paths to paths or bytes."""
        return self._call(_Calls.upload_urdf(directory_or_files, name, surface))

    def objects(self) -> list:
        return self._send("GET", "/v1/objects").json()["objects"]

    def hands(self) -> list:
        return self._send("GET", "/v1/hands").json()["hands"]

    def put_hand(self, description) -> dict:
        """``POST /v1/hands``: a description dict (JSON), or YAML text or a YAML file's path."""
        return self._call(_Calls.put_hand(description))

    def submit_job(self, manifest: dict) -> "SyncJob":
        return SyncJob(self._send("POST", "/v1/jobs", json=manifest).json(), self)


class SyncJob(Job):
    """A job of a ``Client``."""

    def refresh(self) -> "SyncJob":
        self.__init__(self._client._send("GET", f"/v1/jobs/{self.id}").json(), self._client)
        return self

    def wait(self, poll: float = 0.2, timeout: Optional[float] = None) -> "SyncJob":
        start = time.monotonic()
        while self.refresh().finished_ok is None:
            if timeout is not None and time.monotonic() - start > timeout:
                raise TimeoutError(f"job {self.id} still {self.status} after {timeout} s")
            time.sleep(poll)
        return self

    def results(self) -> Iterator[dict]:
        r = self._client._send("GET", f"/v1/jobs/{self.id}/results")
        for line in r.text.splitlines():
            if line.strip():
                yield json.loads(line)


class AsyncClient:
    """The same methods as ``Client``, awaitable."""

    def __init__(self, base_url: str = "http://127.0.0.1:8080", token: Optional[str] = None,
                 timeout: float = 60, retries: int = RETRIES,
                 transport: Optional[httpx.AsyncBaseTransport] = None):
        headers = {"authorization": f"Bearer {token}"} if token else {}
        self._http = httpx.AsyncClient(base_url=base_url, timeout=timeout, headers=headers, transport=transport)
        self.retries = retries

    async def aclose(self) -> None:
        await self._http.aclose()

    async def __aenter__(self):
        return self

    async def __aexit__(self, *exc):
        await self.aclose()

    async def _send(self, method: str, path: str, **kw) -> httpx.Response:
        for attempt in range(self.retries + 1):
            r = await self._http.request(method, path, **kw)
            wait = _retry_after(r)
            if wait is None or attempt == self.retries:
                break
            await asyncio.sleep(wait)
        if r.is_error:
            raise _problem(r)
        return r

    async def _call(self, spec):
        method, path, kw, read = spec
        return read(await self._send(method, path, **kw))

    async def search(self, object, hand, load=None, search=None, filters=None, quality=None,
                     object_pose=None, scene=None, **extra) -> SearchResult:
        return await self._call(_Calls.search(object, hand, load, search, filters, quality, object_pose, scene, extra))

    async def evaluate(self, **request) -> EvaluateResult:
        return await self._call(_Calls.evaluate(request))

    async def check_poses(self, object, hand, poses, **extra) -> PoseCheckResult:
        return await self._call(_Calls.check_poses(object, hand, poses, extra))

    async def upload_mesh(self, path_or_bytes_or_trimesh, format=None, units="m", name=None) -> dict:
        return await self._call(_Calls.upload_mesh(path_or_bytes_or_trimesh, format, units, name))

    async def upload_urdf(self, directory_or_files, name=None, surface=None) -> dict:
        return await self._call(_Calls.upload_urdf(directory_or_files, name, surface))

    async def objects(self) -> list:
        return (await self._send("GET", "/v1/objects")).json()["objects"]

    async def hands(self) -> list:
        return (await self._send("GET", "/v1/hands")).json()["hands"]

    async def put_hand(self, description) -> dict:
        return await self._call(_Calls.put_hand(description))

    async def submit_job(self, manifest: dict) -> "AsyncJob":
        return AsyncJob((await self._send("POST", "/v1/jobs", json=manifest)).json(), self)


class AsyncJob(Job):
    """A job of an ``AsyncClient``."""

    async def refresh(self) -> "AsyncJob":
        self.__init__((await self._client._send("GET", f"/v1/jobs/{self.id}")).json(), self._client)
        return self

    async def wait(self, poll: float = 0.2, timeout: Optional[float] = None) -> "AsyncJob":
        start = time.monotonic()
        while (await self.refresh()).finished_ok is None:
            if timeout is not None and time.monotonic() - start > timeout:
                raise TimeoutError(f"job {self.id} still {self.status} after {timeout} s")
            await asyncio.sleep(poll)
        return self

    async def results(self) -> list:
        r = await self._client._send("GET", f"/v1/jobs/{self.id}/results")
        return [json.loads(line) for line in r.text.splitlines() if line.strip()]
