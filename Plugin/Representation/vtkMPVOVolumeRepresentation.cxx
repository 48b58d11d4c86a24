#include "vtkMPVOVolumeRepresentation.h"

#include "vtkAbstractVolumeMapper.h"
#include "vtkAlgorithm.h"
#include "vtkAlgorithmOutput.h"
#include "vtkDataSet.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkMPVOProjectedTetrahedraMapper.h"
#include "vtkMPVOVisibilitySort.h"
#include "vtkMath.h"
#include "vtkObjectFactory.h"
#include "vtkPVLODVolume.h"
#include "vtkPVRenderView.h"
#include "vtkPassThrough.h"
#include "vtkProjectedTetrahedraMapper.h"
#include "vtkUnstructuredGrid.h"
#include "vtkVolumeRepresentationPreprocessor.h"

vtkStandardNewMacro(vtkMPVOVolumeRepresentation);

//------------------------------------------------------------------------------
vtkMPVOVolumeRepresentation::vtkMPVOVolumeRepresentation()
{
  this->SortedPTMapper->SetVisibilitySort(this->Sort);
  this->AddVolumeMapper(GetMPVOMapperName(), this->MPVOMapper);
  this->AddVolumeMapper(GetSortedPTMapperName(), this->SortedPTMapper);
  this->SetActiveVolumeMapper(GetMPVOMapperName());
}

//------------------------------------------------------------------------------
vtkMPVOVolumeRepresentation::~vtkMPVOVolumeRepresentation() = default;

//------------------------------------------------------------------------------
bool vtkMPVOVolumeRepresentation::PassCellsThrough()
{
  return this->GetActiveVolumeMapper() == this->MPVOMapper.GetPointer() &&
    !this->UseSeparateOpacityArray;
}

//------------------------------------------------------------------------------
int vtkMPVOVolumeRepresentation::RequestData(
  vtkInformation* request, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  this->PassesCellsThrough = false;
  if (!this->PassCellsThrough() || inputVector[0]->GetNumberOfInformationObjects() != 1 ||
    !vtkUnstructuredGrid::SafeDownCast(vtkDataObject::GetData(inputVector[0], 0)))
  {
    return this->Superclass::RequestData(request, inputVector, outputVector);
  }
  // The superclass's RequestData without its vtkDataSetTriangleFilter: the preprocessor's output,
  // which the superclass hands to the view as the piece to redistribute and render, holds the
  // cells as they are, and the mapper splits them. The preprocessor itself does not run.
  vtkMath::UninitializeBounds(this->DataBounds);
  this->Cells->SetInputConnection(this->GetInternalOutputPort());
  this->Cells->Update();
  auto* piece = vtkUnstructuredGrid::SafeDownCast(this->Preprocessor->GetOutputDataObject(0));
  auto* cells = vtkUnstructuredGrid::SafeDownCast(this->Cells->GetOutputDataObject(0));
  if (!piece || !cells)
  {
    return this->Superclass::RequestData(request, inputVector, outputVector);
  }
  piece->ShallowCopy(cells);
  piece->GetBounds(this->DataBounds);
  this->PassesCellsThrough = true;
  return this->vtkVolumeRepresentation::RequestData(request, inputVector, outputVector);
}

//------------------------------------------------------------------------------
int vtkMPVOVolumeRepresentation::ProcessViewRequest(
  vtkInformationRequestKey* request_type, vtkInformation* inInfo, vtkInformation* outInfo)
{
  if (!this->Superclass::ProcessViewRequest(request_type, inInfo, outInfo))
  {
    return 0;
  }
  if (request_type == vtkPVView::REQUEST_RENDER())
  {
    this->InteractiveWithMapper = false;
    vtkAlgorithmOutput* port = vtkPVRenderView::GetPieceProducer(inInfo, this);
    auto* piece = port
      ? vtkDataSet::SafeDownCast(port->GetProducer()->GetOutputDataObject(port->GetIndex()))
      : nullptr;
    if (inInfo->Has(vtkPVRenderView::USE_LOD()) &&
      this->GetActiveVolumeMapper() == this->MPVOMapper.GetPointer() && piece &&
      piece->GetNumberOfCells() > 0)
    {
      this->Actor->SetEnableLOD(0);
      this->InteractiveWithMapper = true;
    }
  }
  return 1;
}

//------------------------------------------------------------------------------
void vtkMPVOVolumeRepresentation::SetSortMode(int mode)
{
  this->MPVOMapper->SetSortMode(mode);
  this->Sort->SetSortMode(mode);
}

//------------------------------------------------------------------------------
int vtkMPVOVolumeRepresentation::GetSortMode()
{
  return this->MPVOMapper->GetSortMode();
}

//------------------------------------------------------------------------------
void vtkMPVOVolumeRepresentation::SetIntegrationMode(int mode)
{
  this->MPVOMapper->SetIntegrationMode(mode);
}

//------------------------------------------------------------------------------
int vtkMPVOVolumeRepresentation::GetIntegrationMode()
{
  return this->MPVOMapper->GetIntegrationMode();
}

//------------------------------------------------------------------------------
void vtkMPVOVolumeRepresentation::SetBlendMode(int mode)
{
  this->MPVOMapper->SetBlendMode(mode);
}

//------------------------------------------------------------------------------
int vtkMPVOVolumeRepresentation::GetBlendMode()
{
  return this->MPVOMapper->GetBlendMode();
}

//------------------------------------------------------------------------------
void vtkMPVOVolumeRepresentation::SetAverageIPScalarRange(double lo, double hi)
{
  this->MPVOMapper->SetAverageIPScalarRange(lo, hi);
}

//------------------------------------------------------------------------------
void vtkMPVOVolumeRepresentation::SetBackend(int backend)
{
  this->MPVOMapper->SetBackend(backend);
}

//------------------------------------------------------------------------------
int vtkMPVOVolumeRepresentation::GetBackend()
{
  return this->MPVOMapper->GetBackend();
}

//------------------------------------------------------------------------------
void vtkMPVOVolumeRepresentation::SetSplitCells(int split)
{
  this->MPVOMapper->SetSplitCells(split != 0);
}

//------------------------------------------------------------------------------
int vtkMPVOVolumeRepresentation::GetSplitCells()
{
  return this->MPVOMapper->GetSplitCells() ? 1 : 0;
}

//------------------------------------------------------------------------------
void vtkMPVOVolumeRepresentation::SetProjectionMethod(int method)
{
  this->MPVOMapper->SetProjectionMethod(method);
}

//------------------------------------------------------------------------------
int vtkMPVOVolumeRepresentation::GetProjectionMethod()
{
  return this->MPVOMapper->GetProjectionMethod();
}

//------------------------------------------------------------------------------
vtkIdType vtkMPVOVolumeRepresentation::GetNumberOfCycleBreaks()
{
  return this->GetActiveVolumeMapper() == this->SortedPTMapper.GetPointer()
    ? this->Sort->GetNumberOfCycleBreaks()
    : this->MPVOMapper->GetNumberOfCycleBreaks();
}

//------------------------------------------------------------------------------
vtkIdType vtkMPVOVolumeRepresentation::GetNumberOfTetsDrawn()
{
  return this->MPVOMapper->GetNumberOfTetsDrawn();
}

//------------------------------------------------------------------------------
vtkMPVOProjectedTetrahedraMapper* vtkMPVOVolumeRepresentation::GetMPVOMapper()
{
  return this->MPVOMapper;
}

//------------------------------------------------------------------------------
vtkProjectedTetrahedraMapper* vtkMPVOVolumeRepresentation::GetSortedPTMapper()
{
  return this->SortedPTMapper;
}

//------------------------------------------------------------------------------
void vtkMPVOVolumeRepresentation::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  vtkAbstractVolumeMapper* active = this->GetActiveVolumeMapper();
  os << indent << "ActiveVolumeMapper: " << (active ? active->GetClassName() : "(none)") << "\n";
  os << indent << "SortMode: " << this->GetSortMode() << "\n";
  os << indent << "IntegrationMode: " << this->GetIntegrationMode() << "\n";
  os << indent << "BlendMode: " << this->GetBlendMode() << "\n";
  os << indent << "Backend: " << this->GetBackend() << "\n";
  os << indent << "ProjectionMethod: " << this->GetProjectionMethod() << "\n";
  os << indent << "PassesCellsThrough: " << this->PassesCellsThrough << "\n";
  os << indent << "MPVOMapper:\n";
  this->MPVOMapper->PrintSelf(os, indent.GetNextIndent());
  os << indent << "Sort (of the VTK PT mapper):\n";
  this->Sort->PrintSelf(os, indent.GetNextIndent());
}
