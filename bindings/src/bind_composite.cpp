// Near-light compositing: job files, the compositor, camera calibration (compositor.hpp,
// camera_calibration.hpp, issue 5).
#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "bind.hpp"
#include "ibl/camera_calibration.hpp"
#include "ibl/compositor.hpp"
#include "ibl/image_io.hpp"
#include "ibl/tone_mapping.hpp"

namespace {

using PyPair = std::pair<glm::dvec2, glm::dvec3>;  // (pixel, world)

std::vector<ibl::PointPair> point_pairs(const std::vector<PyPair>& pairs) {
    std::vector<ibl::PointPair> out;
    for (const auto& [pixel, world] : pairs) out.push_back({pixel, world});
    return out;
}

glm::ivec2 image_size(const std::pair<int, int>& size) { return {size.first, size.second}; }

}  // namespace

void bind_composite(py::module_& m) {
    m.def(
        "composite_job",
        [](const std::filesystem::path& job_path, const std::optional<std::filesystem::path>& png,
           const std::optional<std::filesystem::path>& exr, const py::object& progress) {
            ibl::CompositeProgress report;
            if (!progress.is_none()) {
                if (!PyCallable_Check(progress.ptr()))
                    throw py::type_error("progress: expected a callable taking (stage, fraction)");
                // The composite runs without the GIL; the call takes it back. An exception the
                // callable raises leaves composite() as py::error_already_set (its Python error is
                // freed under the GIL) and is raised again once the GIL is back.
                report = [&progress](const std::string& stage, double fraction) {
                    py::gil_scoped_acquire gil;
                    progress(stage, fraction);
                };
            }
            ibl::CompositeResult r;
            std::optional<ibl::CameraFit> camera_fit;
            {
                py::gil_scoped_release release;
                const ibl::CompositeJob job = ibl::load_composite_job(job_path);
                ibl::check_composite_outputs(job, {{png.value_or(std::filesystem::path()), "the display image"},
                                                   {exr.value_or(std::filesystem::path()), "the EXR"}});
                camera_fit = job.camera_fit;
                r = ibl::composite(job, report);
                // Tone mapped before anything is written: its checks (a NaN pixel) leave no file behind.
                const std::optional<ibl::Image> display = png ? std::optional(ibl::tone_map(r.composite)) : std::nullopt;
                if (exr) ibl::write_composite_exr(r, *exr);
                if (png) ibl::write_image(*display, *png, ibl::ImageEncoding::Encoded);
            }
            py::dict facts;
            facts["near_weight"] = r.near_weight;
            facts["distant_weight"] = r.distant_weight;
            facts["floor_albedo"] = py::make_tuple(r.floor_albedo.r, r.floor_albedo.g, r.floor_albedo.b);
            facts["floor_albedo_estimated"] = r.floor_albedo_estimated;
            facts["fit_residual"] = r.fit_residual;
            py::list lamp_rgb;
            for (const auto& rgb : r.lamp_rgb) lamp_rgb.append(py::make_tuple(rgb.r, rgb.g, rgb.b));
            facts["lamp_rgb"] = lamp_rgb;
            if (r.distant_position)
                facts["distant_position"] = py::make_tuple(r.distant_position->x, r.distant_position->y, r.distant_position->z);
            if (camera_fit) facts["camera_fit"] = *camera_fit;
            for (const auto& [name, report] : {std::pair{"with", &r.with}, std::pair{"without", &r.without}}) {
                py::dict d;
                d["patches"] = report->patches;
                d["steps"] = report->steps;
                d["unshot_share"] = report->unshot_share;
                d["converged"] = report->converged;
                d["seconds"] = report->seconds;
                facts[name] = d;
            }
            py::dict layers;
            layers["composite"] = py::cast(std::move(r.composite));
            layers["mask"] = py::cast(std::move(r.mask));
            layers["e2_with"] = py::cast(std::move(r.e2_with));
            layers["e2_without"] = py::cast(std::move(r.e2_without));
            layers["object"] = py::cast(std::move(r.object));
            facts["layers"] = layers;
            return facts;
        },
        "job"_a, "png"_a = py::none(), "exr"_a = py::none(), "progress"_a = py::none(),
        R"doc(
Runs a compositing job file (docs/compositing.md): solves the near-light radiosity with and without
the virtual objects, composes, and writes the tone-mapped composite (png, Reinhard) and the layered
EXR (exr: composite, mask, e2_with, e2_without, object). Returns a dict: the weights and floor
albedo used, the share of the floor's light an "auto" fit leaves unexplained ("fit_residual"),
each lamp's radiance, from the photograph or as the job gives it ("lamp_rgb"), where the distant
image is taken to have been taken ("distant_position", with a distant image), the CameraFit when the
camera was solved from camera.points ("camera_fit"), both solves' reports
("with", "without") and the layers as ibl.Image ("layers"). progress, when given, is called as
progress(stage, fraction) while it runs: the stage's name and the share of the whole done, never
decreasing, last ("done", 1.0); an exception it raises stops the composite and is raised from here.
Raises ibl.Error naming the job file and field.)doc");

    // --- camera calibration ------------------------------------------------------------------

    py::class_<ibl::CameraFit>(m, "CameraFit", "A camera solved from (or checked against) 2D-3D point pairs.")
        .def_readonly("camera", &ibl::CameraFit::camera)
        .def_property_readonly(
            "pairs",
            [](const ibl::CameraFit& f) {
                std::vector<PyPair> out;
                for (const auto& p : f.pairs) out.push_back({p.pixel, p.world});
                return out;
            },
            "The (pixel, world) pairs, pixels row 0 at the top.")
        .def_readonly("errors_px", &ibl::CameraFit::errors_px, "Per pair: pixels from the click to the projection.")
        .def_readonly("rms_px", &ibl::CameraFit::rms_px, "Root mean square reprojection error, pixels.")
        .def_readonly("worst_px", &ibl::CameraFit::worst_px, "The largest reprojection error, pixels.")
        .def_readonly("worst", &ibl::CameraFit::worst, "Index of the pair with the largest error.")
        .def("__repr__", [](const ibl::CameraFit& f) {
            return "<ibl.CameraFit " + std::to_string(f.pairs.size()) + " points, RMS " + std::to_string(f.rms_px) + " px>";
        });
    m.def(
        "project_to_pixel",
        [](const ibl::Camera& camera, const std::pair<int, int>& size, const glm::dvec3& world) {
            return ibl::project_to_pixel(camera, image_size(size), world);
        },
        "camera"_a, "image_size"_a, "world"_a,
        "The continuous pixel (x, y), row 0 at the top, a world point projects to through the compositor's pinhole "
        "camera for an image of image_size (width, height); None behind the camera.");
    m.def(
        "solve_camera",
        [](const std::vector<PyPair>& pairs, const std::pair<int, int>& size, std::optional<ibl::Camera> start) {
            return ibl::solve_camera(point_pairs(pairs), image_size(size), start);
        },
        "pairs"_a, "image_size"_a, "start"_a = py::none(), R"doc(
The camera (pose, roll, vertical field of view; square pixels, principal point at the centre) that
minimises the reprojection error of six or more (pixel, world) pairs, pixels row 0 at the top:
DLT and plane-homography starts refined by Levenberg-Marquardt (docs/compositing.md,
"Calibration"). Returns a CameraFit; raises ibl.Error "points[i]...: ..." for bad pairs.)doc");
    m.def(
        "evaluate_camera",
        [](const ibl::Camera& camera, const std::vector<PyPair>& pairs, const std::pair<int, int>& size) {
            return ibl::evaluate_camera(camera, point_pairs(pairs), image_size(size));
        },
        "camera"_a, "pairs"_a, "image_size"_a, "The reprojection errors of a given camera on (pixel, world) pairs (a CameraFit).");
    m.def(
        "load_job_camera",
        [](const std::filesystem::path& job) {
            py::gil_scoped_release release;
            ibl::CompositeJob loaded = ibl::load_composite_job(job);
            return std::pair(loaded.camera, loaded.camera_fit);
        },
        "job"_a,
        "Loads a compositing job file and returns (camera, fit): its camera, solved from camera.points when it has "
        "them, and the CameraFit (None without points). Raises ibl.Error naming the file and field.");
}
