#include "lzf.h"

namespace polyhedral_exploration {

// The LZF format: a control byte below 32 starts a run of (control + 1) literal bytes; any other
// control byte is a back reference of length (control >> 5) + 2 (a length field of 7 continues in
// the next byte) at distance ((control & 31) << 8 | next byte) + 1.
size_t lzfDecompress(const unsigned char* input, size_t input_size, unsigned char* output,
                     size_t output_size) {
  size_t in = 0, out = 0;
  while (in < input_size) {
    const unsigned int control = input[in++];
    if (control < 32) {
      const size_t run = control + 1;
      if (in + run > input_size || out + run > output_size) return 0;
      for (size_t i = 0; i < run; ++i) output[out++] = input[in++];
      continue;
    }
    size_t length = control >> 5;
    if (length == 7) {
      if (in >= input_size) return 0;
      length += input[in++];
    }
    length += 2;
    if (in >= input_size) return 0;
    const size_t distance = (((control & 31u) << 8) | input[in++]) + 1;
    if (distance > out || out + length > output_size) return 0;
    for (size_t i = 0; i < length; ++i, ++out) output[out] = output[out - distance];
  }
  return out;
}

}  // namespace polyhedral_exploration
