// Reading a node's private parameters into typed fields: a parameter that is not set leaves the
// field's default; one set with the wrong type is an error, never the default silently.
#pragma once

#include <stdexcept>
#include <string>

#include <ros/node_handle.h>

namespace polyhedral_exploration {

// Reads `name` into `value` if it is set, and says whether it was.
template <class T>
bool readParameter(const ros::NodeHandle& nh, const std::string& name, T* value) {
  if (!nh.hasParam(name)) return false;
  if (!nh.getParam(name, *value)) {
    throw std::invalid_argument("parameter ~" + name + " has the wrong type");
  }
  return true;
}

// A number: a double, or an int ("1" in a launch file is an int).
inline bool readNumberParameter(const ros::NodeHandle& nh, const std::string& name, double* value) {
  if (!nh.hasParam(name)) return false;
  int as_int = 0;
  if (nh.getParam(name, *value)) return true;
  if (nh.getParam(name, as_int)) {
    *value = as_int;
    return true;
  }
  throw std::invalid_argument("parameter ~" + name + " must be a number");
}

}  // namespace polyhedral_exploration
