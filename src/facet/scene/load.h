// facet/scene/load.h — scene files: facet's JSON scenes (docs/scene-format.md), glTF 2.0
// (.gltf, .glb) and Wavefront OBJ (+ MTL).
//
//   load_scene(path)          by extension; the camera is framed automatically where the file
//                             has none; every error is one InputError line naming the file and
//                             the place (JSON pointer, glTF object, OBJ line)
//   load_json_scene(path)     a facet scene, with its "render" defaults
//   load_json_scene_text(t, source, base_dir)
//                             the same from text (the Python module's dictionaries); errors name
//                             `source`, relative paths are from base_dir
//   append_gltf(path, T, s)   a glTF's default scene, placed by T, into s (meshes, instances,
//                             materials, textures; its first camera and KHR_lights_punctual
//                             lights when `take_camera_and_lights`)
//   append_obj(path, T, s)    an OBJ's triangles and MTL materials, placed by T, into s
//   scene_info(name, ls)     what `facet render --info` prints
//   frame_camera(s)           a perspective camera fitting the bounds, from +z (the front), or from
//                             above or +x where the front sees the model edge-on
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "facet/math/transform.h"
#include "facet/scene/scene.h"

namespace facet {

// A scene file's suggestions for the render; zero or empty where the file says nothing.
struct RenderHints {
  int width = 0, height = 0, spp = 0, max_depth = -1;
  std::string filter;
  std::string shadow_caustics;  // render.shadowCaustics: off, delta or all ("": not given)
};

struct LoadedScene {
  Scene scene;
  RenderHints hints;
  bool has_camera = false;
  // What the loader approximated, ignored or skipped, one line each ("approximated: ...",
  // "ignored: ...", "skipped: ..."): what `facet render --info` prints.
  std::vector<std::string> notes;
};

LoadedScene load_scene(const std::string& path);
LoadedScene load_json_scene(const std::string& path);
LoadedScene load_json_scene_text(const std::string& text, const std::string& source, const std::string& base_dir);
// Returns whether the glTF supplied a camera.
bool append_gltf(const std::string& path, const Affine& to_world, Scene& scene, bool take_camera_and_lights,
                 std::vector<std::string>* notes = nullptr);
void append_obj(const std::string& path, const Affine& to_world, Scene& scene);
void frame_camera(Scene& scene);
// A few lines on what was loaded (camera, geometry, materials, textures, lights), then the notes.
std::string scene_info(const std::string& name, const LoadedScene& ls);

}  // namespace facet
