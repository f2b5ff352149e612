#!/usr/bin/env python3
"""Reads the glTF fixtures with nothing but the glTF 2.0 specification (JSON, buffers, node
matrices, LINEAR/STEP/CUBICSPLINE sampling) and prints the expected values that
test_gltf_import.cpp holds. Independent of LIVE's reader: run it and compare by eye.

  python3 tests/io/gltf_import/expected_values.py"""
import base64, json, math, os, struct

DATA = os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', '..', 'data')


def load(path):
    data = open(path, 'rb').read()
    if data[:4] == b'glTF':
        n = struct.unpack('<I', data[12:16])[0]
        doc = json.loads(data[20:20 + n])
        rest = data[20 + n:]
        bins = [rest[8:8 + struct.unpack('<I', rest[:4])[0]]] if rest else []
        buffers = [bins[0] if 'uri' not in b else None for b in doc.get('buffers', [])]
    else:
        doc = json.loads(data)
        buffers = []
        for b in doc.get('buffers', []):
            u = b['uri']
            buffers.append(base64.b64decode(u.split(',', 1)[1]) if u.startswith('data:') else
                           open(os.path.join(os.path.dirname(path), u), 'rb').read())
    return doc, buffers


def accessor(doc, buffers, i):
    a = doc['accessors'][i]
    v = doc['bufferViews'][a['bufferView']]
    width = {'SCALAR': 1, 'VEC2': 2, 'VEC3': 3, 'VEC4': 4, 'MAT4': 16}[a['type']]
    fmt, size = {5126: ('f', 4), 5121: ('B', 1), 5123: ('H', 2), 5125: ('I', 4)}[a['componentType']]
    stride = v.get('byteStride', size * width)
    base = v.get('byteOffset', 0) + a.get('byteOffset', 0)
    buf = buffers[v['buffer']]
    out = []
    for e in range(a['count']):
        vals = struct.unpack_from('<%d%s' % (width, fmt), buf, base + e * stride)
        out.append(list(vals) if width > 1 else vals[0])
    return out


# --- small linear algebra: column-major 4x4 as lists of 16, quaternions (x, y, z, w)
def matmul(a, b):
    return [sum(a[k * 4 + r] * b[c * 4 + k] for k in range(4)) for c in range(4) for r in range(4)]


def trs(t, q, s):
    x, y, z, w = q
    r = [1 - 2 * (y * y + z * z), 2 * (x * y + z * w), 2 * (x * z - y * w),
         2 * (x * y - z * w), 1 - 2 * (x * x + z * z), 2 * (y * z + x * w),
         2 * (x * z + y * w), 2 * (y * z - x * w), 1 - 2 * (x * x + y * y)]
    return [r[0] * s[0], r[1] * s[0], r[2] * s[0], 0, r[3] * s[1], r[4] * s[1], r[5] * s[1], 0,
            r[6] * s[2], r[7] * s[2], r[8] * s[2], 0, t[0], t[1], t[2], 1]


def local(node, pose=None):
    pose = pose or {}
    if 'matrix' in node and not pose:
        return node['matrix']
    t = pose.get('translation', node.get('translation', [0, 0, 0]))
    q = pose.get('rotation', node.get('rotation', [0, 0, 0, 1]))
    s = pose.get('scale', node.get('scale', [1, 1, 1]))
    return trs(t, q, s)


def world(doc, poses=None):
    poses = poses or {}
    parent = {}
    for i, n in enumerate(doc['nodes']):
        for c in n.get('children', []):
            parent[c] = i
    out = {}
    def w(i):
        if i not in out:
            m = local(doc['nodes'][i], poses.get(i))
            out[i] = matmul(w(parent[i]), m) if i in parent else m
        return out[i]
    for i in range(len(doc['nodes'])):
        w(i)
    return out


def inverse_translation(m):
    # inverse of [R t; 0 1] with R possibly scaled: solve R x = -t by Cramer's rule.
    a = [[m[c * 4 + r] for c in range(3)] for r in range(3)]
    t = [m[12], m[13], m[14]]
    det = lambda x: (x[0][0] * (x[1][1] * x[2][2] - x[1][2] * x[2][1]) - x[0][1] * (x[1][0] * x[2][2] - x[1][2] * x[2][0]) + x[0][2] * (x[1][0] * x[2][1] - x[1][1] * x[2][0]))
    d = det(a)
    out = []
    for k in range(3):
        b = [row[:] for row in a]
        for r in range(3):
            b[r][k] = -t[r]
        out.append(det(b) / d)
    return out


def slerp(a, b, s):
    d = sum(x * y for x, y in zip(a, b))
    if d < 0:
        b, d = [-x for x in b], -d
    if d > 0.9995:
        r = [x + (y - x) * s for x, y in zip(a, b)]
    else:
        th = math.acos(d)
        r = [(math.sin((1 - s) * th) * x + math.sin(s * th) * y) / math.sin(th) for x, y in zip(a, b)]
    n = math.sqrt(sum(x * x for x in r))
    return [x / n for x in r]


def sample(times, values, interpolation, path, t):
    if interpolation == 'CUBICSPLINE':
        vals = values[1::3]
    else:
        vals = values
    if t <= times[0]:
        return vals[0]
    if t >= times[-1]:
        return vals[-1]
    i = max(k for k in range(len(times)) if times[k] <= t)
    s = (t - times[i]) / (times[i + 1] - times[i])
    if interpolation == 'STEP':
        return vals[i]
    if interpolation == 'CUBICSPLINE':
        dt = times[i + 1] - times[i]
        v0, b0 = values[3 * i + 1], values[3 * i + 2]
        a1, v1 = values[3 * (i + 1)], values[3 * (i + 1) + 1]
        s2, s3 = s * s, s * s * s
        r = [(2 * s3 - 3 * s2 + 1) * p + (s3 - 2 * s2 + s) * dt * m + (-2 * s3 + 3 * s2) * q + (s3 - s2) * dt * n
             for p, m, q, n in zip(v0, b0, v1, a1)]
        if path == 'rotation':
            l = math.sqrt(sum(x * x for x in r))
            r = [x / l for x in r]
        return r
    if path == 'rotation':
        # Some files' keys are a little off unit length (SimpleSkin's 0.383, 0.924 by 2.5e-4);
        # the specification takes them as unit rotations, so they are normalised first.
        unit = lambda q: [x / math.sqrt(sum(y * y for y in q)) for x in q]
        return slerp(unit(vals[i]), unit(vals[i + 1]), s)
    return [x + (y - x) * s for x, y in zip(vals[i], vals[i + 1])]


def pose_at(doc, buffers, anim, t):
    poses = {}
    for ch in anim['channels']:
        smp = anim['samplers'][ch['sampler']]
        times = accessor(doc, buffers, smp['input'])
        values = accessor(doc, buffers, smp['output'])
        path = ch['target']['path']
        poses.setdefault(ch['target']['node'], {})[path] = sample(
            times, values, smp.get('interpolation', 'LINEAR'), path, t)
    return poses


def rate(times):
    if len(times) < 2:
        return 0
    spacing = (times[-1] - times[0]) / (len(times) - 1)
    if any(abs((b - a) - spacing) > 0.01 * spacing + 1e-6 for a, b in zip(times, times[1:])):
        return 0
    return round(1000 / spacing) / 1000


def name(doc, i):
    return doc['nodes'][i].get('name') or 'node_%d' % i


def fmt(v):
    return '{' + ', '.join('%.9gf' % x for x in v) + '}'


def report(path, times_at, joints):
    doc, buffers = load(os.path.join(DATA, path))
    print('==', path)
    for a, anim in enumerate(doc.get('animations', [])):
        keys, longest, start, end = 0, [], 1e9, 0
        for smp in anim['samplers']:
            times = accessor(doc, buffers, smp['input'])
            keys += len(times)
            start, end = min(start, times[0]), max(end, times[-1])
            if len(times) > len(longest):
                longest = times
        print('  clip %r tracks %d keys %d start %.9g end %.9g rate %g' % (
            anim.get('name', 'animation_%d' % a), len(anim['channels']), keys, start, end, rate(longest)))
    rest = world(doc)
    skin = doc.get('skins', [None])[0]
    ibms = accessor(doc, buffers, skin['inverseBindMatrices']) if skin and 'inverseBindMatrices' in skin else None
    for j in joints:
        line = '  rest %s world %s' % (name(doc, j), fmt(rest[j][12:15]))
        if ibms:
            line += ' inverse(IBM) %s' % fmt(inverse_translation(ibms[skin['joints'].index(j)]))
        print(line)
    for anim_index, t in times_at:
        posed = world(doc, pose_at(doc, buffers, doc['animations'][anim_index], t))
        for j in joints:
            print('  anim %d t %g %s world %s' % (anim_index, t, name(doc, j), fmt(posed[j][12:15])))
    return doc, buffers


report('gltf/RiggedSimple.glb', [(0, 1.02)], [3, 4])
report('gltf/RiggedFigure.glb', [(0, 0.6)], [2, 12, 15, 6])
report('gltf/CesiumMan.glb', [(0, 0.77)], [2, 12, 15, 6])
report('gltf/Fox.glb', [(0, 1.1), (1, 0.3), (2, 0.53)], [2, 4, 8, 21])
report('gltf/SimpleSkin.gltf', [(0, 2.2)], [1, 2])
report('gltf/BoxAnimated.glb', [(0, 2.0)], [0, 2, 3])
report('gltf-made/interpolation.gltf', [(0, 0.3), (0, 1.1), (1, 0.6)], [0, 1])
report('gltf-made/folded.gltf', [(0, 0.25)], [1, 2])

# Sampled values of single tracks between keys, as the file's own keys give them.
for path, anim, channel, t in [('gltf/CesiumMan.glb', 0, 10, 0.77), ('gltf/Fox.glb', 2, 5, 0.53),
                               ('gltf/RiggedSimple.glb', 0, 1, 1.02), ('gltf/SimpleSkin.gltf', 0, 0, 2.2),
                               ('gltf-made/interpolation.gltf', 0, 0, 0.3),
                               ('gltf-made/interpolation.gltf', 0, 0, 1.1),
                               ('gltf-made/interpolation.gltf', 0, 1, 0.8),
                               ('gltf-made/interpolation.gltf', 1, 0, 0.6),
                               ('gltf-made/interpolation.gltf', 1, 1, 0.9)]:
    doc, buffers = load(os.path.join(DATA, path))
    ch = doc['animations'][anim]['channels'][channel]
    smp = doc['animations'][anim]['samplers'][ch['sampler']]
    times = accessor(doc, buffers, smp['input'])
    values = accessor(doc, buffers, smp['output'])
    i = max(k for k in range(len(times)) if times[k] <= t)
    print('%s anim %d channel %d (%s of %s) t %g between keys %d (%.9g) and %d: %s' % (
        path, anim, channel, ch['target']['path'], name(doc, ch['target']['node']), t, i, times[i], i + 1,
        fmt(sample(times, values, smp.get('interpolation', 'LINEAR'), ch['target']['path'], t))))
