#include "polyhedral_exploration/core/pcd_io.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "lzf.h"
#include "polyhedral_exploration/core/atomic_file.h"

namespace polyhedral_exploration {
namespace {

constexpr int kMaxFields = 256;
constexpr int64_t kMaxFieldCount = 4096;  // values of one field in a point (PCL's histograms)
// LZF emits at least 3 bytes for every 264 bytes it restores (its longest back reference): data
// that decompresses to more than this many times its compressed size is corrupt.
constexpr uint64_t kMaxLzfRatio = 100;

std::runtime_error fileError(const std::string& path, const std::string& reason) {
  return std::runtime_error(path + ": " + reason);
}

struct PcdField {
  std::string name;
  int size = 0;
  char type = 'F';
  int count = 1;
  uint64_t offset = 0;  // byte offset inside one point (binary layout)
};

struct PcdHeader {
  std::vector<PcdField> fields;
  int width = 0;
  int height = 0;
  uint64_t points = 0;
  bool have_points = false;
  std::string data;
  uint64_t point_stride = 0;  // bytes per point
  uint64_t columns = 0;       // values per point (ascii)
};

// The header up to and including its DATA line; `in` is left at the first byte of data. Every
// number is checked for its range; sizes for overflow.
PcdHeader parsePcdHeader(std::istream& in, const std::string& path) {
  PcdHeader header;
  std::string line;
  std::vector<std::string> sizes, types, counts;
  auto integer = [&path](const std::string& key, const std::vector<std::string>& values,
                         int64_t min, int64_t max) {
    if (values.size() != 1) throw fileError(path, "PCD header line " + key + " needs one value");
    try {
      return parseInteger("PCD " + key, values[0], min, max);
    } catch (const std::invalid_argument& error) {
      throw fileError(path, error.what());
    }
  };
  constexpr size_t kMaxHeaderLine = 1 << 16;
  int lines = 0;
  while (std::getline(in, line)) {
    if (line.size() > kMaxHeaderLine || ++lines > 1000) throw fileError(path, "not a PCD header");
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line[0] == '#') continue;
    std::istringstream words(line);
    std::string key;
    words >> key;
    std::vector<std::string> values;
    for (std::string word; words >> word;) values.push_back(word);
    if (values.size() > static_cast<size_t>(kMaxFields)) {
      throw fileError(path, "PCD header line " + key + " has more than 256 values");
    }
    if (key == "FIELDS") {
      for (const auto& name : values) header.fields.push_back(PcdField{name});
    } else if (key == "SIZE") {
      sizes = values;
    } else if (key == "TYPE") {
      types = values;
    } else if (key == "COUNT") {
      counts = values;
    } else if (key == "WIDTH") {
      header.width = static_cast<int>(integer(key, values, 0, kMaxDepthImageSide));
    } else if (key == "HEIGHT") {
      header.height = static_cast<int>(integer(key, values, 0, kMaxDepthImageSide));
    } else if (key == "POINTS") {
      header.points = static_cast<uint64_t>(
          integer(key, values, 0, static_cast<int64_t>(kMaxDepthImageSide) * kMaxDepthImageSide));
      header.have_points = true;
    } else if (key == "DATA") {
      if (values.size() != 1) throw fileError(path, "PCD header line DATA needs one value");
      header.data = values[0];
      break;
    }
  }
  if (header.data.empty()) throw fileError(path, "not a PCD file (no DATA line)");
  if (header.fields.empty() || sizes.size() != header.fields.size() ||
      types.size() != header.fields.size() ||
      (!counts.empty() && counts.size() != header.fields.size())) {
    throw fileError(path, "malformed PCD header (FIELDS, SIZE, TYPE and COUNT disagree)");
  }
  for (size_t i = 0; i < header.fields.size(); ++i) {
    PcdField& field = header.fields[i];
    field.size = static_cast<int>(integer("SIZE", {sizes[i]}, 1, 8));
    if (field.size != 1 && field.size != 2 && field.size != 4 && field.size != 8) {
      throw fileError(
          path, "PCD field '" + field.name + "' has SIZE " + sizes[i] + "; allowed: 1, 2, 4 or 8");
    }
    if (types[i] != "F" && types[i] != "I" && types[i] != "U") {
      throw fileError(path, "PCD field '" + field.name + "' has TYPE '" + types[i].substr(0, 8) +
                                "'; allowed: F, I or U");
    }
    field.type = types[i][0];
    field.count =
        counts.empty() ? 1 : static_cast<int>(integer("COUNT", {counts[i]}, 1, kMaxFieldCount));
    field.offset = header.point_stride;
    header.point_stride += static_cast<uint64_t>(field.size) * field.count;
    header.columns += field.count;
  }
  return header;
}

const PcdField& requireFloatField(const PcdHeader& header, const std::string& name,
                                  const std::string& path) {
  for (const auto& field : header.fields) {
    if (field.name == name) {
      if (field.type != 'F' || (field.size != 4 && field.size != 8)) {
        throw fileError(path, "PCD field '" + name + "' is not a float (TYPE F, SIZE 4 or 8)");
      }
      return field;
    }
  }
  throw fileError(path, "PCD file has no field '" + name + "'");
}

float readFloat(const unsigned char* bytes, int size) {
  if (size == 4) {
    float value;
    std::memcpy(&value, bytes, 4);
    return value;
  }
  double value;
  std::memcpy(&value, bytes, 8);
  return static_cast<float>(value);
}

}  // namespace

OrganizedCloud readOrganizedPcd(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw fileError(path, std::strerror(errno));
  const PcdHeader header = parsePcdHeader(in, path);
  const PcdField& fx = requireFloatField(header, "x", path);
  const PcdField& fy = requireFloatField(header, "y", path);
  const PcdField& fz = requireFloatField(header, "z", path);
  if (header.height < 2 || header.width < 2) {
    throw fileError(path, "the cloud is not organized (width " + std::to_string(header.width) +
                              ", height " + std::to_string(header.height) +
                              "; both must be at least 2)");
  }
  const uint64_t n = static_cast<uint64_t>(header.width) * header.height;
  if (header.have_points && header.points != n) {
    throw fileError(path, "POINTS " + std::to_string(header.points) +
                              " differs from WIDTH x HEIGHT " + std::to_string(n));
  }
  // The bytes after the header: every size below is checked against them before allocating.
  const std::streampos data_start = in.tellg();
  in.seekg(0, std::ios::end);
  const std::streampos file_end = in.tellg();
  in.seekg(data_start);
  if (data_start < 0 || file_end < data_start) throw fileError(path, "cannot read the PCD data");
  const uint64_t remaining = static_cast<uint64_t>(file_end - data_start);

  OrganizedCloud cloud;
  cloud.width = header.width;
  cloud.height = header.height;

  if (header.data == "ascii") {
    // Each value takes at least one character and one separator.
    if (n * 2 * header.columns > remaining) {
      throw fileError(path, "ascii PCD data of " + std::to_string(remaining) +
                                " bytes cannot hold the " + std::to_string(n) +
                                " points of its header");
    }
    cloud.points_camera.resize(n);
    uint64_t column_of[3] = {0, 0, 0};  // column of x, y, z in a text line
    uint64_t column = 0;
    for (const auto& field : header.fields) {
      if (&field == &fx) column_of[0] = column;
      if (&field == &fy) column_of[1] = column;
      if (&field == &fz) column_of[2] = column;
      column += field.count;
    }
    std::string line;
    uint64_t i = 0;
    std::vector<std::string> tokens;
    while (i < n && std::getline(in, line)) {
      if (line.empty() || line == "\r") continue;
      std::istringstream words(line);
      tokens.clear();
      for (std::string token; words >> token;) tokens.push_back(token);
      if (tokens.size() != header.columns) {
        throw fileError(path, "ascii PCD point " + std::to_string(i) + " has " +
                                  std::to_string(tokens.size()) + " values, its header " +
                                  std::to_string(header.columns));
      }
      for (int axis = 0; axis < 3; ++axis) {
        const std::string& token = tokens[column_of[axis]];
        char* end = nullptr;
        const float value = std::strtof(token.c_str(), &end);
        if (end == token.c_str() || *end != '\0') {  // nan and inf are missing data
          throw fileError(path, "ascii PCD point " + std::to_string(i) + " has a coordinate '" +
                                    token.substr(0, 20) + "' that is not a number");
        }
        cloud.points_camera[i][axis] = value;
      }
      ++i;
    }
    if (i != n) {
      throw fileError(path, "ascii PCD data ends after " + std::to_string(i) + " of " +
                                std::to_string(n) + " points");
    }
    return cloud;
  }

  const uint64_t data_bytes = n * header.point_stride;
  std::vector<unsigned char> bytes;
  if (header.data == "binary") {
    if (data_bytes > remaining) {
      throw fileError(path, "truncated PCD: " + std::to_string(remaining) + " bytes of data, " +
                                std::to_string(data_bytes) + " in its header");
    }
    bytes.resize(data_bytes);
    in.read(reinterpret_cast<char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
    if (static_cast<uint64_t>(in.gcount()) != bytes.size()) throw fileError(path, "truncated PCD");
    cloud.points_camera.resize(n);
    for (uint64_t i = 0; i < n; ++i) {
      const unsigned char* point = bytes.data() + i * header.point_stride;
      cloud.points_camera[i] = Eigen::Vector3f(readFloat(point + fx.offset, fx.size),
                                               readFloat(point + fy.offset, fy.size),
                                               readFloat(point + fz.offset, fz.size));
    }
    return cloud;
  }
  if (header.data == "binary_compressed") {
    uint32_t sizes[2] = {0, 0};  // compressed, uncompressed
    in.read(reinterpret_cast<char*>(sizes), sizeof(sizes));
    if (!in) throw fileError(path, "truncated PCD (no compressed sizes)");
    if (sizes[1] != data_bytes) {
      throw fileError(path, "binary_compressed PCD holds " + std::to_string(sizes[1]) +
                                " bytes uncompressed, its header " + std::to_string(data_bytes));
    }
    if (sizes[0] == 0 || sizes[0] > remaining - sizeof(sizes)) {
      throw fileError(path, "binary_compressed PCD claims " + std::to_string(sizes[0]) +
                                " compressed bytes; the file holds " +
                                std::to_string(remaining - sizeof(sizes)));
    }
    if (sizes[1] > kMaxLzfRatio * static_cast<uint64_t>(sizes[0])) {
      throw fileError(path, "binary_compressed PCD: " + std::to_string(sizes[0]) +
                                " bytes cannot decompress to " + std::to_string(sizes[1]));
    }
    std::vector<unsigned char> compressed(sizes[0]);
    in.read(reinterpret_cast<char*>(compressed.data()), sizes[0]);
    if (static_cast<uint64_t>(in.gcount()) != sizes[0]) throw fileError(path, "truncated PCD");
    bytes.resize(sizes[1]);
    if (lzfDecompress(compressed.data(), compressed.size(), bytes.data(), bytes.size()) !=
        bytes.size()) {
      throw fileError(path, "corrupt binary_compressed PCD data");
    }
    // Compressed PCD data is stored field by field: all x, then all y, ...
    std::vector<uint64_t> field_start;
    uint64_t start = 0;
    for (const auto& field : header.fields) {
      field_start.push_back(start);
      start += n * field.size * field.count;
    }
    auto index_of = [&](const PcdField& f) {
      return static_cast<size_t>(&f - header.fields.data());
    };
    const uint64_t sx = field_start[index_of(fx)], sy = field_start[index_of(fy)],
                   sz = field_start[index_of(fz)];
    cloud.points_camera.resize(n);
    for (uint64_t i = 0; i < n; ++i) {
      cloud.points_camera[i] =
          Eigen::Vector3f(readFloat(&bytes[sx + i * fx.size * fx.count], fx.size),
                          readFloat(&bytes[sy + i * fy.size * fy.count], fy.size),
                          readFloat(&bytes[sz + i * fz.size * fz.count], fz.size));
    }
    return cloud;
  }
  throw fileError(path, "unknown PCD DATA type '" + header.data.substr(0, 20) +
                            "'; allowed: ascii, binary, binary_compressed");
}

void writeOrganizedPcd(const std::string& path, const OrganizedCloud& cloud) {
  const size_t n = static_cast<size_t>(cloud.width) * cloud.height;
  if (cloud.points_camera.size() != n) throw fileError(path, "the cloud is inconsistent");
  AtomicFile file(path);
  std::ostream& out = file.stream();
  out << "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\n"
         "TYPE F F F\nCOUNT 1 1 1\nWIDTH "
      << cloud.width << "\nHEIGHT " << cloud.height << "\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " << n
      << "\nDATA binary\n";
  for (size_t i = 0; i < n; ++i) {
    out.write(reinterpret_cast<const char*>(cloud.points_camera[i].data()), 3 * sizeof(float));
  }
  file.commit();
}

}  // namespace polyhedral_exploration
