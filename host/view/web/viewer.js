// envbake view: the page. Picks a job and one of its stored encodings, draws the sky at a chosen level and the
// sphere row lit by the bake, and lists the manifest's figures beside them. Drag to look around.
"use strict";

(function () {
  const $ = (id) => document.getElementById(id);
  const state = { jobs: [], manifest: null, base: "", encodings: [], scene: null, yaw: 0, pitch: 0, loading: 0 };
  let renderer = null;

  function status(text) { $("status").textContent = text; }

  function option(select, value, label) {
    const o = document.createElement("option");
    o.value = value;
    o.textContent = label;
    select.appendChild(o);
  }

  function pct(v) { return typeof v === "number" ? (100 * v).toFixed(2) + "%" : "-"; }

  function levelError(level) {
    const e = level.error || {};
    if (typeof e.estimated_rel_rmse === "number") return pct(e.estimated_rel_rmse) + " est.";
    if (typeof e.energy_relative_error === "number") return "exact filter";
    return "-";
  }

  function figuresHtml(m) {
    const p = m.products || {}, spec = p.specular || {}, ir = p.irradiance || {};
    let h = "<table><tr><th>level</th><th>face</th><th>roughness</th><th>error</th></tr>";
    for (const l of spec.levels || [])
      h += `<tr><td>${l.level}</td><td>${l.face_size}</td><td>${Number(l.roughness).toFixed(3)}</td><td>${levelError(l)}</td></tr>`;
    h += "</table>";
    if (spec.error_target !== undefined) h += `<p>error target ${pct(spec.error_target)} relRMSE; mapping ${(spec.roughness_mapping || {}).name || "envbake"}</p>`;
    if (ir.sh9 && ir.sh9.error) h += `<p>SH9 vs the irradiance cube: ${pct(ir.sh9.error.rel_rmse)} relRMSE, worst texel ${pct(ir.sh9.error.max_rel_error)}</p>`;
    const bytes = state.encodings.map((e) => `${e.key}: ${e.bytes} bytes`).join("<br>");
    if (bytes) h += `<p>${bytes}</p>`;
    const shown = new Set(state.encodings.flatMap((e) => (e.container ? [e.container.path] : e.levels.flat())));
    const hidden = (m.files || []).filter((f) => f.product === "specular" && !shown.has(f.path) && f.format !== "text");
    if (hidden.length) h += `<p class="hint">not drawn here: ${hidden.map((f) => f.path).slice(0, 4).join(", ")}${hidden.length > 4 ? " ..." : ""} (another engine's frame, a supercompressed or block-compressed container, or a layout other than faces)</p>`;
    for (const w of m.warnings || []) h += `<p class="warn">${w}</p>`;
    return h;
  }

  function encodingBytes(m, enc) {
    if (enc.container) return enc.container.bytes || 0;
    const paths = new Set(enc.levels.flat());
    return (m.files || []).filter((f) => paths.has(f.path)).reduce((s, f) => s + (f.bytes || 0), 0);
  }

  async function loadJob(index) {
    state.base = "/jobs/" + index + "/";
    state.manifest = await EnvbakeAssets.fetchJson(state.base + "manifest.json");
    state.encodings = EnvbakeAssets.cubeEncodings(state.manifest, "specular");
    state.encodings.forEach((e) => (e.bytes = encodingBytes(state.manifest, e)));
    const sel = $("encoding");
    sel.innerHTML = "";
    state.encodings.forEach((e, i) => option(sel, i, e.key));
    $("figures").innerHTML = figuresHtml(state.manifest);
    if (!state.encodings.length) throw new Error("this job stores no specular cube as EXR or PNG faces");
    await loadEncoding(0);
  }

  async function loadEncoding(i) {
    status("loading " + state.encodings[i].key);
    const enc = state.encodings[i];
    state.scene = await EnvbakeAssets.loadScene(renderer, state.base, state.manifest, enc);
    const specular = state.scene.specular;
    $("level").max = specular.levels - 1;
    status(`${enc.key}: ${specular.levels} levels, face ${specular.size}`);
    draw();
  }

  function viewRotation() {
    const e = new THREE.Euler(state.pitch, state.yaw, 0, "YXZ");
    return new THREE.Matrix3().setFromMatrix4(new THREE.Matrix4().makeRotationFromEuler(e));
  }

  function draw() {
    if (!state.scene) return;
    const canvas = renderer.domElement, w = canvas.clientWidth, h = canvas.clientHeight;
    renderer.setSize(w, h, false);
    const s = Object.assign({}, state.scene, {
      exposure: state.scene.baseExposure * Math.pow(2, Number($("exposure").value)),
      toneMap: $("tonemap").value === "1", diffuse: $("diffuse").value, viewToWorld: viewRotation(),
    });
    $("level-value").textContent = `${$("level").value} (r ${s.levelRoughness[Number($("level").value)].toFixed(2)})`;
    $("exposure-value").textContent = `${$("exposure").value} (x${s.exposure.toPrecision(3)})`;
    renderer.setRenderTarget(null);
    renderer.clear();
    EnvbakeShading.drawSky(renderer, s, { fovDeg: 75, aspect: w / h, level: Number($("level").value) });
    const size = Math.max(48, Math.min(96, Math.floor((w - 360) / 13)));
    EnvbakeShading.drawSpheres(renderer, s, EnvbakeShading.sphereTiles(8, h - 2 * size - 24, size), h);
  }

  function dragToLook(canvas) {
    let last = null;
    canvas.addEventListener("pointerdown", (e) => (last = [e.clientX, e.clientY]));
    window.addEventListener("pointerup", () => (last = null));
    window.addEventListener("pointermove", (e) => {
      if (!last) return;
      state.yaw -= (e.clientX - last[0]) * 0.005;
      state.pitch = Math.max(-1.5, Math.min(1.5, state.pitch - (e.clientY - last[1]) * 0.005));
      last = [e.clientX, e.clientY];
      draw();
    });
  }

  function wire() {
    $("job").addEventListener("change", (e) => loadJob(Number(e.target.value)).catch(fail));
    $("encoding").addEventListener("change", (e) => loadEncoding(Number(e.target.value)).catch(fail));
    for (const id of ["level", "exposure", "tonemap", "diffuse"]) $(id).addEventListener("input", draw);
    window.addEventListener("resize", draw);
    dragToLook($("view"));
  }

  function fail(e) {
    status("error: " + (e && e.message ? e.message : e));
    document.body.dataset.state = "error";
  }

  async function start() {
    renderer = EnvbakeShading.createRenderer($("view"));
    renderer.setPixelRatio(1);
    wire();
    state.jobs = await EnvbakeAssets.fetchJson("/jobs.json");
    state.jobs.forEach((j) => option($("job"), j.index, j.name));
    const params = new URLSearchParams(location.search);
    state.yaw = Number(params.get("yaw") || 0);
    state.pitch = Number(params.get("pitch") || 0);
    await loadJob(Number(params.get("job") || 0));
    if (params.has("level")) { $("level").value = params.get("level"); draw(); }
    document.body.dataset.state = "drawn";
  }

  envbakeScripts.then(start).catch(fail);
})();
