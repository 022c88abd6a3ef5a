// envbake view: the sky and the spheres, shaded with the split sum of preview.png (host/products/preview.h), in
// GLSL ES 3.0 through three.js r111's ShaderMaterial.
//
//   texel(c)    the stored value decoded after the GPU's filtering, as an engine decodes: linear, RGBM
//               (C.rgb * C.a * range)^gamma, or RGBD C.rgb^gamma * (range / 255) / C.a (host/io/ldr_encoding.h);
//   lod(r)      preview's blend: linear in roughness between the two levels whose manifest roughness brackets r,
//               clamped to the first and last, so lod = lo + (r - r_lo) / (r_hi - r_lo); a level at its own
//               roughness is read exactly;
//   specular  = texel(textureLod(specular, R, lod(r))) * (f0 * scale + bias), (scale, bias) the DFG LUT at (n.v, r)
//               (bilinear, clamped to its outer texel centres; a multiscatter LUT's (bias, scale + bias) read back),
//               or Karis' EnvBRDFApprox without a LUT;
//   diffuse   = albedo * irradiance(n) * (1 - (f0 * scale + bias)), irradiance the cube's texel or E(n) / pi of
//               SH9 (docs/conventions.md);
//   sphere      an orthographic view along -Z of the camera: pixel centre (x, y) in [-1, 1]^2 on the disc has
//               n = (x, y, sqrt(1 - x^2 - y^2)), v = (0, 0, 1), R = 2 (n.v) n - v, turned into the world by the
//               camera's rotation (identity: preview.png's spheres);
//   output      ACES fitted (Narkowicz 2015) of exposure * c, then the sRGB curve, into an RGBA8 target; or plain
//               clamp without the ACES curve.
"use strict";

const EnvbakeShading = (function () {
  const MAX_LEVELS = 16;

  const COMMON = `
    precision highp float;
    uniform samplerCube specular;
    uniform int specularDecode; uniform float specularRange; uniform float specularGamma;
    uniform float exposure; uniform int toneMap;
    vec3 decodeTexel(vec4 c, int kind, float range, float gamma) {
      if (kind == 1) return pow(c.rgb * c.a * range, vec3(gamma));
      if (kind == 2) return pow(c.rgb, vec3(gamma)) * (range / 255.0) / c.a;
      return c.rgb;
    }
    vec3 specularAt(vec3 dir, float lod) {
      return decodeTexel(textureLod(specular, dir, lod), specularDecode, specularRange, specularGamma);
    }
    float aces(float x) {
      x = min(x, 1e4);
      return clamp((x * (2.51 * x + 0.03)) / (x * (2.43 * x + 0.59) + 0.14), 0.0, 1.0);
    }
    float srgb(float f) { return f <= 0.0031308 ? 12.92 * f : 1.055 * pow(f, 1.0 / 2.4) - 0.055; }
    vec4 display(vec3 c) {
      vec3 x = max(exposure * c, vec3(0.0));
      vec3 f = toneMap == 1 ? vec3(aces(x.r), aces(x.g), aces(x.b)) : clamp(x, 0.0, 1.0);
      return vec4(srgb(f.r), srgb(f.g), srgb(f.b), 1.0);
    }`;

  const SPHERE = `
    uniform float levelRoughness[${MAX_LEVELS}]; uniform int levelCount;
    uniform samplerCube irradiance;
    uniform int irradianceDecode; uniform float irradianceRange; uniform float irradianceGamma;
    uniform bool useSh9; uniform vec3 sh9[9];
    uniform sampler2D dfg; uniform bool hasDfg; uniform bool multiscatter;
    uniform vec4 tile; uniform float targetHeight;   // tile: x, y (top-left, target pixels from the top), w, h
    uniform float roughness; uniform float f0; uniform float albedo;
    uniform mat3 viewToWorld;
    float lodFor(float r) {
      if (levelCount <= 1 || r <= levelRoughness[0]) return 0.0;
      if (r >= levelRoughness[levelCount - 1]) return float(levelCount - 1);
      for (int k = 1; k < ${MAX_LEVELS}; ++k) {
        if (k >= levelCount) break;
        if (r < levelRoughness[k]) {
          float span = levelRoughness[k] - levelRoughness[k - 1];
          return float(k - 1) + (span > 0.0 ? (r - levelRoughness[k - 1]) / span : 0.0);
        }
      }
      return float(levelCount - 1);
    }
    vec2 envBrdfApprox(float nv, float r) {
      vec4 c = r * vec4(-1.0, -0.0275, -0.572, 0.022) + vec4(1.0, 0.0425, 1.04, -0.04);
      float a = min(c.x * c.x, exp2(-9.28 * nv)) * c.x + c.y;
      return vec2(-1.04 * a + c.z, 1.04 * a + c.w);
    }
    vec2 envBrdf(float nv, float r) {
      nv = clamp(nv, 0.0, 1.0); r = clamp(r, 0.0, 1.0);
      if (!hasDfg) return envBrdfApprox(nv, r);
      vec2 rg = texture(dfg, vec2(nv, r)).rg;
      return multiscatter ? vec2(rg.g - rg.r, rg.r) : rg;
    }
    vec3 shIrradiance(vec3 n) {
      vec3 e = 0.282095 * sh9[0] + 0.488603 * (n.y * sh9[1] + n.z * sh9[2] + n.x * sh9[3]) +
               1.092548 * (n.x * n.y * sh9[4] + n.y * n.z * sh9[5] + n.x * n.z * sh9[7]) +
               0.315392 * (3.0 * n.z * n.z - 1.0) * sh9[6] + 0.546274 * (n.x * n.x - n.y * n.y) * sh9[8];
      return e / 3.14159265358979;
    }
    vec3 diffuseAt(vec3 n) {
      if (useSh9) return shIrradiance(n);
      return decodeTexel(textureLod(irradiance, n, 0.0), irradianceDecode, irradianceRange, irradianceGamma);
    }
    void main() {
      vec2 p = vec2(gl_FragCoord.x - tile.x, targetHeight - gl_FragCoord.y - tile.y);  // pixel centre, from the top
      float x = 2.0 * p.x / tile.z - 1.0, y = 1.0 - 2.0 * p.y / tile.w, rr = x * x + y * y;
      if (rr > 1.0) discard;
      vec3 n = vec3(x, y, sqrt(1.0 - rr));
      vec3 refl = 2.0 * n.z * n - vec3(0.0, 0.0, 1.0);
      vec2 brdf = envBrdf(n.z, roughness);
      float e = f0 * brdf.x + brdf.y;
      vec3 c = e * specularAt(viewToWorld * refl, lodFor(roughness));
      if (albedo > 0.0) c += albedo * (1.0 - e) * diffuseAt(viewToWorld * n);
      gl_FragColor = display(c);
    }`;

  const SKY = `
    uniform mat3 viewToWorld; uniform float tanHalfFov; uniform float aspect; uniform float skyLevel;
    varying vec2 ndc;
    void main() {
      vec3 d = viewToWorld * vec3(ndc.x * aspect * tanHalfFov, ndc.y * tanHalfFov, -1.0);
      gl_FragColor = display(specularAt(d, skyLevel));
    }`;

  const QUAD_VERTEX = "varying vec2 ndc; void main() { ndc = position.xy; gl_Position = vec4(position.xy, 0.0, 1.0); }";

  // One full-screen pass per shader, made once: a draw only sets its uniforms.
  const passes = new Map();
  function pass(fragment, uniforms) {
    if (!passes.has(fragment)) {
      const mat = new THREE.ShaderMaterial({
        uniforms: uniforms, vertexShader: QUAD_VERTEX, fragmentShader: COMMON + fragment,
        depthTest: false, depthWrite: false,
      });
      const scene = new THREE.Scene();
      scene.add(new THREE.Mesh(new THREE.PlaneBufferGeometry(2, 2), mat));
      passes.set(fragment, { mat: mat, scene: scene, camera: new THREE.Camera() });
    }
    const p = passes.get(fragment);
    for (const name in uniforms) p.mat.uniforms[name].value = uniforms[name].value;
    return p;
  }

  function padded(values, n) {
    const out = values.slice(0, n);
    while (out.length < n) out.push(out.length ? out[out.length - 1] : 0);
    return out;
  }

  // Uniforms both passes share: the specular cube, its decode and the display.
  function specularUniforms(scene) {
    return {
      specular: { value: scene.specular.texture },
      specularDecode: { value: scene.specular.decode.kind },
      specularRange: { value: scene.specular.decode.range },
      specularGamma: { value: scene.specular.decode.gamma },
      exposure: { value: scene.exposure },
      toneMap: { value: scene.toneMap === false ? 0 : 1 },
      viewToWorld: { value: scene.viewToWorld || new THREE.Matrix3() },
    };
  }

  function sh9Vectors(sh9) {
    const rows = sh9 || new Array(9).fill([0, 0, 0]);
    return rows.map((c) => new THREE.Vector3(c[0], c[1], c[2]));
  }

  function sphereUniforms(scene) {
    const ir = scene.irradiance;
    return Object.assign(specularUniforms(scene), {
      levelRoughness: { value: padded(scene.levelRoughness, MAX_LEVELS) },
      levelCount: { value: scene.specular.levels },
      irradiance: { value: ir ? ir.texture : scene.specular.texture },
      irradianceDecode: { value: ir ? ir.decode.kind : 0 },
      irradianceRange: { value: ir ? ir.decode.range : 1 },
      irradianceGamma: { value: ir ? ir.decode.gamma : 1 },
      useSh9: { value: !ir || scene.diffuse === "sh9" },
      sh9: { value: sh9Vectors(scene.sh9) },
      dfg: { value: scene.dfg ? scene.dfg.texture : null },
      hasDfg: { value: !!scene.dfg },
      multiscatter: { value: !!(scene.dfg && scene.dfg.multiscatter) },
      tile: { value: new THREE.Vector4() },
      targetHeight: { value: 0 },
      roughness: { value: 0 }, f0: { value: 0 }, albedo: { value: 0 },
    });
  }

  // preview.png's sphere row (host/products/preview.h): roughness 0, 0.2 ... 1; metal (f0 0.95) above,
  // dielectric (f0 0.04, albedo 0.8) below; 96 px spheres with 8 px pads, from (x0, y0) down.
  const ROUGHNESS = [0, 0.2, 0.4, 0.6, 0.8, 1];
  const SIZE = 96, PAD = 8;
  function sphereTiles(x0, y0, size) {
    size = size || SIZE;
    const pad = Math.round(size * PAD / SIZE), tiles = [];
    ROUGHNESS.forEach((r, s) => {
      const x = x0 + s * (size + pad);
      tiles.push({ x: x, y: y0, size: size, roughness: r, f0: 0.95, albedo: 0 });
      tiles.push({ x: x, y: y0 + size + pad, size: size, roughness: r, f0: 0.04, albedo: 0.8 });
    });
    return tiles;
  }

  // Draws the spheres into the current target (height `targetHeight` pixels), each clipped to its tile.
  function drawSpheres(renderer, scene, tiles, targetHeight) {
    const p = pass(SPHERE, sphereUniforms(scene)), mat = p.mat;
    mat.uniforms.targetHeight.value = targetHeight;
    renderer.setScissorTest(true);
    const dpr = renderer.getPixelRatio();
    for (const t of tiles) {
      mat.uniforms.roughness.value = t.roughness;
      mat.uniforms.f0.value = t.f0;
      mat.uniforms.albedo.value = t.albedo;
      mat.uniforms.tile.value.set(t.x, t.y, t.size, t.size);
      renderer.setScissor(t.x / dpr, (targetHeight - t.y - t.size) / dpr, t.size / dpr, t.size / dpr);
      renderer.render(p.scene, p.camera);
    }
    renderer.setScissorTest(false);
  }

  function drawSky(renderer, scene, view) {
    const u = Object.assign(specularUniforms(scene), {
      tanHalfFov: { value: Math.tan(view.fovDeg * Math.PI / 360) },
      aspect: { value: view.aspect },
      skyLevel: { value: view.level },
    });
    const p = pass(SKY, u);
    renderer.render(p.scene, p.camera);
  }

  // preview.png's two sphere rows rendered offscreen ({width} x 2 (96 + 8) pixels, background 40/255 grey) and read
  // back: RGBA bytes, row 0 at the top, for the browser test (tests/browser).
  function renderPreviewSpheres(renderer, scene, width) {
    const height = 2 * (SIZE + PAD);
    const target = new THREE.WebGLRenderTarget(width, height, { depthBuffer: false });
    const ratio = renderer.getPixelRatio();
    renderer.setPixelRatio(1);
    renderer.setRenderTarget(target);
    renderer.setClearColor(new THREE.Color(40 / 255, 40 / 255, 40 / 255), 1);
    renderer.clear();
    drawSpheres(renderer, scene, sphereTiles(PAD, 0), height);
    const pixels = new Uint8Array(width * height * 4);
    renderer.readRenderTargetPixels(target, 0, 0, width, height, pixels);
    renderer.setRenderTarget(null);
    renderer.setPixelRatio(ratio);
    target.dispose();
    const top = new Uint8Array(pixels.length), row = width * 4;
    for (let y = 0; y < height; ++y) top.set(pixels.subarray((height - 1 - y) * row, (height - y) * row), y * row);
    return { width: width, height: height, rgba: top };
  }

  function createRenderer(canvas) {
    const context = canvas.getContext("webgl2", { antialias: false, premultipliedAlpha: false, preserveDrawingBuffer: true });
    if (!context) throw new Error("this browser gives no WebGL2 context");
    context.getExtension("EXT_color_buffer_float");
    if (!context.getExtension("OES_texture_float_linear")) throw new Error("no OES_texture_float_linear: float EXR levels cannot be filtered");
    context.pixelStorei(context.UNPACK_COLORSPACE_CONVERSION_WEBGL, context.NONE);
    const renderer = new THREE.WebGLRenderer({ canvas: canvas, context: context, antialias: false });
    renderer.autoClear = false;
    return renderer;
  }

  return { createRenderer, drawSky, drawSpheres, sphereTiles, renderPreviewSpheres, specularUniforms, COMMON };
})();
