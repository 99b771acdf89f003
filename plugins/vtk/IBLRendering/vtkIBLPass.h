/**
 * @class vtkIBLPass
 * @brief Lights a renderer's actors from an HDR light probe with libibl: the probe's lights,
 * shadowed by the scene, and its residual sky light.
 *
 * A render pass a renderer takes as it takes a vtkShadowMapPass, complete in itself:
 * @code
 * vtkNew<vtkIBLPass> ibl;
 * ibl->SetProbeFileName("courtyard.exr");  // none: libibl's built-in sky
 * renderer->SetPass(ibl);
 * @endcode
 * Each frame the pass converts the renderer's visible vtkActors (their triangles, transforms,
 * vtkProperty colours, opacity, specular and textures) into a libibl scene when one of them
 * changed, finds the probe's lights when the probe or the light settings changed, and draws the
 * scene with libibl's renderer into the renderer's framebuffer, colour and depth, tone mapped on
 * the GPU. Shadow maps are kept while only the camera moves. What the pass does not convert
 * (volumes, 2D actors and text, wireframe or point actors, assemblies) VTK draws as usual with
 * its own lights, hidden behind the lit surfaces by their depth; picking (vtkHardwareSelector,
 * vtkPropPicker, vtkCellPicker) works as without the pass.
 *
 * The defaults are libibl's render job's (docs/render-job.md), so a VTK picture is the command
 * line's: median-cut lights, every light shadowed, ACES tone mapping with automatic exposure.
 * Problems (a missing probe, an unsupported layout, no OpenGL 4.3) are VTK errors; the frame is
 * then drawn by VTK alone.
 */
#ifndef vtkIBLPass_h
#define vtkIBLPass_h

#include "IBLRenderingModule.h"  // for export macro
#include "vtkRenderPass.h"

class vtkImageData;

class IBLRENDERING_EXPORT vtkIBLPass : public vtkRenderPass
{
public:
  static vtkIBLPass* New();
  vtkTypeMacro(vtkIBLPass, vtkRenderPass);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  void Render(const vtkRenderState* s) override;
  void ReleaseGraphicsResources(vtkWindow* w) override;

  ///@{
  /**
   * The light probe: a file libibl reads (.hdr, .exr, .pfm; lat-long, angular, mirror-ball,
   * cross or cube-strip layouts). Empty (the default): libibl's built-in sky.
   */
  vtkSetStringMacro(ProbeFileName);
  vtkGetStringMacro(ProbeFileName);
  ///@}

  ///@{
  /**
   * A lat-long probe already in memory (vtkHDRReader's output, for instance): float or any
   * scalar type, 3 or 4 components, VTK's row order. Takes precedence over ProbeFileName.
   */
  virtual void SetProbeImage(vtkImageData* image);
  vtkGetObjectMacro(ProbeImage, vtkImageData);
  ///@}

  ///@{
  /** Rotation of the probe about the world's +Y (degrees, counter-clockwise seen from above). */
  vtkSetMacro(ProbeRotation, double);
  vtkGetMacro(ProbeRotation, double);
  ///@}

  ///@{
  /** Scales the probe's radiance (its exposure against the scene's). */
  vtkSetClampMacro(ProbeIntensity, double, 1e-30, VTK_DOUBLE_MAX);
  vtkGetMacro(ProbeIntensity, double);
  ///@}

  enum LightMethods
  {
    BRIGHTEST = 0,  ///< the first paper's: the brightest pixels
    MEDIAN_CUT = 1, ///< Debevec's median cut (the default)
    LLOYD = 2       ///< Lloyd relaxation of the probe's energy
  };

  ///@{
  /** How lights are found in the probe. */
  vtkSetClampMacro(LightMethod, int, BRIGHTEST, LLOYD);
  vtkGetMacro(LightMethod, int);
  void SetLightMethodToBrightest() { this->SetLightMethod(BRIGHTEST); }
  void SetLightMethodToMedianCut() { this->SetLightMethod(MEDIAN_CUT); }
  void SetLightMethodToLloyd() { this->SetLightMethod(LLOYD); }
  ///@}

  ///@{
  /** Number of lights; 0 (the default) takes the method's own (64, or the paper's 49). */
  vtkSetClampMacro(NumberOfLights, int, 0, VTK_INT_MAX);
  vtkGetMacro(NumberOfLights, int);
  ///@}

  ///@{
  /** Light groups with a shadow map, strongest first; -1 (the default): all. */
  vtkSetClampMacro(NumberOfShadowedLights, int, -1, VTK_INT_MAX);
  vtkGetMacro(NumberOfShadowedLights, int);
  ///@}

  ///@{
  /** Side of each shadow map in texels. */
  vtkSetClampMacro(ShadowMapSize, int, 16, 16384);
  vtkGetMacro(ShadowMapSize, int);
  ///@}

  ///@{
  /** Antialiasing samples of libibl's frame (1: none). */
  vtkSetClampMacro(MultiSamples, int, 1, 16);
  vtkGetMacro(MultiSamples, int);
  ///@}

  ///@{
  /**
   * Draw the probe behind the actors: 1 on, 0 off (the renderer's own background shows), -1 (the
   * default) as libibl's render job: on for the built-in sky, off for a probe of your own.
   */
  vtkSetClampMacro(Background, int, -1, 1);
  vtkGetMacro(Background, int);
  vtkBooleanMacro(Background, int);
  ///@}

  ///@{
  /** Glossy reflections of the probe on specular surfaces. */
  vtkSetMacro(Reflections, bool);
  vtkGetMacro(Reflections, bool);
  vtkBooleanMacro(Reflections, bool);
  ///@}

  enum ToneOperators
  {
    GAMMA = 0,
    EXPOSURE = 1,
    REINHARD = 2,
    REINHARD_LOCAL = 3,
    DRAGO = 4,
    ACES = 5, ///< the default
    NEUTRAL = 6
  };

  ///@{
  /** The operator that maps libibl's linear radiance to the display. */
  vtkSetClampMacro(ToneOperator, int, GAMMA, NEUTRAL);
  vtkGetMacro(ToneOperator, int);
  void SetToneOperatorToGamma() { this->SetToneOperator(GAMMA); }
  void SetToneOperatorToExposure() { this->SetToneOperator(EXPOSURE); }
  void SetToneOperatorToReinhard() { this->SetToneOperator(REINHARD); }
  void SetToneOperatorToReinhardLocal() { this->SetToneOperator(REINHARD_LOCAL); }
  void SetToneOperatorToDrago() { this->SetToneOperator(DRAGO); }
  void SetToneOperatorToAces() { this->SetToneOperator(ACES); }
  void SetToneOperatorToNeutral() { this->SetToneOperator(NEUTRAL); }
  ///@}

  ///@{
  /**
   * While an interactor moves the camera (the window's desired update rate at 1 frame a second
   * or more, as VTK's interactors set it), frames are rendered at this share of the viewport's
   * width and height and stretched over it; the frame after the interaction is whole. 1: always
   * whole. Default 0.5 (a quarter of the pixels).
   */
  vtkSetClampMacro(InteractiveResolution, double, 0.1, 1.0);
  vtkGetMacro(InteractiveResolution, double);
  ///@}

  ///@{
  /** Exposure in stops, on top of the automatic one where AutoExposure is on. */
  vtkSetMacro(Exposure, double);
  vtkGetMacro(Exposure, double);
  ///@}

  ///@{
  /** Scale each frame so that its log-average luminance maps to middle grey (the default). */
  vtkSetMacro(AutoExposure, bool);
  vtkGetMacro(AutoExposure, bool);
  vtkBooleanMacro(AutoExposure, bool);
  ///@}

  /** How often the actors have been converted into a libibl scene (on a change only). */
  vtkGetMacro(SceneConversions, int);
  /**
   * How often libibl rendered a frame: not when VTK draws again a view in which nothing changed
   * (an expose, an overlay's change), which takes the last frame.
   */
  vtkGetMacro(FramesRendered, int);
  /** How often the shadow maps have been drawn (not while only the camera moves). */
  int GetShadowMapUpdates();
  /** Actors lit by libibl in the last frame. */
  vtkGetMacro(NumberOfLitActors, int);
  /** GL_RENDERER and GL_VERSION of the context the pass last drew in. */
  const char* GetGLDescription();

protected:
  vtkIBLPass();
  ~vtkIBLPass() override;

  char* ProbeFileName = nullptr;
  vtkImageData* ProbeImage = nullptr;
  int Background = -1;
  double InteractiveResolution = 0.5;
  // The rest start as libibl's render job starts (the constructor copies its defaults).
  double ProbeRotation;
  double ProbeIntensity;
  int LightMethod;
  int NumberOfLights;
  int NumberOfShadowedLights;
  int ShadowMapSize;
  int MultiSamples;
  bool Reflections;
  int ToneOperator;
  double Exposure;
  bool AutoExposure;
  int SceneConversions = 0;
  int FramesRendered = 0;
  int NumberOfLitActors = 0;

private:
  vtkIBLPass(const vtkIBLPass&) = delete;
  void operator=(const vtkIBLPass&) = delete;

  class vtkInternals;
  vtkInternals* Internals;
  friend class vtkInternals;
};

#endif
