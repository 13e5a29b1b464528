#pragma once
// Small readers shared by the components' configuration loaders (kept out of config.hpp,
// which every translation unit includes).
#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include "dtr/common/config.hpp"

namespace dtr {

// The directory of a configuration file ("." for a bare file name).
std::string directory_of(const std::string& file);
// A path from a configuration file: absolute (or empty) as it is, else relative to `base_dir`
// (the file's directory).
std::string resolve_beside(const std::string& base_dir, const std::string& path);

// Required list of exactly N numbers as a fixed-size array.
template <std::size_t N>
std::array<double, N> get_array(const ConfigNode& node, const std::string& key) {
  const std::vector<double> v = node.get_list<double>(key, N);
  std::array<double, N> a{};
  for (std::size_t i = 0; i < N; ++i) a[i] = v[i];
  return a;
}

}  // namespace dtr
