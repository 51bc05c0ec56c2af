#!/usr/bin/env python3
"""docs/CAPTURES.md's cross-rig proxy, from the source tree's root:
  for f in tests/data/bvh/cmu/*.bvh; do python3 tests/data/captures/proxy_rigs.py $f /tmp/proxy; done
  python3 tests/data/captures/proxy_eval.py MODEL.json /tmp/proxy
Classifies every labelled CMU window of tests/data/learn/standard_motions.json
on the CMU rig and on its UE5 / Mixamo rewrites (kinevo-cli classify --start
--end) and prints the accuracy per rig, the confusion counts and how many
labels agree across the rigs."""
import collections
import json
import subprocess
import sys

model, proxy = sys.argv[1], sys.argv[2]
cli = "./build/release/app/kinevo-cli"
d = json.load(open("tests/data/learn/standard_motions.json"))
rigs = {"cmu": lambda f: "tests/data/bvh/cmu/" + f,
        "ue5": lambda f: f"{proxy}/{f[:-4]}_ue5.bvh",
        "mixamo": lambda f: f"{proxy}/{f[:-4]}_mixamo.bvh"}
res = collections.defaultdict(list)
for e in d["examples"]:
    if "bvh" not in e:
        continue
    f = e["bvh"].split("/")[-1]
    for rig, path in rigs.items():
        out = subprocess.run([cli, "classify", model, path(f), "--start", str(e["start"]),
                              "--end", str(e["end"])], capture_output=True, text=True).stdout
        label = out.split(":")[1].split()[0] if ":" in out else "?"
        res[rig].append((e["name"], e["label"], e.get("split", "train"), label))
for rig, rows in res.items():
    held = [r for r in rows if r[2] == "test"]
    print(rig, f"{sum(r[1] == r[3] for r in rows)}/{len(rows)}",
          f"held-out {sum(r[1] == r[3] for r in held)}/{len(held)}",
          dict(collections.Counter((r[1], r[3]) for r in rows)))
same = sum(a[3] == b[3] == c[3] for a, b, c in zip(res["cmu"], res["ue5"], res["mixamo"]))
print("labels identical across the three rigs:", same, "/", len(res["cmu"]))
