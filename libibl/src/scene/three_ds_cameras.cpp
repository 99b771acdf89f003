#include "three_ds_cameras.hpp"

#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>
#include <utility>

namespace ibl::detail {

namespace {

// Chunk ids of the 3DS format: main > editor > named object > camera.
constexpr std::uint16_t main_chunk = 0x4D4D, editor_chunk = 0x3D3D, object_chunk = 0x4000, camera_chunk = 0x4700;

class ChunkReader {
public:
    explicit ChunkReader(std::vector<char> bytes) : bytes_(std::move(bytes)) {}

    std::vector<ThreeDsCamera> cameras() {
        walk(0, bytes_.size(), "");
        return std::move(cameras_);
    }

private:
    template <typename T>
    T read(std::size_t at) const {
        T value;
        std::memcpy(&value, bytes_.data() + at, sizeof(T));
        return value;
    }

    void walk(std::size_t at, std::size_t end, const std::string& object) {
        while (at + 6 <= end) {
            const auto id = read<std::uint16_t>(at);
            const std::size_t length = read<std::uint32_t>(at + 2), body = at + 6;
            if (length < 6 || length > end - at) return;  // truncated: the importer says so
            if (id == main_chunk || id == editor_chunk) {
                walk(body, at + length, object);
            } else if (id == object_chunk) {
                const void* nul = std::memchr(bytes_.data() + body, '\0', at + length - body);
                if (!nul) return;
                const std::string name(bytes_.data() + body, static_cast<const char*>(nul) - (bytes_.data() + body));
                walk(body + name.size() + 1, at + length, name);
            } else if (id == camera_chunk && length >= 6 + 8 * 4) {
                ThreeDsCamera camera;
                camera.name = object;
                camera.position = {read<float>(body), read<float>(body + 4), read<float>(body + 8)};
                camera.target = {read<float>(body + 12), read<float>(body + 16), read<float>(body + 20)};
                camera.bank_degrees = read<float>(body + 24);
                camera.lens_mm = read<float>(body + 28);
                cameras_.push_back(camera);
            }
            at += length;
        }
    }

    std::vector<char> bytes_;
    std::vector<ThreeDsCamera> cameras_;
};

}  // namespace

std::vector<ThreeDsCamera> read_3ds_cameras(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    return ChunkReader(std::move(bytes)).cameras();
}

}  // namespace ibl::detail
