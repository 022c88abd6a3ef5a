// envbake view: a job's baked files as WebGL2 textures, loaded through three.js r111 the way an engine loads them.
//
// - Cube maps come from the manifest's faces-layout files (+X, -X, +Y, -Y, +Z, -Z per level; docs/conventions.md):
//   each face's top row is uploaded first, with no flip and no swap. OpenEXR faces go through THREE.EXRLoader,
//   which returns the bottom row first, so its rows are put back in file order. PNG faces (RGBM, RGBD) are
//   THREE.CubeTextureLoader images, uploaded as stored bytes (no premultiplication, no colour conversion), and
//   decoded in the shader by the manifest's formula (viewer_shading.js).
// - Every level is a mip of one cube texture, and TEXTURE_MAX_LEVEL is set to the last one baked: WebGL2 needs
//   that for a chain that stops above 1 x 1 (three.js r111 does not set it).
// - KTX2 and DDS cubes with half or float texels (the Filament, glTF and Unity presets) are read by
//   viewer_containers.js into the same kind of cube texture, level by level and face by face as stored.
// - The DFG LUT is dfg/dfg.exr, row 0 (roughness 0) at t = 0.
"use strict";

const EnvbakeAssets = (function () {
  const FACE_ORDER = ["+X", "-X", "+Y", "-Y", "+Z", "-Z"];

  async function fetchOk(url) {
    const r = await fetch(url, { cache: "no-store" });
    if (!r.ok) throw new Error(url + ": HTTP " + r.status);
    return r;
  }
  async function fetchJson(url) { return (await fetchOk(url)).json(); }
  async function fetchBuffer(url) { return (await fetchOk(url)).arrayBuffer(); }

  // EXRLoader's RGBA float rows come bottom row first; back to the file's order (top row first).
  function rowsInFileOrder(data, width, height) {
    const rowLength = width * 4, out = new Float32Array(data.length);
    for (let y = 0; y < height; ++y)
      out.set(data.subarray((height - 1 - y) * rowLength, (height - y) * rowLength), y * rowLength);
    return out;
  }

  async function exrImage(url) {
    const parsed = new THREE.EXRLoader().setDataType(THREE.FloatType).parse(await fetchBuffer(url));
    return { width: parsed.width, height: parsed.height, data: rowsInFileOrder(parsed.data, parsed.width, parsed.height) };
  }

  function exrDataTexture(img) {
    const t = new THREE.DataTexture(img.data, img.width, img.height, THREE.RGBAFormat, THREE.FloatType);
    t.flipY = false;
    t.generateMipmaps = false;
    return t;
  }

  function pngImage(url) {
    return new Promise((resolve, reject) =>
      new THREE.ImageLoader().load(url, resolve, undefined, () => reject(new Error(url + ": not loaded"))));
  }

  // The decode the shader applies to a texel (viewer_shading.js): 0 linear, 1 RGBM, 2 RGBD.
  function decodeOf(entry) {
    if (entry.format !== "png") return { kind: 0, range: 1, gamma: 1 };
    return { kind: entry.encoding === "rgbd" ? 2 : 1, range: entry.range, gamma: entry.gamma };
  }

  function encodingKey(f) {
    return f.format === "png" ? "png " + f.encoding + " " + (f.preset || "") + " range " + f.range : f.format + " " + f.pixel;
  }

  // The stored encodings of a cube product that load as a GL cube: faces layout, envbake's frame, EXR or PNG.
  // Each is {key, decode, levels: [[6 paths in face order], ...]}, level 0 first.
  function cubeEncodings(manifest, product) {
    const groups = new Map();
    for (const f of manifest.files) {
      if (f.product !== product || f.layout !== "faces" || f.frame || !f.face) continue;
      if (f.format !== "exr" && f.format !== "png") continue;
      const key = encodingKey(f);
      if (!groups.has(key)) groups.set(key, { key: key, decode: decodeOf(f), levels: [] });
      const level = f.level || 0, g = groups.get(key);
      while (g.levels.length <= level) g.levels.push(new Array(6));
      g.levels[level][FACE_ORDER.indexOf(f.face)] = f.path;
    }
    const faces = [...groups.values()].filter((g) => g.levels.every((l) => l.every((p) => p)));
    return faces.concat(containerEncodings(manifest, product));
  }

  // KTX2 and DDS cube files in envbake's frame with half or float texels and no supercompression
  // (viewer_containers.js reads those): {key, decode, levels, container}.
  function containerEncodings(manifest, product) {
    return manifest.files
      .filter((f) => f.product === product && (f.format === "ktx2" || f.format === "dds") && f.faces === 6 && !f.frame &&
                     (f.pixel === "half" || f.pixel === "float") && (f.supercompression || "none") === "none")
      .map((f) => ({ key: f.format + " " + f.pixel + (f.engine ? " (" + f.engine + ")" : ""), decode: decodeOf(f),
                     levels: [[f.path]], container: f }));
  }

  async function containerLevels(base, entry) {
    const parsed = EnvbakeContainers.parseCube(await fetchBuffer(base + entry.path), entry.format);
    const type = parsed.pixel === "half" ? THREE.HalfFloatType : THREE.FloatType;
    return parsed.levels.map((faces) => faces.map((img) => {
      const t = new THREE.DataTexture(img.data, img.width, img.height, THREE.RGBAFormat, type);
      t.flipY = false;
      t.generateMipmaps = false;
      return t;
    }));
  }

  // three.js uploads a cube texture when a draw first uses it; this draw does it now.
  function upload(renderer, texture) {
    const material = new THREE.ShaderMaterial({
      uniforms: { cube: { value: texture } },
      vertexShader: "void main() { gl_Position = vec4(position.xy, 0.0, 1.0); }",
      fragmentShader: "uniform samplerCube cube; void main() { gl_FragColor = textureCube(cube, vec3(1.0, 0.0, 0.0)); }",
    });
    const quad = new THREE.PlaneBufferGeometry(2, 2), scene = new THREE.Scene();
    scene.add(new THREE.Mesh(quad, material));
    const target = new THREE.WebGLRenderTarget(1, 1);
    renderer.setRenderTarget(target);
    renderer.render(scene, new THREE.Camera());
    renderer.setRenderTarget(null);
    target.dispose();
    material.dispose();
    quad.dispose();
  }

  function limitMipLevels(renderer, texture, lastLevel) {
    upload(renderer, texture);
    const gl = renderer.getContext();
    renderer.state.bindTexture(gl.TEXTURE_CUBE_MAP, renderer.properties.get(texture).__webglTexture);
    gl.texParameteri(gl.TEXTURE_CUBE_MAP, gl.TEXTURE_MAX_LEVEL, lastLevel);
  }

  function cubeFromLevels(faceLevels, type) {
    const texture = new THREE.CubeTexture(faceLevels[0]);
    texture.mipmaps = faceLevels.slice(1).map((faces) => ({ image: faces }));
    texture.format = THREE.RGBAFormat;
    texture.type = type;
    texture.encoding = THREE.LinearEncoding;
    texture.minFilter = THREE.LinearMipmapLinearFilter;
    texture.magFilter = THREE.LinearFilter;
    texture.generateMipmaps = false;
    texture.flipY = false;
    texture.premultiplyAlpha = false;
    texture.needsUpdate = true;
    return texture;
  }

  // One stored encoding of a cube product as a texture: {texture, levels, size, decode}.
  async function loadCube(renderer, base, encoding) {
    const isData = encoding.decode.kind === 0;
    const faceLevels = encoding.container ? await containerLevels(base, encoding.container) :
      await Promise.all(encoding.levels.map((paths) =>
        Promise.all(paths.map((p) => (isData ? exrImage(base + p).then(exrDataTexture) : pngImage(base + p))))));
    const type = !isData ? THREE.UnsignedByteType : faceLevels[0][0].type;
    const texture = cubeFromLevels(faceLevels, type);
    limitMipLevels(renderer, texture, faceLevels.length - 1);
    const first = isData ? faceLevels[0][0].image : faceLevels[0][0];
    return { texture: texture, levels: faceLevels.length, size: first.width, decode: encoding.decode };
  }

  // The DFG LUT (dfg/dfg.exr) as a 2D texture, or null when the job bakes none.
  async function loadDfg(base, manifest) {
    const entry = manifest.files.find((f) => f.product === "dfg" && f.format === "exr");
    if (!entry) return null;
    const img = await exrImage(base + entry.path);
    const t = exrDataTexture(img);
    t.minFilter = THREE.LinearFilter;
    t.magFilter = THREE.LinearFilter;
    t.wrapS = t.wrapT = THREE.ClampToEdgeWrapping;
    t.needsUpdate = true;
    const dfg = (manifest.products || {}).dfg || {};
    return { texture: t, multiscatter: dfg.variant === "multiscatter" };
  }

  // The SH9 irradiance coefficients E (9 RGB rows) from the manifest, or null.
  function sh9Irradiance(manifest) {
    const ir = (manifest.products || {}).irradiance;
    return ir && ir.sh9 && ir.sh9.irradiance ? ir.sh9.irradiance : null;
  }

  // Each level's perceptual roughness, from the manifest (ascending).
  function levelRoughness(manifest, levelCount) {
    const spec = (manifest.products || {}).specular || {};
    const levels = spec.levels || [];
    const r = [];
    for (let k = 0; k < levelCount; ++k)
      r.push(levels[k] && levels[k].roughness !== undefined ? levels[k].roughness : levelCount > 1 ? k / (levelCount - 1) : 0);
    return r;
  }

  // Everything the shading needs for one stored specular encoding (viewer_shading.js's scene): the chain, the
  // irradiance cube (in the same format where the job stores one, else its first), the DFG LUT, SH9, each level's
  // roughness and preview.png's exposure.
  async function loadScene(renderer, base, manifest, encoding) {
    const specular = await loadCube(renderer, base, encoding);
    const format = (e) => e.key.split(" ")[0];
    const irEncodings = cubeEncodings(manifest, "irradiance");
    const irEnc = irEncodings.find((e) => format(e) === format(encoding)) || irEncodings[0];
    const preview = (manifest.files || []).find((f) => f.product === "preview") || {};
    return {
      specular: specular, irradiance: irEnc ? await loadCube(renderer, base, irEnc) : null,
      dfg: await loadDfg(base, manifest), sh9: sh9Irradiance(manifest),
      levelRoughness: levelRoughness(manifest, specular.levels), baseExposure: preview.exposure || 1,
    };
  }

  return { fetchJson, cubeEncodings, loadCube, loadScene, FACE_ORDER };
})();
