// Internal helper (not installed): strict, key-naming access to a YAML tree.
#pragma once

#include <cmath>
#include <initializer_list>
#include <set>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "ascent_planner/io/config_loader.h"

namespace ascent_planner {
namespace detail {

/// A YAML map plus its dotted path, for messages such as "via200.yaml: airship.volume_m3: ...".
class YamlMap {
 public:
  YamlMap(YAML::Node node, std::string path, std::string source)
      : node_(std::move(node)), path_(std::move(path)), source_(std::move(source)) {
    if (!node_ || !node_.IsMap()) fail(path_.empty() ? "top level must be a map" : "must be a map");
  }

  [[noreturn]] void fail(const std::string& what, const std::string& key = "") const {
    throw InputError(source_ + ": " + (key.empty() ? path_ : qualified(key)) +
                     (path_.empty() && key.empty() ? "" : ": ") + what);
  }
  std::string qualified(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }

  bool has(const std::string& key) const { return static_cast<bool>(node_[key]); }

  YAML::Node require(const std::string& key) const {
    YAML::Node n = node_[key];
    if (!n) throw InputError(source_ + ": missing key '" + qualified(key) + "'");
    return n;
  }

  YamlMap map(const std::string& key) const { return YamlMap(require(key), qualified(key), source_); }

  double number(const std::string& key) const {
    YAML::Node n = require(key);
    double v;
    try {
      if (!n.IsScalar()) fail("must be a number", key);
      v = n.as<double>();
    } catch (const YAML::Exception&) {
      fail("must be a number (got '" + n.Scalar() + "')", key);
    }
    if (!std::isfinite(v)) fail("must be finite", key);
    return v;
  }
  double positive(const std::string& key) const {
    const double v = number(key);
    if (!(v > 0.0)) fail("must be positive (got " + std::to_string(v) + ")", key);
    return v;
  }
  double nonNegative(const std::string& key) const {
    const double v = number(key);
    if (v < 0.0) fail("must not be negative (got " + std::to_string(v) + ")", key);
    return v;
  }
  std::string text(const std::string& key) const {
    YAML::Node n = require(key);
    if (!n.IsScalar()) fail("must be a string", key);
    return n.as<std::string>();
  }
  bool boolean(const std::string& key) const {
    YAML::Node n = require(key);
    try {
      return n.as<bool>();
    } catch (const YAML::Exception&) {
      fail("must be true or false", key);
    }
  }
  std::vector<double> numbers(const std::string& key, std::size_t expected = 0) const {
    YAML::Node n = require(key);
    if (!n.IsSequence()) fail("must be a list of numbers", key);
    std::vector<double> out;
    for (std::size_t i = 0; i < n.size(); ++i) {
      double v;
      try {
        v = n[i].as<double>();
      } catch (const YAML::Exception&) {
        fail("entry " + std::to_string(i) + " must be a number", key);
      }
      if (!std::isfinite(v)) fail("entry " + std::to_string(i) + " must be finite", key);
      out.push_back(v);
    }
    if (expected && out.size() != expected)
      fail("must have " + std::to_string(expected) + " entries (got " + std::to_string(out.size()) + ")", key);
    return out;
  }
  /// Rejects keys not in the allowed list.
  void only(std::initializer_list<const char*> allowed) const {
    std::set<std::string> ok(allowed.begin(), allowed.end());
    for (const auto& kv : node_) {
      const std::string k = kv.first.as<std::string>();
      if (!ok.count(k)) throw InputError(source_ + ": unknown key '" + qualified(k) + "'");
    }
  }
  const YAML::Node& node() const { return node_; }
  const std::string& path() const { return path_; }
  const std::string& source() const { return source_; }

 private:
  YAML::Node node_;
  std::string path_, source_;
};

inline YAML::Node loadYamlFile(const std::string& path) {
  try {
    return YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw InputError(path + ": cannot open file");
  } catch (const YAML::Exception& e) {
    throw InputError(path + ": YAML syntax error: " + e.what());
  }
}

}  // namespace detail
}  // namespace ascent_planner
