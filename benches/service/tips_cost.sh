#!/usr/bin/env bash
# The fingertip patch's cost: the median stats.elapsed_ms of 7 searches (3,000 candidates,
# seed 1, top 5) with the Allegro as built in and the same description without its
# tip_radius (point fingertips, no patch), on three built-ins.
#
#   bash benches/service/tips_cost.sh http://127.0.0.1:8080
set -u
base=${1:?usage: tips_cost.sh BASE_URL (a running graspd serve)}
desc=$(curl -s $base/v1/hands/builtin:allegro)
plain=$(echo "$desc" | jq -c 'del(.fingertips.tip_radius) | .name = "allegro-points"')
tips=$(echo "$desc" | jq -c '.name = "allegro-tips"')
for obj in builtin:box builtin:can builtin:mug; do
  for which in tips plain; do
    h=${!which}
    ts=()
    for i in 1 2 3 4 5 6 7; do
      t=$(curl -s $base/v1/search -H 'content-type: application/json' -d '{"object":"'$obj'","hand":{"gripper":'"$h"',"mu":0.8},"load":{"mass":0.1},"search":{"candidates":3000,"seed":1,"top_k":5}}' | jq '.stats.elapsed_ms')
      ts+=($t)
    done
    med=$(printf '%s\n' "${ts[@]}" | sort -g | sed -n 4p)
    echo "$obj $which median_ms=$med"
  done
done
