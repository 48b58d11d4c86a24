#include "uvrScreenBins.h"

#include <algorithm>

namespace uvr
{
void ScreenBins::Clear()
{
  this->BinsX = this->BinsY = 0;
  this->BinStart.clear();
  this->BinFaces.clear();
  this->EveryBinFaces.clear();
  this->Boxes.clear();
}

void ScreenBins::Build(
  int width, int height, const std::vector<PixelBox>& boxes, std::vector<std::int64_t> unbounded)
{
  this->EveryBinFaces = std::move(unbounded);
  this->Boxes = boxes;
  double sideSum = 0.0;
  std::int64_t sideCount = 0;
  for (const PixelBox& box : boxes)
  {
    if (box.X0 <= box.X1)
    {
      sideSum += 0.5 * (box.X1 - box.X0 + box.Y1 - box.Y0 + 2);
      ++sideCount;
    }
  }
  const double meanSide = sideCount ? sideSum / sideCount : 1.0;
  this->BinSize = std::max(1, std::min(16, static_cast<int>(meanSide)));
  this->BinsX = (width + this->BinSize - 1) / this->BinSize;
  this->BinsY = (height + this->BinSize - 1) / this->BinSize;
  const std::size_t nBins = static_cast<std::size_t>(this->BinsX) * this->BinsY;
  this->BinStart.assign(nBins + 1, 0);
  // Two passes: the counts, then each face into its bins at the running offsets.
  for (int pass = 0; pass < 2; ++pass)
  {
    std::vector<std::int64_t> cursor;
    if (pass == 1)
    {
      for (std::size_t b = 0; b < nBins; ++b)
      {
        this->BinStart[b + 1] += this->BinStart[b];
      }
      this->BinFaces.resize(static_cast<std::size_t>(this->BinStart[nBins]));
      cursor.assign(this->BinStart.begin(), this->BinStart.end() - 1);
    }
    for (std::size_t f = 0; f < boxes.size(); ++f)
    {
      const PixelBox& box = boxes[f];
      if (box.X0 > box.X1)
      {
        continue;
      }
      for (int by = box.Y0 / this->BinSize; by <= box.Y1 / this->BinSize; ++by)
      {
        for (int bx = box.X0 / this->BinSize; bx <= box.X1 / this->BinSize; ++bx)
        {
          const std::size_t bin = static_cast<std::size_t>(by) * this->BinsX + bx;
          if (pass == 0)
          {
            ++this->BinStart[bin + 1];
          }
          else
          {
            this->BinFaces[static_cast<std::size_t>(cursor[bin]++)] = static_cast<std::int64_t>(f);
          }
        }
      }
    }
  }
}
}
