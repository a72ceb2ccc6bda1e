#include "polyhedral_exploration/core/tum_dataset.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "polyhedral_exploration/core/rigid_pose.h"

namespace polyhedral_exploration {
namespace {

struct Pose {
  double stamp;
  Eigen::Isometry3d T_world_camera;
};

std::vector<std::vector<std::string>> readRows(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot read");
  std::vector<std::vector<std::string>> rows;
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream words(line);
    std::vector<std::string> row;
    for (std::string word; words >> word;) row.push_back(word);
    if (!row.empty()) rows.push_back(row);
  }
  return rows;
}

}  // namespace

TumSequence readTumSequence(const std::string& folder, double max_offset_s) {
  const std::string depth_list = folder + "/depth.txt", truth_list = folder + "/groundtruth.txt";
  std::vector<Pose> poses;
  for (const auto& row : readRows(truth_list)) {
    if (row.size() != 8)
      throw std::runtime_error(truth_list + ": a line is not 'stamp tx ty tz qx qy qz qw'");
    try {
      std::vector<double> v;
      for (const auto& word : row) v.push_back(std::stod(word));
      poses.push_back(
          {v[0], poseFromTranslationQuaternion(v[1], v[2], v[3], v[4], v[5], v[6], v[7])});
    } catch (const std::exception& error) {
      throw std::runtime_error(truth_list + ": " + error.what());
    }
  }
  std::sort(poses.begin(), poses.end(),
            [](const Pose& a, const Pose& b) { return a.stamp < b.stamp; });
  TumSequence sequence;
  for (const auto& row : readRows(depth_list)) {
    if (row.size() < 2) throw std::runtime_error(depth_list + ": a line is not 'stamp filename'");
    const double stamp = std::stod(row[0]);
    const auto after = std::lower_bound(poses.begin(), poses.end(), stamp,
                                        [](const Pose& p, double s) { return p.stamp < s; });
    const Pose* nearest = nullptr;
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
    frame.depth_path = folder + "/" + row[1];
    frame.T_world_camera = nearest->T_world_camera;
    frame.pose_offset_s = std::abs(nearest->stamp - stamp);
    sequence.frames.push_back(frame);
  }
  std::sort(sequence.frames.begin(), sequence.frames.end(),
            [](const TumFrame& a, const TumFrame& b) { return a.stamp < b.stamp; });
  return sequence;
}

}  // namespace polyhedral_exploration
