#!/usr/bin/env python3
"""Cross-check our bounded biharmonic weights (src/cli/bbw.ts) against libigl.

BBW: Jacobson, Baran, Popovic, Sorkine 2011 -- per handle, minimise 1/2 w'Qw,
Q = L M^-1 L, with w = 1/0 at the handle vertices and 0 <= w <= 1, then
normalise rows. libigl: igl.bbw(V, F, b, bc, partition_unity=False).

Usage:
  python3 scripts/bbw-crosscheck.py              all meshes (500..8000 vertices)
  python3 scripts/bbw-crosscheck.py --quick      skip the 8000-vertex mesh
  python3 scripts/bbw-crosscheck.py --fixtures   also rewrite tests/fixtures/bbw/*.json
  python3 scripts/bbw-crosscheck.py --time mesh.json [--repeat N]
        time libigl alone on a mesh in the CLI's input format; prints
        {"seconds": median, "converged": bool}  (used by bench/bbw.ts)

Requires: pip install libigl numpy scipy   (and node/npx for our side)

libigl's active set stops silently at max_iter, so we run it with a large
max_iter and verify the KKT conditions of its raw (unnormalised) weights:
for every handle column, with g = Q w scaled by diag(Q),
  w = 0 -> g >= -eps,  w = 1 -> g <= eps,  0 < w < 1 -> |g| <= eps.
"""
import json
import os
import subprocess
import sys
import tempfile
import time

try:
    import numpy as np
    import scipy.sparse as sp
    import scipy.spatial
    import igl
except ImportError as exc:  # pragma: no cover
    sys.stderr.write(f"missing dependency ({exc}); install with: pip install libigl numpy scipy\n")
    sys.exit(2)

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
FIXTURE_DIR = os.path.join(ROOT, "tests", "fixtures", "bbw")
MAX_ITER = 2000
KKT_EPS = 1e-6


# ---------------------------------------------------------------- meshes
def polygon_inside(P, poly):
    """Even-odd ray casting for many points against one closed polygon."""
    x, y = P[:, 0][:, None], P[:, 1][:, None]
    x0, y0 = poly[:, 0][None, :], poly[:, 1][None, :]
    x1, y1 = np.roll(poly[:, 0], -1)[None, :], np.roll(poly[:, 1], -1)[None, :]
    crosses = ((y0 > y) != (y1 > y)) & (x < (x1 - x0) * (y - y0) / (y1 - y0 + 1e-300) + x0)
    return crosses.sum(axis=1) % 2 == 1


def resample(poly, h):
    """Points along a closed polygon with spacing about h (corners kept)."""
    out = []
    for a, b in zip(poly, np.roll(poly, -1, axis=0)):
        k = max(1, int(np.ceil(np.linalg.norm(b - a) / h)))
        for t in range(k):
            out.append(a + (b - a) * t / k)
    return np.array(out)


def shape_polygons(kind):
    if kind == "square":
        return [np.array([[0, 0], [1, 0], [1, 1], [0, 1]], float)]
    if kind == "disk":
        t = np.linspace(0, 2 * np.pi, 200, endpoint=False)
        return [np.c_[0.5 + 0.5 * np.cos(t), 0.5 + 0.5 * np.sin(t)]]
    if kind == "ell":
        return [np.array([[0, 0], [1, 0], [1, 0.45], [0.45, 0.45], [0.45, 1], [0, 1]], float)]
    if kind == "star":
        t = np.linspace(0, 2 * np.pi, 10, endpoint=False) + np.pi / 2
        r = np.where(np.arange(10) % 2 == 0, 0.5, 0.22)
        return [np.c_[0.5 + r * np.cos(t), 0.5 + r * np.sin(t)]]
    if kind == "hole":
        outer = np.array([[0, 0], [1, 0], [1, 1], [0, 1]], float)
        t = np.linspace(0, 2 * np.pi, 60, endpoint=False)
        hole = np.c_[0.5 + 0.2 * np.cos(t), 0.45 + 0.2 * np.sin(t)]
        return [outer, hole]
    raise ValueError(kind)


def make_mesh(kind, target_vertices, seed):
    """Jittered lattice + boundary samples, Delaunay, keep triangles inside the shape."""
    rng = np.random.default_rng(seed)
    polys = shape_polygons(kind)
    outer = polys[0]
    area = 0.5 * abs(np.dot(outer[:, 0], np.roll(outer[:, 1], 1)) - np.dot(outer[:, 1], np.roll(outer[:, 0], 1)))
    for hole in polys[1:]:
        area -= 0.5 * abs(np.dot(hole[:, 0], np.roll(hole[:, 1], 1)) - np.dot(hole[:, 1], np.roll(hole[:, 0], 1)))
    h = np.sqrt(area / target_vertices)
    g = np.arange(-h, 1 + h, h)
    X, Y = np.meshgrid(g, g)
    P = np.c_[X.ravel(), Y.ravel()] + rng.uniform(-0.35 * h, 0.35 * h, (X.size, 2))

    def inside(Q):
        keep = polygon_inside(Q, outer)
        for hole in polys[1:]:
            keep &= ~polygon_inside(Q, hole)
        return keep

    def dist_to_boundary(Q):
        d = np.full(len(Q), np.inf)
        for poly in polys:
            a, b = poly, np.roll(poly, -1, axis=0)
            for p0, p1 in zip(a, b):
                e = p1 - p0
                t = np.clip(((Q - p0) @ e) / (e @ e), 0, 1)
                d = np.minimum(d, np.linalg.norm(Q - (p0 + t[:, None] * e), axis=1))
        return d

    P = P[inside(P) & (dist_to_boundary(P) > 0.5 * h)]
    B = np.vstack([resample(poly, h) for poly in polys])
    V = np.vstack([B, P])
    F = scipy.spatial.Delaunay(V).simplices
    centroids = V[F].mean(axis=1)
    F = F[inside(centroids)]
    # Drop slivers and unreferenced vertices, orient counter-clockwise.
    e1, e2 = V[F[:, 1]] - V[F[:, 0]], V[F[:, 2]] - V[F[:, 0]]
    cross = e1[:, 0] * e2[:, 1] - e1[:, 1] * e2[:, 0]
    F = F[np.abs(cross) > 1e-3 * h * h]
    cross = cross[np.abs(cross) > 1e-3 * h * h]
    F[cross < 0] = F[cross < 0][:, [0, 2, 1]]
    used = np.unique(F)
    remap = -np.ones(len(V), dtype=np.int64)
    remap[used] = np.arange(len(used))
    return V[used], remap[F]


def farthest_handles(V, count):
    b = [int(np.argmin(V[:, 0] + V[:, 1]))]
    d = np.linalg.norm(V - V[b[0]], axis=1)
    for _ in range(count - 1):
        j = int(np.argmax(d))
        b.append(j)
        d = np.minimum(d, np.linalg.norm(V - V[j], axis=1))
    return np.array(b, dtype=np.int64)


MESHES = [  # name, shape, target vertices, handles, seed, fixture?
    ("square-600", "square", 600, 4, 1, True),
    ("ell-1000", "ell", 1000, 6, 2, True),
    ("star-1400", "star", 1400, 10, 3, True),
    ("hole-2500", "hole", 2500, 8, 4, False),
    ("disk-4000", "disk", 4000, 12, 5, False),
    ("square-8000", "square", 8000, 15, 6, False),
]


# ---------------------------------------------------------------- libigl
def libigl_bbw(V, F, b):
    bc = np.eye(len(b))
    t = time.perf_counter()
    W = igl.bbw(V, F, b, bc, partition_unity=False, max_iter=MAX_ITER)
    Wn = W / W.sum(axis=1, keepdims=True)
    return W, Wn, time.perf_counter() - t


def kkt_violation(V, F, b, W):
    """Largest KKT violation over all handle columns, in units of g_i / Q_ii."""
    L = igl.cotmatrix(V, F)
    M = igl.massmatrix(V, F, igl.MASSMATRIX_TYPE_VORONOI)
    Q = (L @ sp.diags(1.0 / M.diagonal()) @ L).tocsr()
    free = np.setdiff1d(np.arange(len(V)), b)
    d = Q.diagonal()[free]
    worst = 0.0
    for j in range(W.shape[1]):
        w = W[:, j]
        g = (Q @ w)[free] / d
        wf = w[free]
        at0 = wf <= 1e-12
        at1 = wf >= 1 - 1e-12
        mid = ~(at0 | at1)
        worst = max(worst, float(np.max(-g[at0], initial=0)), float(np.max(g[at1], initial=0)),
                    float(np.max(np.abs(g[mid]), initial=0)))
        worst = max(worst, float(np.max(-wf, initial=0)), float(np.max(wf - 1, initial=0)))
    return worst


# ---------------------------------------------------------------- ours
def cli_input(V, F, b):
    return {"vertices": V.tolist(), "triangles": F.tolist(), "handles": V[b].tolist()}


def run_ours(path):
    cmd = ["npx", "tsx", os.path.join(ROOT, "src", "cli", "bbw.ts"), path]
    t = time.perf_counter()
    res = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True)
    wall = time.perf_counter() - t
    if res.returncode != 0:
        raise RuntimeError(f"our CLI failed ({res.returncode}): {res.stderr.strip()}")
    out = json.loads(res.stdout)
    return np.array(out["weights"], dtype=float), float(out["seconds"]), wall


def write_fixture(name, V, F, b, Wn):
    os.makedirs(FIXTURE_DIR, exist_ok=True)
    data = {
        "source": "scripts/bbw-crosscheck.py: igl.bbw(partition_unity=False) then row-normalised",
        "vertices": np.round(V, 9).tolist(),
        "triangles": F.tolist(),
        "handleVertices": b.tolist(),
        "weights": np.round(Wn, 6).tolist(),
    }
    with open(os.path.join(FIXTURE_DIR, name + ".json"), "w") as fh:
        json.dump(data, fh, separators=(",", ":"))


def time_only(path, repeat):
    with open(path) as fh:
        d = json.load(fh)
    V = np.array(d["vertices"], dtype=float)
    F = np.array(d["triangles"], dtype=np.int64)
    H = np.array(d["handles"], dtype=float)
    b = np.array([int(np.argmin(np.sum((V - h) ** 2, axis=1))) for h in H], dtype=np.int64)
    times = []
    for _ in range(repeat):
        W, _, secs = libigl_bbw(V, F, b)
        times.append(secs)
    print(json.dumps({"seconds": float(np.median(times)), "converged": kkt_violation(V, F, b, W) <= KKT_EPS}))


def main(argv):
    if "--time" in argv:
        i = argv.index("--time")
        repeat = int(argv[argv.index("--repeat") + 1]) if "--repeat" in argv else 3
        time_only(argv[i + 1], repeat)
        return 0
    quick = "--quick" in argv
    fixtures = "--fixtures" in argv
    header = f"{'mesh':<12} {'verts':>6} {'handles':>7} {'max|diff|':>10} {'ours s':>8} {'libigl s':>9} {'ratio':>6} {'libigl KKT':>11}"
    print(header)
    print("-" * len(header))
    ok = True
    with tempfile.TemporaryDirectory() as tmp:
        for name, kind, nv, nh, seed, is_fixture in MESHES:
            if quick and nv > 4000:
                continue
            V, F = make_mesh(kind, nv, seed)
            # Snap to float32-exact coordinates rounded like the fixture, so every side sees the same mesh.
            V = np.round(V, 9)
            b = farthest_handles(V, nh)
            W, Wn, igl_secs = libigl_bbw(V, F, b)
            kkt = kkt_violation(V, F, b, W)
            path = os.path.join(tmp, name + ".json")
            with open(path, "w") as fh:
                json.dump(cli_input(V, F, b), fh)
            ours, our_secs, _ = run_ours(path)
            diff = float(np.max(np.abs(ours - Wn)))
            conv = "ok" if kkt <= KKT_EPS else "NOT CONV"
            print(f"{name:<12} {len(V):>6} {nh:>7} {diff:>10.2e} {our_secs:>8.3f} {igl_secs:>9.3f} "
                  f"{our_secs / igl_secs:>6.2f} {kkt:>8.1e} {conv}")
            sys.stdout.flush()
            ok &= diff <= 0.01 and kkt <= KKT_EPS
            if fixtures and is_fixture:
                write_fixture(name, V, F, b, Wn)
    print("PASS" if ok else "FAIL", "(target: max|diff| <= 0.01 on every mesh, libigl converged)")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
