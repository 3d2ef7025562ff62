#version 300 es
// shaders/facet_ibl.glsl — facet's principled material under image-based lighting, from the
// assets of `facet bake` (docs/bake.md). GLSL ES 3.00 (WebGL2, OpenGL ES 3, desktop GL 3.3+ with
// the version line changed). The formula is facet_shade_ibl below, the same as the CPU's
// shade_split_sum (src/facet/bake/ibl.cpp), which `facet bake --check` compares with facet's path
// tracer. Parameters keep facet's names: baseColor (linear), metallic, roughness, specular,
// specularTint; clearcoat, sheen, anisotropic and subsurface are not part of this shader.
//
// Assets, as the manifest describes them:
//   u_specular     the cube of specular_l<level>_<face>.exr, level l as mip l (GL_TEXTURE_MAX_LEVEL =
//                  levels − 1, trilinear filtering), roughness of level l = l/(levels − 1)
//   u_dfg          dfg.png or dfg.exr: (cos θv, roughness) → (A, B, E_avg), linear, clamped
//   u_sh[9]        the manifest's "sh" coefficients (radiance), order (0,0) (1,−1) (1,0) (1,1) (2,−2) ...
//   u_levels       the number of prefiltered levels
// Directions are world directions in facet's frame (+y up); the cube is sampled with them as they are.
precision highp float;

uniform samplerCube u_specular;
uniform sampler2D u_dfg;
uniform vec3 u_sh[9];
uniform float u_levels;
uniform vec3 u_camera;

uniform vec3 baseColor;
uniform float metallic;
uniform float roughness;
uniform float specular;
uniform float specularTint;

in vec3 v_position;
in vec3 v_normal;
out vec4 fragColor;

const float kPi = 3.14159265358979;

// Irradiance E(n) from the radiance's SH (Ramamoorthi & Hanrahan 2001): Σ Â_l L_lm Y_lm(n).
vec3 facet_sh_irradiance(vec3 n) {
  vec3 e = 3.14159265 * 0.282094792 * u_sh[0]
         + 2.09439510 * 0.488602512 * (u_sh[1] * n.y + u_sh[2] * n.z + u_sh[3] * n.x)
         + 0.785398163 * (1.092548431 * (u_sh[4] * n.x * n.y + u_sh[5] * n.y * n.z + u_sh[7] * n.x * n.z)
                          + 0.315391565 * u_sh[6] * (3.0 * n.z * n.z - 1.0)
                          + 0.546274215 * u_sh[8] * (n.x * n.x - n.y * n.y));
  return max(e, vec3(0.0));
}

// Kulla & Conty 2017: the multiple-scattering colour F_ms = F_avg² E_avg / (1 − F_avg (1 − E_avg)),
// F_avg = F0 + (1 − F0)/21 (facet/bsdf/energy.h, kulla_conty_colour).
vec3 facet_kulla_conty(vec3 f0, float e_avg) {
  vec3 fa = f0 + (1.0 - f0) / 21.0;
  return fa * fa * e_avg / (1.0 - fa * (1.0 - e_avg));
}

// The prefiltered map is read along the mirror direction bent towards n as the lobe widens
// (Lagarde & de Rousiers 2014; facet's specular_direction).
vec3 facet_specular_direction(vec3 n, vec3 v, float r) {
  vec3 refl = reflect(-v, n);
  float alpha = max(r * r, 1e-4);
  float t = (1.0 - alpha) * (sqrt(1.0 - alpha) + alpha);
  return normalize(mix(n, refl, t));
}

vec3 facet_shade_ibl(vec3 n, vec3 v, vec3 c, float metal, float r, float spec, float tint) {
  float nv = max(dot(n, v), 1e-4);
  r = clamp(r, 0.0, 1.0);
  vec3 dfg = texture(u_dfg, vec2(nv, r)).rgb;
  float a = dfg.r, b = dfg.g, e_avg = dfg.b, e = a + b;
  vec3 pre = textureLod(u_specular, facet_specular_direction(n, v, r), r * (u_levels - 1.0)).rgb;
  vec3 irr = facet_sh_irradiance(n) / kPi;
  float lum = 0.3 * c.r + 0.6 * c.g + 0.1 * c.b;  // the Disney notes' luminance, for the tint
  vec3 ctint = lum > 0.0 ? c / lum : vec3(1.0);
  vec3 f0d = 0.08 * spec * mix(vec3(1.0), ctint, tint);
  // The dielectric: single scattering from the prefiltered map, multiple scattering (cosine-like)
  // from the irradiance, and the diffuse base receiving what the specular layer passes.
  vec3 ms_d = facet_kulla_conty(f0d, e_avg) * (1.0 - e);
  vec3 es_d = f0d * a + b + ms_d;
  vec3 dielectric = pre * (f0d * a + b) + irr * ms_d + irr * c * (1.0 - es_d);
  // The metal: the same specular with F0 = baseColor.
  vec3 ms_m = facet_kulla_conty(c, e_avg) * (1.0 - e);
  vec3 metal_part = pre * (c * a + b) + irr * ms_m;
  return mix(dielectric, metal_part, metal);
}

void main() {
  vec3 n = normalize(v_normal);
  vec3 v = normalize(u_camera - v_position);
  vec3 radiance = facet_shade_ibl(n, v, baseColor, metallic, roughness, specular, specularTint);
  fragColor = vec4(radiance, 1.0);  // linear: tone map and encode to sRGB after
}
