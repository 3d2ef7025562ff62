// facet explorer: the lit sphere's Web Worker (docs/explorer.md). It runs its own copy of facet's
// WebAssembly module and computes whole passes of plot::SphereTracer — the estimator of
// `facet plot sphere` — for the passes the page gives it (worker w of n takes w, w + n, …), and
// posts each pass's radiance buffer back; the page sums them in pass order. Between blocks of
// rows it yields, so that a new job (a slider moved) replaces the running one at once.
'use strict';
importScripts('facet_explorer.js');

let M = null, api = null;
let job = 0;            // the job being run; a newer 'start' bumps it and the old loop stops
const envCache = {};    // url -> path in the module's file system
const ready = createFacet().then(m => {
  M = m;
  const s = (name, args) => M.cwrap(name, 'string', args);
  api = {
    setInline: s('fx_set_inline', ['number', 'string']),
    setJson: s('fx_set_json', ['number', 'string', 'string']),
    setMerl: s('fx_set_merl', ['number', 'string', 'string']),
    env: s('fx_sphere_env', ['string', 'string', 'number', 'number']),
    begin: s('fx_sphere_begin', ['number', 'number', 'number', 'number', 'number', 'number', 'number']),
    pass: s('fx_sphere_pass', ['number', 'number', 'number']),
  };
});

function check(err) { if (err) throw new Error(err); }

// A macrotask boundary without setTimeout's clamping: lets queued messages in.
function yieldToMessages() {
  return new Promise(resolve => { const c = new MessageChannel(); c.port1.onmessage = () => resolve(); c.port2.postMessage(0); });
}

async function environment(env) {
  if (env.kind !== 'map') return check(api.env(env.kind, '', env.rotation, env.strength));
  if (!envCache[env.url]) {
    const resp = await fetch(env.url);
    if (!resp.ok) throw new Error(`${env.url}: HTTP ${resp.status}`);
    const path = `/env/${Object.keys(envCache).length}.hdr`;
    M.FS.mkdirTree('/env');
    M.FS.writeFile(path, new Uint8Array(await resp.arrayBuffer()));
    envCache[env.url] = path;
  }
  check(api.env('map', envCache[env.url], env.rotation, env.strength));
}

function material(m) {
  if (m.kind === 'merl') {
    if (m.bytes) { M.FS.mkdirTree(m.path.slice(0, m.path.lastIndexOf('/')) || '/'); M.FS.writeFile(m.path, m.bytes); }
    return check(api.setMerl(0, m.path, m.name));
  }
  if (m.kind === 'json') return check(api.setJson(0, m.text, m.name));
  check(api.setInline(0, m.text));
}

async function run(msg) {
  const id = msg.job;
  try {
    await environment(msg.env);
    if (job !== id) return;
    material(msg.material);
    const o = msg.sphere;
    check(api.begin(0, o.resolution, o.lightTheta, o.lightPhi, o.light, o.ambient, o.samples));
    const rowsPerBlock = Math.max(1, Math.floor(16384 / o.resolution));
    for (let pass = msg.first; pass < msg.passes; pass += msg.stride) {
      for (let row = 0; row < o.resolution; row += rowsPerBlock) {
        check(api.pass(pass, row, row + rowsPerBlock));
        await yieldToMessages();
        if (job !== id) return;
      }
      const ptr = M._fx_sphere_buffer() / 4, n = o.resolution * o.resolution * 3;
      const buf = M.HEAPF32.slice(ptr, ptr + n);
      postMessage({ job: id, pass, buf }, [buf.buffer]);
    }
  } catch (e) {
    if (job === id) postMessage({ job: id, error: e.message });
  }
}

onmessage = async e => {
  const msg = e.data;
  job = msg.job;  // a new job supersedes the running one, which stops at its next yield
  await ready;
  if (msg.type === 'start' && job === msg.job) run(msg);
};
