// A small streaming JSON writer for the tools' stats files (no dependency).
#pragma once

#include <cmath>
#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

namespace polyhedral_exploration {

class JsonWriter {
 public:
  JsonWriter& beginObject() { return open('{'); }
  JsonWriter& endObject() { return close('}'); }
  JsonWriter& beginArray() { return open('['); }
  JsonWriter& endArray() { return close(']'); }
  JsonWriter& key(const std::string& name) {
    separate();
    string(name);
    out_ << ':';
    after_key_ = true;
    return *this;
  }
  JsonWriter& value(const std::string& text) {
    separate();
    string(text);
    return *this;
  }
  JsonWriter& value(const char* text) { return value(std::string(text)); }
  JsonWriter& value(bool flag) {
    separate();
    out_ << (flag ? "true" : "false");
    return *this;
  }
  JsonWriter& value(double number) {
    separate();
    if (std::isfinite(number)) {
      char buffer[32];
      std::snprintf(buffer, sizeof(buffer), "%.6g", number);
      out_ << buffer;
    } else {
      out_ << "null";  // JSON has no infinity
    }
    return *this;
  }
  JsonWriter& value(int number) { return integer(number); }
  JsonWriter& value(long number) { return integer(number); }
  JsonWriter& value(long long number) { return integer(number); }
  JsonWriter& value(unsigned long number) { return integer(static_cast<long long>(number)); }
  template <class T>
  JsonWriter& field(const std::string& name, const T& v) {
    key(name);
    return value(v);
  }
  std::string str() const { return out_.str(); }

 private:
  template <class T>
  JsonWriter& integer(T number) {
    separate();
    out_ << number;
    return *this;
  }
  JsonWriter& open(char bracket) {
    separate();
    out_ << bracket;
    first_.push_back(true);
    return *this;
  }
  JsonWriter& close(char bracket) {
    out_ << bracket;
    first_.pop_back();
    return *this;
  }
  void separate() {
    if (after_key_) {
      after_key_ = false;
      return;
    }
    if (!first_.empty()) {
      if (!first_.back()) out_ << ',';
      first_.back() = false;
    }
  }
  void string(const std::string& text) {
    out_ << '"';
    for (char c : text) {
      switch (c) {
        case '"':
          out_ << "\\\"";
          break;
        case '\\':
          out_ << "\\\\";
          break;
        case '\n':
          out_ << "\\n";
          break;
        case '\t':
          out_ << "\\t";
          break;
        default:
          if (static_cast<unsigned char>(c) < 0x20) {
            char buffer[8];
            std::snprintf(buffer, sizeof(buffer), "\\u%04x", c);
            out_ << buffer;
          } else {
            out_ << c;
          }
      }
    }
    out_ << '"';
  }

  std::ostringstream out_;
  std::vector<bool> first_;
  bool after_key_ = false;
};

}  // namespace polyhedral_exploration
