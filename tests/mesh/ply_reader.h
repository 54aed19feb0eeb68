#pragma once

// A small binary PLY reader, independent of assimp, for checking what a viewer would read.
#include <cstdint>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace cmgatlas::test {

struct PlyData {
  std::vector<std::string> vertex_properties;           // in file order
  std::vector<std::map<std::string, double>> vertices;  // property -> value
  std::vector<std::vector<int>> faces;
};

inline PlyData read_binary_ply(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot open " + path);
  std::string line;
  PlyData d;
  std::vector<std::pair<std::string, std::string>> props;  // (type, name)
  size_t nv = 0, nf = 0;
  std::string element;
  std::getline(in, line);
  if (line != "ply") throw std::runtime_error("not a PLY");
  while (std::getline(in, line) && line != "end_header") {
    std::istringstream is(line);
    std::string word;
    is >> word;
    if (word == "format") {
      std::string fmt;
      is >> fmt;
      if (fmt != "binary_little_endian") throw std::runtime_error("not binary little-endian: " + fmt);
    } else if (word == "element") {
      size_t n;
      is >> element >> n;
      (element == "vertex" ? nv : nf) = n;
    } else if (word == "property" && element == "vertex") {
      std::string type, name;
      is >> type >> name;
      props.emplace_back(type, name);
      d.vertex_properties.push_back(name);
    } else if (word == "property" && element == "face") {
      std::string list, count_type, index_type;
      is >> list >> count_type >> index_type;
      if (list != "list" || count_type != "uchar" || index_type != "int")
        throw std::runtime_error("unexpected face list");
    }
  }
  auto read = [&](const std::string& type) -> double {
    if (type == "float") {
      float v;
      in.read(reinterpret_cast<char*>(&v), 4);
      return v;
    }
    if (type == "uchar") {
      std::uint8_t v;
      in.read(reinterpret_cast<char*>(&v), 1);
      return v;
    }
    if (type == "int") {
      std::int32_t v;
      in.read(reinterpret_cast<char*>(&v), 4);
      return v;
    }
    throw std::runtime_error("unsupported PLY type " + type);
  };
  for (size_t i = 0; i < nv; ++i) {
    std::map<std::string, double> v;
    for (const auto& [type, name] : props) v[name] = read(type);
    d.vertices.push_back(std::move(v));
  }
  for (size_t i = 0; i < nf; ++i) {
    const int n = static_cast<int>(read("uchar"));
    std::vector<int> f;
    for (int k = 0; k < n; ++k) f.push_back(static_cast<int>(read("int")));
    d.faces.push_back(std::move(f));
  }
  if (!in) throw std::runtime_error("PLY ended early: " + path);
  in.peek();
  if (!in.eof()) throw std::runtime_error("PLY has trailing bytes: " + path);
  return d;
}

}  // namespace cmgatlas::test
