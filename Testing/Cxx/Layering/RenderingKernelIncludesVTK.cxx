// Must not compile: a rendering kernel sees no VTK header (test build.Layering*).
#include "uvrFaceAdjacency.h"
#include "vtkObject.h"
