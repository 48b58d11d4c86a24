// Must not compile: a rendering kernel sees no tetrahedralization kernel (test build.Layering*).
#include "uvrFaceAdjacency.h"
#include "uvrCellSplit.h"
