#include "uvrSMPScope.h"

#include <cstdlib>
#include <cstring>

namespace uvr
{
std::string ChooseSMPBackend()
{
  const char* chosen = std::getenv("VTK_SMP_BACKEND_IN_USE");
  if ((chosen && *chosen) || vtkSMPTools::IsParallelScope())
  {
    return std::string();
  }
  const char* current = vtkSMPTools::GetBackend();
  return current && std::strcmp(current, "Sequential") == 0 ? std::string("STDThread")
                                                            : std::string();
}
}
