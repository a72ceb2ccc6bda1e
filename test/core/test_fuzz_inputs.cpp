// Fuzz tests of the readers of outside data and of the pipeline's inputs: mutated depth PNGs,
// PCDs, PLYs (maps and polyhedra), TUM folders, depth frames with hostile numbers (the
// command-line tools on mutated files: test_fuzz_tools.cpp). Every input
// must be refused with one line that names it, or read into something that keeps the format's
// invariants; never a crash, a hang, or a peak heap beyond a small multiple of what the input
// really holds (heap_meter.h); a refused frame leaves the map byte for byte as it was.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <png.h>
#include <signal.h>
#include <stdlib.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>
#include <zlib.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iterator>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "../common/box_polyhedron.h"
#include "../common/fuzz_files.h"
#include "../common/heap_meter.h"
#include "../common/mutator.h"
#include "../common/synthetic_depth.h"
#include "polyhedral_exploration/core/depth_png.h"
#include "polyhedral_exploration/core/map_io.h"
#include "polyhedral_exploration/core/mapping_pipeline.h"
#include "polyhedral_exploration/core/pcd_io.h"
#include "polyhedral_exploration/core/ply_io.h"
#include "polyhedral_exploration/core/tum_dataset.h"

namespace pe = polyhedral_exploration;
namespace fs = std::filesystem;
using pe::testing::fileBytes;
using pe::testing::Mutator;
using pe::testing::roomFrame;
using pe::testing::TempDir;
using pe::testing::withPngCrcsFixed;
using pe::testing::writeBytes;

namespace {

constexpr size_t kSlackBytes = 1 << 20;  // a reader's own bookkeeping, whatever the input

// What happened to the mutated inputs of one format.
struct Outcomes {
  int accepted = 0;
  int refused = 0;
};

// Runs read() on the input at `path` (of `input_bytes`): either it returns, or it throws a
// std::exception whose message is one line naming the path. Its peak heap stays within
// `heap_per_byte` times the input's size (plus kSlackBytes).
template <class Read>
void expectCleanOutcome(const std::string& path, size_t input_bytes, double heap_per_byte,
                        const std::string& what, Read&& read, Outcomes* outcomes) {
  pe::testing::resetPeakHeap();
  const size_t before = pe::testing::heapInUse();
  try {
    read();
    ++outcomes->accepted;
  } catch (const std::exception& error) {
    ++outcomes->refused;
    const std::string message = error.what();
    EXPECT_EQ(message.find('\n'), std::string::npos) << what << ": " << message;
    EXPECT_EQ(message.rfind(path, 0), 0u) << what << ": the message names the file: " << message;
    EXPECT_GT(message.size(), path.size() + 2) << what << ": a reason: " << message;
  }
  const size_t peak = pe::testing::peakHeapSince() - before;
  EXPECT_LE(peak, heap_per_byte * input_bytes + kSlackBytes)
      << what << ": " << peak << " bytes of heap for a " << input_bytes << "-byte input";
}

// A 16-bit grey PNG written with Adam7 interlacing (writeTumDepthPng writes it without).
void writeInterlacedPng(const std::string& path, const pe::DepthImage& depth) {
  FILE* file = std::fopen(path.c_str(), "wb");
  ASSERT_NE(file, nullptr);
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png_create_info_struct(png);
  ASSERT_EQ(setjmp(png_jmpbuf(png)), 0);
  png_init_io(png, file);
  png_set_IHDR(png, info, depth.width, depth.height, 16, PNG_COLOR_TYPE_GRAY, PNG_INTERLACE_ADAM7,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  png_set_swap(png);
  std::vector<uint16_t> counts(depth.depth_m.size());
  for (size_t i = 0; i < counts.size(); ++i) {
    const float z = depth.depth_m[i];
    counts[i] = std::isfinite(z) ? static_cast<uint16_t>(std::lround(z * 5000.0)) : 0;
  }
  std::vector<png_bytep> rows(depth.height);
  for (int r = 0; r < depth.height; ++r) {
    rows[r] = reinterpret_cast<png_bytep>(counts.data() + static_cast<size_t>(r) * depth.width);
  }
  png_write_image(png, rows.data());
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  std::fclose(file);
}

}  // namespace

TEST(Fuzz, InterlacedPngReadsAsTheSameDepthAsNonInterlaced) {
  const TempDir dir;
  pe::PinholeIntrinsics k;
  const pe::DepthImage depth = roomFrame(64, 48, &k);
  pe::writeTumDepthPng(dir.path + "/plain.png", depth);
  writeInterlacedPng(dir.path + "/adam7.png", depth);
  const pe::DepthImage plain = pe::readTumDepthPng(dir.path + "/plain.png");
  const pe::DepthImage adam7 = pe::readTumDepthPng(dir.path + "/adam7.png");
  ASSERT_EQ(adam7.depth_m.size(), plain.depth_m.size());
  int valid = 0;
  for (size_t i = 0; i < plain.depth_m.size(); ++i) {
    if (std::isnan(plain.depth_m[i])) {
      EXPECT_TRUE(std::isnan(adam7.depth_m[i])) << i;
    } else {
      EXPECT_EQ(adam7.depth_m[i], plain.depth_m[i]) << i;
      ++valid;
    }
  }
  EXPECT_GT(valid, 2000);
}

TEST(Fuzz, MutatedDepthPngsAreReadOrRefusedWithOneLine) {
  const TempDir dir;
  pe::PinholeIntrinsics k;
  const pe::DepthImage depth = roomFrame(48, 36, &k);
  pe::writeTumDepthPng(dir.path + "/seed.png", depth);
  writeInterlacedPng(dir.path + "/seed_adam7.png", depth);
  const std::vector<std::string> seeds = {fileBytes(dir.path + "/seed.png"),
                                          fileBytes(dir.path + "/seed_adam7.png")};
  Mutator mutator(26);
  Outcomes outcomes;
  const std::string path = dir.path + "/mutated.png";
  for (int i = 0; i < 600; ++i) {
    const std::string& seed = seeds[i % seeds.size()];
    std::string input = mutator.mutate(seed, 64);  // IHDR lies in the first 33 bytes
    if (i % 2 == 0) input = withPngCrcsFixed(input);
    writeBytes(path, input);
    // Deflate restores at most ~1032 bytes per byte; the image is 2 bytes a pixel, the depth 4.
    expectCleanOutcome(
        path, input.size(), 3 * 1100.0, "png " + std::to_string(i),
        [&] {
          const pe::DepthImage read = pe::readTumDepthPng(path);
          ASSERT_EQ(read.depth_m.size(), static_cast<size_t>(read.width) * read.height);
          ASSERT_GE(read.width, 2);
          ASSERT_LE(read.width, pe::kMaxDepthImageSide);
          for (float z : read.depth_m) ASSERT_TRUE(std::isnan(z) || (z > 0.0f && z < 14.0f));
        },
        &outcomes);
  }
  EXPECT_GT(outcomes.refused, 100);
  EXPECT_GT(outcomes.accepted, 2);  // libpng checks CRCs and zlib its Adler-32: most mutations fail
}

TEST(Fuzz, PngHeaderClaimingMoreThanTheFileHoldsIsRefusedBeforeAllocating) {
  const TempDir dir;
  pe::PinholeIntrinsics k;
  pe::writeTumDepthPng(dir.path + "/seed.png", roomFrame(48, 36, &k));
  std::string bytes = fileBytes(dir.path + "/seed.png");
  // IHDR: width and height at bytes 16 and 20, its CRC at 29; 2048 x 2048 with the right CRC.
  const unsigned char side[4] = {0, 0, 0x08, 0};
  for (int i = 0; i < 4; ++i) bytes[16 + i] = bytes[20 + i] = static_cast<char>(side[i]);
  const uint32_t crc = static_cast<uint32_t>(
      ::crc32(0, reinterpret_cast<const unsigned char*>(bytes.data()) + 12, 17));
  for (int i = 0; i < 4; ++i) bytes[29 + i] = static_cast<char>(crc >> (24 - 8 * i));
  writeBytes(dir.path + "/huge.png", bytes);
  pe::testing::resetPeakHeap();
  const size_t before = pe::testing::heapInUse();
  try {
    pe::readTumDepthPng(dir.path + "/huge.png");
    FAIL() << "a 2048 x 2048 header over a few hundred bytes of data was read";
  } catch (const std::runtime_error& error) {
    EXPECT_NE(std::string(error.what()).find("more than the file's"), std::string::npos)
        << error.what();
  }
  EXPECT_LT(pe::testing::peakHeapSince() - before, kSlackBytes);
}

TEST(Fuzz, MutatedPcdsAreReadOrRefusedWithOneLine) {
  const TempDir dir;
  pe::PinholeIntrinsics k;
  const pe::OrganizedCloud cloud = pe::testing::cloudFromDepth(roomFrame(32, 24, &k), k);
  pe::writeOrganizedPcd(dir.path + "/binary.pcd", cloud);
  std::vector<std::string> seeds = {fileBytes(dir.path + "/binary.pcd")};
  {  // ascii: the same cloud as text
    std::ostringstream text;
    text << "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH "
         << cloud.width << "\nHEIGHT " << cloud.height << "\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS "
         << cloud.points_camera.size() << "\nDATA ascii\n";
    for (const auto& p : cloud.points_camera) text << p.x() << " " << p.y() << " " << p.z() << "\n";
    seeds.push_back(text.str());
  }
  {  // binary_compressed: the fields one after another, as literal LZF runs of 32 bytes
    const size_t n = cloud.points_camera.size();
    std::string raw;
    for (int axis = 0; axis < 3; ++axis) {
      for (const auto& p : cloud.points_camera) {
        raw.append(reinterpret_cast<const char*>(&p[axis]), 4);
      }
    }
    std::string lzf;
    for (size_t at = 0; at < raw.size(); at += 32) {
      const size_t run = std::min<size_t>(32, raw.size() - at);
      lzf.push_back(static_cast<char>(run - 1));
      lzf.append(raw, at, run);
    }
    std::ostringstream text;
    text << "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH "
         << cloud.width << "\nHEIGHT " << cloud.height << "\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " << n
         << "\nDATA binary_compressed\n";
    const uint32_t sizes[2] = {static_cast<uint32_t>(lzf.size()),
                               static_cast<uint32_t>(raw.size())};
    std::string bytes = text.str();
    bytes.append(reinterpret_cast<const char*>(sizes), sizeof(sizes));
    bytes += lzf;
    seeds.push_back(bytes);
  }
  const std::string path = dir.path + "/mutated.pcd";
  for (const std::string& seed : seeds) {  // every seed reads as the cloud
    writeBytes(path, seed);
    const pe::OrganizedCloud read = pe::readOrganizedPcd(path);
    ASSERT_EQ(read.points_camera.size(), cloud.points_camera.size());
    EXPECT_TRUE(read.points_camera[100].isApprox(cloud.points_camera[100], 1e-5f));
  }
  Mutator mutator(260);
  Outcomes outcomes;
  for (int i = 0; i < 900; ++i) {
    const std::string& seed = seeds[i % seeds.size()];
    const std::string input = mutator.mutate(seed, 200);  // the text header
    writeBytes(path, input);
    // LZF restores at most ~88 bytes per byte; each point becomes 12 bytes.
    expectCleanOutcome(
        path, input.size(), 2 * 100.0, "pcd " + std::to_string(i),
        [&] {
          const pe::OrganizedCloud read = pe::readOrganizedPcd(path);
          ASSERT_EQ(read.points_camera.size(), static_cast<size_t>(read.width) * read.height);
          ASSERT_GE(read.height, 2);
          ASSERT_LE(read.width, pe::kMaxDepthImageSide);
        },
        &outcomes);
  }
  EXPECT_GT(outcomes.refused, 200);
  EXPECT_GT(outcomes.accepted, 50);
}

TEST(Fuzz, MutatedMapsAndPolyhedraAreLoadedOrRefusedWithOneLine) {
  const TempDir dir;
  pe::WorldMap map(pe::testing::unionEverythingConfig(1.0));
  using pe::FaceType;
  map.integrate(pe::testing::boxPolyhedron({-0.7, -0.4, -0.3}, {0.6, 0.5, 0.4},
                                           pe::testing::allOf(FaceType::kFrontierFar)),
                Eigen::Isometry3d::Identity());
  map.integrate(pe::testing::boxPolyhedron(
                    {0.2, -0.2, -0.2}, {1.3, 0.3, 0.3},
                    {FaceType::kObstacle, FaceType::kObstacle, FaceType::kFrontierSide,
                     FaceType::kFrontierSide, FaceType::kObstacle, FaceType::kFrontierFar}),
                Eigen::Isometry3d(Eigen::Translation3d(0.5, 0.0, 0.0)));
  ASSERT_GE(map.blocks().size(), 3u);
  pe::saveMap(dir.path + "/map.ply", map);
  pe::writePolyhedronPly(dir.path + "/surface.ply", map.surface(), pe::PlyEncoding::kAscii);
  const std::string map_seed = fileBytes(dir.path + "/map.ply");
  const std::string ascii_seed = fileBytes(dir.path + "/surface.ply");
  // The seeds' own heap per byte, loaded: the bound for their mutations is a few times that.
  const std::string path = dir.path + "/mutated.ply";
  double map_per_byte = 0.0;
  {
    writeBytes(path, map_seed);
    pe::testing::resetPeakHeap();
    const size_t before = pe::testing::heapInUse();
    pe::loadMap(path);
    map_per_byte = static_cast<double>(pe::testing::peakHeapSince() - before) / map_seed.size();
  }
  Mutator mutator(2600);
  Outcomes maps, polyhedra;
  const size_t header = map_seed.find("end_header") + 11;
  for (int i = 0; i < 500; ++i) {
    const std::string input = mutator.mutate(map_seed, header);
    writeBytes(path, input);
    expectCleanOutcome(
        path, input.size(), 3 * map_per_byte, "map " + std::to_string(i),
        [&] {
          const pe::WorldMap loaded = pe::loadMap(path);
          for (const auto& entry : loaded.blocks()) ASSERT_EQ(pe::blockDefect(entry.second), "");
        },
        &maps);
  }
  for (int i = 0; i < 400; ++i) {
    const std::string input = mutator.mutate(ascii_seed, ascii_seed.find("end_header"));
    writeBytes(path, input);
    expectCleanOutcome(
        path, input.size(), 64.0, "ply " + std::to_string(i),
        [&] {
          const pe::Polyhedron read = pe::readPolyhedronPly(path);
          for (const auto& v : read.vertices) ASSERT_TRUE(v.allFinite());
          for (const auto& face : read.faces) {
            for (int index : face) ASSERT_TRUE(index >= 0 && index < read.vertexCount());
          }
        },
        &polyhedra);
  }
  EXPECT_GT(maps.refused, 200);
  EXPECT_GT(maps.accepted, 5);
  EXPECT_GT(polyhedra.refused, 100);
  EXPECT_GT(polyhedra.accepted, 50);
}

TEST(Fuzz, MutatedTumFoldersAreReadOrRefusedWithOneLine) {
  const TempDir dir;
  std::ostringstream depth_list, truth;
  depth_list << "# depth maps\n# file\n# timestamp filename\n";
  truth << "# ground truth trajectory\n# timestamp tx ty tz qx qy qz qw\n";
  for (int i = 0; i < 6; ++i) {
    depth_list << std::fixed << 1305031102.1 + 0.1 * i << " depth/" << i << ".png\n";
    for (int j = 0; j < 3; ++j) {
      truth << std::fixed << 1305031102.09 + 0.1 * i + 0.01 * j << " " << 0.1 * i << " 0.5 1.2 "
            << "0 0 0.3826834 0.9238795\n";
    }
  }
  const std::vector<std::string> seeds = {depth_list.str(), truth.str()};
  const char* names[2] = {"depth.txt", "groundtruth.txt"};
  Mutator mutator(26000);
  Outcomes outcomes;
  for (int i = 0; i < 600; ++i) {
    const int which = i % 2;
    const std::string input = mutator.mutate(seeds[which]);
    writeBytes(dir.path + "/" + names[which], input);
    writeBytes(dir.path + "/" + names[1 - which], seeds[1 - which]);
    const std::string folder = dir.path;
    pe::testing::resetPeakHeap();
    try {
      const pe::TumSequence sequence = pe::readTumSequence(folder);
      ++outcomes.accepted;
      for (const pe::TumFrame& frame : sequence.frames) {
        EXPECT_TRUE(std::isfinite(frame.stamp) && frame.stamp > 0.0);
        EXPECT_TRUE(frame.T_world_camera.matrix().allFinite());
        EXPECT_NEAR((frame.T_world_camera.linear() * frame.T_world_camera.linear().transpose() -
                     Eigen::Matrix3d::Identity())
                        .norm(),
                    0.0, 1e-6);
        const std::string relative = frame.depth_path.substr(folder.size() + 1);
        EXPECT_EQ(frame.depth_path.rfind(folder + "/", 0), 0u) << frame.depth_path;
        EXPECT_NE(relative.substr(0, 1), "/") << frame.depth_path;
        EXPECT_EQ(("/" + relative + "/").find("/../"), std::string::npos) << frame.depth_path;
        EXPECT_LE(frame.pose_offset_s, 0.02);
      }
    } catch (const std::runtime_error& error) {
      ++outcomes.refused;
      const std::string message = error.what();
      EXPECT_EQ(message.find('\n'), std::string::npos) << message;
      EXPECT_EQ(message.rfind(folder + "/", 0), 0u) << "names the file: " << message;
    }
    EXPECT_LE(pe::testing::peakHeapSince(), 64 * input.size() + kSlackBytes);
  }
  EXPECT_GT(outcomes.refused, 100);
  EXPECT_GT(outcomes.accepted, 100);
  // The examples, each named.
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"1305031102.1 ../x.png\n", "not a path inside the dataset folder"},
      {"1305031102.1 /etc/passwd\n", "not a path inside the dataset folder"},
      {"nan depth/0.png\n", "not a finite number"},
      {"1e400 depth/0.png\n", "not a finite number"},
      {"-5 depth/0.png\n", "allowed"},
  };
  writeBytes(dir.path + "/groundtruth.txt", seeds[1]);
  for (const auto& c : cases) {
    writeBytes(dir.path + "/depth.txt", c.first);
    try {
      pe::readTumSequence(dir.path);
      ADD_FAILURE() << c.first << " was read";
    } catch (const std::runtime_error& error) {
      EXPECT_NE(std::string(error.what()).find(c.second), std::string::npos) << error.what();
      EXPECT_NE(std::string(error.what()).find("depth.txt line 1"), std::string::npos)
          << error.what();
    }
  }
  writeBytes(dir.path + "/depth.txt", seeds[0]);
  writeBytes(dir.path + "/groundtruth.txt", "nan 0 0 0 0 0 0 1\n");
  EXPECT_THROW(pe::readTumSequence(dir.path), std::runtime_error);
}

// Depth frames with hostile numbers, intrinsics and poses through the whole pipeline: each is
// integrated or refused with a reason, in bounded time; a refused frame leaves the map byte for
// byte as it was, an integrated one leaves it loadable (every block valid).
TEST(Fuzz, HostileFramesLeaveTheMapAsItWasOrValid) {
  const TempDir dir;
  pe::PinholeIntrinsics k;
  const pe::DepthImage good = roomFrame(64, 48, &k);
  pe::WorldMapConfig map_config;
  map_config.block_size = 2.0;
  pe::ScanToPolyhedronConfig scan_config;
  scan_config.reduction.target_faces = 300;
  scan_config.preparation.frontier_distance = 3.0;
  pe::MappingPipeline pipeline(scan_config, pe::WorldMap(map_config));
  const Eigen::Isometry3d pose = pe::testing::lookAlongX({-1.0, 0.0, 0.0});
  ASSERT_TRUE(pipeline.process(good, k, pose).integration.keyframe);
  const std::string saved = dir.path + "/map.ply";
  pe::saveMap(saved, pipeline.map());
  std::string reference = fileBytes(saved);

  Mutator mutator(260000);
  const float hostile[] = {NAN,   INFINITY, -INFINITY, -1.0f, 0.0f,
                           1e30f, -1e30f,   1e-30f,    3e38f, 25.0f};
  const double hostile_numbers[] = {NAN, INFINITY, -1.0, 0.0, 1e-300, 1e300, 1e5, 1e9, -1e9};
  int refused = 0, integrated = 0;
  for (int i = 0; i < 160; ++i) {
    pe::DepthImage depth = good;
    pe::PinholeIntrinsics intrinsics = k;
    Eigen::Isometry3d T =
        pe::testing::lookAlongX({-1.0 + 0.3 * (i % 5), 0.1 * (i % 3), 0.0}, 0.4 * (i % 7));
    switch (i % 4) {
      case 0: {  // values: a share of the pixels hostile, or all of them
        const float value = hostile[mutator.below(std::size(hostile))];
        const size_t every = 1 + mutator.below(40);
        for (size_t p = mutator.below(every); p < depth.depth_m.size(); p += every)
          depth.depth_m[p] = value;
        break;
      }
      case 1: {  // an intrinsic
        double* field[] = {&intrinsics.fx, &intrinsics.fy, &intrinsics.cx, &intrinsics.cy};
        *field[mutator.below(4)] = hostile_numbers[mutator.below(std::size(hostile_numbers))];
        break;
      }
      case 2: {  // the pose: translation or rotation
        const double value = hostile_numbers[mutator.below(std::size(hostile_numbers))];
        if (mutator.below(2) == 0) {
          T.translation()[mutator.below(3)] = value;
        } else {
          T.linear()(mutator.below(3), mutator.below(3)) = value;
        }
        break;
      }
      default:  // the image's size against its values
        depth.width = static_cast<int>(mutator.below(3)) == 0 ? 0 : depth.width + 1;
        break;
    }
    const auto start = std::chrono::steady_clock::now();
    pe::FrameReport report;
    EXPECT_NO_THROW(report = pipeline.process(depth, intrinsics, T)) << i;
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    EXPECT_LT(seconds, map_config.integration_timeout + 5.0) << i << ": " << report.status;
    pe::saveMap(saved, pipeline.map());
    const std::string now = fileBytes(saved);
    if (!report.ok) {
      ++refused;
      EXPECT_FALSE(report.status.empty());
      EXPECT_EQ(report.status.find('\n'), std::string::npos) << report.status;
      EXPECT_EQ(now, reference) << i << ": a refused frame changed the map: " << report.status;
    } else {
      integrated += report.integration.keyframe ? 1 : 0;
      const pe::WorldMap loaded = pe::loadMap(saved);  // every block valid, or it throws
      EXPECT_EQ(loaded.blocks().size(), pipeline.map().blocks().size());
      reference = now;
    }
  }
  EXPECT_GT(refused, 60);
  EXPECT_GT(integrated, 5);
}
