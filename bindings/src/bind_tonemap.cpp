// Tone mapping operators, luminance statistics, tonemap (CPU or GLSL).
#include <optional>
#include <string>
#include <variant>

#include "bind.hpp"
#include "ibl/gpu_tone_mapper.hpp"
#include "ibl/tone_mapping.hpp"

namespace {

/// An image as a numpy (h, w, c) float32 array that owns it (no copy).
py::array_t<float> owning_array(ibl::Image&& image) {
    auto* owned = new ibl::Image(std::move(image));
    py::capsule free_when_done(owned, [](void* p) { delete static_cast<ibl::Image*>(p); });
    return py::array_t<float>({py::ssize_t(owned->height()), py::ssize_t(owned->width()), py::ssize_t(owned->channels())},
                              owned->data(), free_when_done);
}

using ImageOrArray = std::variant<ibl::Image, py::array_t<float, py::array::c_style | py::array::forcecast>>;

ibl::Image to_image(const ImageOrArray& value) {
    if (const auto* image = std::get_if<ibl::Image>(&value)) return *image;
    return image_from_array(std::get<1>(value));
}

/// tone_map's GLSL pass (GpuToneMapper) in a Python-owned context.
ibl::Image gpu_tone_map(PyGLContext& context, const ibl::Image& hdr, const ibl::ToneMapOptions& options) {
    context.make_current();
    ibl::GpuToneMapper mapper;
    return mapper.apply(hdr, options);
}

}  // namespace

void bind_tonemap(py::module_& m) {
    py::enum_<ibl::ToneOperator>(m, "ToneOperator", "Tone mapping operators (docs/tone-mapping.md).")
        .value("Gamma", ibl::ToneOperator::Gamma, "The first paper's global operator: scale, gamma 1.8, clamp.")
        .value("Exposure", ibl::ToneOperator::Exposure, "Exposure in stops, clamp, sRGB.")
        .value("Reinhard", ibl::ToneOperator::Reinhard, "Reinhard et al. 2002 global operator (key, white).")
        .value("ReinhardLocal", ibl::ToneOperator::ReinhardLocal,
               "Reinhard et al. 2002 local dodging and burning (key, phi, epsilon, scales).")
        .value("Drago", ibl::ToneOperator::Drago, "Drago et al. 2003 adaptive logarithmic mapping (bias).")
        .value("Aces", ibl::ToneOperator::Aces, "Narkowicz's 2015 fit of the ACES filmic curve.")
        .value("Neutral", ibl::ToneOperator::Neutral, "Khronos PBR Neutral.");
    m.def("tone_operator_name", [](ibl::ToneOperator op) { return std::string(ibl::tone_operator_name(op)); }, "op"_a,
          "The operator's name as the command line spells it: \"gamma\", \"exposure\", \"reinhard\", "
          "\"reinhard-local\", \"drago\", \"aces\", \"neutral\".");
    m.def("parse_tone_operator", [](const std::string& name) { return ibl::parse_tone_operator(name); }, "name"_a,
          "The operator a name stands for. Raises ibl.Error listing the valid names.");
    m.def("all_tone_operators", &ibl::all_tone_operators, "Every operator, in declaration order.");

    py::class_<ibl::LuminanceStatistics>(m, "LuminanceStatistics",
                                         "Luminance figures the operators adapt to, over the pixels with Y > 0.")
        .def(py::init<>())
        .def_readwrite("log_average", &ibl::LuminanceStatistics::log_average, "exp(mean(ln Y)) over Y > 0.")
        .def_readwrite("minimum", &ibl::LuminanceStatistics::minimum, "Smallest Y > 0.")
        .def_readwrite("maximum", &ibl::LuminanceStatistics::maximum, "Largest Y.")
        .def_readwrite("low", &ibl::LuminanceStatistics::low, "1st percentile of Y > 0.")
        .def_readwrite("high", &ibl::LuminanceStatistics::high, "99th percentile of Y > 0.")
        .def_readwrite("black_pixels", &ibl::LuminanceStatistics::black_pixels, "Pixels with Y <= 0.");
    m.def(
        "luminance_statistics",
        [](const ImageOrArray& image) {
            const ibl::Image hdr = to_image(image);
            py::gil_scoped_release release;
            return ibl::luminance_statistics(hdr);
        },
        "image"_a, "Luminance statistics of an Image or a (h, w[, c]) array of linear values.");
    m.def("estimate_key", &ibl::estimate_key, "stats"_a,
          "Reinhard's (JGT 2002) key estimate from a LuminanceStatistics.");

    const ibl::ToneMapOptions d;
    py::class_<ibl::ToneMapOptions>(m, "ToneMapOptions",
                                    "Parameters of a tone mapping (the keywords of tonemap, as one value; RenderJob.tone).")
        .def(py::init<>())
        .def_readwrite("op", &ibl::ToneMapOptions::op, "The ToneOperator.")
        .def_readwrite("exposure", &ibl::ToneMapOptions::exposure, "Stops (gamma, exposure, aces, neutral, drago).")
        .def_readwrite("auto_exposure", &ibl::ToneMapOptions::auto_exposure,
                       "First scale the log-average luminance to `key` (gamma, exposure, aces, neutral).")
        .def_readwrite("key", &ibl::ToneMapOptions::key, "Reinhard's key a (and auto_exposure's target).")
        .def_readwrite("auto_key", &ibl::ToneMapOptions::auto_key, "Estimate the key from the image (reinhard*).")
        .def_readwrite("white", &ibl::ToneMapOptions::white, "reinhard: L_white in key-scaled units; 0 takes the largest.")
        .def_readwrite("phi", &ibl::ToneMapOptions::phi, "reinhard-local: sharpening.")
        .def_readwrite("epsilon", &ibl::ToneMapOptions::epsilon, "reinhard-local: activity threshold.")
        .def_readwrite("scales", &ibl::ToneMapOptions::scales, "reinhard-local: number of scales.")
        .def_readwrite("bias", &ibl::ToneMapOptions::bias, "drago: bias.")
        .def_readwrite("gamma", &ibl::ToneMapOptions::gamma, "gamma: display gamma.")
        .def_readwrite("saturation", &ibl::ToneMapOptions::saturation, "Colour of the luminance operators.");
    m.def(
        "tonemap",
        [](const ImageOrArray& image, const EnumOrName<ibl::ToneOperator>& op, double exposure, bool auto_exposure,
           double key, bool auto_key, std::optional<double> white, double phi, double epsilon, int scales,
           double bias, double gamma, double saturation, const std::shared_ptr<PyGLContext>& gpu) {
            ibl::ToneMapOptions o;
            o.op = resolve(op, ibl::parse_tone_operator);
            o.exposure = exposure;
            o.auto_exposure = auto_exposure;
            o.key = key;
            o.auto_key = auto_key;
            o.white = white.value_or(0.0);
            o.phi = phi;
            o.epsilon = epsilon;
            o.scales = scales;
            o.bias = bias;
            o.gamma = gamma;
            o.saturation = saturation;
            const ibl::Image hdr = to_image(image);
            ibl::Image out;
            {
                py::gil_scoped_release release;
                out = gpu ? gpu_tone_map(*gpu, hdr, o) : ibl::tone_map(hdr, o);
            }
            return owning_array(std::move(out));
        },
        "image"_a, "op"_a = "reinhard", py::kw_only(), "exposure"_a = d.exposure, "auto_exposure"_a = d.auto_exposure,
        "key"_a = d.key, "auto_key"_a = d.auto_key, "white"_a = py::none(), "phi"_a = d.phi, "epsilon"_a = d.epsilon,
        "scales"_a = d.scales, "bias"_a = d.bias, "gamma"_a = d.gamma, "saturation"_a = d.saturation,
        "gpu"_a = py::none(), R"doc(
Tone maps a linear HDR Image or (h, w[, c]) array and returns a (h, w, 3) float32 array of display
values in [0, 1] (sRGB-encoded; encoded with `gamma` for op="gamma"). Write it to a PNG with
ibl.write_image(result, "out.png", ibl.ImageEncoding.Encoded) (8-bit as it is, sRGB-tagged).
gpu: a HeadlessGLContext to run the GLSL pass in instead of the CPU (the same 8-bit result within
one code value; docs/tone-mapping.md).

op: "gamma", "exposure", "reinhard", "reinhard-local", "drago", "aces", "neutral" (or a ToneOperator).
exposure: stops (gamma, exposure, aces, neutral, drago). auto_exposure: first scale the log-average
luminance to `key` (gamma, exposure, aces, neutral). key, auto_key: Reinhard's key a, or its estimate.
white: reinhard's L_white in key-scaled units; None takes the image's largest. phi, epsilon, scales:
reinhard-local. bias: drago. gamma: the gamma operator's display gamma. saturation: colour of the
luminance operators, C_out = L_out (C / L)^saturation. Out-of-range values, unknown operators, NaN or
infinite pixels and empty images raise ibl.Error; negative pixels read as zero with a warning.)doc");
}
