#!/usr/bin/env python3
"""Scripted oracle for prefpush: runs a whole campaign against the REST API, voting by a cost
function (lower is better). Python 3 standard library only.

  prefpush_oracle.py --url http://127.0.0.1:8080 --token-file prefpush.db.admin-token \
      --function branin --budget 20 --init 5 --method random

With --backend none (the default for the analytic functions) the script evaluates the function
itself and reports each cost to the server (POST /experiments/{id}:report); with --backend sim the
server runs the pushes and the script votes by the stored cost of each push (a simulated expert).
--backend robot does the same on a server started with --rig or --fake-rig; --confirm-resets then
plays the operator, confirming each reset the campaign waits for (POST .../robot:confirm-reset).
--module FILE.py:FUNC uses your own function f(params: dict) -> float with --space.
Progress goes to stderr; a JSON summary to stdout. Exit code 0 when the campaign completed.
"""
import argparse
import importlib.util
import json
import math
import random
import ssl
import sys
import time
import urllib.error
import urllib.request
import uuid

# Each function: (space, f(params dict) -> cost)
FUNCTIONS = {
    "sphere": ([{"name": "x", "low": -2.0, "high": 2.0}, {"name": "y", "low": -2.0, "high": 2.0}],
               lambda p: (p["x"] - 0.3) ** 2 + (p["y"] + 0.5) ** 2),
    "forrester": ([{"name": "x", "low": 0.0, "high": 1.0}],
                  lambda p: (6 * p["x"] - 2) ** 2 * math.sin(12 * p["x"] - 4)),
    "branin": ([{"name": "x1", "low": -5.0, "high": 10.0}, {"name": "x2", "low": 0.0, "high": 15.0}],
               lambda p: (p["x2"] - 5.1 / (4 * math.pi ** 2) * p["x1"] ** 2 + 5 / math.pi * p["x1"] - 6) ** 2
               + 10 * (1 - 1 / (8 * math.pi)) * math.cos(p["x1"]) + 10),
}


class Api:
    def __init__(self, url, token, cafile=None, insecure_tls=False, timeout=90):
        self.url = url.rstrip("/")
        self.token = token
        self.timeout = timeout
        self.ctx = None
        if self.url.startswith("https"):
            self.ctx = ssl.create_default_context(cafile=cafile)
            if insecure_tls:
                self.ctx.check_hostname = False
                self.ctx.verify_mode = ssl.CERT_NONE

    def call(self, method, path, body=None, retries=5):
        data = None if body is None else json.dumps(body).encode()
        for attempt in range(retries + 1):
            req = urllib.request.Request(self.url + path, data=data, method=method)
            req.add_header("Authorization", "Bearer " + self.token)
            req.add_header("Content-Type", "application/json")
            if data is None and method == "POST":
                req.data = b""
            try:
                with urllib.request.urlopen(req, timeout=self.timeout, context=self.ctx) as r:
                    return r.status, json.loads(r.read() or b"null")
            except urllib.error.HTTPError as e:
                payload = e.read()
                try:
                    err = json.loads(payload)
                except ValueError:
                    err = {"error": {"code": str(e.code), "message": payload.decode(errors="replace")}}
                return e.code, err
            except (urllib.error.URLError, ConnectionError, TimeoutError) as e:
                # Network trouble: retry; votes carry a vote_id, so a retry stores nothing twice.
                if attempt == retries:
                    raise
                print(f"oracle: {method} {path}: {e}; retrying", file=sys.stderr)
                time.sleep(0.5 * (attempt + 1))
        raise RuntimeError("unreachable")


def load_module(spec):
    path, _, func = spec.partition(":")
    m = importlib.util.spec_from_file_location("oracle_user_module", path)
    mod = importlib.util.module_from_spec(m)
    m.loader.exec_module(mod)
    return getattr(mod, func or "cost")


def lexicographic(ea, eb, a, rng):
    """The simulated expert of server/analysis/simulated_expert.hpp: the goal reached square
    (position and final heading), then smoothness beyond --smooth-j3, then time."""
    ta, tb = ea.get("cost_terms"), eb.get("cost_terms")
    if ta is None or tb is None:
        return "tie"  # a failed push without terms: no basis for a choice

    def theta(e):
        t = e.get("trajectory") or []
        return t[-1]["theta"] if t else 0.0

    def reached(t, e):
        return t["j2"] <= a.goal_radius ** 2 and abs(theta(e)) <= a.heading_tol

    def miss(t, e):
        return math.sqrt(t["j2"]) + a.half_side * abs(theta(e))

    def lower(x, y):
        return "a" if x < y else ("b" if y < x else "tie")

    ga, gb = reached(ta, ea), reached(tb, eb)
    if ga != gb:
        o = "a" if ga else "b"
    elif not ga:
        o = lower(miss(ta, ea), miss(tb, eb))
    else:
        sa, sb = ta["j3"] <= a.smooth_j3, tb["j3"] <= a.smooth_j3
        if sa != sb:
            o = "a" if sa else "b"
        elif not sa:
            o = lower(ta["j3"], tb["j3"])
        elif abs(ta["j1"] - tb["j1"]) <= a.time_tie:
            o = "tie"
        else:
            o = lower(ta["j1"], tb["j1"])
    flipped = rng.random() < a.flip
    if flipped and o != "tie":
        o = "b" if o == "a" else "a"
    return o


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--url", default="http://127.0.0.1:8080")
    ap.add_argument("--token", help="bearer token (or --token-file, or $PREFPUSH_TOKEN)")
    ap.add_argument("--token-file")
    ap.add_argument("--campaign", type=int, help="join an existing campaign instead of creating one")
    ap.add_argument("--function", default="branin", choices=sorted(FUNCTIONS) + ["sim"],
                    help="cost function; 'sim' votes by the server's simulated push costs")
    ap.add_argument("--module", help="FILE.py:FUNC, a function f(params dict) -> cost; needs --space")
    ap.add_argument("--space", help='JSON list of {"name","low","high"} for --module')
    ap.add_argument("--backend", choices=["none", "sim", "robot"], help="default: sim for --function sim, else none")
    ap.add_argument("--confirm-resets", action="store_true",
                    help="backend robot: confirm every reset the campaign waits for (the operator's button)")
    ap.add_argument("--method", default="random")
    ap.add_argument("--options", default="{}", help="method options as JSON")
    ap.add_argument("--budget", type=int, default=20)
    ap.add_argument("--init", type=int, default=5)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--name", default="oracle")
    ap.add_argument("--tie-tol", type=float, default=0.0, help="|cost_a - cost_b| <= tol votes tie")
    ap.add_argument("--expert", choices=["cost", "lexicographic"], default="cost",
                    help="lexicographic (--function sim): a simulated expert that is no linear cost: "
                         "goal reached square, then smoothness beyond --smooth-j3, then time (C++ twin: "
                         "server/analysis/simulated_expert.hpp)")
    ap.add_argument("--flip", type=float, default=0.1, help="lexicographic: probability of reversing an answer")
    ap.add_argument("--goal-radius", type=float, default=2.0, help="lexicographic: cm, J2 <= r^2 reaches the goal")
    ap.add_argument("--heading-tol", type=float, default=0.3, help="lexicographic: rad, |final heading| <= this is square")
    ap.add_argument("--half-side", type=float, default=4.5, help="lexicographic: cm, block half side (miss distance)")
    ap.add_argument("--smooth-j3", type=float, default=20.0, help="lexicographic: J3 above this is aggressive")
    ap.add_argument("--time-tie", type=float, default=0.3, help="lexicographic: |J1a - J1b| <= this votes tie")
    ap.add_argument("--cafile", help="CA bundle for an https URL")
    ap.add_argument("--insecure-tls", action="store_true", help="do not verify the server certificate")
    a = ap.parse_args(argv)
    if a.expert == "lexicographic" and a.function != "sim":
        ap.error("--expert lexicographic needs the cost terms of --function sim")
    if not 0.0 <= a.flip <= 1.0:
        ap.error("--flip must be in [0, 1]")
    flips = random.Random(a.seed ^ 0x0AC1E)

    import os
    token = a.token or os.environ.get("PREFPUSH_TOKEN")
    if not token and a.token_file:
        with open(a.token_file) as f:
            token = f.readline().strip()
    if not token:
        ap.error("give --token, --token-file or $PREFPUSH_TOKEN")
    api = Api(a.url, token, a.cafile, a.insecure_tls)

    backend = a.backend or ("sim" if a.function == "sim" else "none")
    if a.module:
        if not a.space:
            ap.error("--module needs --space")
        space, f = json.loads(a.space), load_module(a.module)
    elif a.function == "sim":
        space, f = None, None
    else:
        space, f = FUNCTIONS[a.function]
    runs_pushes = backend in ("sim", "robot")
    if backend == "none" and f is None:
        ap.error("backend none needs a cost function (--function or --module)")

    if a.campaign:
        cid = a.campaign
    else:
        body = {"name": a.name, "backend": backend, "method": a.method, "options": json.loads(a.options),
                "init_duels": a.init, "budget": a.budget, "seed": a.seed}
        if space is not None and backend == "none":
            body["space"] = space
        st, c = api.call("POST", "/api/v1/campaigns", body)
        if st != 201:
            print(f"oracle: cannot create the campaign: {st} {c}", file=sys.stderr)
            return 2
        cid = c["id"]
        print(f"oracle: campaign {cid} ({a.method}, backend {backend}, budget {a.budget})", file=sys.stderr)

    costs = {}  # experiment id -> cost

    def cost_of(exp):
        if exp["id"] in costs:
            return costs[exp["id"]]
        if runs_pushes or f is None:
            c = exp.get("cost")
            if c is None:
                raise RuntimeError(f"experiment {exp['id']} has no cost ({exp.get('status')})")
        else:
            c = float(f(exp["params"]))
            if exp.get("cost") is None:
                st, r = api.call("POST", f"/api/v1/experiments/{exp['id']}:report", {"cost": c})
                if st != 200:
                    raise RuntimeError(f"report experiment {exp['id']}: {st} {r}")
        costs[exp["id"]] = c
        return c

    def confirm_reset():
        st, s = api.call("GET", f"/api/v1/campaigns/{cid}/robot")
        if st == 200 and s["waiting_for_reset"] and not s["reset_confirmed"]:
            st, s = api.call("POST", f"/api/v1/campaigns/{cid}/robot:confirm-reset")
            print(f"oracle: reset confirmed ({st})", file=sys.stderr)

    votes = 0
    best = math.inf
    wait = 1 if a.confirm_resets else 30
    while True:
        if a.confirm_resets:
            confirm_reset()
        traj = "" if a.expert == "lexicographic" else "&trajectories=false"  # it looks at the heading
        st, r = api.call("POST", f"/api/v1/campaigns/{cid}/duels:next?wait={wait}{traj}")
        if st not in (200, 202):
            print(f"oracle: duels:next: {st} {r}", file=sys.stderr)
            return 1
        if r["status"] == "completed":
            break
        if r["status"] != "ready":
            continue
        d = r["duel"]
        ca, cb = cost_of(d["a"]), cost_of(d["b"])
        best = min(best, ca, cb)
        if a.expert == "lexicographic":
            outcome = lexicographic(d["a"], d["b"], a, flips)
        else:
            outcome = "tie" if abs(ca - cb) <= a.tie_tol else ("a" if ca < cb else "b")
        st, v = api.call("POST", f"/api/v1/duels/{d['id']}/vote", {"outcome": outcome, "vote_id": str(uuid.uuid4())})
        if st not in (200, 201):
            print(f"oracle: vote on duel {d['id']}: {st} {v}", file=sys.stderr)
            return 1
        votes += 1
        print(f"oracle: duel {d['seq']}: cost a={ca:.6g} b={cb:.6g} -> {outcome} (best so far {best:.6g})",
              file=sys.stderr)
    st, c = api.call("GET", f"/api/v1/campaigns/{cid}")
    print(json.dumps({"campaign_id": cid, "status": c.get("status"), "votes": votes,
                      "best_cost": None if best == math.inf else best,
                      "recommended": c.get("recommended"),
                      "experiments_executed": c.get("progress", {}).get("experiments_executed")}))
    return 0 if c.get("status") == "completed" else 1


if __name__ == "__main__":
    sys.exit(main())
