// uvrScreenBins: a mesh's boundary faces binned by their pixel footprints, for the cell walks
// (uvrCellWalkRayCaster, uvrNativeCellWalk): each ray tests the faces of its bin whose footprint
// holds its pixel, and the faces without a bounded footprint (cut by the eye's plane), to find
// where it enters the mesh.
#ifndef uvrScreenBins_h
#define uvrScreenBins_h

#include "uvrSampleView.h"

#include <cstddef>
#include <cstdint>
#include <vector>

namespace uvr
{
class ScreenBins
{
public:
  /// boxes[f]: the pixel centres face f may cover (X0 > X1: none); unbounded: the faces every ray
  /// tests. Bins about as large as a typical footprint: few duplicates, few candidates a ray.
  void Build(
    int width, int height, const std::vector<PixelBox>& boxes, std::vector<std::int64_t> unbounded);
  void Clear();
  /// The bin of pixel (i, j).
  std::size_t BinOf(int i, int j) const
  {
    return static_cast<std::size_t>(j / this->BinSize) * this->BinsX + i / this->BinSize;
  }
  /// test(f) for every face f of pixel (i, j)'s bin whose box holds the pixel, then for every
  /// unbounded face.
  template <class Test>
  void ForPixel(int i, int j, Test&& test) const
  {
    const std::size_t bin = this->BinOf(i, j);
    for (std::int64_t k = this->BinStart[bin]; k < this->BinStart[bin + 1]; ++k)
    {
      const std::int64_t f = this->BinFaces[static_cast<std::size_t>(k)];
      const PixelBox& box = this->Boxes[static_cast<std::size_t>(f)];
      if (i >= box.X0 && i <= box.X1 && j >= box.Y0 && j <= box.Y1)
      {
        test(f);
      }
    }
    for (std::int64_t f : this->EveryBinFaces)
    {
      test(f);
    }
  }
  std::size_t GetMemoryBytes() const
  {
    return (this->BinStart.capacity() + this->BinFaces.capacity() +
             this->EveryBinFaces.capacity()) *
      sizeof(std::int64_t) +
      this->Boxes.capacity() * sizeof(PixelBox);
  }

private:
  int BinSize = 8;
  int BinsX = 0;
  int BinsY = 0;
  std::vector<std::int64_t> BinStart; ///< CSR over bins into BinFaces
  std::vector<std::int64_t> BinFaces;
  std::vector<PixelBox> Boxes; ///< per face, as Build was given them
  std::vector<std::int64_t> EveryBinFaces;
};
}

#endif
