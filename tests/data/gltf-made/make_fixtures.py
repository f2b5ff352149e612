#!/usr/bin/env python3
"""Writes the small glTF fixtures of this folder (each JSON with one data-URI buffer).

Run from anywhere: python3 make_fixtures.py. The numbers written here are the ones the tests
in tests/io/gltf_import/ check against."""
import base64
import json
import math
import os
import struct

HERE = os.path.dirname(os.path.abspath(__file__))


class Builder:
    def __init__(self):
        self.data = bytearray()
        self.views = []
        self.accessors = []

    def add(self, floats=None, fmt='f', values=None, type_='SCALAR', component=5126,
            normalized=False, count=None):
        values = floats if floats is not None else values
        while len(self.data) % 4:
            self.data.append(0)
        offset = len(self.data)
        self.data += struct.pack('<%d%s' % (len(values), fmt), *values)
        self.views.append({'buffer': 0, 'byteOffset': offset, 'byteLength': len(self.data) - offset})
        width = {'SCALAR': 1, 'VEC3': 3, 'VEC4': 4, 'MAT4': 16}[type_]
        accessor = {'bufferView': len(self.views) - 1, 'componentType': component,
                    'count': count if count is not None else len(values) // width, 'type': type_}
        if normalized:
            accessor['normalized'] = True
        self.accessors.append(accessor)
        return len(self.accessors) - 1

    def gltf(self, **parts):
        while len(self.data) % 4:
            self.data.append(0)
        doc = {'asset': {'version': '2.0', 'generator': 'LIVE tests/data/gltf-made/make_fixtures.py'}}
        doc.update(parts)
        if self.data:
            doc['buffers'] = [{'byteLength': len(self.data), 'uri': 'data:application/octet-stream;base64,' +
                               base64.b64encode(bytes(self.data)).decode()}]
            doc['bufferViews'] = self.views
            doc['accessors'] = self.accessors
        return doc


def write(name, doc):
    with open(os.path.join(HERE, name), 'w') as out:
        json.dump(doc, out, indent=1)
        out.write('\n')


def quat_axis_angle(axis, degrees):
    half = math.radians(degrees) / 2
    s = math.sin(half)
    return [axis[0] * s, axis[1] * s, axis[2] * s, math.cos(half)]


# interpolation.gltf: a two-joint skin (hip -> arm), one CUBICSPLINE clip and one STEP clip.
b = Builder()
cubic_times = b.add([0.0, 0.5, 1.5])
# Rotation about Z: values 0, 90, 180 degrees; tangents made up (not unit, as tangents are).
cubic_rotation = b.add([
    0, 0, 0, 0, *quat_axis_angle((0, 0, 1), 0), 0, 0, 0.5, 0,
    0, 0, 0.25, 0, *quat_axis_angle((0, 0, 1), 90), 0, 0, 0.75, 0,
    0, 0, 1.0, 0, *quat_axis_angle((0, 0, 1), 180), 0, 0, 0, 0], type_='VEC4')
cubic_translation = b.add([
    0, 0, 0, 0, 1, 0, 2, 0, 0,
    1, 0, 0, 1, 1, 0, 0, 2, 0,
    0, 0, 3, 2, 2, 2, 0, 0, 0], type_='VEC3')
step_times = b.add([0.25, 0.5, 1.0])
step_rotation = b.add([*quat_axis_angle((1, 0, 0), 30), *quat_axis_angle((1, 0, 0), 60),
                       *quat_axis_angle((1, 0, 0), 90)], type_='VEC4')
step_translation = b.add([0, 1, 0, 0, 2, 0, 0, 3, 0], type_='VEC3')
write('interpolation.gltf', b.gltf(
    scene=0, scenes=[{'nodes': [0]}],
    nodes=[{'name': 'hip', 'children': [1], 'translation': [0, 1, 0]},
           {'name': 'arm', 'translation': [0, 0.5, 0]}],
    skins=[{'joints': [0, 1]}],
    animations=[
        {'name': 'cubic', 'samplers': [
            {'input': cubic_times, 'output': cubic_rotation, 'interpolation': 'CUBICSPLINE'},
            {'input': cubic_times, 'output': cubic_translation, 'interpolation': 'CUBICSPLINE'}],
         'channels': [{'sampler': 0, 'target': {'node': 1, 'path': 'rotation'}},
                      {'sampler': 1, 'target': {'node': 0, 'path': 'translation'}}]},
        {'name': 'step', 'samplers': [
            {'input': step_times, 'output': step_rotation, 'interpolation': 'STEP'},
            {'input': step_times, 'output': step_translation, 'interpolation': 'STEP'}],
         'channels': [{'sampler': 0, 'target': {'node': 1, 'path': 'rotation'}},
                      {'sampler': 1, 'target': {'node': 0, 'path': 'translation'}}]}]))

# folded.gltf: the skeleton's root under a node with translation, rotation and uniform scale 2;
# a one-triangle skinned mesh with normalized UNSIGNED_BYTE weights and no indices.
b = Builder()
positions = b.add([0, 0, 0, 1, 0, 0, 0, 1, 0], type_='VEC3')
joints = b.add(fmt='B', values=[1, 0, 0, 0, 0, 1, 0, 0, 1, 0, 0, 0], type_='VEC4', component=5121)
weights = b.add(fmt='B', values=[255, 0, 0, 0, 51, 204, 0, 0, 100, 100, 0, 0], type_='VEC4',
                component=5121, normalized=True)
# Inverse bind matrices: identity and a translation, column-major (not the rest pose on purpose).
ibm = b.add([1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1,
             1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, -1, 0, 1], type_='MAT4')
times = b.add([0.0, 1.0])
hip_translation = b.add([0, 1, 0, 0, 3, 0], type_='VEC3')
knee_translation = b.add([0, 0.5, 0, 0, 1.5, 0], type_='VEC3')
hip_rotation = b.add([*quat_axis_angle((0, 1, 0), 0), *quat_axis_angle((0, 1, 0), 90)], type_='VEC4')
write('folded.gltf', b.gltf(
    scene=0, scenes=[{'nodes': [0, 3]}],
    nodes=[{'name': 'world', 'children': [1], 'translation': [1, 2, 3],
            'rotation': quat_axis_angle((1, 0, 0), 90), 'scale': [2, 2, 2]},
           {'name': 'hip', 'children': [2], 'translation': [0, 1, 0]},
           {'name': 'knee', 'translation': [0, 0.5, 0]},
           {'name': 'body', 'mesh': 0, 'skin': 0}],
    meshes=[{'name': 'tri', 'primitives': [{'attributes': {
        'POSITION': positions, 'JOINTS_0': joints, 'WEIGHTS_0': weights}, 'material': 0}]}],
    materials=[{'pbrMetallicRoughness': {'baseColorFactor': [0.25, 0.5, 0.75, 1.0]}}],
    skins=[{'joints': [2, 1], 'skeleton': 1, 'inverseBindMatrices': ibm}],
    animations=[{'samplers': [{'input': times, 'output': hip_translation},
                              {'input': times, 'output': knee_translation},
                              {'input': times, 'output': hip_rotation}],
                 'channels': [{'sampler': 0, 'target': {'node': 1, 'path': 'translation'}},
                              {'sampler': 1, 'target': {'node': 2, 'path': 'translation'}},
                              {'sampler': 2, 'target': {'node': 1, 'path': 'rotation'}}]}]))

# two_root_joints.gltf: joints 0 and 1 have no parent and no skin.skeleton: an added root.
write('two_root_joints.gltf', Builder().gltf(
    nodes=[{'name': 'left', 'translation': [-1, 0, 0]}, {'name': 'right', 'translation': [1, 0, 0],
                                                          'children': [2]},
           {'name': 'left', 'translation': [0, 2, 0]}],
    scenes=[{'nodes': [0, 1]}], skins=[{'joints': [0, 1, 2]}]))


def one_sampler(times, output, output_type='VEC3', path='translation', interpolation='LINEAR',
                nodes=None, input_type='SCALAR', **extra):
    b = Builder()
    i = b.add(times, type_=input_type)
    o = b.add(output, type_=output_type)
    return b.gltf(nodes=nodes or [{'name': 'a'}], scenes=[{'nodes': [0]}],
                  animations=[{'samplers': [{'input': i, 'output': o, 'interpolation': interpolation}],
                               'channels': [{'sampler': 0, 'target': {'node': 0, 'path': path}}]}],
                  **extra)


write('times_not_increasing.gltf', one_sampler([0, 1, 1], [0] * 9))
write('times_negative.gltf', one_sampler([-0.5, 1], [0] * 6))
write('times_nan.gltf', one_sampler([0, float('nan')], [0] * 6))
write('cubic_output_count.gltf', one_sampler([0, 1], [0] * 6, interpolation='CUBICSPLINE'))
write('input_not_scalar.gltf', one_sampler([0, 1, 2], [0] * 3, input_type='VEC3'))
write('rotation_zero.gltf', one_sampler([0, 1], [0, 0, 0, 1, 0, 0, 0, 0], 'VEC4', 'rotation'))
write('rotation_not_unit.gltf', one_sampler([0, 1], [0, 0, 0, 2, 0, 0, 0.5, 0], 'VEC4', 'rotation'))
write('rotation_vec3.gltf', one_sampler([0, 1], [0] * 6, 'VEC3', 'rotation'))
doc = one_sampler([0, 1], [0] * 6)
doc['animations'][0]['channels'][0]['target']['path'] = 'unknown'
write('unknown_channel_path.gltf', doc)
doc = one_sampler([0, 1], [0] * 6)
doc['accessors'][1]['count'] = 3  # 36 bytes from a 24-byte view
doc['animations'][0]['samplers'][0]['input'] = 0
write('accessor_beyond_view.gltf', doc)
doc = one_sampler([0, 1], [0] * 6)
doc['bufferViews'][1]['byteLength'] = 1000
write('view_beyond_buffer.gltf', doc)

write('node_loop.gltf', Builder().gltf(
    nodes=[{'name': 'a', 'children': [1]}, {'name': 'b', 'children': [2]},
           {'name': 'c', 'children': [0]}]))
write('two_parents.gltf', Builder().gltf(
    nodes=[{'children': [2]}, {'children': [2]}, {}]))
write('joint_not_under_skeleton.gltf', Builder().gltf(
    nodes=[{'name': 'hip', 'children': [1]}, {'name': 'knee'}, {'name': 'elsewhere'}],
    skins=[{'joints': [0, 1, 2], 'skeleton': 0}]))
write('uri_outside.gltf', {'asset': {'version': '2.0'},
                           'buffers': [{'uri': '../bad-gltf/simpleTriangle.bin', 'byteLength': 44}]})
