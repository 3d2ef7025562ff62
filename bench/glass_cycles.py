"""bench/compare_glass.py's glass spheres in Blender 3.4 Cycles, run headless:

    blender -b --factory-startup -noaudio --python-exit-code 1 -P bench/glass_cycles.py -- \
        --env MAP|uniform --size 192 --spp 256 --out OUT.pfm

3 x 3 clear glass spheres of radius 0.4 at x = col - 1, y = 1 - row (facet's +y up is Blender's
+z), rows ior 1.1, 1.5, 2.4, columns roughness 0, 0.3, 0.6: Principled BSDF, Transmission 1,
base colour 1, Multiscatter GGX (facet's `principled` compensates multiple scattering of the
rough dielectric too). Smooth-shaded UV spheres (128 x 64): Cycles has no analytic sphere. The
camera is facet's (0, 0, 6) looking down -z, 40 degree vertical field of view; the environment
map as bench/gltf_cycles.py maps it (turned 90 degrees about the vertical). Cycles settings are
bench/cycles_render.py's (depth 64, caustics on, box filter, no denoising).
"""
import argparse
import math
import os
import sys

import bpy

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from cycles_render import render_to_pfm, set_world  # noqa: E402

argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
ap = argparse.ArgumentParser()
ap.add_argument("--env", required=True)
ap.add_argument("--spp", type=int, default=256)
ap.add_argument("--threads", type=int, default=0)
ap.add_argument("--size", type=int, default=192)
ap.add_argument("--seed", type=int, default=1)
ap.add_argument("--out", required=True)
ap.add_argument("--lambert", action="store_true", help="white Lambertian spheres instead (checks the lighting)")
ap.add_argument("--absorbing", action="store_true", help="rows of absorbing coloured glass (compare_glass.py --absorbing)")
args = ap.parse_args(argv)

IORS = (1.1, 1.5, 2.4)
ROUGHNESS = (0.0, 0.3, 0.6)
ABSORBING = (((0.9, 0.5, 0.2), 0.8), ((0.9, 0.5, 0.2), 0.2), ((0.3, 0.7, 0.9), 0.8))  # as compare_glass.py's

for obj in list(bpy.data.objects):
    bpy.data.objects.remove(obj, do_unlink=True)
scene = bpy.context.scene


def to_blender(x, y, z):  # facet (x, y, z), y up  ->  Blender (x, -z, y), z up
    return (x, -z, y)


for row, ior in enumerate(IORS):
    for col, r in enumerate(ROUGHNESS):
        bpy.ops.mesh.primitive_uv_sphere_add(segments=128, ring_count=64, radius=0.4, location=to_blender(col - 1.0, 1.0 - row, 0.0))
        obj = bpy.context.active_object
        bpy.ops.object.shade_smooth()
        mat = bpy.data.materials.new("glass_%d_%d" % (row, col))
        mat.use_nodes = True
        if args.lambert:
            nodes = mat.node_tree.nodes
            diffuse = nodes.new("ShaderNodeBsdfDiffuse")
            diffuse.inputs["Color"].default_value = (1.0, 1.0, 1.0, 1.0)
            diffuse.inputs["Roughness"].default_value = 0.0
            mat.node_tree.links.new(diffuse.outputs["BSDF"], nodes["Material Output"].inputs["Surface"])
            obj.data.materials.append(mat)
            continue
        bsdf = mat.node_tree.nodes["Principled BSDF"]
        bsdf.distribution = "MULTI_GGX"
        bsdf.inputs["Base Color"].default_value = (1.0, 1.0, 1.0, 1.0)
        bsdf.inputs["Metallic"].default_value = 0.0
        bsdf.inputs["Roughness"].default_value = r
        bsdf.inputs["Transmission"].default_value = 1.0
        bsdf.inputs["IOR"].default_value = ior
        if args.absorbing:
            # Beer-Lambert inside: Cycles' absorption coefficient is (1 - colour) x density.
            c, d = ABSORBING[row]
            sigma = [-math.log(x) / d for x in c]
            density = max(sigma)
            bsdf.inputs["IOR"].default_value = 1.5
            nodes = mat.node_tree.nodes
            absorb = nodes.new("ShaderNodeVolumeAbsorption")
            absorb.inputs["Color"].default_value = tuple(1.0 - s / density for s in sigma) + (1.0,)
            absorb.inputs["Density"].default_value = density
            mat.node_tree.links.new(absorb.outputs["Volume"], nodes["Material Output"].inputs["Volume"])
            mat.cycles.homogeneous_volume = True
        obj.data.materials.append(mat)

cam_data = bpy.data.cameras.new("camera")
cam_data.sensor_fit = "VERTICAL"
cam_data.angle_y = math.radians(40.0)
cam = bpy.data.objects.new("camera", cam_data)
cam.location = to_blender(0.0, 0.0, 6.0)
cam.rotation_euler = (math.radians(90.0), 0.0, 0.0)  # looks down Blender's +y: facet's -z
scene.collection.objects.link(cam)
scene.camera = cam

set_world(scene, args.env)

render_to_pfm(scene, spp=args.spp, seed=args.seed, threads=args.threads, width=args.size, height=args.size, out=args.out)
