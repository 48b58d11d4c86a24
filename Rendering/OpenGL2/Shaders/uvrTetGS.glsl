//VTK::System::Dec
// One tetrahedron (one GL_POINTS vertex, its id from the order) into the triangles that cover its
// projection once: its back faces (BACK_FACES), or Shirley and Tuchman's 3 or 4 triangles about a
// thick vertex (UVR_SHIRLEY_TUCHMAN). See uvrOpenGLTetDrawer.cxx.
// lambdaK: the barycentric coordinate of vertex K as an affine function of the eye-space point
// (xyz . p + w), 1 at vertex K, 0 on the opposite face, >= 0 inside the tet. scalarPlane: the
// scalar as an affine function of the eye-space point (linear over the tet; constant for cell
// scalars).
layout(points) in;
#ifdef UVR_SHIRLEY_TUCHMAN
layout(triangle_strip, max_vertices = 8) out;
#else
layout(triangle_strip, max_vertices = 6) out;
#endif
flat in int tetIdVS[];
uniform isamplerBuffer tetTexture;
uniform samplerBuffer pointTexture;
uniform samplerBuffer cellScalarTexture;
uniform int cellScalars;
uniform mat4 centredToEye;
uniform mat4 centredToClip;
uniform vec4 eyePoint; // homogeneous, in eye coordinates: (0,0,0,1), or about (0,0,1,0) for parallel
uniform vec2 viewportSize;
flat out vec4 lambda0;
flat out vec4 lambda1;
flat out vec4 lambda2;
flat out vec4 lambda3;
flat out vec4 scalarPlane;

vec4 l[4];
vec4 c[4];
vec4 s;
vec3 e[4];

#ifdef UVR_SHIRLEY_TUCHMAN
// The segment's ends, interpolated perspective-correctly by hand: (eye point, 1) / w and
// scalar / w are affine in screen space over each output triangle's front surface (with the
// front end's w) and over its back surface (with the back end's w).
noperspective out vec4 frontH;
noperspective out vec4 backH;
noperspective out vec2 scalarH;
flat out int thickSegment; // 1: the ends above; 0: the four planes (a tet cut by the near plane)

dvec2 q[4]; // window positions snapped to 1/256 pixel, in those units
float vs[4];

bool snapVertex(int k)
{
  dvec2 px = (dvec2(c[k].xy / c[k].w) * 0.5 + 0.5) * dvec2(viewportSize) * 256.0;
  q[k] = floor(px + 0.5);
  return abs(q[k].x) < 16777216.0 && abs(q[k].y) < 16777216.0;
}

vec2 snappedNDC(dvec2 qk)
{
  return vec2(qk / 256.0) / viewportSize * 2.0 - 1.0;
}

// Exact on the snapped integers: |differences| < 2^25, so every product and sum fits a double.
double orient(dvec2 a, dvec2 b, dvec2 cc)
{
  return (b.x - a.x) * (cc.y - a.y) - (b.y - a.y) * (cc.x - a.x);
}

struct End
{
  vec3 eye;
  float s;
  float w;
};

End vertexEnd(int k)
{
  End o;
  o.eye = e[k];
  o.s = vs[k];
  o.w = c[k].w;
  return o;
}

// The point of edge (a, b) that projects at screen parameter alpha: clip coordinates are affine
// in 3D, so its 3D parameter is alpha w_a / ((1 - alpha) w_b + alpha w_a).
End pointOnEdge(int a, int b, float alpha)
{
  float t = alpha * c[a].w / ((1.0 - alpha) * c[b].w + alpha * c[a].w);
  End o;
  o.eye = mix(e[a], e[b], t);
  o.s = mix(vs[a], vs[b], t);
  o.w = mix(c[a].w, c[b].w, t);
  return o;
}

void emitEnds(vec2 ndc, End f, End b)
{
  thickSegment = 1;
  frontH = vec4(f.eye, 1.0) / f.w;
  backH = vec4(b.eye, 1.0) / b.w;
  scalarH = vec2(f.s / f.w, b.s / b.w);
  gl_Position = vec4(ndc, 0.0, 1.0);
  EmitVertex();
}

// Silhouette vertex k (a segment of length 0).
void emitSilhouette(int k)
{
  End ek = vertexEnd(k);
  emitEnds(snappedNDC(q[k]), ek, ek);
}

// Shirley and Tuchman's classification, as uvr::ProjectTetrahedron (uvrTetProjection.cxx,
// where the classes are unit-tested): exact orientation tests on the snapped positions decide
// the class, each output triangle is wound counter-clockwise (kept by the culling), degenerate
// projections give fewer triangles. False when the tet reaches the near plane or beyond the
// snapping range: the caller then draws its back faces.
bool drawShirleyTuchman()
{
  for (int k = 0; k < 4; ++k)
  {
    if (!(c[k].w > 0.0 && c[k].z > -c[k].w) || !snapVertex(k))
    {
      return false;
    }
  }
  const ivec3 others[4] = ivec3[4](ivec3(1, 2, 3), ivec3(0, 2, 3), ivec3(0, 1, 3), ivec3(0, 1, 2));
  for (int p = 0; p < 4; ++p)
  {
    // Class 1 and its degenerate forms: vertex p in the closed triangle of the others.
    int ia = others[p].x;
    int ib = others[p].y;
    int ic = others[p].z;
    double d = orient(q[ia], q[ib], q[ic]);
    if (d == 0.0)
    {
      continue;
    }
    if (d < 0.0)
    {
      int t = ib;
      ib = ic;
      ic = t;
      d = -d;
    }
    double oab = orient(q[ia], q[ib], q[p]);
    double obc = orient(q[ib], q[ic], q[p]);
    double oca = orient(q[ic], q[ia], q[p]);
    if (oab < 0.0 || obc < 0.0 || oca < 0.0)
    {
      continue;
    }
    // The point of face (a, b, c) that projects onto p: screen barycentrics over w.
    float ma = float(obc / d) / c[ia].w;
    float mb = float(oca / d) / c[ib].w;
    float mc = float(oab / d) / c[ic].w;
    float sum = ma + mb + mc;
    End face;
    face.eye = (ma * e[ia] + mb * e[ib] + mc * e[ic]) / sum;
    face.s = (ma * vs[ia] + mb * vs[ib] + mc * vs[ic]) / sum;
    face.w = 1.0 / sum;
    End own = vertexEnd(p);
    bool ownFront = own.eye.z >= face.eye.z; // the eye looks down -z
    End f = ownFront ? own : face;
    End b = ownFront ? face : own;
    // The fan (p, a, b), (p, b, c), (p, c, a) as the strip a, b, p, c, a (a side on which p
    // lies gives a triangle of zero area, which covers no pixel).
    vec2 ndc = snappedNDC(q[p]);
    emitSilhouette(ia);
    emitSilhouette(ib);
    emitEnds(ndc, f, b);
    emitSilhouette(ic);
    emitSilhouette(ia);
    EndPrimitive();
    return true;
  }
  // Class 2: the projections in strictly convex position; the diagonals (a, b) and (cc, dd) cross.
  const ivec4 pairs[3] = ivec4[3](ivec4(0, 1, 2, 3), ivec4(0, 2, 1, 3), ivec4(0, 3, 1, 2));
  for (int k = 0; k < 3; ++k)
  {
    int a = pairs[k].x;
    int b = pairs[k].y;
    int cc = pairs[k].z;
    int dd = pairs[k].w;
    double abc = orient(q[a], q[b], q[cc]);
    double abd = orient(q[a], q[b], q[dd]);
    double cda = orient(q[cc], q[dd], q[a]);
    double cdb = orient(q[cc], q[dd], q[b]);
    if (!(sign(abc) * sign(abd) < 0.0 && sign(cda) * sign(cdb) < 0.0))
    {
      continue;
    }
    double alpha = cda / (cda - cdb);
    double beta = abc / (abc - abd);
    End onAB = pointOnEdge(a, b, float(alpha));
    End onCD = pointOnEdge(cc, dd, float(beta));
    bool abFront = onAB.eye.z >= onCD.eye.z;
    End f = abFront ? onAB : onCD;
    End bk = abFront ? onCD : onAB;
    vec2 ndc = snappedNDC(q[a] + alpha * (q[b] - q[a]));
    if (orient(q[a], q[cc], q[b]) < 0.0)
    {
      int t = cc;
      cc = dd;
      dd = t;
    }
    // The fan about the crossing over the hull a, cc, b, dd (counter-clockwise): the strip
    // a, cc, X, b, dd, then the triangle X, dd, a.
    emitSilhouette(a);
    emitSilhouette(cc);
    emitEnds(ndc, f, bk);
    emitSilhouette(b);
    emitSilhouette(dd);
    EndPrimitive();
    emitEnds(ndc, f, bk);
    emitSilhouette(dd);
    emitSilhouette(a);
    EndPrimitive();
    return true;
  }
  return true; // zero projected area: no pixel to cover
}
#endif

vec4 barycentricPlane(vec3 a, vec3 b, vec3 c, vec3 opposite, out bool degenerate)
{
  vec3 n = cross(b - a, c - a);
  vec3 toOpposite = opposite - a;
  float h = dot(n, toOpposite);
  // A tet flatter than this relative height carries no visible segment; dividing by its h
  // would overflow.
  degenerate = !(abs(h) > 1.0e-6 * length(n) * length(toOpposite));
  n = degenerate ? vec3(0.0) : n / h;
  return vec4(n, -dot(n, a));
}

void emitCorner(int k)
{
  lambda0 = l[0];
  lambda1 = l[1];
  lambda2 = l[2];
  lambda3 = l[3];
  scalarPlane = s;
  gl_Position = c[k];
#ifdef UVR_SHIRLEY_TUCHMAN
  thickSegment = 0;
  // Corners in front of the eye on the 1/256-pixel grid of the thick segments, so that edges
  // shared with a neighbour drawn that way match.
  if (c[k].w > 0.0 && snapVertex(k))
  {
    gl_Position = vec4(snappedNDC(q[k]) * c[k].w, c[k].zw);
  }
#endif
  EmitVertex();
}

void main()
{
  int tet = tetIdVS[0];
  ivec4 ids = texelFetch(tetTexture, tet);
  vec4 p[4];
  p[0] = texelFetch(pointTexture, ids.x);
  p[1] = texelFetch(pointTexture, ids.y);
  p[2] = texelFetch(pointTexture, ids.z);
  p[3] = texelFetch(pointTexture, ids.w);
  bool allInFront = true;
  for (int k = 0; k < 4; ++k)
  {
    c[k] = centredToClip * vec4(p[k].xyz, 1.0);
    allInFront = allInFront && c[k].w > 0.0;
  }
  if (allInFront)
  {
    // Skip a tet whose screen bounding box holds no pixel centre (it would make no fragment),
    // with a margin well above the rasterizer's snapping. First, as most tets of a large mesh
    // in a small window go here.
    vec2 w0 = c[0].xy / c[0].w, w1 = c[1].xy / c[1].w, w2 = c[2].xy / c[2].w, w3 = c[3].xy / c[3].w;
    vec2 lo = (min(min(w0, w1), min(w2, w3)) * 0.5 + 0.5) * viewportSize - 0.5;
    vec2 hi = (max(max(w0, w1), max(w2, w3)) * 0.5 + 0.5) * viewportSize - 0.5;
    vec2 first = max(ceil(lo - 0.05), vec2(0.0));
    vec2 last = min(floor(hi + 0.05), viewportSize - 1.0);
    if (any(greaterThan(first, last)))
    {
      return;
    }
  }
  for (int k = 0; k < 4; ++k)
  {
    e[k] = (centredToEye * vec4(p[k].xyz, 1.0)).xyz;
  }
  // Relabel to a positive orientation, det(e1 - e0, e2 - e0, e3 - e0) > 0, so that the faces
  // below are wound inwards: the tet's back faces are then the counter-clockwise ones.
  if (dot(cross(e[1] - e[0], e[2] - e[0]), e[3] - e[0]) < 0.0)
  {
    vec3 te = e[0];
    e[0] = e[1];
    e[1] = te;
    vec4 tp = p[0];
    p[0] = p[1];
    p[1] = tp;
    vec4 tc = c[0];
    c[0] = c[1];
    c[1] = tc;
  }
  bool f0, f1, f2, f3;
  l[0] = barycentricPlane(e[1], e[2], e[3], e[0], f0);
  l[1] = barycentricPlane(e[0], e[2], e[3], e[1], f1);
  l[2] = barycentricPlane(e[0], e[1], e[3], e[2], f2);
  l[3] = barycentricPlane(e[0], e[1], e[2], e[3], f3);
  if (f0 || f1 || f2 || f3)
  {
    return; // zero volume: no segment through it has a length
  }
  if (cellScalars != 0)
  {
    s = vec4(0.0, 0.0, 0.0, texelFetch(cellScalarTexture, tet).r);
  }
  else
  {
    // Relative to vertex 0's scalar: s = s0 + sum (sK - s0) lambdaK.
    float d1 = p[1].w - p[0].w;
    float d2 = p[2].w - p[0].w;
    float d3 = p[3].w - p[0].w;
    s = vec4(d1 * l[1].xyz + d2 * l[2].xyz + d3 * l[3].xyz, p[0].w + d1 * l[1].w + d2 * l[2].w + d3 * l[3].w);
  }
#ifdef UVR_SHIRLEY_TUCHMAN
  for (int k = 0; k < 4; ++k)
  {
    vs[k] = cellScalars != 0 ? s.w : p[k].w;
  }
  if (drawShirleyTuchman())
  {
    return;
  }
#endif
  // Which faces may face away from the eye (lambda of the face's opposite vertex grows toward
  // the eye): those clearly facing it are left out, the rasterizer's culling decides the rest.
  int back[4];
  int nBack = 0;
  for (int k = 0; k < 4; ++k)
  {
    float side = dot(l[k], eyePoint);
    float margin = 1.0e-4 * (length(l[k].xyz) * (length(e[k]) + 1.0) + abs(l[k].w));
    if (side > -margin)
    {
      back[nBack] = k;
      ++nBack;
    }
  }
  if (nBack == 1)
  {
    // The face opposite vertex i, wound inwards.
    int i = back[0];
    if (i == 0) { emitCorner(2); emitCorner(1); emitCorner(3); }
    else if (i == 1) { emitCorner(2); emitCorner(3); emitCorner(0); }
    else if (i == 2) { emitCorner(0); emitCorner(3); emitCorner(1); }
    else { emitCorner(0); emitCorner(1); emitCorner(2); }
  }
  else if (nBack == 2)
  {
    // The faces opposite i and j share the edge (a, b): the strip j, a, b, i, with (j, a, b)
    // wound as the face opposite i is.
    int i = back[0];
    int j = back[1];
    int a;
    int b;
    if (i == 0) { if (j == 1) { a = 3; b = 2; } else if (j == 2) { a = 1; b = 3; } else { a = 2; b = 1; } }
    else if (i == 1) { if (j == 2) { a = 3; b = 0; } else { a = 0; b = 2; } }
    else { a = 1; b = 0; } // i == 2, j == 3
    emitCorner(j);
    emitCorner(a);
    emitCorner(b);
    emitCorner(i);
  }
  else
  {
    // All four faces: the strip 0 1 2 3 0 1 winds every face inwards.
    emitCorner(0);
    emitCorner(1);
    emitCorner(2);
    emitCorner(3);
    emitCorner(0);
    emitCorner(1);
  }
  EndPrimitive();
}
