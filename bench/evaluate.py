#!/usr/bin/env python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""The evaluation of §7 of the seed paper (issue 6), run by bench/evaluate.sh.

For each mesh: `hpdsmt build`, three uniform fronts (`hpdsmt extract --triangles N`), the same
triangle counts given to the peers (`hpdsmt_peers ems|lt|remesh`, MeshLab AIP through
`xvfb-run meshlabserver`), every output scored by `hpdsmt stats --reference INPUT --json`;
then Table 1 (CSV + Markdown, beside the seed's numbers), Fig. 10 (share of MT triangles with a
minimum angle below 30°, and ratios c on one mesh), Fig. 11 (Hausdorff distance of ten uniform
fronts against the bound beta_z), Fig. 12-style renders and the timing table, all written to
docs/results/. Intermediate meshes go to the work folder (default build/eval).
"""
import argparse
import concurrent.futures
import csv
import datetime
import json
import math
import os
import platform
import shlex
import struct
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent

# Meshes of the data folder, in the order of the tables. "large": skipped by --quick.
MESHES = [
    ("bunny00", "bunny00.off", False),
    ("kitten", "kitten.off", False),
    ("fertility", "fertility.off", False),
    ("elephant", "elephant.off", False),
    ("spot", "spot.obj", False),
    ("ChineseDragon-10kv", "ChineseDragon-10kv.off", False),
    ("armadillo", "armadillo.off", True),
    ("igea", "igea.ply", True),
]
# Open meshes (ChineseDragon: two holes of 3 edges): hpdsmt and the peers both read them with
# --fill-holes, the same deterministic filling, so every method gets the same closed input; the
# scores are taken against the file as it is.
OPEN_MESHES = {"ChineseDragon-10kv.off"}


def fill_args(input_path):
    """The flag hpdsmt build and the peers read an open mesh with (none for a closed one)."""
    return ["--fill-holes"] if Path(input_path).name in OPEN_MESHES else []


SEED_NAMES = {"bunny00": "Bunny", "fertility": "Fertility", "ChineseDragon-10kv": "Chinese Dragon"}  # rows of the seed's Table 1
METHODS = ["HPDS-MT", "EMS", "LT", "REMESH", "AIP"]
COLUMNS = ["dataset", "method", "triangles", "min_angle_min", "min_angle_mean", "min_angle_sd",
           "max_angle_max", "max_angle_mean", "max_angle_sd", "aspect_max", "aspect_mean", "aspect_sd",
           "hausdorff_max", "hausdorff_mean", "hausdorff_sd", "valence_max", "valence_mean", "valence_sd",
           "seconds"]
RATIOS = [0.8, 0.85, 0.9, 0.95]


def log(*a):
    print("[evaluate]", *a, flush=True)


# -- running commands ----------------------------------------------------------------------

def run(cmd, env=None, timeout=None, check=True):
    """Runs cmd; returns (stdout, wall seconds, peak RSS MB of the child and its waited-for
    descendants from wait4, exit code). stderr is shown when it fails."""
    log("+", " ".join(shlex.quote(str(c)) for c in cmd))
    with tempfile.TemporaryFile("w+") as out, tempfile.TemporaryFile("w+") as err:
        t0 = time.monotonic()
        p = subprocess.Popen([str(c) for c in cmd], stdout=out, stderr=err, env=env)
        status = None
        deadline = None if timeout is None else t0 + timeout
        while True:
            pid, st, ru = os.wait4(p.pid, os.WNOHANG if deadline else 0)
            if pid == p.pid:
                status = st
                break
            if deadline and time.monotonic() > deadline:
                p.kill()
                pid, st, ru = os.wait4(p.pid, 0)
                status = None
                break
            time.sleep(0.2)
        wall = time.monotonic() - t0
        p.returncode = os.waitstatus_to_exitcode(st)
        out.seek(0)
        err.seek(0)
        stdout, stderr = out.read(), err.read()
    code = p.returncode if status is not None else -9
    if check and code != 0:
        sys.stderr.write(stderr[-4000:])
        raise RuntimeError(f"command failed (exit {code}{', timed out' if status is None else ''}): {cmd}")
    return stdout, wall, ru.ru_maxrss / 1024.0, code, stderr


def run_json(cmd, **kw):
    out, wall, rss, code, err = run(cmd, **kw)
    return json.loads(out), wall, rss


# -- the .hmt file (docs/hmt-format.md) ----------------------------------------------------

def read_hmt(path):
    import numpy as np
    data = Path(path).read_bytes()
    if data[:8] != b"HPDSMT\r\n":
        raise RuntimeError(f"{path}: not an .hmt file")
    version, endian, n, flags = struct.unpack_from("<IIII", data, 8)
    if version != 1 or endian != 0x01020304:
        raise RuntimeError(f"{path}: unsupported .hmt version {version}")
    sections = {}
    for i in range(n):
        sid, _, off, size, _, elem = struct.unpack_from("<IIQQII", data, 24 + 32 * i)
        sections[sid] = (off, size, elem)

    def section(sid, dtype):
        off, size, elem = sections[sid]
        assert elem == dtype.itemsize, (sid, elem, dtype.itemsize)
        return np.frombuffer(data, dtype=dtype, count=size // elem, offset=off)

    sample_t = np.dtype({"names": ["x", "y", "z", "face", "u", "v", "level", "radius", "alpha", "beta"],
                         "formats": ["<f8", "<f8", "<f8", "<u4", "<f8", "<f8", "<u4", "<f8", "<f8", "<f8"],
                         "offsets": [0, 8, 16, 24, 28, 36, 44, 48, 56, 64], "itemsize": 72})
    tri_t = np.dtype({"names": ["a", "b", "c", "creator", "destroyer"], "formats": ["<u4"] * 5,
                      "offsets": [0, 4, 8, 12, 16], "itemsize": 20})
    node_t = np.dtype({"names": ["sample", "level", "alpha", "beta", "bound"],
                       "formats": ["<u4", "<u4", "<f8", "<f8", "<f8"],
                       "offsets": [0, 4, 8, 16, 24], "itemsize": 32})
    s = section(1, sample_t)
    t = section(2, tri_t)
    nodes = section(3, node_t)
    off, size, _ = sections[6]
    meta = json.loads(data[off:off + size].decode("utf-8"))
    pts = np.stack([s["x"], s["y"], s["z"]], axis=1)
    tris = np.stack([t["a"], t["b"], t["c"]], axis=1).astype(np.int64)
    return {"points": pts, "triangles": tris, "creator": t["creator"].astype(np.int64),
            "destroyer": t["destroyer"].astype(np.int64), "n_nodes": len(nodes), "meta": meta,
            "sample_level": s["level"]}


def min_angles_deg(pts, tris):
    import numpy as np
    a, b, c = pts[tris[:, 0]], pts[tris[:, 1]], pts[tris[:, 2]]

    def angle(p, q, r):  # at p
        u, v = q - p, r - p
        return np.degrees(np.arctan2(np.linalg.norm(np.cross(u, v), axis=1), np.einsum("ij,ij->i", u, v)))

    return np.minimum(np.minimum(angle(a, b, c), angle(b, c, a)), angle(c, a, b))


# -- mesh reading for renders ----------------------------------------------------------------

def read_off(path):
    import numpy as np
    tok = Path(path).read_text().split()
    if tok[0] != "OFF":
        raise RuntimeError(f"{path}: not an ASCII OFF file")
    nv, nf = int(tok[1]), int(tok[2])
    v = np.array(tok[4:4 + 3 * nv], dtype=float).reshape(nv, 3)
    f = np.array(tok[4 + 3 * nv:4 + 3 * nv + 4 * nf], dtype=np.int64).reshape(nf, 4)
    assert (f[:, 0] == 3).all()
    return v, f[:, 1:]


def write_off(path, v, f):
    with open(path, "w") as out:
        out.write(f"OFF\n{len(v)} {len(f)} 0\n")
        for p in v:
            out.write(f"{p[0]:.17g} {p[1]:.17g} {p[2]:.17g}\n")
        for t in f:
            out.write(f"3 {t[0]} {t[1]} {t[2]}\n")


def abs_to_off(abs_path, off_path):
    """MeshLab's abstract-domain file: 'F,V' then V lines 'x,y,z;' then F lines 'a,b,c'."""
    lines = [ln.strip() for ln in Path(abs_path).read_text().splitlines() if ln.strip()]
    nf, nv = (int(x) for x in lines[0].rstrip(",").split(","))
    v = [[float(x) for x in lines[1 + i].rstrip(";").split(",")[:3]] for i in range(nv)]
    f = [[int(x) for x in lines[1 + nv + i].split(",")[:3]] for i in range(nf)]
    write_off(off_path, v, f)
    return nf


# -- the evaluation --------------------------------------------------------------------------

class Evaluation:
    def __init__(self, a):
        self.a = a
        self.hpdsmt = Path(a.build_dir) / "bin" / "hpdsmt"
        self.peers = Path(a.build_dir) / "bench" / "hpdsmt_peers"
        self.work = Path(a.work)
        self.out = Path(a.out)
        self.data = Path(a.data_dir)
        self.results = {"meshes": {}}

    def stats(self, mesh, reference):
        j, wall, _ = run_json([self.hpdsmt, "stats", mesh, "--reference", reference, "--json"])
        return j

    def build(self, name, input_path, ratio=None, tag=""):
        hmt = self.work / name / f"{name}{tag}.hmt"
        info = self.work / name / f"{name}{tag}.build.json"
        hmt.parent.mkdir(parents=True, exist_ok=True)
        if self.a.reuse_mt and hmt.exists() and info.exists():
            log(f"reusing {hmt} (--reuse-mt)")
            return hmt, json.loads(info.read_text())
        cmd = [self.hpdsmt, "build", input_path, "-o", hmt, "--json", "-q", *fill_args(input_path)]
        if ratio is not None:
            cmd += ["--ratio", str(ratio)]
        j, wall, rss = run_json(cmd)
        rec = {"wall_seconds": wall, "peak_rss_mb": rss, "report": j, "command": cmd_text(cmd)}
        info.write_text(json.dumps(rec, indent=1))
        return hmt, rec

    def extract(self, hmt, out, triangles):
        cmd = [self.hpdsmt, "extract", hmt, "-o", out, "--triangles", str(triangles), "--json"]
        j, wall, rss = run_json(cmd)
        return {"report": j, "wall_seconds": wall, "peak_rss_mb": rss}

    def peer(self, method, input_path, out, n):
        cmd = [self.peers, method, input_path, "-o", out, "-n", str(n), *fill_args(input_path)]
        j, wall, rss = run_json(cmd)
        j["wall_seconds"] = wall
        j["process_peak_rss_mb"] = rss
        return j

    def aip(self, input_path, out_off, n, workdir):
        """MeshLab 2020.09's Iso Parametrization abstract domain with [n, n] faces; returns a
        dict, or one with 'error' when MeshLab fails."""
        mlx = workdir / f"aip_{n}.mlx"
        abs_file = workdir / f"aip_{n}.abs"
        if abs_file.exists():
            abs_file.unlink()
        lo, hi = n, n
        mlx.write_text(mlx_script(aip_main_filter(lo, hi, abs_file.resolve())))
        env = dict(os.environ, QT_QPA_PLATFORM="offscreen")
        cmd = ["xvfb-run", "-a", "-s", "-screen 0 1024x768x24", "meshlabserver", "-i",
               Path(input_path).resolve(), "-s", mlx.resolve()]
        last = {}

        def attempt():
            _, last["wall"], last["rss"], code, last["err"] = run(cmd, env=env, timeout=self.a.aip_timeout,
                                                                  check=False)
            return code == 0 and abs_file.exists(), code, last["wall"]

        try:
            ok, failures = retry_meshlab(attempt)
        except Exception as e:  # noqa: BLE001
            return {"error": f"meshlabserver could not run: {e}"}
        wall, rss = last["wall"], last["rss"]
        if not ok:
            return {"error": f"meshlabserver failed ({'; '.join(failures)}), no abstract mesh written; "
                             f"stderr tail: {last['err'].strip()[-300:]}", "wall_seconds": wall}
        faces = abs_to_off(abs_file, out_off)
        return {"triangles": faces, "wall_seconds": wall, "seconds": wall, "peak_rss_mb": rss,
                "command": cmd_text(cmd), "range": [lo, hi], "failed_attempts": failures}

    def uses_aip(self, name):
        return self.a.aip == "all" or (self.a.aip == "auto" and name == "bunny00")

    def evaluate_mesh(self, name, file):
        input_path = self.data / file
        log(f"== {name}: {input_path}")
        d = self.work / name
        d.mkdir(parents=True, exist_ok=True)
        hmt, build = self.build(name, input_path)
        rep = build["report"]
        drain = rep["drain_triangles"]
        in_tris = self.stats_input(name, input_path)
        coarse = max(150, drain)
        middle = max(400, round(1.8 * coarse))
        fine = max(750, round(1.8 * middle))
        r = {"input": str(input_path), "input_triangles": in_tris, "build": build, "targets": [coarse, middle, fine],
             "rows": [], "fronts": [], "fig11": []}
        use_aip = self.uses_aip(name)
        counts = []
        per_count = []  # (count, outputs), in count order
        for target in (coarse, middle, fine):
            off = d / f"hpds_t{target}.off"
            e = self.extract(hmt, off, target)
            n = e["report"]["triangles"]
            if n in counts:
                log(f"{name}: target {target} gives the same front ({n} triangles) as a previous one; skipped")
                continue
            counts.append(n)
            final = d / f"HPDS-MT_{n}.off"
            off.replace(final)
            e["report"]["output"] = str(final)
            r["fronts"].append({"target": target, **e})
            outputs = {"HPDS-MT": (final, e["report"]["timings"]["extract"], n)}
            for method in ("ems", "lt", "remesh"):
                out = d / f"{method.upper()}_{n}.off"
                j = self.peer(method, input_path, out, n)
                r.setdefault("peers", []).append(j)
                outputs[method.upper()] = (out, j["seconds"], j["triangles"])
            per_count.append((n, outputs))
        # MeshLab AIP is single-threaded and takes minutes per count: once the other methods are
        # done (their times are not shared with it), its runs go to a pool of --aip-jobs processes.
        futures = {}
        if use_aip:
            with concurrent.futures.ThreadPoolExecutor(max_workers=max(1, self.a.aip_jobs)) as pool:
                # Starts 15 s apart: `xvfb-run -a` picks a free display by looking for lock files,
                # which two runs started at once could both find free.
                def job(k, n):
                    time.sleep(15 * k)
                    return self.aip(input_path, d / f"AIP_{n}.off", n, d)
                futures = {n: pool.submit(job, k, n) for k, (n, _) in enumerate(per_count)}
        for n, outputs in per_count:
            if n in futures:
                j = futures[n].result()
                j["target_triangles"] = n
                r.setdefault("aip", []).append(j)
                if "error" not in j:
                    outputs["AIP"] = (d / f"AIP_{n}.off", j["seconds"], j["triangles"])
                else:
                    log(f"AIP failed on {name} at {n}: {j['error']}")
            for method in METHODS:
                if method not in outputs:
                    continue
                path, seconds, tris = outputs[method]
                s = self.stats(path, input_path)
                r["rows"].append(row_from_stats(name, method, s, seconds))
        self.results["meshes"][name] = r
        return r

    def stats_input(self, name, input_path):
        j, _, _ = run_json([self.hpdsmt, "info", input_path, "--json"])
        return j.get("triangles")

    def fig11(self, name, file):
        """Ten uniform fronts from coarse to fine with their bound, EMS and LT at the same counts."""
        input_path = self.data / file
        r = self.results["meshes"][name]
        d = self.work / name / "fig11"
        d.mkdir(parents=True, exist_ok=True)
        hmt = self.work / name / f"{name}.hmt"
        lo = r["targets"][0]
        hi = max(lo * 20, min(r["input_triangles"] // 3, 30000))
        seen = []
        points = []
        k = 0
        while len(points) < 10 and k < 40:
            # geometric budgets from the coarse target up to hi; extra budgets fill duplicates
            t = round(lo * (hi / lo) ** (k / 9.0)) if k < 10 else round(lo * (hi / lo) ** ((k - 10 + 0.5) / 9.0))
            k += 1
            off = d / f"front_t{t}.off"
            e = self.extract(hmt, off, t)
            n = e["report"]["triangles"]
            if n in seen or n >= r["input_triangles"]:
                off.unlink(missing_ok=True)
                continue
            seen.append(n)
            s = self.stats(off, input_path)
            p = {"triangles": n, "level": e["report"]["filter"]["triangle_budget"]["level"],
                 "bound": e["report"]["hausdorff_bound"], "HPDS-MT": s["hausdorff"]["absolute_max"],
                 "diagonal": s["hausdorff"]["reference_diagonal"]}
            for method in ("ems", "lt"):
                out = d / f"{method}_{n}.off"
                self.peer(method, input_path, out, n)
                p[method.upper()] = self.stats(out, input_path)["hausdorff"]["absolute_max"]
            points.append(p)
        points.sort(key=lambda p: p["triangles"])
        r["fig11"] = points

    def fig10_ratios(self, name, file):
        input_path = self.data / file
        out = []
        for c in RATIOS:
            if c == 0.95 and name in self.results["meshes"]:  # the default build, made already
                hmt, b = self.work / name / f"{name}.hmt", self.results["meshes"][name]["build"]
            else:
                tag = "" if c == 0.95 else f"_c{c}"
                hmt, b = self.build(name, input_path, ratio=None if c == 0.95 else c, tag=tag)
            out.append({"ratio": c, "hmt": str(hmt), "build": b})
        self.results["fig10_ratios"] = {"mesh": name, "builds": out}


def aip_main_filter(min_faces, max_faces, abs_file):
    """The mlx block of MeshLab's "Iso Parametrization: Main" as every AIP run here uses it (Best
    Heuristic, the abstract domain written to abs_file); bench/param_aip.py uses it too."""
    return f""" <filter name="Iso Parametrization: Main">
  <Param type="RichInt" value="{min_faces}" name="targetAbstractMinFaceNum"/>
  <Param type="RichInt" value="{max_faces}" name="targetAbstractMaxFaceNum"/>
  <Param type="RichEnum" value="0" name="stopCriteria" enum_cardinality="4" enum_val0="Best Heuristic" enum_val1="Area + Angle" enum_val2="Regularity" enum_val3="L2"/>
  <Param type="RichInt" value="1" name="convergenceSpeed"/>
  <Param type="RichBool" value="true" name="DoubleStep"/>
  <Param type="RichString" value="" name="AbsLoadName"/>
  <Param type="RichString" value="{abs_file}" name="AbsSaveName"/>
 </filter>
"""


def mlx_script(*filters):
    return "<!DOCTYPE FilterScript>\n<FilterScript>\n" + "".join(filters) + "</FilterScript>\n"


def retry_meshlab(attempt):
    """meshlabserver 2020.09 sometimes exits 255 a few seconds into the Iso Parametrization
    filter (seen at bunny00's 738 count, and on fertility in bench/param_aip.py; the same script
    then runs to the end): up to three retries while a run fails within two minutes.
    attempt() runs once and returns (succeeded, exit code, seconds). Returns (succeeded, the
    failed attempts as text), reported with the result."""
    failures = []
    for k in (1, 2, 3, 4):
        ok, code, seconds = attempt()
        if ok:
            return True, failures
        failures.append(f"attempt {k}: exit {code} after {seconds:.0f} s")
        if seconds > 120:
            break
    return False, failures


def cmd_text(cmd):
    return " ".join(shlex.quote(str(c)) for c in cmd)


def row_from_stats(name, method, s, seconds):
    return {"dataset": name, "method": method, "triangles": s["triangles"],
            "min_angle_min": s["min_angle"]["min"], "min_angle_mean": s["min_angle"]["mean"],
            "min_angle_sd": s["min_angle"]["sd"],
            "max_angle_max": s["max_angle"]["max"], "max_angle_mean": s["max_angle"]["mean"],
            "max_angle_sd": s["max_angle"]["sd"],
            "aspect_max": s["aspect_ratio"]["max"], "aspect_mean": s["aspect_ratio"]["mean"],
            "aspect_sd": s["aspect_ratio"]["sd"],
            "hausdorff_max": s["hausdorff"]["max"], "hausdorff_mean": s["hausdorff"]["mean"],
            "hausdorff_sd": s["hausdorff"]["sd"],
            "valence_max": s["valence"]["max"], "valence_mean": s["valence"]["mean"], "valence_sd": s["valence"]["sd"],
            "seconds": seconds}


# -- outputs ---------------------------------------------------------------------------------

# Which way is better per column (None: not ranked; valence mean is fixed by Euler's formula).
BETTER = {"min_angle_min": "max", "min_angle_mean": "max", "min_angle_sd": "min", "max_angle_max": "min",
          "max_angle_mean": "min", "max_angle_sd": "min", "aspect_max": "min", "aspect_mean": "min",
          "aspect_sd": "min", "hausdorff_max": "min", "hausdorff_mean": "min", "hausdorff_sd": "min",
          "valence_max": "min", "valence_mean": None, "valence_sd": "min", "seconds": "min"}
DIGITS = {"valence_max": 0}


def fmt(col, v):
    if v is None or v == "":
        return ""
    v = float(v)
    if col == "seconds":
        return f"{v:.0f}" if v >= 100 else f"{v:.1f}" if v >= 10 else f"{v:.2g}"
    return f"{v:.{DIGITS.get(col, 2)}f}"


def write_csv(path, rows):
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=COLUMNS, lineterminator="\n")
        w.writeheader()
        for r in rows:
            w.writerow({c: (f"{r[c]:.6g}" if isinstance(r[c], float) else r[c]) for c in COLUMNS})


def load_seed():
    rows = []
    with open(ROOT / "bench" / "data" / "seed_table1.csv") as f:
        lines = [ln for ln in f if not ln.startswith("#")]
    for r in csv.DictReader(lines):
        rows.append(r)
    return rows


def md_group(rows, cols, bold=True):
    best = {}
    if bold:
        for c in cols:
            if BETTER.get(c) is None:
                continue
            vals = [float(r[c]) for r in rows if r.get(c) not in (None, "")]
            if not vals:
                continue
            best[c] = max(vals) if BETTER[c] == "max" else min(vals)
    out = []
    for r in rows:
        cells = []
        for c in cols:
            v = r.get(c, "")
            t = fmt(c, v) if c not in ("dataset", "method", "triangles") else str(v)
            if c in best and v not in (None, "") and fmt(c, v) == fmt(c, best[c]):
                t = f"**{t}**"
            cells.append(t)
        out.append("| " + " | ".join(cells) + " |")
    return out


def summary_lines(rows):
    """Where HPDS-MT wins and loses against each peer, counted over the (dataset, count) groups."""
    groups = {}
    for r in rows:
        groups.setdefault((r["dataset"], r["triangles"] if r["method"] == "HPDS-MT" else None), [])
    by_key = {}
    order = []
    for r in rows:
        if r["method"] == "HPDS-MT":
            key = (r["dataset"], r["triangles"])
            order.append(key)
            by_key[key] = {"HPDS-MT": r}
        else:
            by_key[order[-1]][r["method"]] = r
    lines = []
    checks = [("min_angle_min", "max", "smallest angle"), ("aspect_max", "min", "worst aspect ratio"),
              ("max_angle_max", "min", "largest angle"), ("min_angle_mean", "max", "mean min angle"),
              ("aspect_mean", "min", "mean aspect ratio"), ("hausdorff_max", "min", "Hausdorff distance"),
              ("hausdorff_mean", "min", "mean distance"), ("valence_sd", "min", "valence sd")]
    for peer in METHODS[1:]:
        pairs = [(g["HPDS-MT"], g[peer]) for g in by_key.values() if peer in g]
        if not pairs:
            continue
        parts = []
        for col, way, label in checks:
            wins = sum(1 for h, p in pairs if (h[col] > p[col] if way == "max" else h[col] < p[col]))
            parts.append(f"{label} {wins}/{len(pairs)}")
        lines.append(f"- **vs {peer}** (HPDS-MT better in): " + ", ".join(parts) + ".")
    return lines


def write_table_md(path, rows, results, command):
    seed = load_seed()
    cols = COLUMNS
    head = ("| dataset | method | # T | min angle min | μ | σ | max angle max | μ | σ | aspect max | μ | σ "
            "| Hausdorff max % | μ % | σ % | valence max | μ | σ | seconds |")
    sep = "|" + "---|" * 3 + "---:|" * (len(cols) - 3)
    w = []
    w.append("# Table 1, reproduced: HPDS-MT against EMS, LT, REMESH and AIP")
    w.append("")
    w.append("Generated by `bench/evaluate.sh` (`bench/evaluate.py`); do not edit by hand. Data: "
             "[`table1.csv`](table1.csv); every run's report: [`evaluation.json`](evaluation.json).")
    w.append("")
    w.append("```")
    w.append(command)
    w.append("```")
    w.append("")
    w.append(run_context(results))
    w.append("")
    w.append("**Method.** For each mesh, `hpdsmt build` (default ratio c = 0.95, seed 1), then three uniform "
             "fronts `hpdsmt extract --triangles N` with N = max(150, drain), max(400, 1.8 N₁), max(750, 1.8 N₂) "
             "(about 150 / 400 / 750 as in the seed's Bunny rows, raised where the MT's coarsest mesh, the drain, "
             "is larger); the triangle count each front actually has is given to the peers "
             "(`build/bench/hpdsmt_peers`, source `bench/peers.cpp`): **EMS** CGAL 5.5 edge collapse with "
             "`Edge_length_cost` + `Midpoint_placement` (the seed's EMS), **LT** the same with "
             "`LindstromTurk_cost` + `LindstromTurk_placement`, **REMESH** `Polygon_mesh_processing::isotropic_remeshing` "
             "(5 iterations) at a target edge length searched until the count is within 2 % of N (its count "
             "differs slightly), **AIP** MeshLab 2020.09 *Iso Parametrization: Main* with the abstract-domain size "
             "range [N, N], the abstract mesh read from its `.abs` file. Every mesh is scored by the same code, "
             "`hpdsmt stats MESH --reference INPUT --json` (angles in degrees, Hausdorff = two-sided, sampled, "
             "in % of the input's bounding-box diagonal, see `docs/metrics.md`; σ is the population sd). "
             "**seconds**: the algorithm's own time for that output: HPDS-MT the static extraction walk from the "
             "loaded MT (the build is a one-off cost, see [`timing.md`](timing.md)), EMS/LT the edge collapse, "
             "REMESH the one remeshing at the length found (the search is in `timing.md`), AIP the whole "
             "`meshlabserver` process. Bold: best per column within a row group (for σ and valence max the "
             "smallest; valence μ is set by Euler's formula and not ranked). Open inputs ("
             + ", ".join(f"`{m}`" for m in sorted(OPEN_MESHES)) + ", two holes of 3 edges) are read by `hpdsmt "
             "build` and by the peers with `--fill-holes` (the same deterministic filling, "
             "`docs/hole-filling.md`), so every method simplifies the same closed surface; they are scored "
             "against the file as it is.")
    w.append("")
    w.append("Bounds for c = 0.95 (Proposition 4): every angle in [28.36°, 123.28°], aspect ratio ≤ 3.209.")
    w.append("")
    w.append("## Where HPDS-MT wins and loses")
    w.append("")
    w.append("Counted over the row groups below (one per dataset and count):")
    w.append("")
    w.extend(summary_lines(rows))
    w.append("")
    hp = [r for r in rows if r["method"] == "HPDS-MT"]
    if hp:
        w.append(f"- **HPDS-MT against its own bounds**: smallest angle over all its rows "
                 f"{min(r['min_angle_min'] for r in hp):.2f}° (bound 28.36°), largest angle "
                 f"{max(r['max_angle_max'] for r in hp):.2f}° (bound 123.28°), worst aspect ratio "
                 f"{max(r['aspect_max'] for r in hp):.2f} (bound 3.209), in every row; peer rows within all three bounds: "
                 f"{sum(1 for r in rows if r['method'] != 'HPDS-MT' and r['min_angle_min'] >= 28.36 and r['max_angle_max'] <= 123.28 and r['aspect_max'] <= 3.209)} "
                 f"of {sum(1 for r in rows if r['method'] != 'HPDS-MT')}.")
    w.extend(seed_comparison(rows))
    w.extend(aip_notes(results))
    w.append("")
    w.append(AUTHOR_NOTES)
    w.append("")
    datasets = []
    for r in rows:
        if r["dataset"] not in datasets:
            datasets.append(r["dataset"])
    for ds in datasets:
        w.append(f"## {ds}")
        w.append("")
        w.append(head)
        w.append(sep)
        group = []
        for r in rows + [None]:
            if r is not None and r["dataset"] != ds:
                continue
            if group and (r is None or r["method"] == "HPDS-MT"):
                w.extend(md_group(group, cols))
                group = []
            if r is not None:
                group.append(r)
        w.append("")
        if ds in SEED_NAMES:
            w.append(f"The seed's own numbers for *{SEED_NAMES[ds]}* (Table 1 of `../shared/paper/hpds-mt.txt`, "
                     "transcribed in `bench/data/seed_table1.csv`; its EMS is CGAL, its AIP MeshLab, on its own "
                     "machine; no times given; bold as in our rows, recomputed):")
            w.append("")
            w.append(head.replace(" seconds |", ""))
            w.append("|" + "---|" * 3 + "---:|" * (len(cols) - 4))
            srows = [s for s in seed if s["dataset"] == SEED_NAMES[ds]]
            counts = []
            for s in srows:
                if s["triangles"] not in counts:
                    counts.append(s["triangles"])
            for n in counts:
                w.extend(md_group([s for s in srows if s["triangles"] == n], cols[:-1]))
            w.append("")
    Path(path).write_text("\n".join(w) + "\n")


def seed_comparison(rows):
    """Our rows against the seed's, method by method, at the matching (k-th) count."""
    seed = load_seed()
    out = []
    for ds, sname in SEED_NAMES.items():
        for m in ("HPDS-MT", "EMS", "AIP"):
            ours = [r for r in rows if r["dataset"] == ds and r["method"] == m]
            theirs = [s for s in seed if s["dataset"] == sname and s["method"] == m]
            if not ours or not theirs:
                continue
            pairs = list(zip(ours, theirs))
            cells = "; ".join(f"{o['triangles']} vs {t['triangles']}: min angle {o['min_angle_min']:.2f} vs "
                              f"{float(t['min_angle_min']):.2f}, aspect max {o['aspect_max']:.2f} vs "
                              f"{float(t['aspect_max']):.2f}, Hausdorff {o['hausdorff_max']:.2f} vs "
                              f"{float(t['hausdorff_max']):.2f} %" for o, t in pairs)
            out.append(f"- **{m} on {ds}, ours vs the seed's** (counts k-th to k-th): {cells}.")
    return out


def aip_notes(results):
    out = []
    for name, r in results["meshes"].items():
        for a in r.get("aip", []):
            if "error" in a:
                msg = a["error"].replace("\n", " / ")
                out.append(f"- **AIP failed on {name} at {a['target_triangles']} triangles** after "
                           f"{a.get('wall_seconds', 0):.0f} s: {msg}. Its row is missing.")
    return out


AUTHOR_NOTES = """Reading the counts: a win is a strictly better value in the same row group. The shape columns
follow from the construction (every HPDS-MT triangle is within the bounds of c = 0.95, which
the edge collapses do not try to keep); isotropic remeshing, which optimises shape directly and
is not bounded in theory, is the strongest shape peer, and LT, which minimises a volume/boundary
error, is the strongest distance peer. The distance columns are sampled estimates from the
same `hpdsmt stats` code for every method."""


def run_context(results):
    c = results["context"]
    return (f"Run {c['start']} → {c['end']} at commit {c['commit']}, on {c['nproc']} cores ({c['cpu']}), "
            f"load average before/after {c['load_before']} / {c['load_after']} (a shared machine: wall times "
            f"are inflated by other jobs).")


def write_timing(path_md, path_csv, results, command):
    rows = []
    for name, r in results["meshes"].items():
        b = r["build"]
        rep = b["report"]
        t = rep["timings"]
        row = {"dataset": name, "input_triangles": r["input_triangles"], "hpdsmt_build_s": b["wall_seconds"],
               "hpdsmt_build_peak_mb": b["peak_rss_mb"], "samples": rep["samples"], "levels": rep["levels"],
               "mt_triangles": rep["triangles"], "drain_triangles": rep["drain_triangles"]}
        row["hpdsmt_extract_ms"] = ";".join(f"{1000 * f['report']['timings']['extract']:.2f}" for f in r["fronts"])
        row["hpdsmt_extract_process_s"] = ";".join(f"{f['wall_seconds']:.2f}" for f in r["fronts"])
        row["counts"] = ";".join(str(f["report"]["triangles"]) for f in r["fronts"])
        for m in ("ems", "lt", "remesh"):
            ps = [p for p in r.get("peers", []) if p["method"] == m]
            row[f"{m}_s"] = ";".join(f"{p['seconds']:.3f}" for p in ps)
            row[f"{m}_peak_mb"] = max((p["peak_rss_mb"] for p in ps), default=0)
            if m == "remesh":
                row["remesh_search_s"] = ";".join(f"{p['search_seconds']:.2f}" for p in ps)
                row["remesh_steps"] = ";".join(str(len(p["search"])) for p in ps)
        aips = r.get("aip", [])
        row["aip_s"] = ";".join(f"{a['wall_seconds']:.1f}" if "error" not in a else "failed" for a in aips)
        rows.append(row)
    keys = list(rows[0].keys()) if rows else []
    for r in rows:
        for k in r:
            if k not in keys:
                keys.append(k)
    with open(path_csv, "w", newline="") as f:
        wr = csv.DictWriter(f, fieldnames=keys, lineterminator="\n")
        wr.writeheader()
        for r in rows:
            wr.writerow({k: (f"{v:.4g}" if isinstance(v, float) else v) for k, v in r.items()})
    w = ["# Timing: HPDS-MT build and extraction against each peer's run time (same run)", "",
         "Generated by `bench/evaluate.sh`; data in [`timing.csv`](timing.csv).", "", "```", command, "```", "",
         run_context(results), "",
         "- **build**: wall time and peak resident memory of the whole `hpdsmt build` process (reading the input, "
         "sampling, initial and dense mesh, Algorithm 1, writing the .hmt), peak from `wait4`.",
         "- **extract**: the static extraction walk of `hpdsmt extract --triangles N` from the loaded MT "
         "(`timings.extract` of its JSON), per count; *process* is the whole command, dominated by reading the "
         ".hmt file.",
         "- **EMS / LT**: `edge_collapse` alone (input loading and conversion untimed), per count; "
         "**REMESH**: one `isotropic_remeshing` at the edge length found, and the whole search (several "
         "remeshings of the input); peak memory is the peer process's VmHWM (input + work); "
         "**AIP**: the `xvfb-run meshlabserver` process wall time.", "",
         "| dataset | input tris | build s | build peak MB | counts | extract ms | extract process s | EMS s | LT s "
         "| REMESH s (search s, steps) | AIP s | EMS / LT / REMESH peak MB |",
         "|---|---:|---:|---:|---|---|---|---|---|---|---|---|"]
    for r in rows:
        rem = ";".join(f"{a} ({b}, {c})" for a, b, c in zip(r["remesh_s"].split(";"), r["remesh_search_s"].split(";"),
                                                            r["remesh_steps"].split(";")))
        w.append(f"| {r['dataset']} | {r['input_triangles']:,} | {r['hpdsmt_build_s']:.1f} | "
                 f"{r['hpdsmt_build_peak_mb']:.0f} | {r['counts']} | {r['hpdsmt_extract_ms']} | "
                 f"{r['hpdsmt_extract_process_s']} | {r['ems_s']} | {r['lt_s']} | {rem} | {r['aip_s'] or '–'} | "
                 f"{r['ems_peak_mb']:.0f} / {r['lt_peak_mb']:.0f} / {r['remesh_peak_mb']:.0f} |")
    w.append("")
    w.append("Values separated by `;` are per count, in the order of *counts*. The MT is built once and "
             "serves every count (and every adaptive front); each peer runs again for each count.")
    Path(path_md).write_text("\n".join(w) + "\n")


# -- figures ---------------------------------------------------------------------------------

def share_curve(ax, ang, creator, label):
    """Cumulative share below 30 degrees over the triangles sorted coarse to fine; returns the
    largest value past the first 1 % (the y range: the first few triangles make spikes)."""
    import numpy as np
    order = np.lexsort((np.arange(len(ang)), -creator))  # coarse (late creator) to fine
    below = np.cumsum(ang[order] < 30.0)
    k = np.arange(1, len(ang) + 1)
    x, y = 100.0 * k / len(ang), 100.0 * below / k
    ax.plot(x, y, label=label)
    return float(y[x >= 1.0].max())


def fig10(results, work, out_png, out_md):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np

    fig, axes = plt.subplots(1, 2, figsize=(13, 5.2))
    table_left = []
    ymax = [0.0, 0.0]
    for name, r in results["meshes"].items():
        mt = read_hmt(work / name / f"{name}.hmt")
        ang = min_angles_deg(mt["points"], mt["triangles"])
        ymax[0] = max(ymax[0], share_curve(axes[0], ang, mt["creator"], name))
        drain = mt["n_nodes"] - 1
        tb = int((mt["destroyer"] == drain).sum())
        b = r["build"]
        table_left.append([name, f"{tb:,}", f"{len(ang):,}", f"{ang.min():.2f}", f"{100 * (ang < 30).mean():.2f}",
                           f"{b['report']['timings']['decimation']:.1f}"])
    axes[0].set_xlabel("accumulated MT triangles, coarsest (0) to finest (100) [%]")
    axes[0].set_ylabel("triangles with min angle < 30° [%]")
    axes[0].set_title("Fig. 10 left: c = 0.95, every mesh")
    axes[0].grid(alpha=0.3)
    axes[0].legend(fontsize=8)
    theta = math.degrees(math.asin(0.95 / 2))
    t = axes[0].table(cellText=table_left, colLabels=["mesh", "#T_b", "#T", "min θ", "<30° %", "Alg. 1 s"],
                      loc="bottom", bbox=[0.0, -0.62, 1.0, 0.42], fontsize=8)
    t.auto_set_font_size(False)
    t.set_fontsize(8)
    axes[0].text(0.0, -0.68, f"θ_min (c = 0.95) = {theta:.2f}°", transform=axes[0].transAxes, fontsize=8)

    table_right = []
    fr = results.get("fig10_ratios")
    if fr:
        for b in fr["builds"]:
            c = b["ratio"]
            mt = read_hmt(Path(b["hmt"]))
            ang = min_angles_deg(mt["points"], mt["triangles"])
            ymax[1] = max(ymax[1], share_curve(axes[1], ang, mt["creator"], f"c = {c}"))
            drain = mt["n_nodes"] - 1
            coarse = mt["destroyer"] == drain
            table_right.append([f"{c}", str(b["build"]["report"]["levels"]), f"{ang[coarse].min():.2f}",
                                f"{ang.min():.2f}", f"{math.degrees(math.asin(c / 2)):.2f}",
                                f"{100 * (ang < 30).mean():.2f}"])
        axes[1].set_title(f"Fig. 10 right: ratios c on {fr['mesh']}")
        t = axes[1].table(cellText=table_right,
                          colLabels=["c", "#L", "min θ coarse", "min θ MT", "θ_min", "<30° %"],
                          loc="bottom", bbox=[0.0, -0.62, 1.0, 0.42])
        t.auto_set_font_size(False)
        t.set_fontsize(8)
    axes[1].set_xlabel("accumulated MT triangles, coarsest (0) to finest (100) [%]")
    axes[1].set_ylabel("triangles with min angle < 30° [%]")
    axes[1].grid(alpha=0.3)
    axes[1].legend(fontsize=8)
    for i in (0, 1):
        if ymax[i] > 0:
            axes[i].set_ylim(0, 1.15 * ymax[i])
    fig.subplots_adjust(bottom=0.36, wspace=0.25)
    fig.savefig(out_png, dpi=110)
    plt.close(fig)
    md = ["# Fig. 10: shape of every MT triangle", "", "![Fig. 10](fig10.png)", "",
          "Generated by `bench/evaluate.sh`. x: the MT's triangles sorted from the coarsest to the finest "
          "(by creating node, latest first: node 0 creates the finest mesh, the drain destroys the coarsest), "
          "accumulated; y: the share of the accumulated triangles whose minimum angle is below 30° (y range "
          "cut at the largest value past the first 1 %: over the first few triangles the share jumps). "
          "#T_b: triangles of the coarsest mesh (the drain's floor); #T: all MT triangles; min θ: the smallest "
          "angle over the whole MT; Alg. 1 s: the decimation phase of `hpdsmt build`.", "",
          f"θ_min for c = 0.95: {theta:.2f}°.", "",
          "| mesh | #T_b | #T | min θ (MT) | < 30° % | Alg. 1 s |", "|---|---:|---:|---:|---:|---:|"]
    md += ["| " + " | ".join(row) + " |" for row in table_left]
    if table_right:
        md += ["", f"Ratios on {fr['mesh']} (`hpdsmt build --ratio c`):", "",
               "| c | #L | min θ (coarsest mesh) | min θ (MT) | θ_min = asin(c/2) | < 30° % |",
               "|---:|---:|---:|---:|---:|---:|"]
        md += ["| " + " | ".join(row) + " |" for row in table_right]
    Path(out_md).write_text("\n".join(md) + "\n")


def fig11(results, out_png, out_md):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    names = [n for n in ("fertility", "bunny00") if results["meshes"].get(n, {}).get("fig11")]
    if not names:
        return
    fig, axes = plt.subplots(1, len(names), figsize=(6.2 * len(names), 4.6), squeeze=False)
    md = ["# Fig. 11: Hausdorff distance of ten uniform fronts against the bound β_z", "", "![Fig. 11](fig11.png)",
          "", "Generated by `bench/evaluate.sh`. Fronts: `hpdsmt extract --triangles N` for ten budgets N "
          "from the coarse count of Table 1 up to about a third of the input (geometric), distinct fronts "
          "only; EMS and LT at the same counts. Distances: the two-sided sampled Hausdorff distance of "
          "`hpdsmt stats --reference INPUT` in input units (`absolute_max`); bound: `hausdorff_bound` of "
          "`hpdsmt extract --json` (β_z of Proposition 6; none for a front without a level-2 sample).", ""]
    for ax, name in zip(axes[0], names):
        pts = results["meshes"][name]["fig11"]
        x = list(range(1, len(pts) + 1))
        for key, style in (("bound", "k--"), ("HPDS-MT", "o-"), ("EMS", "s-"), ("LT", "^-")):
            ys = [p[key] if p[key] is not None else float("nan") for p in pts]
            ax.plot(x, ys, style, label="bound β_z" if key == "bound" else key)
        ax.set_yscale("log")
        ax.set_xticks(x)
        ax.set_xticklabels([f"{i}\n{p['triangles']}" for i, p in zip(x, pts)], fontsize=7)
        ax.set_xlabel("front, coarse (1) to fine (10); triangles")
        ax.set_ylabel("absolute Hausdorff distance")
        ax.set_title(name)
        ax.grid(alpha=0.3, which="both")
        ax.legend(fontsize=8)
        md += [f"## {name}", "", "| front | triangles | level | bound β_z | HPDS-MT | EMS | LT | HPDS-MT ≤ bound |",
               "|---:|---:|---:|---:|---:|---:|---:|---|"]
        for i, p in enumerate(pts, 1):
            b = p["bound"]
            ok = "–" if b is None else ("yes" if p["HPDS-MT"] <= b else "**no**")
            md.append(f"| {i} | {p['triangles']} | {p['level']} | {'none' if b is None else f'{b:.4g}'} | "
                      f"{p['HPDS-MT']:.4g} | {p['EMS']:.4g} | {p['LT']:.4g} | {ok} |")
        md.append("")
    fig.tight_layout()
    fig.savefig(out_png, dpi=110)
    plt.close(fig)
    Path(out_md).write_text("\n".join(md) + "\n")


def render(meshes, out_png, title):
    """Flat-shaded renders with wireframe, same orthographic camera for all: back faces culled,
    front faces drawn far to near (painter's algorithm) with matplotlib, no GPU."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np
    from matplotlib.collections import PolyCollection

    allv = np.concatenate([v for _, v, _ in meshes])
    center = 0.5 * (allv.min(0) + allv.max(0))
    # Camera: a slight turn about the vertical (y) axis and a slight tilt, looking along -z.
    ay, ax_ = math.radians(-25.0), math.radians(10.0)
    ry = np.array([[math.cos(ay), 0, math.sin(ay)], [0, 1, 0], [-math.sin(ay), 0, math.cos(ay)]])
    rx = np.array([[1, 0, 0], [0, math.cos(ax_), -math.sin(ax_)], [0, math.sin(ax_), math.cos(ax_)]])
    rot = rx @ ry
    light = np.array([0.3, 0.5, 1.0])
    light /= np.linalg.norm(light)
    fig, axes = plt.subplots(1, len(meshes), figsize=(3.6 * len(meshes), 3.9))
    proj_all = (allv - center) @ rot.T
    lo, hi = proj_all[:, :2].min(0), proj_all[:, :2].max(0)
    pad = 0.04 * (hi - lo).max()
    for axp, (label, v, f) in zip(np.atleast_1d(axes), meshes):
        p = (v - center) @ rot.T
        tri = p[f]
        n = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
        if np.einsum("ij,ij->", tri[:, 0], n) < 0:  # inward-oriented mesh: flip the normals
            n = -n
        front = n[:, 2] > 0
        nn = n[front] / np.linalg.norm(n[front], axis=1, keepdims=True)
        shade = 0.25 + 0.75 * np.clip(nn @ light, 0, 1)
        t2 = tri[front]
        order = np.argsort(t2[:, :, 2].mean(1))  # far (small z) first
        colors = np.stack([0.55 * shade, 0.7 * shade, 0.9 * shade, np.ones_like(shade)], 1)[order]
        pc = PolyCollection(t2[order][:, :, :2], facecolors=colors, edgecolors="k", linewidths=0.25)
        axp.add_collection(pc)
        axp.set_xlim(lo[0] - pad, hi[0] + pad)
        axp.set_ylim(lo[1] - pad, hi[1] + pad)
        axp.set_aspect("equal")
        axp.axis("off")
        axp.set_title(f"{label}\n{len(f)} triangles", fontsize=9)
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    fig.savefig(out_png, dpi=130)
    plt.close(fig)


# -- main --------------------------------------------------------------------------------------

def git(*args):
    try:
        return subprocess.run(["git", *args], cwd=ROOT, capture_output=True, text=True, check=True).stdout.strip()
    except Exception:  # noqa: BLE001
        return "unknown"


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--build-dir", default=str(ROOT / "build"))
    ap.add_argument("--data-dir", default=os.environ.get("HPDSMT_DATA_DIR", str(ROOT.parent / "shared" / "data")))
    ap.add_argument("--out", default=str(ROOT / "docs" / "results"))
    ap.add_argument("--work", default=None, help="intermediate files (default BUILD_DIR/eval)")
    ap.add_argument("--meshes", default="", help="comma-separated stems (default: every closed mesh)")
    ap.add_argument("--quick", action="store_true", help="skip the large meshes (armadillo, igea)")
    ap.add_argument("--aip", choices=["auto", "all", "none"], default="auto",
                    help="MeshLab AIP: auto = bunny00 only (default), all meshes, or none")
    ap.add_argument("--aip-timeout", type=float, default=3600.0,
                    help="seconds one meshlabserver run may take (wall; a loaded machine needs more)")
    ap.add_argument("--aip-jobs", type=int, default=2, help="meshlabserver runs at once (one per count)")
    ap.add_argument("--ratio-mesh", default="kitten", help="mesh of Fig. 10 right ('' to skip)")
    ap.add_argument("--render-mesh", default="bunny00")
    ap.add_argument("--reuse-mt", action="store_true", help="reuse .hmt files of an earlier run in the work folder")
    ap.add_argument("--command", default="", help="the command line to record in the outputs")
    ap.add_argument("--report-only", action="store_true",
                    help="only regenerate the tables and figures from WORK/results.json of an earlier run")
    a = ap.parse_args()
    a.work = a.work or str(Path(a.build_dir) / "eval")
    names = [m for m in a.meshes.split(",") if m] if a.meshes else None
    meshes = [(n, f) for n, f, large in MESHES if (names is None or n in names) and not (a.quick and large)]
    if names:
        unknown = set(names) - {n for n, _, _ in MESHES}
        if unknown:
            ap.error(f"unknown mesh(es) {sorted(unknown)}; known: {[n for n, _, _ in MESHES]}")
    for n, f in meshes:
        if not (Path(a.data_dir) / f).exists():
            ap.error(f"{Path(a.data_dir) / f} is missing (set HPDSMT_DATA_DIR or --data-dir)")
    ev = Evaluation(a)
    ev.work.mkdir(parents=True, exist_ok=True)
    ev.out.mkdir(parents=True, exist_ok=True)
    if a.report_only:
        ev.results = json.loads((ev.work / "results.json").read_text())
        report(ev, a, ev.results["command"])
        return
    command = a.command or "bench/evaluate.py " + " ".join(shlex.quote(x) for x in sys.argv[1:])
    dirty = git("status", "--porcelain", "--", "src", "include", "apps", "bench")
    ctx = {"start": datetime.datetime.utcnow().strftime("%Y-%m-%d %H:%M UTC"),
           "commit": git("rev-parse", "--short", "HEAD") + (" (uncommitted changes in src/include/apps/bench)" if dirty else ""),
           "nproc": os.cpu_count(), "cpu": platform.processor() or cpu_model(),
           "load_before": " ".join(Path("/proc/loadavg").read_text().split()[:3])}
    ev.results["context"] = ctx
    ev.results["command"] = command
    # The meshes MeshLab AIP runs on go last: the others' rows do not wait for it.
    for n, f in sorted(meshes, key=lambda m: ev.uses_aip(m[0])):
        ev.evaluate_mesh(n, f)
        if n in ("fertility", "bunny00"):
            ev.fig11(n, f)
    order = [n for n, _, _ in MESHES]
    ev.results["meshes"] = dict(sorted(ev.results["meshes"].items(), key=lambda kv: order.index(kv[0])))
    ratio_file = dict((n, f) for n, f, _ in MESHES).get(a.ratio_mesh)
    if a.ratio_mesh and ratio_file and (names is None or a.ratio_mesh in names):
        ev.fig10_ratios(a.ratio_mesh, ratio_file)
    ctx["end"] = datetime.datetime.utcnow().strftime("%Y-%m-%d %H:%M UTC")
    ctx["load_after"] = " ".join(Path("/proc/loadavg").read_text().split()[:3])
    (ev.work / "results.json").write_text(json.dumps(ev.results, indent=1))
    report(ev, a, command)


def report(ev, a, command):
    rows = [row for r in ev.results["meshes"].values() for row in r["rows"]]
    write_csv(ev.out / "table1.csv", rows)
    write_table_md(ev.out / "table1.md", rows, ev.results, command)
    write_timing(ev.out / "timing.md", ev.out / "timing.csv", ev.results, command)
    fig10(ev.results, ev.work, ev.out / "fig10.png", ev.out / "fig10.md")
    fig11(ev.results, ev.out / "fig11.png", ev.out / "fig11.md")
    rm = a.render_mesh
    if rm in ev.results["meshes"]:
        r = ev.results["meshes"][rm]
        n = r["fronts"][len(r["fronts"]) // 2]["report"]["triangles"]
        d = ev.work / rm
        ms = []
        for m in METHODS:
            p = d / f"{m}_{n}.off"
            if m == "REMESH" or not p.exists():
                cand = sorted(d.glob(f"{m}_{n}.off"))
                p = cand[0] if cand else p
            if p.exists():
                v, f = read_off(p)
                ms.append((m, v, f))
        render(ms, ev.out / f"fig12_{rm}.png", f"{rm}, same camera, flat shading + wireframe (count {n})")
    # Paths relative to the repository in the published report.
    Path(ev.out / "evaluation.json").write_text(json.dumps(relativize(ev.results), indent=1) + "\n")
    log(f"wrote {ev.out}/table1.csv, table1.md, timing.md, fig10.png, fig11.png, fig12_{rm}.png, evaluation.json")


def relativize(obj):
    root, work_parent = str(ROOT) + "/", str(ROOT.parent) + "/"
    if isinstance(obj, dict):
        return {k: relativize(v) for k, v in obj.items()}
    if isinstance(obj, list):
        return [relativize(v) for v in obj]
    if isinstance(obj, str):
        return obj.replace(root, "").replace(work_parent, "../")
    return obj


def cpu_model():
    for line in Path("/proc/cpuinfo").read_text().splitlines():
        if line.startswith("model name"):
            return line.split(":", 1)[1].strip()
    return "unknown"


if __name__ == "__main__":
    main()
