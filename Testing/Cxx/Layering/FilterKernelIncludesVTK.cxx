// Must not compile: a tetrahedralization kernel sees no VTK header (test build.Layering*).
#include "uvrCellSplit.h"
#include "vtkObject.h"
