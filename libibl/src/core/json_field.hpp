#pragma once
// Reading hand-written JSON files (job files, light sets): every value carries the path that led
// to it, so any complaint names the file and the field ("job.json: lamps[0].model: missing"); the
// file's author needs to find the line.
#include <cmath>
#include <filesystem>
#include <initializer_list>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <nlohmann/json.hpp>

#include "ibl/error.hpp"

namespace ibl::detail {

using Json = nlohmann::json;

/// The parsed contents of a JSON file. Throws ibl::Error "<path>: cannot open the <what>" or
/// "<file name>: not valid JSON: ..." (the parser's words give the line and column).
Json read_json_file(const std::filesystem::path& path, const std::string& what);

/// Writes `text` (a JSON document) to `path` whole or not at all: beside it under a temporary
/// name, then renamed over it, so readers see the old file or the new one, never half of one.
/// Throws ibl::Error naming the path.
void write_json_file(const std::filesystem::path& path, const std::string& text);

/// One JSON value and the path that led to it, so that any complaint can say where it is.
class JsonField {
public:
    JsonField(const std::string& file, const Json& value, std::string path) : file_(file), value_(value), path_(std::move(path)) {}

    /// Throws "<file>: <path>: <problem>" ("<file>: <problem>" for the document itself).
    [[noreturn]] void fail(const std::string& problem) const {
        throw Error(file_ + ": " + (path_.empty() ? "" : path_ + ": ") + problem);
    }

    const std::string& path() const noexcept { return path_; }
    const Json& json() const noexcept { return value_; }
    bool is_string() const noexcept { return value_.is_string(); }

    bool has(const char* key) const { return value_.is_object() && value_.contains(key); }
    JsonField operator[](const char* key) const {
        if (!value_.is_object()) fail("expected an object");
        if (!value_.contains(key)) JsonField(file_, value_, join(key)).fail("missing");
        return JsonField(file_, value_.at(key), join(key));
    }
    JsonField operator[](std::size_t i) const { return JsonField(file_, value_.at(i), path_ + "[" + std::to_string(i) + "]"); }
    std::size_t size() const {
        if (!value_.is_array()) fail(std::string("expected an array, got ") + value_.type_name());
        return value_.size();
    }
    /// The member names of an object.
    std::vector<std::string> keys() const {
        if (!value_.is_object()) fail("expected an object");
        std::vector<std::string> out;
        for (const auto& item : value_.items()) out.push_back(item.key());
        return out;
    }

    double number() const {
        // nlohmann reads NaN and infinity only as null or strings; both fail here.
        if (!value_.is_number()) fail(std::string("expected a number, got ") + value_.type_name());
        const double x = value_.get<double>();
        if (!std::isfinite(x)) fail("not a finite number");
        return x;
    }
    double positive() const {
        const double x = number();
        if (!(x > 0.0)) fail("must be positive, got " + value_.dump());
        return x;
    }
    double non_negative() const {
        const double x = number();
        if (x < 0.0) fail("must not be negative, got " + value_.dump());
        return x;
    }
    int integer(int lo, int hi) const {
        return integer_in(lo, hi, "an integer in " + std::to_string(lo) + ".." + std::to_string(hi));
    }
    /// A size or a count: an integer from 0 to 10⁹ (which any int holds).
    int count() const { return integer_in(0, 1'000'000'000, "a non-negative integer"); }
    bool boolean() const {
        if (!value_.is_boolean()) fail(std::string("expected true or false, got ") + value_.type_name());
        return value_.get<bool>();
    }
    std::string string() const {
        if (!value_.is_string()) fail(std::string("expected a string, got ") + value_.type_name());
        return value_.get<std::string>();
    }
    template <int N>
    glm::vec<N, double> vec() const {
        if (!value_.is_array() || value_.size() != N) fail("expected " + std::to_string(N) + " numbers");
        glm::vec<N, double> v;
        for (int k = 0; k < N; ++k) v[k] = (*this)[std::size_t(k)].number();
        return v;
    }
    /// A colour or a light: one number (grey) or three, none negative.
    glm::dvec3 rgb() const {
        const glm::dvec3 c = value_.is_number() ? glm::dvec3(number()) : vec<3>();
        if (c.x < 0.0 || c.y < 0.0 || c.z < 0.0) fail("must not be negative, got " + value_.dump());
        return c;
    }
    std::vector<std::string> strings() const {
        std::vector<std::string> out;
        for (std::size_t i = 0; i < size(); ++i) out.push_back((*this)[i].string());
        return out;
    }
    /// Fails on a key of this object that is not among `known`: a misspelt field is an error,
    /// not a default silently kept.
    void only(std::initializer_list<std::string_view> known) const {
        if (!value_.is_object()) fail("expected an object");
        for (const auto& item : value_.items()) {
            bool found = false;
            for (std::string_view k : known) found = found || k == item.key();
            if (found) continue;
            std::string list;
            for (std::string_view k : known) list += (list.empty() ? "" : ", ") + std::string(k);
            (*this)[item.key().c_str()].fail("unknown field (expected one of: " + list + ")");
        }
    }
    /// A weight: a number from 0 to 10⁶ (a scale of light read from a photograph: beyond it the
    /// light overflows a float) or "auto" (empty).
    std::optional<double> weight() const {
        if (value_.is_string()) {
            if (value_.get<std::string>() != "auto") fail("expected a number or \"auto\", got " + value_.dump());
            return std::nullopt;
        }
        const double w = non_negative();
        if (w > 1e6) fail("must be at most 1e6, got " + value_.dump());
        return w;
    }

private:
    int integer_in(long long lo, long long hi, const std::string& expected) const {
        if (!value_.is_number_integer() || value_.get<long long>() < lo || value_.get<long long>() > hi)
            fail("expected " + expected + ", got " + value_.dump());
        return value_.get<int>();
    }
    std::string join(const char* key) const { return path_.empty() ? std::string(key) : path_ + "." + key; }

    const std::string& file_;
    const Json& value_;
    std::string path_;
};

/// Runs a loader and puts the field in front of its error (the loaders name only the file).
template <typename F>
auto naming(const JsonField& field, F&& load) {
    try {
        return load();
    } catch (const Error& e) {
        field.fail(e.what());
    }
}

}  // namespace ibl::detail
