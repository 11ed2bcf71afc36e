"""schemathesis hooks of tests/schemathesis/run.sh (loaded through SCHEMATHESIS_HOOKS).

Generated object and hand ids are random strings, which the service answers with 404
before it computes anything. So that the fuzzed requests reach the force, quality,
search and pose code too, half of the schema-valid (positive) requests of
POST /v1/evaluate and POST /v1/search name a built-in object instead, and half of
those whose hand is a reference name a built-in hand. Any string is a valid id, so a
positive request stays schema-valid; schema-invalid (negative) requests are left as
generated. The choice is a checksum of the generated body: the same every run.
"""

import json
import zlib

import schemathesis

OBJECTS = ["builtin:box", "builtin:can", "builtin:hex-nut", "builtin:mug"]
HANDS = ["builtin:robotiq-2f-85", "builtin:franka-hand", "builtin:barrett-bh8", "builtin:allegro"]
ROUTES = {("POST", "/v1/evaluate"), ("POST", "/v1/search")}


def _pick(body, choices):
    digest = zlib.crc32(json.dumps(body, sort_keys=True, default=str).encode())
    if digest % 2:
        return None
    return choices[(digest // 2) % len(choices)]


@schemathesis.hook
def before_call(ctx, case, **kwargs):
    meta = case.meta
    if meta is None or not meta.generation.mode.is_positive:
        return
    if (case.operation.method.upper(), case.operation.path) not in ROUTES:
        return
    body = case.body
    if not isinstance(body, dict):
        return
    if isinstance(body.get("object"), str):
        obj = _pick(body, OBJECTS)
        if obj is not None:
            body["object"] = obj
    hand = body.get("hand")
    if isinstance(hand, str):
        name = _pick(body, HANDS)
        if name is not None:
            body["hand"] = name
    elif isinstance(hand, dict) and isinstance(hand.get("gripper"), str):
        name = _pick(body, HANDS)
        if name is not None:
            hand["gripper"] = name
