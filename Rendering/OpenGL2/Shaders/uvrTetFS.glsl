//VTK::System::Dec
// Per fragment: the exact segment of the pixel's view ray in the tet, split at the transfer
// function's nodes, each piece integrated in closed form (Moreland and Angel's Psi, from a table),
// shaded with the tet's constant gradient (uvrShading.h's model). For the order-independent blend
// modes the fragment gives what uvr::BlendAccumulation keeps instead (uvrRayBlend.h), which the
// blending sums or takes the maximum of in any order.
//VTK::Output::Dec
flat in vec4 lambda0;
flat in vec4 lambda1;
flat in vec4 lambda2;
flat in vec4 lambda3;
flat in vec4 scalarPlane;
#ifdef UVR_SHIRLEY_TUCHMAN
noperspective in vec4 frontH;
noperspective in vec4 backH;
noperspective in vec2 scalarH;
flat in int thickSegment;
#endif
uniform vec4 inverseColumn0; // the columns of the inverse projection
uniform vec4 inverseColumn1;
uniform vec4 inverseColumn2;
uniform vec4 inverseColumn3;
uniform vec2 viewportSize;
uniform sampler2D psiTexture;
uniform int tfCount;
uniform int averaged;
uniform int useOpaqueDepth;
uniform sampler2D opaqueDepth; // view depth of the opaque surface per pixel of the viewport
uniform int blendMode; // 0: composite; vtkVolumeMapper's 1 to 4 (MIP, MinIP, average, additive)
uniform vec2 normalisation; // n(s) = (s - x) * y; y = 0 for an empty scalar range
uniform vec2 averageRange;
uniform float unitDistance;
uniform int shade;
uniform vec3 shadeFactors; // ambient, diffuse, specular
uniform float specularPower;
uniform int lightCount;
uniform vec3 lightDirection[UVR_MAX_LIGHTS]; // eye coordinates, unit, towards the light
uniform vec3 lightColor[UVR_MAX_LIGHTS];
uniform int gradientOpacityCount; // 0: no gradient opacity
uniform float gradientOpacityX[UVR_MAX_GRADIENT_NODES];
uniform float gradientOpacityY[UVR_MAX_GRADIENT_NODES];

// Small transfer functions live in uniform arrays (much cheaper than texel fetches on
// software rasterizers), large ones (VTK's non-linear functions, resampled) in a texture.
#ifdef UVR_TF_IN_TEXTURE
uniform sampler2D tfTexture;
float nodeX(int i) { return texelFetch(tfTexture, ivec2(i, 0), 0).r; }
vec4 nodeV(int i) { return texelFetch(tfTexture, ivec2(i, 1), 0); }
#else
uniform float tfX[UVR_TF_UNIFORM_NODES];
uniform vec4 tfV[UVR_TF_UNIFORM_NODES];
float nodeX(int i) { return tfX[i]; }
vec4 nodeV(int i) { return tfV[i]; }
#endif

// The linear function of interval k (k = -1: before the first node; tfCount - 1: after the last).
vec4 evalIn(int k, float s)
{
  if (k < 0) { return nodeV(0); }
  if (k >= tfCount - 1) { return nodeV(tfCount - 1); }
  float x0 = nodeX(k);
  float x1 = nodeX(k + 1);
  float w = x1 > x0 ? clamp((s - x0) / (x1 - x0), 0.0, 1.0) : 0.0;
  return mix(nodeV(k), nodeV(k + 1), w);
}

// First node with x > s (upper) or x >= s (lower).
int upperBound(float s)
{
  int lo = 0;
  int hi = tfCount;
  while (lo < hi) { int mid = (lo + hi) / 2; if (nodeX(mid) <= s) { lo = mid + 1; } else { hi = mid; } }
  return lo;
}
int lowerBound(float s)
{
  int lo = 0;
  int hi = tfCount;
  while (lo < hi) { int mid = (lo + hi) / 2; if (nodeX(mid) < s) { lo = mid + 1; } else { hi = mid; } }
  return lo;
}

// One piece with colour and tau linear in distance: C = c_f (1 - Psi) + c_b (Psi - zeta).
// Optically thin pieces (the table's first texel centre sits at depth ~1e-3, and 1 - Psi
// would cancel) use the Taylor series of 1 - Psi and of 1 - zeta instead of the table.
void integratePiece(vec4 vf, vec4 vb, float len, inout vec3 color, inout float transmit)
{
  float a = max(vf.a, 0.0) * len;
  float b = max(vb.a, 0.0) * len;
  float x = 0.5 * (a + b);
  float zeta = exp(-x);
  float wf;
  float wb;
  if (x < 0.02)
  {
    float k = 0.5 * (b - a);
    float q1 = 0.5 * a + k / 3.0;
    float q2 = a * a / 3.0 + 0.5 * a * k + 0.2 * k * k;
    float q3 = 0.25 * a * a * a + 0.6 * a * a * k + 0.5 * a * k * k + k * k * k / 7.0;
    float oneMinusPsi = q1 - 0.5 * q2 + q3 / 6.0;
    float oneMinusZeta = x * (1.0 - x * (0.5 - x * (1.0 / 6.0 - x / 24.0)));
    wf = oneMinusPsi;
    wb = oneMinusZeta - oneMinusPsi;
  }
  else
  {
    float psi = texture(psiTexture, vec2(a / (1.0 + a), b / (1.0 + b))).r;
    wf = 1.0 - psi;
    wb = psi - zeta;
  }
  color += transmit * (vf.rgb * max(wf, 0.0) + vb.rgb * max(wb, 0.0));
  transmit *= zeta;
}

// The integral along the segment of o(s) n(s) (average, with o = tau times the unit distance) or
// tau(s) n(s) (additive), and the length whose scalar lies in the average range: Simpson's rule on
// each piece between the transfer function's nodes, exact for the quadratic (uvr::RayBlend).
vec2 blendIntegral(float sF, float sB, float len)
{
  bool average = blendMode == 3;
  float lo = average ? averageRange.x : -3.0e38;
  float hi = average ? averageRange.y : 3.0e38;
  float scale = average ? unitDistance : 1.0;
  float a = min(sF, sB);
  float b = max(sF, sB);
  if (!(b > a))
  {
    if (a < lo || a > hi) { return vec2(0.0); }
    return vec2(len * evalIn(upperBound(a) - 1, a).a * scale * (a - normalisation.x) * normalisation.y, len);
  }
  float perScalar = len / (b - a);
  float s0 = max(a, lo);
  float s1 = min(b, hi);
  vec2 sum = vec2(0.0);
  if (!(s1 > s0)) { return sum; }
  int i = upperBound(s0);
  float prev = s0;
  for (int guard = 0; guard <= tfCount; ++guard)
  {
    bool last = !(i < tfCount && nodeX(i) < s1);
    float s = last ? s1 : nodeX(i);
    if (s > prev)
    {
      float m = 0.5 * (prev + s);
      int k = upperBound(m) - 1;
      float f0 = evalIn(k, prev).a * (prev - normalisation.x);
      float fm = evalIn(k, m).a * (m - normalisation.x);
      float f1 = evalIn(k, s).a * (s - normalisation.x);
      float piece = (s - prev) * perScalar;
      sum += vec2(piece / 6.0 * (f0 + 4.0 * fm + f1) * scale * normalisation.y, piece);
    }
    if (last) { break; }
    prev = s;
    while (i < tfCount && nodeX(i) <= s) { ++i; }
  }
  return sum;
}

float gradientOpacity(float g)
{
  if (g <= gradientOpacityX[0]) { return gradientOpacityY[0]; }
  for (int i = 1; i < gradientOpacityCount; ++i)
  {
    if (g < gradientOpacityX[i])
    {
      float x0 = gradientOpacityX[i - 1];
      float x1 = gradientOpacityX[i];
      float w = x1 > x0 ? (g - x0) / (x1 - x0) : 1.0;
      return mix(gradientOpacityY[i - 1], gradientOpacityY[i], w);
    }
  }
  return gradientOpacityY[gradientOpacityCount - 1];
}

// uvr::ShadingFactors: the colour is multiplied by a and b times the opacity is added, for the
// gradient g and the unit ray direction d (Phong, two-sided, directional lights).
void shadingFactors(vec3 g, vec3 d, out vec3 a, out vec3 b)
{
  a = vec3(shadeFactors.x);
  b = vec3(0.0);
  float len = length(g);
  if (!(len > 0.0)) { return; }
  vec3 n = g / len;
  for (int k = 0; k < lightCount; ++k)
  {
    vec3 l = lightDirection[k];
    float ndotl = dot(n, l);
    float side = ndotl < 0.0 ? -1.0 : 1.0;
    ndotl *= side;
    float specular = 0.0;
    if (shadeFactors.z > 0.0)
    {
      float rdotv = dot(2.0 * ndotl * side * n - l, -d);
      specular = rdotv > 0.0 ? pow(rdotv, specularPower) : 0.0;
    }
    a += shadeFactors.y * lightColor[k] * ndotl;
    b += shadeFactors.z * lightColor[k] * specular;
  }
}

// Narrows [tIn, tOut] of the ray origin + t dir to the half-space lambda >= 0.
void clipToPlane(vec4 lambda, vec3 origin, vec3 dir, inout float tIn, inout float tOut)
{
  float a = dot(lambda.xyz, origin) + lambda.w;
  float b = dot(lambda.xyz, dir);
  // A ray in the plane of a face (a pixel centre on an edge-on face: views along a grid's planes)
  // has a and b at rounding level, and the sign of -a / b is noise. It runs along the face, and
  // the rasterizer gave the pixel to this tet alone, so the face does not cut it.
  float scale = length(lambda.xyz);
  if (abs(b) <= 1.0e-5 * scale * length(dir))
  {
    if (a < -1.0e-5 * (scale * length(origin) + abs(lambda.w))) { tOut = -1.0; }
    return;
  }
  if (b > 0.0) { tIn = max(tIn, -a / b); }
  else if (b < 0.0) { tOut = min(tOut, -a / b); }
  else if (a < 0.0) { tOut = -1.0; }
}

// The segment of the pixel's ray in the tet from the four planes: from the near plane (t = 0)
// to the far plane (t = 1) in eye coordinates, clipped to each half-space and the opaque depth.
bool segmentFromPlanes(out vec3 frontEye, out vec3 backEye, out float sF, out float sB)
{
  vec2 ndc = 2.0 * gl_FragCoord.xy / viewportSize - 1.0;
  vec4 base = inverseColumn0 * ndc.x + inverseColumn1 * ndc.y + inverseColumn3;
  vec4 hNear = base - inverseColumn2;
  vec4 hFar = base + inverseColumn2;
  vec3 origin = hNear.xyz / hNear.w;
  vec3 dir = hFar.xyz / hFar.w - origin;
  float tIn = 0.0;
  float tOut = 1.0;
  clipToPlane(lambda0, origin, dir, tIn, tOut);
  clipToPlane(lambda1, origin, dir, tIn, tOut);
  clipToPlane(lambda2, origin, dir, tIn, tOut);
  clipToPlane(lambda3, origin, dir, tIn, tOut);
  if (useOpaqueDepth != 0)
  {
    // Stop where the ray meets the opaque surface: the view depth is linear in t.
    float dO = texelFetch(opaqueDepth, ivec2(gl_FragCoord.xy), 0).r;
    float dNear = -origin.z;
    float dRate = -dir.z;
    if (dRate > 0.0) { tOut = min(tOut, (dO - dNear) / dRate); }
  }
  frontEye = origin + tIn * dir;
  backEye = origin + tOut * dir;
  sF = dot(scalarPlane.xyz, frontEye) + scalarPlane.w;
  sB = dot(scalarPlane.xyz, backEye) + scalarPlane.w;
  return tOut > tIn;
}

void main()
{
  vec3 frontEye;
  vec3 backEye;
  float sF;
  float sB;
  bool inside;
#ifdef UVR_SHIRLEY_TUCHMAN
  if (thickSegment != 0)
  {
    frontEye = frontH.xyz / frontH.w;
    backEye = backH.xyz / backH.w;
    sF = scalarH.x / frontH.w;
    sB = scalarH.y / backH.w;
    inside = true;
    if (useOpaqueDepth != 0)
    {
      float dO = texelFetch(opaqueDepth, ivec2(gl_FragCoord.xy), 0).r;
      float dF = -frontEye.z;
      float dB = -backEye.z;
      inside = dO > dF;
      if (inside && dB > dO)
      {
        float f = (dO - dF) / (dB - dF);
        backEye = mix(frontEye, backEye, f);
        sB = mix(sF, sB, f);
      }
    }
  }
  else
#endif
  {
    inside = segmentFromPlanes(frontEye, backEye, sF, sB);
  }
  if (!inside || tfCount < 1) { discard; }
  float len = distance(frontEye, backEye);
  if (!(len > 0.0)) { discard; }
  if (blendMode == 1 || blendMode == 2)
  {
    // Blended by maximum: MinIP keeps the largest negated scalar. Alpha marks the pixel hit.
    gl_FragData[0] = vec4(blendMode == 1 ? max(sF, sB) : -min(sF, sB), 0.0, 0.0, 1.0);
    return;
  }
  if (blendMode >= 3)
  {
    gl_FragData[0] = vec4(blendIntegral(sF, sB, len), 0.0, 1.0); // blended by sum
    return;
  }
  if (gradientOpacityCount > 0)
  {
    // Constant in the tet: the same as integrating over f(|g|) times the length.
    len *= gradientOpacity(length(scalarPlane.xyz));
  }
  vec3 color = vec3(0.0);
  float transmit = 1.0;
  float ds = sB - sF;
  if (averaged != 0)
  {
    vec4 vf = evalIn(upperBound(sF) - 1, sF);
    vec4 vb = evalIn(upperBound(sB) - 1, sB);
    float alpha = 1.0 - exp(-0.5 * (vf.a + vb.a) * len);
    color = 0.5 * (vf.rgb + vb.rgb) * alpha;
    transmit = 1.0 - alpha;
  }
  else if (ds == 0.0)
  {
    vec4 v = evalIn(upperBound(sF) - 1, sF);
    integratePiece(v, v, len, color, transmit);
  }
  else if (ds > 0.0)
  {
    // Pieces end at the nodes strictly inside (sF, sB), ascending.
    int i = upperBound(sF);
    float prevS = sF;
    float prevT = 0.0;
    for (int guard = 0; guard <= tfCount; ++guard)
    {
      int k = i - 1;
      bool last = !(i < tfCount && nodeX(i) < sB);
      float s = last ? sB : nodeX(i);
      float t = last ? 1.0 : (s - sF) / ds;
      if (t > prevT) { integratePiece(evalIn(k, prevS), evalIn(k, s), len * (t - prevT), color, transmit); }
      if (last) { break; }
      prevS = s;
      prevT = t;
      while (i < tfCount && nodeX(i) <= s) { ++i; }
    }
  }
  else
  {
    // Descending: nodes strictly inside (sB, sF), from the top.
    int j = lowerBound(sF) - 1;
    float prevS = sF;
    float prevT = 0.0;
    for (int guard = 0; guard <= tfCount; ++guard)
    {
      int k = j;
      bool last = !(j >= 0 && nodeX(j) > sB);
      float s = last ? sB : nodeX(j);
      float t = last ? 1.0 : (s - sF) / ds;
      if (t > prevT) { integratePiece(evalIn(k, prevS), evalIn(k, s), len * (t - prevT), color, transmit); }
      if (last) { break; }
      prevS = s;
      prevT = t;
      while (j >= 0 && nodeX(j) >= s) { --j; }
    }
  }
  if (shade != 0)
  {
    vec3 a;
    vec3 b;
    shadingFactors(scalarPlane.xyz, normalize(backEye - frontEye), a, b);
    color = a * color + b * (1.0 - transmit);
  }
  gl_FragData[0] = vec4(color, 1.0 - transmit);
}
