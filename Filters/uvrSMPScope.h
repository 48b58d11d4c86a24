// uvrSMPScope: UVR's parallel kernels on every core by default, in any host.
//
// Debian's VTK starts vtkSMPTools on its Sequential backend, and so do pvbatch, pvpython, the
// ParaView GUI and /usr/bin/python3: UVR's kernels would run on one core unless the user exported
// VTK_SMP_BACKEND_IN_USE. UVR's entry points (a render, a sort, a split) therefore run their work
// inside vtkSMPTools::LocalScope with the STDThread backend when, and only when, the host is on
// Sequential and the user chose no backend (VTK_SMP_BACKEND_IN_USE unset). The host's own
// configuration is restored when the call returns, so the rest of the application keeps its
// threading. An explicit choice wins: any backend other than Sequential is used as it is,
// VTK_SMP_BACKEND_IN_USE=Sequential keeps UVR on one thread, VTK_SMP_MAX_THREADS caps the count.
#ifndef uvrSMPScope_h
#define uvrSMPScope_h

#include "uvrFiltersModule.h"
#include "vtkSMPTools.h"

#include <string>

namespace uvr
{
/// The backend UVR's work runs on in this host now: "" to keep the host's (the user chose one, a
/// non-Sequential backend is in use, or we are inside a parallel region already), else "STDThread".
UVRFILTERS_EXPORT std::string ChooseSMPBackend();

/// Runs work() on the backend ChooseSMPBackend() names, the host's configuration restored after
/// (also when work throws). Returns the number of threads vtkSMPTools reported inside.
template <typename Work>
int RunOnAllCores(Work&& work)
{
  int threads = 1;
  const std::string backend = ChooseSMPBackend();
  auto run = [&]()
  {
    threads = vtkSMPTools::GetEstimatedNumberOfThreads();
    work();
  };
  if (backend.empty())
  {
    run();
  }
  else
  {
    vtkSMPTools::LocalScope(vtkSMPTools::Config{ 0, backend, false }, run);
  }
  return threads;
}
}

#endif
