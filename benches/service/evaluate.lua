-- wrk script: POST the paper's Example (a) (3 fingers) to /v1/evaluate.
wrk.method = "POST"
wrk.headers["Content-Type"] = "application/json"
wrk.body = [[{"contacts": [
 {"position": [0.021650635094610966, -0.0125, 0.0], "normal": [0.8660254037844386, -0.5, 0.0], "mu": 0.25},
 {"position": [-0.021650635094610966, -0.0125, 0.0], "normal": [-0.8660254037844386, -0.5, 0.0], "mu": 0.25},
 {"position": [0.0, 0.025, 0.0], "normal": [0.0, 1.0, 0.0], "mu": 0.25}],
 "load": {"force": [0, 0, 10], "point": [0, 0, 0], "couple": [0, 0, 1]}}]]

-- No response() callback: it makes wrk parse every answer in Lua and slows it
-- down; wrk itself reports "Non-2xx or 3xx responses" when there are any.
