// The browser test's probes (tests/browser/browser_test.cpp). For each case of cases.json it loads a job's stored
// specular encoding into one WebGL2 cube texture through the viewer's loader (host/view/web/viewer_assets.js) and
// reads textureLod(cube, d, lod) at each probe into an RGBA32F target: the GPU's seamless bilinear filter, its mip
// selection and the viewer's decode. A probe is (x, y, z, w): w is the lod, or for a case with an engine's lod rule
// the perceptual roughness, which this page turns into that engine's lod by the engine's own formula:
//   envbake, gltf: lod = r (K - 1)   (glTF-Sample-Viewer ibl.glsl: lod = roughness * float(u_MipCount - 1))
//   filament: lod = (K - 1) r (2 - r)   (Filament shaders/src/light_indirect.fs, perceptualRoughnessToLod)
//   unity: lod = 6 r (1.7 - 0.7 r)   (Unity ImageBasedLighting.hlsl PerceptualRoughnessToMipmapLevel,
//          UNITY_SPECCUBE_LOD_STEPS 6)
// Then it renders preview.png's sphere rows with the viewer's shading and returns their bytes.
"use strict";

(async function () {
  const out = document.getElementById("result");
  const ENGINE_LOD = {
    envbake: (r, K) => r * (K - 1),
    filament: (r, K) => (K - 1) * r * (2 - r),
    unity: (r) => 6 * r * (1.7 - 0.7 * r),
  };

  function probeMaterial(cube, probes) {
    const frag = `
      uniform sampler2D probes;
      void main() {
        vec4 p = texelFetch(probes, ivec2(int(gl_FragCoord.x), 0), 0);
        gl_FragColor = vec4(specularAt(p.xyz, p.w), 1.0);
      }`;
    const uniforms = EnvbakeShading.specularUniforms({ specular: cube, exposure: 1, toneMap: false });
    uniforms.probes = { value: probes };
    return new THREE.ShaderMaterial({
      uniforms: uniforms,
      vertexShader: "void main() { gl_Position = vec4(position.xy, 0.0, 1.0); }",
      fragmentShader: EnvbakeShading.COMMON + frag,
    });
  }

  function readProbes(renderer, cube, probes) {
    const n = probes.length, data = new Float32Array(4 * n);
    probes.forEach((p, i) => data.set(p, 4 * i));
    const tex = new THREE.DataTexture(data, n, 1, THREE.RGBAFormat, THREE.FloatType);
    tex.needsUpdate = true;
    const target = new THREE.WebGLRenderTarget(n, 1, { type: THREE.FloatType, depthBuffer: false });
    const scene = new THREE.Scene();
    scene.add(new THREE.Mesh(new THREE.PlaneBufferGeometry(2, 2), probeMaterial(cube, tex)));
    renderer.setRenderTarget(target);
    renderer.render(scene, new THREE.Camera());
    const px = new Float32Array(4 * n);
    renderer.readRenderTargetPixels(target, 0, 0, n, 1, px);
    renderer.setRenderTarget(null);
    target.dispose();
    const values = [];
    for (let i = 0; i < n; ++i) values.push([px[4 * i], px[4 * i + 1], px[4 * i + 2]]);
    return values;
  }

  async function job(index) {
    const base = "/jobs/" + index + "/";
    return { base: base, manifest: await EnvbakeAssets.fetchJson(base + "manifest.json") };
  }

  function encodingOf(j, format) {
    const e = EnvbakeAssets.cubeEncodings(j.manifest, "specular").find((x) => x.key.startsWith(format));
    if (!e) throw new Error(j.base + ": no " + format + " specular faces");
    return e;
  }

  async function runCase(renderer, c) {
    const j = await job(c.job);
    const cube = await EnvbakeAssets.loadCube(renderer, j.base, encodingOf(j, c.format));
    if (c.lod_rule && !ENGINE_LOD[c.lod_rule]) throw new Error("no lod rule " + c.lod_rule);
    const rule = c.lod_rule ? ENGINE_LOD[c.lod_rule] : null;
    const probes = c.probes.map((p) => (rule ? [p[0], p[1], p[2], rule(p[3], cube.levels)] : p));
    return { name: c.name, levels: cube.levels, values: readProbes(renderer, cube, probes) };
  }

  async function spheres(renderer, s) {
    const j = await job(s.job);
    const scene = await EnvbakeAssets.loadScene(renderer, j.base, j.manifest, encodingOf(j, "exr"));
    Object.assign(scene, { exposure: scene.baseExposure, toneMap: true, diffuse: "cube" });
    const img = EnvbakeShading.renderPreviewSpheres(renderer, scene, s.width);
    let bin = "";
    for (let i = 0; i < img.rgba.length; ++i) bin += String.fromCharCode(img.rgba[i]);
    return { width: img.width, height: img.height, rgba_base64: btoa(bin) };
  }

  try {
    await envbakeScripts;
    const renderer = EnvbakeShading.createRenderer(document.getElementById("probe"));
    renderer.setPixelRatio(1);
    const spec = await EnvbakeAssets.fetchJson("cases.json");
    const result = { cases: [] };
    for (const c of spec.cases) result.cases.push(await runCase(renderer, c));
    if (spec.spheres) result.spheres = await spheres(renderer, spec.spheres);
    out.textContent = JSON.stringify(result);
  } catch (e) {
    out.textContent = JSON.stringify({ error: String(e && e.message ? e.message : e) });
  }
})();
