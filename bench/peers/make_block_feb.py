#!/usr/bin/env python3
"""Writes the peer benchmark block as a FEBio 4.0 file that FEBio and cosim both run.

Uniaxial tension of a nearly incompressible block: [0,10]^3 mm, n x n x n cubes each
cut into 6 tetrahedra (Kuhn), tet4 or tet10 (FEBio/VTK node order), FEBio
Mooney-Rivlin c1 = 0.5, c2 = 0, k = 1000 MPa (the uncoupled neo-Hookean mu = 1,
U = k/2 ln(J)^2), symmetry planes x = 0, y = 0, z = 0, u_z = 2 mm on z = 10 (stretch
1.2) in 10 steps. Logfile: the displacement of the corner (10, 10, 10) and the
reaction Rz of every node on z = 10 (their sum is the closed-form force, about
50.53 N for the nearly incompressible limit 50.56 N).

Usage: make_block_feb.py N tet4|tet10 OUT.feb
  N = 19 (tet4, 24k eq), 29 (tet4, 79k eq); N = 10 (tet10, 28k eq), 15 (tet10, 89k eq)
"""
import itertools, sys

n, etype, out_path = int(sys.argv[1]), sys.argv[2], sys.argv[3]
assert etype in ('tet4', 'tet10')
L = 10.0
h = L / n
nodes, index = [], {}

def node(p):
    key = tuple(round(c * 1e6) for c in p)
    if key not in index:
        index[key] = len(nodes) + 1
        nodes.append(p)
    return index[key]

def vol(a, b, c, d):
    u = [b[i] - a[i] for i in range(3)]
    v = [c[i] - a[i] for i in range(3)]
    w = [d[i] - a[i] for i in range(3)]
    return (u[0] * (v[1] * w[2] - v[2] * w[1]) - u[1] * (v[0] * w[2] - v[2] * w[0]) +
            u[2] * (v[0] * w[1] - v[1] * w[0]))

elems = []
for i, j, k in itertools.product(range(n), repeat=3):
    o = (i * h, j * h, k * h)
    for perm in itertools.permutations(range(3)):
        p0 = list(o)
        p1 = list(p0); p1[perm[0]] += h
        p2 = list(p1); p2[perm[1]] += h
        p3 = [o[0] + h, o[1] + h, o[2] + h]
        c = [p0, p1, p2, p3]
        if vol(*c) < 0:
            c[1], c[2] = c[2], c[1]
        pts = list(c)
        if etype == 'tet10':
            mid = lambda a, b: [(c[a][q] + c[b][q]) / 2 for q in range(3)]
            pts += [mid(0, 1), mid(1, 2), mid(2, 0), mid(0, 3), mid(1, 3), mid(2, 3)]
        elems.append([node(p) for p in pts])

def face(axis, value):
    return [str(i + 1) for i, p in enumerate(nodes) if abs(p[axis] - value) < 1e-9]

corner = index[tuple(round(c * 1e6) for c in (L, L, L))]
o = ['<?xml version="1.0" encoding="ISO-8859-1"?>',
     '<!-- Peer benchmark block (bench/peers/make_block_feb.py %d %s): %d nodes, %d %s elements -->'
     % (n, etype, len(nodes), len(elems), etype),
     '<febio_spec version="4.0">', '  <Module type="solid"/>', '  <Control>',
     '    <analysis>STATIC</analysis>', '    <time_steps>10</time_steps>', '    <step_size>0.1</step_size>',
     # FEBio 4.11 refuses a Control without its solver ("needs to have property solver");
     # the solid solver with its defaults (BFGS, dtol 1e-3, etol 1e-2, rtol 0).
     '    <solver type="solid"/>',
     '  </Control>', '  <Material>',
     '    <material id="1" name="rubber" type="Mooney-Rivlin">',
     '      <density>1e-9</density>', '      <c1>0.5</c1>', '      <c2>0</c2>', '      <k>1000</k>',
     '    </material>', '  </Material>', '  <Mesh>', '    <Nodes name="block">']
for i, p in enumerate(nodes):
    o.append('      <node id="%d">%.12g,%.12g,%.12g</node>' % (i + 1, p[0], p[1], p[2]))
o.append('    </Nodes>')
o.append('    <Elements type="%s" name="solid">' % etype)
for e, el in enumerate(elems):
    o.append('      <elem id="%d">%s</elem>' % (e + 1, ','.join(map(str, el))))
o.append('    </Elements>')
for name, axis, value in [('xmin', 0, 0), ('ymin', 1, 0), ('zmin', 2, 0), ('zmax', 2, L)]:
    o.append('    <NodeSet name="%s">%s</NodeSet>' % (name, ','.join(face(axis, value))))
o += ['  </Mesh>', '  <MeshDomains>', '    <SolidDomain name="solid" mat="rubber"/>', '  </MeshDomains>',
      '  <Boundary>']
for name, dof in [('xmin', 'x'), ('ymin', 'y'), ('zmin', 'z')]:
    flags = ''.join('<%s_dof>%d</%s_dof>' % (d, d == dof, d) for d in 'xyz')
    o.append('    <bc name="sym_%s" node_set="%s" type="zero displacement">%s</bc>' % (name, name, flags))
o += ['    <bc name="pull" node_set="zmax" type="prescribed displacement">', '      <dof>z</dof>',
      '      <value lc="1">2</value>', '      <relative>0</relative>', '    </bc>', '  </Boundary>',
      '  <LoadData>', '    <load_controller id="1" name="ramp" type="loadcurve">',
      '      <interpolate>LINEAR</interpolate>', '      <extend>CONSTANT</extend>', '      <points>',
      '        <pt>0,0</pt>', '        <pt>1,1</pt>', '      </points>', '    </load_controller>',
      '  </LoadData>', '  <Output>', '    <logfile>',
      '      <node_data data="ux;uy;uz" delim="," file="corner.txt">%d</node_data>' % corner,
      '      <node_data data="Rz" delim="," file="reaction_z.txt">%s</node_data>' % ','.join(face(2, L)),
      '    </logfile>', '  </Output>', '</febio_spec>']
with open(out_path, 'w') as f:
    f.write('\n'.join(o) + '\n')
ndof = 3 * len(nodes)
print('%s: %d nodes (%d dofs), %d %s elements' % (out_path, len(nodes), ndof, len(elems), etype))
