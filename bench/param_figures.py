#!/usr/bin/env python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""Pictures and numbers of the dense-to-coarse parametrization (issue 7, §8 of the paper, like
its Fig. 13 right), from `hpdsmt param`:

    /usr/bin/python3 bench/param_figures.py [--meshes bunny00,kitten] [--build-dir build]

For each mesh: `hpdsmt build` (unless WORK/NAME.hmt exists), `hpdsmt param MODEL --input MESH
-o WORK/NAME --json` on the drain, then docs/results/param_NAME.png: left, the dense input
coloured by base triangle (PREFIX.charts.ply) with the base edges traced on it (PREFIX.edges.obj,
black); right, the base mesh (PREFIX.base.off). Also docs/results/param_drains.md: the table of
the JSON reports (base size, remedies, bijectivity, distortion). Renders: matplotlib (Agg, no
GPU), flat shading, back faces culled, faces and edge strips painted far to near, the approach
of bench/evaluate.py's Fig. 12.
"""
import argparse
import datetime
import json
import math
import os
import platform
import shlex
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "bench"))
from evaluate import git  # noqa: E402  (one git helper for the bench scripts)
FILES = {"bunny00": "bunny00.off", "kitten": "kitten.off", "fertility": "fertility.off", "elephant": "elephant.off"}
# Camera per mesh: turn about the vertical axis, tilt (degrees) and which input axis is up.
VIEWS = {"bunny00": (-25.0, 10.0, 1), "kitten": (-30.0, 10.0, 1), "fertility": (20.0, 10.0, 1),
         "elephant": (-35.0, 10.0, 1)}


def log(*a):
    print("[param_figures]", *a, flush=True)


def run(cmd):
    log("+", " ".join(shlex.quote(str(c)) for c in cmd))
    return subprocess.run([str(c) for c in cmd], check=True, capture_output=True, text=True).stdout


def read_off(path):
    import numpy as np
    tok = Path(path).read_text().split()
    assert tok[0] == "OFF", path
    nv, nf = int(tok[1]), int(tok[2])
    v = np.array(tok[4:4 + 3 * nv], dtype=float).reshape(nv, 3)
    f = np.array(tok[4 + 3 * nv:4 + 3 * nv + 4 * nf], dtype=np.int64).reshape(nf, 4)
    assert (f[:, 0] == 3).all()
    return v, f[:, 1:]


def read_charts_ply(path):
    """PREFIX.charts.ply as hpdsmt writes it: binary little endian, double x y z, faces as
    uchar 3 + 3 int + int base_face, red, green, blue."""
    import numpy as np
    data = Path(path).read_bytes()
    end = data.index(b"end_header\n") + len(b"end_header\n")
    header = data[:end].decode().split("\n")
    nv = next(int(h.split()[2]) for h in header if h.startswith("element vertex"))
    nf = next(int(h.split()[2]) for h in header if h.startswith("element face"))
    v = np.frombuffer(data, dtype="<f8", count=3 * nv, offset=end).reshape(nv, 3)
    rec = np.dtype([("n", "u1"), ("i", "<i4", 3), ("base_face", "<i4"), ("rgb", "<i4", 3)])
    faces = np.frombuffer(data, dtype=rec, count=nf, offset=end + 24 * nv)
    assert (faces["n"] == 3).all()
    return v, faces["i"].astype(np.int64), faces["rgb"] / 255.0


def read_polylines(path):
    import numpy as np
    pts, lines = [], []
    for ln in Path(path).read_text().splitlines():
        if ln.startswith("v "):
            pts.append([float(x) for x in ln.split()[1:4]])
        elif ln.startswith("l "):
            lines.append([int(x) - 1 for x in ln.split()[1:]])
    return np.array(pts), lines


def camera(name):
    import numpy as np
    turn, tilt, up = VIEWS.get(name, (-25.0, 10.0, 1))
    ay, ax_ = math.radians(turn), math.radians(tilt)
    ry = np.array([[math.cos(ay), 0, math.sin(ay)], [0, 1, 0], [-math.sin(ay), 0, math.cos(ay)]])
    rx = np.array([[1, 0, 0], [0, math.cos(ax_), -math.sin(ax_)], [0, math.sin(ax_), math.cos(ax_)]])
    perm = np.eye(3)
    if up == 2:  # z up: y becomes the view direction
        perm = np.array([[1, 0, 0], [0, 0, 1], [0, -1, 0]])
    return rx @ ry @ perm


def render(name, prefix, out_png, report):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np
    from matplotlib.collections import PolyCollection

    v, f, rgb = read_charts_ply(f"{prefix}.charts.ply")
    pts, lines = read_polylines(f"{prefix}.edges.obj")
    bv, bf = read_off(f"{prefix}.base.off")
    rot = camera(name)
    center = 0.5 * (v.min(0) + v.max(0))
    light = np.array([0.3, 0.5, 1.0])
    light /= np.linalg.norm(light)
    proj = (v - center) @ rot.T
    lo, hi = proj[:, :2].min(0), proj[:, :2].max(0)
    pad = 0.04 * (hi - lo).max()
    width = 0.0022 * (hi - lo).max()  # traced edges: strips of this half-width on the screen

    def faces(p, tri_idx):
        tri = p[tri_idx]
        n = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
        if np.einsum("ij,ij->", tri[:, 0] - p.mean(0), n) < 0:  # inward-oriented mesh
            n = -n
        front = n[:, 2] > 0
        nn = n[front] / np.linalg.norm(n[front], axis=1, keepdims=True)
        return tri[front], 0.3 + 0.7 * np.clip(nn @ light, 0, 1), front

    fig, axes = plt.subplots(1, 2, figsize=(9.0, 4.6))
    # Left: the input coloured by base triangle, with the traced base edges.
    tri, shade, front = faces(proj, f)
    polys = [t[:, :2] for t in tri]
    depth = list(tri[:, :, 2].mean(1))
    colors = list(np.concatenate([rgb[front] * shade[:, None], np.ones((len(shade), 1))], 1))
    # An edge segment is drawn as a thin strip nudged towards the camera, sorted with the faces,
    # so the faces in front of it hide it (no GPU depth buffer).
    lp = (pts - center) @ rot.T
    nudge = 0.002 * (hi - lo).max()
    for line in lines:
        for a, b in zip(line[:-1], line[1:]):
            pa, pb = lp[a, :2], lp[b, :2]
            d = pb - pa
            length = np.hypot(*d)
            if length == 0:
                continue
            perp = np.array([-d[1], d[0]]) / length * width
            polys.append(np.array([pa - perp, pb - perp, pb + perp, pa + perp]))
            depth.append(0.5 * (lp[a, 2] + lp[b, 2]) + nudge)
            colors.append(np.array([0.0, 0.0, 0.0, 1.0]))
    order = np.argsort(np.array(depth), kind="stable")
    ordered = [colors[i] for i in order]  # edges in the face colour: no seams between faces
    axes[0].add_collection(PolyCollection([polys[i] for i in order], facecolors=ordered, edgecolors=ordered,
                                          linewidths=0.3))
    b = report["bijectivity"]
    axes[0].set_title(f"{name}: input ({len(f)} triangles) by base triangle,\nbase edges traced "
                      f"({report['traced_edges']['complete']} of {report['traced_edges']['base_edges']} whole); "
                      f"folded {b['folded']}", fontsize=9)
    # Right: the base mesh.
    bp = (bv - center) @ rot.T
    tri, shade, _ = faces(bp, bf)
    order = np.argsort(tri[:, :, 2].mean(1))
    cols = np.stack([0.55 * shade, 0.7 * shade, 0.9 * shade, np.ones_like(shade)], 1)[order]
    axes[1].add_collection(PolyCollection(tri[order][:, :, :2], facecolors=cols, edgecolors="k", linewidths=0.6))
    r = report["remedies"]
    axes[1].set_title(f"base domain: {len(bf)} triangles (drain {report['base']['requested_front_triangles']}, "
                      f"{r['kept_vertices']} {'vertex' if r['kept_vertices'] == 1 else 'vertices'} kept\n"
                      f"+ {r['kept_above']} nodes above)", fontsize=9)
    for ax in axes:
        ax.set_xlim(lo[0] - pad, hi[0] + pad)
        ax.set_ylim(lo[1] - pad, hi[1] + pad)
        ax.set_aspect("equal")
        ax.axis("off")
    fig.tight_layout()
    fig.savefig(out_png, dpi=130)
    plt.close(fig)


def table(rows, command):
    md = ["# Dense-to-coarse parametrization on the drain (issue 7)", "",
          f"Generated by `{command}` on {platform.node()} ({os.cpu_count()} cores), "
          f"{datetime.date.today().isoformat()}, commit {git('rev-parse', '--short', 'HEAD')}. One run of "
          "`hpdsmt build MESH` (default options) and `hpdsmt param MODEL --input MESH -o PREFIX --json` "
          "(drain, h = 1, geometric angles, 10 untangling passes, vertices kept) per mesh; every column is "
          "read from the JSON report. Remedies: of the removals whose polar map folds an input triangle, "
          "those made fold-free by the local fix, by a re-flattening (h = 0 or unit disk), or left out of "
          "the front (vertex kept, with the nodes above it in the DAG). Distortion: AIP's measures, over "
          "the input triangles inside one base face (their share of the area in the last column).", "",
          "| mesh | input V / F | drain F | base F | folding removals | local fix | re-flattened | "
          "kept vertices | nodes above | folded (replaying all) | folded / no chart | bijective | coverage | "
          "area dist. | angle dist. | measured area | edges whole | s |",
          "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---|---|---:|---:|---:|---:|---|---:|"]
    for name, j, all_folded in rows:
        r, b, d = j["remedies"], j["bijectivity"], j["distortion"]
        md.append(f"| {name} | {j['input_vertices']} / {b['triangles']} | {j['base']['requested_front_triangles']} | "
                  f"{j['base']['triangles']} | {r['folding_removals']} | {r['local_fixes']} | {r['reflattenings']} | "
                  f"{r['kept_vertices']} | {r['kept_above']} | {all_folded} | {b['folded']} / {b['no_common_vertex']} | "
                  f"{'yes' if b['bijective'] else '**no**'} | {b['coverage']:.3f} | {d['area']:.3f} | "
                  f"{d['angle']:.3f} | {100 * d['measured_area_fraction']:.0f}% | "
                  f"{j['traced_edges']['complete']}/{j['traced_edges']['base_edges']} | "
                  f"{j['seconds']['total']:.1f} |")
    md += ["", "folded (replaying all): the same run with `--keep-vertices off` (every removal of the drain "
           "replayed, local fix and re-flattening still on)."]
    return "\n".join(md) + "\n"


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--build-dir", default=str(ROOT / "build"))
    ap.add_argument("--data-dir", default=os.environ.get("HPDSMT_DATA_DIR", str(ROOT.parent / "shared" / "data")))
    ap.add_argument("--work", default=None, help="models and param outputs (default BUILD_DIR/param)")
    ap.add_argument("--out", default=str(ROOT / "docs" / "results"))
    ap.add_argument("--meshes", default="bunny00,kitten,fertility,elephant",
                    help="meshes of the table (comma-separated)")
    ap.add_argument("--pictures", default="bunny00,kitten", help="meshes rendered (comma-separated)")
    a = ap.parse_args()
    hpdsmt = Path(a.build_dir) / "bin" / "hpdsmt"
    work = Path(a.work) if a.work else Path(a.build_dir) / "param"
    work.mkdir(parents=True, exist_ok=True)
    out = Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    rows = []
    for name in a.meshes.split(","):
        mesh = Path(a.data_dir) / FILES[name]
        hmt = work / f"{name}.hmt"
        if not hmt.exists():
            run([hpdsmt, "build", mesh, "-o", hmt, "-q"])
        prefix = work / name
        j = json.loads(run([hpdsmt, "param", hmt, "--input", mesh, "-o", prefix, "--json"]))
        (work / f"{name}.param.json").write_text(json.dumps(j, indent=1))
        every = json.loads(run([hpdsmt, "param", hmt, "--input", mesh, "-o", work / f"{name}_all",
                                "--keep-vertices", "off", "--json"]))
        rows.append((name, j, every["bijectivity"]["folded"]))
        if name in a.pictures.split(","):
            render(name, prefix, out / f"param_{name}.png", j)
            log(f"wrote {out / f'param_{name}.png'}")
    command = " ".join(["/usr/bin/python3", "bench/param_figures.py"] + [shlex.quote(x) for x in sys.argv[1:]])
    (out / "param_drains.md").write_text(table(rows, command))
    log(f"wrote {out / 'param_drains.md'}")


if __name__ == "__main__":
    main()
