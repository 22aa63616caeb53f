#!/usr/bin/env python3
# Writes data/trefoil.off, the bundled default mesh: a tube of radius 0.4 around a trefoil
# knot, a closed genus-1 surface with a few thousand triangles whose local feature size
# (the tube radius) is known. SPDX-License-Identifier: GPL-3.0-or-later
import math, sys

def curve(t):
    return (math.sin(t) + 2 * math.sin(2 * t), math.cos(t) - 2 * math.cos(2 * t), -math.sin(3 * t))

def d1(t):
    return (math.cos(t) + 4 * math.cos(2 * t), -math.sin(t) + 4 * math.sin(2 * t), -3 * math.cos(3 * t))

def d2(t):
    return (-math.sin(t) - 8 * math.sin(2 * t), -math.cos(t) + 8 * math.cos(2 * t), 9 * math.sin(3 * t))

def sub(a, b): return tuple(x - y for x, y in zip(a, b))
def add(a, b): return tuple(x + y for x, y in zip(a, b))
def mul(a, s): return tuple(x * s for x in a)
def dot(a, b): return sum(x * y for x, y in zip(a, b))
def cross(a, b): return (a[1]*b[2]-a[2]*b[1], a[2]*b[0]-a[0]*b[2], a[0]*b[1]-a[1]*b[0])
def unit(a): n = math.sqrt(dot(a, a)); return mul(a, 1.0 / n)

def main(path, nu=160, nv=12, radius=0.4):
    pts, tris = [], []
    for i in range(nu):
        t = 2 * math.pi * i / nu
        T = unit(d1(t))
        acc = d2(t)
        N = unit(sub(acc, mul(T, dot(acc, T))))
        B = cross(T, N)
        c = curve(t)
        for j in range(nv):
            a = 2 * math.pi * j / nv
            pts.append(add(c, add(mul(N, radius * math.cos(a)), mul(B, radius * math.sin(a)))))
    idx = lambda i, j: (i % nu) * nv + (j % nv)
    for i in range(nu):
        for j in range(nv):
            tris.append((idx(i, j), idx(i, j + 1), idx(i + 1, j + 1)))
            tris.append((idx(i, j), idx(i + 1, j + 1), idx(i + 1, j)))
    with open(path, "w") as f:
        f.write("OFF\n# trefoil knot tube, radius %g, made by scripts/make_trefoil.py\n" % radius)
        f.write("%d %d 0\n" % (len(pts), len(tris)))
        for p in pts: f.write("%.17g %.17g %.17g\n" % p)
        for t in tris: f.write("3 %d %d %d\n" % t)

if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "data/trefoil.off")
