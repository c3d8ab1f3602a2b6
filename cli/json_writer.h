#pragma once
// A minimal ordered JSON object for the CLI's reports (no dependency for one small job).
#include <cmath>
#include <iomanip>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace sqe::cli {

class JsonObject {
 public:
  JsonObject& add(const std::string& key, double value) {
    std::ostringstream s;
    if (std::isfinite(value)) s << std::setprecision(17) << value;
    else s << "null";
    return raw(key, s.str());
  }
  JsonObject& add(const std::string& key, int value) { return raw(key, std::to_string(value)); }
  JsonObject& add(const std::string& key, long value) { return raw(key, std::to_string(value)); }
  JsonObject& add(const std::string& key, bool value) { return raw(key, value ? "true" : "false"); }
  JsonObject& add(const std::string& key, const std::string& value) { return raw(key, quote(value)); }
  JsonObject& add(const std::string& key, const char* value) { return raw(key, quote(value)); }
  JsonObject& add(const std::string& key, const JsonObject& value) { return raw(key, value.str()); }
  template <typename Int>
  JsonObject& add_array(const std::string& key, const std::vector<Int>& values) {
    std::string s = "[";
    for (size_t i = 0; i < values.size(); ++i) s += (i ? ", " : "") + std::to_string(values[i]);
    return raw(key, s + "]");
  }
  JsonObject& add_array(const std::string& key, const std::vector<double>& values) {
    std::ostringstream s;
    s << std::setprecision(17) << "[";
    for (size_t i = 0; i < values.size(); ++i) {
      if (i) s << ", ";
      if (std::isfinite(values[i])) s << values[i];
      else s << "null";
    }
    return raw(key, s.str() + "]");
  }
  JsonObject& add_array(const std::string& key, const std::vector<JsonObject>& values) {
    std::string s = "[";
    for (size_t i = 0; i < values.size(); ++i) s += (i ? ", " : "") + values[i].str();
    return raw(key, s + "]");
  }
  std::string str() const {
    std::string s = "{";
    for (size_t i = 0; i < entries_.size(); ++i) s += (i ? ", " : "") + quote(entries_[i].first) + ": " + entries_[i].second;
    return s + "}";
  }

  static std::string quote(const std::string& text) {
    std::string s = "\"";
    for (char c : text) {
      if (c == '"' || c == '\\') s += std::string("\\") + c;
      else if (c == '\n') s += "\\n";
      else if (static_cast<unsigned char>(c) < 0x20) {
        char buffer[8];
        std::snprintf(buffer, sizeof buffer, "\\u%04x", c);
        s += buffer;
      } else s += c;
    }
    return s + "\"";
  }

 private:
  JsonObject& raw(const std::string& key, std::string value) {
    entries_.emplace_back(key, std::move(value));
    return *this;
  }
  std::vector<std::pair<std::string, std::string>> entries_;
};

}  // namespace sqe::cli
