// Readers and writers: depth PNG, organized PCD (all three encodings), typed PLY, poses.
#include <gtest/gtest.h>
#include <png.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>

#include "../common/synthetic_depth.h"
#include "polyhedral_exploration/core/depth_image.h"
#include "polyhedral_exploration/core/depth_png.h"
#include "polyhedral_exploration/core/pcd_io.h"
#include "polyhedral_exploration/core/ply_io.h"
#include "polyhedral_exploration/core/rigid_pose.h"

namespace pe = polyhedral_exploration;
namespace fs = std::filesystem;

namespace {

class TempDir {
 public:
  TempDir() {
    char pattern[] = "/tmp/pe_test_XXXXXX";
    path_ = ::mkdtemp(pattern);
  }
  ~TempDir() { fs::remove_all(path_); }
  std::string file(const std::string& name) const { return (fs::path(path_) / name).string(); }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

void writeGrey8Png(const std::string& path, int width, int height) {
  FILE* file = std::fopen(path.c_str(), "wb");
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png_create_info_struct(png);
  png_init_io(png, file);
  png_set_IHDR(png, info, width, height, 8, PNG_COLOR_TYPE_GRAY, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  std::vector<png_byte> row(width, 128);
  for (int y = 0; y < height; ++y) png_write_row(png, row.data());
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  std::fclose(file);
}

// A small LZF compressor (greedy, 3-byte hash) to produce binary_compressed PCD fixtures.
std::vector<unsigned char> lzfCompress(const std::vector<unsigned char>& in) {
  std::vector<unsigned char> out;
  std::vector<int> last(1 << 14, -1);
  size_t literal_start = 0, i = 0;
  auto flushLiterals = [&](size_t end) {
    while (literal_start < end) {
      const size_t run = std::min<size_t>(32, end - literal_start);
      out.push_back(static_cast<unsigned char>(run - 1));
      out.insert(out.end(), in.begin() + literal_start, in.begin() + literal_start + run);
      literal_start += run;
    }
  };
  while (i + 2 < in.size()) {
    const int h = ((in[i] << 8) ^ (in[i + 1] << 4) ^ in[i + 2]) & ((1 << 14) - 1);
    const int candidate = last[h];
    last[h] = static_cast<int>(i);
    if (candidate >= 0 && i - candidate <= 8192 && in[candidate] == in[i] &&
        in[candidate + 1] == in[i + 1] && in[candidate + 2] == in[i + 2]) {
      size_t length = 3;
      while (i + length < in.size() && length < 264 && in[candidate + length] == in[i + length])
        ++length;
      flushLiterals(i);
      const size_t distance = i - candidate - 1, len = length - 2;
      if (len < 7) {
        out.push_back(static_cast<unsigned char>((len << 5) | (distance >> 8)));
      } else {
        out.push_back(static_cast<unsigned char>((7 << 5) | (distance >> 8)));
        out.push_back(static_cast<unsigned char>(len - 7));
      }
      out.push_back(static_cast<unsigned char>(distance & 0xff));
      i += length;
      literal_start = i;
    } else {
      ++i;
    }
  }
  flushLiterals(in.size());
  return out;
}

void writePcd(const std::string& path, const pe::OrganizedCloud& cloud, const std::string& data) {
  std::ofstream out(path, std::ios::binary);
  const size_t n = cloud.points_camera.size();
  // An extra field before x y z checks that fields are located by name.
  out << "# .PCD v0.7\nVERSION 0.7\nFIELDS intensity x y z\nSIZE 4 4 4 4\nTYPE F F F F\n"
         "COUNT 1 1 1 1\nWIDTH "
      << cloud.width << "\nHEIGHT " << cloud.height << "\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " << n
      << "\nDATA " << data << "\n";
  if (data == "ascii") {
    out.precision(9);
    for (const auto& p : cloud.points_camera)
      out << "7 " << p.x() << ' ' << p.y() << ' ' << p.z() << '\n';
    return;
  }
  std::vector<unsigned char> bytes;
  auto put = [&](float value) {
    const auto* b = reinterpret_cast<const unsigned char*>(&value);
    bytes.insert(bytes.end(), b, b + 4);
  };
  if (data == "binary") {
    for (const auto& p : cloud.points_camera) {
      put(7.0f);
      put(p.x());
      put(p.y());
      put(p.z());
    }
    out.write(reinterpret_cast<const char*>(bytes.data()), bytes.size());
    return;
  }
  for (size_t i = 0; i < n; ++i) put(7.0f);  // field by field
  for (int axis = 0; axis < 3; ++axis) {
    for (const auto& p : cloud.points_camera) put(p[axis]);
  }
  const auto compressed = lzfCompress(bytes);
  const uint32_t sizes[2] = {static_cast<uint32_t>(compressed.size()),
                             static_cast<uint32_t>(bytes.size())};
  out.write(reinterpret_cast<const char*>(sizes), sizeof(sizes));
  out.write(reinterpret_cast<const char*>(compressed.data()), compressed.size());
}

pe::DepthImage testDepth() {
  pe::DepthImage depth = pe::testing::planeDepth(32, 24, 1.0f);
  for (int i = 0; i < 32 * 24; ++i) depth.depth_m[i] = 1.0f + 0.01f * (i % 7) + 0.1f * (i / 32 % 3);
  depth.depth_m[5] = depth.depth_m[100] = std::numeric_limits<float>::quiet_NaN();
  return depth;
}

}  // namespace

TEST(DepthPng, RoundTripsAtTheDepthScale) {
  TempDir dir;
  const auto depth = testDepth();
  pe::writeTumDepthPng(dir.file("d.png"), depth);
  const auto read = pe::readTumDepthPng(dir.file("d.png"));
  ASSERT_EQ(read.width, 32);
  ASSERT_EQ(read.height, 24);
  for (size_t i = 0; i < depth.depth_m.size(); ++i) {
    if (std::isnan(depth.depth_m[i])) {
      EXPECT_TRUE(std::isnan(read.depth_m[i]));
    } else {
      EXPECT_NEAR(read.depth_m[i], depth.depth_m[i], 0.5 / 5000);
    }
  }
  const auto scaled = pe::readTumDepthPng(dir.file("d.png"), 1000.0);
  EXPECT_NEAR(scaled.depth_m[0], read.depth_m[0] * 5.0, 1e-4);
}

TEST(DepthPng, BadFilesFailWithTheReason) {
  TempDir dir;
  auto message = [](const std::string& path) {
    try {
      pe::readTumDepthPng(path);
    } catch (const std::runtime_error& error) {
      return std::string(error.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message(dir.file("missing.png")).find("missing.png"), std::string::npos);
  writeGrey8Png(dir.file("grey8.png"), 8, 8);
  EXPECT_NE(message(dir.file("grey8.png")).find("16-bit"), std::string::npos);
  std::ofstream(dir.file("text.png")) << "not an image";
  EXPECT_NE(message(dir.file("text.png")).find("not a PNG"), std::string::npos);
  // Truncated PNG data: a valid header with the rest cut off.
  pe::writeTumDepthPng(dir.file("full.png"), testDepth());
  fs::copy_file(dir.file("full.png"), dir.file("cut.png"));
  fs::resize_file(dir.file("cut.png"), 60);
  EXPECT_NE(message(dir.file("cut.png")).find("cut.png"), std::string::npos);
}

TEST(OrganizedPcd, ReadsAllThreeEncodings) {
  TempDir dir;
  pe::PinholeIntrinsics k;
  k.cx = 15.5;
  k.cy = 11.5;
  const auto cloud = pe::testing::cloudFromDepth(testDepth(), k);
  for (const std::string data : {"ascii", "binary", "binary_compressed"}) {
    writePcd(dir.file(data + ".pcd"), cloud, data);
    const auto read = pe::readOrganizedPcd(dir.file(data + ".pcd"));
    ASSERT_EQ(read.width, 32) << data;
    ASSERT_EQ(read.height, 24) << data;
    for (size_t i = 0; i < cloud.points_camera.size(); ++i) {
      if (!cloud.points_camera[i].allFinite()) {
        EXPECT_FALSE(read.points_camera[i].allFinite()) << data << " point " << i;
      } else {
        EXPECT_LT((read.points_camera[i] - cloud.points_camera[i]).norm(), 1e-6)
            << data << " " << i;
      }
    }
    // And the cloud becomes the same depth image.
    const auto depth = pe::depthImageFromCloud(read, k);
    EXPECT_NEAR(depth.at(3, 2), testDepth().at(3, 2), 1e-6);
  }
}

TEST(OrganizedPcd, AnUnorganizedCloudIsRefused) {
  TempDir dir;
  pe::OrganizedCloud cloud;
  cloud.width = 100;
  cloud.height = 1;
  cloud.points_camera.assign(100, Eigen::Vector3f(0, 0, 1));
  pe::writeOrganizedPcd(dir.file("flat.pcd"), cloud);
  try {
    pe::readOrganizedPcd(dir.file("flat.pcd"));
    FAIL() << "no error";
  } catch (const std::runtime_error& error) {
    EXPECT_NE(std::string(error.what()).find("not organized"), std::string::npos);
  }
}

TEST(DepthImageFromCloud, RejectsCloudsThatDisagreeWithTheIntrinsicsOrRepeatPoints) {
  pe::PinholeIntrinsics k;
  k.cx = 15.5;
  k.cy = 11.5;
  const auto cloud = pe::testing::cloudFromDepth(testDepth(), k);
  pe::PinholeIntrinsics other = k;
  other.fx = 300;
  EXPECT_THROW(pe::depthImageFromCloud(cloud, other), std::invalid_argument);
  auto frozen = cloud;
  for (auto& p : frozen.points_camera) p = Eigen::Vector3f(0.1f, 0.2f, 1.0f);  // thesis 5.4.1
  try {
    pe::depthImageFromCloud(frozen, k);
    FAIL() << "no error";
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("share their coordinates"), std::string::npos);
  }
}

TEST(PolyhedronPly, RoundTripsBinaryAndAsciiAtomically) {
  TempDir dir;
  pe::Polyhedron tetra;
  tetra.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  tetra.faces = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  tetra.face_types = {pe::FaceType::kObstacle, pe::FaceType::kFrontierFar,
                      pe::FaceType::kFrontierSide, pe::FaceType::kFrontierOcclusion};
  for (auto encoding : {pe::PlyEncoding::kBinaryLittleEndian, pe::PlyEncoding::kAscii}) {
    pe::writePolyhedronPly(dir.file("t.ply"), tetra, encoding);
    bool has_types = false;
    const auto read = pe::readPolyhedronPly(dir.file("t.ply"), &has_types);
    EXPECT_TRUE(has_types);
    EXPECT_EQ(read.faces, tetra.faces);
    EXPECT_EQ(read.face_types, tetra.face_types);
    for (int i = 0; i < 4; ++i) EXPECT_LT((read.vertices[i] - tetra.vertices[i]).norm(), 1e-7);
  }
  int files = 0;
  for (const auto& entry : fs::directory_iterator(dir.path())) {
    (void)entry;
    ++files;
  }
  EXPECT_EQ(files, 1);  // no temporary left behind
  std::ofstream(dir.file("plain.ply"))
      << "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n"
         "property float y\nproperty float z\nelement face 1\n"
         "property list uchar int vertex_indices\nend_header\n"
         "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
  bool has_types = true;
  const auto plain = pe::readPolyhedronPly(dir.file("plain.ply"), &has_types);
  EXPECT_FALSE(has_types);
  EXPECT_EQ(plain.face_types[0], pe::FaceType::kObstacle);
  std::ofstream(dir.file("bad.ply"))
      << "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n"
         "property float y\nproperty float z\nelement face 1\n"
         "property list uchar int vertex_indices\nend_header\n"
         "0 0 0\n3 0 1 2\n";
  EXPECT_THROW(pe::readPolyhedronPly(dir.file("bad.ply")), std::runtime_error);
}

TEST(Pose, ParsesTumOrderAndRejectsNonsense) {
  const auto pose = pe::parsePose("1 2 3 0 0 0.7071068 0.7071068");
  EXPECT_LT((pose.translation() - Eigen::Vector3d(1, 2, 3)).norm(), 1e-12);
  EXPECT_LT((pose * Eigen::Vector3d(1, 0, 0) - Eigen::Vector3d(1, 3, 3)).norm(), 1e-6);
  EXPECT_THROW(pe::parsePose("1 2 3"), std::invalid_argument);
  EXPECT_THROW(pe::parsePose("1 2 3 0 0 0 2"), std::invalid_argument);
  EXPECT_THROW(pe::parsePose("1 2 x 0 0 0 1"), std::invalid_argument);
  EXPECT_THROW(pe::parsePose("nan 2 3 0 0 0 1"), std::invalid_argument);
}
