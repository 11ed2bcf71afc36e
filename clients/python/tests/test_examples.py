"""The ready-to-run examples of examples/ that use this client, run as a user runs them
against the real binary: the planner loop on a YCB scan, and a job over the scans'
directory with its progress bar."""

import json
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[3]


def run(server, script, *args):
    return subprocess.run([sys.executable, str(ROOT / "examples" / script), "--url", server, *args],
                          cwd=ROOT, capture_output=True, text=True, timeout=300)


def test_the_planner_loop_uploads_searches_checks_and_prints_the_moveit_message(server):
    r = run(server, "planner_loop.py", "--mesh", "tests/fixtures/scans/mustard_bottle_006.obj", "--mass", "0.6")
    assert r.returncode == 0, r.stdout + r.stderr
    assert "pose check: ok" in r.stdout
    moveit = json.loads(r.stdout[r.stdout.index("{"):])
    assert moveit["id"] == "grasp-1" and moveit["grasp_pose"]["header"]["frame_id"]
    rows = [l for l in r.stdout.splitlines() if l.startswith(" [") or l.startswith("[[")]
    assert len(rows) == 4, r.stdout  # the 4x4 pose matrix


def test_the_batch_over_a_directory_follows_its_job_and_reports_every_part_and_hand(server):
    r = run(server, "batch_dir.py", "tests/fixtures/scans", "--mass", "0.3", "--candidates", "1000")
    assert r.returncode == 0, r.stdout + r.stderr
    lines = r.stdout.splitlines()
    scans = sorted(p.name for p in (ROOT / "tests/fixtures/scans").glob("*.obj"))
    items = 2 * len(scans)  # every scan with both hands
    assert len(lines) == items, r.stdout
    assert sorted({l.split()[0] for l in lines}) == scans, r.stdout
    assert all(l.split()[-1] == "no grasp" or 0 < float(l.split()[-1]) <= 1 for l in lines)
    assert f"[##############################] {items}/{items}" in r.stderr
