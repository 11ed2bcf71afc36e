"""The client against the real binary: searches as numpy with the answer's own
invariants (the fingers' forces sum to the wrench, the pose matrix is the quaternion's),
problems with their pointers, uploads, hands, the pose check, jobs, the async client, the
token, and the 429/503 retries (on a mock transport: the server does not send them on
demand)."""

import asyncio
import math
import tempfile
from pathlib import Path

import httpx
import numpy as np
import pytest

import graspd

ROOT = Path(__file__).resolve().parents[3]
EXAMPLES = ROOT / "examples"


def rotation(q):
    """The rotation matrix of unit quaternion (x, y, z, w), computed here."""
    x, y, z, w = q
    return np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
        [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
        [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
    ])


def test_a_search_is_ranked_poses_and_forces_as_numpy(server):
    with graspd.Client(server) as c:
        r = c.search("builtin:box", "builtin:robotiq-2f-85", load={"mass": 0.3}, search={"candidates": 2000, "seed": 1, "top_k": 5})
    assert isinstance(r, graspd.SearchResult) and len(r.grasps) == 5
    assert [g.rank for g in r.grasps] == [1, 2, 3, 4, 5]
    assert r.raw["grasps"][0]["score"] == r.grasps[0].score and r.stats is r.raw["stats"]
    force = np.asarray(r.wrench["force"])
    for g in r.grasps:
        m = g.pose.matrix()
        assert m.shape == (4, 4) and np.allclose(m[3], [0, 0, 0, 1])
        assert np.allclose(m[:3, 3], g.pose.position)
        assert math.isclose(np.linalg.norm(g.pose.quaternion), 1.0, rel_tol=1e-9)
        assert np.allclose(m[:3, :3], rotation(g.pose.quaternion), atol=1e-9)
        m[0, 0] = 99.0  # a copy: the grasp's own pose is unchanged
        assert g.pose.matrix()[0, 0] != 99.0
        assert g.contacts.positions.shape == (2, 3) == g.contacts.forces.shape
        assert np.allclose(np.linalg.norm(g.contacts.normals, axis=1), 1.0)
        # The fingers supply the load: their forces sum to the wrench's force.
        assert np.allclose(g.contacts.forces.sum(axis=0), force, atol=1e-6)
        assert g.moveit == g.raw["moveit"] and g.moveit["grasp_pose"]["header"]["frame_id"]
        assert g.quality["epsilon"] >= 0


def test_a_refused_request_raises_the_problem_with_its_pointer(server):
    with graspd.Client(server) as c:
        with pytest.raises(graspd.ProblemError) as e:
            c.search("no-such-object", "builtin:robotiq-2f-85", load={"mass": 0.3})
        assert e.value.status == 404 and e.value.pointer == "/object"
        assert e.value.type.startswith("urn:graspd:problem:") and e.value.detail
        with pytest.raises(graspd.ProblemError) as e:
            c.search("builtin:box", {"gripper": "builtin:robotiq-2f-85", "mu": -1}, load={"mass": 0.3})
        assert e.value.status == 422 and e.value.pointer == "/hand/mu", e.value
        assert "/hand/mu" in str(e.value)


def test_uploads_hands_and_the_pose_check(server, tmp_path):
    with graspd.Client(server) as c:
        cube = c.upload_mesh(EXAMPLES / "cube.stl", units="mm", name="cube")
        assert cube["report"]["triangle_count"] == 12
        again = c.upload_mesh((EXAMPLES / "cube.stl").read_bytes(), units="mm")
        assert again["id"] == cube["id"]  # content-addressed, the name is metadata

        class FakeTrimesh:  # what upload_mesh asks of a trimesh.Trimesh
            def export(self, file_type):
                assert file_type == "stl"
                return (EXAMPLES / "cube.stl").read_bytes()

        assert c.upload_mesh(FakeTrimesh(), units="mm")["id"] == cube["id"]
        assert cube["id"] in [o["id"] for o in c.objects()]
        bundle = tmp_path / "bundle"
        (bundle / "meshes").mkdir(parents=True)
        (bundle / "robot.urdf").write_bytes((EXAMPLES / "robot.urdf").read_bytes())
        (bundle / "meshes" / "body.stl").write_bytes((EXAMPLES / "meshes" / "body.stl").read_bytes())
        part = c.upload_urdf(bundle, name="gripper-part")
        same = c.upload_urdf({"robot.urdf": EXAMPLES / "robot.urdf", "meshes/body.stl": EXAMPLES / "meshes" / "body.stl"})
        assert part["id"] == same["id"] and part["mass"] > 0
        hand = c.put_hand(EXAMPLES / "my-hand.yaml")
        assert hand["id"] in [h["id"] for h in c.hands()]
        assert "builtin:robotiq-2f-85" in [h["id"] for h in c.hands()]
        found = c.search(cube["id"], "builtin:robotiq-2f-85", load={"mass": 0.05}, search={"candidates": 1000, "seed": 2, "top_k": 3})
        assert found.grasps, found.hint
        checked = c.check_poses(cube["id"], "builtin:robotiq-2f-85", [g.raw["pose"] for g in found.grasps], load={"mass": 0.05})
        assert isinstance(checked, graspd.PoseCheckResult)
        assert [r["status"] for r in checked.results] == ["ok"] * len(found.grasps)


def test_evaluate_is_the_papers_example_a(server):
    s = math.sqrt(3) / 2
    contacts = [
        {"position": [0.025 * s, -0.0125, 0], "normal": [s, -0.5, 0], "mu": 0.25},
        {"position": [-0.025 * s, -0.0125, 0], "normal": [-s, -0.5, 0], "mu": 0.25},
        {"position": [0, 0.025, 0], "normal": [0, 1, 0], "mu": 0.25},
    ]
    with graspd.Client(server) as c:
        e = c.evaluate(contacts=contacts, load={"force": [0, 0, 10], "point": [0, 0, 0], "couple": [0, 0, 1]})
    assert e.status == "ok"
    # The paper's Example (a): f3 = (-13.33, 0, 3.33) N equilibrating.
    assert np.allclose(e.fingers[2]["equilibrating_force"], [-40 / 3, 0, 10 / 3], atol=1e-9)
    assert math.isclose(e.wrench_axis["pitch"], 0.1, rel_tol=1e-12)


def test_a_job_waits_and_gives_its_result_lines(server):
    manifest = {"objects": ["builtin:can"], "hands": ["builtin:robotiq-2f-85"], "loads": [{"mass": 0.2}, {"mass": 0.4}],
                "search": {"candidates": 1000, "seed": 1, "top_k": 3}}
    with graspd.Client(server) as c:
        job = c.submit_job(manifest)
        assert job.status in ("queued", "running", "done") and job.total == 2
        job.wait(timeout=60)
        assert job.status == "done" and job.done == 2 and job.failed == 0
        lines = list(job.results())
    assert sorted(l["index"] for l in lines) == [0, 1]
    assert all(l["status"] == "ok" and l["response"]["grasps"] for l in lines)


def test_the_async_client_answers_what_the_blocking_one_does(server):
    request = dict(object="builtin:mug", hand="builtin:franka-hand", load={"mass": 0.3}, search={"candidates": 1500, "seed": 4, "top_k": 3})
    with graspd.Client(server) as c:
        blocking = c.search(**request)

    async def run():
        async with graspd.AsyncClient(server) as a:
            found = await a.search(**request)
            job = await a.submit_job({"objects": ["builtin:box"], "hands": ["builtin:robotiq-2f-85"], "loads": [{"mass": 0.2}],
                                      "search": {"candidates": 500, "seed": 1, "top_k": 2}})
            await job.wait(timeout=60)
            return found, await job.results(), await a.hands()

    found, lines, hands = asyncio.run(run())
    strip = lambda raw: {**raw, "stats": {**raw["stats"], "elapsed_ms": 0}}
    assert strip(found.raw) == strip(blocking.raw)
    assert len(lines) == 1 and lines[0]["status"] == "ok"
    assert "builtin:franka-hand" in [h["id"] for h in hands]


def test_a_token_is_sent_and_a_missing_one_is_a_problem(token_server):
    base, token = token_server
    with graspd.Client(base) as c, pytest.raises(graspd.ProblemError) as e:
        c.objects()
    assert e.value.status == 401
    with graspd.Client(base, token=token) as c:
        assert any(o["id"] == "builtin:mug" for o in c.objects())


def test_429_and_503_are_retried_after_their_retry_after():
    calls = []

    def handler(request):
        calls.append(request.url.path)
        if len(calls) <= 2:
            status = 429 if len(calls) == 1 else 503
            return httpx.Response(status, headers={"retry-after": "0"},
                                  json={"type": "urn:graspd:problem:overloaded", "title": "busy", "status": status, "detail": "try again", "pointer": ""})
        return httpx.Response(200, json={"hands": [{"id": "builtin:allegro"}]})

    with graspd.Client("http://graspd.test", transport=httpx.MockTransport(handler)) as c:
        assert c.hands() == [{"id": "builtin:allegro"}]
    assert calls == ["/v1/hands"] * 3
    calls.clear()
    with graspd.Client("http://graspd.test", retries=1, transport=httpx.MockTransport(handler)) as c:
        with pytest.raises(graspd.ProblemError) as e:
            c.hands()
    assert e.value.status == 503 and len(calls) == 2
