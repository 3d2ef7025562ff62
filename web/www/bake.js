// facet bake viewer (docs/bake.md, "The WebGL2 viewer"): the assets of a `facet bake` folder —
// manifest.json, specular.ktx2 (the cube with its mips), dfg.ktx2 and the folder's own
// facet_ibl.glsl — loaded as an engine loads them and drawn on a roughness × metallic grid of
// spheres. The shading is the bake's shader, compiled as it is: nothing of it is re-typed here.
// This file parses KTX2, uploads textures, builds sphere meshes and shows the linear result
// clamped and sRGB-encoded.
'use strict';

const $ = id => document.getElementById(id);

// A KTX 2.0 file of R16G16B16A16_SFLOAT (vkFormat 97), 2D or cube, by the specification's layout:
// { width, height, faces, levels: [level][face] → Uint16Array of RGBA halves }.
function parseKtx2(buffer, name) {
  const id = [0xAB, 0x4B, 0x54, 0x58, 0x20, 0x32, 0x30, 0xBB, 0x0D, 0x0A, 0x1A, 0x0A];
  const bytes = new Uint8Array(buffer), dv = new DataView(buffer);
  if (bytes.length < 80 || id.some((b, i) => bytes[i] !== b)) throw new Error(`${name}: not a KTX 2.0 file`);
  const u32 = at => dv.getUint32(at, true), u64 = at => Number(dv.getBigUint64(at, true));
  const format = u32(12), width = u32(20), height = u32(24), faces = u32(36), levelCount = u32(40);
  if (format !== 97) throw new Error(`${name}: vkFormat ${format} is not R16G16B16A16_SFLOAT`);
  if (u32(44) !== 0) throw new Error(`${name}: supercompressed`);
  const levels = [];
  for (let l = 0; l < levelCount; ++l) {
    const offset = u64(80 + 24 * l), length = u64(88 + 24 * l);
    const w = Math.max(1, width >> l), h = Math.max(1, height >> l), per = w * h * 4;
    if (length !== per * 2 * faces || offset + length > bytes.length) throw new Error(`${name}: level ${l} out of place`);
    const all = new Uint16Array(buffer.slice(offset, offset + length));
    levels.push(Array.from({ length: faces }, (_, f) => all.subarray(f * per, (f + 1) * per)));
  }
  return { width, height, faces, levels };
}

async function fetchOk(url, kind) {
  const r = await fetch(url);
  if (!r.ok) throw new Error(`${url}: ${r.status} ${r.statusText} (bake one: facet bake MAP --out <this site>/bake)`);
  return kind === 'json' ? r.json() : kind === 'text' ? r.text() : r.arrayBuffer();
}

function compile(gl, type, source, name) {
  const s = gl.createShader(type);
  gl.shaderSource(s, source);
  gl.compileShader(s);
  if (!gl.getShaderParameter(s, gl.COMPILE_STATUS)) throw new Error(`${name}: ${gl.getShaderInfoLog(s)}`);
  return s;
}
function link(gl, vs, fs, name) {
  const p = gl.createProgram();
  gl.attachShader(p, vs); gl.attachShader(p, fs); gl.linkProgram(p);
  if (!gl.getProgramParameter(p, gl.LINK_STATUS)) throw new Error(`${name}: ${gl.getProgramInfoLog(p)}`);
  return p;
}

// A unit UV sphere: positions (= normals) and triangle indices.
function sphereMesh(rings, segments) {
  const pos = [], idx = [];
  for (let i = 0; i <= rings; ++i) {
    const t = Math.PI * i / rings;
    for (let j = 0; j <= segments; ++j) {
      const p = 2 * Math.PI * j / segments;
      pos.push(Math.sin(t) * Math.cos(p), Math.cos(t), Math.sin(t) * Math.sin(p));
    }
  }
  for (let i = 0; i < rings; ++i)
    for (let j = 0; j < segments; ++j) {
      const a = i * (segments + 1) + j, b = a + segments + 1;
      idx.push(a, b, a + 1, a + 1, b, b + 1);
    }
  return { pos: new Float32Array(pos), idx: new Uint16Array(idx) };
}

const SPHERE_VS = `#version 300 es
in vec3 a_position;
uniform vec3 u_center;
uniform float u_radius;
uniform mat4 u_view_proj;
out vec3 v_position;
out vec3 v_normal;
void main() {
  v_position = u_center + u_radius * a_position;
  v_normal = a_position;
  gl_Position = u_view_proj * vec4(v_position, 1.0);
}`;
// The background: the cube's level 0 along each pixel's view ray; the result of both passes,
// clamped and sRGB-encoded for the screen.
const QUAD_VS = `#version 300 es
out vec2 v_ndc;
void main() {
  vec2 p = vec2(float((gl_VertexID & 1) << 2), float((gl_VertexID & 2) << 1)) - 1.0;
  v_ndc = p;
  gl_Position = vec4(p, 0.0, 1.0);
}`;
const BACKGROUND_FS = `#version 300 es
precision highp float;
in vec2 v_ndc;
uniform samplerCube u_specular;
uniform vec2 u_film;  // the film's half extent at distance 1: (aspect · tan(fov/2), tan(fov/2))
out vec4 fragColor;
void main() {  // the camera looks down −z with y up: a pixel's ray is (ndc · film, −1), unrotated
  fragColor = vec4(textureLod(u_specular, normalize(vec3(v_ndc * u_film, -1.0)), 0.0).rgb, 1.0);
}`;
const DISPLAY_FS = `#version 300 es
precision highp float;
in vec2 v_ndc;
uniform sampler2D u_image;
out vec4 fragColor;
void main() {
  vec3 c = clamp(texture(u_image, v_ndc * 0.5 + 0.5).rgb, 0.0, 1.0);
  vec3 s = mix(12.92 * c, 1.055 * pow(c, vec3(1.0 / 2.4)) - 0.055, step(vec3(0.0031308), c));
  fragColor = vec4(s, 1.0);
}`;

// A perspective camera at (0, 0, 9) looking down −z, y up (facet's frame: the cube is sampled with
// world directions as they are), FOV_DEG vertical.
const FOV_DEG = 21;
function viewProj(aspect) {
  const f = 1 / Math.tan(0.5 * FOV_DEG * Math.PI / 180), near = 1, far = 30, eye = 9;
  const p = [f / aspect, 0, 0, 0, 0, f, 0, 0, 0, 0, (far + near) / (near - far), -1, 0, 0, 2 * far * near / (near - far), 0];
  p[14] += p[10] * -eye; p[15] += p[11] * -eye;  // × translate(0, 0, −eye), column-major
  return new Float32Array(p);
}

const ROUGHNESS = [0, 0.25, 0.5, 0.75, 1], METALLIC = [0, 1];

async function main() {
  const dir = new URLSearchParams(location.search).get('dir') || 'bake';
  const t0 = performance.now();
  const manifest = await fetchOk(`${dir}/manifest.json`, 'json');
  if (!manifest.ktx2 || !manifest.shader) throw new Error(`${dir}/manifest.json names no KTX2 files or shader: bake it again with this facet`);
  const [specBuf, dfgBuf, shader] = await Promise.all([fetchOk(`${dir}/${manifest.ktx2.specular}`), fetchOk(`${dir}/${manifest.ktx2.dfg}`),
                                                       fetchOk(`${dir}/${manifest.shader}`, 'text')]);
  const spec = parseKtx2(specBuf, manifest.ktx2.specular), dfg = parseKtx2(dfgBuf, manifest.ktx2.dfg);
  if (spec.faces !== 6 || spec.levels.length !== manifest.specular.levels.length) throw new Error(`${manifest.ktx2.specular}: not the manifest's cube`);
  const canvas = $('view');
  const gl = canvas.getContext('webgl2', { antialias: false, preserveDrawingBuffer: true });
  if (!gl) throw new Error('this browser has no WebGL2');
  if (!gl.getExtension('EXT_color_buffer_float')) throw new Error('this browser cannot render to float textures (EXT_color_buffer_float)');
  // The cube: mip l = level l, half float, trilinear, as the shader's header asks.
  const cube = gl.createTexture();
  gl.bindTexture(gl.TEXTURE_CUBE_MAP, cube);
  spec.levels.forEach((faces, l) => faces.forEach((data, f) => {
    const s = Math.max(1, spec.width >> l);
    gl.texImage2D(gl.TEXTURE_CUBE_MAP_POSITIVE_X + f, l, gl.RGBA16F, s, s, 0, gl.RGBA, gl.HALF_FLOAT, data);
  }));
  gl.texParameteri(gl.TEXTURE_CUBE_MAP, gl.TEXTURE_MAX_LEVEL, spec.levels.length - 1);
  gl.texParameteri(gl.TEXTURE_CUBE_MAP, gl.TEXTURE_MIN_FILTER, gl.LINEAR_MIPMAP_LINEAR);
  gl.texParameteri(gl.TEXTURE_CUBE_MAP, gl.TEXTURE_MAG_FILTER, gl.LINEAR);
  const lut = gl.createTexture();
  gl.bindTexture(gl.TEXTURE_2D, lut);
  gl.texImage2D(gl.TEXTURE_2D, 0, gl.RGBA16F, dfg.width, dfg.height, 0, gl.RGBA, gl.HALF_FLOAT, dfg.levels[0][0]);
  for (const [k, v] of [[gl.TEXTURE_MIN_FILTER, gl.LINEAR], [gl.TEXTURE_MAG_FILTER, gl.LINEAR], [gl.TEXTURE_WRAP_S, gl.CLAMP_TO_EDGE],
                        [gl.TEXTURE_WRAP_T, gl.CLAMP_TO_EDGE]]) gl.texParameteri(gl.TEXTURE_2D, k, v);
  const sphereProgram = link(gl, compile(gl, gl.VERTEX_SHADER, SPHERE_VS, 'sphere.vert'), compile(gl, gl.FRAGMENT_SHADER, shader, `${dir}/${manifest.shader}`), 'facet_ibl');
  const quad = compile(gl, gl.VERTEX_SHADER, QUAD_VS, 'quad.vert');
  const backgroundProgram = link(gl, quad, compile(gl, gl.FRAGMENT_SHADER, BACKGROUND_FS, 'background.frag'), 'background');
  const displayProgram = link(gl, quad, compile(gl, gl.FRAGMENT_SHADER, DISPLAY_FS, 'display.frag'), 'display');
  // The linear image in an RGBA16F target with depth, then to the screen.
  const W = canvas.width, H = canvas.height;
  const target = gl.createTexture();
  gl.bindTexture(gl.TEXTURE_2D, target);
  gl.texImage2D(gl.TEXTURE_2D, 0, gl.RGBA16F, W, H, 0, gl.RGBA, gl.HALF_FLOAT, null);
  gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MIN_FILTER, gl.NEAREST);
  gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MAG_FILTER, gl.NEAREST);
  const depth = gl.createRenderbuffer();
  gl.bindRenderbuffer(gl.RENDERBUFFER, depth);
  gl.renderbufferStorage(gl.RENDERBUFFER, gl.DEPTH_COMPONENT24, W, H);
  const fbo = gl.createFramebuffer();
  gl.bindFramebuffer(gl.FRAMEBUFFER, fbo);
  gl.framebufferTexture2D(gl.FRAMEBUFFER, gl.COLOR_ATTACHMENT0, gl.TEXTURE_2D, target, 0);
  gl.framebufferRenderbuffer(gl.FRAMEBUFFER, gl.DEPTH_ATTACHMENT, gl.RENDERBUFFER, depth);
  if (gl.checkFramebufferStatus(gl.FRAMEBUFFER) !== gl.FRAMEBUFFER_COMPLETE) throw new Error('the float framebuffer is incomplete');
  gl.viewport(0, 0, W, H);
  const vp = viewProj(W / H);
  gl.activeTexture(gl.TEXTURE0); gl.bindTexture(gl.TEXTURE_CUBE_MAP, cube);
  gl.activeTexture(gl.TEXTURE1); gl.bindTexture(gl.TEXTURE_2D, lut);
  gl.useProgram(backgroundProgram);
  gl.uniform1i(gl.getUniformLocation(backgroundProgram, 'u_specular'), 0);
  const tanHalf = Math.tan(0.5 * FOV_DEG * Math.PI / 180);
  gl.uniform2f(gl.getUniformLocation(backgroundProgram, 'u_film'), tanHalf * W / H, tanHalf);
  gl.disable(gl.DEPTH_TEST);
  gl.drawArrays(gl.TRIANGLES, 0, 3);
  const mesh = sphereMesh(48, 96);
  const vao = gl.createVertexArray();
  gl.bindVertexArray(vao);
  const vb = gl.createBuffer();
  gl.bindBuffer(gl.ARRAY_BUFFER, vb); gl.bufferData(gl.ARRAY_BUFFER, mesh.pos, gl.STATIC_DRAW);
  const ib = gl.createBuffer();
  gl.bindBuffer(gl.ELEMENT_ARRAY_BUFFER, ib); gl.bufferData(gl.ELEMENT_ARRAY_BUFFER, mesh.idx, gl.STATIC_DRAW);
  const loc = gl.getAttribLocation(sphereProgram, 'a_position');
  gl.enableVertexAttribArray(loc);
  gl.vertexAttribPointer(loc, 3, gl.FLOAT, false, 0, 0);
  gl.useProgram(sphereProgram);
  const u = name => gl.getUniformLocation(sphereProgram, name);
  gl.uniform1i(u('u_specular'), 0);
  gl.uniform1i(u('u_dfg'), 1);
  gl.uniform3fv(u('u_sh'), new Float32Array(manifest.sh.coefficients.flat()));
  gl.uniform1f(u('u_levels'), spec.levels.length);
  gl.uniform3f(u('u_camera'), 0, 0, 9);
  gl.uniformMatrix4fv(u('u_view_proj'), false, vp);
  gl.uniform1f(u("u_radius"), 0.46);
  gl.uniform3f(u('baseColor'), 0.9, 0.7, 0.4);
  gl.uniform1f(u('specular'), 0.5);
  gl.uniform1f(u('specularTint'), 0);
  gl.enable(gl.DEPTH_TEST);
  gl.clear(gl.DEPTH_BUFFER_BIT);
  const centres = [];
  METALLIC.forEach((m, row) => ROUGHNESS.forEach((r, col) => {
    const c = [(col - 2) * 1.0, (0.5 - row) * 1.0, 0];
    gl.uniform3fv(u('u_center'), c);
    gl.uniform1f(u('metallic'), m);
    gl.uniform1f(u('roughness'), r);
    gl.drawElements(gl.TRIANGLES, mesh.idx.length, gl.UNSIGNED_SHORT, 0);
    centres.push({ roughness: r, metallic: m, center: c });
  }));
  // The linear values at each sphere's centre (n = v), before the display encoding.
  for (const s of centres) {
    const p = [s.center[0], s.center[1], 0.46, 1], x = [0, 1, 2, 3].map(i => vp[i] * p[0] + vp[4 + i] * p[1] + vp[8 + i] * p[2] + vp[12 + i]);
    const px = Math.round((x[0] / x[3] * 0.5 + 0.5) * W), py = Math.round((x[1] / x[3] * 0.5 + 0.5) * H);
    const out = new Float32Array(4);
    gl.readPixels(px, py, 1, 1, gl.RGBA, gl.FLOAT, out);
    s.linear = Array.from(out.slice(0, 3));
  }
  gl.bindFramebuffer(gl.FRAMEBUFFER, null);
  gl.viewport(0, 0, W, H);
  gl.disable(gl.DEPTH_TEST);
  gl.useProgram(displayProgram);
  gl.activeTexture(gl.TEXTURE2); gl.bindTexture(gl.TEXTURE_2D, target);
  gl.uniform1i(gl.getUniformLocation(displayProgram, 'u_image'), 2);
  gl.drawArrays(gl.TRIANGLES, 0, 3);
  const ms = performance.now() - t0;
  $('status').textContent = `${dir}: ${spec.levels.length} levels from ${spec.width}-px faces, drawn in ${ms.toFixed(0)} ms`;
  $('info').textContent = `source ${manifest.source}; shader ${dir}/${manifest.shader}; linear result clamped to 1 and sRGB-encoded for the screen`;
  return { dir, levels: spec.levels.length, size: spec.width, faces: spec.faces, dfg: dfg.width, centres, error: gl.getError() };
}

main().then(result => {
  if (!new URLSearchParams(location.search).has('selftest')) return;
  // Distinct colours of the shown picture: a blank or uniform canvas fails.
  const c = $('view'), gl = c.getContext('webgl2'), px = new Uint8Array(c.width * c.height * 4);
  gl.readPixels(0, 0, c.width, c.height, gl.RGBA, gl.UNSIGNED_BYTE, px);
  const seen = new Set();
  for (let i = 0; i < px.length; i += 4 * 7) seen.add((px[i] << 16) | (px[i + 1] << 8) | px[i + 2]);
  result.colours = seen.size;
  const pre = document.createElement('pre');
  pre.id = 'selftest';
  pre.textContent = JSON.stringify(Object.assign({ ok: true }, result));
  document.body.appendChild(pre);
}).catch(e => {
  $('error').textContent = e.message;
  $('status').textContent = 'failed';
  if (new URLSearchParams(location.search).has('selftest')) {
    const pre = document.createElement('pre');
    pre.id = 'selftest';
    pre.textContent = JSON.stringify({ ok: false, error: e.message });
    document.body.appendChild(pre);
  }
});
