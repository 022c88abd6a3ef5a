// Procedural environments, written straight into an equirect image (float4 per texel, w unused).
//
// sky: a gradient from the horizon colour (y = 0) to the zenith colour (y = 1), mixed by sqrt(y); a constant
// ground colour below the horizon; and a sun disk of angular radius sun_radius around sun_dir that replaces the
// sky. Texels the disk partly covers get the covered fraction of their area, measured with super x super samples
// placed uniformly in (phi, cos theta), where equal steps are equal solid angles. A sun under a quarter of a
// texel across (point_texel >= 0) is put into the one texel holding its centre with coverage
// point_coverage = disk solid angle / texel solid angle, so its energy is kept whatever its size.

kernel void procedural_sky(global float4* out, int w, int h, float4 zenith, float4 horizon, float4 ground,
                           float4 sun, float4 sun_dir, float sun_radius, int super, int point_texel,
                           float point_coverage) {
  int i = get_global_id(0), j = get_global_id(1);
  if (i >= w || j >= h) return;
  float theta = PI_F * (j + 0.5f) / h, phi = 2.0f * PI_F * (i + 0.5f) / w - PI_F;
  float st = sin(theta);
  float3 d = (float3)(st * cos(phi), cos(theta), st * sin(phi));
  float4 bg = d.y >= 0.0f ? mix(horizon, zenith, sqrt(d.y)) : ground;
  float coverage = 0.0f;
  if (point_texel >= 0) {
    coverage = (j * w + i == point_texel) ? point_coverage : 0.0f;
  } else {
    // Conservative angular radius of the texel around its centre.
    float texel_radius = 1.5f * sqrt((PI_F / w) * (PI_F / w) + (0.5f * PI_F / h) * (0.5f * PI_F / h));
    float cosd = dot(d, sun_dir.xyz);
    if (cosd >= cos(min(sun_radius + texel_radius, PI_F))) {
      float z0 = cos(PI_F * j / h), z1 = cos(PI_F * (j + 1) / h);
      float phi0 = 2.0f * PI_F * i / w - PI_F, dphi = 2.0f * PI_F / w;
      // Inside the disk: chord |q - sun_dir| <= 2 sin(r / 2). (Comparing dot(q, sun_dir) with cos r fails in
      // float for small suns, where cos r is within an ulp of 1.)
      float half_chord = sin(0.5f * sun_radius);
      float chord2 = 4.0f * half_chord * half_chord;
      int inside = 0;
      for (int sj = 0; sj < super; ++sj) {
        float z = z0 + (sj + 0.5f) * (z1 - z0) / super;
        float s = sqrt(max(0.0f, 1.0f - z * z));
        for (int si = 0; si < super; ++si) {
          float p = phi0 + (si + 0.5f) * dphi / super;
          float3 q = (float3)(s * cos(p), z, s * sin(p));
          float3 dq = q - sun_dir.xyz;
          inside += dot(dq, dq) <= chord2;
        }
      }
      coverage = (float)inside / (float)(super * super);
    }
  }
  float4 c = (1.0f - coverage) * bg + coverage * sun;
  c.w = 0.0f;
  out[j * w + i] = c;
}

// constant (the white furnace) and point (one texel of value point_value over a background value).
kernel void procedural_fill(global float4* out, int w, int h, float4 value, int point_texel, float4 point_value) {
  int i = get_global_id(0), j = get_global_id(1);
  if (i >= w || j >= h) return;
  out[j * w + i] = (j * w + i == point_texel) ? point_value : value;
}
