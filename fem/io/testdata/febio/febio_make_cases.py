#!/usr/bin/env python3
"""Writes the FEBio 4.0 cross-check cases of fem/io/febio_crosscheck_test.cc (see NOTICE.md there).

A block [0,2]x[0,1]x[0,1] of Kuhn tet4 (n = 2 cubes per unit, 96 elements, 45 nodes), symmetry
planes xmin / ymin / zmin, and per case a material and loads (a pull on xmax, a force on the
corner (2,1,1), a dead traction); the logfile records every node's ux;uy;uz and every fifth
element's sx;sy;sz;sxy;syz;sxz at every step. FEBio's tolerances are tightened (dtol 1e-10,
full Newton) so its answer is converged well below the 1e-6 the test compares at.
Usage: febio_make_cases.py (writes <case>.feb into the current folder)."""
import itertools
n = 2
nodes, index, elems = [], {}, []
def node(p):
    key = tuple(round(c * 1e9) for c in p)
    if key not in index:
        index[key] = len(nodes) + 1; nodes.append(p)
    return index[key]
def vol(a, b, c, d):
    u = [b[i]-a[i] for i in range(3)]; v = [c[i]-a[i] for i in range(3)]; w = [d[i]-a[i] for i in range(3)]
    return u[0]*(v[1]*w[2]-v[2]*w[1]) - u[1]*(v[0]*w[2]-v[2]*w[0]) + u[2]*(v[0]*w[1]-v[1]*w[0])
h = 1.0 / n
for i, j, k in itertools.product(range(2 * n), range(n), range(n)):
    o = (i*h, j*h, k*h)
    for perm in itertools.permutations(range(3)):
        p0 = list(o); p1 = list(p0); p1[perm[0]] += h; p2 = list(p1); p2[perm[1]] += h
        p3 = [o[0]+h, o[1]+h, o[2]+h]; c = [p0, p1, p2, p3]
        if vol(*c) < 0: c[1], c[2] = c[2], c[1]
        elems.append([node(p) for p in c])
def face(axis, value): return [i + 1 for i, p in enumerate(nodes) if abs(p[axis] - value) < 1e-9]
def surface(axis, value):  # boundary tri3 facets on the plane, outward (+axis) normal
    out = []
    for el in elems:
        for f in ([0,1,2],[0,1,3],[0,2,3],[1,2,3]):
            ids = [el[q] for q in f]
            if all(abs(nodes[i-1][axis] - value) < 1e-9 for i in ids):
                other = [q for q in range(4) if q not in f][0]
                a, b, c = [nodes[i-1] for i in ids]
                nrm = [(b[1]-a[1])*(c[2]-a[2])-(b[2]-a[2])*(c[1]-a[1]), (b[2]-a[2])*(c[0]-a[0])-(b[0]-a[0])*(c[2]-a[2]),
                       (b[0]-a[0])*(c[1]-a[1])-(b[1]-a[1])*(c[0]-a[0])]
                if nrm[axis] < 0: ids = [ids[0], ids[2], ids[1]]
                out.append(ids)
    return out

def write(name, material, boundary, loads, curves, steps=10, dt=0.1):
    o = ['<?xml version="1.0" encoding="ISO-8859-1"?>', '<febio_spec version="4.0">', '  <Module type="solid"/>',
         '  <Control>', '    <analysis>STATIC</analysis>', '    <time_steps>%d</time_steps>' % steps,
         '    <step_size>%g</step_size>' % dt,
         '    <solver type="solid"><max_refs>25</max_refs><dtol>1e-10</dtol><etol>1e-12</etol><rtol>1e-12</rtol>'
         '<lstol>0.9</lstol><qn_method type="BFGS"><max_ups>0</max_ups></qn_method></solver>',
         '  </Control>', '  <Material>', material, '  </Material>', '  <Mesh>', '    <Nodes name="all">']
    for i, p in enumerate(nodes): o.append('      <node id="%d">%.15g,%.15g,%.15g</node>' % (i+1, *p))
    o += ['    </Nodes>', '    <Elements type="tet4" name="solid">']
    for e, el in enumerate(elems): o.append('      <elem id="%d">%s</elem>' % (e+1, ','.join(map(str, el))))
    o.append('    </Elements>')
    for nm, axis, value in [('xmin', 0, 0), ('ymin', 1, 0), ('zmin', 2, 0), ('xmax', 0, 2)]:
        o.append('    <NodeSet name="%s">%s</NodeSet>' % (nm, ','.join(map(str, face(axis, value)))))
    o.append('    <NodeSet name="tip">%d</NodeSet>' % index[tuple(round(c*1e9) for c in (2, 1, 1))])
    o.append('    <Surface name="xmax_s">')
    for q, f in enumerate(surface(0, 2)): o.append('      <tri3 id="%d">%s</tri3>' % (q+1, ','.join(map(str, f))))
    o += ['    </Surface>', '  </Mesh>', '  <MeshDomains><SolidDomain name="solid" mat="m"/></MeshDomains>', '  <Boundary>']
    for nm, dof in [('xmin', 'x'), ('ymin', 'y'), ('zmin', 'z')]:
        o.append('    <bc name="sym_%s" node_set="%s" type="zero displacement">%s</bc>' %
                 (nm, nm, ''.join('<%s_dof>%d</%s_dof>' % (d, d == dof, d) for d in 'xyz')))
    o += [boundary, '  </Boundary>', '  <Loads>', loads, '  </Loads>', '  <LoadData>', curves, '  </LoadData>',
          '  <Output>', '    <logfile>',
          '      <node_data data="ux;uy;uz" delim="," file="%s_nodes.txt"/>' % name,
          '      <element_data data="sx;sy;sz;sxy;syz;sxz" delim="," file="%s_elems.txt">1:%d:5</element_data>'
          % (name, len(elems)),
          '    </logfile>', '  </Output>', '</febio_spec>']
    with open(name + '.feb', 'w') as f: f.write('\n'.join(o) + '\n')

def lc(i, interp, extend, pts):
    return ('    <load_controller id="%d" type="loadcurve"><interpolate>%s</interpolate><extend>%s</extend><points>%s'
            '</points></load_controller>' % (i, interp, extend, ''.join('<pt>%g,%g</pt>' % p for p in pts)))
pull = lambda v, c: ('    <bc name="pull" node_set="xmax" type="prescribed displacement"><dof>x</dof>'
                     '<value lc="%d">%g</value><relative>0</relative></bc>' % (c, v))
tip = lambda f, c: ('    <nodal_load name="tip" node_set="tip" type="nodal_force"><value lc="%d">%s</value>'
                    '</nodal_load>' % (c, f))
ramp = lc(1, 'LINEAR', 'CONSTANT', [(0, 0), (1, 1)])
nh = '    <material id="1" name="m" type="neo-Hookean"><E>2</E><v>0.3</v></material>'
# 1. load curves: SMOOTH + REPEAT OFFSET on the pull (t to 1.65, past the curve end 1), STEP + EXTRAPOLATE and
#    SMOOTH STEP + REPEAT on a tip force.
write('curves', nh, pull(0.15, 1), tip('0,0.01,0.02', 2) + '\n' + tip('0,0,-0.02', 3).replace('"tip"', '"tip2"', 1),
      lc(1, 'SMOOTH', 'REPEAT OFFSET', [(0, 0), (0.25, 0.5), (0.5, 0.8), (0.75, 0.4), (1.0, 0.5)]) + '\n' +
      lc(2, 'STEP', 'EXTRAPOLATE', [(0, 0), (0.35, 1), (0.7, 2)]) + '\n' +
      lc(3, 'SMOOTH STEP', 'REPEAT', [(0, 0), (0.6, 1), (0.9, 0)]), steps=11, dt=0.15)
# 1b. the other forms: LINEAR + EXTRAPOLATE on the pull, SMOOTH + EXTRAPOLATE (FEBio's secant) and STEP +
#     REPEAT OFFSET on tip forces (its jumps, at 0.37 + k 0.79, fall on no step time).
write('curves2', nh, pull(0.15, 1), tip('0,0.01,0.02', 2) + '\n' + tip('0,0,-0.004', 3).replace('"tip"', '"tip2"', 1),
      lc(1, 'LINEAR', 'EXTRAPOLATE', [(0, 0), (0.5, 0.3), (1.0, 0.5)]) + '\n' +
      lc(2, 'SMOOTH', 'EXTRAPOLATE', [(0, 0), (0.3, 0.5), (0.6, 0.7), (0.9, 1.2)]) + '\n' +
      lc(3, 'STEP', 'REPEAT OFFSET', [(0, 0), (0.37, 1), (0.79, 1.5)]), steps=11, dt=0.15)
# 2. coupled neo-Hookean, nonhomogeneous (pull + tip force).
write('coupled_nh', nh, pull(0.4, 1), tip('0,0.05,0.05', 1), ramp)
# 3. isotropic elastic (SVK), dead traction on xmax + tip force.
write('svk', '    <material id="1" name="m" type="isotropic elastic"><E>2</E><v>0.3</v></material>', '',
      '    <surface_load name="t" surface="xmax_s" type="traction"><scale lc="1">1</scale><traction>0.3,0.02,0</traction>'
      '<linear>1</linear></surface_load>\n' + tip('0,0,0.02', 1), ramp)
# 4. Veronda-Westmann, pull + tip force.
write('vw', '    <material id="1" name="m" type="Veronda-Westmann"><c1>0.1</c1><c2>2</c2><k>20</k></material>',
      pull(0.4, 1), tip('0,0.02,0.02', 1), ramp)
# 5. trans iso Mooney-Rivlin, fibre oblique, pull through toe into the linear part + tip force.
write('timr', '    <material id="1" name="m" type="trans iso Mooney-Rivlin"><c1>0.1</c1><c2>0.02</c2><c3>0.02</c3>'
      '<c4>15</c4><c5>3</c5><lam_max>1.12</lam_max><fiber type="vector">1,0.3,0.1</fiber><k>20</k></material>',
      pull(0.4, 1), tip('0,0.02,0.02', 1), ramp)
