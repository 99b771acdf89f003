#pragma once
// Internal: running third-party code on an untrusted file once where its crash cannot take the
// caller down.
#include <filesystem>
#include <functional>
#include <string>

namespace ibl::detail {

/// Runs `work` on `file` in a child process (fork) and waits for it at most 30 s plus a second a
/// megabyte of the file. Throws ibl::Error
/// "<label>: cannot <what>: <who> crashed on it (signal N) ...", "... failed on it (exit status
/// N) ..." or "... did not finish within N s ..." where the child died by a signal, its runtime
/// ended it (a sanitizer's report, a refused allocation) or it ran too long (it is then killed); returns where it
/// finished, or where no child could be made (the caller then does the work unguarded). The
/// child only computes: it must not write files, and it leaves through _exit, with the default
/// handlers for the signals a crash raises (so a sanitizer's or fuzzer's handler in the caller
/// does not report the child's crash as the caller's). Used before importers whose parsers
/// crash or loop on some malformed files (Assimp 5.2, VTK 9.1's VRML importer: fuzz_scene
/// found both), which the caller then runs itself on the file they survived.
void try_in_child(const std::function<void()>& work, const std::filesystem::path& file, const std::string& label,
                  const std::string& what, const std::string& who);

}  // namespace ibl::detail
