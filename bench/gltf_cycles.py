"""One glTF asset in Blender 3.4 Cycles, with facet's camera and environment, run headless by
bench/compare_gltf.py:

    blender -b --factory-startup -noaudio --python-exit-code 1 -P bench/gltf_cycles.py -- \
        --gltf FILE --env MAP --camera px py pz lx ly lz ux uy uz --fov DEG \
        --width W --height H --spp N --out OUT.pfm

Two workarounds, both for Debian's Blender 3.4 with Debian 12's numpy 1.24:
  * the glTF importer uses `np.bool`, removed in numpy 1.24: `numpy.bool = bool` is restored
    before the importer is imported (it is only an alias of the builtin);
  * the OBJ importer reads normal maps as sRGB; OBJ assets are not compared here (glTF only), and
    the glTF importer marks normal, metallic-roughness and occlusion images Non-Color itself.
What is matched: facet's camera (position, look-at, up, vertical field of view, facet's y up ->
Blender's z up, as the glTF importer converts the asset), the equirectangular environment (facet's
u = 1/2 + atan2(x, -z)/(2 pi) is Blender's with the direction turned 90 degrees about the vertical:
a Mapping node), Principled BSDFs switched to Multiscatter GGX (facet's `principled` compensates
multiple scattering too; `--distribution GGX` for `--model disney2012`), box filter 1 px, no denoising, no adaptive sampling, no clamping,
Standard view transform, depth 64, caustics on. Imported lights and cameras are removed (the
compared assets have none). The linear result is written as PFM.
"""
import argparse
import math
import os
import sys

import numpy

if not hasattr(numpy, "bool"):
    numpy.bool = bool  # numpy 1.24 removed the alias Blender 3.4's glTF importer still uses

import bpy

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from cycles_render import look_at_camera, render_to_pfm, set_world  # noqa: E402  (the shared settings and PFM output)

argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
ap = argparse.ArgumentParser()
ap.add_argument("--gltf", default="")
ap.add_argument("--env", required=True)
ap.add_argument("--camera", type=float, nargs=9, required=True)
ap.add_argument("--fov", type=float, required=True)
ap.add_argument("--width", type=int, default=256)
ap.add_argument("--height", type=int, default=256)
ap.add_argument("--spp", type=int, default=64)
ap.add_argument("--threads", type=int, default=0)
ap.add_argument("--seed", type=int, default=1)
ap.add_argument("--env-turn", type=float, default=-90.0, help="degrees about the vertical (see above)")
ap.add_argument("--out", required=True)
ap.add_argument("--distribution", default="MULTI_GGX", choices=["GGX", "MULTI_GGX"],
                help="MULTI_GGX (facet principled's physics, the default) or GGX (facet --model disney2012's)")
args = ap.parse_args(argv)

for obj in list(bpy.data.objects):
    bpy.data.objects.remove(obj, do_unlink=True)
scene = bpy.context.scene

if args.gltf:
    bpy.ops.import_scene.gltf(filepath=args.gltf)
    for obj in list(bpy.data.objects):
        if obj.type in ("LIGHT", "CAMERA"):
            bpy.data.objects.remove(obj, do_unlink=True)
    for mat in bpy.data.materials:
        if mat.use_nodes:
            for node in mat.node_tree.nodes:
                if node.type == "BSDF_PRINCIPLED":
                    node.distribution = args.distribution


look_at_camera(scene, args.camera[0:3], args.camera[3:6], args.camera[6:9], args.fov)
set_world(scene, args.env, args.env_turn)

render_to_pfm(scene, spp=args.spp, seed=args.seed, threads=args.threads, width=args.width, height=args.height, out=args.out)
