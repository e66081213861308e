#!/usr/bin/env python3
# Triangle shape statistics of meshes (OBJ, ASCII or binary PLY), for comparing designs whose
# point-folding gains differ (docs/pointfold.md, "Gains below Table 7.1"): spread of the interior
# angles, minimum angles, edge-length spread, distinct shapes (sorted angle triples within 2
# degrees, max-norm) and the normal angle between edge neighbours.
# Usage: bench/pointfold_shape_stats.py MESH...
import math, sys
def load(p):
    V, F = [], []
    if p.endswith('.obj'):
        for l in open(p):
            t = l.split()
            if not t: continue
            if t[0] == 'v': V.append(tuple(map(float, t[1:4])))
            elif t[0] == 'f': F.append(tuple(int(x.split('/')[0]) - 1 for x in t[1:]))
    else:
        import struct
        data = open(p, 'rb').read(); h = data.index(b'end_header') ; hdr = data[:h].decode().split('\n')
        body = data[data.index(b'\n', h) + 1:]
        fmt = 'ascii'; elems = []
        for l in hdr:
            t = l.split()
            if not t: continue
            if t[0] == 'format': fmt = t[1]
            if t[0] == 'element': elems.append((t[1], int(t[2]), []))
            if t[0] == 'property': elems[-1][2].append(t[1:])
        sizes = {'float': 'f', 'double': 'd', 'uchar': 'B', 'char': 'b', 'int': 'i', 'uint': 'I', 'short': 'h', 'ushort': 'H'}
        if fmt == 'ascii':
            toks = body.decode().split(); pos = 0
            for name, n, props in elems:
                for _ in range(n):
                    if name == 'vertex':
                        row = toks[pos:pos + len(props)]; pos += len(props); V.append(tuple(map(float, row[:3])))
                    else:
                        k = int(toks[pos]); F.append(tuple(map(int, toks[pos + 1:pos + 1 + k]))); pos += 1 + k
        else:
            pos = 0
            for name, n, props in elems:
                for _ in range(n):
                    if name == 'vertex':
                        vals = []
                        for pr in props:
                            c = sizes[pr[0]]; vals.append(struct.unpack_from('<' + c, body, pos)[0]); pos += struct.calcsize(c)
                        V.append(tuple(vals[:3]))
                    else:
                        pr = props[0]; cc = sizes[pr[1]]; ci = sizes[pr[2]]
                        k = struct.unpack_from('<' + cc, body, pos)[0]; pos += struct.calcsize(cc)
                        F.append(struct.unpack_from('<' + ci * k, body, pos)); pos += struct.calcsize(ci) * k
    return V, F
sub = lambda a, b: (a[0]-b[0], a[1]-b[1], a[2]-b[2])
dot = lambda a, b: a[0]*b[0]+a[1]*b[1]+a[2]*b[2]
cross = lambda a, b: (a[1]*b[2]-a[2]*b[1], a[2]*b[0]-a[0]*b[2], a[0]*b[1]-a[1]*b[0])
norm = lambda a: math.sqrt(dot(a, a))
def stats(xs):
    m = sum(xs)/len(xs); return m, math.sqrt(sum((x-m)**2 for x in xs)/len(xs))
def main(p):
    V, F = load(p)
    angs, mins, edges, tri = [], [], [], []
    normals = []
    for f in F:
        a, b, c = (V[i] for i in f)
        e = [norm(sub(b, c)), norm(sub(c, a)), norm(sub(a, b))]
        edges += e
        A = []
        for (p0, p1, p2) in ((a, b, c), (b, c, a), (c, a, b)):
            u, v = sub(p1, p0), sub(p2, p0)
            A.append(math.degrees(math.acos(max(-1, min(1, dot(u, v)/(norm(u)*norm(v)))))))
        angs += A; mins.append(min(A)); tri.append(tuple(sorted(A)))
        n = cross(sub(b, a), sub(c, a)); normals.append(tuple(x/norm(n) for x in n))
    # distinct shapes: greedy clusters of sorted angle triples within 2 degrees (max-norm)
    reps = []
    for t in sorted(tri):
        if not any(max(abs(t[k]-r[k]) for k in range(3)) <= 2.0 for r in reps[-400:]): reps.append(t)
    # dihedral (normal) angles between edge neighbours
    edge_faces = {}
    for i, f in enumerate(F):
        for k in range(3):
            e = tuple(sorted((f[k], f[(k+1) % 3]))); edge_faces.setdefault(e, []).append(i)
    dih = [math.degrees(math.acos(max(-1, min(1, dot(normals[x[0]], normals[x[1]]))))) for x in edge_faces.values() if len(x) == 2]
    me, se = stats(edges); ma, sa = stats(angs); mm, sm = stats(mins); md, sd = stats(dih)
    small = sum(1 for m in mins if m < 30) / len(mins)
    print(f"{p.split('/')[-1]:24s} faces {len(F):5d} | angle sd {sa:5.1f} deg | min angle mean {mm:5.1f} sd {sm:4.1f}, <30deg {100*small:5.1f}% | edge CV {se/me:5.3f} (max/min {max(edges)/min(edges):5.2f}) | shapes@2deg {len(reps):4d} ({len(reps)/len(F):.2f}/face) | dihedral mean {md:5.1f} sd {sd:5.1f}")
for p in sys.argv[1:]: main(p)
