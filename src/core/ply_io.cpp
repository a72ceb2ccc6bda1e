#include "polyhedral_exploration/core/ply_io.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "polyhedral_exploration/core/atomic_file.h"
#include "polyhedral_exploration/core/value_check.h"

namespace polyhedral_exploration {
namespace {

constexpr int64_t kMaxPlyElements = 1'000'000'000;
constexpr double kMaxPlyListLength = 1 << 16;

std::runtime_error plyError(const std::string& path, const std::string& reason) {
  return std::runtime_error(path + ": " + reason);
}

enum class Scalar { kInt8, kUint8, kInt16, kUint16, kInt32, kUint32, kFloat32, kFloat64, kBad };

Scalar parseScalar(const std::string& name) {
  if (name == "char" || name == "int8") return Scalar::kInt8;
  if (name == "uchar" || name == "uint8") return Scalar::kUint8;
  if (name == "short" || name == "int16") return Scalar::kInt16;
  if (name == "ushort" || name == "uint16") return Scalar::kUint16;
  if (name == "int" || name == "int32") return Scalar::kInt32;
  if (name == "uint" || name == "uint32") return Scalar::kUint32;
  if (name == "float" || name == "float32") return Scalar::kFloat32;
  if (name == "double" || name == "float64") return Scalar::kFloat64;
  return Scalar::kBad;
}

int scalarSize(Scalar s) {
  switch (s) {
    case Scalar::kInt8:
    case Scalar::kUint8:
      return 1;
    case Scalar::kInt16:
    case Scalar::kUint16:
      return 2;
    case Scalar::kInt32:
    case Scalar::kUint32:
    case Scalar::kFloat32:
      return 4;
    case Scalar::kFloat64:
      return 8;
    case Scalar::kBad:
      break;
  }
  return 0;
}

struct Property {
  std::string name;
  bool is_list = false;
  Scalar count_type = Scalar::kUint8;
  Scalar type = Scalar::kFloat32;
};

struct Element {
  std::string name;
  size_t count = 0;
  std::vector<Property> properties;
};

// Reads one scalar from a binary little-endian stream or an ascii token stream.
class ValueReader {
 public:
  ValueReader(std::istream& in, bool ascii) : in_(in), ascii_(ascii) {}

  double read(Scalar type) {
    if (ascii_) {
      in_ >> token_;
      char* end = nullptr;
      const double value = std::strtod(token_.c_str(), &end);
      if (!in_ || end == token_.c_str() || *end != '\0') {
        throw std::runtime_error("ascii data ends early or is not a number");
      }
      return value;
    }
    unsigned char bytes[8];
    const int size = scalarSize(type);
    in_.read(reinterpret_cast<char*>(bytes), size);
    if (in_.gcount() != size) throw std::runtime_error("binary data ends early");
    switch (type) {
      case Scalar::kInt8:
        return static_cast<int8_t>(bytes[0]);
      case Scalar::kUint8:
        return bytes[0];
      case Scalar::kInt16: {
        int16_t v;
        std::memcpy(&v, bytes, 2);
        return v;
      }
      case Scalar::kUint16: {
        uint16_t v;
        std::memcpy(&v, bytes, 2);
        return v;
      }
      case Scalar::kInt32: {
        int32_t v;
        std::memcpy(&v, bytes, 4);
        return v;
      }
      case Scalar::kUint32: {
        uint32_t v;
        std::memcpy(&v, bytes, 4);
        return v;
      }
      case Scalar::kFloat32: {
        float v;
        std::memcpy(&v, bytes, 4);
        return v;
      }
      case Scalar::kFloat64: {
        double v;
        std::memcpy(&v, bytes, 8);
        return v;
      }
      case Scalar::kBad:
        break;
    }
    throw std::runtime_error("bad property type");
  }

 private:
  std::istream& in_;
  bool ascii_;
  std::string token_;
};

template <class T>
void put(std::ostream& out, T value) {
  out.write(reinterpret_cast<const char*>(&value), sizeof(T));
}

}  // namespace

const std::vector<int32_t>* PlyExtras::faceInts(const std::string& name) const {
  for (const auto& entry : face_ints) {
    if (entry.first == name) return &entry.second;
  }
  return nullptr;
}

const std::vector<int32_t>* PlyExtras::vertexInts(const std::string& name) const {
  for (const auto& entry : vertex_ints) {
    if (entry.first == name) return &entry.second;
  }
  return nullptr;
}

void writePolyhedronPly(const std::string& path, const Polyhedron& polyhedron, PlyEncoding encoding,
                        const PlyExtras* extras) {
  const PlyExtras none;
  const PlyExtras& extra = extras != nullptr ? *extras : none;
  for (const auto& entry : extra.vertex_ints) {
    if (entry.second.size() != polyhedron.vertices.size())
      throw plyError(path, "vertex property size mismatch");
  }
  for (const auto& entry : extra.face_ints) {
    if (entry.second.size() != polyhedron.faces.size())
      throw plyError(path, "face property size mismatch");
  }
  const double largest = extra.double_precision ? std::numeric_limits<double>::max()
                                                : std::numeric_limits<float>::max();
  for (size_t i = 0; i < polyhedron.vertices.size(); ++i) {
    if (!(polyhedron.vertices[i].cwiseAbs().maxCoeff() <= largest)) {
      throw plyError(path, "vertex " + std::to_string(i) + " is not finite (as " +
                               (extra.double_precision ? "double" : "float") +
                               "); nothing written");
    }
  }
  const char* coordinate = extra.double_precision ? "double" : "float";
  AtomicFile file(path);
  {
    std::ostream& out = file.stream();
    const bool ascii = encoding == PlyEncoding::kAscii;
    out << "ply\nformat " << (ascii ? "ascii" : "binary_little_endian") << " 1.0\n"
        << "comment polyhedral_exploration typed polyhedron\n"
        << "comment face type: 0 obstacle, 1 frontier_far, 2 frontier_side, 3 frontier_occlusion, "
           "4 block_boundary (internal wall of a map block)\n";
    for (const auto& comment : extra.comments) out << "comment " << comment << "\n";
    out << "element vertex " << polyhedron.vertexCount() << "\n"
        << "property " << coordinate << " x\nproperty " << coordinate << " y\nproperty "
        << coordinate << " z\n";
    for (const auto& entry : extra.vertex_ints) out << "property int " << entry.first << "\n";
    out << "element face " << polyhedron.faceCount() << "\n"
        << "property list uchar int vertex_indices\nproperty uchar type\n";
    for (const auto& entry : extra.face_ints) out << "property int " << entry.first << "\n";
    out << "end_header\n";
    if (ascii) {
      out.precision(extra.double_precision ? 17 : 9);
      for (int i = 0; i < polyhedron.vertexCount(); ++i) {
        const auto& v = polyhedron.vertices[i];
        if (extra.double_precision) {
          out << v.x() << ' ' << v.y() << ' ' << v.z();
        } else {
          out << static_cast<float>(v.x()) << ' ' << static_cast<float>(v.y()) << ' '
              << static_cast<float>(v.z());
        }
        for (const auto& entry : extra.vertex_ints) out << ' ' << entry.second[i];
        out << '\n';
      }
      for (int f = 0; f < polyhedron.faceCount(); ++f) {
        const auto& face = polyhedron.faces[f];
        out << "3 " << face[0] << ' ' << face[1] << ' ' << face[2] << ' '
            << static_cast<int>(polyhedron.face_types[f]);
        for (const auto& entry : extra.face_ints) out << ' ' << entry.second[f];
        out << '\n';
      }
    } else {
      for (int i = 0; i < polyhedron.vertexCount(); ++i) {
        const auto& v = polyhedron.vertices[i];
        for (int axis = 0; axis < 3; ++axis) {
          if (extra.double_precision) {
            put(out, v[axis]);
          } else {
            put(out, static_cast<float>(v[axis]));
          }
        }
        for (const auto& entry : extra.vertex_ints) put(out, entry.second[i]);
      }
      for (int f = 0; f < polyhedron.faceCount(); ++f) {
        put(out, static_cast<uint8_t>(3));
        for (int i = 0; i < 3; ++i) put(out, static_cast<int32_t>(polyhedron.faces[f][i]));
        put(out, static_cast<uint8_t>(polyhedron.face_types[f]));
        for (const auto& entry : extra.face_ints) put(out, entry.second[f]);
      }
    }
  }
  file.commit();
}

Polyhedron readPolyhedronPly(const std::string& path, bool* has_types, PlyExtras* extras,
                             PlyPolygons polygons) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw plyError(path, std::strerror(errno));
  in.seekg(0, std::ios::end);
  const std::streamoff file_bytes = in.tellg();
  in.seekg(0);
  std::string line;
  if (!std::getline(in, line) || line.substr(0, 3) != "ply") throw plyError(path, "not a PLY file");
  bool ascii = false;
  std::vector<Element> elements;
  std::vector<std::string> comments;
  constexpr std::streamoff kMaxHeaderBytes = 1 << 20;
  while (true) {
    if (!std::getline(in, line)) throw plyError(path, "PLY header has no end_header");
    if (in.tellg() > kMaxHeaderBytes) throw plyError(path, "PLY header longer than 1 MB");
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::istringstream words(line);
    std::string key;
    words >> key;
    if (key == "format") {
      std::string format;
      words >> format;
      if (format == "ascii") {
        ascii = true;
      } else if (format != "binary_little_endian") {
        throw plyError(path, "unsupported PLY format '" + format + "'");
      }
    } else if (key == "element") {
      Element element;
      std::string count;
      words >> element.name >> count;
      try {
        element.count = static_cast<size_t>(
            parseInteger("PLY element '" + element.name + "' count", count, 0, kMaxPlyElements));
      } catch (const std::invalid_argument& error) {
        throw plyError(path, error.what());
      }
      elements.push_back(element);
    } else if (key == "property") {
      if (elements.empty()) throw plyError(path, "PLY property before any element");
      Property property;
      std::string type;
      words >> type;
      if (type == "list") {
        std::string count_type, item_type;
        words >> count_type >> item_type >> property.name;
        property.is_list = true;
        property.count_type = parseScalar(count_type);
        property.type = parseScalar(item_type);
      } else {
        property.type = parseScalar(type);
        words >> property.name;
      }
      if (property.type == Scalar::kBad || property.count_type == Scalar::kBad) {
        throw plyError(path, "unknown PLY property type in '" + line + "'");
      }
      elements.back().properties.push_back(property);
    } else if (key == "comment") {
      comments.push_back(line.size() > 8 ? line.substr(8) : "");
    } else if (key == "end_header") {
      break;
    }
  }
  // What the header promises must fit in the bytes after it: each value takes at least its size
  // (binary) or a character and a separator (ascii). Checked before anything is allocated.
  const std::streamoff data_bytes = file_bytes - in.tellg();
  uint64_t least_bytes = 0;
  for (const Element& element : elements) {
    uint64_t per_item = 0;
    for (const Property& property : element.properties) {
      per_item += ascii ? 2 : scalarSize(property.is_list ? property.count_type : property.type);
    }
    least_bytes += checkedProduct("PLY element '" + element.name + "' size", element.count,
                                  per_item, uint64_t{1} << 50);
  }
  if (data_bytes < 0 || least_bytes > static_cast<uint64_t>(data_bytes)) {
    throw plyError(path, "the header's elements need at least " + std::to_string(least_bytes) +
                             " bytes of data; the file holds " +
                             std::to_string(std::max<std::streamoff>(data_bytes, 0)));
  }
  Polyhedron polyhedron;
  bool types_seen = false;
  ValueReader reader(in, ascii);
  try {
    for (const Element& element : elements) {
      const bool is_vertex = element.name == "vertex", is_face = element.name == "face";
      int x = -1, y = -1, z = -1, indices = -1, type = -1;
      for (size_t p = 0; p < element.properties.size(); ++p) {
        const std::string& name = element.properties[p].name;
        if (name == "x") x = static_cast<int>(p);
        if (name == "y") y = static_cast<int>(p);
        if (name == "z") z = static_cast<int>(p);
        if ((name == "vertex_indices" || name == "vertex_index") && element.properties[p].is_list) {
          indices = static_cast<int>(p);
        }
        if (name == "type" && !element.properties[p].is_list) type = static_cast<int>(p);
      }
      if (is_vertex && (x < 0 || y < 0 || z < 0)) throw std::runtime_error("vertex lacks x, y, z");
      // Other scalar properties of vertices and faces, kept for the caller.
      std::vector<int> extra_of(element.properties.size(), -1);
      auto* extra_list = extras == nullptr ? nullptr
                                           : (is_vertex ? &extras->vertex_ints
                                                        : (is_face ? &extras->face_ints : nullptr));
      if (extra_list != nullptr) {
        for (size_t p = 0; p < element.properties.size(); ++p) {
          const auto& property = element.properties[p];
          const bool known = static_cast<int>(p) == x || static_cast<int>(p) == y ||
                             static_cast<int>(p) == z || static_cast<int>(p) == indices ||
                             static_cast<int>(p) == type;
          if (property.is_list || known) continue;
          extra_of[p] = static_cast<int>(extra_list->size());
          extra_list->emplace_back(property.name, std::vector<int32_t>());
          extra_list->back().second.reserve(element.count);
        }
      }
      if (is_face && indices < 0) throw std::runtime_error("face lacks vertex_indices");
      types_seen = types_seen || (is_face && type >= 0);
      std::vector<int> polygon;  // the corners of the face being read
      for (size_t i = 0; i < element.count; ++i) {
        polygon.clear();
        Eigen::Vector3d point = Eigen::Vector3d::Zero();
        std::array<int, 3> face{-1, -1, -1};
        FaceType face_type = FaceType::kObstacle;
        for (size_t p = 0; p < element.properties.size(); ++p) {
          const Property& property = element.properties[p];
          if (property.is_list) {
            const double count = reader.read(property.count_type);
            const bool corners = static_cast<int>(p) == indices;
            if (corners && count != 3 && !(polygons == PlyPolygons::kFanTriangulate && count > 3)) {
              throw std::runtime_error("face " + std::to_string(i) + " is not a triangle");
            }
            if (!(count >= 0 && count <= kMaxPlyListLength)) {
              throw std::runtime_error(element.name + " " + std::to_string(i) + " has a list of " +
                                       std::to_string(count) + " values");
            }
            polygon.clear();
            for (int c = 0; c < static_cast<int>(count); ++c) {
              const double value = reader.read(property.type);
              if (!corners) continue;
              if (!(value >= 0 && value < 2147483647.0 && value == std::floor(value))) {
                throw std::runtime_error("face " + std::to_string(i) + " has a vertex index " +
                                         std::to_string(value));
              }
              polygon.push_back(static_cast<int>(value));
            }
            if (corners) face = {polygon[0], polygon[1], polygon[2]};
            continue;
          }
          const double value = reader.read(property.type);
          if (!std::isfinite(value)) {
            throw std::runtime_error(element.name + " " + std::to_string(i) + " has a non-finite " +
                                     property.name);
          }
          if (extra_of[p] >= 0) {
            if (!(std::abs(value) < 2147483647.0)) {
              throw std::runtime_error(element.name + " " + std::to_string(i) + " has " +
                                       property.name + " " + std::to_string(value) +
                                       ", beyond 32-bit integers");
            }
            (*extra_list)[extra_of[p]].second.push_back(static_cast<int32_t>(value));
          }
          if (static_cast<int>(p) == x) point.x() = value;
          if (static_cast<int>(p) == y) point.y() = value;
          if (static_cast<int>(p) == z) point.z() = value;
          if (static_cast<int>(p) == type) {
            if (!isValidFaceTypeCode(static_cast<int>(value))) {
              throw std::runtime_error("face " + std::to_string(i) + " has unknown type " +
                                       std::to_string(value));
            }
            face_type = static_cast<FaceType>(static_cast<int>(value));
          }
        }
        if (is_vertex) polyhedron.vertices.push_back(point);
        if (is_face) {
          polyhedron.faces.push_back(face);
          polyhedron.face_types.push_back(face_type);
          for (size_t k = 3; k < polygon.size(); ++k) {  // the rest of a polygon's fan
            polyhedron.faces.push_back({polygon[0], polygon[k - 1], polygon[k]});
            polyhedron.face_types.push_back(face_type);
          }
        }
      }
    }
  } catch (const std::runtime_error& error) {
    throw plyError(path, error.what());
  }
  for (size_t f = 0; f < polyhedron.faces.size(); ++f) {
    for (int index : polyhedron.faces[f]) {
      if (index < 0 || index >= polyhedron.vertexCount()) {
        throw plyError(path, "face " + std::to_string(f) + " refers to a missing vertex");
      }
    }
  }
  if (has_types != nullptr) *has_types = types_seen;
  if (extras != nullptr) extras->comments = comments;
  return polyhedron;
}

}  // namespace polyhedral_exploration
