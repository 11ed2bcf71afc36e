#!/usr/bin/env bash
# The curl suite: starts the graspd release binary on a free port with a temporary
# data dir and a token, then drives every route with curl and checks answers with
# jq: good requests, the bad inputs of every route, the paper's Example (a)
# through /v1/evaluate, a graceful stop on SIGTERM, and then every example of the
# README run as printed (tests/readme/run.sh).
#
#   bash tests/curl/run.sh            # uses $GRASPD_BIN or <target>/release/graspd
#
# Last line: "N passed, N failed"; exits non-zero on any failure. A 501 (a route not
# built) or any 5xx is a failure like any other wrong status.
set -u

here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
target=${CARGO_TARGET_DIR:-$root/target}
bin=${GRASPD_BIN:-$target/release/graspd}

# --- tools -------------------------------------------------------------------
need=()
command -v curl >/dev/null || need+=(curl)
command -v jq >/dev/null || need+=(jq)
command -v python3 >/dev/null || need+=(python3)
if [ ${#need[@]} -gt 0 ]; then
    echo "installing ${need[*]} with apt-get" >&2
    if [ "$(id -u)" -eq 0 ]; then sudo=""; else sudo="sudo"; fi
    $sudo apt-get update -qq >&2 && $sudo apt-get install -y -qq "${need[@]}" >&2 || {
        echo "cannot install ${need[*]}"; echo "0 passed, 1 failed"; exit 1; }
fi
if [ ! -x "$bin" ]; then
    echo "no graspd binary at $bin (build it with cargo build --release)"
    echo "0 passed, 1 failed"
    exit 1
fi

# --- bookkeeping ---------------------------------------------------------------
passed=0 failed=0
. "$root/tests/lib/graspd.sh"
graspd_scratch

pass() { passed=$((passed + 1)); echo "ok    $1"; }
fail() { failed=$((failed + 1)); echo "FAIL  $1"; [ -n "${2:-}" ] && echo "      $2" | head -c 600 && echo; }

TOKEN="curl-suite-token"
AUTH=(-H "authorization: Bearer $TOKEN")

# req METHOD PATH [curl args...]: sets $status, $ctype and the body in $tmp/body.
req() {
    local method=$1 path=$2; shift 2
    local out
    out=$(curl -sS -o "$tmp/body" -D "$tmp/headers" -w '%{http_code} %{content_type}' \
        -X "$method" "$@" "$base$path" 2>"$tmp/curl_err") || true
    status=${out%% *}
    ctype=${out#* }
    # Every problem answered is kept for tests/plain-words.sh (run by run-all after this).
    if [ "$ctype" = "application/problem+json" ]; then
        mkdir -p "$target/problems" && { tr -d '\n' < "$tmp/body"; echo; } >> "$target/problems/curl.jsonl"
    fi
}
body() { cat "$tmp/body"; }
header() { grep -i "^$1:" "$tmp/headers" | head -1 | cut -d' ' -f2- | tr -d '\r'; }

# expect NAME STATUS [JQ-FILTER]: the last response had STATUS and the filter holds.
expect() {
    local name=$1 want=$2 filter=${3:-}
    if [ "$status" != "$want" ]; then fail "$name" "status $status, want $want: $(body)"; return; fi
    if [ -n "$filter" ] && ! jq -e "$filter" "$tmp/body" >/dev/null 2>&1; then
        fail "$name" "jq '$filter' does not hold on: $(body)"; return
    fi
    pass "$name"
}

# problem NAME STATUS TYPE [POINTER]: an RFC 9457 problem of that type (and pointer).
problem() {
    local name=$1 want=$2 type=$3 pointer=${4-__any__}
    if [ "$status" != "$want" ]; then fail "$name" "status $status, want $want: $(body)"; return; fi
    if [ "$ctype" != "application/problem+json" ]; then fail "$name" "content type $ctype"; return; fi
    local f=".type == \"urn:graspd:problem:$type\" and .status == $want and (.title|length) > 0 and (.detail|length) > 0 and (.pointer|type) == \"string\""
    [ "$pointer" != "__any__" ] && f="$f and .pointer == \"$pointer\""
    if ! jq -e "$f" "$tmp/body" >/dev/null 2>&1; then fail "$name" "not the expected problem: $(body)"; return; fi
    pass "$name"
}

# problem_in NAME "S1 S2" POINTER: a problem with one of the statuses, at POINTER.
problem_in() {
    local name=$1 wants=$2 pointer=$3
    case " $wants " in *" $status "*) ;; *) fail "$name" "status $status, want one of $wants: $(body)"; return ;; esac
    if [ "$ctype" != "application/problem+json" ]; then fail "$name" "content type $ctype"; return; fi
    if ! jq -e ".pointer == \"$pointer\" and .status == $status" "$tmp/body" >/dev/null 2>&1; then
        fail "$name" "pointer is not $pointer: $(body)"; return
    fi
    pass "$name"
}

# --- start the service ----------------------------------------------------------
GRASPD_TOKEN=$TOKEN graspd_start "$tmp/log" --data-dir "$tmp/data" \
    --max-json-bytes 65536 --max-upload-bytes 1048576 --max-candidates 5000
if [ -z "$base" ]; then
    echo "graspd did not start:"; cat "$tmp/log"; echo "0 passed, 1 failed"; exit 1
fi
echo "graspd at $base (pid $pid)"

# --- probes, metrics, contract ----------------------------------------------------
req GET /healthz;       expect "GET /healthz is ok without a token" 200 '.status == "ok"'
req GET /readyz;        expect "GET /readyz is ready without a token" 200 '.status == "ready"'
req GET /metrics "${AUTH[@]}"
if [ "$status" = 200 ] && grep -q '^graspd_http_requests_total{route="/healthz",method="GET",status="200"} 1$' "$tmp/body" \
    && grep -q '^# TYPE graspd_http_request_duration_seconds histogram$' "$tmp/body"; then
    pass "GET /metrics counts requests by route and status"
else fail "GET /metrics counts requests by route and status" "$(head -c 400 "$tmp/body")"; fi
req GET /openapi.yaml "${AUTH[@]}"
if [ "$status" = 200 ] && [ "$ctype" = "application/yaml" ] && head -1 "$tmp/body" | grep -q '^openapi: 3.1.0$'; then
    pass "GET /openapi.yaml serves the contract"
else fail "GET /openapi.yaml serves the contract" "status $status $ctype"; fi
rid=$(curl -sS -D - -o /dev/null -H "x-request-id: curl-suite-1" "$base/healthz" | grep -i '^x-request-id:' | tr -d '\r' | cut -d' ' -f2)
[ "$rid" = "curl-suite-1" ] && pass "x-request-id is echoed" || fail "x-request-id is echoed" "got '$rid'"

# --- auth ----------------------------------------------------------------------
req GET /v1/objects;                                   problem "no token is 401" 401 unauthorized
[ "$(header www-authenticate)" = "Bearer" ] && pass "401 carries WWW-Authenticate: Bearer" || fail "401 carries WWW-Authenticate: Bearer"
req GET /v1/objects -H "authorization: Bearer wrong";  problem "wrong token is 401" 401 unauthorized
req GET /v1/objects -H "authorization: Bearer ${TOKEN}x"; problem "token with a suffix is 401" 401 unauthorized
req POST /v1/evaluate -H 'content-type: application/json' --data-binary '{'; problem "POST without a token is 401 before parsing" 401 unauthorized
req GET /metrics;                                      problem "/metrics needs the token" 401 unauthorized

# --- routing ---------------------------------------------------------------------
req GET /v1/nothing "${AUTH[@]}";          problem "unknown route is a 404 problem" 404 no-route
req PUT /v1/evaluate "${AUTH[@]}";         problem "wrong method is a 405 problem" 405 method

# --- /v1/evaluate ------------------------------------------------------------------
J=(-H 'content-type: application/json' "${AUTH[@]}")
EXAMPLE_A='{
  "contacts": [
    {"position": [0.021650635094610966, -0.0125, 0.0], "normal": [0.8660254037844386, -0.5, 0.0], "mu": 0.25},
    {"position": [-0.021650635094610966, -0.0125, 0.0], "normal": [-0.8660254037844386, -0.5, 0.0], "mu": 0.25},
    {"position": [0.0, 0.025, 0.0], "normal": [0.0, 1.0, 0.0], "mu": 0.25}
  ],
  "load": {"force": [0, 0, 10], "point": [0, 0, 0], "couple": [0, 0, 1]}
}'
req POST /v1/evaluate "${J[@]}" --data-binary "$EXAMPLE_A"
if [ "$status" = 501 ]; then
    evaluate_built=0
    fail "paper Example (a) through /v1/evaluate" "501: the force core is not in this build"
else
    evaluate_built=1
    near='def near($x; $y): (($x - $y) | fabs) < 0.01;'
    expect "Example (a): status ok, 3 fingers" 200 '.status == "ok" and (.fingers | length) == 3'
    expect "Example (a): F2 = 6.6667i - 11.5470j + 3.3333k" 200 "$near .fingers[1].equilibrating_force as \$f | near(\$f[0]; 6.6667) and near(\$f[1]; -11.5470) and near(\$f[2]; 3.3333)"
    expect "Example (a): F3 = -13.3333i + 3.3333k" 200 "$near .fingers[2].equilibrating_force as \$f | near(\$f[0]; -13.3333) and near(\$f[1]; 0) and near(\$f[2]; 3.3333)"
    expect "Example (a): F1I = -47.6095i + 27.4874j" 200 "$near .fingers[0].interaction_force as \$f | near(\$f[0]; -47.6095) and near(\$f[1]; 27.4874) and near(\$f[2]; 0)"
    expect "Example (a): F3I = -54.9747j" 200 "$near .fingers[2].interaction_force as \$f | near(\$f[0]; 0) and near(\$f[1]; -54.9747) and near(\$f[2]; 0)"
    expect "Example (a): predicted tan phi 0.25 at every finger" 200 "$near [.fingers[].tan_phi_predicted | near(.; 0.25)] | all"
    expect "Example (a): actual tan phi 0.25 at every finger" 200 "$near [.fingers[].tan_phi_actual | near(.; 0.25)] | all"
    expect "Example (a): equilibrium residual ~ 0" 200 '.residual.force < 1e-9 and .residual.moment < 1e-9'
    expect "Example (a): wrench axis along +z, pitch 0.1 m" 200 "$near near(.wrench_axis.direction[2]; 1) and near(.wrench_axis.pitch; 0.1)"
    req POST /v1/evaluate "${J[@]}" --data-binary "$(echo "$EXAMPLE_A" | jq -c '. + {optimal: true}')"
    expect "Example (a) with optimal: LP equals the sub-optimal max interaction (n-k = 1)" 200 \
        '(.optimal.lp_max_interaction - .max_interaction | fabs) < 1e-3 * (1 + .max_interaction)'
    req POST /v1/evaluate "${J[@]}" --data-binary "$(echo "$EXAMPLE_A" | jq -c '.contacts[2].mu = 0')"
    problem "evaluate: mu = 0 is 422 at /contacts/2/mu" 422 invalid /contacts/2/mu
    req POST /v1/evaluate "${J[@]}" --data-binary "$(echo "$EXAMPLE_A" | jq -c '.contacts |= .[:1]')"
    problem "evaluate: one contact is 422 at /contacts" 422 invalid /contacts
    req POST /v1/evaluate "${J[@]}" --data-binary "$(echo "$EXAMPLE_A" | jq -c '.contacts[0].position = [0, 1]')"
    problem_in "evaluate: a 2-vector position is 400/422 at /contacts/0/position" "400 422" /contacts/0/position
    req POST /v1/evaluate "${J[@]}" --data-binary "$(echo "$EXAMPLE_A" | jq -c '.contacts[1].mu = "high"')"
    problem "evaluate: a string mu is 400 at /contacts/1/mu" 400 malformed /contacts/1/mu
    req POST /v1/evaluate "${J[@]}" --data-binary "$(echo "$EXAMPLE_A" | jq -c '.method = "III"')"
    problem "evaluate: a method outside the set is 400 at /method" 400 malformed /method
    req POST /v1/evaluate "${J[@]}" --data-binary "$(echo "$EXAMPLE_A" | jq -c '.safty = 2')"
    problem "evaluate: an unknown field (a typo) is 400, as on every JSON route" 400 malformed
    grep -q safty "$tmp/body" && pass "evaluate: the refusal names the unknown field" || fail "evaluate: the refusal names the unknown field" "$(body)"
    req POST /v1/evaluate "${J[@]}" --data-binary "$(echo "$EXAMPLE_A" | jq -c '. + {object: "builtin:no-such-thing"}')"
    problem "evaluate: unknown object is 404" 404 not-found
fi
req POST /v1/evaluate "${J[@]}" --data-binary '{"contacts": [';   problem "evaluate: truncated JSON is 400" 400 malformed
req POST /v1/evaluate "${J[@]}" --data-binary 'contacts=1';       problem "evaluate: not JSON is 400" 400 malformed
req POST /v1/evaluate "${J[@]}" --data-binary '[1,2,3]';          problem "evaluate: an array is 400" 400 malformed
req POST /v1/evaluate "${AUTH[@]}" -H 'content-type: text/plain' --data-binary "$EXAMPLE_A"
problem "evaluate: text/plain is 415" 415 media-type
req POST /v1/evaluate "${AUTH[@]}" --data-binary "$EXAMPLE_A"
problem "evaluate: a form content type is 415" 415 media-type
head -c 200000 /dev/zero | tr '\0' ' ' > "$tmp/huge.json"
# Over-limit bodies: without `Expect: 100-continue` the server reads and throws away
# the refused body (up to 8 MiB) before answering, so curl reads the 413 rather than a
# reset; with it, the server answers before any body byte is sent.
HUGE=(-H 'Expect: 100-continue' --data-binary @"$tmp/huge.json")
req POST /v1/evaluate "${J[@]}" -H 'Expect:' --data-binary @"$tmp/huge.json"
problem "evaluate: a 200 kB body over the 64 kB limit is 413 (body sent)" 413 body-too-large
req POST /v1/evaluate "${J[@]}" "${HUGE[@]}"
problem "evaluate: a 200 kB body over the 64 kB limit is 413 (Expect: 100-continue)" 413 body-too-large

# --- /v1/search ----------------------------------------------------------------------
SEARCH='{"object": "builtin:unit-sphere", "load": {"force": [0, 0, 1]},
         "hand": {"fingers": 3, "mu": 0.5}, "search": {"candidates": 500, "seed": 1, "top_k": 3}}'
req POST /v1/search "${J[@]}" --data-binary "$SEARCH"
if [ "$status" = 501 ]; then
    search_built=0
    fail "search on builtin:unit-sphere" "501: search is not in this build"
else
    search_built=1
    expect "search: ranked grasps on builtin:unit-sphere" 200 \
        '(.grasps | length) >= 1 and .grasps[0].rank == 1 and (.grasps[0].contacts | length) == 3 and .stats.evaluated > 0'
    expect "search: ranks are in order of score" 200 '[.grasps[].score] as $s | $s == ($s | sort | reverse)'
    req POST /v1/search "${J[@]}" --data-binary "$SEARCH"
    cp "$tmp/body" "$tmp/search1"
    req POST /v1/search "${J[@]}" --data-binary "$SEARCH"
    if [ "$(jq -c 'del(.stats.elapsed_ms)' "$tmp/search1")" = "$(jq -c 'del(.stats.elapsed_ms)' "$tmp/body")" ]; then
        pass "search: same request and seed, same answer"
    else fail "search: same request and seed, same answer"; fi
    req POST /v1/search "${J[@]}" --data-binary "$(echo "$SEARCH" | jq -c '.object = "builtin:no-such-thing"')"
    problem "search: unknown object is 404" 404 not-found
    req POST /v1/search "${J[@]}" --data-binary "$(echo "$SEARCH" | jq -c '.hand.fingers = 11')"
    problem "search: 11 fingers is 422 at /hand/fingers" 422 invalid /hand/fingers
    req POST /v1/search "${J[@]}" --data-binary "$(echo "$SEARCH" | jq -c '.hand.mu = -1')"
    problem "search: negative mu is 422 at /hand/mu" 422 invalid /hand/mu
    req POST /v1/search "${J[@]}" --data-binary "$(echo "$SEARCH" | jq -c '.hand.fingers = "three"')"
    problem "search: fingers as a string is 400 at /hand/fingers" 400 malformed /hand/fingers
    req POST /v1/search "${J[@]}" --data-binary "$(echo "$SEARCH" | jq -c '.search.candidates = 0')"
    problem "search: zero candidates is 422 at /search/candidates" 422 invalid /search/candidates
fi
req POST /v1/search "${J[@]}" --data-binary "$(echo "$SEARCH" | jq -c '.search.candidates = 5001')"
problem "search: candidates over --max-candidates is 413 at /search/candidates" 413 too-large /search/candidates
req POST /v1/search "${J[@]}" --data-binary '{"object": ';          problem "search: truncated JSON is 400" 400 malformed
req POST /v1/search "${AUTH[@]}" -H 'content-type: application/xml' --data-binary '<search/>'
problem "search: application/xml is 415" 415 media-type
req POST /v1/search "${J[@]}" "${HUGE[@]}"; problem "search: body over the limit is 413" 413 body-too-large

# --- objects -------------------------------------------------------------------------
req GET /v1/objects "${AUTH[@]}"
expect "objects: the built-ins are listed" 200 \
    '[.objects[].id] as $ids | ["builtin:hex-nut","builtin:unit-sphere","builtin:ball-40mm","builtin:can","builtin:box","builtin:mug","builtin:screwdriver"] | all(. as $b | $ids | index($b))'
req GET /v1/objects/builtin:hex-nut "${AUTH[@]}";  expect "objects: GET builtin:hex-nut" 200 '.id == "builtin:hex-nut" and .builtin == true and (.report | type) == "object"'
req GET /v1/objects/no-such-id "${AUTH[@]}";       problem "objects: unknown id is 404" 404 not-found
req GET /v1/objects/builtin:nothing "${AUTH[@]}";  problem "objects: unknown built-in is 404" 404 not-found
req DELETE /v1/objects/builtin:box "${AUTH[@]}";   problem "objects: a built-in cannot be deleted (403)" 403 read-only
req DELETE /v1/objects/no-such-id "${AUTH[@]}";    problem "objects: deleting an unknown id is 404" 404 not-found

# A closed tetrahedron, 10 mm edges, as ASCII STL in millimetres.
cat > "$tmp/tet.stl" <<'STL'
solid tet
facet normal 0 0 -1
 outer loop
  vertex 0 0 0
  vertex 0 10 0
  vertex 10 0 0
 endloop
endfacet
facet normal 0 -1 0
 outer loop
  vertex 0 0 0
  vertex 10 0 0
  vertex 0 0 10
 endloop
endfacet
facet normal -1 0 0
 outer loop
  vertex 0 0 0
  vertex 0 0 10
  vertex 0 10 0
 endloop
endfacet
facet normal 0.577 0.577 0.577
 outer loop
  vertex 10 0 0
  vertex 0 10 0
  vertex 0 0 10
 endloop
endfacet
endsolid tet
STL
OCT=(-H 'content-type: application/octet-stream' "${AUTH[@]}")
req POST "/v1/objects?format=stl&units=mm&name=tet" "${OCT[@]}" --data-binary @"$tmp/tet.stl"
if [ "$status" = 501 ]; then
    fail "object uploads" "501: the object store is not in this build"
else
    expect "objects: upload an STL in mm is 201" 201 '.report.triangle_count == 4 and .triangles == 4 and .builtin == false and (.id | length) > 0 and .report.units == "mm"'
    id=$(jq -r .id "$tmp/body")
    expect "objects: the report is in metres (10 mm box = 0.01 m)" 201 \
        '(.report.bbox_max[0] - 0.01 | fabs) < 1e-9 and (.report.bbox_min[0] | fabs) < 1e-9 and .report.watertight'
    [ "$(header location)" = "/v1/objects/$id" ] && pass "objects: 201 has Location" || fail "objects: 201 has Location" "$(header location)"
    req POST "/v1/objects?format=stl&units=mm&name=tet" "${OCT[@]}" --data-binary @"$tmp/tet.stl"
    expect "objects: the same upload again is 200 with the same id" 200 ".id == \"$id\""
    req POST "/v1/objects?format=stl&units=mm&name=tet&crease_angle_deg=10" "${OCT[@]}" --data-binary @"$tmp/tet.stl"
    expect "objects: another crease angle is another object, reported" 201 ".id != \"$id\" and .report.crease_angle_deg == 10"
    cid=$(jq -r .id "$tmp/body")
    req DELETE "/v1/objects/$cid" "${AUTH[@]}"; expect "objects: DELETE the creased upload" 200 ".id == \"$cid\" and .deleted == true"
    req GET /v1/objects "${AUTH[@]}";          expect "objects: the upload is listed" 200 "[.objects[].id] | index(\"$id\") != null"
    req GET "/v1/objects/$id" "${AUTH[@]}";    expect "objects: GET the upload" 200 ".id == \"$id\" and .builtin == false"
    req GET /metrics "${AUTH[@]}"
    grep -q '^graspd_objects_stored 1$' "$tmp/body" && pass "metrics: store size counts the upload" || fail "metrics: store size counts the upload" "$(grep objects_stored "$tmp/body")"
    req DELETE "/v1/objects/$id" "${AUTH[@]}"; expect "objects: DELETE the upload" 200 ".id == \"$id\" and .deleted == true"
    req GET "/v1/objects/$id" "${AUTH[@]}";    problem "objects: a deleted object is 404" 404 not-found
    printf 'solid junk\nfacet normal x y z\nendsolid\n' > "$tmp/junk.stl"
    req POST "/v1/objects?format=stl" "${OCT[@]}" --data-binary @"$tmp/junk.stl"
    problem_in "objects: a garbage ASCII STL is 422" 422 ""
    : > "$tmp/empty.stl"
    req POST "/v1/objects?format=stl" "${OCT[@]}" --data-binary @"$tmp/empty.stl"
    problem_in "objects: an empty file is 422" "400 422" ""
    # A URDF bundle: one link whose collision mesh is a part of the bundle.
    cat > "$tmp/robot.urdf" <<'URDF'
<?xml version="1.0"?>
<robot name="tet_robot">
  <link name="tet">
    <inertial><mass value="0.05"/><origin xyz="0.0025 0.0025 0.0025"/>
      <inertia ixx="1e-6" ixy="0" ixz="0" iyy="1e-6" iyz="0" izz="1e-6"/></inertial>
    <collision><geometry><mesh filename="meshes/tet.stl" scale="0.001 0.001 0.001"/></geometry></collision>
  </link>
</robot>
URDF
    req POST "/v1/objects?format=urdf&name=tet-robot" "${AUTH[@]}" \
        -F "robot.urdf=@$tmp/robot.urdf" -F "meshes/tet.stl=@$tmp/tet.stl"
    expect "objects: a URDF bundle upload" 201 '.report.triangle_count == 4 and .mass == 0.05 and .format == "urdf"'
    sed 's|meshes/tet.stl|../../outside.stl|' "$tmp/robot.urdf" > "$tmp/escape.urdf"
    req POST "/v1/objects?format=urdf" "${AUTH[@]}" -F "robot.urdf=@$tmp/escape.urdf" -F "meshes/tet.stl=@$tmp/tet.stl"
    [ "$status" = 422 ] && pass "objects: a URDF mesh path escaping the bundle is 422" || fail "objects: a URDF mesh path escaping the bundle is 422" "$status $(body)"
    # Real models (tests/fixtures/models/LICENSES.md): a .glb, a .dae, a decomposed URDF.
    models="$root/tests/fixtures/models"
    req POST "/v1/objects?format=glb&name=box" "${OCT[@]}" --data-binary @"$models/gltf_box/Box.glb"
    expect "objects: a .glb upload (Khronos Box, 1 m cube)" 201 \
        '.format == "glb" and .report.triangle_count == 12 and .report.watertight and (.report.volume - 1 | fabs) < 1e-6 and .report.scene_meshes == ["Mesh"]'
    req POST "/v1/objects?format=dae&name=knuckle" "${OCT[@]}" --data-binary @"$models/robotiq_2f_85/meshes/left_knuckle.dae"
    expect "objects: a .dae upload (Robotiq 2F-85 knuckle, in metres)" 201 \
        '.format == "dae" and .report.triangle_count > 100 and ([range(3) as $k | .report.bbox_max[$k] - .report.bbox_min[$k]] | max) < 0.1'
    duck=(-F "duck_vhacd.urdf=@$models/pybullet/duck_vhacd.urdf" -F "duck.obj=@$models/pybullet/duck.obj" -F "duck_vhacd.obj=@$models/pybullet/duck_vhacd.obj")
    req POST "/v1/objects?format=urdf&name=duck" "${AUTH[@]}" "${duck[@]}"
    expect "objects: a URDF with a VHACD collision takes its visual mesh (surface=auto)" 201 \
        '.report.surface == "visual" and .report.surface_requested == "auto" and (.report.surface_reason | test("decomposition")) and .report.links[0].geometry == "visual" and (.report.links[0].reason | test("decomposition")) and .mass == 0.1'
    req POST "/v1/objects?format=urdf&name=duck&surface=collision" "${AUTH[@]}" "${duck[@]}"
    expect "objects: surface=collision drops the decomposition's buried faces" 201 \
        '.report.links[0].geometry == "collision" and .report.closed_components >= 2 and .report.interior_faces_dropped > 0'
    req POST "/v1/objects?format=glb&surface=visual" "${OCT[@]}" --data-binary @"$models/gltf_box/Box.glb"
    problem "objects: surface on a mesh format is 400" 400 bad-query
    head -c 1000 "$models/gltf_box/Box.glb" > "$tmp/cut.glb"
    req POST "/v1/objects?format=glb" "${OCT[@]}" --data-binary @"$tmp/cut.glb"
    problem_in "objects: a truncated .glb is 422" 422 ""
fi
for evil in "../../etc/passwd" "/etc/passwd" "meshes/../../x.stl" 'C:\x.stl'; do
    req POST "/v1/objects?format=urdf" "${AUTH[@]}" -F "robot.urdf=@$tmp/tet.stl" -F "$evil=@$tmp/tet.stl"
    problem "objects: bundle part named '$evil' is refused (422 at /parts/1)" 422 invalid /parts/1
done
[ -z "$(find "$tmp" -path "$tmp/data" -prune -o \( -name passwd -o -name x.stl -o -name outside.stl \) -print)" ] && pass "objects: nothing was written outside the data dir" || fail "objects: nothing was written outside the data dir"
req POST "/v1/objects?format=urdf" "${AUTH[@]}" -F "meshes/tet.stl=@$tmp/tet.stl"
problem "objects: a bundle without a .urdf part is 422" 422 invalid /parts
req POST "/v1/objects?format=3mf" "${OCT[@]}" --data-binary @"$tmp/tet.stl";     problem "objects: format=3mf is 400" 400 bad-query
req POST "/v1/objects" "${OCT[@]}" --data-binary @"$tmp/tet.stl"
expect "objects: no format, an STL's bytes: read as STL and said so" 201 '.report.detected_format == "stl" and .format == "stl"'
printf 'v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n' > "$tmp/tri.obj"
req POST "/v1/objects?format=stl" "${OCT[@]}" --data-binary @"$tmp/tri.obj"
problem "objects: an OBJ sent as format=stl is 422 naming both" 422 unusable-object
jq -e '.code == "wrong_format" and (.detail | contains("looks like an OBJ file, not stl"))' "$tmp/body" >/dev/null \
    && pass "objects: the wrong format's detail names both" || fail "objects: the wrong format's detail names both" "$(body)"
printf 'hello' > "$tmp/hello.txt"
req POST "/v1/objects" "${OCT[@]}" --data-binary @"$tmp/hello.txt";             problem "objects: no format and no recognisable bytes is 400" 400 bad-query
req POST "/v1/objects?format=stl&units=furlong" "${OCT[@]}" --data-binary @"$tmp/tet.stl"; problem "objects: units=furlong is 400" 400 bad-query
req POST "/v1/objects?format=stl&units=mm&crease_angle_deg=200" "${OCT[@]}" --data-binary @"$tmp/tet.stl"; problem "objects: crease_angle_deg=200 is 400" 400 bad-query
req POST "/v1/objects?format=stl" "${J[@]}" --data-binary '{}';                 problem "objects: a JSON body for an STL is 415" 415 media-type
req POST "/v1/objects?format=urdf" "${OCT[@]}" --data-binary @"$tmp/robot.urdf" 2>/dev/null; problem "objects: a URDF not as multipart is 415" 415 media-type
head -c 2000000 /dev/zero > "$tmp/huge.stl"
req POST "/v1/objects?format=stl" "${OCT[@]}" -H 'Expect: 100-continue' --data-binary @"$tmp/huge.stl";   problem "objects: a 2 MB upload over the 1 MB limit is 413" 413 body-too-large

# --- hands ---------------------------------------------------------------------------
req GET /v1/hands "${AUTH[@]}"
expect "hands: the built-ins are listed, sorted by id" 200 \
    '[.hands[].id] as $ids | ($ids == ($ids | sort)) and (["builtin:robotiq-2f-85","builtin:franka-hand","builtin:barrett-bh8","builtin:allegro"] | all(. as $b | $ids | index($b)))'
req GET /v1/hands/builtin:robotiq-2f-85 "${AUTH[@]}"
expect "hands: GET a built-in as JSON" 200 '.name == "robotiq-2f-85" and .type == "parallel_jaw" and .max_aperture == 0.085'
cp "$tmp/body" "$tmp/robotiq.json"
HAND=$(jq -c '.name = "curl-jaw" | .max_force = 100' "$tmp/robotiq.json")
req POST /v1/hands "${J[@]}" --data-binary "$HAND"
expect "hands: POST a JSON description is 201" 201 '.name == "curl-jaw" and .type == "parallel_jaw" and .fingers == 2 and .description.max_force == 100 and (.id | length) == 32'
hid=$(jq -r .id "$tmp/body")
[ "$(header location)" = "/v1/hands/$hid" ] && pass "hands: 201 has Location" || fail "hands: 201 has Location" "$(header location)"
req POST /v1/hands "${J[@]}" --data-binary "$HAND"
expect "hands: the same description again is 200 with the same id" 200 ".id == \"$hid\""
cat > "$tmp/hand.yaml" <<'YAML'
# A three-finger hand written by hand, in YAML.
name: curl-three-finger
type: multi_finger
min_aperture: 0.0
max_aperture: 0.15
finger_width: 0.02
finger_depth: 0.08
finger_thickness: 0.01
pad_length: 0.02
palm: {x: 0.1, y: 0.1, z: 0.05}
max_force: 10
mu: 0.5
fingertips:
  count: 3
  fingers:
    - {name: f1, pad_normal: radial, workspace: {shape: annulus, r_min: 0.0, r_max: 0.08, z_min: 0.02, z_max: 0.12, azimuth_deg: [-30, 30]}}
    - {name: f2, pad_normal: radial, workspace: {shape: annulus, r_min: 0.0, r_max: 0.08, z_min: 0.02, z_max: 0.12, azimuth_deg: [90, 150]}}
    - {name: f3, pad_normal: radial, workspace: {shape: annulus, r_min: 0.0, r_max: 0.08, z_min: 0.02, z_max: 0.12, azimuth_deg: [210, 270]}}
YAML
req POST /v1/hands "${AUTH[@]}" -H 'content-type: application/yaml' --data-binary @"$tmp/hand.yaml"
expect "hands: POST a YAML description is 201" 201 '.name == "curl-three-finger" and .fingers == 3 and .type == "multi_finger"'
yid=$(jq -r .id "$tmp/body")
req POST /v1/hands "${AUTH[@]}" -H 'content-type: text/yaml' --data-binary @"$tmp/hand.yaml"
expect "hands: the same YAML as text/yaml is 200 with the same id" 200 ".id == \"$yid\""
req GET /v1/hands "${AUTH[@]}"
expect "hands: both stored hands are listed with their summaries" 200 \
    "[.hands[] | select(.id == \"$hid\" or .id == \"$yid\")] | length == 2 and (map(select(.id == \"$hid\"))[0] | .max_force == 100 and .max_aperture == 0.085 and .fingers == 2)"
req GET "/v1/hands/$yid" "${AUTH[@]}" -H 'accept: application/yaml'
if [ "$status" = 200 ] && [ "$ctype" = "application/yaml" ] && grep -q '^name: curl-three-finger$' "$tmp/body" && grep -q '^type: multi_finger$' "$tmp/body"; then
    pass "hands: GET one as YAML"
else fail "hands: GET one as YAML" "status $status $ctype: $(head -c 300 "$tmp/body")"; fi
req GET "/v1/hands/$yid" "${AUTH[@]}"
expect "hands: GET one as JSON by default" 200 '.name == "curl-three-finger" and (.fingertips.fingers | length) == 3'
req GET /v1/hands/no-such-hand "${AUTH[@]}";           problem "hands: unknown id is 404" 404 not-found
req GET /v1/hands/builtin:no-such "${AUTH[@]}";        problem "hands: unknown built-in is 404" 404 not-found
req POST /v1/hands "${AUTH[@]}" --data-binary "$HAND"; problem "hands: a form content type is 415" 415 media-type
jq -e '.detail | contains("application/json") and contains("application/yaml")' "$tmp/body" >/dev/null \
    && pass "hands: the 415 says what is accepted" || fail "hands: the 415 says what is accepted" "$(body)"
req POST /v1/hands "${AUTH[@]}" -H 'content-type: text/plain' --data-binary "$HAND"; problem "hands: text/plain is 415" 415 media-type
req POST /v1/hands "${J[@]}" --data-binary "$(echo "$HAND" | jq -c '.min_aperture = -0.01')"
problem "hands: a negative aperture is 422 at /min_aperture" 422 invalid /min_aperture
req POST /v1/hands "${J[@]}" --data-binary "$(echo "$HAND" | jq -c '.max_force = "strong"')"
problem "hands: a string max_force is 400 at /max_force" 400 malformed /max_force
req POST /v1/hands "${AUTH[@]}" -H 'content-type: application/yaml' --data-binary "$(sed 's/count: 3/count: 2/' "$tmp/hand.yaml")"
problem "hands: a YAML count that disagrees with the fingers is 422 at /fingertips/fingers" 422 invalid /fingertips/fingers
# A hand from its URDF: the workspaces and the TCP offset are derived from the fixture.
req GET "/v1/hands/$yid" "${AUTH[@]}"
URDF_HAND=$(jq -c --rawfile xml "$root/tests/fixtures/hand_three_finger.urdf" \
    '.name = "curl-urdf-hand" | .fingertips.fingers |= map(del(.workspace))
     | .urdf = {xml: $xml, base_link: "flange", tcp_link: "tcp", fingertip_links: ["f1_tip", "f2_tip", "f3_tip"]}' "$tmp/body")
req POST /v1/hands "${J[@]}" --data-binary "$URDF_HAND"
expect "hands: a URDF hand gets its workspaces and TCP offset derived" 201 \
    '([.description.fingertips.fingers[].workspace.shape] == ["box","box","box"]) and (.description.urdf.tcp_in_base.position | length) == 3'
req POST /v1/hands "${J[@]}" --data-binary "$(echo "$URDF_HAND" | jq -c '.urdf.tcp_link = "wrist"')"
problem "hands: a URDF without the tcp_link is 422 at /urdf/tcp_link" 422 invalid /urdf/tcp_link
jq -e '.detail | contains("\"wrist\" is not in the URDF; it has: flange, palm, tcp")' "$tmp/body" >/dev/null \
    && pass "hands: the missing link's error lists the URDF's links" || fail "hands: the missing link's error lists the URDF's links" "$(body)"
req POST /v1/hands "${J[@]}" --data-binary "$(echo "$URDF_HAND" | jq -c '.urdf.fingertip_links[2] = "loose"')"
problem "hands: a fingertip not joined to the palm is 422 at /urdf/fingertip_links/2" 422 invalid /urdf/fingertip_links/2
req POST /v1/hands "${J[@]}" --data-binary "$(echo "$URDF_HAND" | jq -c '.urdf.xml = "<robot"')"
problem "hands: unparsable URDF XML is 422 at /urdf/xml" 422 invalid /urdf/xml
req DELETE /v1/hands/builtin:allegro "${AUTH[@]}";     problem "hands: a built-in cannot be deleted (403, as for objects)" 403 read-only
req DELETE "/v1/hands/$hid" "${AUTH[@]}"
expect "hands: DELETE a stored hand answers as for objects" 200 ".id == \"$hid\" and .deleted == true"
req GET "/v1/hands/$hid" "${AUTH[@]}";                 problem "hands: a deleted hand is 404" 404 not-found
req DELETE "/v1/hands/$hid" "${AUTH[@]}";              problem "hands: deleting it again is 404" 404 not-found
req GET /v1/hands "${AUTH[@]}"
expect "hands: the other stored hand is still listed" 200 "[.hands[].id] | index(\"$yid\") != null and index(\"$hid\") == null"
[ -f "$tmp/data/hands/$yid.json" ] && pass "hands: stored under <data-dir>/hands/<id>.json" || fail "hands: stored under <data-dir>/hands/<id>.json" "$(ls "$tmp/data/hands" 2>&1)"

req GET /metrics "${AUTH[@]}"
if grep -q '^graspd_http_requests_total{route="/v1/hands/{id}",method="GET",status="200"} ' "$tmp/body" && ! grep -q "$yid" "$tmp/body" \
    && grep -q '^graspd_hands_stored 2$' "$tmp/body"; then
    pass "metrics: hand requests are labelled by route template, not by id; stored hands counted"
else fail "metrics: hand requests are labelled by route template, not by id; stored hands counted" "$(grep hands "$tmp/body")"; fi

# --- hands: poses, pose checks, the Python client ------------------------------------------
. "$here/hands.sh"

# --- batch jobs --------------------------------------------------------------------------
job='{"objects": ["builtin:can", "builtin:nope"], "hands": ["builtin:robotiq-2f-85"], "loads": [{"mass": 0.2}, {"mass": 0.3}], "search": {"candidates": 300, "seed": 1}}'
req POST /v1/jobs "${J[@]}" --data-binary "$job"
expect "jobs: POST answers 202 queued with its total" 202 '.status == "queued" and .total == 4 and (.id | length) == 32'
jid=$(jq -r .id "$tmp/body")
[ "$(header location)" = "/v1/jobs/$jid" ] && pass "jobs: Location names the job" || fail "jobs: Location names the job" "$(header location)"
# The results stream ends when the job does: every line, in item order.
req GET "/v1/jobs/$jid/results" "${AUTH[@]}"
if [ "$status" = 200 ] && [ "$ctype" = "application/x-ndjson" ] \
    && [ "$(jq -s 'map(.index) == [0, 1, 2, 3]' "$tmp/body")" = true ] \
    && [ "$(jq -s '[.[] | .status] == ["ok", "ok", "failed", "failed"]' "$tmp/body")" = true ] \
    && [ "$(jq -s '.[2].problem.type' "$tmp/body")" = '"urn:graspd:problem:not-found"' ]; then
    pass "jobs: NDJSON results, one line an item in order, the bad object's items failed alone"
else fail "jobs: NDJSON results, one line an item in order, the bad object's items failed alone" "$status $ctype $(head -c 300 "$tmp/body")"; fi
first=$(jq -sc '.[0].request' "$tmp/body")
req POST /v1/search "${J[@]}" --data-binary "$first"
single=$(jq -c 'del(.stats.elapsed_ms)' "$tmp/body")
req GET "/v1/jobs/$jid/results" "${AUTH[@]}"
[ "$(jq -sc '.[0].response | del(.stats.elapsed_ms)' "$tmp/body")" = "$single" ] \
    && pass "jobs: an item's response is the single call's" || fail "jobs: an item's response is the single call's"
req GET "/v1/jobs/$jid" "${AUTH[@]}"
expect "jobs: done, with its summary per object and hand" 200 '.status == "done" and .done == 4 and .failed == 2 and (.summary.rows | length) == 2 and .summary.rows[1].failures["not-found"] == 2'
req POST /v1/jobs "${J[@]}" --data-binary "$job"
expect "jobs: the same job again is answered from the store" 200 ".id == \"$jid\" and .status == \"done\""
req GET /v1/jobs/0123456789abcdef0123456789abcdef "${AUTH[@]}"; problem "jobs: an unknown job is 404" 404 not-found
req POST /v1/jobs "${J[@]}" --data-binary '{"objects": ["builtin:can"], "items": []}'; problem "jobs: items and objects together are 422" 422 invalid /objects

# --- no 500 anywhere, every answer counted -------------------------------------------------
req GET /metrics "${AUTH[@]}"
if grep -E '^graspd_http_requests_total\{.*status="5[0-9][0-9]"\}' "$tmp/body" | grep -v 'status="50[13]"' | grep -q .; then
    fail "no 500 was answered" "$(grep 'status="5' "$tmp/body")"
else pass "no 500 was answered"; fi

# --- graceful stop ------------------------------------------------------------------------
kill -TERM "$pid"
code=0; wait "$pid" || code=$?
pid=""
[ "$code" = 0 ] && pass "SIGTERM stops graspd with status 0" || fail "SIGTERM stops graspd with status 0" "exit $code"
grep -q '"graspd stopped"' "$tmp/log" && pass "shutdown is logged" || fail "shutdown is logged"

# --- the README's examples, run as printed, on a service of their own -----------------
readme_out=$(GRASPD_BIN="$bin" bash "$root/tests/readme/run.sh" 2>&1)
echo "$readme_out" | grep -E '^(ok|FAIL) '
readme_tally=$(echo "$readme_out" | tail -1)
if [[ $readme_tally =~ ^([0-9]+)\ passed,\ ([0-9]+)\ failed$ ]]; then
    passed=$((passed + BASH_REMATCH[1])); failed=$((failed + BASH_REMATCH[2]))
else
    fail "the README's examples ran" "$readme_out"
fi

echo
echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
