#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "ibl/error.hpp"
#include "ibl/file_hash.hpp"
#include "test_data.hpp"

namespace {

std::filesystem::path write_file(const std::filesystem::path& path, const std::string& bytes) {
    std::ofstream(path, std::ios::binary) << bytes;
    return path;
}

TEST(FileHash, KnownAnswers) {
    const auto dir = ibl::test::scratch_dir("file_hash_known");
    // FIPS 180-2 test vectors.
    EXPECT_EQ(ibl::sha256_file(write_file(dir / "empty", "")),
              "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
    EXPECT_EQ(ibl::sha256_file(write_file(dir / "abc", "abc")),
              "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
}

TEST(FileHash, FileLargerThanOneChunk) {
    // 3 MiB + 17 bytes crosses the reader's chunk boundaries; the digest is Python hashlib's.
    std::string bytes(3 * 1024 * 1024 + 17, '\0');
    for (std::size_t i = 0; i < bytes.size(); ++i) bytes[i] = char(i % 251);
    const auto dir = ibl::test::scratch_dir("file_hash_large");
    EXPECT_EQ(ibl::sha256_file(write_file(dir / "large.bin", bytes)),
              "fe2aaf82bfa2ffec207a0c6fa7ce7d4af268d67e2672fdaec675f3f9b65d0854");
}

TEST(FileHash, MissingFileNamesIt) {
    const auto missing = ibl::test::scratch_dir("file_hash_missing") / "no-such-probe.hdr";
    try {
        ibl::sha256_file(missing);
        FAIL() << "expected ibl::Error";
    } catch (const ibl::Error& e) {
        EXPECT_NE(std::string(e.what()).find("no-such-probe.hdr"), std::string::npos) << e.what();
    }
}

TEST(FileHash, DirectoryIsAnError) {
    const auto dir = ibl::test::scratch_dir("file_hash_dir");
    EXPECT_THROW(ibl::sha256_file(dir), ibl::Error);
}

}  // namespace
