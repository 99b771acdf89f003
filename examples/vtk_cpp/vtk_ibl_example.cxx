// vtkIBLPass from C++: a sphere on a ground plane lit by a light probe, with VTK's trackball.
//
//   vtk_ibl_example [PROBE] [--offscreen OUT.png]
//
// PROBE: any probe file libibl reads (none: its built-in sky). --offscreen renders one frame into
// a PNG and exits. Built with the VTK pass (plugins/vtk/CMakeLists.txt); a project of your own
// links IBL::IBLRendering the same way.
#include <cstring>
#include <iostream>
#include <string>

#include <vtkActor.h>
#include <vtkCamera.h>
#include <vtkInteractorStyleTrackballCamera.h>
#include <vtkNew.h>
#include <vtkPNGWriter.h>
#include <vtkPlaneSource.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderWindow.h>
#include <vtkRenderWindowInteractor.h>
#include <vtkRenderer.h>
#include <vtkSphereSource.h>
#include <vtkWindowToImageFilter.h>

#include "vtkIBLPass.h"

int main(int argc, char* argv[])
{
  std::string probe, offscreen;
  for (int i = 1; i < argc; ++i)
  {
    if (std::strcmp(argv[i], "--offscreen") == 0 && i + 1 < argc)
    {
      offscreen = argv[++i];
    }
    else if (argv[i][0] != '-')
    {
      probe = argv[i];
    }
    else
    {
      std::cerr << "usage: " << argv[0] << " [PROBE] [--offscreen OUT.png]\n";
      return 2;
    }
  }

  vtkNew<vtkSphereSource> sphere;
  sphere->SetCenter(0, 1, 0);
  sphere->SetThetaResolution(96);
  sphere->SetPhiResolution(48);
  vtkNew<vtkPlaneSource> ground; // normal +Y
  ground->SetOrigin(-4, 0, -4);
  ground->SetPoint1(-4, 0, 4);
  ground->SetPoint2(4, 0, -4);

  vtkNew<vtkRenderer> renderer;
  for (vtkPolyDataAlgorithm* source : { static_cast<vtkPolyDataAlgorithm*>(sphere),
         static_cast<vtkPolyDataAlgorithm*>(ground) })
  {
    vtkNew<vtkPolyDataMapper> mapper;
    mapper->SetInputConnection(source->GetOutputPort());
    vtkNew<vtkActor> actor;
    actor->SetMapper(mapper);
    actor->GetProperty()->SetColor(source == sphere.Get() ? 0.8 : 0.6, 0.6, source == sphere.Get() ? 0.3 : 0.6);
    renderer->AddActor(actor);
  }

  // As a vtkShadowMapPass would be: the renderer takes the pass.
  vtkNew<vtkIBLPass> ibl;
  if (!probe.empty())
  {
    ibl->SetProbeFileName(probe.c_str());
  }
  renderer->SetPass(ibl);

  vtkNew<vtkRenderWindow> window;
  window->SetSize(960, 540);
  window->AddRenderer(renderer);
  vtkCamera* camera = renderer->GetActiveCamera();
  camera->SetPosition(5, 4, 7);
  camera->SetFocalPoint(0, 0.8, 0);
  renderer->ResetCameraClippingRange();

  if (!offscreen.empty())
  {
    window->SetOffScreenRendering(1);
    window->Render();
    vtkNew<vtkWindowToImageFilter> grab;
    grab->SetInput(window);
    vtkNew<vtkPNGWriter> writer;
    writer->SetFileName(offscreen.c_str());
    writer->SetInputConnection(grab->GetOutputPort());
    writer->Write();
    std::cout << "wrote " << offscreen << ": " << ibl->GetNumberOfLitActors() << " actors lit, "
              << ibl->GetGLDescription() << "\n";
    return ibl->GetNumberOfLitActors() == 2 ? 0 : 1;
  }
  vtkNew<vtkRenderWindowInteractor> interactor;
  interactor->SetRenderWindow(window);
  vtkNew<vtkInteractorStyleTrackballCamera> style;
  interactor->SetInteractorStyle(style);
  window->Render();
  interactor->Start();
  return 0;
}
