// Checksums of input files for every output's provenance (docs/formats.md, "Common to every file").
#pragma once

#include <string>
#include <string_view>

namespace fbmr {

// SHA-256 (FIPS 180-4) of a file's bytes as 64 lowercase hex digits; IoError naming the file if
// it cannot be read.
std::string sha256OfFile(const std::string& path);
// SHA-256 of `bytes`, 64 lowercase hex digits.
std::string sha256OfBytes(std::string_view bytes);

}  // namespace fbmr
