"""facet's built-in default scene (scene/scene.cpp, default_scene()) in Blender 3.4 Cycles, run
headless by bench/render_bench.py:

    blender -b --factory-startup -noaudio --python-exit-code 1 -P bench/default_cycles.py -- \
        --width 256 --height 144 --spp 64 --distribution GGX|MULTI_GGX --out cycles.pfm

The same 21 spheres (smooth-shaded 128 x 64 UV spheres: Cycles meshes have no analytic sphere),
the floor, the 3 x 1.5 emissive panel (radiance (16, 14.4, 12.3), emitting on both sides as Cycles'
Emission does; its upper side sees only the sky above) and facet's procedural sky
(Environment::eval: mix(horizon, zenith, sqrt(y)) above the horizon, mix(horizon, ground,
min(1, -8 y)) below; built from Math nodes on the world's ray direction), the camera at (0, 2.2,
10.5) looking at (0, 1.25, 0), 30 degrees. Materials: Principled BSDF with facet's parameters
(clearcoat gloss 1 -> Cycles' clearcoat roughness sqrt(0.001), Cycles squaring it to facet's GTR1
alpha); glass: transmission 1, IOR 1.5; the amber glass's Beer-Lambert coefficient
sigma = -ln(attenuation colour) / distance as a Volume Absorption of density max(sigma) and colour
1 - sigma / density (Cycles' absorption is density x (1 - colour)). What is not the same physics:
the subsurface sphere (facet's is Burley's surface approximation, a BRDF; Cycles' is volumetric
random-walk scattering: that sphere is diffuse here, subsurface 0) and the spheres' tessellation.
Shared settings: bench/cycles_render.py.
"""
import argparse
import math
import os
import sys

import bpy

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from cycles_render import look_at_camera, render_to_pfm, to_blender  # noqa: E402

argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
ap = argparse.ArgumentParser()
ap.add_argument("--width", type=int, default=256)
ap.add_argument("--height", type=int, default=144)
ap.add_argument("--spp", type=int, default=64)
ap.add_argument("--threads", type=int, default=0)
ap.add_argument("--seed", type=int, default=1)
ap.add_argument("--distribution", default="MULTI_GGX", choices=["GGX", "MULTI_GGX"])
ap.add_argument("--out", required=True)
# Cycles' shadow caustics (MNEE) need a light object: --area-light makes the panel a one-sided Area
# light of the same radiance (its upper side lit nothing seen); --shadow-caustics then marks it and
# the two smooth glass spheres (casters; facet joins no rough glass) and every other object
# (receivers), as facet's --shadow-caustics all does.
ap.add_argument("--area-light", action="store_true")
ap.add_argument("--shadow-caustics", action="store_true")
# Measured: at 1.21 π·A·L the panel lights the floor as the emissive quad does (128 x 72, 32 spp,
# the sky's part separated by a second render at twice the power).
ap.add_argument("--area-light-scale", type=float, default=1.21, help="calibration: the area light's power over π·A·L")
args = ap.parse_args(argv)
if args.shadow_caustics and not args.area_light:
    ap.error("--shadow-caustics needs --area-light (Cycles joins light objects only)")

for obj in list(bpy.data.objects):
    bpy.data.objects.remove(obj, do_unlink=True)
scene = bpy.context.scene


def principled(name, **inputs):
    mat = bpy.data.materials.new(name)
    mat.use_nodes = True
    bsdf = mat.node_tree.nodes["Principled BSDF"]
    bsdf.distribution = args.distribution
    defaults = {"Specular": 0.5, "Sheen Tint": 0.5, "Clearcoat Roughness": math.sqrt(0.001), "Subsurface": 0.0}
    for k, v in {**defaults, **inputs}.items():
        if k == "Base Color":
            v = (v[0], v[1], v[2], 1.0)
        bsdf.inputs[k].default_value = v
    return mat


def sphere(center, radius, mat, caster=False):
    bpy.ops.mesh.primitive_uv_sphere_add(segments=128, ring_count=64, radius=radius, location=to_blender(center))
    obj = bpy.context.active_object
    bpy.ops.object.shade_smooth()
    obj.data.materials.append(mat)
    obj.cycles.is_caustics_caster = args.shadow_caustics and caster
    obj.cycles.is_caustics_receiver = args.shadow_caustics and not caster


def quad(name, corners, mat):
    mesh = bpy.data.meshes.new(name)
    mesh.from_pydata([tuple(to_blender(c)) for c in corners], [], [(0, 1, 2, 3)])
    obj = bpy.data.objects.new(name, mesh)
    scene.collection.objects.link(obj)
    obj.data.materials.append(mat)
    obj.cycles.is_caustics_receiver = args.shadow_caustics


gold, red = (1.0, 0.71, 0.29), (0.65, 0.05, 0.04)
for row in range(2):
    for c in range(6):
        m = principled("row%d_%d" % (row, c), **{"Base Color": gold if row == 0 else red, "Metallic": 1.0 if row == 0 else 0.0,
                                                  "Roughness": c / 5.0})
        sphere(((c - 2.5) * 1.05, 2.55 - 1.05 * row, 0.0), 0.45, m)
row2 = [
    {"Base Color": (0.05, 0.15, 0.6), "Roughness": 0.6, "Clearcoat": 1.0},
    {"Base Color": (0.35, 0.08, 0.3), "Roughness": 1.0, "Sheen": 1.0},
    {"Base Color": (0.9, 0.6, 0.45), "Roughness": 0.5},  # facet: subsurface 1 (see above)
    {"Base Color": (0.9, 0.9, 0.9), "Metallic": 1.0, "Roughness": 0.35, "Anisotropic": 1.0},
    {"Base Color": (0.2, 0.6, 0.2), "Roughness": 0.3, "Specular": 1.0, "Specular Tint": 1.0},
    {"Base Color": (0.8, 0.8, 0.8), "Roughness": 1.0},
]
for c, inputs in enumerate(row2):
    sphere(((c - 2.5) * 1.05, 0.45, 0.0), 0.45, principled("row2_%d" % c, **inputs))

glass = {"Base Color": (1.0, 1.0, 1.0), "Transmission": 1.0, "IOR": 1.5, "Roughness": 0.0}
sphere((-2.1, 0.4, 1.7), 0.4, principled("clear glass", **glass), caster=True)
sphere((0.0, 0.4, 1.7), 0.4, principled("frosted glass", **{**glass, "Roughness": 0.35}))
amber = principled("amber glass", **glass)
sigma = [-math.log(c) / 0.4 for c in (0.85, 0.45, 0.12)]
density = max(sigma)
absorb = amber.node_tree.nodes.new("ShaderNodeVolumeAbsorption")
absorb.inputs["Color"].default_value = (1 - sigma[0] / density, 1 - sigma[1] / density, 1 - sigma[2] / density, 1.0)
absorb.inputs["Density"].default_value = density
amber.node_tree.links.new(absorb.outputs["Volume"], amber.node_tree.nodes["Material Output"].inputs["Volume"])
sphere((2.1, 0.4, 1.7), 0.4, amber, caster=True)

g = 40.0
quad("floor", [(-g, 0, -g), (-g, 0, g), (g, 0, g), (g, 0, -g)], principled("floor", **{"Base Color": (0.35, 0.35, 0.35), "Roughness": 0.7}))
light = bpy.data.materials.new("area light")
light.use_nodes = True
nt = light.node_tree
for n in list(nt.nodes):
    if n.type != "OUTPUT_MATERIAL":
        nt.nodes.remove(n)
em = nt.nodes.new("ShaderNodeEmission")
em.inputs["Color"].default_value = (16.0, 14.4, 12.3, 1.0)
em.inputs["Strength"].default_value = 1.0
nt.links.new(em.outputs["Emission"], nt.nodes["Material Output"].inputs["Surface"])
if args.area_light:
    # Radiance (16, 14.4, 12.3) from a 3 x 1.5 rectangle facing down (Blender's area lights emit
    # along their local -z, facet's -y): power π·A·L, times the calibration.
    lamp = bpy.data.lights.new("area light", type="AREA")
    lamp.shape = "RECTANGLE"
    lamp.size, lamp.size_y = 3.0, 1.5
    lamp.color = (1.0, 14.4 / 16, 12.3 / 16)
    lamp.energy = math.pi * 4.5 * 16.0 * args.area_light_scale
    lamp.cycles.is_caustics_light = args.shadow_caustics
    obj = bpy.data.objects.new("area light", lamp)
    obj.location = to_blender((0.0, 6.0, 3.0))
    scene.collection.objects.link(obj)
else:
    quad("area light", [(-1.5, 6.0, 2.25), (1.5, 6.0, 2.25), (1.5, 6.0, 3.75), (-1.5, 6.0, 3.75)], light)

# The sky, on the world's ray direction (Generated coordinates: Blender's z is facet's y).
world = bpy.data.worlds.new("sky")
world.use_nodes = True
wt = world.node_tree
bg = wt.nodes["Background"]
bg.inputs["Strength"].default_value = 1.0
coord = wt.nodes.new("ShaderNodeTexCoord")
norm = wt.nodes.new("ShaderNodeVectorMath")
norm.operation = "NORMALIZE"
wt.links.new(coord.outputs["Generated"], norm.inputs[0])
sep = wt.nodes.new("ShaderNodeSeparateXYZ")
wt.links.new(norm.outputs["Vector"], sep.inputs["Vector"])


def math_node(op, a, b=None, clamp=False):
    n = wt.nodes.new("ShaderNodeMath")
    n.operation = op
    n.use_clamp = clamp
    for i, v in enumerate((a, b)):
        if v is None:
            continue
        if isinstance(v, float):
            n.inputs[i].default_value = v
        else:
            wt.links.new(v, n.inputs[i])
    return n.outputs["Value"]


y = sep.outputs["Z"]
t_up = math_node("SQRT", math_node("MAXIMUM", y, 0.0))                   # sqrt(y) above, 0 below
t_down = math_node("MULTIPLY", math_node("MINIMUM", y, 0.0), -8.0, clamp=True)  # min(1, -8 y) below


def vec(v):
    n = wt.nodes.new("ShaderNodeCombineXYZ")
    for i, x in enumerate(v):
        n.inputs[i].default_value = x
    return n.outputs["Vector"]


def vmath(op, a, b=None, scale=None):
    n = wt.nodes.new("ShaderNodeVectorMath")
    n.operation = op
    wt.links.new(a, n.inputs[0])
    if b is not None:
        wt.links.new(b, n.inputs[1])
    if scale is not None:
        wt.links.new(scale, n.inputs["Scale"])
    return n.outputs["Vector"]


zenith, horizon, ground = (0.30, 0.50, 1.00), (1.00, 0.95, 0.88), (0.22, 0.20, 0.18)
up_part = vmath("SCALE", vec([z - h for z, h in zip(zenith, horizon)]), scale=t_up)
down_part = vmath("SCALE", vec([g_ - h for g_, h in zip(ground, horizon)]), scale=t_down)
sky = vmath("ADD", vmath("ADD", vec(horizon), up_part), down_part)
wt.links.new(sky, bg.inputs["Color"])
scene.world = world

look_at_camera(scene, (0.0, 2.2, 10.5), (0.0, 1.25, 0.0), (0.0, 1.0, 0.0), 30.0)
render_to_pfm(scene, spp=args.spp, seed=args.seed, threads=args.threads, width=args.width, height=args.height, out=args.out)
