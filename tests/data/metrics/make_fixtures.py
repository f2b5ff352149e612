#!/usr/bin/env python3
"""Writes the glTF clip of this folder that the motion report's tests play on the built-in
humanoid: slide.gltf, a node tree of one node "Hips" whose translation goes in a straight line
from (0, 0.95, 0) at 0 s to (0, 0.95, 1.5) at 2 s (LINEAR), its rotation held at identity: a
root gliding at 0.75 m/s along +Z. Played on the hips with root motion while a pose task holds
the legs, every foot joint slides 1.5 m.

Run from anywhere: python3 make_fixtures.py."""
import base64
import json
import os
import struct

HERE = os.path.dirname(os.path.abspath(__file__))


def main():
    times = [0.0, 2.0]
    translations = [0.0, 0.95, 0.0, 0.0, 0.95, 1.5]
    rotations = [0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0]
    data = struct.pack('<2f', *times) + struct.pack('<6f', *translations) + \
        struct.pack('<8f', *rotations)
    views = [{'buffer': 0, 'byteOffset': 0, 'byteLength': 8},
             {'buffer': 0, 'byteOffset': 8, 'byteLength': 24},
             {'buffer': 0, 'byteOffset': 32, 'byteLength': 32}]
    accessors = [{'bufferView': 0, 'componentType': 5126, 'count': 2, 'type': 'SCALAR',
                  'min': [0.0], 'max': [2.0]},
                 {'bufferView': 1, 'componentType': 5126, 'count': 2, 'type': 'VEC3'},
                 {'bufferView': 2, 'componentType': 5126, 'count': 2, 'type': 'VEC4'}]
    doc = {
        'asset': {'version': '2.0', 'generator': 'LIVE tests/data/metrics/make_fixtures.py'},
        'scene': 0,
        'scenes': [{'nodes': [0]}],
        'nodes': [{'name': 'Hips', 'translation': [0.0, 0.95, 0.0]}],
        'animations': [{'name': 'slide',
                        'samplers': [{'input': 0, 'output': 1, 'interpolation': 'LINEAR'},
                                     {'input': 0, 'output': 2, 'interpolation': 'LINEAR'}],
                        'channels': [{'sampler': 0, 'target': {'node': 0, 'path': 'translation'}},
                                     {'sampler': 1, 'target': {'node': 0, 'path': 'rotation'}}]}],
        'buffers': [{'byteLength': len(data),
                     'uri': 'data:application/octet-stream;base64,' +
                            base64.b64encode(data).decode()}],
        'bufferViews': views,
        'accessors': accessors,
    }
    with open(os.path.join(HERE, 'slide.gltf'), 'w') as out:
        json.dump(doc, out, indent=1)
        out.write('\n')


if __name__ == '__main__':
    main()
