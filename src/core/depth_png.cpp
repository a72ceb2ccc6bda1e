#include "polyhedral_exploration/core/depth_png.h"

#include <png.h>

#include <cerrno>
#include <cmath>
#include <csetjmp>
#include <cstdio>
#include <cstring>
#include <memory>
#include <stdexcept>

#include "polyhedral_exploration/core/atomic_file.h"
#include "polyhedral_exploration/core/value_check.h"

namespace polyhedral_exploration {
namespace {

constexpr float kMissing = std::numeric_limits<float>::quiet_NaN();
// Deflate cannot compress more than about 1032:1; a file's image data can therefore not hold more
// raw bytes than this many times the file's size.
constexpr uint64_t kMaxDeflateRatio = 1032;

std::runtime_error fileError(const std::string& path, const std::string& reason) {
  return std::runtime_error(path + ": " + reason);
}

struct FileCloser {
  void operator()(FILE* file) const { std::fclose(file); }
};

// libpng's default handlers print to stderr; ours keep quiet (the caller reports one line) and
// leave the message for the error path.
void pngError(png_structp png, png_const_charp message) {
  auto* buffer = static_cast<char*>(png_get_error_ptr(png));
  std::snprintf(buffer, 128, "%s", message);
  png_longjmp(png, 1);
}
void pngWarning(png_structp, png_const_charp) {}

// Decodes the 16-bit grey rows of an opened PNG of `file_bytes` bytes into `counts`. Returns an
// empty string on success, else the reason. Kept free of objects with destructors between setjmp
// and the end: libpng reports errors by longjmp.
std::string decodeGrey16(FILE* file, uint64_t file_bytes, int* width, int* height,
                         std::vector<uint16_t>* counts) {
  static thread_local char libpng_message[128];
  libpng_message[0] = '\0';
  png_structp png =
      png_create_read_struct(PNG_LIBPNG_VER_STRING, libpng_message, pngError, pngWarning);
  if (png == nullptr) return "libpng could not start";
  png_infop info = png_create_info_struct(png);
  if (info == nullptr) {
    png_destroy_read_struct(&png, nullptr, nullptr);
    return "libpng could not start";
  }
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_read_struct(&png, &info, nullptr);
    return std::string("cannot decode the PNG (libpng: ") + libpng_message + ")";
  }
  png_set_user_limits(png, kMaxDepthImageSide, kMaxDepthImageSide);
  png_set_chunk_malloc_max(png, 1 << 20);  // ancillary chunks (text, profiles): 1 MB at most
  png_init_io(png, file);
  png_read_info(png, info);
  const png_uint_32 w = png_get_image_width(png, info);
  const png_uint_32 h = png_get_image_height(png, info);
  const int bit_depth = png_get_bit_depth(png, info);
  const int color_type = png_get_color_type(png, info);
  if (color_type != PNG_COLOR_TYPE_GRAY || bit_depth != 16) {
    png_destroy_read_struct(&png, &info, nullptr);
    return "a depth PNG must be 16-bit greyscale, this one has bit depth " +
           std::to_string(bit_depth) + " and colour type " + std::to_string(color_type);
  }
  if (w < 2 || h < 2) {
    png_destroy_read_struct(&png, &info, nullptr);
    return "the image is " + std::to_string(w) + "x" + std::to_string(h) +
           " pixels; a depth image needs at least 2x2";
  }
  const uint64_t raw_bytes = static_cast<uint64_t>(h) * (1 + 2 * static_cast<uint64_t>(w));
  if (raw_bytes > kMaxDeflateRatio * file_bytes) {
    png_destroy_read_struct(&png, &info, nullptr);
    return "the header claims " + std::to_string(w) + "x" + std::to_string(h) +
           " pixels, more than the file's " + std::to_string(file_bytes) + " bytes can hold";
  }
  png_set_swap(png);  // PNG stores 16-bit samples big-endian
  const int passes = png_set_interlace_handling(png);
  png_read_update_info(png, info);
  if (passes > 1) {
    // Adam7: every pass adds pixels to rows read before, so all rows are needed at once.
    counts->assign(static_cast<size_t>(w) * h, 0);
    for (int pass = 0; pass < passes; ++pass) {
      for (png_uint_32 row = 0; row < h; ++row) {
        png_read_row(png,
                     reinterpret_cast<png_bytep>(counts->data() + static_cast<size_t>(row) * w),
                     nullptr);
      }
    }
  } else {
    // Row by row: a file that ends early fails before the whole image is allocated.
    counts->clear();
    for (png_uint_32 row = 0; row < h; ++row) {
      counts->resize(static_cast<size_t>(row + 1) * w);
      png_read_row(png, reinterpret_cast<png_bytep>(counts->data() + static_cast<size_t>(row) * w),
                   nullptr);
    }
  }
  png_read_end(png, nullptr);
  png_destroy_read_struct(&png, &info, nullptr);
  *width = static_cast<int>(w);
  *height = static_cast<int>(h);
  return "";
}

void writeToStream(png_structp png, png_bytep data, png_size_t length) {
  auto* out = static_cast<std::ostream*>(png_get_io_ptr(png));
  out->write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(length));
}
void flushStream(png_structp png) { static_cast<std::ostream*>(png_get_io_ptr(png))->flush(); }

}  // namespace

DepthImage readTumDepthPng(const std::string& path, double depth_scale) {
  requireInRange("depth_scale", depth_scale, kDepthScaleRange, "counts/m");
  std::unique_ptr<FILE, FileCloser> file(std::fopen(path.c_str(), "rb"));
  if (!file) throw fileError(path, std::strerror(errno));
  unsigned char signature[8] = {0};
  if (std::fread(signature, 1, 8, file.get()) != 8 || png_sig_cmp(signature, 0, 8) != 0) {
    throw fileError(path, "not a PNG file");
  }
  if (std::fseek(file.get(), 0, SEEK_END) != 0) throw fileError(path, "cannot seek");
  const long file_bytes = std::ftell(file.get());
  if (file_bytes < 0) throw fileError(path, "cannot tell its size");
  std::rewind(file.get());
  int width = 0, height = 0;
  std::vector<uint16_t> counts;
  const std::string error =
      decodeGrey16(file.get(), static_cast<uint64_t>(file_bytes), &width, &height, &counts);
  if (!error.empty()) throw fileError(path, error);

  DepthImage image;
  image.width = width;
  image.height = height;
  image.depth_m.resize(counts.size());
  const float metres_per_count = static_cast<float>(1.0 / depth_scale);
  for (size_t i = 0; i < counts.size(); ++i) {
    image.depth_m[i] = counts[i] == 0 ? kMissing : counts[i] * metres_per_count;
  }
  return image;
}

void writeTumDepthPng(const std::string& path, const DepthImage& depth, double depth_scale) {
  requireInRange("depth_scale", depth_scale, kDepthScaleRange, "counts/m");
  if (depth.width < 1 || depth.height < 1 ||
      depth.depth_m.size() != static_cast<size_t>(depth.width) * depth.height) {
    throw fileError(path, "the depth image is empty or inconsistent");
  }
  std::vector<uint16_t> counts(depth.depth_m.size());
  for (size_t i = 0; i < counts.size(); ++i) {
    const double value = std::round(depth.depth_m[i] * depth_scale);
    counts[i] =
        std::isfinite(value) && value > 0 && value < 65536 ? static_cast<uint16_t>(value) : 0;
  }
  AtomicFile file(path);
  static thread_local char libpng_message[128];
  png_structp png =
      png_create_write_struct(PNG_LIBPNG_VER_STRING, libpng_message, pngError, pngWarning);
  png_infop info = png == nullptr ? nullptr : png_create_info_struct(png);
  if (png == nullptr || info == nullptr || setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    throw fileError(path, "PNG encoding failed");
  }
  png_set_write_fn(png, &file.stream(), writeToStream, flushStream);
  png_set_IHDR(png, info, depth.width, depth.height, 16, PNG_COLOR_TYPE_GRAY, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  png_set_swap(png);
  for (int row = 0; row < depth.height; ++row) {
    png_write_row(
        png, reinterpret_cast<png_bytep>(counts.data() + static_cast<size_t>(row) * depth.width));
  }
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  file.commit();
}

}  // namespace polyhedral_exploration
