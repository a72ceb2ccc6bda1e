#include "polyhedral_exploration/core/tum_dataset.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "polyhedral_exploration/core/rigid_pose.h"
#include "polyhedral_exploration/core/value_check.h"

namespace polyhedral_exploration {
namespace {

struct Row {
  int line;  // 1-based line number in its file
  std::vector<std::string> words;
};

std::vector<Row> readRows(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot read");
  std::vector<Row> rows;
  int number = 0;
  for (std::string line; std::getline(in, line);) {
    ++number;
    if (line.empty() || line[0] == '#') continue;
    std::istringstream words(line);
    Row row{number, {}};
    for (std::string word; words >> word;) row.words.push_back(word);
    if (!row.words.empty()) rows.push_back(row);
  }
  return rows;
}

// A timestamp in Unix seconds: finite and positive.
double stampOf(const std::string& where, const std::string& text) {
  const double stamp = parseFiniteNumber(where + ": timestamp", text);
  requireInRange(where + ": timestamp", stamp, aboveRange(0.0, 1e11), "s");
  return stamp;
}

// A depth image's path from depth.txt, inside `folder`: relative, without "..".
std::string pathInside(const std::string& folder, const std::string& where,
                       const std::string& relative) {
  bool escapes = relative.empty() || relative[0] == '/';
  std::istringstream parts(relative);
  for (std::string part; std::getline(parts, part, '/');) escapes = escapes || part == "..";
  if (escapes) {
    throw std::invalid_argument(where + ": '" + relative.substr(0, 80) +
                                "' is not a path inside the dataset folder");
  }
  return folder + "/" + relative;
}

}  // namespace

std::vector<TumPose> readTumTrajectory(const std::string& path) {
  std::vector<TumPose> poses;
  try {
    for (const Row& row : readRows(path)) {
      const std::string where = path + " line " + std::to_string(row.line);
      if (row.words.size() != 8) {
        throw std::invalid_argument(where + ": not 'timestamp tx ty tz qx qy qz qw'");
      }
      double v[7];
      for (int i = 0; i < 7; ++i) v[i] = parseFiniteNumber(where, row.words[i + 1]);
      try {
        poses.push_back({stampOf(where, row.words[0]),
                         poseFromTranslationQuaternion(v[0], v[1], v[2], v[3], v[4], v[5], v[6])});
      } catch (const std::invalid_argument& error) {
        throw std::invalid_argument(where + ": " + error.what());
      }
    }
  } catch (const std::invalid_argument& error) {
    throw std::runtime_error(error.what());
  }
  if (poses.empty()) throw std::runtime_error(path + ": no pose");
  return poses;
}

TumSequence readTumSequence(const std::string& folder, double max_offset_s) {
  const std::string depth_list = folder + "/depth.txt", truth_list = folder + "/groundtruth.txt";
  std::vector<TumPose> poses = readTumTrajectory(truth_list);
  try {
    std::sort(poses.begin(), poses.end(),
              [](const TumPose& a, const TumPose& b) { return a.stamp < b.stamp; });
    TumSequence sequence;
    for (const Row& row : readRows(depth_list)) {
      const std::string where = depth_list + " line " + std::to_string(row.line);
      if (row.words.size() != 2) throw std::invalid_argument(where + ": not 'timestamp filename'");
      const double stamp = stampOf(where, row.words[0]);
      const std::string depth_path = pathInside(folder, where, row.words[1]);
      const auto after = std::lower_bound(poses.begin(), poses.end(), stamp,
                                          [](const TumPose& p, double s) { return p.stamp < s; });
      const TumPose* nearest = nullptr;
      if (after != poses.end()) nearest = &*after;
      if (after != poses.begin() &&
          (nearest == nullptr || stamp - (after - 1)->stamp < nearest->stamp - stamp)) {
        nearest = &*(after - 1);
      }
      if (nearest == nullptr || std::abs(nearest->stamp - stamp) > max_offset_s) {
        ++sequence.frames_without_pose;
        continue;
      }
      TumFrame frame;
      frame.stamp = stamp;
      frame.depth_path = depth_path;
      frame.T_world_camera = nearest->T_world_camera;
      frame.pose_offset_s = std::abs(nearest->stamp - stamp);
      sequence.frames.push_back(frame);
    }
    std::sort(sequence.frames.begin(), sequence.frames.end(),
              [](const TumFrame& a, const TumFrame& b) { return a.stamp < b.stamp; });
    return sequence;
  } catch (const std::invalid_argument& error) {
    throw std::runtime_error(error.what());
  }
}

}  // namespace polyhedral_exploration
