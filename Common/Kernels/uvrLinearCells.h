// uvrLinearCells: the linear 3D cell types the kernels take, numbered as VTK's, and their node
// counts; shared by the split (Filters/Kernels) and the native walk (Rendering/Kernels).
#ifndef uvrLinearCells_h
#define uvrLinearCells_h

#include <cstdint>

namespace uvr
{
/// Linear cell types, numbered as VTK's VTK_TETRA ... VTK_HEXAGONAL_PRISM.
enum class LinearCellType : std::uint8_t
{
  Tetra = 10,
  Voxel = 11,
  Hexahedron = 12,
  Wedge = 13,
  Pyramid = 14,
  PentagonalPrism = 15,
  HexagonalPrism = 16
};

/// Number of nodes of the type (4, 8, 8, 6, 5, 10, 12); 0 for any other value.
constexpr int NumberOfCellNodes(LinearCellType type)
{
  switch (type)
  {
    case LinearCellType::Tetra:
      return 4;
    case LinearCellType::Voxel:
    case LinearCellType::Hexahedron:
      return 8;
    case LinearCellType::Wedge:
      return 6;
    case LinearCellType::Pyramid:
      return 5;
    case LinearCellType::PentagonalPrism:
      return 10;
    case LinearCellType::HexagonalPrism:
      return 12;
  }
  return 0;
}
}

#endif
