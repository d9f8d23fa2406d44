#!/usr/bin/env python3
"""Writes the FEBio 4.0 cross-check cases of fem/io/febio_crosscheck_test.cc (see ../NOTICE.md).

A block [0,2]x[0,1]x[0,1] of Kuhn tetrahedra (n = 2 cubes per unit: 96 elements; tet4 45 nodes,
tet10 225 nodes), symmetry planes xmin / ymin / zmin, and per case a material and loads (a pull on
xmax, a force on the corner (2,1,1), a dead traction on the xmax surface); the logfile records the
nodes' ux;uy;uz (tet4: all, tet10: every fourth) and every fifth element's sx;sy;sz;sxy;syz;sxz at
every step. FEBio's tolerances are tightened (dtol 1e-10, full Newton) so that its answer is
converged far below the 1e-6 the test compares at. The tet10 cases ask FEBio for cosim's tet10
formulation (elem_type TET10G4; uncoupled materials type three-field-solid: element-constant
pressure and dilatation), not for FEBio's default (8 points, displacement only).
Usage: febio_make_cases.py (writes <case>.feb into the current folder)."""
import itertools

N = 2
# FEBio / VTK tet10 mid-edge order: (0,1) (1,2) (2,0) (0,3) (1,3) (2,3).
TET10_EDGES = [(0, 1), (1, 2), (2, 0), (0, 3), (1, 3), (2, 3)]


def vol(a, b, c, d):
    u = [b[i] - a[i] for i in range(3)]; v = [c[i] - a[i] for i in range(3)]; w = [d[i] - a[i] for i in range(3)]
    return u[0] * (v[1] * w[2] - v[2] * w[1]) - u[1] * (v[0] * w[2] - v[2] * w[0]) + u[2] * (v[0] * w[1] - v[1] * w[0])


class Block:
    def __init__(self, tet10):
        self.tet10, self.nodes, self.index, self.elems = tet10, [], {}, []
        h = 1.0 / N
        for i, j, k in itertools.product(range(2 * N), range(N), range(N)):
            o = (i * h, j * h, k * h)
            for perm in itertools.permutations(range(3)):
                p0 = list(o); p1 = list(p0); p1[perm[0]] += h; p2 = list(p1); p2[perm[1]] += h
                c = [p0, p1, p2, [o[0] + h, o[1] + h, o[2] + h]]
                if vol(*c) < 0: c[1], c[2] = c[2], c[1]
                if tet10: c += [[(c[a][q] + c[b][q]) / 2 for q in range(3)] for a, b in TET10_EDGES]
                self.elems.append([self.node(p) for p in c])

    def node(self, p):
        key = tuple(round(x * 1e9) for x in p)
        if key not in self.index:
            self.index[key] = len(self.nodes) + 1; self.nodes.append(p)
        return self.index[key]

    def face(self, axis, value):
        return [i + 1 for i, p in enumerate(self.nodes) if abs(p[axis] - value) < 1e-9]

    def surface(self, axis, value):
        """Boundary facets on the plane, outward (+axis) normal: tri3, or tri6 with their mid-edge nodes."""
        out = []
        for el in self.elems:
            for f in ([0, 1, 2], [0, 1, 3], [0, 2, 3], [1, 2, 3]):
                if not all(abs(self.nodes[el[q] - 1][axis] - value) < 1e-9 for q in f): continue
                a, b, c = [self.nodes[el[q] - 1] for q in f]
                nrm = (b[1] - a[1]) * (c[2] - a[2]) - (b[2] - a[2]) * (c[1] - a[1]), \
                      (b[2] - a[2]) * (c[0] - a[0]) - (b[0] - a[0]) * (c[2] - a[2]), \
                      (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])
                if nrm[axis] < 0: f = [f[0], f[2], f[1]]
                ids = [el[q] for q in f]
                if self.tet10:
                    mid = {tuple(sorted(e)): 4 + m for m, e in enumerate(TET10_EDGES)}
                    ids += [el[mid[tuple(sorted((f[q], f[(q + 1) % 3])))]] for q in range(3)]
                out.append(ids)
        return out


def write(name, block, material, boundary, loads, curves, steps=10, dt=0.1, domain=''):
    t10 = block.tet10
    o = ['<?xml version="1.0" encoding="ISO-8859-1"?>', '<febio_spec version="4.0">', '  <Module type="solid"/>',
         '  <Control>', '    <analysis>STATIC</analysis>', '    <time_steps>%d</time_steps>' % steps,
         '    <step_size>%g</step_size>' % dt,
         '    <solver type="solid"><max_refs>25</max_refs><dtol>1e-10</dtol><etol>1e-12</etol><rtol>1e-12</rtol>'
         '<lstol>0.9</lstol><qn_method type="BFGS"><max_ups>0</max_ups></qn_method></solver>',
         '  </Control>', '  <Material>', material, '  </Material>', '  <Mesh>', '    <Nodes name="all">']
    for i, p in enumerate(block.nodes): o.append('      <node id="%d">%.15g,%.15g,%.15g</node>' % (i + 1, *p))
    o += ['    </Nodes>', '    <Elements type="%s" name="solid">' % ('tet10' if t10 else 'tet4')]
    for e, el in enumerate(block.elems): o.append('      <elem id="%d">%s</elem>' % (e + 1, ','.join(map(str, el))))
    o.append('    </Elements>')
    for nm, axis, value in [('xmin', 0, 0), ('ymin', 1, 0), ('zmin', 2, 0), ('xmax', 0, 2)]:
        o.append('    <NodeSet name="%s">%s</NodeSet>' % (nm, ','.join(map(str, block.face(axis, value)))))
    o.append('    <NodeSet name="tip">%d</NodeSet>' % block.index[(2 * 10**9, 10**9, 10**9)])
    o.append('    <Surface name="xmax_s">')
    tri = 'tri6' if t10 else 'tri3'
    for q, f in enumerate(block.surface(0, 2)):
        o.append('      <%s id="%d">%s</%s>' % (tri, q + 1, ','.join(map(str, f)), tri))
    o += ['    </Surface>', '  </Mesh>',
          '  <MeshDomains><SolidDomain name="solid" mat="m"%s/></MeshDomains>' % domain, '  <Boundary>']
    for nm, dof in [('xmin', 'x'), ('ymin', 'y'), ('zmin', 'z')]:
        o.append('    <bc name="sym_%s" node_set="%s" type="zero displacement">%s</bc>' %
                 (nm, nm, ''.join('<%s_dof>%d</%s_dof>' % (d, d == dof, d) for d in 'xyz')))
    nodes = ('1:%d:4' % len(block.nodes)) if t10 else ''
    o += [boundary, '  </Boundary>', '  <Loads>', loads, '  </Loads>', '  <LoadData>', curves, '  </LoadData>',
          '  <Output>', '    <logfile>',
          ('      <node_data data="ux;uy;uz" delim="," file="%s_nodes.txt">%s</node_data>' % (name, nodes) if nodes
           else '      <node_data data="ux;uy;uz" delim="," file="%s_nodes.txt"/>' % name),
          '      <element_data data="sx;sy;sz;sxy;syz;sxz" delim="," file="%s_elems.txt">1:%d:5</element_data>'
          % (name, len(block.elems)),
          '    </logfile>', '  </Output>', '</febio_spec>']
    with open(name + '.feb', 'w') as f: f.write('\n'.join(o) + '\n')


def lc(i, interp, extend, pts):
    return ('    <load_controller id="%d" type="loadcurve"><interpolate>%s</interpolate><extend>%s</extend><points>%s'
            '</points></load_controller>' % (i, interp, extend, ''.join('<pt>%g,%g</pt>' % p for p in pts)))


def pull(v, c):
    return ('    <bc name="pull" node_set="xmax" type="prescribed displacement"><dof>x</dof>'
            '<value lc="%d">%g</value><relative>0</relative></bc>' % (c, v))


def tip(f, c, name='tip'):
    return ('    <nodal_load name="%s" node_set="tip" type="nodal_force"><value lc="%d">%s</value>'
            '</nodal_load>' % (name, c, f))


ramp = lc(1, 'LINEAR', 'CONSTANT', [(0, 0), (1, 1)])
nh = '    <material id="1" name="m" type="neo-Hookean"><E>2</E><v>0.3</v></material>'
svk = '    <material id="1" name="m" type="isotropic elastic"><E>2</E><v>0.3</v></material>'
vw = '    <material id="1" name="m" type="Veronda-Westmann"><c1>0.1</c1><c2>2</c2><k>20</k></material>'
timr = ('    <material id="1" name="m" type="trans iso Mooney-Rivlin"><c1>0.1</c1><c2>0.02</c2><c3>0.02</c3>'
        '<c4>15</c4><c5>3</c5><lam_max>1.12</lam_max><fiber type="vector">1,0.3,0.1</fiber><k>20</k></material>')
traction = ('    <surface_load name="t" surface="xmax_s" type="traction"><scale lc="1">1</scale>'
            '<traction>0.3,0.02,0</traction><linear>1</linear></surface_load>\n')
t4, t10 = Block(False), Block(True)

# Load curves, past their ends (t to 1.65; the curves end at 1.0, 0.7, 0.9):
# SMOOTH + REPEAT OFFSET on the pull, STEP + EXTRAPOLATE and SMOOTH STEP + REPEAT on tip forces.
write('curves', t4, nh, pull(0.15, 1), tip('0,0.01,0.02', 2) + '\n' + tip('0,0,-0.02', 3, 'tip2'),
      lc(1, 'SMOOTH', 'REPEAT OFFSET', [(0, 0), (0.25, 0.5), (0.5, 0.8), (0.75, 0.4), (1.0, 0.5)]) + '\n' +
      lc(2, 'STEP', 'EXTRAPOLATE', [(0, 0), (0.35, 1), (0.7, 2)]) + '\n' +
      lc(3, 'SMOOTH STEP', 'REPEAT', [(0, 0), (0.6, 1), (0.9, 0)]), steps=11, dt=0.15)
# The other forms: LINEAR + EXTRAPOLATE on the pull, SMOOTH + EXTRAPOLATE (FEBio's secant) and STEP +
# REPEAT OFFSET on tip forces (its jumps, at 0.37 + k 0.79, fall on no step time).
write('curves2', t4, nh, pull(0.15, 1), tip('0,0.01,0.02', 2) + '\n' + tip('0,0,-0.004', 3, 'tip2'),
      lc(1, 'LINEAR', 'EXTRAPOLATE', [(0, 0), (0.5, 0.3), (1.0, 0.5)]) + '\n' +
      lc(2, 'SMOOTH', 'EXTRAPOLATE', [(0, 0), (0.3, 0.5), (0.6, 0.7), (0.9, 1.2)]) + '\n' +
      lc(3, 'STEP', 'REPEAT OFFSET', [(0, 0), (0.37, 1), (0.79, 1.5)]), steps=11, dt=0.15)
# Materials, nonhomogeneous: pull + tip force (isotropic elastic: dead traction + tip force); the
# trans iso Mooney-Rivlin fibre is oblique and goes through its toe into the linear part.
for prefix, block, g4, three in [('', t4, '', ''), ('tet10_', t10, ' elem_type="TET10G4"', ' type="three-field-solid"')]:
    write(prefix + 'coupled_nh', block, nh, pull(0.4, 1), tip('0,0.05,0.05', 1), ramp, domain=g4)
    write(prefix + 'svk', block, svk, '', traction + tip('0,0,0.02', 1), ramp, domain=g4)
    write(prefix + 'vw', block, vw, pull(0.4, 1), tip('0,0.02,0.02', 1), ramp, domain=three + g4)
    write(prefix + 'timr', block, timr, pull(0.4, 1), tip('0,0.02,0.02', 1), ramp, domain=three + g4)
