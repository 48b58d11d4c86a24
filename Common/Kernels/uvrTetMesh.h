// uvrTetMesh: the plain view of a tetrahedral mesh that every UVR kernel reads.
// Kernels know nothing of vtkObject; VTK classes fill this view from a vtkUnstructuredGrid.
#ifndef uvrTetMesh_h
#define uvrTetMesh_h

#include <cstdint>

namespace uvr
{
/// A non-owning view: Points holds 3 doubles per point, Tets 4 point ids per tetrahedron.
/// Local face f of a tetrahedron is the face opposite its local vertex f, with the vertices
/// listed in kTetFaceVertices[f]; for a positively oriented tet (det(p1-p0,p2-p0,p3-p0) > 0)
/// these triangles wind counter-clockwise seen from outside.
struct TetMeshView
{
  const double* Points = nullptr;
  std::int64_t NumberOfPoints = 0;
  const std::int64_t* Tets = nullptr;
  std::int64_t NumberOfTets = 0;
};

constexpr int kTetFaceVertices[4][3] = { { 1, 2, 3 }, { 0, 3, 2 }, { 0, 1, 3 }, { 0, 2, 1 } };
}

#endif
