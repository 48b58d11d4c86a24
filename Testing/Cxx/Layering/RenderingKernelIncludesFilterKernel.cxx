// Must not compile: a rendering kernel sees no tetrahedralization kernel (test build.Layering*).
#include "uvrCellSplit.h"
#include "uvrFaceAdjacency.h"
