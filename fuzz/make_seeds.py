#!/usr/bin/env python3
"""Makes the committed seed corpus fuzz/corpus/<target>/ from the project's own test files.

Seeds are kept small (libFuzzer mutates small inputs faster): text files are cut to their
header and a few rows, C3D files to 3 frames (header last-frame word and file length
patched, so they stay valid). Run from the repository root: python3 fuzz/make_seeds.py
"""
import os
import shutil
import struct

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
OUT = os.path.join(ROOT, "fuzz", "corpus")


def src(*p):
    return os.path.join(ROOT, *p)


def put(target, name, data):
    d = os.path.join(OUT, target)
    os.makedirs(d, exist_ok=True)
    with open(os.path.join(d, name), "wb") as f:
        f.write(data)


def head_lines(path, n):
    with open(path, "rb") as f:
        return b"".join(f.readlines()[:n])


def read(path):
    with open(path, "rb") as f:
        return f.read()


def small_c3d(path, frames=3):
    """The file cut to `frames` frames (Intel, int16 or float storage, header frame range)."""
    b = bytearray(read(path))
    param_block = b[0]
    proc = b[(param_block - 1) * 512 + 3]
    assert proc == 84, "Intel files only"
    n_points, n_analog, first = struct.unpack_from("<HHH", b, 2)
    scale = struct.unpack_from("<f", b, 12)[0]
    data_start = struct.unpack_from("<H", b, 16)[0]
    word = 4 if scale < 0 else 2
    frame_bytes = (4 * n_points + n_analog) * word
    struct.pack_into("<H", b, 8, first + frames - 1)
    return bytes(b[: (data_start - 1) * 512 + frames * frame_bytes])


def main():
    if os.path.isdir(OUT):
        shutil.rmtree(OUT)
    checkpoint_seeds()
    put("c3d", "F0_aisselle_05_3frames.c3d", small_c3d(src("mocap/testdata/F0_aisselle_05.c3d")))
    put("c3d", "walking2_3frames.c3d", small_c3d(src("mocap/testdata/walking2.c3d")))
    put("trc", "abdbonepin_head.trc", head_lines(src("mocap/testdata/abdbonepin_first200.trc"), 9))
    put("trc", "walking2_head.trc", head_lines(src("mocap/testdata/std_walking2_markers.trc"), 9))
    put("sto", "ik_head.mot", head_lines(src("mocap/testdata/std_subject1_abdbonepin_IK_first300.mot"), 16))
    put("sto", "wu_q_head.sto", head_lines(src("multibody/testdata/WU_INVERSE_KINEMATICS_F0_aisselle_05_q.txt"), 12))
    put("emg_csv", "two_channels.csv",
        b"time,DELT1,SUPSP\n" + b"".join(b"%g,%g,%g\n" % (i / 2000, (i % 7) * 1e-4, -(i % 5) * 1e-4) for i in range(12)))
    put("emg_csv", "semicolon.csv", b"# comment\n\"t\";\"EMG 1\"\n0;1\n0.001;2\n0.002;3\n")
    put("emg_xml", "job.xml", b"""<emg>
  <input file="trial.c3d"/>
  <mvc file="mvc.c3d"/>
  <channel name="deltoid" type="surface" sources="DELT1,DELT2,DELT3"/>
  <channel name="supraspinatus" type="indwelling" sources="SUPSP"/>
  <options normalise="mvc" nyquist="error" band_low="20" band_high="500" envelope="4" mvc_window="0.5" out_rate="100"/>
  <output sto="envelopes.sto" svg="envelopes.svg"/>
</emg>
""")
    for name in ["hand_tet4_22.msh", "hand_tet10_22.msh", "hand_tet4_41.msh", "gmsh_box_41_bin.msh",
                 "gmsh_box_41_bin_be.msh", "gmsh_box_22.msh"]:
        put("gmsh", name, read(src("fem/io/testdata", name)))
    for name in ["vtk_cube_ascii.vtu", "vtk_cube_binary_u32.vtu", "vtk_cube_binary_u64_zlib.vtu",
                 "vtk_cube_appended_raw.vtu", "vtk_cube_appended_base64_zlib.vtu",
                 "vtk_cube_bigendian_appended_raw_zlib.vtu", "vtk_cube_tet10_binary.vtu"]:
        put("vtu", name, read(src("fem/io/testdata", name)))
    t = src("fem/io/testdata")
    put("tetgen", "box", read(os.path.join(t, "tetgen_box.node")) + b"\0" + read(os.path.join(t, "tetgen_box.ele")) +
        b"\0" + read(os.path.join(t, "tetgen_box.face")))
    put("tetgen", "box_o2_noface", read(os.path.join(t, "tetgen_box_o2.node")) + b"\0" +
        read(os.path.join(t, "tetgen_box_o2.ele")))
    put("stl", "contact_tetra.stl", read(os.path.join(t, "contact_tetra.stl")))
    put("stl", "contact_sphere_binary.stl", read(os.path.join(t, "contact_sphere_binary.stl")))
    put("obj", "contact_square.obj", read(os.path.join(t, "contact_square.obj")))
    put("obj", "quad_negative.obj", b"# quad, negative indices\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvn 0 0 1\n"
        b"f -4//1 -3//1 -2//1 -1//1\nf 1/1 2/2 3/3\n")
    for name in ["contact_sphere_ascii.vtp", "contact_sphere_binary.vtp", "contact_sphere_appended_raw_zlib.vtp",
                 "contact_sphere_appended_b64_u64.vtp"]:
        put("vtp", name, read(os.path.join(t, name)))
    for name in ["uniaxial_block.xml", "cooks_membrane.xml", "contact/sphere_indentation.xml"]:
        put("problem", os.path.basename(name), read(src("examples", name)))
    put("feb", "uniaxial_block.feb", read(src("examples/uniaxial_block.feb")))
    for name in ["force_length/spindle_coarse.xml", "force_length/spindle_febio.xml",
                 "transverse/transverse_coarse.xml"]:
        put("experiment", os.path.basename(name), read(src("examples", name)))
    put("osim", "subject1_abdbonepin_stripped.osim", osim_head(src("multibody/testdata/subject1_abdbonepin.osim")))
    put("osim", "pendulum_40.osim", OSIM4)
    put("urdf", "two_link.urdf", b"""<?xml version="1.0"?>
<robot name="two_link">
  <link name="base"/>
  <link name="arm"><inertial><origin xyz="0 0 0.5" rpy="0 0 0"/><mass value="1"/>
    <inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.01"/></inertial></link>
  <link name="forearm"><inertial><mass value="0.5"/>
    <inertia ixx="0.05" ixy="0" ixz="0" iyy="0.05" iyz="0" izz="0.01"/></inertial></link>
  <joint name="shoulder" type="revolute"><parent link="base"/><child link="arm"/>
    <origin xyz="0 0 1" rpy="0 0 0"/><axis xyz="0 1 0"/><limit lower="-1.5" upper="1.5" effort="10" velocity="1"/></joint>
  <joint name="elbow" type="continuous"><parent link="arm"/><child link="forearm"/>
    <origin xyz="0 0 1" rpy="0.1 0 0"/><axis xyz="1 0 0"/></joint>
  <joint name="slide" type="prismatic"><parent link="forearm"/><child link="hand"/>
    <axis xyz="0 0 1"/><limit lower="0" upper="0.1" effort="1" velocity="1"/></joint>
  <link name="hand"/>
</robot>
""")
    put("model_config", "shoulder_model.xml", read(src("models/shoulder/shoulder_model.xml")))


def osim_head(path):
    """The .osim file without comments and indentation (a third of its size)."""
    import re
    text = read(path).decode("latin-1")
    text = re.sub(r"<!--.*?-->", "", text, flags=re.S)
    return "\n".join(l.strip() for l in text.splitlines() if l.strip()).encode("latin-1")


OSIM4 = b"""<?xml version="1.0" encoding="UTF-8" ?>
<OpenSimDocument Version="40000"><Model name="pendulum">
<gravity>0 -9.8 0</gravity>
<BodySet><objects><Body name="arm"><mass>1</mass><mass_center>0 0.1 0</mass_center>
<inertia>0.1 0.1 0.1 0 0 0</inertia></Body></objects></BodySet>
<JointSet><objects><PinJoint name="shoulder">
<socket_parent_frame>ground_offset</socket_parent_frame><socket_child_frame>arm_offset</socket_child_frame>
<coordinates><Coordinate name="q1"><default_value>0</default_value><range>-1 1</range></Coordinate></coordinates>
<frames><PhysicalOffsetFrame name="ground_offset"><socket_parent>/ground</socket_parent>
<translation>0 1 0</translation><orientation>0 0 0</orientation></PhysicalOffsetFrame>
<PhysicalOffsetFrame name="arm_offset"><socket_parent>/bodyset/arm</socket_parent>
<translation>0 0 0</translation><orientation>0 0 0.5</orientation></PhysicalOffsetFrame></frames>
</PinJoint></objects></JointSet>
<MarkerSet><objects><Marker name="tip"><socket_parent_frame>/bodyset/arm</socket_parent_frame>
<location>0 0.2 0</location><fixed>false</fixed></Marker></objects></MarkerSet>
</Model></OpenSimDocument>
"""


def checkpoint_seed(records):
    """A cosim checkpoint (fem/io/checkpoint.h): magic, version, records, CRC-32."""
    import zlib
    out = b"COSIM-CHECKPOINT" + struct.pack("<II", 1, len(records))
    for name, kind, values in records:
        n = name.encode()
        if kind == 1:
            data, count = struct.pack("<%dd" % len(values), *values), len(values)
        elif kind == 2:
            data, count = struct.pack("<%dq" % len(values), *values), len(values)
        else:
            data = values.encode()
            count = len(data)
        out += struct.pack("<I", len(n)) + n + struct.pack("<BQ", kind, count) + data
    return out + struct.pack("<I", zlib.crc32(out) & 0xFFFFFFFF)


def checkpoint_seeds():
    u = [0.01 * i for i in range(12)]
    put("checkpoint", "state.bin", checkpoint_seed([
        ("kind", 3, "cosim run"), ("state.time", 1, [0.3]), ("state.dt_prev", 1, [0.05]),
        ("state.u", 1, u), ("state.u_prev", 1, u[:6] + u[:6]), ("state.v", 1, []), ("state.a", 1, []),
        ("state.region_activation", 1, [0.5]), ("pattern", 2, [0, 1, 0, 2, 1, 3]),
        ("outputs.files", 3, "reactions_zmin.csv\ncontact.csv\n"), ("outputs.sizes", 2, [120, 64])]))
    put("checkpoint", "empty.bin", checkpoint_seed([]))


if __name__ == "__main__":
    main()
