#!/usr/bin/env python3
"""Tables (and the Fig. 4 plot description) of scripts/studies.sh from its run folders.

  study_tables.py sparsity OUT "CLASSES" "L1S"            -> markdown on stdout
  study_tables.py models OUT "CLASSES" "MODELS" "FILTERS"  -> OUT/models.md, OUT/models_<cls>.json
  study_tables.py sim2real OUT "CLASSES"                   -> markdown on stdout
"""
import glob
import json
import statistics
import sys


def default_model(cls):
    return "B" if cls == "Car" else "D"


def ap(run, split, cls, metric="image", key="AP_11"):
    """Moderate AP of a run's evaluation on split, or None (no file, no counted objects)."""
    try:
        d = json.load(open(f"{run}/eval_{split}.json"))[metric][cls.lower()]["moderate"]
    except (KeyError, FileNotFoundError):
        return None
    return d[key] if d["n_gt"] > 0 and d.get(key) is not None else None


def fmt(v):
    return "n/a" if v is None else "%.1f" % v


def sparsity(out, classes, l1s):
    print("| class | L1 | ms per frame (mean ± std) | frames | moderate AP sim_val "
          "| moderate AP real_val (at recall levels) | non-zero cells per layer (%) "
          "| output cells per layer |")
    print("|---|---:|---:|---:|---:|---:|---|---|")
    for cls in classes:
        for l1 in l1s:
            run = f"{out}/runs/{cls}_{default_model(cls)}8_l1_{l1}"
            frames = json.load(open(f"{run}/timing.json"))["frames"]
            ms = [f["class_ms"][cls] for f in frames]
            nl = len(frames[0]["layers"][cls])
            nz = [statistics.mean(f["layers"][cls][k]["fraction_nonzero"] for f in frames)
                  for k in range(nl)]
            co = [statistics.mean(f["layers"][cls][k]["cells_out"] for f in frames)
                  for k in range(nl)]
            print(f"| {cls} | {l1} | {statistics.mean(ms):.0f} ± {statistics.pstdev(ms):.0f} "
                  f"| {len(ms)} | {fmt(ap(run, 'sim_val', cls))} "
                  f"| {fmt(ap(run, 'real_val', cls, key='AP_11_recall'))} "
                  f"| {' / '.join('%.1f' % (100 * v) for v in nz)} "
                  f"| {' / '.join('%.0f' % v for v in co)} |")


def models(out, classes, letters, filters):
    md = ["| class | model | " + " | ".join(f"{f} filters" for f in filters) + " |",
          "|---|---|" + "---:|" * len(filters)]
    # As the paper's Fig. 4: AP over the models (A = 1 ... E = 5), one curve per filter count.
    order = "ABCDE"
    for cls in classes:
        table = {m: [ap(f"{out}/runs/{cls}_{m}{f}", "sim_val", cls) for f in filters]
                 for m in letters}
        # Model A has no hidden layer: the same network for every filter count, trained once
        # (studies.sh), so its run of whichever count serves all of them.
        if "A" in table:
            runs = sorted(glob.glob(f"{out}/runs/{cls}_A*"))
            a = next((y for y in map(lambda r: ap(r, "sim_val", cls), runs) if y is not None), None)
            table["A"] = [a] * len(filters)
        for m in letters:
            md.append(f"| {cls} | {m} | " + " | ".join(fmt(y) for y in table[m]) + " |")
        ms = sorted(letters, key=order.index)
        # Models that could not be built or evaluated (n/a) are left out of the curves.
        series = [{"label": f"{f} filters",
                   "x": [order.index(m) + 1 for m in ms if table[m][k] is not None],
                   "y": [table[m][k] for m in ms if table[m][k] is not None]}
                  for k, f in enumerate(filters)]
        json.dump({"title": f"{cls}: moderate image-plane AP on sim_val (Fig. 4)",
                   "x_label": "model (A=1 B=2 C=3 D=4 E=5)", "y_label": "AP %",
                   "series": series},
                  open(f"{out}/models_{cls}.json", "w"))
    open(f"{out}/models.md", "w").write("\n".join(md) + "\n")


def sim2real(out, classes):
    names = {"sim": "(1) simulated only", "sim_hybrid": "(2) simulated + hybrid",
             "sim_hybrid_real": "(3) simulated + hybrid + real (weight 3)"}
    print("| class | training data | sim_val 2D | real_val 2D (benchmark) "
          "| real_val 2D (at recall levels) | real_val BEV (at recall levels) |")
    print("|---|---|---:|---:|---:|---:|")
    for cls in classes:
        for v, label in names.items():
            run = f"{out}/runs/{cls}_{default_model(cls)}8_{v}"
            print(f"| {cls} | {label} | {fmt(ap(run, 'sim_val', cls))} "
                  f"| {fmt(ap(run, 'real_val', cls))} "
                  f"| {fmt(ap(run, 'real_val', cls, key='AP_11_recall'))} "
                  f"| {fmt(ap(run, 'real_val', cls, metric='bev', key='AP_11_recall'))} |")


if __name__ == "__main__":
    study, out, *lists = sys.argv[1:]
    lists = [a.split() for a in lists]
    {"sparsity": sparsity, "models": models, "sim2real": sim2real}[study](out, *lists)
