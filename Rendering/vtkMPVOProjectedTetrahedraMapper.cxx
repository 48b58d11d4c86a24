#include "vtkMPVOProjectedTetrahedraMapper.h"

#include "vtkCrackFreeTetrahedralize.h"

#include "uvrCellWalkRayCaster.h"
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
#include <cctype>
#include <limits>
#include <cmath>
#include <string>
#include <vector>

vtkStandardNewMacro(vtkMPVOProjectedTetrahedraMapper);

namespace
{
// Per triangle vertex: NDC x, y; front and back view depth; front and back scalar.
constexpr int kFloatsPerVertex = 6;
constexpr int kVerticesPerTet = 5; // the 4 tet vertices (silhouette) and the thick vertex
constexpr int kIndicesPerTet = 12; // up to 4 triangles; unused ones are degenerate
constexpr int kPsiTableSize = 512;
constexpr int kMaxUniformNodes = 64;

// The front and back eye-space points of a vertex follow from its NDC position and view depth
// d (z_eye = -d) through the projection: clip = (ndc * w, zc, w) with zc, w from rows 2 and 3
// of P, and eye = P^-1 clip. The back point and scalar are passed multiplied by
// k = w_front / w_back so that the rasterizer's perspective-correct interpolation (with the
// front surface's w) gives the back surface's own perspective-correct values after dividing
// by the interpolated k.
const char* kTetVertexShader = R"(//VTK::System::Dec
in vec2 ndcXY;
in vec2 depths;
in vec2 scalars;
uniform vec4 depthRows;
uniform vec4 inverseRow0;
uniform vec4 inverseRow1;
uniform vec4 inverseRow2;
uniform vec4 inverseRow3;
out vec3 frontEye;
out vec4 backEyeK;
out float frontScalar;
out float backScalarK;
vec4 clipAt(float d)
{
  float ze = -d;
  float w = depthRows.z * ze + depthRows.w;
  return vec4(ndcXY * w, depthRows.x * ze + depthRows.y, w);
}
vec3 eyeOf(vec4 c)
{
  vec4 e = vec4(dot(inverseRow0, c), dot(inverseRow1, c), dot(inverseRow2, c), dot(inverseRow3, c));
  return e.xyz / e.w;
}
void main()
{
  vec4 cf = clipAt(depths.x);
  vec4 cb = clipAt(depths.y);
  float k = cf.w / cb.w;
  frontEye = eyeOf(cf);
  backEyeK = vec4(eyeOf(cb) * k, k);
  frontScalar = scalars.x;
  backScalarK = scalars.y * k;
  gl_Position = cf;
}
)";

const char* kTetFragmentShader = R"(//VTK::System::Dec
//VTK::Output::Dec
in vec3 frontEye;
in vec4 backEyeK;
in float frontScalar;
in float backScalarK;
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

void main()
{
  vec3 backEye = backEyeK.xyz / backEyeK.w;
  float sF = frontScalar;
  float sB = backScalarK / backEyeK.w;
  if (useOpaqueDepth != 0)
  {
    // Cut the segment where the pixel's ray meets the opaque surface: the view depth is linear
    // along the segment (both ends lie on the pixel's ray), and so is the scalar.
    float dO = texelFetch(opaqueDepth, ivec2(gl_FragCoord.xy), 0).r;
    float dF = -frontEye.z;
    float dB = -backEye.z;
    if (dO <= dF) { discard; }
    if (dO < dB)
    {
      float w = (dO - dF) / (dB - dF);
      backEye = mix(frontEye, backEye, w);
      sB = mix(sF, sB, w);
    }
  }
  float len = length(backEye - frontEye);
  if (!(len > 0.0) || tfCount < 1) { discard; }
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

struct TransformPoints
{
  const double* Points;
  float* Screen; // per point: x, y (pixels), w, depth
  double MV[16];
  double P[16];
  double Width;
  double Height;
  void operator()(vtkIdType begin, vtkIdType end)
  {
    for (vtkIdType i = begin; i < end; ++i)
    {
      const double* p = this->Points + 3 * i;
      double e[4];
      for (int r = 0; r < 4; ++r)
      {
        e[r] = this->MV[4 * r] * p[0] + this->MV[4 * r + 1] * p[1] + this->MV[4 * r + 2] * p[2] + this->MV[4 * r + 3];
      }
      double c[4];
      for (int r = 0; r < 4; ++r)
      {
        c[r] = this->P[4 * r] * e[0] + this->P[4 * r + 1] * e[1] + this->P[4 * r + 2] * e[2] + this->P[4 * r + 3] * e[3];
      }
      float* s = this->Screen + 4 * i;
      if (c[3] > 0.0)
      {
        s[0] = static_cast<float>((c[0] / c[3] + 1.0) * 0.5 * this->Width);
        s[1] = static_cast<float>((c[1] / c[3] + 1.0) * 0.5 * this->Height);
      }
      else
      {
        s[0] = s[1] = 0.0f;
      }
      s[2] = static_cast<float>(c[3]);
      s[3] = static_cast<float>(-e[2] / e[3]);
    }
  }
};

struct BuildTriangles
{
  const std::int64_t* Order;
  const std::int64_t* Tets;
  const float* Screen;
  const double* Scalars;
  float* Vertices;
  std::uint32_t* Indices;
  unsigned char* Drawn;
  double Width;
  double Height;
  void operator()(vtkIdType begin, vtkIdType end)
  {
    uvr::TetProjection projection;
    for (vtkIdType i = begin; i < end; ++i)
    {
      float* out = this->Vertices + static_cast<std::size_t>(i) * kVerticesPerTet * kFloatsPerVertex;
      const std::int64_t* ids = this->Tets + 4 * this->Order[i];
      uvr::ProjectedTetVertex v[4];
      bool culled = false;
      bool left = true, right = true, below = true, above = true;
      for (int k = 0; k < 4 && !culled; ++k)
      {
        const float* s = this->Screen + 4 * ids[k];
        const double scalar = this->Scalars[ids[k]];
        if (!(s[2] > 0.0f) || std::isnan(scalar))
        {
          culled = true;
          break;
        }
        v[k].X = s[0];
        v[k].Y = s[1];
        v[k].W = s[2];
        v[k].Depth = s[3];
        v[k].Scalar = scalar;
        left = left && s[0] < 0.0f;
        right = right && s[0] > this->Width;
        below = below && s[1] < 0.0f;
        above = above && s[1] > this->Height;
      }
      int n = 0;
      if (!culled && !(left || right || below || above))
      {
        uvr::ProjectTetrahedron(v, projection);
        n = projection.NumberOfTriangles;
      }
      this->Drawn[i] = n > 0;
      auto write = [this](float* o, const uvr::ProjectedTriangleVertex& t) {
        o[0] = static_cast<float>(t.X / this->Width * 2.0 - 1.0);
        o[1] = static_cast<float>(t.Y / this->Height * 2.0 - 1.0);
        o[2] = static_cast<float>(t.FrontDepth);
        o[3] = static_cast<float>(t.BackDepth);
        o[4] = static_cast<float>(t.FrontScalar);
        o[5] = static_cast<float>(t.BackScalar);
      };
      std::uint32_t* index = this->Indices + static_cast<std::size_t>(i) * kIndicesPerTet;
      const std::uint32_t base = static_cast<std::uint32_t>(i * kVerticesPerTet);
      if (n > 0)
      {
        // Silhouette copies of the 4 vertices, then the thick vertex.
        for (int k = 0; k < 3 * n; ++k)
        {
          const int c = projection.Corners[k];
          if (c < 4)
          {
            write(out + kFloatsPerVertex * c, projection.Vertices[k]);
          }
          index[k] = base + c;
        }
        write(out + kFloatsPerVertex * 4, projection.Thick);
      }
      else
      {
        std::fill(out, out + kVerticesPerTet * kFloatsPerVertex, 0.0f);
      }
      // Degenerate triangles (one point, zero area) fill the unused slots.
      for (int k = 3 * n; k < kIndicesPerTet; ++k)
      {
        index[k] = base;
      }
    }
  }
};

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
  // Scalars cache.
  vtkDataArray* ScalarArray = nullptr;
  vtkMTimeType ScalarTime = 0;
  int ScalarComponent = 0;
  std::vector<double> Scalars;
  // Per frame.
  uvr::MPVOSort Sort;
  std::vector<std::uint8_t> FaceOrder;
  std::vector<std::int64_t> Order;
  std::vector<float> Screen;
  std::vector<float> Vertices;
  std::vector<std::uint32_t> Indices;
  std::vector<unsigned char> Drawn;
  // Transfer function.
  std::vector<float> TFTexels;
  // OpenGL.
  vtkOpenGLRenderWindow* Context = nullptr;
  vtkSmartPointer<vtkOpenGLFramebufferObject> Framebuffer;
  int FramebufferSize[2] = { 0, 0 };
  vtkSmartPointer<vtkTextureObject> PsiTexture;
  vtkSmartPointer<vtkTextureObject> TFTexture;
  vtkSmartPointer<vtkOpenGLBufferObject> VBO;
  vtkSmartPointer<vtkOpenGLBufferObject> IBO;
  vtkSmartPointer<vtkOpenGLVertexArrayObject> VAO;
  vtkShaderProgram* Program = nullptr;
  bool ProgramUsesTexture = false;
  std::unique_ptr<vtkOpenGLQuadHelper> Composite;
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
  vtkIdType FiniteTets = 0;
  bool WarnedCamera = false;

  void Release(vtkWindow* window)
  {
    if (this->Framebuffer)
    {
      this->Framebuffer->ReleaseGraphicsResources(window);
    }
    if (this->PsiTexture)
    {
      this->PsiTexture->ReleaseGraphicsResources(window);
    }
    if (this->TFTexture)
    {
      this->TFTexture->ReleaseGraphicsResources(window);
    }
    if (this->VBO)
    {
      this->VBO->ReleaseGraphicsResources();
    }
    if (this->IBO)
    {
      this->IBO->ReleaseGraphicsResources();
    }
    if (this->VAO)
    {
      this->VAO->ReleaseGraphicsResources();
    }
    if (this->OpaqueDepthTexture)
    {
      this->OpaqueDepthTexture->ReleaseGraphicsResources(window);
    }
    if (this->CPUTexture)
    {
      this->CPUTexture->ReleaseGraphicsResources(window);
    }
    this->OpaqueDepthTexture = nullptr;
    this->CPUTexture = nullptr;
    this->SoftwareRenderer = -1;
    this->Framebuffer = nullptr;
    this->PsiTexture = nullptr;
    this->TFTexture = nullptr;
    this->VBO = nullptr;
    this->IBO = nullptr;
    this->VAO = nullptr;
    this->Program = nullptr;
    this->Composite.reset();
    this->TFTexels.clear();
    this->FramebufferSize[0] = this->FramebufferSize[1] = 0;
    this->Context = nullptr;
  }
};

vtkMPVOProjectedTetrahedraMapper::vtkMPVOProjectedTetrahedraMapper()
  : Impl(new Internals)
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
    vtkErrorMacro("No scalars to render: the input has no point scalars"
      << (this->ArrayName ? std::string(" and no point array named '") + this->ArrayName + "'" : std::string())
      << ".");
    return false;
  }
  if (cellFlag)
  {
    vtkErrorMacro("The scalars '" << (scalars->GetName() ? scalars->GetName() : "")
                                  << "' are cell data; this mapper needs point data (vtkCellDataToPointData).");
    return false;
  }
  const int component = this->ScalarComponent;
  if (component >= scalars->GetNumberOfComponents())
  {
    vtkErrorMacro("ScalarComponent " << component << " does not exist: the array has "
                                     << scalars->GetNumberOfComponents() << " components.");
    return false;
  }
  if (impl.ScalarArray == scalars && impl.ScalarTime == scalars->GetMTime() && impl.ScalarComponent == component)
  {
    return true;
  }
  const vtkIdType n = impl.Grid->GetNumberOfPoints();
  if (scalars->GetNumberOfTuples() < n)
  {
    vtkErrorMacro("The scalar array has " << scalars->GetNumberOfTuples() << " tuples for " << n << " points.");
    return false;
  }
  impl.Scalars.resize(n);
  const int nc = scalars->GetNumberOfComponents();
  for (vtkIdType p = 0; p < n; ++p)
  {
    if (component >= 0)
    {
      impl.Scalars[p] = scalars->GetComponent(p, component);
    }
    else
    {
      double sum = 0.0;
      for (int c = 0; c < nc; ++c)
      {
        const double v = scalars->GetComponent(p, c);
        sum += v * v;
      }
      impl.Scalars[p] = std::sqrt(sum);
    }
  }
  impl.ScalarArray = scalars;
  impl.ScalarTime = scalars->GetMTime();
  impl.ScalarComponent = component;
  const uvr::TetMeshView mesh = impl.Mesh.View();
  impl.FiniteTets = 0;
  for (std::int64_t t = 0; t < mesh.NumberOfTets; ++t)
  {
    const std::int64_t* ids = mesh.Tets + 4 * t;
    impl.FiniteTets += std::isfinite(impl.Scalars[ids[0]]) && std::isfinite(impl.Scalars[ids[1]]) &&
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
  vtkMatrix4x4* Projection = nullptr; ///< the camera's, for the tile's aspect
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
  return impl.SoftwareRenderer ? CPU : OPENGL;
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
  vtkOpenGLClearErrorMacro();
  this->NumberOfTetsDrawn = 0;
  this->SortTime = this->DrawTime = 0.0;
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
  frame.Projection = frame.Camera->GetProjectionTransformMatrix(aspect[0] / aspect[1], -1.0, 1.0);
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
  uvr::TetMeshView mesh = impl.Mesh.View();
  // The rays are cast in world coordinates, so that lengths (and ScalarOpacityUnitDistance) are
  // world lengths under any affine volume matrix, as with the OpenGL backend.
  if (!frame.ModelToWorld->IsIdentity())
  {
    impl.WorldPoints.resize(3 * static_cast<std::size_t>(mesh.NumberOfPoints));
    TransformToWorld transform{ mesh.Points, impl.WorldPoints.data(), {} };
    std::copy(frame.ModelToWorld->GetData(), frame.ModelToWorld->GetData() + 16, transform.M);
    vtkSMPTools::For(0, static_cast<vtkIdType>(mesh.NumberOfPoints), 16384, transform);
    mesh.Points = impl.WorldPoints.data();
  }
  uvr::CellWalkRayCaster& caster = impl.Caster;
  caster.SetMesh(mesh, impl.Mesh.Adjacency().Neighbors(), impl.Scalars.data());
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
    impl.Composite.reset(new vtkOpenGLQuadHelper(renWin, nullptr, fs.c_str(), ""));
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
  vtkNew<vtkMatrix4x4> worldToModel;
  vtkMatrix4x4::Invert(modelToWorld, worldToModel);
  const bool parallel = camera->GetParallelProjection() != 0;
  double viewPoint[3];
  if (parallel)
  {
    double d[4] = { 0, 0, 0, 0 };
    camera->GetDirectionOfProjection(d);
    double m[4];
    worldToModel->MultiplyPoint(d, m);
    viewPoint[0] = m[0], viewPoint[1] = m[1], viewPoint[2] = m[2];
  }
  else
  {
    double e[4] = { 0, 0, 0, 1 };
    camera->GetPosition(e);
    double m[4];
    worldToModel->MultiplyPoint(e, m);
    viewPoint[0] = m[0] / m[3], viewPoint[1] = m[1] / m[3], viewPoint[2] = m[2] / m[3];
  }
  const uvr::TetMeshView mesh = impl.Mesh.View();
  const std::int64_t ntets = mesh.NumberOfTets;
  impl.Sort.SetMode(this->SortMode == MPVO
      ? uvr::MPVOSort::MPVO
      : (this->SortMode == MPVONC ? uvr::MPVOSort::MPVONC : uvr::MPVOSort::MPVONCDeferBoundary));
  uvr::SortBackToFront(impl.Mesh, impl.Sort, viewPoint, parallel, impl.FaceOrder, impl.Order);
  this->NumberOfCycleBreaks = impl.Sort.GetNumberOfCycleBreaks();
  timer->StopTimer();
  this->SortTime = timer->GetElapsedTime();
  timer->StartTimer();

  // 2. Project the points: pixels, clip w and view depth.
  vtkMatrix4x4* view = camera->GetModelViewTransformMatrix();
  vtkNew<vtkMatrix4x4> modelView;
  vtkMatrix4x4::Multiply4x4(view, modelToWorld, modelView);
  vtkMatrix4x4* projection = frame.Projection;
  TransformPoints transform;
  transform.Points = mesh.Points;
  impl.Screen.resize(4 * static_cast<std::size_t>(mesh.NumberOfPoints));
  transform.Screen = impl.Screen.data();
  std::copy(modelView->GetData(), modelView->GetData() + 16, transform.MV);
  std::copy(projection->GetData(), projection->GetData() + 16, transform.P);
  transform.Width = width;
  transform.Height = height;
  vtkSMPTools::For(0, static_cast<vtkIdType>(mesh.NumberOfPoints), 16384, transform);
  vtkNew<vtkMatrix4x4> inverseProjection;
  vtkMatrix4x4::Invert(projection, inverseProjection);

  // 3. GL resources: the float framebuffer (rebuilt on resize), the Psi table, the transfer function.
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

  // 4. The tet program.
  const bool tfInTexture = nodes > kMaxUniformNodes;
  if (!impl.Program || impl.ProgramUsesTexture != tfInTexture)
  {
    std::string fs = kTetFragmentShader;
    const std::string dec = "//VTK::System::Dec\n";
    fs.replace(0, dec.size(),
      dec + (tfInTexture ? std::string("#define UVR_TF_IN_TEXTURE\n")
                         : "#define UVR_TF_UNIFORM_NODES " + std::to_string(kMaxUniformNodes) + "\n"));
    impl.Program = renWin->GetShaderCache()->ReadyShaderProgram(kTetVertexShader, fs.c_str(), "");
    impl.ProgramUsesTexture = tfInTexture;
    if (!impl.VAO)
    {
      impl.VAO = vtkSmartPointer<vtkOpenGLVertexArrayObject>::New();
      impl.VBO = vtkSmartPointer<vtkOpenGLBufferObject>::New();
      impl.VBO->SetType(vtkOpenGLBufferObject::ArrayBuffer);
      impl.IBO = vtkSmartPointer<vtkOpenGLBufferObject>::New();
      impl.IBO->SetType(vtkOpenGLBufferObject::ElementArrayBuffer);
    }
    impl.VAO->ShaderProgramChanged();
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
  vtkShaderProgram* program = impl.Program;
  const double* P = projection->GetData();
  const float depthRows[4] = { static_cast<float>(P[10]), static_cast<float>(P[11]), static_cast<float>(P[14]),
    static_cast<float>(P[15]) };
  program->SetUniform4f("depthRows", depthRows);
  const char* rowNames[4] = { "inverseRow0", "inverseRow1", "inverseRow2", "inverseRow3" };
  for (int r = 0; r < 4; ++r)
  {
    float row[4];
    for (int c = 0; c < 4; ++c)
    {
      row[c] = static_cast<float>(inverseProjection->GetElement(r, c));
    }
    program->SetUniform4f(rowNames[r], row);
  }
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
  }

  // 5. Draw the tets back to front into the float framebuffer.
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
    state->vtkglDisable(GL_CULL_FACE);
    state->vtkglEnable(GL_BLEND);
    state->vtkglBlendFuncSeparate(GL_ONE, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);

    impl.PsiTexture->Activate();
    program->SetUniformi("psiTexture", impl.PsiTexture->GetTextureUnit());
    if (frame.OpaqueDepth)
    {
      impl.OpaqueDepthTexture->Activate();
      program->SetUniformi("opaqueDepth", impl.OpaqueDepthTexture->GetTextureUnit());
    }
    if (tfInTexture)
    {
      impl.TFTexture->Activate();
      program->SetUniformi("tfTexture", impl.TFTexture->GetTextureUnit());
    }

    const std::int64_t batch = this->BatchSize;
    impl.Vertices.resize(static_cast<std::size_t>(std::min<std::int64_t>(batch, ntets)) * kVerticesPerTet *
      kFloatsPerVertex);
    impl.Drawn.resize(static_cast<std::size_t>(std::min<std::int64_t>(batch, ntets)));
    impl.Indices.resize(static_cast<std::size_t>(std::min<std::int64_t>(batch, ntets)) * kIndicesPerTet);
    impl.VAO->Bind();
    bool attributesSet = false;
    const GLsizei stride = kFloatsPerVertex * sizeof(float);
    for (std::int64_t first = 0; first < ntets; first += batch)
    {
      const std::int64_t count = std::min(batch, ntets - first);
      BuildTriangles build;
      build.Order = impl.Order.data() + first;
      build.Tets = mesh.Tets;
      build.Screen = impl.Screen.data();
      build.Scalars = impl.Scalars.data();
      build.Vertices = impl.Vertices.data();
      build.Indices = impl.Indices.data();
      build.Drawn = impl.Drawn.data();
      build.Width = width;
      build.Height = height;
      vtkSMPTools::For(0, count, 2048, build);
      for (std::int64_t i = 0; i < count; ++i)
      {
        this->NumberOfTetsDrawn += impl.Drawn[i];
      }
      impl.VBO->Upload(impl.Vertices.data(), static_cast<std::size_t>(count) * kVerticesPerTet * kFloatsPerVertex,
        vtkOpenGLBufferObject::ArrayBuffer);
      if (!attributesSet)
      {
        impl.VAO->AddAttributeArray(program, impl.VBO, "ndcXY", 0, stride, VTK_FLOAT, 2, false);
        impl.VAO->AddAttributeArray(program, impl.VBO, "depths", 2 * sizeof(float), stride, VTK_FLOAT, 2, false);
        impl.VAO->AddAttributeArray(program, impl.VBO, "scalars", 4 * sizeof(float), stride, VTK_FLOAT, 2, false);
        attributesSet = true;
      }
      impl.IBO->Upload(impl.Indices.data(), static_cast<std::size_t>(count) * kIndicesPerTet,
        vtkOpenGLBufferObject::ElementArrayBuffer);
      glDrawRangeElements(GL_TRIANGLES, 0, static_cast<GLuint>(count * kVerticesPerTet - 1),
        static_cast<GLsizei>(count * kIndicesPerTet), GL_UNSIGNED_INT, nullptr);
    }
    impl.IBO->Release();
    impl.VAO->Release();
    impl.VBO->Release();
    if (tfInTexture)
    {
      impl.TFTexture->Deactivate();
    }
    impl.PsiTexture->Deactivate();
    if (frame.OpaqueDepth)
    {
      impl.OpaqueDepthTexture->Deactivate();
    }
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
  os << indent << "SortMode: "
     << (this->SortMode == MPVO ? "MPVO" : (this->SortMode == MPVONC ? "MPVONC" : "MPVONCDeferBoundary")) << "\n";
  os << indent << "BatchSize: " << this->BatchSize << "\n";
  const char* backends[3] = { "Auto", "OpenGL", "CPU" };
  os << indent << "Backend: " << backends[this->Backend] << "\n";
  os << indent << "LastBackend: " << backends[this->LastBackend] << "\n";
  os << indent << "OpenGLRenderer: " << this->Impl->RendererString << "\n";
  os << indent << "LastFrameUsedOpaqueDepth: " << this->LastFrameUsedOpaqueDepth << "\n";
  os << indent << "AdjacencyBuildTime: " << this->AdjacencyBuildTime << "\n";
  os << indent << "SortTime: " << this->SortTime << "\n";
  os << indent << "DrawTime: " << this->DrawTime << "\n";
  os << indent << "NumberOfCycleBreaks: " << this->NumberOfCycleBreaks << "\n";
  os << indent << "NumberOfTetsDrawn: " << this->NumberOfTetsDrawn << "\n";
}
