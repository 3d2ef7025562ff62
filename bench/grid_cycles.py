"""The renderer benchmark's grid scene in Blender Cycles, run headless by bench/render_bench.py:

    blender -b --factory-startup -noaudio --python-exit-code 1 -P bench/grid_cycles.py -- \
        --spp 64 --threads 2 --out cycles.pfm

5 x 5 spheres of radius 0.4 at x = col - 2, y = 2 - row (facet's +y up is Blender's +z), rows
metallic 0, .25, .5, .75, 1, columns roughness .1, .3, .5, .7, .9, base colour 0.8; a uniform white
world of strength 1 and nothing else; a perspective camera at facet's (0, 0, 10) looking down -z
with a 30 degree vertical field of view; 256 x 256, box filter 1 px, max depth 64. Cycles settings:
Principled BSDF with GGX, CPU, no denoising, no adaptive sampling, no clamping, Standard view
transform. Spheres are smooth-shaded UV spheres (128 x 64): Cycles has no analytic sphere primitive
for meshes. Prints "CYCLES_RENDER_SECONDS t" (bpy.ops.render.render only, not Blender's start) and
writes the linear result as PFM.
"""
import argparse
import math
import os
import sys

import bpy

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from cycles_render import render_to_pfm  # noqa: E402  (the shared settings and PFM output)

argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
ap = argparse.ArgumentParser()
ap.add_argument("--spp", type=int, default=64)
ap.add_argument("--threads", type=int, default=0)
ap.add_argument("--size", type=int, default=256)
ap.add_argument("--seed", type=int, default=1)
ap.add_argument("--out", required=True)
ap.add_argument("--distribution", default="GGX", choices=["GGX", "MULTI_GGX"],
                help="GGX: single scattering (facet --model disney2012's physics); MULTI_GGX: Cycles' random walk")
args = ap.parse_args(argv)

# An empty scene.
for obj in list(bpy.data.objects):
    bpy.data.objects.remove(obj, do_unlink=True)
scene = bpy.context.scene

# facet (x, y, z), y up  ->  Blender (x, -z, y), z up.
def to_blender(x, y, z):
    return (x, -z, y)

for row in range(5):
    for col in range(5):
        bpy.ops.mesh.primitive_uv_sphere_add(segments=128, ring_count=64, radius=0.4, location=to_blender(col - 2.0, 2.0 - row, 0.0))
        obj = bpy.context.active_object
        bpy.ops.object.shade_smooth()
        mat = bpy.data.materials.new("grid_%d_%d" % (row, col))
        mat.use_nodes = True
        bsdf = mat.node_tree.nodes["Principled BSDF"]
        bsdf.distribution = args.distribution
        bsdf.inputs["Base Color"].default_value = (0.8, 0.8, 0.8, 1.0)
        bsdf.inputs["Metallic"].default_value = 0.25 * row
        bsdf.inputs["Roughness"].default_value = 0.1 + 0.2 * col
        bsdf.inputs["Specular"].default_value = 0.5
        obj.data.materials.append(mat)

cam_data = bpy.data.cameras.new("camera")
cam_data.sensor_fit = "VERTICAL"
cam_data.angle_y = math.radians(30.0)
cam = bpy.data.objects.new("camera", cam_data)
cam.location = to_blender(0.0, 0.0, 10.0)
cam.rotation_euler = (math.radians(90.0), 0.0, 0.0)  # Blender cameras look down their -z: now +y
scene.collection.objects.link(cam)
scene.camera = cam

world = bpy.data.worlds.new("white")
world.use_nodes = True
bg = world.node_tree.nodes["Background"]
bg.inputs["Color"].default_value = (1.0, 1.0, 1.0, 1.0)
bg.inputs["Strength"].default_value = 1.0
scene.world = world

render_to_pfm(scene, spp=args.spp, seed=args.seed, threads=args.threads, width=args.size, height=args.size, out=args.out)
