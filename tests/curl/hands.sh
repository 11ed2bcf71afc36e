# Hand checks of the curl suite (sourced by run.sh, which defines req, expect, problem,
# $base, $tmp and the auth headers): a Robotiq search with poses in a planning frame,
# the pose-check form of /v1/evaluate, bad hand requests, and the Python client.

robotiq='{"object": "builtin:box", "hand": {"gripper": "builtin:robotiq-2f-85"},
  "object_pose": {"frame_id": "world", "position": [0.5, 0, 0.72], "quaternion": [0, 0, 0, 1]},
  "search": {"candidates": 3000, "top_k": 3},
  "filters": {"approach_cone": {"axis": [0, 0, -1], "half_angle_deg": 30}}}'
req POST /v1/search "${J[@]}" --data-binary "$robotiq"
expect "hands: a Robotiq search on the box returns poses in world" 200 \
  '.pose_frame.frame_id == "world" and (.grasps|length) > 0 and all(.grasps[]; .width <= 0.085 and .approach[2] < -0.86 and .moveit.grasp_pose.header.frame_id == "world" and (.pose.matrix|length) == 4)'
expect "hands: every returned jaw width is the contacts' extent along the closing axis" 200 \
  'all(.grasps[]; ((.contacts[1].position[0] - .contacts[0].position[0]) * .closing[0] + (.contacts[1].position[1] - .contacts[0].position[1]) * .closing[1] + (.contacts[1].position[2] - .contacts[0].position[2]) * .closing[2] - .width) | fabs < 1e-9)'
req POST /v1/search "${J[@]}" --data-binary '{"object": "builtin:box", "hand": {"gripper": "builtin:no-such"}}'
problem "hands: an unknown gripper is 404 at /hand/gripper" 404 not-found /hand/gripper
req POST /v1/search "${J[@]}" --data-binary '{"object": "builtin:box", "search": {"candidates": 1000}, "filters": {"pose_nms": {"translation": 0.01, "rotation_deg": 10}}}'
problem "hands: pose_nms without a hand is 422 at /filters/pose_nms" 422 invalid /filters/pose_nms
req POST /v1/search "${J[@]}" --data-binary '{"object": "builtin:box", "hand": {"gripper": "builtin:robotiq-2f-85"}, "object_pose": {"frame_id": "world", "position": [0, 0, 0], "quaternion": [0, 0, 1, 1]}}'
problem "hands: a non-unit object_pose quaternion is 422" 422 invalid /object_pose/quaternion

poses='{"object": "builtin:box", "hand": "builtin:robotiq-2f-85",
  "poses": [{"position": [0, 0, 0], "quaternion": [0.7071067811865476, 0.7071067811865476, 0, 0]},
            {"position": [0, 0, 0], "quaternion": [0, 0, 0, 1]},
            {"position": [0, 0, 0], "quaternion": [0, 0.7071067811865476, 0, 0.7071067811865476]}]}'
req POST /v1/evaluate "${J[@]}" --data-binary "$poses"
expect "hands: the pose check says ok, aperture, collision" 200 \
  '[.results[].status] == ["ok", "aperture", "collision"] and .results[0].reason == null and (.results[1].reason|length) > 0 and .counts.ok == 1'
req POST /v1/evaluate "${J[@]}" --data-binary '{"object": "builtin:box", "hand": "builtin:robotiq-2f-85", "poses": [{"position": [0, 0], "quaternion": [0, 0, 0, 1]}]}'
problem "hands: a pose position of 2 numbers is 400 at /poses/0/position" 400 malformed /poses/0/position

# A jaw grasp 30 mm off the box's centre: its pads' line misses the centre of mass, so
# only the soft pads' torsion holds it (the weight's moment about the line is
# 0.25 kg * 9.81 * 0.03 m = 0.0736 N m, shared by the two pads).
off_line='{"object": "builtin:box", "hand": "builtin:robotiq-2f-85",
  "poses": [{"position": [0.03, 0, 0], "quaternion": [0.7071067811865476, 0.7071067811865476, 0, 0]}]}'
req POST /v1/evaluate "${J[@]}" --data-binary "$off_line"
expect "quality: a jaw grasp off the centre of mass holds by its pads' torsion" 200 \
  '.results[0].status == "ok" and ((.results[0].contacts[0].torsion * .results[0].contacts[0].normal[1] + .results[0].contacts[1].torsion * .results[0].contacts[1].normal[1]) | fabs - 0.0735750 | fabs) < 1e-6'
expect "quality: that grasp is force closure with its epsilon and the conventions" 200 \
  '.results[0].quality.force_closure == true and .results[0].quality.epsilon > 0 and .quality.cone_edges == 8 and .quality.torque_scale_source == "object_radius" and (.quality.tangent_convention|length) > 50'
req POST /v1/evaluate "${J[@]}" --data-binary "$(jq -c '. + {contact_model: "point"}' <<<"$off_line")"
expect "quality: as point contacts the same pose cannot hold" 200 \
  '.results[0].status == "infeasible" and (.results[0].reason | test("collinear"))'
req POST /v1/evaluate "${J[@]}" --data-binary '{"contacts": [{"position": [0.03, 0, 0], "normal": [1, 0, 0], "mu": 0.5, "gamma": 0.002}, {"position": [-0.03, 0, 0], "normal": [-1, 0, 0], "mu": 0.5, "gamma": 0.002}], "load": {"force": [0, 0, 2], "point": [0, 0.01, 0]}, "quality": true}'
expect "quality: two soft contacts carry a weight off their line and are force closure" 200 \
  '.status == "ok" and all(.fingers[]; .model == "soft" and .gamma == 0.002 and (.friction_use - 1 | fabs) < 1e-9) and .quality.force_closure == true and .quality.epsilon > 0 and .quality.graspnet_score == 0.2'
req POST /v1/evaluate "${J[@]}" --data-binary '{"contacts": [{"position": [0.03, 0, 0], "normal": [1, 0, 0], "mu": 0.5, "model": "soft"}, {"position": [-0.03, 0, 0], "normal": [-1, 0, 0], "mu": 0.5}], "load": {"force": [0, 0, 2]}}'
problem "quality: a soft contact without gamma is 422 at /contacts/0/gamma" 422 invalid /contacts/0/gamma

if command -v python3 >/dev/null; then
    if out=$(GRASPD_TOKEN=$TOKEN python3 "$root/examples/client.py" --url "$base" 2>&1) \
        && [ "$(grep -c "matches the server's moveit block" <<<"$out")" -ge 1 ]; then
        pass "hands: examples/client.py turns the answer into moveit_msgs/Grasp dicts"
    else
        fail "hands: examples/client.py turns the answer into moveit_msgs/Grasp dicts" "$out"
    fi
else
    fail "hands: examples/client.py runs" "python3 is not installed"
fi

# A stored hand, referenced by its id: a Robotiq copy with a narrower stroke.
req GET "/v1/hands/builtin:robotiq-2f-85" "${AUTH[@]}"
jq '.name = "narrow-jaw" | .max_aperture = 0.05' "$tmp/body" > "$tmp/narrow.json"
req POST /v1/hands "${J[@]}" --data-binary @"$tmp/narrow.json"
narrow=$(jq -r .id "$tmp/body")
req POST /v1/search "${J[@]}" --data-binary "{\"object\": \"builtin:box\", \"hand\": {\"gripper\": \"$narrow\"}, \"search\": {\"candidates\": 2000}}"
# Only the 40 mm side fits the stroke. There the pads close straight across it, on one
# vertical line beside the centre of mass, which the sub-optimal method cannot balance
# (no finger force pattern of Method I supplies a moment perpendicular to an axis the
# contacts' line is parallel to): the search says so in the hint.
expect "hands: a search with a stored hand uses it (50 mm stroke: the 60 and 100 mm sides are refused)" 200 \
  '.hand.gripper.name == "narrow-jaw" and .hand.gripper.max_aperture == 0.05 and all(.grasps[]; .width <= 0.05 + 1e-9) and .stats.rejected.aperture > 0 and ((.grasps|length) > 0 or (.hint | contains("aperture")))'
# As point pads, chords across the 40 mm side that miss the centre of mass's vertical
# cannot hold, and the 60 and 100 mm sides do not fit: the hint names the aperture.
req POST /v1/search "${J[@]}" --data-binary "{\"object\": \"builtin:box\", \"hand\": {\"gripper\": \"$narrow\", \"contact_model\": \"point\"}, \"search\": {\"candidates\": 2000}}"
expect "hands: with point pads the narrow jaw finds nothing, and the hint says aperture" 200 \
  '(.grasps|length) == 0 and .stats.rejected.aperture > 0 and (.hint | contains("aperture"))'
