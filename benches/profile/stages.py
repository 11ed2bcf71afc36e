"""Reads `perf script -F comm,tid,ip,sym` (with call stacks) on stdin and prints the
share of samples per search stage, by the nearest graspd frame on each stack.
See stages.sh."""
import os, re, sys
from collections import Counter

# A stage that runs other stages' code (the pose check closes the jaw, refinement runs the
# force core) owns all of it: the outermost of these on a stack names the stage.
CONTEXTS = [
    ("the benchmark's setup (building its object)", r"forty_k_mesh|print_strategy_figures|gravity_on"),
    ("refinement", r"^graspd::search::refine"),
    ("robustness re-checks", r"^graspd::search::(robustness|finalists)"),
    ("quality (ε, force closure, hulls)", r"^graspd::quality::"),
    ("the returned grasps (optimum, answer)", r"^graspd::search::engine::finish"),
    ("posing and collision", r"^graspd::(hand::|search::(posing|gripper|verify))"),
    ("the JSON", r"^(graspd::wire::|serde_json::)"),
]
# Otherwise the graspd function nearest the sampled instruction names it.
LEAVES = [
    ("the force core", r"^graspd::force::"),
    ("the scores and constraints", r"^graspd::search::(score|assess|constraints|rank)"),
    ("candidate generation (sampling, closest points, normals)", r"^graspd::(search::candidates|object::)"),
    ("search orchestration (chunks, merge)", r"^graspd::"),
]
CONTEXTS = [(n, re.compile(p)) for n, p in CONTEXTS]
LEAVES = [(n, re.compile(p)) for n, p in LEAVES]
frame = re.compile(r"^\s+[0-9a-f]+\s+(.*)$")


def clean(sym):
    sym = re.sub(r"\+0x[0-9a-f]+$", "", sym.strip())
    sym = re.sub(r"^<(.*?) as .*?>", r"\1", sym)  # <T as Trait>::f -> T::f
    return sym.lstrip("<&")


def stage_of(stack):
    names = [clean(s) for s in stack]  # leaf first
    for s in reversed(names):  # root first
        for name, rx in CONTEXTS:
            if rx.search(s):
                return name
    for s in names:
        for name, rx in LEAVES:
            if rx.search(s):
                return name
    return None


counts, total, stack = Counter(), 0, []
# With STAGES_DETAIL=1: the nearest graspd functions within each stage.
detail = {} if os.environ.get("STAGES_DETAIL") else None


def flush():
    global total, stack
    if stack:
        total += 1
        stage = stage_of(stack) or "outside graspd (rayon waiting, allocator, startup)"
        counts[stage] += 1
        if detail is not None:
            near = next((clean(f) for f in stack if clean(f).startswith("graspd::")), "-")
            detail.setdefault(stage, Counter())[re.sub(r"::h[0-9a-f]{16}$", "", near)] += 1
    stack = []


for line in sys.stdin:
    if not line.strip():
        flush()
        continue
    m = frame.match(line)
    if m:
        stack.append(m.group(1))
    else:
        flush()
flush()
print(f"| stage | share of samples ({total} samples) |")
print("| --- | --- |")
for name, n in counts.most_common():
    print(f"| {name} | {100 * n / max(total, 1):.1f}% |")
if detail is not None:
    for name, n in counts.most_common():
        print(f"\n{name}:")
        for f, k in detail.get(name, Counter()).most_common(8):
            print(f"  {100 * k / max(total, 1):5.1f}%  {f}")
