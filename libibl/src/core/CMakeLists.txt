# Errors, the log, threads, images and their files, JSON fields, hashing, spherical harmonics,
# colour and bounds: what every other stage stands on.
ibl_stage(core
  PUBLIC_HEADERS error.hpp export.hpp log.hpp parallel.hpp image.hpp image_io.hpp color.hpp file_hash.hpp same_file.hpp spherical_harmonics.hpp bounds.hpp
  SOURCES
    child_trial.cpp
    error.cpp
    file_hash.cpp
    image.cpp
    image_input.cpp
    image_io.cpp
    json_field.cpp
    log.cpp
    parallel.cpp
    same_file.cpp
    spherical_harmonics.cpp
    temporary_file.cpp
    barycentric.hpp
    child_trial.hpp
    file_extension.hpp
    image_file_output.hpp
    image_input.hpp
    json_field.hpp
    parallel_for.hpp
    sampling.hpp
    temporary_file.hpp
  LINKS PkgConfig::OpenImageIO OpenSSL::Crypto Threads::Threads nlohmann_json::nlohmann_json)
