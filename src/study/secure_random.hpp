#pragma once

#include <cstddef>
#include <string>

namespace lasyn {

// `bytes` bytes from the operating system's cryptographic random source (getrandom), as
// lowercase hex. Session tokens and video ids come from here, not from the study's seeded
// generator: a seed written in a design file must not let anyone predict them.
std::string secure_random_hex(std::size_t bytes);

}  // namespace lasyn
