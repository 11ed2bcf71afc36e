-- wrk script: POST a 1,000-candidate, 3-finger search on builtin:unit-sphere.
wrk.method = "POST"
wrk.headers["Content-Type"] = "application/json"
wrk.body = [[{"object": "builtin:unit-sphere", "load": {"gravity": [0, 0, 0], "force": [0, 0, 1]},
 "hand": {"fingers": 3, "mu": 0.5}, "search": {"candidates": 1000, "seed": 1, "top_k": 10}}]]
local bad = 0
function response(status, headers, body)
  if status ~= 200 then bad = bad + 1 end
end
function done(summary, latency, requests)
  io.write(string.format("non-200 answers (last thread): %d\n", bad))
end
