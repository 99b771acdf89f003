#include "vrml_import.hpp"

#include <algorithm>
#include <cctype>
#include <fstream>
#include <iterator>
#include <map>
#include <string>
#include <string_view>
#include <vector>


#include <vtkActor.h>
#include <vtkActorCollection.h>
#include <vtkCallbackCommand.h>
#include <vtkMapper.h>
#include <vtkMatrix4x4.h>
#include <vtkNew.h>
#include <vtkPolyData.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkVRMLImporter.h>

#include "core/child_trial.hpp"
#include "ibl/error.hpp"
#include "ibl/log.hpp"
#include "mesh_tangents.hpp"
#include "texture_loading.hpp"
#include "vtk_actor_mesh.hpp"

namespace ibl::detail {

namespace {

// VTK reports problems as events and on its output window; collect them instead, so a bad file
// becomes one ibl::Error and nothing is printed behind the caller's back.
struct ErrorLog {
    std::vector<std::string> messages;
    static void record(vtkObject*, unsigned long, void* self, void* call_data) {
        if (call_data) static_cast<ErrorLog*>(self)->messages.emplace_back(static_cast<const char*>(call_data));
    }
};

// Keeps VTK from printing its own warnings while we turn them into errors and warnings of ours.
struct QuietVtk {
    int previous = vtkObject::GetGlobalWarningDisplay();
    QuietVtk() { vtkObject::GlobalWarningDisplayOff(); }
    ~QuietVtk() { vtkObject::SetGlobalWarningDisplay(previous); }
    QuietVtk(const QuietVtk&) = delete;
    QuietVtk& operator=(const QuietVtk&) = delete;
};

// The file's tokens (comments dropped, strings whole with their quotes) and the line each starts on.
struct Tokens {
    std::vector<std::string> text;
    std::vector<int> line;
};

Tokens vrml_tokens(const std::string& text) {
    Tokens tokens;
    int line = 1;
    const auto add = [&](std::string token, int at) {
        tokens.text.push_back(std::move(token));
        tokens.line.push_back(at);
    };
    for (std::size_t i = 0; i < text.size();) {
        const char c = text[i];
        if (c == '\n') {
            ++line;
            ++i;
        } else if (c == '#') {
            while (i < text.size() && text[i] != '\n') ++i;
        } else if (std::isspace(static_cast<unsigned char>(c)) || c == ',') {
            ++i;
        } else if (c == '"') {
            const std::size_t end = std::min(text.find('"', i + 1), text.size() - 1);
            const int at = line;
            line += int(std::count(text.begin() + std::ptrdiff_t(i), text.begin() + std::ptrdiff_t(end), '\n'));
            add(text.substr(i, end + 1 - i), at);
            i = end + 1;
        } else if (c == '{' || c == '}' || c == '[' || c == ']') {
            add(std::string(1, c), line);
            ++i;
        } else {
            std::size_t end = i;
            while (end < text.size() && !std::isspace(static_cast<unsigned char>(text[end])) &&
                   std::string_view("{}[]\",#").find(text[end]) == std::string_view::npos)
                ++end;
            add(text.substr(i, end - i), line);
            i = end;
        }
    }
    return tokens;
}

// vtkVRMLImporter reports neither a file that is not VRML nor one cut short: it imports what it
// can, and the caller sees "no faces" or half a model. Both are told apart here first.
void check_structure(const std::string& label, const std::string& text, const Tokens& tokens) {
    if (text.rfind("#VRML V2.0", 0) != 0)
        throw Error(label + ": not a VRML 2.0 file (its first line must be \"#VRML V2.0 utf8\")");
    std::vector<std::size_t> open;
    for (std::size_t i = 0; i < tokens.text.size(); ++i) {
        const std::string& t = tokens.text[i];
        if (t == "{" || t == "[") open.push_back(i);
        if (t == "}" || t == "]") {
            if (open.empty() || tokens.text[open.back()] != (t == "}" ? "{" : "["))
                throw Error(label + ": line " + std::to_string(tokens.line[i]) + ": '" + t + "' closes nothing open");
            open.pop_back();
        }
    }
    if (!open.empty())
        throw Error(label + ": truncated: the '" + tokens.text[open.back()] + "' opened at line " +
                    std::to_string(tokens.line[open.back()]) + " is never closed");
}

// vtkVRMLImporter (VTK 9.1) reads texture coordinates but ignores ImageTexture nodes. The texture
// of each Shape is found here by scanning the file's tokens: Shapes come out as actors in file
// order, so the n-th Shape's url belongs to the n-th actor. DEF/USE of textures is followed.
std::vector<std::string> shape_texture_urls(const std::vector<std::string>& tokens) {
    std::vector<std::string> urls;
    std::map<std::string, std::string> defined;
    for (std::size_t i = 0; i < tokens.size(); ++i) {
        if (tokens[i] == "Shape") urls.emplace_back();
        if (urls.empty()) continue;
        if (tokens[i] == "ImageTexture") {
            std::string url;
            for (std::size_t j = i + 1, depth = 0; j < tokens.size(); ++j) {
                if (tokens[j] == "{" || tokens[j] == "[") ++depth;
                if (tokens[j] == "}" || tokens[j] == "]") {
                    if (--depth == 0) break;
                }
                if (tokens[j] == "url" && j + 1 < tokens.size()) {
                    std::size_t k = j + 1;
                    if (tokens[k] == "[" && k + 1 < tokens.size()) ++k;
                    if (tokens[k].size() >= 2 && tokens[k].front() == '"') url = tokens[k].substr(1, tokens[k].size() - 2);
                    break;
                }
            }
            urls.back() = url;
            if (i >= 2 && tokens[i - 2] == "DEF") defined[tokens[i - 1]] = url;
        }
        if (tokens[i] == "texture" && i + 2 < tokens.size() && tokens[i + 1] == "USE") {
            const auto found = defined.find(tokens[i + 2]);
            if (found != defined.end()) urls.back() = found->second;
        }
    }
    return urls;
}

}  // namespace

Scene import_vrml(const std::filesystem::path& path, const SceneLoadOptions& options, const glm::dmat4& correction) {
    const std::string label = path.string();
    std::ifstream in(path, std::ios::binary);
    const std::string text((std::istreambuf_iterator<char>(in)), {});
    const Tokens tokens = vrml_tokens(text);
    check_structure(label, text, tokens);
    // vtkVRMLImporter's parser crashes on some malformed files that pass check_structure (a field
    // its node does not have: "IndexedLineSet { head ... }"), beyond what a check short of a VRML
    // parser of our own foresees: it parses the file once where a crash is an error.
    try_in_child(
        [&] {
            vtkObject::GlobalWarningDisplayOff();
            vtkNew<vtkVRMLImporter> trial;
            trial->SetFileName(label.c_str());
            vtkNew<vtkRenderWindow> trial_window;
            trial->SetRenderWindow(trial_window);
            trial->Update();
        },
        path, label, "import VRML", "VTK's VRML parser");
    ErrorLog log;
    vtkNew<vtkCallbackCommand> on_error;
    on_error->SetCallback(&ErrorLog::record);
    on_error->SetClientData(&log);

    vtkNew<vtkVRMLImporter> importer;
    importer->AddObserver(vtkCommand::ErrorEvent, on_error);
    importer->AddObserver(vtkCommand::WarningEvent, on_error);
    importer->SetFileName(label.c_str());
    // The importer fills a renderer of a window it is given; the window never opens (nothing
    // renders), so this works headless.
    vtkNew<vtkRenderWindow> window;
    importer->SetRenderWindow(window);
    const QuietVtk quiet;
    importer->Update();
    if (!log.messages.empty()) throw Error(label + ": cannot import VRML: " + log.messages.front());

    Scene scene;
    scene.name = path.stem().string();
    vtkActorCollection* actors = importer->GetRenderer()->GetActors();
    actors->InitTraversal();
    int shape = 0;
    const std::vector<std::string> urls = shape_texture_urls(tokens.text);
    if (int(urls.size()) != actors->GetNumberOfItems() && !urls.empty())
        warn(label + ": " + std::to_string(urls.size()) + " Shapes but " + std::to_string(actors->GetNumberOfItems()) +
             " imported objects; textures are matched to objects in file order");
    while (vtkActor* actor = actors->GetNextActor()) {
        const std::string name = "shape " + std::to_string(++shape);
        vtkMapper* mapper = actor->GetMapper();
        if (!mapper) continue;
        mapper->Update();
        vtkPolyData* input = vtkPolyData::SafeDownCast(mapper->GetInputDataObject(0, 0));
        if (!input) continue;

        vtkNew<vtkMatrix4x4> actor_matrix;
        actor->GetMatrix(actor_matrix);
        Mesh mesh;
        try {
            mesh = mesh_of_polydata(input, correction * to_glm(actor_matrix), options.crease_angle_degrees);
        } catch (const Error& e) {
            throw Error(label + ": " + name + ": " + e.what());
        }
        mesh.name = name;
        if (mesh.indices.empty()) continue;

        Material material = material_of(actor->GetProperty(), name);
        const std::string url = shape - 1 < int(urls.size()) ? urls[shape - 1] : std::string();
        if (!url.empty() && !mesh.uvs.empty()) {
            const auto file = find_texture_file(path.parent_path(), url);
            if (file) {
                Texture texture;
                texture.path = *file;
                texture.kind = TextureKind::Color;
                texture.image = decode_texture_file(*file, TextureKind::Color);
                material.diffuse_texture = int(scene.textures.size());
                scene.textures.push_back(std::move(texture));
            } else {
                warn(label + ": texture '" + url + "' of " + name + " not found; using the material colour");
            }
        }
        if (!mesh.uvs.empty() && material.diffuse_texture >= 0) mesh.tangents = compute_tangents(mesh, material.uv_transform);
        mesh.material = int(scene.materials.size());
        scene.materials.push_back(std::move(material));
        scene.meshes.push_back(std::move(mesh));
    }
    if (scene.triangle_count() == 0) throw Error(label + ": the model has no faces");
    return scene;
}

}  // namespace ibl::detail
