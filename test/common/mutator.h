// Deterministic mutations of valid inputs, for the fuzz tests: what a coverage-guided fuzzer would
// try first (bit flips, boundary values, truncation, duplication, numbers swapped in text
// headers), from a fixed seed so that every run tries the same inputs.
#pragma once

#include <cctype>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

namespace polyhedral_exploration {
namespace testing {

class Mutator {
 public:
  explicit Mutator(uint32_t seed) : rng_(seed) {}

  // `input` with 1 to 3 mutations; positions fall in the first `header_bytes` bytes (where the
  // sizes and types of a format live) with probability 0.7 when header_bytes > 0.
  std::string mutate(const std::string& input, size_t header_bytes = 0) {
    std::string out = input;
    const int count = 1 + static_cast<int>(below(3));
    for (int i = 0; i < count; ++i) mutateOnce(&out, header_bytes);
    return out;
  }

  uint64_t below(uint64_t n) {
    return n == 0 ? 0 : std::uniform_int_distribution<uint64_t>(0, n - 1)(rng_);
  }
  std::mt19937& rng() { return rng_; }

  // Numbers that break sizes and ranges, as text.
  static const std::vector<std::string>& hostileNumbers() {
    static const std::vector<std::string> numbers = {"0",
                                                     "-1",
                                                     "1",
                                                     "2",
                                                     "3",
                                                     "65535",
                                                     "65536",
                                                     "2147483647",
                                                     "2147483648",
                                                     "4294967295",
                                                     "4294967296",
                                                     "18446744073709551615",
                                                     "99999999999999999999",
                                                     "1e300",
                                                     "-1e300",
                                                     "nan",
                                                     "-nan",
                                                     "inf",
                                                     "-inf",
                                                     "1e-300",
                                                     "0x10",
                                                     "abc",
                                                     "",
                                                     "1.5",
                                                     "-0",
                                                     "4096",
                                                     "4097"};
    return numbers;
  }

 private:
  size_t position(const std::string& s, size_t header_bytes) {
    if (s.empty()) return 0;
    if (header_bytes > 0 && below(10) < 7) return below(std::min(header_bytes, s.size()));
    return below(s.size());
  }

  void mutateOnce(std::string* s, size_t header_bytes) {
    static const unsigned char kBytes[] = {0x00, 0xff, 0x7f, 0x80, 0x01, 0xfe};
    switch (below(8)) {
      case 0:  // flip a bit
        if (!s->empty()) (*s)[position(*s, header_bytes)] ^= static_cast<char>(1 << below(8));
        break;
      case 1: {  // 1, 2, 4 or 8 bytes set to a boundary value
        const size_t at = position(*s, header_bytes), width = size_t{1} << below(4);
        const char value = static_cast<char>(kBytes[below(sizeof(kBytes))]);
        for (size_t k = 0; k < width && at + k < s->size(); ++k) (*s)[at + k] = value;
        break;
      }
      case 2:  // truncate
        s->resize(below(s->size() + 1));
        break;
      case 3: {  // delete a range
        const size_t at = position(*s, header_bytes);
        s->erase(at, std::min<size_t>(1 + below(64), s->size() - at));
        break;
      }
      case 4: {  // insert random bytes
        const size_t at = position(*s, header_bytes);
        std::string bytes(1 + below(16), '\0');
        for (char& c : bytes) c = static_cast<char>(below(256));
        s->insert(at, bytes);
        break;
      }
      case 5: {  // duplicate a range
        if (s->empty()) break;
        const size_t at = below(s->size());
        const std::string chunk = s->substr(at, 1 + below(256));
        s->insert(position(*s, header_bytes), chunk);
        break;
      }
      default: {  // a number in the text replaced by a hostile one
        std::vector<std::pair<size_t, size_t>> numbers;  // (start, length) of digit runs
        const size_t end = header_bytes > 0 ? std::min(header_bytes, s->size()) : s->size();
        for (size_t i = 0; i < end;) {
          if (std::isdigit(static_cast<unsigned char>((*s)[i])) || (*s)[i] == '-') {
            size_t j = i + 1;
            while (j < end && (std::isalnum(static_cast<unsigned char>((*s)[j])) ||
                               (*s)[j] == '.' || (*s)[j] == '-' || (*s)[j] == '+')) {
              ++j;
            }
            numbers.emplace_back(i, j - i);
            i = j;
          } else {
            ++i;
          }
        }
        if (numbers.empty()) break;
        const auto& pick = numbers[below(numbers.size())];
        const auto& hostile = hostileNumbers();
        s->replace(pick.first, pick.second, hostile[below(hostile.size())]);
        break;
      }
    }
  }

  std::mt19937 rng_;
};

}  // namespace testing
}  // namespace polyhedral_exploration
