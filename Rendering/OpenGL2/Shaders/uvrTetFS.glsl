//VTK::System::Dec
// Per fragment: the exact segment of the pixel's view ray in the tet, split at the transfer
// function's nodes, each piece integrated in closed form (Moreland and Angel's Psi, from a table).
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
  vec3 color = vec3(0.0);
  float transmit = 1.0;
  if (averaged != 0)
  {
    vec4 vf = evalIn(upperBound(sF) - 1, sF);
    vec4 vb = evalIn(upperBound(sB) - 1, sB);
    float alpha = 1.0 - exp(-0.5 * (vf.a + vb.a) * len);
    gl_FragData[0] = vec4(0.5 * (vf.rgb + vb.rgb) * alpha, alpha);
    return;
  }
  float ds = sB - sF;
  if (ds == 0.0)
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
  gl_FragData[0] = vec4(color, 1.0 - transmit);
}
