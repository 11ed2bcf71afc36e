-- wrk script: POST a 1,000-candidate, 3-finger search on builtin:unit-sphere.
wrk.method = "POST"
wrk.headers["Content-Type"] = "application/json"
wrk.body = [[{"object": "builtin:unit-sphere", "load": {"gravity": [0, 0, 0], "force": [0, 0, 1]},
 "hand": {"fingers": 3, "mu": 0.5}, "search": {"candidates": 1000, "seed": 1, "top_k": 10}}]]
-- No response() callback: it makes wrk parse every answer in Lua and slows it
-- down; wrk itself reports "Non-2xx or 3xx responses" when there are any.
