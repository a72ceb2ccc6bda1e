#include "polyhedral_exploration/core/depth_image.h"

#include <png.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <csetjmp>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <limits>
#include <memory>
#include <sstream>
#include <stdexcept>

#include "lzf.h"

namespace polyhedral_exploration {
namespace {

constexpr float kMissing = std::numeric_limits<float>::quiet_NaN();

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

// Decodes the 16-bit grey rows of an opened PNG into `counts`. Returns an empty string on
// success, else the reason. Kept free of objects with destructors: libpng reports errors by
// longjmp.
std::string decodeGrey16(FILE* file, int* width, int* height, std::vector<uint16_t>* counts) {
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
    return std::string("not a readable PNG file (corrupt or truncated: ") + libpng_message + ")";
  }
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
  if (w < 2 || h < 2 || w > 16384 || h > 16384) {
    png_destroy_read_struct(&png, &info, nullptr);
    return "unsupported image size";
  }
  png_set_swap(png);  // PNG stores 16-bit samples big-endian
  counts->resize(static_cast<size_t>(w) * h);
  for (png_uint_32 row = 0; row < h; ++row) {
    png_read_row(png, reinterpret_cast<png_bytep>(counts->data() + static_cast<size_t>(row) * w),
                 nullptr);
  }
  png_destroy_read_struct(&png, &info, nullptr);
  *width = static_cast<int>(w);
  *height = static_cast<int>(h);
  return "";
}

// ---------------------------------------------------------------------------------- PCD --------

struct PcdField {
  std::string name;
  int size = 0;
  char type = 'F';
  int count = 1;
  size_t offset = 0;  // byte offset inside one point (binary layout)
};

struct PcdHeader {
  std::vector<PcdField> fields;
  int width = 0;
  int height = 0;
  size_t points = 0;
  std::string data;
  size_t point_stride = 0;
};

PcdHeader parsePcdHeader(std::istream& in, const std::string& path) {
  PcdHeader header;
  std::string line;
  std::vector<std::string> sizes, types, counts;
  bool have_points = false;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream words(line);
    std::string key;
    words >> key;
    std::vector<std::string> values;
    for (std::string word; words >> word;) values.push_back(word);
    if (key == "FIELDS") {
      for (const auto& name : values) header.fields.push_back(PcdField{name});
    } else if (key == "SIZE") {
      sizes = values;
    } else if (key == "TYPE") {
      types = values;
    } else if (key == "COUNT") {
      counts = values;
    } else if (key == "WIDTH" && !values.empty()) {
      header.width = std::atoi(values[0].c_str());
    } else if (key == "HEIGHT" && !values.empty()) {
      header.height = std::atoi(values[0].c_str());
    } else if (key == "POINTS" && !values.empty()) {
      header.points = std::strtoull(values[0].c_str(), nullptr, 10);
      have_points = true;
    } else if (key == "DATA" && !values.empty()) {
      header.data = values[0];
      break;
    }
  }
  if (header.data.empty()) throw fileError(path, "not a PCD file (no DATA line)");
  if (header.fields.empty() || sizes.size() != header.fields.size() ||
      types.size() != header.fields.size()) {
    throw fileError(path, "malformed PCD header (FIELDS, SIZE and TYPE disagree)");
  }
  for (size_t i = 0; i < header.fields.size(); ++i) {
    PcdField& field = header.fields[i];
    field.size = std::atoi(sizes[i].c_str());
    field.type = types[i].empty() ? '?' : types[i][0];
    field.count = counts.size() == header.fields.size() ? std::atoi(counts[i].c_str()) : 1;
    if (field.size <= 0 || field.count <= 0) throw fileError(path, "malformed PCD field sizes");
    field.offset = header.point_stride;
    header.point_stride += static_cast<size_t>(field.size) * field.count;
  }
  if (!have_points) header.points = static_cast<size_t>(header.width) * header.height;
  return header;
}

const PcdField& requireFloatField(const PcdHeader& header, const std::string& name,
                                  const std::string& path) {
  for (const auto& field : header.fields) {
    if (field.name == name) {
      if (field.type != 'F' || (field.size != 4 && field.size != 8)) {
        throw fileError(path, "PCD field '" + name + "' is not a float");
      }
      return field;
    }
  }
  throw fileError(path, "PCD file has no field '" + name + "'");
}

double readFloat(const unsigned char* bytes, int size) {
  if (size == 4) {
    float value;
    std::memcpy(&value, bytes, 4);
    return value;
  }
  double value;
  std::memcpy(&value, bytes, 8);
  return value;
}

}  // namespace

DepthImage readTumDepthPng(const std::string& path, double depth_scale) {
  if (!(depth_scale > 0.0) || !std::isfinite(depth_scale)) {
    throw std::invalid_argument("depth scale must be a positive number of counts per metre");
  }
  std::unique_ptr<FILE, FileCloser> file(std::fopen(path.c_str(), "rb"));
  if (!file) throw fileError(path, std::strerror(errno));
  unsigned char signature[8] = {0};
  if (std::fread(signature, 1, 8, file.get()) != 8 || png_sig_cmp(signature, 0, 8) != 0) {
    throw fileError(path, "not a PNG file");
  }
  std::rewind(file.get());
  int width = 0, height = 0;
  std::vector<uint16_t> counts;
  const std::string error = decodeGrey16(file.get(), &width, &height, &counts);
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
  std::vector<uint16_t> counts(depth.depth_m.size());
  for (size_t i = 0; i < counts.size(); ++i) {
    const double value = std::round(depth.depth_m[i] * depth_scale);
    counts[i] =
        std::isfinite(value) && value > 0 && value < 65536 ? static_cast<uint16_t>(value) : 0;
  }
  std::unique_ptr<FILE, FileCloser> file(std::fopen(path.c_str(), "wb"));
  if (!file) throw fileError(path, std::strerror(errno));
  static thread_local char libpng_message[128];
  png_structp png =
      png_create_write_struct(PNG_LIBPNG_VER_STRING, libpng_message, pngError, pngWarning);
  png_infop info = png == nullptr ? nullptr : png_create_info_struct(png);
  if (png == nullptr || info == nullptr || setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    throw fileError(path, "PNG encoding failed");
  }
  png_init_io(png, file.get());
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
}

OrganizedCloud readOrganizedPcd(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw fileError(path, std::strerror(errno));
  const PcdHeader header = parsePcdHeader(in, path);
  const PcdField& fx = requireFloatField(header, "x", path);
  const PcdField& fy = requireFloatField(header, "y", path);
  const PcdField& fz = requireFloatField(header, "z", path);
  if (header.height <= 1 || header.width <= 1) {
    throw fileError(path, "the cloud is not organized (width " + std::to_string(header.width) +
                              ", height " + std::to_string(header.height) + ")");
  }
  const size_t n = static_cast<size_t>(header.width) * header.height;
  if (header.points != n) throw fileError(path, "POINTS differs from WIDTH * HEIGHT");

  OrganizedCloud cloud;
  cloud.width = header.width;
  cloud.height = header.height;
  cloud.points_camera.resize(n);

  if (header.data == "ascii") {
    std::vector<size_t> column_of(3);  // column of x, y, z in a text line
    size_t column = 0;
    for (const auto& field : header.fields) {
      if (&field == &fx) column_of[0] = column;
      if (&field == &fy) column_of[1] = column;
      if (&field == &fz) column_of[2] = column;
      column += field.count;
    }
    std::string line;
    size_t i = 0;
    while (i < n && std::getline(in, line)) {
      if (line.empty()) continue;
      std::istringstream words(line);
      std::vector<std::string> tokens;
      for (std::string token; words >> token;) tokens.push_back(token);
      if (tokens.size() < column) throw fileError(path, "short line in ascii PCD data");
      for (int axis = 0; axis < 3; ++axis) {
        cloud.points_camera[i][axis] = std::strtof(tokens[column_of[axis]].c_str(), nullptr);
      }
      ++i;
    }
    if (i != n) throw fileError(path, "ascii PCD data ends after " + std::to_string(i) + " points");
    return cloud;
  }

  std::vector<unsigned char> bytes;
  if (header.data == "binary") {
    bytes.resize(n * header.point_stride);
    in.read(reinterpret_cast<char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
    if (static_cast<size_t>(in.gcount()) != bytes.size()) throw fileError(path, "truncated PCD");
    for (size_t i = 0; i < n; ++i) {
      const unsigned char* point = bytes.data() + i * header.point_stride;
      cloud.points_camera[i] =
          Eigen::Vector3f(static_cast<float>(readFloat(point + fx.offset, fx.size)),
                          static_cast<float>(readFloat(point + fy.offset, fy.size)),
                          static_cast<float>(readFloat(point + fz.offset, fz.size)));
    }
    return cloud;
  }
  if (header.data == "binary_compressed") {
    uint32_t sizes[2] = {0, 0};  // compressed, uncompressed
    in.read(reinterpret_cast<char*>(sizes), sizeof(sizes));
    if (!in) throw fileError(path, "truncated PCD");
    if (sizes[1] != n * header.point_stride) {
      throw fileError(path, "binary_compressed PCD has the wrong uncompressed size");
    }
    std::vector<unsigned char> compressed(sizes[0]);
    in.read(reinterpret_cast<char*>(compressed.data()), sizes[0]);
    if (static_cast<size_t>(in.gcount()) != sizes[0]) throw fileError(path, "truncated PCD");
    bytes.resize(sizes[1]);
    if (lzfDecompress(compressed.data(), compressed.size(), bytes.data(), bytes.size()) !=
        bytes.size()) {
      throw fileError(path, "corrupt binary_compressed PCD data");
    }
    // Compressed PCD data is stored field by field: all x, then all y, ...
    std::vector<size_t> field_start;
    size_t start = 0;
    for (const auto& field : header.fields) {
      field_start.push_back(start);
      start += n * field.size * field.count;
    }
    auto index_of = [&](const PcdField& f) {
      return static_cast<size_t>(&f - header.fields.data());
    };
    const size_t sx = field_start[index_of(fx)], sy = field_start[index_of(fy)],
                 sz = field_start[index_of(fz)];
    for (size_t i = 0; i < n; ++i) {
      cloud.points_camera[i] = Eigen::Vector3f(
          static_cast<float>(readFloat(&bytes[sx + i * fx.size * fx.count], fx.size)),
          static_cast<float>(readFloat(&bytes[sy + i * fy.size * fy.count], fy.size)),
          static_cast<float>(readFloat(&bytes[sz + i * fz.size * fz.count], fz.size)));
    }
    return cloud;
  }
  throw fileError(path, "unknown PCD DATA type '" + header.data + "'");
}

void writeOrganizedPcd(const std::string& path, const OrganizedCloud& cloud) {
  std::ofstream out(path, std::ios::binary);
  if (!out) throw fileError(path, std::strerror(errno));
  const size_t n = static_cast<size_t>(cloud.width) * cloud.height;
  out << "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\n"
         "TYPE F F F\nCOUNT 1 1 1\nWIDTH "
      << cloud.width << "\nHEIGHT " << cloud.height << "\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " << n
      << "\nDATA binary\n";
  for (size_t i = 0; i < n; ++i) {
    out.write(reinterpret_cast<const char*>(cloud.points_camera[i].data()), 3 * sizeof(float));
  }
  if (!out) throw fileError(path, "write failed");
}

DepthImage depthImageFromCloud(const OrganizedCloud& cloud, const PinholeIntrinsics& intrinsics,
                               const CloudCheckConfig& config) {
  const size_t n = static_cast<size_t>(cloud.width) * cloud.height;
  if (cloud.width <= 1 || cloud.height <= 1 || cloud.points_camera.size() != n) {
    throw std::invalid_argument("the cloud is not organized (width " + std::to_string(cloud.width) +
                                ", height " + std::to_string(cloud.height) + ", " +
                                std::to_string(cloud.points_camera.size()) + " points)");
  }
  intrinsics.validate(cloud.width, cloud.height);
  DepthImage image;
  image.width = cloud.width;
  image.height = cloud.height;
  image.depth_m.assign(n, kMissing);
  size_t valid = 0, off_ray = 0;
  std::vector<std::array<uint32_t, 3>> keys;
  keys.reserve(n);
  for (int v = 0; v < cloud.height; ++v) {
    for (int u = 0; u < cloud.width; ++u) {
      const size_t i = static_cast<size_t>(v) * cloud.width + u;
      const Eigen::Vector3f& p = cloud.points_camera[i];
      if (!p.allFinite() || p.z() <= 0.0f) continue;  // NaN, zero or behind the camera: missing
      ++valid;
      const Eigen::Vector2d pixel = intrinsics.project(p);
      if (std::abs(pixel.x() - u) > config.max_reprojection_error_px ||
          std::abs(pixel.y() - v) > config.max_reprojection_error_px) {
        ++off_ray;
      }
      std::array<uint32_t, 3> key;
      std::memcpy(key.data(), p.data(), sizeof(key));
      keys.push_back(key);
      image.depth_m[i] = p.z();
    }
  }
  if (valid == 0) return image;  // an empty frame is reported by the scan preparation
  std::sort(keys.begin(), keys.end());
  size_t duplicates = 0;
  for (size_t i = 0; i < keys.size();) {
    size_t j = i + 1;
    while (j < keys.size() && keys[j] == keys[i]) ++j;
    if (j - i > 1) duplicates += j - i;
    i = j;
  }
  if (duplicates > config.max_duplicate_fraction * valid) {
    std::ostringstream message;
    message << "unusable frame: " << duplicates << " of " << valid
            << " valid points share their coordinates with another point (thesis 5.4.1)";
    throw std::invalid_argument(message.str());
  }
  if (off_ray > config.max_off_ray_fraction * valid) {
    std::ostringstream message;
    message << "the cloud does not match the camera intrinsics: " << off_ray << " of " << valid
            << " valid points project more than " << config.max_reprojection_error_px
            << " px from their pixel (wrong CameraInfo, or an unorganized cloud?)";
    throw std::invalid_argument(message.str());
  }
  return image;
}

}  // namespace polyhedral_exploration
