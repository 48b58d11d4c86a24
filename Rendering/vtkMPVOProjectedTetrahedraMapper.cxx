#include "vtkMPVOProjectedTetrahedraMapper.h"

#include "vtkCrackFreeTetrahedralize.h"
#include "vtkMPVOVisibilitySort.h"

#include "uvrCellWalkRayCaster.h"
#include "uvrSMPScope.h"
#include "uvrVTKScalars.h"
#include "uvrRayIntegration.h"
#include "uvrTetProjection.h"
#include "uvrTransferFunction.h"
#include "uvrVTKTetMesh.h"
#include "uvrVTKTransferFunction.h"

#include "vtkCamera.h"
#include "vtkCellWalkRayCaster.h"
#include "vtkCellArray.h"
#include "vtkCellArrayIterator.h"
#include "vtkCellType.h"
#include "vtkDataArray.h"
#include "vtkMatrix4x4.h"
#include "vtkObjectFactory.h"
#include "vtkOpenGLBufferObject.h"
#include "vtkOpenGLError.h"
#include "vtkOpenGLFramebufferObject.h"
#include "vtkOpenGLQuadHelper.h"
#include "vtkOpenGLRenderUtilities.h"
#include "vtkOpenGLRenderWindow.h"
#include "vtkOpenGLShaderCache.h"
#include "vtkOpenGLState.h"
#include "vtkOpenGLVertexArrayObject.h"
#include "vtkPoints.h"
#include "vtkRenderer.h"
#include "vtkSMPTools.h"
#include "vtkShaderProgram.h"
#include "vtkTextureObject.h"
#include "vtkTimerLog.h"
#include "vtkUnstructuredGrid.h"
#include "vtkVolume.h"
#include "vtkVolumeProperty.h"
#include "vtk_glew.h"

#include <algorithm>
#include <memory>
#include <cctype>
#include <limits>
#include <cmath>
#include <string>
#include <vector>

vtkStandardNewMacro(vtkMPVOProjectedTetrahedraMapper);

// SortMode's values are the kernel's modes.
static_assert(int(vtkMPVOProjectedTetrahedraMapper::MPVO) == int(uvr::MPVOSort::MPVO) &&
    int(vtkMPVOProjectedTetrahedraMapper::MPVONC) == int(uvr::MPVOSort::MPVONC) &&
    int(vtkMPVOProjectedTetrahedraMapper::MPVONC_DEFER_BOUNDARY) == int(uvr::MPVOSort::MPVONCDeferBoundary) &&
    int(vtkMPVOProjectedTetrahedraMapper::IMAGE_SPACE_EXACT) == int(uvr::MPVOSort::ImageSpaceExact),
  "sort modes");

namespace
{
constexpr int kPsiTableSize = 512;
constexpr int kMaxUniformNodes = 64;

// The OpenGL backend keeps the mesh on the GPU (buffer textures: points relative to the mesh's
// centre with the point scalar in w, 4 point ids per tet, per-tet scalars) and uploads only the
// visibility order each frame. One GL_POINTS vertex per tet; the geometry shader fetches the tet,
// drops it if its screen bounding box holds no pixel centre, and emits the faces that may face
// away from the eye (one triangle, a 4-vertex strip for two, or the 6-vertex strip of all four),
// wound so that the tet's back faces are the GL front faces: face culling keeps exactly those.
// Per fragment, the view ray is intersected with the tet's 4 planes (exact entry and exit,
// starting at the near plane).
//
// Two projection methods share this program (UVR_SHIRLEY_TUCHMAN selects the second).
// BACK_FACES: no class decision has to be made (the rasterizer's own front/back decision, made
// on its snapped coordinates, keeps the pixels of each tet's projection covered exactly once); a
// tet cut by the near plane is clipped there by the rasterizer and its segments start at the
// near plane; a tet is 2 triangles on average through setup; each fragment pays 4 plane tests.
// SHIRLEY_TUCHMAN: the classification runs here, decided exactly on positions snapped to the
// rasterizer's usual 1/256-pixel grid (so it cannot contradict itself or the neighbours'
// shared edges); 3 or 4 triangles a tet, and each fragment only divides its interpolated ends.
// It needs the whole tet beyond the near plane (the thick vertex's ends are interpolated in
// screen space), so tets that reach it are drawn as BACK_FACES.
//
// The order comes as a buffer texture indexed by gl_VertexID rather than as an integer vertex
// attribute: vtkOpenGLVertexArrayObject binds attributes with glVertexAttribPointer, which
// converts integers to float.
const char* kTetVertexShader = R"(//VTK::System::Dec
uniform isamplerBuffer orderTexture;
flat out int tetIdVS;
void main()
{
  tetIdVS = texelFetch(orderTexture, gl_VertexID).r;
  gl_Position = vec4(0.0, 0.0, 0.0, 1.0);
}
)";

// lambdaK: the barycentric coordinate of vertex K as an affine function of the eye-space point
// (xyz . p + w), 1 at vertex K, 0 on the opposite face, >= 0 inside the tet. scalarPlane: the
// scalar as an affine function of the eye-space point (linear over the tet; constant for cell
// scalars).
const char* kTetGeometryShader = R"(//VTK::System::Dec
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
)";

const char* kTetFragmentShader = R"(//VTK::System::Dec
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
)";

// Whether the attenuation is positive anywhere on [lo, hi]: at lo, at hi, or at a node in
// between (tau is linear between nodes). nonZeroBefore[i] counts the nodes j < i with tau > 0.
bool HasOpacity(const uvr::TransferFunction& tf, const std::vector<int>& nonZeroBefore, double lo, double hi)
{
  const std::ptrdiff_t k0 = tf.FindInterval(lo);
  const std::ptrdiff_t k1 = tf.FindInterval(hi);
  if (tf.EvaluateInInterval(k0, lo).Tau > 0.0 || tf.EvaluateInInterval(k1, hi).Tau > 0.0)
  {
    return true;
  }
  return nonZeroBefore[k1 + 1] - nonZeroBefore[k0 + 1] > 0;
}

// Per tet: drawn (1) or not (0: a non-finite scalar, or zero attenuation over its scalar range).
struct ClassifyTets
{
  const std::int64_t* Tets;
  const double* Scalars;
  bool CellScalars;
  const uvr::TransferFunction* TF;
  const std::vector<int>* NonZeroBefore;
  unsigned char* Visible;
  void operator()(vtkIdType begin, vtkIdType end)
  {
    for (vtkIdType t = begin; t < end; ++t)
    {
      double lo, hi;
      bool finite;
      if (this->CellScalars)
      {
        lo = hi = this->Scalars[t];
        finite = std::isfinite(lo);
      }
      else
      {
        const std::int64_t* ids = this->Tets + 4 * t;
        lo = hi = this->Scalars[ids[0]];
        finite = std::isfinite(lo);
        for (int k = 1; k < 4; ++k)
        {
          const double s = this->Scalars[ids[k]];
          lo = std::min(lo, s);
          hi = std::max(hi, s);
          finite = finite && std::isfinite(s);
        }
      }
      // NaN and +-Inf (divergence, masked cells) make the tet transparent, as in the cell walk.
      this->Visible[t] = finite && HasOpacity(*this->TF, *this->NonZeroBefore, lo, hi);
    }
  }
};

// The order's drawn tets as int32, in order: counts per block, then each block writes at its
// offset (two passes, so the blocks can run in parallel).
constexpr vtkIdType kFilterBlock = 65536;
struct FilterOrder
{
  const std::int64_t* Order;
  const unsigned char* Visible;
  vtkIdType Size;
  std::vector<vtkIdType>* Offsets; // per block: count (first pass), then exclusive prefix sum
  std::int32_t* Out;               // nullptr in the counting pass
  void operator()(vtkIdType beginBlock, vtkIdType endBlock)
  {
    for (vtkIdType b = beginBlock; b < endBlock; ++b)
    {
      const vtkIdType begin = b * kFilterBlock;
      const vtkIdType end = std::min(begin + kFilterBlock, this->Size);
      if (!this->Out)
      {
        vtkIdType n = 0;
        for (vtkIdType i = begin; i < end; ++i)
        {
          n += this->Visible[this->Order[i]];
        }
        (*this->Offsets)[b] = n;
        continue;
      }
      std::int32_t* out = this->Out + (*this->Offsets)[b];
      for (vtkIdType i = begin; i < end; ++i)
      {
        const std::int64_t t = this->Order[i];
        if (this->Visible[t])
        {
          *out++ = static_cast<std::int32_t>(t);
        }
      }
    }
  }
};

// Column-major float copy of a VTK (row-major) matrix, for glUniformMatrix4fv.
void ColumnMajor(vtkMatrix4x4* m, float out[16])
{
  for (int c = 0; c < 4; ++c)
  {
    for (int r = 0; r < 4; ++r)
    {
      out[4 * c + r] = static_cast<float>(m->GetElement(r, c));
    }
  }
}
}

struct vtkMPVOProjectedTetrahedraMapper::Internals
{
  // Mesh cache.
  vtkUnstructuredGrid* Grid = nullptr; // the tetrahedra drawn: the input, or its split
  // A non-tetrahedral input's split (vtkCrackFreeTetrahedralize), kept until the input changes.
  vtkSmartPointer<vtkUnstructuredGrid> SplitGrid;
  vtkUnstructuredGrid* SplitSource = nullptr;
  vtkMTimeType SplitTime = 0;
  uvr::VTKTetMesh Mesh;
  bool MeshValid = false;
  // Scalars cache: per point, or per tet when CellScalars.
  vtkDataArray* ScalarArray = nullptr;
  vtkMTimeType ScalarTime = 0;
  int ScalarComponent = 0;
  bool CellScalars = false;
  std::vector<double> Scalars;
  // Which tets the OpenGL backend draws (finite scalars, some attenuation over their range),
  // for the transfer function's attenuation nodes in VisibleTF; rebuilt when either changes.
  std::vector<unsigned char> Visible;
  std::vector<double> VisibleTF;
  bool VisibleCurrent = false;
  // Per frame.
  uvr::MPVOSort Sort;
  std::vector<std::int64_t> Order;
  std::vector<std::int32_t> DrawOrder; // the drawn tets of Order
  std::vector<vtkIdType> BlockOffsets;
  // Transfer function.
  std::vector<float> TFTexels;
  // OpenGL.
  vtkOpenGLRenderWindow* Context = nullptr;
  vtkSmartPointer<vtkOpenGLFramebufferObject> Framebuffer;
  int FramebufferSize[2] = { 0, 0 };
  vtkSmartPointer<vtkTextureObject> PsiTexture;
  vtkSmartPointer<vtkTextureObject> TFTexture;
  vtkSmartPointer<vtkOpenGLVertexArrayObject> VAO; // no attributes: the shaders fetch everything
  vtkShaderProgram* Program = nullptr;
  bool ProgramUsesTexture = false;
  bool ProgramShirleyTuchman = false;
  bool NoShaderDoubles = false; // the context lacks doubles in shaders: SHIRLEY_TUCHMAN draws BACK_FACES
  std::unique_ptr<vtkOpenGLQuadHelper> Composite;
  // The mesh on the GPU, as buffer textures, uploaded when the mesh or the scalars change.
  vtkSmartPointer<vtkOpenGLBufferObject> PointBuffer; // RGBA32F: xyz - Centre, point scalar
  vtkSmartPointer<vtkTextureObject> PointTexture;
  vtkSmartPointer<vtkOpenGLBufferObject> TetBuffer; // RGBA32I: the 4 point ids
  vtkSmartPointer<vtkTextureObject> TetTexture;
  vtkSmartPointer<vtkOpenGLBufferObject> CellScalarBuffer; // R32F per tet (cell scalars only)
  vtkSmartPointer<vtkTextureObject> CellScalarTexture;
  vtkSmartPointer<vtkOpenGLBufferObject> OrderBuffer; // R32I, the frame's DrawOrder
  vtkSmartPointer<vtkTextureObject> OrderTexture;
  bool GPUMeshCurrent = false; // false whenever Mesh rebuilds (new points or cells)
  bool GPUScalarsCurrent = false;
  double Centre[3] = { 0.0, 0.0, 0.0 };
  int MaxTextureBufferSize = -1;
  bool WarnedTextureBuffer = false;
  // Backend choice: the context's GL_RENDERER, read once; -1 until read.
  int SoftwareRenderer = -1;
  std::string RendererString;
  // Opaque geometry: view depth per viewport pixel (+inf where none), and as a texture.
  std::vector<float> OpaqueDepth;
  vtkSmartPointer<vtkTextureObject> OpaqueDepthTexture;
  bool WarnedDepth = false;
  // CPU backend.
  uvr::CellWalkRayCaster Caster;
  std::vector<double> WorldPoints;
  std::vector<float> FarLimits;
  std::vector<float> CPUImage;
  vtkSmartPointer<vtkTextureObject> CPUTexture;
  bool CasterCurrent = false;        // the caster holds this mesh, under CasterMatrix
  bool CasterScalarsCurrent = false; // and these point scalars
  double CasterMatrix[16] = {};
  vtkIdType FiniteTets = 0;
  bool WarnedCamera = false;

  /// Rebuilds Visible unless it is current for these scalars and this transfer function.
  void UpdateVisible(const uvr::TransferFunction& tf);
  /// Order's visible tets into DrawOrder; returns how many.
  vtkIdType FilterDrawOrder();
  /// Whether the OpenGL backend's buffer textures can hold the mesh (the limit is read once a
  /// context; needs a current context).
  bool FitsTextureBuffers()
  {
    if (this->MaxTextureBufferSize < 0)
    {
      GLint size = 0;
      glGetIntegerv(GL_MAX_TEXTURE_BUFFER_SIZE, &size);
      this->MaxTextureBufferSize = size;
    }
    const uvr::TetMeshView mesh = this->Mesh.View();
    return mesh.NumberOfPoints <= this->MaxTextureBufferSize && mesh.NumberOfTets <= this->MaxTextureBufferSize;
  }
  /// Uploads what changed of the points, scalars and tets; false (and why) on failure.
  bool UploadMesh(vtkOpenGLRenderWindow* window, std::string& error, vtkIdType& bytesUploaded);

  void Release(vtkWindow* window)
  {
    for (vtkTextureObject* texture : { this->PsiTexture.Get(), this->TFTexture.Get(),
           this->OpaqueDepthTexture.Get(), this->CPUTexture.Get(), this->PointTexture.Get(), this->TetTexture.Get(),
           this->CellScalarTexture.Get(), this->OrderTexture.Get() })
    {
      if (texture)
      {
        texture->ReleaseGraphicsResources(window);
      }
    }
    for (vtkOpenGLBufferObject* buffer :
      { this->PointBuffer.Get(), this->TetBuffer.Get(), this->CellScalarBuffer.Get(), this->OrderBuffer.Get() })
    {
      if (buffer)
      {
        buffer->ReleaseGraphicsResources();
      }
    }
    if (this->Framebuffer)
    {
      this->Framebuffer->ReleaseGraphicsResources(window);
    }
    if (this->VAO)
    {
      this->VAO->ReleaseGraphicsResources();
    }
    this->OpaqueDepthTexture = nullptr;
    this->CPUTexture = nullptr;
    this->SoftwareRenderer = -1;
    this->NoShaderDoubles = false; // the next context may have them
    this->Framebuffer = nullptr;
    this->PsiTexture = nullptr;
    this->TFTexture = nullptr;
    this->VAO = nullptr;
    this->PointBuffer = nullptr;
    this->PointTexture = nullptr;
    this->TetBuffer = nullptr;
    this->TetTexture = nullptr;
    this->CellScalarBuffer = nullptr;
    this->CellScalarTexture = nullptr;
    this->OrderBuffer = nullptr;
    this->OrderTexture = nullptr;
    this->GPUMeshCurrent = false;
    this->GPUScalarsCurrent = false;
    this->MaxTextureBufferSize = -1;
    this->Program = nullptr;
    this->Composite.reset();
    this->TFTexels.clear();
    this->FramebufferSize[0] = this->FramebufferSize[1] = 0;
    this->Context = nullptr;
  }
};

vtkMPVOProjectedTetrahedraMapper::vtkMPVOProjectedTetrahedraMapper()
  : Impl(std::make_unique<Internals>())
{
}

vtkMPVOProjectedTetrahedraMapper::~vtkMPVOProjectedTetrahedraMapper()
{
  this->ReleaseGraphicsResources(nullptr);
}

void vtkMPVOProjectedTetrahedraMapper::ReleaseGraphicsResources(vtkWindow* window)
{
  this->Impl->Release(window);
  this->Superclass::ReleaseGraphicsResources(window);
}

bool vtkMPVOProjectedTetrahedraMapper::UpdateMesh()
{
  Internals& impl = *this->Impl;
  auto* grid = vtkUnstructuredGrid::SafeDownCast(this->GetInput());
  if (!grid)
  {
    vtkErrorMacro("The input is a " << (this->GetInput() ? this->GetInput()->GetClassName() : "null")
                                    << ", not a vtkUnstructuredGrid of tetrahedra.");
    return false;
  }
  if (grid->GetNumberOfCells() > 0 && !(grid->IsHomogeneous() && grid->GetCellType(0) == VTK_TETRA))
  {
    // Hexahedra, wedges, polyhedra...: split crack-free once, and again only when the input changes.
    if (impl.SplitSource != grid || impl.SplitTime != grid->GetMTime())
    {
      vtkNew<vtkCrackFreeTetrahedralize> split;
      split->SetInputData(grid);
      split->Update();
      impl.SplitGrid = split->GetOutput();
      impl.SplitSource = grid;
      impl.SplitTime = grid->GetMTime();
      vtkDebugMacro(<< "Split the non-tetrahedral input: " << split->GetReport());
    }
    grid = impl.SplitGrid;
  }
  impl.MeshValid = impl.Mesh.Update(grid);
  impl.Grid = impl.MeshValid ? grid : nullptr;
  this->AdjacencyBuildTime = impl.Mesh.GetAdjacencyBuildTime();
  if (!impl.MeshValid)
  {
    vtkErrorMacro(<< impl.Mesh.Error());
    return false;
  }
  if (impl.Mesh.WasRebuilt())
  {
    impl.ScalarArray = nullptr;
    impl.CasterCurrent = false;
    impl.GPUMeshCurrent = false;
    if (!impl.Mesh.Warnings().empty())
    {
      vtkWarningMacro(<< impl.Mesh.Warnings());
    }
  }
  return true;
}

bool vtkMPVOProjectedTetrahedraMapper::UpdateScalars()
{
  Internals& impl = *this->Impl;
  int cellFlag = 0;
  vtkDataArray* scalars = vtkAbstractMapper::GetScalars(
    impl.Grid, this->ScalarMode, this->ArrayAccessMode, this->ArrayId, this->ArrayName, cellFlag);
  if (!scalars)
  {
    vtkErrorMacro("No scalars to render: the input has no scalars"
      << (this->ArrayName ? std::string(" and no array named '") + this->ArrayName + "'" : std::string()) << ".");
    return false;
  }
  const bool cells = cellFlag == 1;
  if (cellFlag == 2)
  {
    vtkErrorMacro("The scalars '" << (scalars->GetName() ? scalars->GetName() : "")
                                  << "' are field data; this mapper needs point or cell data.");
    return false;
  }
  const int component = this->ScalarComponent;
  if (component >= scalars->GetNumberOfComponents())
  {
    vtkErrorMacro("ScalarComponent " << component << " does not exist: the array has "
                                     << scalars->GetNumberOfComponents() << " components.");
    return false;
  }
  if (impl.ScalarArray == scalars && impl.ScalarTime == scalars->GetMTime() && impl.ScalarComponent == component &&
    impl.CellScalars == cells)
  {
    return true;
  }
  const vtkIdType n = cells ? impl.Grid->GetNumberOfCells() : impl.Grid->GetNumberOfPoints();
  if (scalars->GetNumberOfTuples() < n)
  {
    vtkErrorMacro("The scalar array has " << scalars->GetNumberOfTuples() << " tuples for " << n
                                          << (cells ? " cells." : " points."));
    return false;
  }
  uvr::ConvertScalars(scalars, n, component, impl.Scalars);
  impl.ScalarArray = scalars;
  impl.ScalarTime = scalars->GetMTime();
  impl.ScalarComponent = component;
  impl.CellScalars = cells;
  impl.GPUScalarsCurrent = false;
  impl.CasterScalarsCurrent = false;
  impl.VisibleCurrent = false;
  const uvr::TetMeshView mesh = impl.Mesh.View();
  impl.FiniteTets = 0;
  for (std::int64_t t = 0; t < mesh.NumberOfTets; ++t)
  {
    const std::int64_t* ids = mesh.Tets + 4 * t;
    impl.FiniteTets += cells ? std::isfinite(impl.Scalars[t])
                             : std::isfinite(impl.Scalars[ids[0]]) && std::isfinite(impl.Scalars[ids[1]]) &&
        std::isfinite(impl.Scalars[ids[2]]) && std::isfinite(impl.Scalars[ids[3]]);
  }
  return true;
}

struct vtkMPVOProjectedTetrahedraMapper::Frame
{
  vtkRenderer* Renderer = nullptr;
  vtkVolume* Volume = nullptr;
  vtkOpenGLRenderWindow* Window = nullptr;
  vtkOpenGLState* State = nullptr;
  vtkCamera* Camera = nullptr;
  int Width = 0;
  int Height = 0;
  int Viewport[4] = { 0, 0, 0, 0 }; ///< the renderer's GL viewport
  uvr::TransferFunction TF;
  vtkNew<vtkMatrix4x4> ModelToWorld;
  double Aspect = 1.0;                ///< the tile's, as vtkOpenGLCamera computes it
  vtkMatrix4x4* Projection = nullptr; ///< the camera's, for that aspect
  bool OpaqueDepth = false;           ///< Internals::OpaqueDepth holds this frame's opaque surface
  vtkTextureObject* Image = nullptr;  ///< the premultiplied volume image to composite
};

namespace
{
bool IsSoftwareRenderer(const std::string& name)
{
  std::string lower = name;
  std::transform(lower.begin(), lower.end(), lower.begin(), [](unsigned char c) { return std::tolower(c); });
  return lower.find("llvmpipe") != std::string::npos || lower.find("softpipe") != std::string::npos ||
    lower.find("swrast") != std::string::npos;
}

struct TransformToWorld
{
  const double* In;
  double* Out;
  double M[16];
  void operator()(vtkIdType begin, vtkIdType end)
  {
    for (vtkIdType i = begin; i < end; ++i)
    {
      const double* p = this->In + 3 * i;
      double h[4];
      for (int r = 0; r < 4; ++r)
      {
        h[r] = this->M[4 * r] * p[0] + this->M[4 * r + 1] * p[1] + this->M[4 * r + 2] * p[2] + this->M[4 * r + 3];
      }
      for (int r = 0; r < 3; ++r)
      {
        this->Out[3 * i + r] = h[r] / h[3];
      }
    }
  }
};

void ConfigureTexture(vtkTextureObject* texture)
{
  texture->SetMinificationFilter(vtkTextureObject::Nearest);
  texture->SetMagnificationFilter(vtkTextureObject::Nearest);
  texture->SetWrapS(vtkTextureObject::ClampToEdge);
  texture->SetWrapT(vtkTextureObject::ClampToEdge);
}
}

const char* vtkMPVOProjectedTetrahedraMapper::GetOpenGLRenderer()
{
  return this->Impl->RendererString.c_str();
}

int vtkMPVOProjectedTetrahedraMapper::ResolveBackend(vtkOpenGLRenderWindow*)
{
  Internals& impl = *this->Impl;
  if (impl.SoftwareRenderer < 0)
  {
    const GLubyte* name = glGetString(GL_RENDERER);
    impl.RendererString = name ? reinterpret_cast<const char*>(name) : "";
    impl.SoftwareRenderer = IsSoftwareRenderer(impl.RendererString) ? 1 : 0;
  }
  if (this->Backend != AUTO)
  {
    return this->Backend;
  }
  if (impl.SoftwareRenderer)
  {
    return CPU;
  }
  // A mesh the OpenGL backend cannot hold (its buffer textures) goes to the CPU backend.
  if (!impl.FitsTextureBuffers())
  {
    if (!impl.WarnedTextureBuffer)
    {
      const uvr::TetMeshView mesh = impl.Mesh.View();
      vtkWarningMacro("The mesh (" << mesh.NumberOfPoints << " points, " << mesh.NumberOfTets
                                   << " tets) exceeds this OpenGL's texture buffer size ("
                                   << impl.MaxTextureBufferSize << "): rendering with the CPU backend.");
      impl.WarnedTextureBuffer = true;
    }
    return CPU;
  }
  return OPENGL;
}

bool vtkMPVOProjectedTetrahedraMapper::ReadOpaqueDepth(Frame& frame)
{
  // The framebuffer the volume is composited onto holds the opaque props' depth (they are drawn
  // before the volumetric pass).
  Internals& impl = *this->Impl;
  const int width = frame.Width, height = frame.Height;
  const std::size_t pixels = static_cast<std::size_t>(width) * height;
  std::vector<float> raw(pixels, 1.0f);
  unsigned int drawBinding = 0, drawBuffer = 0;
  frame.State->GetCurrentDrawFramebufferState(drawBinding, drawBuffer);
  for (int guard = 0; guard < 16 && glGetError() != GL_NO_ERROR; ++guard)
  {
  }
  frame.State->PushReadFramebufferBinding();
  frame.State->vtkglBindFramebuffer(GL_READ_FRAMEBUFFER, drawBinding);
  glReadPixels(frame.Viewport[0], frame.Viewport[1], width, height, GL_DEPTH_COMPONENT, GL_FLOAT, raw.data());
  const bool ok = glGetError() == GL_NO_ERROR;
  frame.State->PopReadFramebufferBinding();
  if (!ok)
  {
    if (!impl.WarnedDepth)
    {
      vtkWarningMacro("Cannot read the depth buffer (a multisampled framebuffer?): opaque geometry is ignored.");
      impl.WarnedDepth = true;
    }
    return false;
  }
  // Window depth to view depth through the projection's rows 2 and 3 (depth range [0, 1]).
  const double* P = frame.Projection->GetData();
  impl.OpaqueDepth.resize(pixels);
  bool any = false;
  for (std::size_t p = 0; p < pixels; ++p)
  {
    const double z = raw[p];
    if (!(z < 1.0))
    {
      impl.OpaqueDepth[p] = std::numeric_limits<float>::infinity();
      continue;
    }
    const double ndc = 2.0 * z - 1.0;
    const double zEye = (ndc * P[15] - P[11]) / (P[10] - ndc * P[14]);
    impl.OpaqueDepth[p] = static_cast<float>(-zEye);
    any = true;
  }
  return any;
}

void vtkMPVOProjectedTetrahedraMapper::Render(vtkRenderer* renderer, vtkVolume* volume)
{
  this->LastNumberOfThreads = uvr::RunOnAllCores([&] { this->RenderFrame(renderer, volume); });
}

void vtkMPVOProjectedTetrahedraMapper::RenderFrame(vtkRenderer* renderer, vtkVolume* volume)
{
  vtkOpenGLClearErrorMacro();
  this->NumberOfTetsDrawn = 0;
  this->SortTime = this->DrawTime = this->SubmitTime = 0.0;
  this->LastUploadBytes = 0;
  this->LastFrameUsedOpaqueDepth = false;
  Internals& impl = *this->Impl;
  auto* renWin = vtkOpenGLRenderWindow::SafeDownCast(renderer->GetRenderWindow());
  if (!renWin)
  {
    vtkErrorMacro("This mapper needs an OpenGL render window (vtkOpenGLRenderWindow).");
    return;
  }
  if (!this->GetInput() || this->GetInput()->GetNumberOfCells() == 0 || this->GetInput()->GetNumberOfPoints() == 0)
  {
    return;
  }
  if (this->BlendMode != COMPOSITE_BLEND)
  {
    vtkErrorMacro("Only composite blending is supported.");
    return;
  }
  if (!this->UpdateMesh() || !this->UpdateScalars())
  {
    return;
  }
  Frame frame;
  vtkVolumeProperty* property = volume->GetProperty();
  if (!property || !uvr::ConvertTransferFunction(property, frame.TF))
  {
    vtkErrorMacro("The volume property has no colour or no opacity transfer function.");
    return;
  }
  if (frame.TF.GetNumberOfNodes() == 0)
  {
    return;
  }
  int originX = 0, originY = 0;
  renderer->GetTiledSizeAndOrigin(&frame.Width, &frame.Height, &originX, &originY);
  if (frame.Width < 1 || frame.Height < 1)
  {
    return;
  }
  if (impl.Context && impl.Context != renWin)
  {
    impl.Release(impl.Context);
  }
  impl.Context = renWin;
  const int backend = this->ResolveBackend(renWin);
  this->LastBackend = backend;

  vtkNew<vtkTimerLog> timer;
  timer->StartTimer();
  frame.Renderer = renderer;
  frame.Volume = volume;
  frame.Window = renWin;
  frame.State = renWin->GetState();
  frame.Camera = renderer->GetActiveCamera();
  volume->GetModelToWorldMatrix(frame.ModelToWorld);
  // The aspect of the tile drawn, as vtkOpenGLCamera does (not the transposed GL form).
  double aspect[2] = { 1.0, 1.0 };
  renderer->ComputeAspect();
  renderer->GetAspect(aspect);
  frame.Aspect = aspect[0] / aspect[1];
  frame.Projection = frame.Camera->GetProjectionTransformMatrix(frame.Aspect, -1.0, 1.0);
  frame.State->vtkglGetIntegerv(GL_VIEWPORT, frame.Viewport);
  frame.OpaqueDepth = this->ReadOpaqueDepth(frame);
  this->LastFrameUsedOpaqueDepth = frame.OpaqueDepth;

  {
    vtkOpenGLState::ScopedglEnableDisable blendSaver(frame.State, GL_BLEND);
    vtkOpenGLState::ScopedglEnableDisable depthSaver(frame.State, GL_DEPTH_TEST);
    vtkOpenGLState::ScopedglEnableDisable cullSaver(frame.State, GL_CULL_FACE);
    vtkOpenGLState::ScopedglEnableDisable scissorSaver(frame.State, GL_SCISSOR_TEST);
    vtkOpenGLState::ScopedglBlendFuncSeparate blendFuncSaver(frame.State);
    vtkOpenGLState::ScopedglClearColor clearSaver(frame.State);
    vtkOpenGLState::ScopedglDepthMask depthMaskSaver(frame.State);
    const bool drawn = backend == CPU ? this->RenderCPU(frame) : this->RenderOpenGL(frame);
    frame.State->vtkglViewport(frame.Viewport[0], frame.Viewport[1], frame.Viewport[2], frame.Viewport[3]);
    if (drawn)
    {
      this->Composite(frame);
    }
  }
  timer->StopTimer();
  this->DrawTime = timer->GetElapsedTime() - this->SortTime;
  vtkOpenGLCheckErrorMacro("failed after Render");
}

bool vtkMPVOProjectedTetrahedraMapper::RenderCPU(Frame& frame)
{
  Internals& impl = *this->Impl;
  const int width = frame.Width, height = frame.Height;
  uvr::CellWalkRayCaster& caster = impl.Caster;
  const double* pointScalars = impl.CellScalars ? nullptr : impl.Scalars.data();
  const double* matrix = frame.ModelToWorld->GetData();
  if (!impl.CasterCurrent || !std::equal(matrix, matrix + 16, impl.CasterMatrix))
  {
    // The caster packs the mesh once, and again when it or the volume matrix changes.
    uvr::TetMeshView mesh = impl.Mesh.View();
    // The rays are cast in world coordinates, so that lengths (and ScalarOpacityUnitDistance) are
    // world lengths under any affine volume matrix, as with the OpenGL backend.
    if (!frame.ModelToWorld->IsIdentity())
    {
      impl.WorldPoints.resize(3 * static_cast<std::size_t>(mesh.NumberOfPoints));
      TransformToWorld transform{ mesh.Points, impl.WorldPoints.data(), {} };
      std::copy(matrix, matrix + 16, transform.M);
      vtkSMPTools::For(0, static_cast<vtkIdType>(mesh.NumberOfPoints), 16384, transform);
      mesh.Points = impl.WorldPoints.data();
    }
    caster.SetMesh(mesh, impl.Mesh.Adjacency().Neighbors(), pointScalars, impl.Mesh.JoinedTets());
    std::vector<double>().swap(impl.WorldPoints);
    std::copy(matrix, matrix + 16, impl.CasterMatrix);
    impl.CasterCurrent = impl.CasterScalarsCurrent = true;
  }
  else if (!impl.CasterScalarsCurrent)
  {
    caster.SetPointScalars(pointScalars);
    impl.CasterScalarsCurrent = true;
  }
  // Cell scalars are read in place (impl.Scalars outlives the frame).
  caster.SetCellScalars(impl.CellScalars ? impl.Scalars.data() : nullptr);
  // The walk still crosses fully transparent tets but skips their integration.
  impl.UpdateVisible(frame.TF);
  caster.SetTetVisibility(impl.Visible.data());
  caster.SetTransferFunction(frame.TF);
  caster.SetIntegrationMode(
    this->IntegrationMode == AVERAGED ? uvr::IntegrationMode::Averaged : uvr::IntegrationMode::Exact);
  caster.SetBackground(0.0, 0.0, 0.0); // the image is the premultiplied volume
  caster.SetTerminationAlpha(0.999);
  uvr::Camera camera;
  if (!vtkCellWalkRayCaster::ConvertCamera(frame.Camera, camera) && !impl.WarnedCamera)
  {
    vtkWarningMacro("The CPU backend does not model horizontal view angles, off-axis projections, window "
                    "centres or view shears; it renders with a plain vertical view angle.");
    impl.WarnedCamera = true;
  }
  if (!caster.SetCamera(camera, width, height))
  {
    vtkErrorMacro("Degenerate camera (position on the focal point, or a zero view angle).");
    return false;
  }
  const std::size_t pixels = static_cast<std::size_t>(width) * height;
  if (frame.OpaqueDepth)
  {
    impl.FarLimits.resize(pixels);
    for (int j = 0; j < height; ++j)
    {
      for (int i = 0; i < width; ++i)
      {
        const std::size_t p = static_cast<std::size_t>(j) * width + i;
        const float depth = impl.OpaqueDepth[p];
        impl.FarLimits[p] = std::isfinite(depth) ? static_cast<float>(caster.DistanceOfViewDepth(i, j, depth))
                                                 : std::numeric_limits<float>::infinity();
      }
    }
    caster.SetPixelFarLimits(impl.FarLimits.data());
  }
  impl.CPUImage.resize(4 * pixels);
  vtkCellWalkRayCaster::RenderTiles(caster, impl.CPUImage.data());
  caster.SetPixelFarLimits(nullptr);
  this->NumberOfTetsDrawn = impl.FiniteTets;

  if (!impl.CPUTexture)
  {
    impl.CPUTexture = vtkSmartPointer<vtkTextureObject>::New();
    impl.CPUTexture->SetContext(frame.Window);
  }
  impl.CPUTexture->SetInternalFormat(GL_RGBA32F);
  impl.CPUTexture->SetFormat(GL_RGBA);
  impl.CPUTexture->SetDataType(GL_FLOAT);
  if (!impl.CPUTexture->Create2DFromRaw(width, height, 4, VTK_FLOAT, impl.CPUImage.data()))
  {
    vtkErrorMacro("Cannot upload the ray-cast image as a floating-point texture.");
    return false;
  }
  ConfigureTexture(impl.CPUTexture);
  frame.Image = impl.CPUTexture;
  return true;
}

bool vtkMPVOProjectedTetrahedraMapper::Composite(Frame& frame)
{
  // Premultiplied "over" onto the renderer's framebuffer, no depth test: opaque geometry has
  // already stopped the rays.
  Internals& impl = *this->Impl;
  vtkOpenGLRenderWindow* renWin = frame.Window;
  if (!impl.Composite)
  {
    std::string fs = vtkOpenGLRenderUtilities::GetFullScreenQuadFragmentShaderTemplate();
    vtkShaderProgram::Substitute(fs, "//VTK::FSQ::Decl", "uniform sampler2D volumeImage;\n");
    vtkShaderProgram::Substitute(fs, "//VTK::FSQ::Impl", "  gl_FragData[0] = texture(volumeImage, texCoord);\n");
    impl.Composite = std::make_unique<vtkOpenGLQuadHelper>(renWin, nullptr, fs.c_str(), "");
  }
  else
  {
    renWin->GetShaderCache()->ReadyShaderProgram(impl.Composite->Program);
  }
  if (!impl.Composite->Program || !impl.Composite->Program->GetCompiled())
  {
    vtkErrorMacro("Cannot compile the compositing shader.");
    return false;
  }
  vtkTextureObject* image = frame.Image;
  image->SetMinificationFilter(vtkTextureObject::Nearest);
  image->SetMagnificationFilter(vtkTextureObject::Nearest);
  image->Activate();
  impl.Composite->Program->SetUniformi("volumeImage", image->GetTextureUnit());
  frame.State->vtkglDisable(GL_DEPTH_TEST);
  frame.State->vtkglDepthMask(GL_FALSE);
  frame.State->vtkglEnable(GL_BLEND);
  frame.State->vtkglBlendFuncSeparate(GL_ONE, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
  impl.Composite->Render();
  image->Deactivate();
  return true;
}

void vtkMPVOProjectedTetrahedraMapper::Internals::UpdateVisible(const uvr::TransferFunction& tf)
{
  // Only the attenuation decides whether a tet contributes (emission is colour x attenuation).
  std::vector<double> key;
  key.reserve(2 * tf.GetNumberOfNodes());
  for (std::size_t i = 0; i < tf.GetNumberOfNodes(); ++i)
  {
    key.push_back(tf.GetNodeScalar(i));
    key.push_back(tf.GetNodeValue(i).Tau);
  }
  const uvr::TetMeshView mesh = this->Mesh.View();
  if (this->VisibleCurrent && key == this->VisibleTF &&
    this->Visible.size() == static_cast<std::size_t>(mesh.NumberOfTets))
  {
    return;
  }
  std::vector<int> nonZeroBefore(tf.GetNumberOfNodes() + 1, 0);
  for (std::size_t i = 0; i < tf.GetNumberOfNodes(); ++i)
  {
    nonZeroBefore[i + 1] = nonZeroBefore[i] + (tf.GetNodeValue(i).Tau > 0.0 ? 1 : 0);
  }
  this->Visible.resize(static_cast<std::size_t>(mesh.NumberOfTets));
  ClassifyTets classify{ mesh.Tets, this->Scalars.data(), this->CellScalars, &tf, &nonZeroBefore,
    this->Visible.data() };
  vtkSMPTools::For(0, static_cast<vtkIdType>(mesh.NumberOfTets), 16384, classify);
  this->VisibleTF = key;
  this->VisibleCurrent = true;
}

vtkIdType vtkMPVOProjectedTetrahedraMapper::Internals::FilterDrawOrder()
{
  const vtkIdType n = static_cast<vtkIdType>(this->Order.size());
  const vtkIdType blocks = (n + kFilterBlock - 1) / kFilterBlock;
  this->BlockOffsets.assign(static_cast<std::size_t>(blocks) + 1, 0);
  FilterOrder filter{ this->Order.data(), this->Visible.data(), n, &this->BlockOffsets, nullptr };
  vtkSMPTools::For(0, blocks, 1, filter);
  vtkIdType total = 0;
  for (vtkIdType b = 0; b < blocks; ++b)
  {
    const vtkIdType count = this->BlockOffsets[b];
    this->BlockOffsets[b] = total;
    total += count;
  }
  this->DrawOrder.resize(static_cast<std::size_t>(std::max<vtkIdType>(total, 1)));
  filter.Out = this->DrawOrder.data();
  vtkSMPTools::For(0, blocks, 1, filter);
  return total;
}

bool vtkMPVOProjectedTetrahedraMapper::Internals::UploadMesh(
  vtkOpenGLRenderWindow* window, std::string& error, vtkIdType& bytesUploaded)
{
  const uvr::TetMeshView mesh = this->Mesh.View();
  if (!this->FitsTextureBuffers())
  {
    error = "The mesh (" + std::to_string(mesh.NumberOfPoints) + " points, " + std::to_string(mesh.NumberOfTets) +
      " tets) exceeds this OpenGL's texture buffer size (" + std::to_string(this->MaxTextureBufferSize) +
      "); use the CPU backend.";
    return false;
  }
  auto upload = [window, &bytesUploaded](vtkSmartPointer<vtkOpenGLBufferObject>& buffer,
                  vtkSmartPointer<vtkTextureObject>& texture, const void* data, std::size_t bytes,
                  unsigned int values, int components, int vtkType, unsigned int internalFormat) {
    if (!buffer)
    {
      buffer = vtkSmartPointer<vtkOpenGLBufferObject>::New();
      buffer->SetType(vtkOpenGLBufferObject::TextureBuffer);
    }
    if (!buffer->Upload(static_cast<const unsigned char*>(data), bytes, vtkOpenGLBufferObject::TextureBuffer))
    {
      return false;
    }
    bytesUploaded += static_cast<vtkIdType>(bytes);
    if (!texture)
    {
      texture = vtkSmartPointer<vtkTextureObject>::New();
      texture->SetContext(window);
    }
    texture->SetInternalFormat(internalFormat);
    return texture->CreateTextureBuffer(values, components, vtkType, buffer);
  };
  if (!this->GPUMeshCurrent || !this->GPUScalarsCurrent)
  {
    if (!this->GPUMeshCurrent)
    {
      // Floats relative to the bounding box's centre keep the precision of meshes far from the origin.
      double lo[3] = { VTK_DOUBLE_MAX, VTK_DOUBLE_MAX, VTK_DOUBLE_MAX };
      double hi[3] = { VTK_DOUBLE_MIN, VTK_DOUBLE_MIN, VTK_DOUBLE_MIN };
      for (std::int64_t p = 0; p < mesh.NumberOfPoints; ++p)
      {
        for (int a = 0; a < 3; ++a)
        {
          lo[a] = std::min(lo[a], mesh.Points[3 * p + a]);
          hi[a] = std::max(hi[a], mesh.Points[3 * p + a]);
        }
      }
      for (int a = 0; a < 3; ++a)
      {
        this->Centre[a] = mesh.NumberOfPoints > 0 ? 0.5 * (lo[a] + hi[a]) : 0.0;
      }
    }
    std::vector<float> texels(4 * static_cast<std::size_t>(mesh.NumberOfPoints));
    for (std::int64_t p = 0; p < mesh.NumberOfPoints; ++p)
    {
      for (int a = 0; a < 3; ++a)
      {
        texels[4 * p + a] = static_cast<float>(mesh.Points[3 * p + a] - this->Centre[a]);
      }
      texels[4 * p + 3] = this->CellScalars ? 0.0f : static_cast<float>(this->Scalars[p]);
    }
    if (!upload(this->PointBuffer, this->PointTexture, texels.data(), texels.size() * sizeof(float),
          static_cast<unsigned int>(mesh.NumberOfPoints), 4, VTK_FLOAT, GL_RGBA32F))
    {
      error = "Cannot upload the points.";
      return false;
    }
  }
  if (!this->GPUMeshCurrent)
  {
    std::vector<std::int32_t> ids(4 * static_cast<std::size_t>(mesh.NumberOfTets));
    std::transform(mesh.Tets, mesh.Tets + ids.size(), ids.begin(),
      [](std::int64_t id) { return static_cast<std::int32_t>(id); });
    if (!upload(this->TetBuffer, this->TetTexture, ids.data(), ids.size() * sizeof(std::int32_t),
          static_cast<unsigned int>(mesh.NumberOfTets), 4, VTK_INT, GL_RGBA32I))
    {
      error = "Cannot upload the tetrahedra.";
      return false;
    }
  }
  if (!this->GPUScalarsCurrent || !this->CellScalarTexture)
  {
    // A one-texel placeholder when the scalars are per point: the sampler must have a texture.
    std::vector<float> values(this->CellScalars ? this->Scalars.size() : 1, 0.0f);
    if (this->CellScalars)
    {
      std::transform(
        this->Scalars.begin(), this->Scalars.end(), values.begin(), [](double v) { return static_cast<float>(v); });
    }
    if (!upload(this->CellScalarBuffer, this->CellScalarTexture, values.data(), values.size() * sizeof(float),
          static_cast<unsigned int>(values.size()), 1, VTK_FLOAT, GL_R32F))
    {
      error = "Cannot upload the cell scalars.";
      return false;
    }
  }
  this->GPUMeshCurrent = true;
  this->GPUScalarsCurrent = true;
  return true;
}

bool vtkMPVOProjectedTetrahedraMapper::RenderOpenGL(Frame& frame)
{
  Internals& impl = *this->Impl;
  vtkOpenGLRenderWindow* renWin = frame.Window;
  const int width = frame.Width, height = frame.Height;
  const uvr::TransferFunction& tf = frame.TF;
  vtkNew<vtkTimerLog> timer;
  timer->StartTimer();

  // 1. Visibility order, with the eye (or the direction of projection) in model coordinates.
  vtkCamera* camera = frame.Camera;
  vtkMatrix4x4* modelToWorld = frame.ModelToWorld;
  // The sample grid of IMAGE_SPACE_EXACT is the frame's: the pixels drawn.
  uvr::SampleView view;
  std::string error;
  if (!uvr::ComputeSampleView(camera, modelToWorld, frame.Aspect, frame.Width, frame.Height, view, error))
  {
    vtkErrorMacro(<< error);
    return false;
  }
  impl.Sort.SetMode(static_cast<uvr::MPVOSort::Mode>(this->SortMode));
  uvr::SortBackToFront(impl.Mesh, impl.Sort, view, impl.Order);
  this->NumberOfCycleBreaks = impl.Sort.GetNumberOfCycleBreaks();
  timer->StopTimer();
  this->SortTime = timer->GetElapsedTime();
  timer->StartTimer();

  // 2. The tets drawn, in order: transparent ones (and NaN scalars) filtered out.
  impl.UpdateVisible(tf);
  const vtkIdType drawn = impl.FilterDrawOrder();
  this->NumberOfTetsDrawn = drawn;
  if (drawn == 0)
  {
    return false; // nothing to composite
  }

  // 3. GL resources: the mesh (when it changed), the float framebuffer (rebuilt on resize), the
  // Psi table, the transfer function.
  if (!impl.UploadMesh(renWin, error, this->LastUploadBytes))
  {
    vtkErrorMacro(<< error);
    return false;
  }
  vtkOpenGLState* state = frame.State;
  if (!impl.Framebuffer)
  {
    impl.Framebuffer = vtkSmartPointer<vtkOpenGLFramebufferObject>::New();
    impl.Framebuffer->SetContext(renWin);
    impl.FramebufferSize[0] = impl.FramebufferSize[1] = 0;
  }
  if (impl.FramebufferSize[0] != width || impl.FramebufferSize[1] != height)
  {
    state->PushFramebufferBindings();
    if (impl.FramebufferSize[0] == 0)
    {
      impl.Framebuffer->PopulateFramebuffer(width, height, true, 1, VTK_FLOAT, false, 0, 0);
    }
    else
    {
      impl.Framebuffer->Bind();
      impl.Framebuffer->Resize(width, height);
    }
    const char* description = nullptr;
    const bool complete =
      impl.Framebuffer->GetFrameBufferStatus(vtkOpenGLFramebufferObject::GetDrawMode(), description) != 0;
    state->PopFramebufferBindings();
    if (!complete)
    {
      vtkErrorMacro("Cannot create a floating-point framebuffer: " << (description ? description : "unknown"));
      impl.Framebuffer = nullptr;
      return false;
    }
    impl.FramebufferSize[0] = width;
    impl.FramebufferSize[1] = height;
  }
  if (!impl.PsiTexture)
  {
    const uvr::PsiTable table(kPsiTableSize);
    impl.PsiTexture = vtkSmartPointer<vtkTextureObject>::New();
    impl.PsiTexture->SetContext(renWin);
    impl.PsiTexture->SetInternalFormat(GL_R32F);
    impl.PsiTexture->SetFormat(GL_RED);
    impl.PsiTexture->SetDataType(GL_FLOAT);
    impl.PsiTexture->Create2DFromRaw(kPsiTableSize, kPsiTableSize, 1, VTK_FLOAT,
      const_cast<float*>(table.GetTexels().data()));
    impl.PsiTexture->SetMinificationFilter(vtkTextureObject::Linear);
    impl.PsiTexture->SetMagnificationFilter(vtkTextureObject::Linear);
    impl.PsiTexture->SetWrapS(vtkTextureObject::ClampToEdge);
    impl.PsiTexture->SetWrapT(vtkTextureObject::ClampToEdge);
  }
  const int nodes = static_cast<int>(tf.GetNumberOfNodes());
  std::vector<float> texels(8 * static_cast<std::size_t>(nodes), 0.0f);
  for (int i = 0; i < nodes; ++i)
  {
    const uvr::TFValue& v = tf.GetNodeValue(i);
    texels[4 * i] = static_cast<float>(tf.GetNodeScalar(i));
    float* row1 = texels.data() + 4 * (nodes + i);
    row1[0] = static_cast<float>(v.R);
    row1[1] = static_cast<float>(v.G);
    row1[2] = static_cast<float>(v.B);
    row1[3] = static_cast<float>(v.Tau);
  }
  if (nodes > kMaxUniformNodes && (!impl.TFTexture || texels != impl.TFTexels))
  {
    if (!impl.TFTexture)
    {
      impl.TFTexture = vtkSmartPointer<vtkTextureObject>::New();
      impl.TFTexture->SetContext(renWin);
    }
    impl.TFTexture->SetInternalFormat(GL_RGBA32F);
    impl.TFTexture->SetFormat(GL_RGBA);
    impl.TFTexture->SetDataType(GL_FLOAT);
    impl.TFTexture->Create2DFromRaw(nodes, 2, 4, VTK_FLOAT, texels.data());
    impl.TFTexture->SetMinificationFilter(vtkTextureObject::Nearest);
    impl.TFTexture->SetMagnificationFilter(vtkTextureObject::Nearest);
    impl.TFTexels = texels;
  }

  // 4. The per-frame upload: the order, one int32 per drawn tet.
  if (!impl.OrderBuffer)
  {
    impl.OrderBuffer = vtkSmartPointer<vtkOpenGLBufferObject>::New();
    impl.OrderBuffer->SetType(vtkOpenGLBufferObject::TextureBuffer);
    impl.OrderTexture = vtkSmartPointer<vtkTextureObject>::New();
    impl.OrderTexture->SetContext(renWin);
    impl.OrderTexture->SetInternalFormat(GL_R32I);
  }
  if (!impl.OrderBuffer->Upload(impl.DrawOrder.data(), static_cast<std::size_t>(drawn),
        vtkOpenGLBufferObject::TextureBuffer) ||
    !impl.OrderTexture->CreateTextureBuffer(static_cast<unsigned int>(drawn), 1, VTK_INT, impl.OrderBuffer))
  {
    vtkErrorMacro("Cannot upload the visibility order.");
    return false;
  }
  this->LastUploadBytes += static_cast<vtkIdType>(drawn * sizeof(std::int32_t));

  // 5. The tet program.
  const bool tfInTexture = nodes > kMaxUniformNodes;
  const bool shirleyTuchman = this->ProjectionMethod == SHIRLEY_TUCHMAN && !impl.NoShaderDoubles;
  auto buildProgram = [&](bool withShirleyTuchman) {
    const std::string dec = "//VTK::System::Dec\n";
    const std::string method = withShirleyTuchman ? "#define UVR_SHIRLEY_TUCHMAN\n" : "";
    std::string fs = kTetFragmentShader;
    fs.replace(0, dec.size(),
      dec + method +
        (tfInTexture ? std::string("#define UVR_TF_IN_TEXTURE\n")
                     : "#define UVR_TF_UNIFORM_NODES " + std::to_string(kMaxUniformNodes) + "\n"));
    // The classification's exact orientation tests need doubles (core since OpenGL 4.0).
    std::string gs = kTetGeometryShader;
    gs.replace(0, dec.size(),
      dec + (withShirleyTuchman ? "#extension GL_ARB_gpu_shader_fp64 : require\n" + method : std::string()));
    impl.Program = renWin->GetShaderCache()->ReadyShaderProgram(kTetVertexShader, fs.c_str(), gs.c_str());
    impl.ProgramUsesTexture = tfInTexture;
    impl.ProgramShirleyTuchman = withShirleyTuchman;
    if (!impl.VAO)
    {
      impl.VAO = vtkSmartPointer<vtkOpenGLVertexArrayObject>::New();
    }
    impl.VAO->ShaderProgramChanged();
    return impl.Program && impl.Program->GetCompiled();
  };
  if (!impl.Program || impl.ProgramUsesTexture != tfInTexture || impl.ProgramShirleyTuchman != shirleyTuchman)
  {
    // A context without doubles in shaders still draws, by back faces. The extension is asked
    // first, so that the usual case makes no failed compile; a compile that fails anyway
    // falls back the same way.
    const bool built = shirleyTuchman && GLEW_ARB_gpu_shader_fp64 && buildProgram(true);
    if (shirleyTuchman && !built)
    {
      vtkWarningMacro("ProjectionMethod SHIRLEY_TUCHMAN needs GL_ARB_gpu_shader_fp64 (doubles in shaders, "
                      "OpenGL 4.0), which this context lacks; drawing with BACK_FACES instead.");
      impl.NoShaderDoubles = true;
    }
    if (!built)
    {
      buildProgram(false);
    }
  }
  else
  {
    renWin->GetShaderCache()->ReadyShaderProgram(impl.Program);
  }
  if (!impl.Program || !impl.Program->GetCompiled())
  {
    vtkErrorMacro("Cannot compile the projected-tetrahedra shaders.");
    impl.Program = nullptr;
    return false;
  }
  this->LastProjectionMethod = impl.ProgramShirleyTuchman ? SHIRLEY_TUCHMAN : BACK_FACES;
  vtkShaderProgram* program = impl.Program;
  vtkMatrix4x4* projection = frame.Projection;
  vtkNew<vtkMatrix4x4> centredToEye;
  {
    vtkNew<vtkMatrix4x4> centre;
    for (int a = 0; a < 3; ++a)
    {
      centre->SetElement(a, 3, impl.Centre[a]);
    }
    vtkNew<vtkMatrix4x4> modelView;
    vtkMatrix4x4::Multiply4x4(camera->GetModelViewTransformMatrix(), modelToWorld, modelView);
    vtkMatrix4x4::Multiply4x4(modelView, centre, centredToEye);
  }
  float matrix[16];
  ColumnMajor(centredToEye, matrix);
  program->SetUniformMatrix4x4("centredToEye", matrix);
  vtkNew<vtkMatrix4x4> centredToClip;
  vtkMatrix4x4::Multiply4x4(projection, centredToEye, centredToClip);
  ColumnMajor(centredToClip, matrix);
  program->SetUniformMatrix4x4("centredToClip", matrix);
  vtkNew<vtkMatrix4x4> inverseProjection;
  vtkMatrix4x4::Invert(projection, inverseProjection);
  const char* columnNames[4] = { "inverseColumn0", "inverseColumn1", "inverseColumn2", "inverseColumn3" };
  for (int c = 0; c < 4; ++c)
  {
    float column[4];
    for (int r = 0; r < 4; ++r)
    {
      column[r] = static_cast<float>(inverseProjection->GetElement(r, c));
    }
    program->SetUniform4f(columnNames[c], column);
  }
  const float viewportSize[2] = { static_cast<float>(width), static_cast<float>(height) };
  program->SetUniform2f("viewportSize", viewportSize);
  // The centre of projection, P^-1 (0, 0, -1, 0): the eye (w > 0), or for a parallel projection
  // the point at infinity toward the viewer; scaled to w = 1 or a unit direction for the
  // shader's margins. Taken from the matrix, so view shears and off-axis frusta are right.
  double eye[4];
  for (int r = 0; r < 4; ++r)
  {
    eye[r] = -inverseProjection->GetElement(r, 2);
  }
  const double direction = std::sqrt(eye[0] * eye[0] + eye[1] * eye[1] + eye[2] * eye[2]);
  const double scale = std::abs(eye[3]) > 1e-12 * direction ? eye[3] : direction;
  const float eyePoint[4] = { static_cast<float>(eye[0] / scale), static_cast<float>(eye[1] / scale),
    static_cast<float>(eye[2] / scale), static_cast<float>(eye[3] / scale) };
  program->SetUniform4f("eyePoint", eyePoint);
  program->SetUniformi("cellScalars", impl.CellScalars ? 1 : 0);
  program->SetUniformi("tfCount", nodes);
  if (!tfInTexture)
  {
    std::vector<float> xs(nodes);
    for (int i = 0; i < nodes; ++i)
    {
      xs[i] = texels[4 * i];
    }
    program->SetUniform1fv("tfX", nodes, xs.data());
    program->SetUniform4fv("tfV", nodes, texels.data() + 4 * nodes);
  }
  program->SetUniformi("averaged", this->IntegrationMode == AVERAGED ? 1 : 0);
  program->SetUniformi("useOpaqueDepth", frame.OpaqueDepth ? 1 : 0);
  if (frame.OpaqueDepth)
  {
    if (!impl.OpaqueDepthTexture)
    {
      impl.OpaqueDepthTexture = vtkSmartPointer<vtkTextureObject>::New();
      impl.OpaqueDepthTexture->SetContext(renWin);
    }
    // A large finite value stands for "no surface" (+inf in a texture is not guaranteed).
    for (float& d : impl.OpaqueDepth)
    {
      d = std::min(d, 3.0e38f);
    }
    impl.OpaqueDepthTexture->SetInternalFormat(GL_R32F);
    impl.OpaqueDepthTexture->SetFormat(GL_RED);
    impl.OpaqueDepthTexture->SetDataType(GL_FLOAT);
    impl.OpaqueDepthTexture->Create2DFromRaw(width, height, 1, VTK_FLOAT, impl.OpaqueDepth.data());
    ConfigureTexture(impl.OpaqueDepthTexture);
    this->LastUploadBytes += static_cast<vtkIdType>(impl.OpaqueDepth.size() * sizeof(float));
  }

  // 6. Draw the tets back to front into the float framebuffer: one point per tet; the geometry
  // shader emits its faces, culling keeps the back ones.
  {
    state->PushFramebufferBindings();
    impl.Framebuffer->Bind();
    impl.Framebuffer->ActivateDrawBuffer(0);
    state->vtkglViewport(0, 0, width, height);
    state->vtkglDisable(GL_SCISSOR_TEST);
    state->vtkglClearColor(0.0f, 0.0f, 0.0f, 0.0f);
    state->vtkglClear(GL_COLOR_BUFFER_BIT);
    state->vtkglDisable(GL_DEPTH_TEST);
    state->vtkglDepthMask(GL_FALSE);
    state->vtkglEnable(GL_CULL_FACE);
    state->vtkglCullFace(GL_BACK);
    glFrontFace(GL_CCW);
    state->vtkglEnable(GL_BLEND);
    state->vtkglBlendFuncSeparate(GL_ONE, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);

    vtkTextureObject* textures[] = { impl.PsiTexture, impl.OrderTexture, impl.TetTexture, impl.PointTexture,
      impl.CellScalarTexture, frame.OpaqueDepth ? impl.OpaqueDepthTexture.Get() : nullptr,
      tfInTexture ? impl.TFTexture.Get() : nullptr };
    const char* samplers[] = { "psiTexture", "orderTexture", "tetTexture", "pointTexture", "cellScalarTexture",
      "opaqueDepth", "tfTexture" };
    for (int k = 0; k < 7; ++k)
    {
      if (textures[k])
      {
        textures[k]->Activate();
        program->SetUniformi(samplers[k], textures[k]->GetTextureUnit());
      }
    }
    impl.VAO->Bind();
    vtkNew<vtkTimerLog> submit;
    submit->StartTimer();
    const vtkIdType batch = this->BatchSize;
    for (vtkIdType first = 0; first < drawn; first += batch)
    {
      const vtkIdType count = std::min(batch, drawn - first);
      glDrawArrays(GL_POINTS, static_cast<GLint>(first), static_cast<GLsizei>(count));
    }
    submit->StopTimer();
    this->SubmitTime = submit->GetElapsedTime();
    impl.VAO->Release();
    for (int k = 6; k >= 0; --k)
    {
      if (textures[k])
      {
        textures[k]->Deactivate();
      }
    }
    state->vtkglDisable(GL_CULL_FACE);
    state->PopFramebufferBindings();
  }
  frame.Image = impl.Framebuffer->GetColorAttachmentAsTextureObject(0);
  return frame.Image != nullptr;
}


void vtkMPVOProjectedTetrahedraMapper::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "IntegrationMode: " << (this->IntegrationMode == EXACT ? "Exact" : "Averaged") << "\n";
  os << indent << "ScalarComponent: " << this->ScalarComponent << "\n";
  os << indent << "LastNumberOfThreads: " << this->LastNumberOfThreads << "\n";
  os << indent << "SortMode: " << vtkMPVOVisibilitySort::GetSortModeName(this->SortMode) << "\n";
  os << indent << "BatchSize: " << this->BatchSize << "\n";
  const char* projectionMethods[2] = { "BackFaces", "ShirleyTuchman" };
  os << indent << "ProjectionMethod: " << projectionMethods[this->ProjectionMethod] << "\n";
  os << indent << "LastProjectionMethod: " << projectionMethods[this->LastProjectionMethod] << "\n";
  const char* backends[3] = { "Auto", "OpenGL", "CPU" };
  os << indent << "Backend: " << backends[this->Backend] << "\n";
  os << indent << "LastBackend: " << backends[this->LastBackend] << "\n";
  os << indent << "OpenGLRenderer: " << this->Impl->RendererString << "\n";
  os << indent << "LastFrameUsedOpaqueDepth: " << this->LastFrameUsedOpaqueDepth << "\n";
  os << indent << "AdjacencyBuildTime: " << this->AdjacencyBuildTime << "\n";
  os << indent << "SortTime: " << this->SortTime << "\n";
  os << indent << "DrawTime: " << this->DrawTime << "\n";
  os << indent << "SubmitTime: " << this->SubmitTime << "\n";
  os << indent << "LastUploadBytes: " << this->LastUploadBytes << "\n";
  os << indent << "NumberOfCycleBreaks: " << this->NumberOfCycleBreaks << "\n";
  os << indent << "NumberOfTetsDrawn: " << this->NumberOfTetsDrawn << "\n";
}
