#include "ibl/file_hash.hpp"

#include <array>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <memory>
#include <vector>

#include <openssl/evp.h>

#include "ibl/error.hpp"

namespace ibl {

namespace {

struct DigestContextDeleter {
    void operator()(EVP_MD_CTX* context) const noexcept { EVP_MD_CTX_free(context); }
};

}  // namespace

std::string sha256_file(const std::filesystem::path& path) {
    if (std::error_code ignored; std::filesystem::is_directory(path, ignored))
        throw Error(path.string() + ": is a directory, not a file to hash");
    std::ifstream file(path, std::ios::binary);
    if (!file)
        throw Error(path.string() + ": cannot open for hashing: " + std::strerror(errno));

    std::unique_ptr<EVP_MD_CTX, DigestContextDeleter> context(EVP_MD_CTX_new());
    if (!context || EVP_DigestInit_ex(context.get(), EVP_sha256(), nullptr) != 1)
        throw Error(path.string() + ": cannot start a SHA-256 digest");

    // Probes run to hundreds of megabytes; stream them rather than read them whole.
    std::vector<char> chunk(1 << 20);
    while (file) {
        file.read(chunk.data(), std::streamsize(chunk.size()));
        const std::streamsize got = file.gcount();
        if (got > 0 && EVP_DigestUpdate(context.get(), chunk.data(), std::size_t(got)) != 1)
            throw Error(path.string() + ": SHA-256 digest failed");
    }
    if (file.bad()) throw Error(path.string() + ": read error while hashing");

    std::array<unsigned char, EVP_MAX_MD_SIZE> digest{};
    unsigned int length = 0;
    if (EVP_DigestFinal_ex(context.get(), digest.data(), &length) != 1)
        throw Error(path.string() + ": SHA-256 digest failed");

    static constexpr char hex[] = "0123456789abcdef";
    std::string text;
    text.reserve(2 * length);
    for (unsigned int i = 0; i < length; ++i) {
        text.push_back(hex[digest[i] >> 4]);
        text.push_back(hex[digest[i] & 0xf]);
    }
    return text;
}

}  // namespace ibl
