#!/usr/bin/python3
"""Where and how agents end, from the per-agent rows of `copo eval --agents-csv`.

    tools/crash_table.py AGENTS.csv [--by route|spawn|end_road]

Prints Markdown tables: agents per episode; for each group (the route, by default: its
roads joined by ' > '; or the spawn road; or the road the agent ended on) the agents, the
share of them that succeeded, crashed into a car, crashed into a booth, left the road or
were still driving; and the crashes into a car by kind:

- wreck: the nearest other car had ended in an earlier step (a car driving into a wreck),
- same way: it ended in the same step, heading within 30 deg of this car's (rear-end or
  side-swipe of cars going the same way),
- crossing: it ended in the same step at a larger angle (cars of crossing or opposite
  paths);

the spawn cadence of each spawn road: agents that appeared there per episode, and the
mean gap in steps between two respawns there; and, where the table counts car contacts
(with env.crash_done false a crash does not end the agent), the agents that touched a car
and how they ended. FILE may be gzipped (.gz). Standard library only.
"""
import argparse
import csv
import gzip
import math
import sys
from collections import defaultdict

EVENTS = ["success", "crash_vehicle", "crash_object", "out_of_road", "horizon", "none"]


def read(path):
    try:
        opener = gzip.open if path.endswith(".gz") else open
        with opener(path, "rt", newline="") as f:
            rows = list(csv.DictReader(f))
    except (OSError, EOFError) as e:
        sys.exit(f"crash_table: error: {e}")
    need = {"episode", "agent", "spawn_step", "route", "end_step", "event", "heading", "end_road",
            "partner"}
    if not rows or not need <= set(rows[0]):
        sys.exit(f"crash_table: error: {path} is not a `copo eval --agents-csv` table")
    return rows


def crash_kind(row, by_id):
    partner = by_id.get((row["episode"], row["partner"]))
    if partner is None or partner["event"] == "none":
        return "crossing"  # a live car that did not end: no heading of its own at that step
    if int(partner["end_step"]) < int(row["end_step"]):
        return "wreck"
    d = abs(float(row["heading"]) - float(partner["heading"])) % (2 * math.pi)
    return "same way" if min(d, 2 * math.pi - d) < math.radians(30) else "crossing"


def pct(n, d):
    return "%.1f" % (100.0 * n / d) if d else "-"


def main(argv):
    p = argparse.ArgumentParser(prog="crash_table")
    p.add_argument("csv")
    p.add_argument("--by", choices=["route", "spawn", "end_road"], default="route")
    a = p.parse_args(argv)
    rows = read(a.csv)
    episodes = sorted({r["episode"] for r in rows}, key=int)
    by_id = {(r["episode"], r["agent"]): r for r in rows}
    print("%d episodes, %.1f agents per episode\n" % (len(episodes), len(rows) / len(episodes)))

    def key(r):
        if a.by == "spawn":
            return r["route"].split(" ")[0]
        if a.by == "end_road":
            return r["end_road"]
        return " > ".join(r["route"].split(" "))

    groups = defaultdict(list)
    for r in rows:
        groups[key(r)].append(r)
    print("| %s | agents | success (%%) | crash, car (%%) | crash, booth (%%) | out of road (%%) "
          "| not ended (%%) | car crashes: wreck / same way / crossing (%%) |" % a.by)
    print("|---|---|---|---|---|---|---|---|")
    total = defaultdict(int)
    kinds_total = defaultdict(int)
    for k in sorted(groups):
        g = groups[k]
        n = defaultdict(int)
        kinds = defaultdict(int)
        for r in g:
            n[r["event"]] += 1
            total[r["event"]] += 1
            if r["event"] == "crash_vehicle":
                kinds[crash_kind(r, by_id)] += 1
                kinds_total[crash_kind(r, by_id)] += 1
        c = n["crash_vehicle"]
        print("| %s | %d | %s | %s | %s | %s | %s | %s / %s / %s |" % (
            k, len(g), pct(n["success"], len(g)), pct(c, len(g)), pct(n["crash_object"], len(g)),
            pct(n["out_of_road"], len(g)), pct(n["horizon"] + n["none"], len(g)),
            pct(kinds["wreck"], c), pct(kinds["same way"], c), pct(kinds["crossing"], c)))
    c = total["crash_vehicle"]
    print("| all | %d | %s | %s | %s | %s | %s | %s / %s / %s |\n" % (
        len(rows), pct(total["success"], len(rows)), pct(c, len(rows)),
        pct(total["crash_object"], len(rows)), pct(total["out_of_road"], len(rows)),
        pct(total["horizon"] + total["none"], len(rows)), pct(kinds_total["wreck"], c),
        pct(kinds_total["same way"], c), pct(kinds_total["crossing"], c)))

    spawns = defaultdict(lambda: defaultdict(list))  # spawn road -> episode -> spawn steps
    for r in rows:
        spawns[r["route"].split(" ")[0]][r["episode"]].append(int(r["spawn_step"]))
    print("| spawn road | agents per episode | of them respawned | mean gap between respawns "
          "(steps) |")
    print("|---|---|---|---|")
    for road in sorted(spawns):
        per = spawns[road]
        agents = sum(len(v) for v in per.values())
        gaps = []
        respawned = 0
        for steps in per.values():
            later = sorted(s for s in steps if s > 0)
            respawned += len(later)
            gaps += [b - a_ for a_, b in zip(later, later[1:])]
        print("| %s | %.1f | %.1f | %s |" % (road, agents / len(episodes), respawned / len(episodes),
                                              "%.1f" % (sum(gaps) / len(gaps)) if gaps else "-"))

    if "car_contact_steps" in rows[0]:
        touched = [r for r in rows if int(r["car_contact_steps"]) > 0]
        n = defaultdict(int)
        for r in touched:
            n[r["event"]] += 1
        t = len(touched)
        print("\n%d agents (%s %%) touched a car; of them %s %% arrived, %s %% crashed, %s %% left "
              "the road, %s %% did not end; %.1f contact steps each" % (
                  t, pct(t, len(rows)), pct(n["success"], t), pct(n["crash_vehicle"], t),
                  pct(n["out_of_road"], t), pct(n["horizon"] + n["none"], t),
                  sum(int(r["car_contact_steps"]) for r in touched) / t if t else 0))


if __name__ == "__main__":
    main(sys.argv[1:])
