// facet BRDF explorer (docs/explorer.md). Every number drawn here comes from facet's own C++
// compiled to WebAssembly (web/explorer_api.cpp): materials are parsed by the library's material
// parser, the views' numbers are its plot *_data functions, the slice's colours its slice_display
// and colour map. This file only lays out controls and draws lines — and runs a `.brdf` file's
// GLSL, as the module hands it over, in WebGL2 (brdfGlsl).
'use strict';

// Each model's controls come from the library's own field lists — fx_disney_params (the Disney
// parameters and every field the batch doors take besides them: transmission, thin, glTF's sheen
// layer) and fx_openpbr_params — read at start: [{name, color, flag, min, max, default}]. A row of
// PARAMS is [key, label, min, max, step, kind]: kind 'flag' (a checkbox), 'channel' (key_r, _g, _b
// of a colour, under a colour picker) or 'scalar'.
let PARAMS = [], OPENPBR_PARAMS = [];
let DISNEY_LIST = [], OPENPBR_LIST = [];
let openpbrDefaults = {};
function paramsOf(m) { return m.model === 'openpbr' ? OPENPBR_PARAMS : PARAMS; }
function listOf(m) { return m.model === 'openpbr' ? OPENPBR_LIST : DISNEY_LIST; }
function defaultsOf(model) { return model === 'openpbr' ? openpbrDefaults : defaults; }
// A field list as control rows and their defaults.
function controlsOf(list) {
  const rows = [], dflt = {};
  for (const q of list) {
    const step = q.max - q.min > 10 ? 1 : 0.01;
    if (q.color) ['r', 'g', 'b'].forEach((ch, c) => {
      rows.push([`${q.name}_${ch}`, ch, q.min, q.max, step, 'channel']);
      dflt[`${q.name}_${ch}`] = q.default[c];
    });
    else {
      rows.push([q.name, q.name, q.min, q.max, q.flag ? 1 : step, q.flag ? 'flag' : 'scalar']);
      dflt[q.name] = Number(q.default[0]);
    }
  }
  return [rows, dflt];
}
// Display sRGB for the colour picker (the sliders hold linear values, as the library does).
const srgbOf = x => { x = Math.min(1, Math.max(0, x)); return x <= 0.0031308 ? 12.92 * x : 1.055 * Math.pow(x, 1 / 2.4) - 0.055; };
const linearOf = v => (v <= 0.04045 ? v / 12.92 : Math.pow((v + 0.055) / 1.055, 2.4));
function hexOf(r, g, b) { return '#' + [r, g, b].map(x => Math.round(srgbOf(x) * 255).toString(16).padStart(2, '0')).join(''); }
const COLOURS = ['#6cb6ff', '#ff9e64', '#9ece6a', '#f7768e', '#bb9af7', '#e0af68', '#7dcfff', '#c0caf5'];
const MAX_MATERIALS = 8;

let M = null;           // the WebAssembly module
let api = null;         // its wrapped functions
let defaults = null;    // the library's default Disney material (fx_disney_params' defaults)
const state = {
  materials: [],        // {name, model, params} or {name, kind: 'merl' | 'json' | 'brdf', ...}
  selected: 0,
  view: { thetaI: 45, polarLog: false, exposure: 0, gamma: 2.2, sliceLog: false, white: false, elevation: 25, azimuth: -60,
          sphereEnv: 'light', light: 3, lightTheta: 45, sphereExposure: 0, spp: 256 },
};
const lastData = {};    // the numbers behind each view, for CSV export

function $(id) { return document.getElementById(id); }
function setStatus(text) { $('status').textContent = text; }
function showError(text) { $('error').textContent = text || ''; }

// ---- the module ------------------------------------------------------------------------------

// A `.brdf` file's GLSL on the GPU (or the browser's software WebGL2), for the module: fx_set_brdf
// passes each slot's fragment shader — the file's desktop GLSL translated to GLSL ES 3.00 by the
// library (bsdf/glsl_es.h, GlslBrdf::webgl_source) — with its parameters' values, and every batch
// of direction pairs its FileBrdf evaluates comes here, synchronously: one fragment per pair, V and
// L read from two RGB32F textures, f rendered into an RGBA32F target (EXT_color_buffer_float) and
// read back with readPixels into the module's heap. Programs are kept by source, so a slider move
// only changes uniforms.
const brdfGlsl = (() => {
  const W = 1024, MAX_ROWS = 1024;  // a draw is at most W × MAX_ROWS pairs
  let gl = null, vs = null, fbo = null, textures = null, why = '';
  const programs = new Map(), slots = [];
  function init() {
    if (gl || why) return why;
    const c = document.createElement('canvas');
    c.width = c.height = 1;
    const g = c.getContext('webgl2', { antialias: false, depth: false, stencil: false });
    if (!g) return (why = 'this browser has no WebGL2: .brdf files cannot be evaluated');
    if (!g.getExtension('EXT_color_buffer_float')) return (why = 'this browser cannot render to float textures (EXT_color_buffer_float)');
    gl = g;
    vs = gl.createShader(gl.VERTEX_SHADER);  // one triangle over the target
    gl.shaderSource(vs, '#version 300 es\nvoid main() {\n  vec2 p = vec2(float((gl_VertexID & 1) << 2), float((gl_VertexID & 2) << 1));\n' +
                        '  gl_Position = vec4(p - 1.0, 0.0, 1.0);\n}\n');
    gl.compileShader(vs);
    fbo = gl.createFramebuffer();
    textures = [0, 1, 2].map(() => {
      const t = gl.createTexture();
      gl.bindTexture(gl.TEXTURE_2D, t);
      gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MIN_FILTER, gl.NEAREST);
      gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MAG_FILTER, gl.NEAREST);
      return t;
    });
    return '';
  }
  function program(slot, source, uniforms) {
    const err = init();
    if (err) return err;
    let p = programs.get(source);
    if (!p) {
      const fs = gl.createShader(gl.FRAGMENT_SHADER);
      gl.shaderSource(fs, source);
      gl.compileShader(fs);
      if (!gl.getShaderParameter(fs, gl.COMPILE_STATUS)) {
        const log = gl.getShaderInfoLog(fs) || 'the shader does not compile';
        gl.deleteShader(fs);
        return log;
      }
      p = gl.createProgram();
      gl.attachShader(p, vs); gl.attachShader(p, fs); gl.linkProgram(p);
      if (!gl.getProgramParameter(p, gl.LINK_STATUS)) return gl.getProgramInfoLog(p) || 'the shader does not link';
      programs.set(source, p);
    }
    slots[slot] = { program: p, uniforms };
    return '';
  }
  function input(unit, data, w, rows) {
    gl.activeTexture(gl.TEXTURE0 + unit);
    gl.bindTexture(gl.TEXTURE_2D, textures[unit]);
    gl.texImage2D(gl.TEXTURE_2D, 0, gl.RGB32F, w, rows, 0, gl.RGB, gl.FLOAT, data);
  }
  function evaluate(slot, wo, wi, n, out) {
    const s = slots[slot];
    if (!s || !gl) return false;
    gl.useProgram(s.program);
    for (const u of s.uniforms) {
      const loc = gl.getUniformLocation(s.program, u.name);
      if (!loc) continue;  // unused by the shader
      if (u.type === 'float') gl.uniform1f(loc, u.value[0]);
      else if (u.type === 'bool') gl.uniform1i(loc, u.value[0] ? 1 : 0);
      else gl.uniform3f(loc, u.value[0], u.value[1], u.value[2]);
    }
    gl.uniform1i(gl.getUniformLocation(s.program, 'facet_wo'), 0);
    gl.uniform1i(gl.getUniformLocation(s.program, 'facet_wi'), 1);
    gl.bindFramebuffer(gl.FRAMEBUFFER, fbo);
    for (let start = 0; start < n; start += W * MAX_ROWS) {
      const m = Math.min(n - start, W * MAX_ROWS), w = Math.min(m, W), rows = Math.ceil(m / w);
      const a = new Float32Array(3 * w * rows), b = new Float32Array(3 * w * rows);
      a.set(wo.subarray(3 * start, 3 * (start + m))); b.set(wi.subarray(3 * start, 3 * (start + m)));
      input(0, a, w, rows); input(1, b, w, rows);
      gl.activeTexture(gl.TEXTURE2);
      gl.bindTexture(gl.TEXTURE_2D, textures[2]);
      gl.texImage2D(gl.TEXTURE_2D, 0, gl.RGBA32F, w, rows, 0, gl.RGBA, gl.FLOAT, null);
      gl.framebufferTexture2D(gl.FRAMEBUFFER, gl.COLOR_ATTACHMENT0, gl.TEXTURE_2D, textures[2], 0);
      if (gl.checkFramebufferStatus(gl.FRAMEBUFFER) !== gl.FRAMEBUFFER_COMPLETE) return false;
      gl.viewport(0, 0, w, rows);
      gl.drawArrays(gl.TRIANGLES, 0, 3);
      const px = new Float32Array(4 * w * rows);
      gl.readPixels(0, 0, w, rows, gl.RGBA, gl.FLOAT, px);
      for (let k = 0; k < m; ++k) {
        out[3 * (start + k)] = px[4 * k]; out[3 * (start + k) + 1] = px[4 * k + 1]; out[3 * (start + k) + 2] = px[4 * k + 2];
      }
    }
    gl.bindFramebuffer(gl.FRAMEBUFFER, null);
    return gl.getError() === gl.NO_ERROR;
  }
  return { program, eval: evaluate };
})();

function wrap() {
  const s = (name, args) => M.cwrap(name, 'string', args);
  return {
    version: s('fx_version', []),
    setInline: s('fx_set_inline', ['number', 'string']),
    setJson: s('fx_set_json', ['number', 'string', 'string']),
    setMerl: s('fx_set_merl', ['number', 'string', 'string']),
    setBrdf: s('fx_set_brdf', ['number', 'string', 'string', 'string']),
    brdfParams: s('fx_brdf_params', ['number']),
    brdfTable: s('fx_brdf_table', ['number', 'string']),
    batchSlot: s('fx_batch_slot', ['string', 'string', 'string', 'number']),
    materialJson: s('fx_material_json', ['number']),
    transmissive: M.cwrap('fx_transmissive', 'number', ['number']),
    batch: s('fx_batch', ['string', 'string', 'string']),
    openpbrParams: s('fx_openpbr_params', []),
    disneyParams: s('fx_disney_params', []),
    text: s('fx_text', []),
    polar: s('fx_polar', ['number', 'number', 'number', 'number']),
    sliceRgba: s('fx_slice_rgba', ['number', 'number', 'number', 'number', 'number', 'number']),
    albedo: s('fx_albedo', ['number', 'number', 'number', 'number']),
    terms: s('fx_terms', ['number', 'number']),
    lobe: s('fx_lobe', ['number', 'number', 'number']),
    sphereRgba: s('fx_sphere_rgba', ['number', 'number', 'number', 'number', 'number', 'number']),
  };
}

// The last result's rows × cols doubles, copied out of the heap.
function table() {
  const rows = M._fx_rows(), cols = M._fx_cols(), ptr = M._fx_data() / 8;
  const flat = M.HEAPF64.slice(ptr, ptr + rows * cols);
  const out = [];
  for (let r = 0; r < rows; ++r) out.push(flat.subarray(r * cols, (r + 1) * cols));
  return out;
}

function check(err) { if (err) throw new Error(err); }

// The inline text of a material: the CLI's own syntax, parsed by the library; a colour as r/g/b.
function inlineOf(m) {
  const p = m.params;
  return [`model=${m.model}`].concat(listOf(m).map(q => q.color ? `${q.name}=${p[q.name + '_r']}/${p[q.name + '_g']}/${p[q.name + '_b']}`
                                                                 : `${q.name}=${p[q.name]}`)).join(',');
}

// Puts material i into module slot i; returns an error message or ''.
function upload(i) {
  const m = state.materials[i];
  if (m.kind === 'merl') return api.setMerl(i, m.path, m.name);
  if (m.kind === 'json') return api.setJson(i, m.text, m.name);
  if (m.kind === 'brdf') return api.setBrdf(i, m.path, m.name, Object.entries(m.values).map(([k, v]) => `${k}=${v}`).join('\n'));
  return api.setInline(i, inlineOf(m));
}

// ---- drawing ---------------------------------------------------------------------------------

// The views' canvases hold as many pixels as they are shown with (CSS pixels, keeping the aspect
// of their HTML size), so that their 11-pixel text is 11 pixels on the screen at any window width
// (a 560-pixel canvas shown 290 wide drew it at 5.7).
const FONT_PX = 11;
const VIEW_IDS = ['polar', 'slice', 'lobe', 'albedo', 'terms'];
function fitCanvases() {
  for (const id of VIEW_IDS) {
    const c = $(id);
    if (!c.dataset.aspect) c.dataset.aspect = String(c.height / c.width);
    const w = Math.round(c.clientWidth);
    if (!w) continue;
    const h = Math.round(w * Number(c.dataset.aspect));
    if (c.width !== w || c.height !== h) { c.width = w; c.height = h; }
  }
}

function clear(ctx) {
  ctx.setTransform(1, 0, 0, 1, 0, 0);
  ctx.fillStyle = '#111';
  ctx.fillRect(0, 0, ctx.canvas.width, ctx.canvas.height);
  ctx.font = `${FONT_PX}px system-ui, sans-serif`;
}

// Axes for a line chart over [x0, x1] × [y0, y1] in the box b; returns the mapping.
function axes(ctx, b, x0, x1, y0, y1, xticks, yticks, log) {
  const X = x => b.x + (x - x0) / (x1 - x0) * b.w;
  const Y = y => b.y + b.h - ((log ? Math.log10(Math.max(y, 1e-12)) : y) - y0) / (y1 - y0) * b.h;
  ctx.strokeStyle = '#444'; ctx.fillStyle = '#999'; ctx.lineWidth = 1;
  ctx.strokeRect(b.x, b.y, b.w, b.h);
  for (const t of xticks) { ctx.fillText(String(t), X(t) - 6, b.y + b.h + 13); }
  for (const t of yticks) {
    const y = b.y + b.h - (t - y0) / (y1 - y0) * b.h;
    ctx.fillText(log ? `1e${t}` : String(t), b.x - 30, y + 4);
    ctx.beginPath(); ctx.moveTo(b.x, y); ctx.lineTo(b.x + 4, y); ctx.stroke();
  }
  return { X, Y };
}

function line(ctx, pts, colour, dash) {
  ctx.strokeStyle = colour; ctx.lineWidth = 1.6; ctx.setLineDash(dash || []);
  ctx.beginPath();
  let pen = false;
  for (const [x, y] of pts) {
    if (!isFinite(x) || !isFinite(y)) { pen = false; continue; }
    if (pen) ctx.lineTo(x, y); else ctx.moveTo(x, y);
    pen = true;
  }
  ctx.stroke(); ctx.setLineDash([]);
}

function drawPolar() {
  const ctx = $('polar').getContext('2d');
  clear(ctx);
  const W = ctx.canvas.width, H = ctx.canvas.height, v = state.view;
  // The upper half of the plane of incidence, or the whole circle when a material transmits.
  const full = state.materials.some((m, i) => api.transmissive(i));
  const cx = W / 2, cy = full ? H / 2 : H - 24, R = full ? H / 2 - 16 : Math.min(W / 2 - 20, H - 40);
  const curves = [];
  let vmax = 0, vmin = Infinity;
  state.materials.forEach((m, i) => {
    check(api.polar(i, v.thetaI, 0.5, 0));
    const rows = table();
    curves.push(rows);
    for (const r of rows) { vmax = Math.max(vmax, r[13]); if (r[13] > 0) vmin = Math.min(vmin, r[13]); }
  });
  lastData.polar = { columns: 'material,theta_deg,value_lum', rows: curves.flatMap((rows, i) => rows.map(r => [i, r[0], r[13]])) };
  const logTop = Math.log10(Math.max(vmax, 1e-6)), logBottom = logTop - 4;
  const radius = val => v.polarLog ? Math.max(0, (Math.log10(Math.max(val, 1e-12)) - logBottom) / (logTop - logBottom)) * R
                                   : val / Math.max(vmax, 1e-12) * R;
  ctx.strokeStyle = '#333';
  for (let k = 1; k <= 4; ++k) { ctx.beginPath(); ctx.arc(cx, cy, R * k / 4, full ? 0 : Math.PI, 2 * Math.PI); ctx.stroke(); }
  ctx.beginPath(); ctx.moveTo(cx - R, cy); ctx.lineTo(cx + R, cy); ctx.stroke();
  // wi and its mirror direction (the plot's θ is wo's angle from the normal, wi on the left).
  const t = v.thetaI * Math.PI / 180;
  ctx.strokeStyle = '#aaa'; ctx.setLineDash([4, 3]);
  ctx.beginPath(); ctx.moveTo(cx, cy); ctx.lineTo(cx - R * Math.sin(t), cy - R * Math.cos(t)); ctx.stroke();
  ctx.strokeStyle = '#666';
  ctx.beginPath(); ctx.moveTo(cx, cy); ctx.lineTo(cx + R * Math.sin(t), cy - R * Math.cos(t)); ctx.stroke();
  ctx.setLineDash([]);
  curves.forEach((rows, i) => {
    const pts = rows.map(r => {
      const th = r[0] * Math.PI / 180, rr = radius(r[13]);
      return [cx + rr * Math.sin(th), cy - rr * Math.cos(th)];
    });
    line(ctx, pts, COLOURS[i]);
  });
  ctx.fillStyle = '#999';
  ctx.fillText(v.polarLog ? `log, 4 decades below ${vmax.toPrecision(3)}` : `max f = ${vmax.toPrecision(3)} 1/sr`, 8, 14);
  ctx.fillText('wi', cx - (R + 10) * Math.sin(t) - 6, cy - (R + 10) * Math.cos(t));
}

function drawSlice() {
  const canvas = $('slice'), ctx = canvas.getContext('2d'), v = state.view, i = state.selected;
  const n = 90;
  check(api.sliceRgba(i, 90, n, v.exposure, v.gamma, v.sliceLog ? 1 : 0));
  const ptr = M._fx_bytes();
  const img = new ImageData(new Uint8ClampedArray(M.HEAPU8.slice(ptr, ptr + n * n * 4)), n, n);
  const tmp = document.createElement('canvas');
  tmp.width = tmp.height = n;
  tmp.getContext('2d').putImageData(img, 0, 0);
  const bar = JSON.parse(api.text());  // the colour bar plot_slice draws: its colours and labels
  clear(ctx);
  const BW = 52, side = Math.min(canvas.width - 20 - BW, canvas.height - 20);
  ctx.imageSmoothingEnabled = false;
  ctx.drawImage(tmp, 20, 0, side, side);
  ctx.fillStyle = '#999';
  ctx.fillText('θh →', 20 + side - 34, side + 14);
  ctx.save(); ctx.translate(12, 40); ctx.rotate(-Math.PI / 2); ctx.fillText('θd →', -20, 0); ctx.restore();
  const bx = 20 + side + 8, bh = side;
  bar.bar.forEach((c, k) => {
    ctx.fillStyle = `rgb(${c[0]},${c[1]},${c[2]})`;
    ctx.fillRect(bx, bh * (1 - (k + 1) / bar.bar.length), 10, bh / bar.bar.length + 0.5);
  });
  ctx.strokeStyle = '#666'; ctx.strokeRect(bx, 0, 10, bh);
  ctx.fillStyle = '#bbb';
  for (const [t, label] of bar.ticks) {
    const y = bh * (1 - t);
    ctx.fillRect(bx + 10, y - 0.5, 4, 1);
    ctx.fillText(label, bx + 16, Math.min(bh - 2, Math.max(FONT_PX, y + 4)));
  }
  ctx.fillText('f (1/sr)', bx - 4, bh + 14);
}

// The lobes of every material: lobe_data's surface f·wo over the sphere of wo (the upper half for a
// BRDF), all scaled by the largest f so that their sizes compare, under an orbit camera. WebGL2
// draws the surfaces (the selected material opaque, the others translucent over it, flat-shaded
// from the surface's own derivatives) into an offscreen canvas; the horizon circle, the normal, wi
// and the labels are drawn over it in 2D, as `facet plot lobe` draws them. Without WebGL2, the
// selected lobe alone is drawn in 2D as back-to-front shaded quads.
const LOBE_RES = 24;
const lobeGl = { canvas: null, gl: null, program: null, buffer: null, tried: false, used: false };

function lobeCamera(W, H) {
  const v = state.view;
  const el = v.elevation * Math.PI / 180, az = v.azimuth * Math.PI / 180;
  const fwd = [Math.cos(el) * Math.cos(az), Math.cos(el) * Math.sin(az), Math.sin(el)];
  const cross = (a, b) => [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]];
  const norm = a => { const l = Math.hypot(a[0], a[1], a[2]) || 1; return [a[0] / l, a[1] / l, a[2] / l]; };
  const dot = (a, b) => a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
  const right = norm(cross([0, 0, 1], fwd)), up = cross(fwd, right);
  const scale = Math.min(W, H) * 0.4, cx = W / 2, cy = H * 0.62;
  const proj = p => [cx + scale * dot(p, right), cy - scale * dot(p, up), dot(p, fwd)];
  const light = norm([fwd[0] + 0.6 * up[0] - 0.4 * right[0], fwd[1] + 0.6 * up[1] - 0.4 * right[1], fwd[2] + 0.6 * up[2] - 0.4 * right[2]]);
  return { fwd, right, up, scale, cx, cy, proj, light, cross, norm, dot };
}

function lobeContext(W, H) {
  if (!lobeGl.tried) {
    lobeGl.tried = true;
    const canvas = document.createElement('canvas');
    const gl = canvas.getContext('webgl2', { antialias: true, premultipliedAlpha: false, preserveDrawingBuffer: true });
    if (gl) {
      const shader = (type, src) => {
        const sh = gl.createShader(type);
        gl.shaderSource(sh, src); gl.compileShader(sh);
        if (!gl.getShaderParameter(sh, gl.COMPILE_STATUS)) throw new Error(gl.getShaderInfoLog(sh));
        return sh;
      };
      const program = gl.createProgram();
      gl.attachShader(program, shader(gl.VERTEX_SHADER, `#version 300 es
        in vec3 p; uniform vec3 right, up, fwd; uniform vec2 scale, centre; out vec3 world;
        void main() {
          world = p;
          gl_Position = vec4(centre.x + scale.x * dot(p, right), centre.y + scale.y * dot(p, up), -0.4 * dot(p, fwd), 1.0);
        }`));
      gl.attachShader(program, shader(gl.FRAGMENT_SHADER, `#version 300 es
        precision highp float; in vec3 world; uniform vec3 light; uniform vec4 colour; out vec4 outColour;
        void main() {
          vec3 n = normalize(cross(dFdx(world), dFdy(world)));
          outColour = vec4(colour.rgb * (0.25 + 0.75 * abs(dot(n, light))), colour.a);
        }`));
      gl.linkProgram(program);
      if (!gl.getProgramParameter(program, gl.LINK_STATUS)) throw new Error(gl.getProgramInfoLog(program));
      Object.assign(lobeGl, { canvas, gl, program, buffer: gl.createBuffer() });
    }
  }
  if (lobeGl.gl && (lobeGl.canvas.width !== W || lobeGl.canvas.height !== H)) { lobeGl.canvas.width = W; lobeGl.canvas.height = H; }
  return lobeGl.gl;
}

// Triangles of one lobe's grid (nt × np points of lobe_data), positions scaled by 1/vmax.
function lobeTriangles(rows, vmax) {
  const np = 2 * LOBE_RES + 1, nt = rows.length / np;
  const out = new Float32Array((nt - 1) * (np - 1) * 18);
  let k = 0;
  const put = r => { const s = r[11] / vmax; out[k++] = r[2] * s; out[k++] = r[3] * s; out[k++] = r[4] * s; };
  for (let a = 0; a + 1 < nt; ++a)
    for (let b = 0; b + 1 < np; ++b) {
      const q = [rows[a * np + b], rows[a * np + b + 1], rows[(a + 1) * np + b + 1], rows[(a + 1) * np + b]];
      put(q[0]); put(q[1]); put(q[2]); put(q[0]); put(q[2]); put(q[3]);
    }
  return out;
}

function drawLobe() {
  const ctx = $('lobe').getContext('2d'), v = state.view, sel = state.selected;
  clear(ctx);
  const W = ctx.canvas.width, H = ctx.canvas.height;
  const lobes = state.materials.map((m, i) => { check(api.lobe(i, v.thetaI, LOBE_RES)); return table(); });
  let vmax = 0;
  for (const rows of lobes) for (const r of rows) vmax = Math.max(vmax, r[11]);
  if (!(vmax > 0)) vmax = 1;
  const cam = lobeCamera(W, H), { proj } = cam;
  // The horizon circle behind the lobes.
  ctx.strokeStyle = '#555';
  ctx.beginPath();
  for (let k = 0; k <= 96; ++k) { const t = 2 * Math.PI * k / 96, p = proj([Math.cos(t), Math.sin(t), 0]); k ? ctx.lineTo(p[0], p[1]) : ctx.moveTo(p[0], p[1]); }
  ctx.stroke();
  const rgb = i => COLOURS[i].match(/\w\w/g).map(h => parseInt(h, 16) / 255);
  const gl = lobeContext(W, H);
  lobeGl.used = !!gl;
  if (gl) {
    gl.viewport(0, 0, W, H);
    gl.clearColor(0, 0, 0, 0); gl.clear(gl.COLOR_BUFFER_BIT | gl.DEPTH_BUFFER_BIT);
    gl.useProgram(lobeGl.program);
    const u = name => gl.getUniformLocation(lobeGl.program, name);
    gl.uniform3fv(u('right'), cam.right); gl.uniform3fv(u('up'), cam.up); gl.uniform3fv(u('fwd'), cam.fwd);
    gl.uniform3fv(u('light'), cam.light);
    gl.uniform2f(u('scale'), 2 * cam.scale / W, 2 * cam.scale / H);
    gl.uniform2f(u('centre'), 2 * cam.cx / W - 1, 1 - 2 * cam.cy / H);
    gl.bindBuffer(gl.ARRAY_BUFFER, lobeGl.buffer);
    const loc = gl.getAttribLocation(lobeGl.program, 'p');
    gl.enableVertexAttribArray(loc);
    gl.enable(gl.DEPTH_TEST);
    gl.enable(gl.BLEND); gl.blendFunc(gl.SRC_ALPHA, gl.ONE_MINUS_SRC_ALPHA);
    // The selected lobe first, opaque and in the depth buffer; the others over it, translucent.
    const order = [sel, ...lobes.map((_, i) => i).filter(i => i !== sel)];
    for (const i of order) {
      const tris = lobeTriangles(lobes[i], vmax);
      gl.bufferData(gl.ARRAY_BUFFER, tris, gl.STREAM_DRAW);
      gl.vertexAttribPointer(loc, 3, gl.FLOAT, false, 0, 0);
      gl.depthMask(i === sel);
      gl.uniform4f(u('colour'), ...rgb(i), i === sel ? 1 : 0.45);
      gl.drawArrays(gl.TRIANGLES, 0, tris.length / 3);
    }
    gl.depthMask(true);
    ctx.drawImage(lobeGl.canvas, 0, 0);
  } else {
    const rows = lobes[sel], np = 2 * LOBE_RES + 1, nt = rows.length / np, { norm, cross, dot } = cam;
    const point = r => { const s = r[11] / vmax; return [r[2] * s, r[3] * s, r[4] * s]; };
    const quads = [];
    for (let a = 0; a + 1 < nt; ++a)
      for (let b = 0; b + 1 < np; ++b) {
        const P = [rows[a * np + b], rows[a * np + b + 1], rows[(a + 1) * np + b + 1], rows[(a + 1) * np + b]].map(point);
        const n = norm(cross([P[2][0] - P[0][0], P[2][1] - P[0][1], P[2][2] - P[0][2]], [P[3][0] - P[1][0], P[3][1] - P[1][1], P[3][2] - P[1][2]]));
        const q = P.map(proj);
        quads.push({ q, depth: (q[0][2] + q[1][2] + q[2][2] + q[3][2]) / 4, shade: 0.25 + 0.75 * Math.abs(dot(n, cam.light)) });
      }
    quads.sort((x, y) => x.depth - y.depth);
    const base = rgb(sel);
    for (const { q, shade } of quads) {
      ctx.fillStyle = `rgb(${base.map(c => Math.round(255 * c * shade)).join(',')})`;
      ctx.beginPath(); ctx.moveTo(q[0][0], q[0][1]);
      for (let k = 1; k < 4; ++k) ctx.lineTo(q[k][0], q[k][1]);
      ctx.closePath(); ctx.fill();
    }
  }
  const o = proj([0, 0, 0]);
  const wi = lobes[sel][0].subarray(5, 8), pw = proj([wi[0] * 1.2, wi[1] * 1.2, wi[2] * 1.2]), pn = proj([0, 0, 1.15]);
  ctx.setLineDash([4, 3]); ctx.strokeStyle = '#ddd';
  ctx.beginPath(); ctx.moveTo(o[0], o[1]); ctx.lineTo(pw[0], pw[1]); ctx.stroke();
  ctx.setLineDash([]); ctx.strokeStyle = '#888';
  ctx.beginPath(); ctx.moveTo(o[0], o[1]); ctx.lineTo(pn[0], pn[1]); ctx.stroke();
  ctx.fillStyle = '#bbb'; ctx.fillText('wi', pw[0] + 4, pw[1]); ctx.fillText('n', pn[0] + 4, pn[1]);
  ctx.fillText(`max f = ${vmax.toPrecision(3)} 1/sr · elevation ${v.elevation}°, azimuth ${v.azimuth}°` +
               (gl ? '' : ' · no WebGL2: the selected lobe only'), 8, 14);
}

// The lobe (a few thousand quads, the slowest view to draw) follows in the next animation frame,
// so that dragging a slider redraws the other views at once; moves in between coalesce.
let lobePending = false;
function scheduleLobe() {
  if (lobePending) return;
  lobePending = true;
  requestAnimationFrame(flushLobe);
}
function flushLobe() {
  if (!lobePending) return;
  lobePending = false;
  const t = performance.now();
  try { drawLobe(); } catch (e) { showError(e.message); }
  viewMs.lobe = performance.now() - t;
}

function drawAlbedo() {
  const ctx = $('albedo').getContext('2d'), v = state.view;
  clear(ctx);
  const b = { x: 40, y: 10, w: ctx.canvas.width - 50, h: ctx.canvas.height - 34 };
  const all = state.materials.map((m, i) => { check(api.albedo(i, 4, 2000, v.white ? 1 : 0)); return table(); });
  let ymax = 1.1;
  for (const rows of all) for (const r of rows) ymax = Math.max(ymax, r[7] * 1.05);
  const { X, Y } = axes(ctx, b, 0, 90, 0, ymax, [0, 30, 60, 90], [0, 0.5, 1].filter(t => t <= ymax));
  line(ctx, [[X(0), Y(1)], [X(90), Y(1)]], '#888', [5, 4]);
  all.forEach((rows, i) => {
    line(ctx, rows.map(r => [X(r[0]), Y(r[7])]), COLOURS[i]);
    if (api.transmissive(i)) {
      line(ctx, rows.map(r => [X(r[0]), Y(r[8])]), COLOURS[i], [2, 3]);
      line(ctx, rows.map(r => [X(r[0]), Y(r[9])]), COLOURS[i], [6, 3]);
    }
  });
  ctx.fillStyle = '#999'; ctx.fillText('θo (°)', b.x + b.w - 36, b.y + b.h - 4); ctx.fillText('E = 1', X(2), Y(1) - 4);
  lastData.albedo = { columns: 'material,theta_o_deg,albedo,reflectance,transmittance', rows: all.flatMap((rows, i) => rows.map(r => [i, r[0], r[7], r[8], r[9]])) };
}

function drawTerms() {
  const ctx = $('terms').getContext('2d');
  clear(ctx);
  const sel = state.materials[state.selected];
  if (sel && !sel.kind && sel.model === 'openpbr') {  // the seed's terms are the Disney model's
    ctx.fillStyle = '#c0caf5';
    ctx.fillText('The terms view shows the seed\'s Disney terms (D, F, G, Fd);', 16, 28);
    ctx.fillText('select a principled or disney2012 material to see them.', 16, 44);
    lastData.terms = null;
    return;
  }
  check(api.terms(state.selected, 45));
  const rows = table();
  const W = ctx.canvas.width, H = ctx.canvas.height;
  // Left: D (GTR2 base, GTR1 clearcoat) on a log scale; right: F, G, Fd, linear.
  const bl = { x: 40, y: 10, w: W / 2 - 56, h: H - 34 }, br = { x: W / 2 + 30, y: 10, w: W / 2 - 40, h: H - 34 };
  const L = axes(ctx, bl, 0, 90, -2, 3, [0, 45, 90], [-2, 0, 2], true);
  line(ctx, rows.map(r => [L.X(r[0]), L.Y(r[1])]), COLOURS[0]);
  line(ctx, rows.map(r => [L.X(r[0]), L.Y(r[2])]), COLOURS[1]);
  const Rt = axes(ctx, br, 0, 90, 0, 1.6, [0, 45, 90], [0, 0.5, 1, 1.5]);
  line(ctx, rows.map(r => [Rt.X(r[0]), Rt.Y(r[3])]), COLOURS[2]);
  line(ctx, rows.map(r => [Rt.X(r[0]), Rt.Y(r[8])]), COLOURS[3]);
  line(ctx, rows.map(r => [Rt.X(r[0]), Rt.Y(r[9])]), COLOURS[4]);
  ctx.fillStyle = COLOURS[0]; ctx.fillText('D GTR2 (θh)', bl.x + 6, bl.y + 14);
  ctx.fillStyle = COLOURS[1]; ctx.fillText('D GTR1 coat', bl.x + 6, bl.y + 28);
  ctx.fillStyle = COLOURS[2]; ctx.fillText('F Schlick (θd)', br.x + 6, br.y + 14);
  ctx.fillStyle = COLOURS[3]; ctx.fillText('G Smith (θ, 45°)', br.x + 6, br.y + 28);
  ctx.fillStyle = COLOURS[4]; ctx.fillText('Fd factor', br.x + 6, br.y + 42);
  lastData.terms = { columns: 'angle_deg,D_gtr2,D_gtr1,F_schlick,G_correlated,Fd_factor', rows: rows.map(r => [r[0], r[1], r[2], r[3], r[8], r[9]]) };
}

// ---- the lit sphere --------------------------------------------------------------------------
// plot::SphereTracer (`facet plot sphere`'s estimator) runs in Web Workers, one module each; worker
// w of n computes passes w, w + n, … of `samples` stratified BSDF samples per pixel (each with a
// map sample under a map), and the passes are summed here in pass order, in float, as sphere_data
// sums them: after k passes the picture is `facet plot sphere --passes k`'s (to rounding: the
// builds' libm transcendentals differ in last bits). The
// module's fx_sphere_rgba takes the mean through the renderer's tone curve.

const SPHERE_ENVS = {
  light: { kind: 'uniform' },
  studio: { kind: 'map', url: 'env/studio.hdr' },
  sunset: { kind: 'map', url: 'env/sunset.hdr' },
  sky: { kind: 'sky' },
  hall: { kind: 'map', url: 'env/hall.hdr' },
};
const SPHERE_SAMPLES = 16;     // per pass: 4 × 4 strata
const sphere = { workers: [], sent: [], job: 0, res: 256, key: '', sum: null, pending: new Map(), passes: 0, target: 16,
                 t0: 0, ms: 0, ptr: 0, ptrSize: 0, drawPending: false, waiters: [], tables: 0 };

function startSphereWorkers() {
  const n = Math.max(1, Math.min(4, navigator.hardwareConcurrency || 2));
  for (let w = 0; w < n; ++w) {
    const worker = new Worker('sphere_worker.js');
    worker.onmessage = onSpherePass;
    worker.onerror = e => showError(`sphere worker: ${e.message}`);
    sphere.workers.push(worker);
    sphere.sent.push(new Set());
  }
}

// What a worker needs to rebuild material i (a MERL file's bytes go to each worker once).
function sphereMaterial(i, w) {
  const m = state.materials[i];
  if (m.kind === 'merl') {
    const first = !sphere.sent[w].has(m.path);
    sphere.sent[w].add(m.path);
    return { kind: 'merl', path: m.path, name: m.name, bytes: first ? M.FS.readFile(m.path) : null };
  }
  if (m.kind === 'json') return { kind: 'json', text: m.text, name: m.name };
  if (m.kind === 'brdf') {  // its table (the GLSL at the MERL bins' centres), made here, sent as a MERL file
    const key = JSON.stringify(m.values);
    if (m.tableKey !== key) {
      if (m.tablePath) try { M.FS.unlink(m.tablePath); } catch (e) { /* already gone */ }
      M.FS.mkdirTree('/tables');
      m.tablePath = `/tables/${i}-${++sphere.tables}.binary`;
      check(api.brdfTable(i, m.tablePath));
      m.tableMs = M._fx_rows(); m.tableKey = key;
    }
    const first = !sphere.sent[w].has(m.tablePath);
    sphere.sent[w].add(m.tablePath);
    return { kind: 'merl', path: m.tablePath, name: m.name, bytes: first ? M.FS.readFile(m.tablePath) : null };
  }
  return { kind: 'inline', text: inlineOf(m) };
}

// Starts the sphere over when its material or lighting changed (or `force`).
function restartSphere(force) {
  if (!sphere.workers.length) return;
  const v = state.view, i = state.selected, m = state.materials[i];
  const env = Object.assign({ rotation: 0, strength: 1 }, SPHERE_ENVS[v.sphereEnv] || SPHERE_ENVS.light);
  const options = { resolution: sphere.res, lightTheta: v.lightTheta, lightPhi: 135, light: v.light,
                    ambient: env.kind === 'uniform' ? 0.15 : 0, samples: SPHERE_SAMPLES };
  const passes = Math.max(1, Math.round(v.spp / SPHERE_SAMPLES));
  const key = JSON.stringify([m.kind ? (m.path || m.text) + JSON.stringify(m.values || '') : inlineOf(m), env, options, passes]);
  if (!force && key === sphere.key) return;
  // A .brdf file's table is rebuilt from its GLSL for new parameter values: once the slider rests.
  clearTimeout(sphere.tableTimer);
  if (!force && m.kind === 'brdf' && m.tableKey !== undefined && m.tableKey !== JSON.stringify(m.values)) {
    sphere.tableTimer = setTimeout(() => restartSphere(false), 400);
    $('sphere-status').textContent = 'waiting for the slider to rest';
    return;
  }
  sphere.key = key;
  const job = ++sphere.job;
  const n = sphere.workers.length;
  sphere.sum = new Float32Array(sphere.res * sphere.res * 3);
  sphere.pending.clear();
  sphere.passes = 0; sphere.target = passes; sphere.t0 = performance.now(); sphere.ms = 0;
  sphere.workers.forEach((worker, w) =>
    worker.postMessage({ type: 'start', job, first: w, stride: n, passes, env, sphere: options, material: sphereMaterial(i, w) }));
  $('sphere-status').textContent = '0 spp';
}

function onSpherePass(e) {
  const d = e.data;
  if (d.job !== sphere.job) return;
  if (d.error) { showError(`sphere: ${d.error}`); return; }
  sphere.pending.set(d.pass, d.buf);
  while (sphere.pending.has(sphere.passes)) {
    const buf = sphere.pending.get(sphere.passes), sum = sphere.sum;
    sphere.pending.delete(sphere.passes);
    for (let k = 0; k < sum.length; ++k) sum[k] += buf[k];  // a Float32Array rounds each sum to float, as C++ does
    ++sphere.passes;
  }
  if (sphere.passes >= sphere.target && !sphere.ms) sphere.ms = performance.now() - sphere.t0;
  if (!sphere.drawPending) { sphere.drawPending = true; requestAnimationFrame(drawSphere); }
  sphere.waiters = sphere.waiters.filter(w => !(sphere.passes >= w.passes && (w.resolve(), true)));
}

// The mean of the passes so far, tone mapped by the module (`keepMean`: its RGB also in fx_data).
function sphereRgba(keepMean) {
  const n = sphere.sum.length;
  if (sphere.ptrSize < n) { if (sphere.ptr) M._free(sphere.ptr); sphere.ptr = M._malloc(4 * n); sphere.ptrSize = n; }
  M.HEAPF32.set(sphere.sum, sphere.ptr / 4);
  check(api.sphereRgba(sphere.ptr, sphere.res, Math.max(1, sphere.passes), state.view.sphereExposure, 0.067, keepMean ? 1 : 0));
  const p = M._fx_bytes();
  return new ImageData(new Uint8ClampedArray(M.HEAPU8.slice(p, p + sphere.res * sphere.res * 4)), sphere.res, sphere.res);
}

function drawSphere() {
  sphere.drawPending = false;
  if (!sphere.passes) return;
  const t = performance.now();
  const canvas = $('sphere'), ctx = canvas.getContext('2d');
  try { ctx.putImageData(sphereRgba(false), 0, 0); } catch (e) { showError(e.message); }
  viewMs.sphere = performance.now() - t;
  const spp = sphere.passes * SPHERE_SAMPLES;
  const ms = sphere.ms || performance.now() - sphere.t0;
  $('sphere-status').textContent = `${spp} spp · ${(ms / 1000).toFixed(1)} s` + (sphere.passes >= sphere.target ? ' · done' : '');
}

// Resolves when the current job has `passes` passes (the self test's wait); fails after `ms`.
function sphereReached(passes, ms = 60000) {
  return new Promise((resolve, reject) => {
    if (sphere.passes >= passes) return resolve();
    const timer = setTimeout(() => reject(new Error(`the sphere did not reach ${passes} passes in ${ms / 1000} s (${sphere.passes})`)), ms);
    sphere.waiters.push({ passes, resolve: () => { clearTimeout(timer); resolve(); } });
  });
}

const viewMs = {};     // the last redraw's time per view
function redraw() {
  const t0 = performance.now();
  fitCanvases();
  try {
    for (const [name, draw] of [['polar', drawPolar], ['slice', drawSlice], ['albedo', drawAlbedo], ['terms', drawTerms]]) {
      const t = performance.now();
      draw();
      viewMs[name] = performance.now() - t;
    }
    showError('');
  } catch (e) { showError(e.message); }
  scheduleLobe();
  restartSphere(false);
  const ms = performance.now() - t0;
  setStatus(`facet ${api.version()} · redraw ${ms.toFixed(1)} ms`);
  return ms;
}

// ---- controls --------------------------------------------------------------------------------

function newMaterial(name, model = 'principled') {
  const p = {};
  const d = defaultsOf(model);
  for (const [key] of model === 'openpbr' ? OPENPBR_PARAMS : PARAMS) p[key] = d[key];
  return { name, model, params: p };
}

function renderList() {
  const list = $('materials');
  list.innerHTML = '';
  state.materials.forEach((m, i) => {
    const d = document.createElement('div');
    d.className = 'material'; d.tabIndex = 0; d.setAttribute('role', 'option');
    d.setAttribute('aria-selected', String(i === state.selected));
    d.innerHTML = `<span class="swatch" style="background:${COLOURS[i]}"></span>`;
    d.appendChild(document.createTextNode(m.name + (m.kind ? ` (${m.kind === 'brdf' ? '.brdf' : m.kind})` : '')));
    const pick = () => { state.selected = i; renderList(); renderParams(); redraw(); saveState(); };
    d.addEventListener('click', pick);
    d.addEventListener('keydown', e => { if (e.key === 'Enter' || e.key === ' ') { e.preventDefault(); pick(); } });
    list.appendChild(d);
  });
}

function renderParams() {
  const box = $('params');
  box.innerHTML = '';
  const m = state.materials[state.selected];
  $('model').disabled = !!m.kind;
  if (m.kind === 'brdf') { renderFileParams(box, m); return; }
  if (m.kind) {
    const what = m.kind === 'merl' ? (m.path.toLowerCase().endsWith('.bsdf') ? 'measured (RGL)' : 'measured (MERL)') : 'from JSON';
    box.textContent = `${m.name}: ${what}, no sliders`;
    return;
  }
  $('model').value = m.model;
  const commit = () => {
    const err = upload(state.selected);
    if (err) { showError(err); return false; }
    redraw(); saveState();
    return true;
  };
  const pickers = {};
  for (const [key, label, min, max, step, kind] of paramsOf(m)) {
    const row = document.createElement('div');
    row.className = kind === 'channel' ? 'param channel' : 'param';
    const id = `p-${key}`;
    if (kind === 'flag') {
      row.innerHTML = `<label for="${id}">${label}</label><input id="${id}" type="checkbox">`;
      const box1 = row.querySelector('input');
      box1.checked = m.params[key] !== 0;
      box1.addEventListener('change', () => { m.params[key] = box1.checked ? 1 : 0; commit(); });
      box.appendChild(row);
      continue;
    }
    if (kind === 'channel' && key.endsWith('_r')) {  // the colour's picker, over its three channels
      const name = key.slice(0, -2), pick = document.createElement('div');
      pick.className = 'param colour';
      pick.innerHTML = `<label for="c-${name}">${name}</label><input id="c-${name}" type="color">`;
      const input = pick.querySelector('input');
      const sync = () => { input.value = hexOf(m.params[`${name}_r`], m.params[`${name}_g`], m.params[`${name}_b`]); };
      sync();
      pickers[name] = sync;
      input.addEventListener('input', () => {
        const hex = input.value;
        ['r', 'g', 'b'].forEach((ch, c) => {
          const v = Math.min(max, Math.max(min, linearOf(parseInt(hex.slice(1 + 2 * c, 3 + 2 * c), 16) / 255)));
          m.params[`${name}_${ch}`] = v;
          const r = $(`p-${name}_${ch}`);
          if (r) { r.value = v; r.nextElementSibling.value = Number(v.toFixed(4)); }
        });
        commit();
      });
      box.appendChild(pick);
    }
    row.innerHTML = `<label for="${id}">${label}</label><input id="${id}" type="range" min="${min}" max="${max}" step="${step}">` +
                    `<input type="number" aria-label="${kind === 'channel' ? key : label}" min="${min}" max="${max}" step="${step}">`;
    const [range, num] = row.querySelectorAll('input');
    range.value = m.params[key];
    num.value = Number(m.params[key].toFixed(4));
    const set = val => {
      const x = Math.min(max, Math.max(min, Number(val)));
      if (!isFinite(x)) return;
      m.params[key] = x; range.value = x; num.value = Number(x.toFixed(4));
      if (kind === 'channel') pickers[key.slice(0, -2)]();
      commit();
    };
    range.addEventListener('input', () => set(range.value));
    num.addEventListener('change', () => set(num.value));
    box.appendChild(row);
  }
}

// A `.brdf` file's own parameters (its parameter table): sliders for floats and colours' channels,
// checkboxes for bools; each change re-uploads the file with NAME=VALUE (fx_set_brdf).
function renderFileParams(box, m) {
  const info = JSON.parse(api.brdfParams(state.selected) || '{"params":[]}');
  const note = document.createElement('div');
  note.className = 'param';
  note.textContent = `${m.name}: a BRDF Explorer file, its GLSL run by WebGL2` +
                     (info.isotropic ? '' : ' (anisotropic: the sphere and the albedo sample its isotropic table)');
  box.appendChild(note);
  for (const p of info.params) {
    const channels = p.type === 'color' ? ['r', 'g', 'b'] : [''];
    channels.forEach((ch, c) => {
      const row = document.createElement('div');
      row.className = 'param';
      const label = ch ? `${p.name} ${ch}` : p.name, id = `f-${p.name}${ch ? '-' + ch : ''}`;
      if (p.type === 'bool') {
        row.innerHTML = `<label for="${id}">${label}</label><input id="${id}" type="checkbox">`;
        const input = row.querySelector('input');
        input.checked = p.value[0] !== 0;
        input.addEventListener('change', () => setFileParam(m, p.name, input.checked ? '1' : '0'));
      } else {
        const lo = p.type === 'float' ? p.min : 0, hi = p.type === 'float' ? p.max : 1, step = (hi - lo) / 200;
        row.innerHTML = `<label for="${id}">${label}</label><input id="${id}" type="range" min="${lo}" max="${hi}" step="${step}">` +
                        `<input type="number" aria-label="${label}" min="${lo}" max="${hi}" step="${step}">`;
        const [range, num] = row.querySelectorAll('input');
        range.value = p.value[c];
        num.value = Number(p.value[c].toFixed(4));
        const set = val => {
          const x = Math.min(hi, Math.max(lo, Number(val)));
          if (!isFinite(x)) return;
          range.value = x; num.value = Number(x.toFixed(4)); p.value[c] = x;
          setFileParam(m, p.name, p.type === 'color' ? p.value.join(',') : String(x));
        };
        range.addEventListener('input', () => set(range.value));
        num.addEventListener('change', () => set(num.value));
      }
      box.appendChild(row);
    });
  }
}

function setFileParam(m, name, text) {
  m.values[name] = text;
  const err = upload(state.selected);
  if (err) { showError(err); return; }
  redraw();
}

function uploadAll() {
  for (let i = 0; i < state.materials.length; ++i) {
    const err = upload(i);
    if (err) throw new Error(err);
  }
}

// ---- state in the URL ------------------------------------------------------------------------

function encodeState() {
  const s = { v: state.view, s: state.selected,
              m: state.materials.filter(m => !m.kind || m.kind === 'json').map(m => m.kind ? { n: m.name, j: m.text } : { n: m.name, i: inlineOf(m) }) };
  return '#' + encodeURIComponent(JSON.stringify(s));
}

// The URL follows the state, at most every 200 ms while a slider is dragged (replaceState costs
// milliseconds, and the browser throttles bursts of it).
let saveTimer = 0;
function saveState() {
  if (saveTimer) return;
  saveTimer = setTimeout(() => { saveTimer = 0; history.replaceState(null, '', encodeState()); }, 200);
}

// Parses an inline material back into sliders (the library validates it first).
function fromInline(name, text) {
  check(api.setInline(0, text));
  const j = JSON.parse(api.materialJson(0));
  const m = newMaterial(name, j.model === 'openpbr' ? 'openpbr' : 'principled');
  m.model = j.model || 'principled';
  const d = defaultsOf(m.model);
  for (const q of listOf(m))  // a key the JSON leaves out (an opaque material's ior) keeps its default
    if (q.color) ['r', 'g', 'b'].forEach((ch, c) => { m.params[`${q.name}_${ch}`] = q.name in j ? j[q.name][c] : d[`${q.name}_${ch}`]; });
    else m.params[q.name] = q.name in j ? Number(j[q.name]) : d[q.name];
  return m;
}

function loadState(hash) {
  if (!hash || hash.length < 2 || hash.includes('selftest')) return false;
  const s = JSON.parse(decodeURIComponent(hash.slice(1)));
  state.view = Object.assign(state.view, s.v || {});
  state.materials = (s.m || []).slice(0, MAX_MATERIALS).map(x => x.j ? { name: x.n, kind: 'json', text: x.j } : fromInline(x.n, x.i));
  if (!state.materials.length) return false;
  state.selected = Math.min(s.s || 0, state.materials.length - 1);
  return true;
}

function syncViewControls() {
  const v = state.view;
  $('theta-i').value = v.thetaI; $('polar-log').checked = v.polarLog;
  $('exposure').value = v.exposure; $('gamma').value = v.gamma; $('slice-log').checked = v.sliceLog;
  $('albedo-white').checked = v.white;
  $('sphere-env').value = v.sphereEnv; $('sphere-light').value = v.light; $('sphere-theta').value = v.lightTheta;
  $('sphere-exposure').value = v.sphereExposure; $('sphere-spp').value = String(v.spp);
  for (const o of document.querySelectorAll('output')) o.textContent = $(o.htmlFor.value || o.getAttribute('for')).value;
}

// ---- files: MERL tables and facet fit JSON ---------------------------------------------------

let droppedFiles = 0;
function addFile(name, bytes) {
  if (state.materials.length >= MAX_MATERIALS) throw new Error(`at most ${MAX_MATERIALS} materials`);
  let m;
  if (name.toLowerCase().endsWith('.json')) {
    m = { name, kind: 'json', text: new TextDecoder().decode(bytes) };
  } else if (name.toLowerCase().endsWith('.brdf')) {  // errors then name the file as dropped
    const dir = `/dropped/${++droppedFiles}`;
    M.FS.mkdirTree(dir);
    M.FS.writeFile(`${dir}/${name.replace(/[^A-Za-z0-9._-]/g, '_')}`, bytes);
    m = { name: name.replace(/\.brdf$/i, ''), kind: 'brdf', path: `${dir}/${name.replace(/[^A-Za-z0-9._-]/g, '_')}`, values: {} };
  } else {
    M.FS.mkdirTree('/dropped');
    const path = `/dropped/${state.materials.length}-${name.replace(/[^A-Za-z0-9._-]/g, '_')}`;
    M.FS.writeFile(path, bytes);
    m = { name, kind: 'merl', path };
  }
  state.materials.push(m);
  const err = upload(state.materials.length - 1);
  if (err) { state.materials.pop(); throw new Error(err); }
  state.selected = state.materials.length - 1;
  renderList(); renderParams(); redraw(); saveState();
}

// ---- export ----------------------------------------------------------------------------------

function download(name, href) {
  const a = document.createElement('a');
  a.href = href; a.download = name; document.body.appendChild(a); a.click(); a.remove();
}

function exportCsv() {
  let text = '';
  for (const [view, d] of Object.entries(lastData)) {
    if (!d.rows.length) continue;
    text += `# ${view}\n${d.columns}\n` + d.rows.map(r => Array.from(r).join(',')).join('\n') + '\n';
  }
  download('facet-explorer.csv', URL.createObjectURL(new Blob([text], { type: 'text/csv' })));
}

function exportPng() {
  for (const id of ['polar', 'slice', 'lobe', 'sphere', 'albedo', 'terms']) download(`facet-${id}.png`, $(id).toDataURL('image/png'));
}

// ---- self test (run by tests/web/test_explorer.py in headless Chromium) ----------------------

function canvasHash(id) {
  const c = $(id), d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
  let h = 2166136261;
  for (let i = 0; i < d.length; i += 7) h = Math.imul(h ^ d[i], 16777619) >>> 0;
  return h;
}

function nonBlank(id) {
  const c = $(id), d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
  const seen = new Set();
  for (let i = 0; i < d.length; i += 4 * 13) seen.add((d[i] << 16) | (d[i + 1] << 8) | d[i + 2]);
  return seen.size;
}

const SELFTEST_CSV = [
  'baseColor_r,baseColor_g,baseColor_b,metallic,roughness,anisotropic,clearcoat,sheen,subsurface,wo_x,wo_y,wo_z,wi_x,wi_y,wi_z',
  '0.8,0.2,0.1,0,0.3,0,0,0,0,0,0.6,0.8,0,-0.6,0.8',
  '0.9,0.6,0.2,1,0.5,0.7,0,0,0,0.3,0.2,0.932738,-0.5,0.1,0.860233',
  '0.5,0.5,0.5,0,0.8,0,1,0.5,0.3,0.8,0,0.6,0.1,0.1,0.989949',
  '0.2,0.7,0.3,0.3,0.05,0,0.5,0,0,0.05,0.1,0.993730,-0.05,-0.1,0.993730',
].join('\n') + '\n';

const OPENPBR_CSV = [
  'base_color_r,base_color_g,base_color_b,base_metalness,specular_roughness,coat_weight,fuzz_weight,thin_film_weight,wo_x,wo_y,wo_z,wi_x,wi_y,wi_z',
  '0.8,0.2,0.1,0,0.3,0,0,0,0,0.6,0.8,0,-0.6,0.8',
  '0.9,0.6,0.2,1,0.5,0.7,0,0,0.3,0.2,0.932738,-0.5,0.1,0.860233',
  '0.5,0.5,0.5,0,0.8,1,0.5,0,0.8,0,0.6,0.1,0.1,0.989949',
  '0.2,0.7,0.3,0.3,0.15,0.5,0,1,0.05,0.1,0.993730,-0.05,-0.1,0.993730',
].join('\n') + '\n';

const BRDF_CSV = [
  'wo_x,wo_y,wo_z,wi_x,wi_y,wi_z',
  '0,0.6,0.8,0,-0.6,0.8', '0.3,0.2,0.932738,-0.5,0.1,0.860233', '0.8,0,0.6,0.1,0.1,0.989949',
  '0.05,0.1,0.993730,-0.05,-0.1,0.993730', '0.6,0.6,0.529150,-0.7,-0.1,0.706399', '0,0,1,0,0,1',
].join('\n') + '\n';

// Line 9 uses an undeclared name: the message must say broken.brdf:9.
const BROKEN_BRDF = 'analytic\n::begin parameters\nfloat k 0 1 0.5\n::end parameters\n::begin shader\n' +
                    'vec3 BRDF(vec3 L, vec3 V, vec3 N, vec3 X, vec3 Y)\n{\n    float a = k;\n    return vec3(a * missing);\n}\n::end shader\n';

const SPHERE_TEST = 'metallic=1,roughness=0.3,anisotropic=0.5,baseColor=0.9/0.6/0.2,clearcoat=0.5,model=principled';

async function selftest() {
  const out = { ok: true, errors: [] };
  const fail = msg => { out.ok = false; out.errors.push(msg); };
  out.version = api.version();
  for (const model of ['principled', 'disney2012']) {
    const err = api.batch('eval', model, SELFTEST_CSV);
    if (err) fail(err);
    out[`eval_${model}`] = api.text();
  }
  out.eval_input = SELFTEST_CSV;
  flushLobe();
  out.nonblank = Object.fromEntries(['polar', 'slice', 'lobe', 'albedo', 'terms'].map(id => [id, nonBlank(id)]));
  // Moving the roughness slider changes every view of the selected material.
  const before = Object.fromEntries(['polar', 'slice', 'lobe', 'albedo'].map(id => [id, canvasHash(id)]));
  const range = $('p-roughness');
  const times = [];
  for (let k = 0; k < 12; ++k) {
    range.value = String(0.2 + 0.05 * k);
    const t0 = performance.now();
    range.dispatchEvent(new Event('input'));
    times.push(performance.now() - t0);
  }
  flushLobe();
  times.sort((a, b) => a - b);
  out.redraw_ms_median = times[times.length >> 1];
  out.view_ms = Object.assign({}, viewMs);
  // The module's eval cost per call, as bench/bench_brdf.cpp's BM_eval measures it natively, and
  // the sphere's time to 256 spp: measurements, so only with ?bench (the test's --bench).
  const bench = new URLSearchParams(location.search).has('bench');
  out.eval_ns = {};
  const all = 'metallic=0.3,subsurface=0.5,roughness=0.35,specularTint=0.4,anisotropic=0.6,sheen=0.8,clearcoat=1,clearcoatGloss=0.6';
  for (const model of bench ? ['disney2012', 'principled'] : [])
    for (const [label, text] of [['defaults', ''], ['all lobes', all]]) {
      check(api.setInline(7, `model=${model}` + (text ? ',' + text : '')));
      M._fx_bench_eval(7, 200000);  // warm up
      out.eval_ns[`${model} ${label}`] = M._fx_bench_eval(7, 2000000);
    }
  out.changed = Object.fromEntries(Object.keys(before).map(id => [id, canvasHash(id) !== before[id]]));
  for (const [id, c] of Object.entries(out.changed)) if (!c) fail(`${id} did not change with roughness`);
  // The arrow keys rotate the lobe.
  const lobeBefore = canvasHash('lobe');
  $('lobe').dispatchEvent(new KeyboardEvent('keydown', { key: 'ArrowLeft' }));
  flushLobe();
  out.changed.lobe_rotated = canvasHash('lobe') !== lobeBefore;
  if (!out.changed.lobe_rotated) fail('the lobe did not rotate');
  // The URL round-trips the state: encode, reload from it, encode again. The second material's lobe
  // joins the selected one's (WebGL2 draws every material's lobe).
  out.lobe_webgl2 = !!lobeGl.used;
  const lobeOne = canvasHash('lobe');
  state.materials.push(fromInline('second', 'metallic=1,roughness=0.4,baseColor=0.9/0.6/0.2,model=disney2012'));
  uploadAll();
  flushLobe(); drawLobe();
  out.changed.lobe_overlay = canvasHash('lobe') !== lobeOne;
  if (!out.changed.lobe_overlay) fail('a second material did not appear in the lobe view');
  state.view.thetaI = 30;
  const hash = encodeState();
  const saved = JSON.stringify(state.materials.map(inlineOf));
  state.materials = [];
  loadState(hash);
  uploadAll();
  out.url_roundtrip = JSON.stringify(state.materials.map(inlineOf)) === saved && encodeState() === hash && state.view.thetaI === 30;
  if (!out.url_roundtrip) fail('URL state did not round-trip');
  // The lit sphere: the time to 256 spp at 256² under the light and uniform ambient, then under the
  // studio map; then a 64² picture of 4 passes under the map, which the test compares with
  // `facet plot sphere --resolution 64 --passes 4` (out.sphere_mean: its linear RGB).
  state.materials.push(fromInline('sphere test', SPHERE_TEST));
  state.selected = state.materials.length - 1;
  uploadAll(); renderList(); renderParams(); redraw();
  out.sphere = { workers: sphere.workers.length };
  try {
    for (const env of ['light', 'studio']) {
      Object.assign(state.view, { sphereEnv: env, light: env === 'light' ? 3 : 0, spp: 256 });
      restartSphere(true);
      await sphereReached(bench ? 16 : 1);
      if (bench) out.sphere[`ms_256spp_${env}`] = sphere.ms;
    }
    drawSphere();
    out.nonblank.sphere = nonBlank('sphere');
    sphere.res = 64;
    Object.assign(state.view, { spp: 64 });
    restartSphere(true);
    await sphereReached(4);
    sphereRgba(true);
    out.sphere_mean = Array.from(M.HEAPF64.slice(M._fx_data() / 8, M._fx_data() / 8 + 64 * 64 * 3));
    out.sphere_material = SPHERE_TEST;
    sphere.res = 256;
    Object.assign(state.view, { spp: 256 });
    restartSphere(true);
    await sphereReached(1);
  } catch (e) { fail(`sphere: ${e.message}`); }
  // A MERL file, as a drop would add it (the test serves one made by `facet brdf tabulate`).
  try {
    const resp = await fetch('selftest.binary');
    if (resp.ok) {
      const polarBefore = canvasHash('polar');
      addFile('selftest.binary', new Uint8Array(await resp.arrayBuffer()));
      flushLobe();
      out.merl_added = state.materials[state.materials.length - 1].kind === 'merl' && canvasHash('polar') !== polarBefore;
      if (!out.merl_added) fail('the MERL file did not appear in the polar view');
      // Selected, it lights the sphere: the workers receive its table and trace it.
      const sphereBefore = canvasHash('sphere');
      await sphereReached(2);
      drawSphere();
      out.merl_sphere = canvasHash('sphere') !== sphereBefore;
      if (!out.merl_sphere) fail('the MERL file did not appear on the sphere');
    }
  } catch (e) { fail(`MERL: ${e.message}`); }
  // A .brdf file, as a drop would add it (the test serves the repository's ward.brdf): its GLSL,
  // translated to GLSL ES, evaluated by this browser's WebGL2; the test compares the values with the
  // native `facet brdf eval --brdf`, before and after its first slider moves.
  try {
    const resp = await fetch('selftest.brdf');
    if (resp.ok) {
      const polarBefore = canvasHash('polar');
      let t0 = performance.now();
      addFile('selftest.brdf', new Uint8Array(await resp.arrayBuffer()));
      flushLobe();
      out.brdf = { add_ms: performance.now() - t0 };
      const i = state.materials.length - 1, m = state.materials[i];
      out.brdf.added = m.kind === 'brdf' && canvasHash('polar') !== polarBefore;
      if (!out.brdf.added) fail('the .brdf file did not appear in the polar view');
      check(api.batchSlot('eval', 'principled', BRDF_CSV, i));
      out.brdf.input = BRDF_CSV;
      out.brdf.eval = api.text();
      const range = document.querySelector('#params input[type=range]');
      const before = { polar: canvasHash('polar'), slice: canvasHash('slice') };
      t0 = performance.now();
      range.value = String(Number(range.min) + 0.7 * (Number(range.max) - Number(range.min)));
      range.dispatchEvent(new Event('input'));
      out.brdf.slider_ms = performance.now() - t0;
      out.brdf.slider_changed = canvasHash('polar') !== before.polar && canvasHash('slice') !== before.slice;
      if (!out.brdf.slider_changed) fail(`the .brdf file's ${range.id} slider did not change the polar and slice views`);
      const param = range.id.slice(2);
      out.brdf.param = `${param}=${m.values[param]}`;
      check(api.batchSlot('eval', 'principled', BRDF_CSV, i));
      out.brdf.eval_moved = api.text();
      const sphereBefore = canvasHash('sphere');
      restartSphere(true);
      out.brdf.table_ms = m.tableMs;
      await sphereReached(2);
      drawSphere();
      out.brdf.sphere = canvasHash('sphere') !== sphereBefore;
      if (!out.brdf.sphere) fail('the .brdf file did not appear on the sphere');
      // A GLSL error is the file's line, as the CLI reports it.
      try {
        addFile('broken.brdf', new TextEncoder().encode(BROKEN_BRDF));
        fail('a .brdf file with a GLSL error was accepted');
      } catch (e) { out.brdf.error = e.message; }
    }
  } catch (e) { fail(`.brdf: ${e.message}`); }
  // An RGL measured BRDF (.bsdf), as a drop would add it (the test serves a shared file when present).
  try {
    const resp = await fetch('selftest.bsdf');
    if (resp.ok) {
      const polarBefore = canvasHash('polar');
      addFile('selftest.bsdf', new Uint8Array(await resp.arrayBuffer()));
      flushLobe();
      out.rgl_added = state.materials[state.materials.length - 1].kind === 'merl' && canvasHash('polar') !== polarBefore;
      if (!out.rgl_added) fail('the RGL file did not appear in the polar view');
      const sphereBefore = canvasHash('sphere');
      await sphereReached(2);
      drawSphere();
      out.rgl_sphere = canvasHash('sphere') !== sphereBefore;
      if (!out.rgl_sphere) fail('the RGL file did not appear on the sphere');
    }
  } catch (e) { fail(`RGL: ${e.message}`); }
  // OpenPBR: the model select gives the library's own parameter table as sliders; a slider moves
  // the views; its batch eval is the CLI's `facet brdf eval --model openpbr`.
  try {
    check(api.batch('eval', 'openpbr', OPENPBR_CSV));
    out.eval_openpbr = api.text();
    out.eval_openpbr_input = OPENPBR_CSV;
    state.selected = 0; renderList(); renderParams(); redraw();
    $('model').value = 'openpbr';
    $('model').dispatchEvent(new Event('change'));
    flushLobe();
    const slider = $('p-coat_weight');
    out.openpbr_panel = !!slider && !!$('p-fuzz_color_g') && !!$('p-thin_film_thickness') && !$('p-clearcoat');
    if (!out.openpbr_panel) fail('the openpbr model did not give its own sliders');
    const polarBefore = canvasHash('polar');
    slider.value = '1';
    slider.dispatchEvent(new Event('input'));
    flushLobe();
    out.openpbr_slider_changed = canvasHash('polar') !== polarBefore && !$('error').textContent;
    if (!out.openpbr_slider_changed) fail(`the openpbr coat_weight slider did not change the polar view ${$('error').textContent}`);
    $('model').value = 'principled';
    $('model').dispatchEvent(new Event('change'));
    out.openpbr_back = !!$('p-clearcoat');
    if (!out.openpbr_back) fail('switching back to principled did not give the Disney sliders');
  } catch (e) { fail(`openpbr: ${e.message}`); }
  // Legible text: each view's canvas is drawn at the size it is shown, so its FONT_PX text is
  // FONT_PX on screen; the slice has its colour bar's labels.
  fitCanvases();
  out.text_px = Object.fromEntries(VIEW_IDS.map(id => [id, FONT_PX * $(id).clientWidth / $(id).width]));
  for (const [id, px] of Object.entries(out.text_px)) if (!(px >= 11)) fail(`the ${id} view's text is ${px.toFixed(1)} px on screen`);
  check(api.sliceRgba(0, 90, 8, 0, 2.2, 0));
  out.slice_bar = JSON.parse(api.text()).ticks;
  if (!(out.slice_bar.length >= 3)) fail(`the slice's colour bar has ${out.slice_bar.length} labels`);
  // Every field of the batch doors has its control (the library's list, fx_disney_params):
  // transmission, thin (a checkbox), glTF's sheen colour (a picker over its channels); set through
  // them, the material is the one the CLI parses from the page's inline text (the test compares
  // the polar numbers with `facet plot polar INLINE --csv`).
  try {
    state.selected = 0; renderList(); renderParams();
    const ids = ['p-specTrans', 'p-diffTrans', 'p-ior', 'p-thin', 'c-khrSheenColor', 'p-khrSheenColor_g', 'p-khrSheenRoughness', 'c-baseColor'];
    out.extra_controls = Object.fromEntries(ids.map(id => [id, $(id) ? $(id).type : null]));
    if (ids.some(id => !$(id))) fail(`missing controls: ${ids.filter(id => !$(id)).join(', ')}`);
    const slide = (id, v) => { $(id).value = String(v); $(id).dispatchEvent(new Event('input')); };
    slide('p-diffTrans', 0.4);
    slide('p-khrSheenRoughness', 0.5);
    $('p-thin').checked = true; $('p-thin').dispatchEvent(new Event('change'));
    $('c-khrSheenColor').value = '#336699'; $('c-khrSheenColor').dispatchEvent(new Event('input'));
    const m = state.materials[0];
    out.extra_inline = inlineOf(m);
    out.extra_json = JSON.parse(api.materialJson(0));
    out.extra_picker_channel = Number($('p-khrSheenColor_b').nextElementSibling.value);  // the number box (the range rounds to its step)
    check(api.polar(0, 45, 0.5, 0));
    out.extra_polar = table().map(r => Array.from(r.slice(0, 11)));
    if ($('error').textContent) fail(`the extra fields: ${$('error').textContent}`);
  } catch (e) { fail(`extra fields: ${e.message}`); }
  $('error').textContent && fail(`page error: ${$('error').textContent}`);
  const pre = document.createElement('pre');
  pre.id = 'selftest';
  pre.textContent = JSON.stringify(out);
  document.body.appendChild(pre);
}

// ---- start -----------------------------------------------------------------------------------

async function main() {
  M = await createFacet({ facetGlsl: brdfGlsl });
  api = wrap();
  check(api.disneyParams());
  DISNEY_LIST = JSON.parse(api.text());
  [PARAMS, defaults] = controlsOf(DISNEY_LIST);
  check(api.openpbrParams());
  OPENPBR_LIST = JSON.parse(api.text());
  [OPENPBR_PARAMS, openpbrDefaults] = controlsOf(OPENPBR_LIST);
  let restored = false;
  try { restored = loadState(location.hash); } catch (e) { showError(`link: ${e.message}`); }
  if (!restored) state.materials = [newMaterial('material 1')];
  uploadAll();
  startSphereWorkers();
  syncViewControls();
  renderList(); renderParams(); redraw();

  const bindView = (id, key, parse) => $(id).addEventListener('input', () => {
    state.view[key] = parse($(id));
    syncViewControls(); redraw(); saveState();
  });
  bindView('theta-i', 'thetaI', e => Number(e.value));
  bindView('polar-log', 'polarLog', e => e.checked);
  bindView('exposure', 'exposure', e => Number(e.value));
  bindView('gamma', 'gamma', e => Number(e.value));
  bindView('slice-log', 'sliceLog', e => e.checked);
  bindView('albedo-white', 'white', e => e.checked);
  bindView('sphere-light', 'light', e => Number(e.value));
  bindView('sphere-theta', 'lightTheta', e => Number(e.value));
  bindView('sphere-spp', 'spp', e => Number(e.value));
  $('sphere-exposure').addEventListener('input', () => {
    state.view.sphereExposure = Number($('sphere-exposure').value);
    syncViewControls(); drawSphere(); saveState();
  });
  // A map lights the sphere by itself (the directional light off, as `facet plot sphere --env`).
  $('sphere-env').addEventListener('change', () => {
    const v = state.view;
    v.sphereEnv = $('sphere-env').value;
    v.light = v.sphereEnv === 'light' ? 3 : 0;
    syncViewControls(); restartSphere(false); saveState();
  });
  fetch('env/hall.hdr', { method: 'HEAD' }).then(r => { if (!r.ok) document.querySelector('#sphere-env option[value=hall]').remove(); })
    .catch(() => {});
  let resizing = 0;  // the views follow the window's width, once it rests
  window.addEventListener('resize', () => { clearTimeout(resizing); resizing = setTimeout(redraw, 100); });
  $('model').addEventListener('change', () => {
    const m = state.materials[state.selected];
    const to = $('model').value;
    // openpbr and the Disney models have different parameters: a switch between them starts from
    // the new model's defaults; between the two Disney models the sliders stay.
    if ((to === 'openpbr') !== (m.model === 'openpbr')) m.params = newMaterial(m.name, to).params;
    m.model = to;
    const err = upload(state.selected);
    renderParams(); showError(err); redraw(); saveState();
  });
  $('add').addEventListener('click', () => {
    if (state.materials.length >= MAX_MATERIALS) return showError(`at most ${MAX_MATERIALS} materials`);
    state.materials.push(newMaterial(`material ${state.materials.length + 1}`));
    state.selected = state.materials.length - 1; uploadAll(); renderList(); renderParams(); redraw(); saveState();
  });
  $('duplicate').addEventListener('click', () => {
    if (state.materials.length >= MAX_MATERIALS) return showError(`at most ${MAX_MATERIALS} materials`);
    const c = JSON.parse(JSON.stringify(state.materials[state.selected]));
    c.name += ' copy';
    state.materials.push(c);
    state.selected = state.materials.length - 1; uploadAll(); renderList(); renderParams(); redraw(); saveState();
  });
  $('remove').addEventListener('click', () => {
    if (state.materials.length <= 1) return;
    state.materials.splice(state.selected, 1);
    state.selected = Math.max(0, state.selected - 1); uploadAll(); renderList(); renderParams(); redraw(); saveState();
  });
  // The lobe rotates by dragging, or by the arrow keys when focused.
  const rotate = (de, da) => {
    state.view.elevation = Math.max(-10, Math.min(89, state.view.elevation + de));
    state.view.azimuth = ((state.view.azimuth + da + 540) % 360) - 180;
    scheduleLobe(); saveState();
  };
  let drag = null;
  $('lobe').addEventListener('pointerdown', e => { drag = [e.clientX, e.clientY]; $('lobe').setPointerCapture(e.pointerId); });
  $('lobe').addEventListener('pointermove', e => {
    if (!drag) return;
    rotate(Math.round((e.clientY - drag[1]) * 0.5), Math.round(-(e.clientX - drag[0]) * 0.5));
    drag = [e.clientX, e.clientY];
  });
  $('lobe').addEventListener('pointerup', () => { drag = null; });
  $('lobe').addEventListener('keydown', e => {
    const step = { ArrowUp: [5, 0], ArrowDown: [-5, 0], ArrowLeft: [0, 5], ArrowRight: [0, -5] }[e.key];
    if (step) { e.preventDefault(); rotate(step[0], step[1]); }
  });
  $('export-csv').addEventListener('click', exportCsv);
  $('export-png').addEventListener('click', exportPng);
  $('copy-link').addEventListener('click', () => navigator.clipboard && navigator.clipboard.writeText(location.href));
  document.addEventListener('dragover', e => { e.preventDefault(); document.body.classList.add('dragging'); });
  document.addEventListener('dragleave', () => document.body.classList.remove('dragging'));
  document.addEventListener('drop', async e => {
    e.preventDefault(); document.body.classList.remove('dragging');
    for (const f of e.dataTransfer.files) {
      try { addFile(f.name, new Uint8Array(await f.arrayBuffer())); } catch (err) { showError(`${f.name}: ${err.message}`); }
    }
  });
  if (new URLSearchParams(location.search).has('selftest')) await selftest();
}

main().catch(e => { showError(e.message); setStatus('facet failed to load'); console.error(e); });
