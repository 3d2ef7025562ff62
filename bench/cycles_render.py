"""The Cycles settings facet is compared under, and the render to PFM, shared by the Blender-side
scripts (bench/grid_cycles.py, bench/gltf_cycles.py), which import it from their own folder.

    render_to_pfm(scene, spp=..., seed=..., threads=..., width=..., height=..., out=...)
    set_world(scene, env, turn_deg)   an equirectangular map (or "uniform": radiance 1), turned
                                      about the vertical by turn_deg (-90: facet's orientation)
    to_blender(v)                     facet (x, y, z), y up  ->  Blender (x, -z, y), z up
    look_at_camera(scene, pos, look, up, fov_deg)
                                      facet's perspective camera (vertical field of view), in
                                      facet's coordinates

Principled BSDFs as each script sets them; CPU, box filter 1 px, no adaptive sampling, no
denoising, no clamping, depth 64 for every bounce kind but volumes, caustics on, no glossy blur,
Standard view transform. Prints "CYCLES_RENDER_SECONDS t" (bpy.ops.render.render only, not
Blender's start) and writes the linear result as PFM (bottom-up rows, as PFM and Blender both
store them), by way of a 32-bit EXR beside it.
"""
import math
import struct
import time

import bpy
from mathutils import Matrix, Vector


def to_blender(v):
    return Vector((v[0], -v[2], v[1]))


def look_at_camera(scene, pos, look, up, fov_deg):
    pos, look, up = to_blender(pos), to_blender(look), to_blender(up)
    forward = (look - pos).normalized()
    right = forward.cross(up).normalized()
    true_up = right.cross(forward)
    # A Blender camera looks down its local -z with +y up: its columns are right, up, -forward.
    rot = Matrix((right, true_up, -forward)).transposed()
    cam_data = bpy.data.cameras.new("camera")
    cam_data.sensor_fit = "VERTICAL"
    cam_data.angle_y = math.radians(fov_deg)
    # A path tracer has no clipping planes; Blender's default near plane (0.1 m) would clip
    # millimetre models such as MetalRoughSpheresNoTextures: both planes follow the distance.
    dist = (look - pos).length
    cam_data.clip_start = 1e-4 * dist
    cam_data.clip_end = 1e4 * dist
    cam = bpy.data.objects.new("camera", cam_data)
    cam.matrix_world = Matrix.Translation(pos) @ rot.to_4x4()
    scene.collection.objects.link(cam)
    scene.camera = cam
    return cam


def set_world(scene, env, turn_deg=-90.0):
    world = bpy.data.worlds.new("env")
    world.use_nodes = True
    nt = world.node_tree
    bg = nt.nodes["Background"]
    bg.inputs["Strength"].default_value = 1.0
    scene.world = world
    if env == "uniform":  # the white furnace: radiance 1 from every direction
        bg.inputs["Color"].default_value = (1.0, 1.0, 1.0, 1.0)
        return
    tex = nt.nodes.new("ShaderNodeTexEnvironment")
    tex.image = bpy.data.images.load(env)
    tex.image.colorspace_settings.name = "Linear"
    tex.interpolation = "Linear"
    coord = nt.nodes.new("ShaderNodeTexCoord")
    mapping = nt.nodes.new("ShaderNodeMapping")
    mapping.inputs["Rotation"].default_value = (0.0, 0.0, math.radians(turn_deg))
    nt.links.new(coord.outputs["Generated"], mapping.inputs["Vector"])
    nt.links.new(mapping.outputs["Vector"], tex.inputs["Vector"])
    nt.links.new(tex.outputs["Color"], bg.inputs["Color"])


def render_to_pfm(scene, spp, seed, threads, width, height, out):
    scene.render.engine = "CYCLES"
    c = scene.cycles
    c.device = "CPU"
    c.samples = spp
    c.use_adaptive_sampling = False
    c.use_denoising = False
    c.seed = seed
    c.pixel_filter_type = "BOX"
    c.filter_width = 1.0
    c.sample_clamp_direct = 0.0
    c.sample_clamp_indirect = 0.0
    c.max_bounces = 64
    c.diffuse_bounces = 64
    c.glossy_bounces = 64
    c.transmission_bounces = 64
    c.transparent_max_bounces = 64
    c.volume_bounces = 0
    c.caustics_reflective = True
    c.caustics_refractive = True
    c.blur_glossy = 0.0
    scene.render.resolution_x = width
    scene.render.resolution_y = height
    scene.render.resolution_percentage = 100
    scene.view_settings.view_transform = "Standard"
    scene.view_settings.look = "None"
    scene.view_settings.exposure = 0.0
    scene.view_settings.gamma = 1.0
    if threads > 0:
        scene.render.threads_mode = "FIXED"
        scene.render.threads = threads
    exr = out + ".exr"
    scene.render.image_settings.file_format = "OPEN_EXR"
    scene.render.image_settings.color_depth = "32"
    scene.render.filepath = exr

    t0 = time.perf_counter()
    bpy.ops.render.render(write_still=True)
    print("CYCLES_RENDER_SECONDS %.4f" % (time.perf_counter() - t0))

    img = bpy.data.images.load(exr)
    w, h = img.size
    px = img.pixels[:]
    rgb = [px[i] for i in range(len(px)) if i % 4 != 3]
    with open(out, "wb") as f:
        f.write(b"PF\n%d %d\n-1.0\n" % (w, h))
        f.write(struct.pack("<%df" % len(rgb), *rgb))
