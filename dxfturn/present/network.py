"""The report's ``network`` object: counts, snaps, kinks, dead ends, violation places
and the curves the movements share.

Typed results in (the Network, its routes, the curve groups), plain data out in the
drawing's units and coordinates.
"""
from __future__ import annotations

from dxfturn.present.scale import Scale, deg


def network_entry(net, routes, report, groups=(), drawing=None) -> dict:
    """The ``network`` object: counts, snaps, kinks, dead ends, and violations by place.

    Each violation place (kind, part, side, worst point to the metre) is listed once,
    with every movement that causes it.
    """
    places = {}
    for r in report["routes"]:
        for v in r["violations"]:
            if v["severity"] != "violation":
                continue
            key = (v["kind"], v["part"], v["side"], round(v["x"]), round(v["y"]))
            p = places.setdefault(key, {"kind": v["kind"], "part": v["part"], "side": v["side"], "x": v["x"],
                                        "y": v["y"], "worst": v["worst"], "movements": []})
            if v["worst"] < p["worst"]:
                p.update(worst=v["worst"], x=v["x"], y=v["y"])
            p["movements"].append(r["id"])
    mv = {r.id: r.movement for r in routes if r.movement is not None}
    return {
        **net.counts(),
        "movements": len(mv),
        "snaps_over_1cm": [{"node": n, "gap_m": round(g, 4), "routes": rs} for n, g, rs in net.snaps if g > 0.01],
        "near_misses": [{"gap_m": round(g, 4), "route": r,
                         **dict(zip(("x", "y"), Scale(drawing).xy(*p) if drawing is not None else p))}
                        for p, g, r in net.near_misses],
        "kinks": [{"node": n, "from_edge": a, "to_edge": b, "turn_deg": round(t, 2)} for n, a, b, t in net.kinks],
        "dead_ends": [dict(zip(("node", "x", "y"), (n.id, *Scale(drawing).xy(*n.xy)))) if drawing is not None
                      else {"node": n.id} for n in net.nodes.values() if n.kind == "dead end"],
        "violation_places": list(places.values()),
        "curves": [curve_group_entry(g, Scale(drawing)) for g in groups],
    }


def curve_group_entry(g, scale: Scale) -> dict:
    """A curve of the network: the movements over it and the worst one per side."""
    x, y = scale.xy(*g.xy)
    sides = {}
    for r, c in g.members:
        best = sides.get(c.direction)
        if best is None or c.lambda_max > best[1].lambda_max:
            sides[c.direction] = (r, c)
    return {"x": x, "y": y, "radius": scale.length(g.worst[1].radius),
            "deflection_deg": deg(g.worst[1].deflection_deg),
            "movements": [r.route.id for r, _ in g.members],
            "worst": {side: {"movement": r.route.id, "lambda_max": scale.length(c.lambda_max),
                             "lambda_max_station": scale.length(c.lambda_max_station)}
                      for side, (r, c) in sides.items()},
            "fillets_in": g.worst[0].route.id}
