#include "vtkIBLPass.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <memory>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "vtkActor.h"
#include "vtkCamera.h"
#include "vtkCameraPass.h"
#include "vtkDataArray.h"
#include "vtkHardwareSelector.h"
#include "vtkImageData.h"
#include "vtkLightsPass.h"
#include "vtkMapper.h"
#include "vtkMath.h"
#include "vtkMatrix4x4.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkOpaquePass.h"
#include "vtkOpenGLFramebufferObject.h"
#include "vtkOpenGLRenderWindow.h"
#include "vtkOverlayPass.h"
#include "vtkPointData.h"
#include "vtkPolyData.h"
#include "vtkProperty.h"
#include "vtkPropCollection.h"
#include "vtkRenderState.h"
#include "vtkRenderer.h"
#include "vtkTexture.h"
#include "vtkTranslucentPass.h"
#include "vtkUnsignedCharArray.h"
#include "vtkVolumetricPass.h"
#include "vtkWeakPointer.h"
#include "vtk_glew.h"

#include <ibl/color.hpp>
#include <ibl/error.hpp>
#include <ibl/gpu_tone_mapper.hpp>
#include <ibl/log.hpp>
#include <ibl/render_job.hpp>
#include <ibl/renderer.hpp>

#include "vtk_actor_mesh.hpp"

namespace
{

/// The steps inside vtkCameraPass (which sets the viewport and clears): a pass that calls back.
class vtkIBLPassSteps : public vtkRenderPass
{
public:
  static vtkIBLPassSteps* New();
  vtkTypeMacro(vtkIBLPassSteps, vtkRenderPass);
  std::function<int(const vtkRenderState*)> Steps;
  void Render(const vtkRenderState* s) override { this->NumberOfRenderedProps = this->Steps(s); }
};
vtkStandardNewMacro(vtkIBLPassSteps);

/// libibl's warnings as VTK warnings of the pass while it calls into libibl.
class WarningsToVtk
{
public:
  explicit WarningsToVtk(vtkObject* pass)
    : Previous(ibl::set_warning_handler(
        [pass](const std::string& message) { vtkWarningWithObjectMacro(pass, << message); }))
  {
  }
  ~WarningsToVtk() { ibl::set_warning_handler(this->Previous); }
  WarningsToVtk(const WarningsToVtk&) = delete;
  WarningsToVtk& operator=(const WarningsToVtk&) = delete;

private:
  ibl::WarningHandler Previous;
};

/// What a converted actor's mesh was made from: when none of it changed, the scene stands.
struct ActorStamp
{
  vtkActor* Actor;
  vtkMTimeType ActorTime, PropertyTime, MapperTime, InputTime, TextureTime;
  bool operator==(const ActorStamp&) const = default;
};

/// An 8- or 16-bit VTK texture holds display colours: decode them to libibl's linear colour.
ibl::Texture texture_of(vtkTexture* texture)
{
  texture->Update();
  vtkImageData* image = texture->GetInput();
  ibl::Texture result;
  if (!image)
  {
    return result;
  }
  vtkDataArray* scalars = image->GetPointData()->GetScalars();
  int dims[3];
  image->GetDimensions(dims);
  if (!scalars || dims[0] < 1 || dims[1] < 1)
  {
    return result;
  }
  const int components = scalars->GetNumberOfComponents();
  const int type = scalars->GetDataType();
  const bool encoded = type == VTK_UNSIGNED_CHAR || type == VTK_UNSIGNED_SHORT;
  const double scale = type == VTK_UNSIGNED_CHAR ? 1.0 / 255.0 : type == VTK_UNSIGNED_SHORT ? 1.0 / 65535.0 : 1.0;
  result.kind = ibl::TextureKind::Color;
  result.image = ibl::Image(dims[0], dims[1], 3);
  for (int y = 0; y < dims[1]; ++y)
  {
    for (int x = 0; x < dims[0]; ++x)
    {
      // VTK's row 0 is the bottom one; libibl's the top.
      const vtkIdType i = vtkIdType(y) * dims[0] + x;
      float* out = result.image.pixel(x, dims[1] - 1 - y);
      for (int c = 0; c < 3; ++c)
      {
        const double v = scalars->GetComponent(i, components >= 3 ? c : 0) * scale;
        out[c] = float(encoded ? ibl::srgb_to_linear(v) : v);
      }
    }
  }
  return result;
}

/// A lat-long probe from VTK's image data (VTK's row order, 3 or 4 components).
ibl::Image radiance_of(vtkImageData* image)
{
  vtkDataArray* scalars = image->GetPointData()->GetScalars();
  int dims[3];
  image->GetDimensions(dims);
  if (!scalars || scalars->GetNumberOfComponents() < 3 || dims[2] != 1 || dims[0] < 2 || dims[1] < 1)
  {
    throw ibl::Error("vtkIBLPass: the probe image must be a 2D lat-long image with 3 or 4 components");
  }
  ibl::Image radiance(dims[0], dims[1], 3);
  for (int y = 0; y < dims[1]; ++y)
  {
    for (int x = 0; x < dims[0]; ++x)
    {
      float* out = radiance.pixel(x, dims[1] - 1 - y);
      for (int c = 0; c < 3; ++c)
      {
        out[c] = float(scalars->GetComponent(vtkIdType(y) * dims[0] + x, c));
      }
    }
  }
  return radiance;
}

} // namespace

class vtkIBLPass::vtkInternals
{
public:
  vtkNew<vtkCameraPass> CameraPass;
  vtkNew<vtkIBLPassSteps> Steps;
  vtkNew<vtkLightsPass> LightsPass;
  vtkNew<vtkOpaquePass> OpaquePass;
  vtkNew<vtkTranslucentPass> TranslucentPass;
  vtkNew<vtkVolumetricPass> VolumetricPass;
  vtkNew<vtkOverlayPass> OverlayPass;

  // libibl's GL objects, in Window's context.
  std::unique_ptr<ibl::Renderer> Renderer;
  std::unique_ptr<ibl::GpuToneMapper> ToneMapper;
  vtkWeakPointer<vtkRenderWindow> Window;
  std::string GLDescription;

  // The probe and its lights, and what they were made from (a failed key is not retried).
  std::string LightsKey, FailedLightsKey;
  std::optional<ibl::Probe> Probe;
  ibl::LightSet Lights;
  bool RigPlaced = false, ProbeUploaded = false;

  // The last frame and what it was rendered from, for a redraw of an unchanged view.
  std::string FrameKey;
  ibl::GpuFrame LastFrame;
  bool Changed = true;  // the scene, lights or probe went up since the last frame

  // The scene, what it was made from and the actors it holds.
  std::vector<ActorStamp> Stamps;
  std::optional<ibl::Bounds> Bounds;
  bool EmptyReported = false;
  std::set<std::string> Warned;

  /// VTK's own passes for what libibl does not draw, in the order they draw.
  std::array<vtkRenderPass*, 5> VtkPasses()
  {
    return { this->LightsPass, this->OpaquePass, this->TranslucentPass, this->VolumetricPass, this->OverlayPass };
  }

  void WarnOnce(vtkIBLPass* self, const std::string& message)
  {
    if (this->Warned.insert(message).second)
    {
      vtkWarningWithObjectMacro(self, << message);
    }
  }

  int RenderSteps(vtkIBLPass* self, const vtkRenderState* s);
  /// Converts the actors when one changed; the actors lit by libibl, none when nothing to light.
  std::vector<vtkActor*> UpdateScene(vtkIBLPass* self, vtkRenderer* renderer);
  /// Finds the probe's lights when it or the light settings changed; false while they fail.
  bool UpdateLights(vtkIBLPass* self, const ibl::RenderJob& job);
  void Draw(vtkIBLPass* self, const vtkRenderState* s, const ibl::RenderJob& job);
  void UseWindow(vtkRenderWindow* window);
  /// Frees libibl's GL objects in their window's context (or lets them go with a window that
  /// is gone) and forgets what they held, so that the next frame uploads it again.
  void ReleaseGL();
};

vtkStandardNewMacro(vtkIBLPass);

vtkIBLPass::vtkIBLPass()
  : Internals(new vtkInternals)
{
  // One set of defaults for every front end: the render job's.
  const ibl::RenderJob defaults;
  this->LightMethod = int(defaults.lights.method);
  this->NumberOfLights = defaults.lights.count;
  this->NumberOfShadowedLights = defaults.render.shadowed_lights;
  this->ShadowMapSize = defaults.render.shadow_map_size;
  this->MultiSamples = defaults.render.msaa_samples;
  this->Reflections = defaults.render.reflections;
  this->ToneOperator = int(defaults.tone.op);
  this->Exposure = defaults.tone.exposure;
  this->AutoExposure = defaults.tone.auto_exposure;
  this->ProbeRotation = defaults.probe_options.rotation_degrees;
  this->ProbeIntensity = defaults.probe_options.intensity;
  this->Internals->Steps->Steps = [this](const vtkRenderState* s) { return this->Internals->RenderSteps(this, s); };
  this->Internals->CameraPass->SetDelegatePass(this->Internals->Steps);
}

vtkIBLPass::~vtkIBLPass()
{
  this->Internals->ReleaseGL();
  this->SetProbeFileName(nullptr);
  this->SetProbeImage(nullptr);
  delete this->Internals;
}

vtkCxxSetObjectMacro(vtkIBLPass, ProbeImage, vtkImageData);

int vtkIBLPass::GetShadowMapUpdates()
{
  return this->Internals->Renderer ? this->Internals->Renderer->report().shadow_map_updates : 0;
}

const char* vtkIBLPass::GetGLDescription()
{
  return this->Internals->GLDescription.c_str();
}

void vtkIBLPass::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "ProbeFileName: " << (this->ProbeFileName ? this->ProbeFileName : "(none: the built-in sky)")
     << "\n";
  os << indent << "ProbeImage: " << static_cast<void*>(this->ProbeImage) << "\n";
  os << indent << "ProbeRotation: " << this->ProbeRotation << "\n";
  os << indent << "ProbeIntensity: " << this->ProbeIntensity << "\n";
  os << indent << "LightMethod: " << ibl::method_name(ibl::LightMethod(this->LightMethod)) << "\n";
  os << indent << "NumberOfLights: " << this->NumberOfLights << "\n";
  os << indent << "NumberOfShadowedLights: " << this->NumberOfShadowedLights << "\n";
  os << indent << "ShadowMapSize: " << this->ShadowMapSize << "\n";
  os << indent << "MultiSamples: " << this->MultiSamples << "\n";
  os << indent << "InteractiveResolution: " << this->InteractiveResolution << "\n";
  os << indent << "Background: " << this->Background << "\n";
  os << indent << "Reflections: " << this->Reflections << "\n";
  os << indent << "ToneOperator: " << ibl::tone_operator_name(ibl::ToneOperator(this->ToneOperator)) << "\n";
  os << indent << "Exposure: " << this->Exposure << "\n";
  os << indent << "AutoExposure: " << this->AutoExposure << "\n";
  os << indent << "SceneConversions: " << this->SceneConversions << "\n";
  os << indent << "NumberOfLitActors: " << this->NumberOfLitActors << "\n";
  os << indent << "GLDescription: " << this->Internals->GLDescription << "\n";
}

void vtkIBLPass::Render(const vtkRenderState* s)
{
  this->Internals->CameraPass->Render(s);
  this->NumberOfRenderedProps = this->Internals->CameraPass->GetNumberOfRenderedProps();
}

void vtkIBLPass::ReleaseGraphicsResources(vtkWindow* w)
{
  for (vtkRenderPass* pass : this->Internals->VtkPasses())
  {
    pass->ReleaseGraphicsResources(w);
  }
  this->Internals->ReleaseGL();
}

int vtkIBLPass::vtkInternals::RenderSteps(vtkIBLPass* self, const vtkRenderState* s)
{
  vtkRenderer* renderer = s->GetRenderer();
  // Picking renders ids, not light: the selector draws every prop itself.
  if (vtkHardwareSelector* selector = renderer->GetSelector())
  {
    return selector->Render(renderer, s->GetPropArray(), s->GetPropArrayCount());
  }
  self->NumberOfLitActors = 0;
  std::vector<vtkActor*> lit;
  try
  {
    WarningsToVtk route(self);
    ibl::RenderJob job;
    if (self->ProbeFileName && *self->ProbeFileName)
    {
      job.probe = self->ProbeFileName;
    }
    job.probe_options.rotation_degrees = self->ProbeRotation;
    job.probe_options.intensity = self->ProbeIntensity;
    job.lights.method = ibl::LightMethod(self->LightMethod);
    job.lights.count = self->NumberOfLights;
    job.render.shadowed_lights = self->NumberOfShadowedLights;
    job.render.shadow_map_size = self->ShadowMapSize;
    job.render.msaa_samples = self->MultiSamples;
    job.render.reflections = self->Reflections;
    job.render.background = self->Background == -1 ? job.probe.empty() && !self->ProbeImage : self->Background == 1;
    job.tone.op = ibl::ToneOperator(self->ToneOperator);
    job.tone.exposure = self->Exposure;
    job.tone.auto_exposure = self->AutoExposure;
    ibl::validate(job.lights);
    ibl::validate(job.tone);

    this->UseWindow(renderer->GetRenderWindow());
    lit = this->UpdateScene(self, renderer);
    if (!lit.empty() && this->UpdateLights(self, job))
    {
      this->Draw(self, s, job);
      self->NumberOfLitActors = int(lit.size());
    }
    else
    {
      lit.clear();
    }
  }
  catch (const ibl::Error& e)
  {
    vtkErrorWithObjectMacro(self, << e.what());
    lit.clear();
    self->NumberOfLitActors = 0;
  }

  // VTK draws the rest with its own lights, behind the lit surfaces' depth.
  std::vector<vtkProp*> rest;
  const std::set<vtkProp*> drawn(lit.begin(), lit.end());
  for (int i = 0; i < s->GetPropArrayCount(); ++i)
  {
    if (!drawn.count(s->GetPropArray()[i]))
    {
      rest.push_back(s->GetPropArray()[i]);
    }
  }
  vtkRenderState others(renderer);
  others.SetPropArrayAndCount(rest.data(), int(rest.size()));
  others.SetFrameBuffer(s->GetFrameBuffer());
  others.SetRequiredKeys(s->GetRequiredKeys());
  int rendered = self->NumberOfLitActors;
  for (vtkRenderPass* pass : this->VtkPasses())
  {
    pass->Render(&others);
    rendered += pass->GetNumberOfRenderedProps();
  }
  return rendered;
}

void vtkIBLPass::vtkInternals::UseWindow(vtkRenderWindow* window)
{
  if (this->Renderer && this->Window != window)
  {
    // Moved to another window: the old one's GL objects go with their context.
    this->ReleaseGL();
    window->MakeCurrent();
  }
  if (!this->Renderer)
  {
    this->Renderer = std::make_unique<ibl::Renderer>();
    this->ToneMapper = std::make_unique<ibl::GpuToneMapper>();
    this->Window = window;
    this->GLDescription = std::string(reinterpret_cast<const char*>(glGetString(GL_RENDERER))) + ", " +
      reinterpret_cast<const char*>(glGetString(GL_VERSION));
  }
}

void vtkIBLPass::vtkInternals::ReleaseGL()
{
  if (vtkRenderWindow* window = this->Window)
  {
    window->MakeCurrent(); // the objects are deleted in the context they live in
    this->Renderer.reset();
    this->ToneMapper.reset();
  }
  else
  {
    // The window and its context are gone, and the GL objects with them.
    (void)this->Renderer.release();
    (void)this->ToneMapper.release();
  }
  this->Window = nullptr;
  // A new renderer starts empty: the scene, the rig and the probe go up again.
  this->Stamps.clear();
  this->RigPlaced = false;
  this->ProbeUploaded = false;
  this->LastFrame = {};
}

std::vector<vtkActor*> vtkIBLPass::vtkInternals::UpdateScene(vtkIBLPass* self, vtkRenderer* renderer)
{
  std::vector<vtkActor*> actors;
  std::vector<ActorStamp> stamps;
  std::vector<vtkPolyData*> surfaces;
  vtkPropCollection* props = renderer->GetViewProps();
  vtkCollectionSimpleIterator it;
  props->InitTraversal(it);
  while (vtkProp* prop = props->GetNextProp(it))
  {
    vtkActor* actor = vtkActor::SafeDownCast(prop);
    if (!actor || !actor->GetVisibility() || !actor->GetMapper())
    {
      continue;
    }
    if (actor->GetProperty()->GetRepresentation() != VTK_SURFACE)
    {
      this->WarnOnce(self, std::string("a ") + actor->GetClassName() +
          " drawn as wireframe or points is left to VTK's own lighting");
      continue;
    }
    vtkMapper* mapper = actor->GetMapper();
    mapper->Update();
    vtkPolyData* surface = vtkPolyData::SafeDownCast(mapper->GetInputDataObject(0, 0));
    if (!surface)
    {
      this->WarnOnce(self, std::string("an actor whose ") + mapper->GetClassName() +
          " has no vtkPolyData input (composite or other data) is left to VTK's own lighting");
      continue;
    }
    if (surface->GetNumberOfPolys() + surface->GetNumberOfStrips() == 0)
    {
      continue; // lines and points only (outlines, glyphs of points): VTK's
    }
    vtkTexture* texture = actor->GetTexture();
    stamps.push_back({ actor, actor->GetMTime(), actor->GetProperty()->GetMTime(), mapper->GetMTime(),
      surface->GetMTime(), texture ? texture->GetMTime() : 0 });
    actors.push_back(actor);
    surfaces.push_back(surface);
  }
  if (actors.empty())
  {
    if (!this->EmptyReported)
    {
      vtkErrorWithObjectMacro(self, << "no visible actor with faces to light; VTK draws the frame alone");
      this->EmptyReported = true;
    }
    this->Stamps.clear();
    return actors;
  }
  this->EmptyReported = false;
  if (stamps == this->Stamps)
  {
    return actors;
  }

  ibl::Scene scene;
  const double crease = ibl::SceneLoadOptions{}.crease_angle_degrees;
  for (std::size_t i = 0; i < actors.size(); ++i)
  {
    vtkActor* actor = actors[i];
    const std::string name = std::string(actor->GetClassName()) + " " + std::to_string(i + 1);
    vtkNew<vtkMatrix4x4> matrix;
    actor->GetMatrix(matrix);
    // Colours the mapper maps from scalars, one a point: the mesh's vertex colours.
    vtkUnsignedCharArray* colours = nullptr;
    if (actor->GetMapper()->GetScalarVisibility())
    {
      colours = actor->GetMapper()->MapScalars(surfaces[i], actor->GetProperty()->GetOpacity());
      if (!colours && actor->GetMapper()->GetInterpolateScalarsBeforeMapping())
      {
        this->WarnOnce(self, name + ": colours interpolated through a texture map (InterpolateScalarsBeforeMapping) "
          "are not carried; it is shaded in its vtkProperty's colour");
      }
      if (colours && colours->GetNumberOfTuples() != surfaces[i]->GetNumberOfPoints())
      {
        this->WarnOnce(self, name + ": colours by cell are not carried (libibl's colours are a vertex's); it is "
          "shaded in its vtkProperty's colour");
        colours = nullptr;
      }
    }
    ibl::detail::DroppedCells dropped;
    ibl::Mesh mesh =
      ibl::detail::mesh_of_polydata(surfaces[i], ibl::detail::to_glm(matrix), crease, &dropped, colours);
    if (dropped.lines_and_vertices > 0)
    {
      this->WarnOnce(self, name + ": " + std::to_string(dropped.lines_and_vertices) +
          " lines and vertices among its faces are not drawn");
    }
    ibl::Material material = ibl::detail::material_of(actor->GetProperty(), name);
    if (vtkTexture* texture = actor->GetTexture(); texture && !mesh.uvs.empty())
    {
      ibl::Texture t = texture_of(texture);
      if (!t.image.empty())
      {
        material.diffuse_texture = int(scene.textures.size());
        scene.textures.push_back(std::move(t));
      }
    }
    mesh.name = name;
    mesh.material = int(scene.materials.size());
    scene.materials.push_back(std::move(material));
    scene.meshes.push_back(std::move(mesh));
  }
  this->Renderer->set_scene(scene);
  this->Changed = true;
  this->Bounds = scene.bounds();
  this->RigPlaced = false;
  this->Stamps = std::move(stamps);
  ++self->SceneConversions;
  return actors;
}

bool vtkIBLPass::vtkInternals::UpdateLights(vtkIBLPass* self, const ibl::RenderJob& job)
{
  std::ostringstream key;
  key << job.probe.string() << '|' << static_cast<void*>(self->ProbeImage) << '|'
      << (self->ProbeImage ? self->ProbeImage->GetMTime() : 0) << '|' << job.probe_options.rotation_degrees << '|'
      << job.probe_options.intensity << '|' << int(job.lights.method) << '|' << job.lights.count;
  if (key.str() != this->LightsKey)
  {
    if (key.str() == this->FailedLightsKey)
    {
      return false; // reported when it failed; VTK draws until the probe or the lights change
    }
    try
    {
      ibl::Probe probe = self->ProbeImage
        ? ibl::Probe(radiance_of(self->ProbeImage), ibl::ProbeLayout::LatLong, job.probe_options.rotation_degrees)
            .scaled(job.probe_options.intensity)
        : ibl::job_probe(job);
      this->Lights = ibl::extract_lights(probe, job.lights);
      this->Probe = std::move(probe);
    }
    catch (const ibl::Error&)
    {
      this->FailedLightsKey = key.str();
      throw;
    }
    this->LightsKey = key.str();
    this->FailedLightsKey.clear();
    this->RigPlaced = false;
    this->ProbeUploaded = false;
  }
  if (!this->RigPlaced)
  {
    this->Renderer->set_lights(ibl::place_lights(this->Lights, *this->Bounds, job.rig));
    this->RigPlaced = true;
    this->Changed = true;
  }
  if (!this->ProbeUploaded)
  {
    this->Renderer->set_probe(*this->Probe);
    this->ProbeUploaded = true;
    this->Changed = true;
  }
  return true;
}

void vtkIBLPass::vtkInternals::Draw(vtkIBLPass* self, const vtkRenderState* s, const ibl::RenderJob& job)
{
  vtkRenderer* renderer = s->GetRenderer();
  // Where vtkCameraPass put the viewport: the renderer's tile, or all of a pass's framebuffer.
  int width = 0, height = 0, x = 0, y = 0;
  if (auto* fbo = vtkOpenGLFramebufferObject::SafeDownCast(s->GetFrameBuffer()))
  {
    int size[2];
    fbo->GetLastSize(size);
    width = size[0];
    height = size[1];
  }
  else
  {
    renderer->GetTiledSizeAndOrigin(&width, &height, &x, &y);
  }
  if (width < 1 || height < 1)
  {
    return;
  }
  // Quick frames while an interactor moves the camera (it raises the window's desired rate).
  const bool interactive = renderer->GetRenderWindow()->GetDesiredUpdateRate() >= 1.0;
  const double share = interactive ? self->InteractiveResolution : 1.0;
  ibl::RenderOptions options = job.render;
  options.width = std::max(1, int(std::lround(width * share)));
  options.height = std::max(1, int(std::lround(height * share)));
  this->Renderer->set_options(options);

  vtkCamera* view = renderer->GetActiveCamera();
  ibl::Camera camera;
  const double* p = view->GetPosition();
  const double* f = view->GetFocalPoint();
  const double* u = view->GetViewUp();
  camera.position = { p[0], p[1], p[2] };
  camera.target = { f[0], f[1], f[2] };
  camera.up = { u[0], u[1], u[2] };
  const double angle = view->GetViewAngle();
  camera.vertical_fov_degrees = view->GetUseHorizontalViewAngle()
    ? 2.0 * vtkMath::DegreesFromRadians(
              std::atan(std::tan(vtkMath::RadiansFromDegrees(angle) / 2.0) * height / width))
    : angle;
  const double* range = view->GetClippingRange();
  camera.near_plane = range[0];
  camera.far_plane = range[1];
  if (view->GetParallelProjection())
  {
    camera.orthographic_height = 2.0 * view->GetParallelScale(); // VTK's scale is half the height
  }

  GLint framebuffer = 0;
  glGetIntegerv(GL_DRAW_FRAMEBUFFER_BINDING, &framebuffer);
  // The same view of the same scene again (an expose, an overlay's change): the last frame.
  std::ostringstream key;
  key.precision(17);
  key << camera.position.x << ' ' << camera.position.y << ' ' << camera.position.z << ' ' << camera.target.x << ' '
      << camera.target.y << ' ' << camera.target.z << ' ' << camera.up.x << ' ' << camera.up.y << ' ' << camera.up.z
      << ' ' << camera.vertical_fov_degrees << ' ' << camera.orthographic_height << ' ' << camera.near_plane << ' '
      << camera.far_plane << ' ' << options.width << 'x' << options.height << ' ' << ibl::render_job_to_json(job);
  ibl::GpuFrame frame = this->LastFrame;
  if (this->Changed || key.str() != this->FrameKey || !frame.colour_texture)
  {
    frame = this->Renderer->render_on_gpu(camera);
    this->LastFrame = frame;
    this->FrameKey = key.str();
    this->Changed = false;
    ++self->FramesRendered;
  }
  ibl::ToneMapTarget target;
  target.framebuffer = unsigned(framebuffer);
  target.x = x;
  target.y = y;
  target.width = width;
  target.height = height;
  target.depth_texture = frame.depth_texture;
  target.over = true;
  this->ToneMapper->apply(frame.colour_texture, frame.width, frame.height, job.tone, target);
}
