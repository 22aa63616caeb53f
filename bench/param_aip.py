#!/usr/bin/env python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""hpdsmt param against MeshLab's Iso Parametrization (AIP, Pietroni et al. 2010) at the same
base size (issue 7):

    /usr/bin/python3 bench/param_aip.py [--meshes kitten,bunny00] [--work build/param] [--reuse-aip]

For each mesh: our drain map (`hpdsmt param MODEL --input MESH -o PREFIX --json`, the model
built by `hpdsmt build` unless WORK/NAME.hmt exists) gives the base size F; MeshLab 2020.09
(`xvfb-run meshlabserver`) runs "Iso Parametrization: Main" with an abstract domain of [F, F]
faces (Best Heuristic, as bench/evaluate.py) then "Iso Parametrization Remeshing" with sampling
rate 5, which gives 3 F (5 - 1)^2 = 48 F triangles; ours is `--remesh 7` (49 F). Both remeshes
are scored by `hpdsmt stats --reference INPUT --json`. AIP's distortion is the one it prints
when it gathers the abstract domain of F faces; ours is the JSON report's (the same formulas,
MeshLab's statistics.h, over the input triangles inside one base face). AIP takes minutes to
a quarter of an hour per mesh: --reuse-aip keeps WORK/aip/NAME's outputs of an earlier run.
Writes docs/results/param_aip.md and WORK/param_aip.json.
"""
import argparse
import datetime
import json
import os
import platform
import re
import shlex
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "bench"))
from evaluate import aip_main_filter, git, mlx_script, retry_meshlab  # noqa: E402  (shared with evaluate.py)
FILES = {"bunny00": "bunny00.off", "kitten": "kitten.off", "fertility": "fertility.off", "elephant": "elephant.off"}
SAMPLING_RATE = 5   # AIP remeshing: 3 F (rate - 1)^2 triangles
OURS_K = 7          # ours: K^2 F triangles


def log(*a):
    print("[param_aip]", *a, flush=True)


def run(cmd, **kw):
    log("+", " ".join(shlex.quote(str(c)) for c in cmd))
    return subprocess.run([str(c) for c in cmd], check=True, capture_output=True, text=True, **kw).stdout


def mlx_text(faces, abs_file):
    return mlx_script(aip_main_filter(faces, faces, abs_file),
                      f""" <filter name="Iso Parametrization Remeshing">
  <Param type="RichInt" value="{SAMPLING_RATE}" name="SamplingRate"/>
 </filter>
""")


def aip_command(mesh, d):
    return ["/usr/bin/time", "-f", "wall %e s", "env", "QT_QPA_PLATFORM=offscreen", "xvfb-run", "-a", "-s",
            "-screen 0 1024x768x24", "meshlabserver", "-i", mesh, "-o", d / "aip_remesh.off", "-s", d / "aip.mlx",
            "-l", d / "aip.log"]


def run_aip(mesh, faces, d, reuse):
    d.mkdir(parents=True, exist_ok=True)
    text = mlx_text(faces, (d / "aip.abs").resolve())
    cmd = aip_command(Path(mesh).resolve(), d.resolve())
    done = (d / "aip_remesh.off").exists() and (d / "stdout.txt").exists()
    failures = []
    if reuse and done and (d / "aip.mlx").read_text() == text:
        log(f"reusing {d} (--reuse-aip)")
    else:
        (d / "aip.mlx").write_text(text)
        def attempt():
            log("+", " ".join(shlex.quote(str(c)) for c in cmd))
            t0 = time.monotonic()
            with open(d / "stdout.txt", "w") as out, open(d / "stderr.txt", "w") as err:
                code = subprocess.run([str(c) for c in cmd], stdout=out, stderr=err).returncode
            return code == 0 and (d / "aip_remesh.off").exists(), code, time.monotonic() - t0

        _, failures = retry_meshlab(attempt)  # bench/evaluate.py: meshlabserver's early exits
    stdout = (d / "stdout.txt").read_text(errors="replace")
    if not (d / "aip_remesh.off").exists():
        return {"error": "; ".join(failures) or "no output", "command": " ".join(shlex.quote(str(c)) for c in cmd),
                "gathered": re.findall(r"GATHERING ABSTRACT DOMAIN faces:\s*(\d+)\s+AREA\s+distorsion:([0-9.eE+-]+)"
                                       r"\s*;\s*ANGLE distorsion:([0-9.eE+-]+)", stdout)[-1:]}
    gathered = re.findall(r"GATHERING ABSTRACT DOMAIN faces:\s*(\d+)\s+AREA\s+distorsion:([0-9.eE+-]+)\s*;\s*"
                          r"ANGLE distorsion:([0-9.eE+-]+)", stdout)
    final = [g for g in gathered if int(g[0]) == faces] or gathered[-1:]
    if not final:
        raise RuntimeError(f"no abstract domain in {d}/stdout.txt")
    wall = re.findall(r"wall ([0-9.]+) s", (d / "stderr.txt").read_text(errors="replace"))
    logtext = (d / "aip.log").read_text(errors="replace") if (d / "aip.log").exists() else ""
    l2 = re.findall(r"One way stretch efficiency: ([0-9.]+)", logtext)
    return {"abstract_faces": int(final[-1][0]), "area_distortion": float(final[-1][1]),
            "angle_distortion": float(final[-1][2]), "l2_stretch_efficiency": float(l2[-1]) if l2 else None,
            "wall_seconds": float(wall[-1]) if wall else None, "command": " ".join(shlex.quote(str(c)) for c in cmd),
            "failed_attempts": failures}


def repair_remesh(src, dst):
    """MeshLab 2020.09 writes the remesh's vertices compacted but its faces indexing the array
    before compaction (indices up to the uncompacted size; exactly as many distinct indices as
    vertices): each index is replaced by its rank among the used ones. The caller checks the
    result with `hpdsmt info` (closed, manifold, the input's genus)."""
    tok = Path(src).read_text().split()
    nv, nf = int(tok[1]), int(tok[2])
    verts = [tok[4 + 3 * i:7 + 3 * i] for i in range(nv)]
    base = 4 + 3 * nv
    faces = [[int(x) for x in tok[base + 4 * i + 1:base + 4 * i + 4]] for i in range(nf)]
    used = sorted({x for f in faces for x in f})
    if len(used) != nv:
        raise RuntimeError(f"{src}: {len(used)} distinct indices for {nv} vertices, cannot repair")
    rank = {x: i for i, x in enumerate(used)}
    with open(dst, "w") as out:
        out.write(f"OFF\n{nv} {nf} 0\n")
        for v in verts:
            out.write(" ".join(v) + "\n")
        for f in faces:
            out.write(f"3 {rank[f[0]]} {rank[f[1]]} {rank[f[2]]}\n")
    return max(used) >= nv


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--build-dir", default=str(ROOT / "build"))
    ap.add_argument("--data-dir", default=os.environ.get("HPDSMT_DATA_DIR", str(ROOT.parent / "shared" / "data")))
    ap.add_argument("--work", default=None, help="models, outputs and AIP runs (default BUILD_DIR/param)")
    ap.add_argument("--out", default=str(ROOT / "docs" / "results"))
    ap.add_argument("--meshes", default="kitten,bunny00")
    ap.add_argument("--reuse-aip", action="store_true", help="keep WORK/aip/NAME's outputs when the script matches")
    a = ap.parse_args()
    hpdsmt = Path(a.build_dir) / "bin" / "hpdsmt"
    work = Path(a.work) if a.work else Path(a.build_dir) / "param"
    work.mkdir(parents=True, exist_ok=True)
    results = {}
    for name in a.meshes.split(","):
        mesh = Path(a.data_dir) / FILES[name]
        hmt = work / f"{name}.hmt"
        if not hmt.exists():
            run([hpdsmt, "build", mesh, "-o", hmt, "-q"])
        t0 = time.monotonic()
        ours = json.loads(run([hpdsmt, "param", hmt, "--input", mesh, "-o", work / f"{name}_remesh",
                               "--remesh", str(OURS_K), "--json"]))
        ours_wall = time.monotonic() - t0
        faces = ours["base"]["triangles"]
        aip = run_aip(mesh, faces, work / "aip" / name, a.reuse_aip)
        ours["remesh_stats"] = json.loads(run([hpdsmt, "stats", work / f"{name}_remesh.remesh.off",
                                              "--reference", mesh, "--json"]))
        ours["wall_seconds"] = ours_wall
        results[name] = {"ours": ours, "aip": aip}
        if "error" in aip:
            log(f"AIP failed on {name}: {aip['error']}")
            continue
        fixed = work / "aip" / name / "aip_remesh_fixed.off"
        aip["remesh_indices_repaired"] = repair_remesh(work / "aip" / name / "aip_remesh.off", fixed)
        aip_info = json.loads(run([hpdsmt, "info", fixed, "--json"]))
        in_info = json.loads(run([hpdsmt, "info", mesh, "--json"]))
        aip["remesh_closed_manifold_same_genus"] = bool(aip_info.get("closed") and aip_info.get("manifold") and
                                                        aip_info.get("genus") == in_info.get("genus"))
        aip["remesh_stats"] = json.loads(run([hpdsmt, "stats", fixed, "--reference", mesh, "--json"]))
    (work / "param_aip.json").write_text(json.dumps(results, indent=1))
    Path(a.out).mkdir(parents=True, exist_ok=True)
    (Path(a.out) / "param_aip.md").write_text(report(results, a))
    log(f"wrote {Path(a.out) / 'param_aip.md'}")


def stat_cells(s):
    q, h, val = s["aspect_ratio"], s["hausdorff"], s["valence"]
    return (f"{s['triangles']} | {s['min_angle']['min']:.2f} | {s['max_angle']['max']:.2f} | "
            f"{q['max']:.2f} / {q['mean']:.2f} | "
            f"{h['max']:.3f} / {h['mean']:.3f} | {val['sd']:.2f}")


def report(results, a):
    cmd = " ".join(["/usr/bin/python3", "bench/param_aip.py"] + [shlex.quote(x) for x in sys.argv[1:]])
    md = ["# hpdsmt param against MeshLab's Iso Parametrization (AIP), same base size", "",
          f"Generated by `{cmd}` on {platform.node()} ({os.cpu_count()} cores, shared with other jobs: "
          f"wall times are indicative), {datetime.date.today().isoformat()}, commit "
          f"{git('rev-parse', '--short', 'HEAD')}; MeshLab 2020.09 (Debian `meshlab`).", "",
          "**Distortion** of the map from the input to the base domain (0 is best; AIP's measures, over the input "
          "triangles inside one base face). Ours: `hpdsmt param MODEL --input MESH --json` on the drain (with the "
          "vertices kept where a removal folds). AIP: *Iso Parametrization: Main* with an abstract domain of "
          "exactly our base size, its own printout when it gathers that domain.", "",
          "| mesh | base F | ours: area | ours: angle | ours: measured area | ours: bijective | AIP: F | AIP: area | "
          "AIP: angle | AIP: one-way L2 stretch efficiency | ours s | AIP s |",
          "|---|---:|---:|---:|---:|---|---:|---:|---:|---:|---:|---:|"]
    for name, r in results.items():
        o, p = r["ours"], r["aip"]
        if "error" in p:
            last = p["gathered"][0] if p["gathered"] else None
            md.append(f"| {name} | {o['base']['triangles']} | {o['distortion']['area']:.3f} | "
                      f"{o['distortion']['angle']:.3f} | {100 * o['distortion']['measured_area_fraction']:.0f}% | "
                      f"{'yes' if o['bijectivity']['bijective'] else 'no'} | **failed** ({p['error']})"
                      + (f"; last printed before failing: {last[0]} faces, area {float(last[1]):.3f}, angle "
                         f"{float(last[2]):.3f}" if last else "") + f" | | | | {o['wall_seconds']:.1f} | |")
            continue
        l2 = "–" if p["l2_stretch_efficiency"] is None else f"{p['l2_stretch_efficiency']:.3f}"
        wall = "–" if p["wall_seconds"] is None else f"{p['wall_seconds']:.0f}"
        md.append(f"| {name} | {o['base']['triangles']} | {o['distortion']['area']:.3f} | "
                  f"{o['distortion']['angle']:.3f} | {100 * o['distortion']['measured_area_fraction']:.0f}% | "
                  f"{'yes' if o['bijectivity']['bijective'] else 'no'} | {p['abstract_faces']} | "
                  f"{p['area_distortion']:.3f} | {p['angle_distortion']:.3f} | {l2} | {o['wall_seconds']:.1f} | {wall} |")
    md += ["", f"**Remeshing** through the map: ours `hpdsmt param ... --remesh {OURS_K}` ({OURS_K}² = "
           f"{OURS_K * OURS_K} triangles per base face, lifted through the inverse map), AIP *Iso Parametrization "
           f"Remeshing* with sampling rate {SAMPLING_RATE} (3·({SAMPLING_RATE}−1)² = {3 * (SAMPLING_RATE - 1) ** 2} "
           "per abstract face), both scored by `hpdsmt stats REMESH --reference INPUT` (angles in degrees, "
           "Hausdorff distance in % of the input's bounding-box diagonal).", "",
           "| mesh | method | # T | min angle | max angle | aspect max / mean | Hausdorff max / mean | valence sd |",
           "|---|---|---:|---:|---:|---:|---:|---:|"]
    for name, r in results.items():
        md.append(f"| {name} | HPDS-MT param, K = {OURS_K} | {stat_cells(r['ours']['remesh_stats'])} |")
        if "remesh_stats" in r["aip"]:
            md.append(f"| {name} | AIP remeshing, rate {SAMPLING_RATE} | {stat_cells(r['aip']['remesh_stats'])} |")
        else:
            md.append(f"| {name} | AIP remeshing, rate {SAMPLING_RATE} | failed | | | | | |")
    md += ["", "MeshLab 2020.09 writes the remesh with face indices into its vertex array before compaction "
           "(indices past the vertex count); `bench/param_aip.py` renumbers them by rank "
           + ", ".join(f"({n}: repaired {'yes' if r['aip']['remesh_indices_repaired'] else 'not needed'}, result "
                       f"closed manifold of the input's genus: {'yes' if r['aip']['remesh_closed_manifold_same_genus'] else '**no**'})"
                       for n, r in results.items() if "remesh_stats" in r["aip"]) + ".", "", "AIP commands:", ""]
    md += [f"- {n}: `{r['aip']['command']}`" for n, r in results.items()]
    retried = [f"{n} ({'; '.join(r['aip']['failed_attempts'])})" for n, r in results.items()
               if r["aip"].get("failed_attempts") and "error" not in r["aip"]]
    if retried:
        md += ["", "Runs that succeeded after failed attempts (meshlabserver exiting early, then the same "
               "script running to the end): " + ", ".join(retried) + "."]
    return "\n".join(md) + "\n"


if __name__ == "__main__":
    main()
