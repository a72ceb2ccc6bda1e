// LZF decompression, as used by PCD's binary_compressed data.
#pragma once

#include <cstddef>

namespace polyhedral_exploration {

// Decompresses LZF data into `output` (capacity `output_size`). Returns the number of bytes
// written, or 0 when the input is corrupt or does not fit.
size_t lzfDecompress(const unsigned char* input, size_t input_size, unsigned char* output,
                     size_t output_size);

}  // namespace polyhedral_exploration
