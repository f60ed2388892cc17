// parseStl, the in-memory form of readStl (used by the STL fuzz harness), and the inputs the
// hardening work made readStl refuse.

#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <string>

#include "arcik/collision/obstacle.hpp"
#include "arcik/errors.hpp"

using namespace arcik;

namespace {

const std::string kTetra =
    "solid t\n"
    "facet normal 0 0 0\n outer loop\n  vertex 0 0 0\n  vertex 10 0 0\n  vertex 0 10 0\n endloop\nendfacet\n"
    "facet normal 0 0 0\n outer loop\n  vertex 0 0 0\n  vertex 0 0 10\n  vertex 10 0 0\n endloop\nendfacet\n"
    "endsolid t\n";

std::string binaryOne(float big) {
  std::string s(80, '\0');
  const std::uint32_t n = 1;
  s.append(reinterpret_cast<const char*>(&n), 4);
  const float f[12] = {0, 0, 0, 0, 0, 0, big, 0, 0, 0, big, 0};
  s.append(reinterpret_cast<const char*>(f), sizeof f);
  s.append(2, '\0');
  return s;
}

std::string errorOf(const std::string& data, double scale = 1.0) {
  try {
    parseStl(data, "mem.stl", scale);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("parseStl reads what readStl reads", "[collision][mesh]") {
  const std::string path = std::string(ARCIK_SOURCE_DIR) + "/scenes/meshes/cube20.stl";
  std::ifstream f(path, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  const TriangleMesh a = readStl(path, 1.5), b = parseStl(bytes, "cube", 1.5);
  REQUIRE(a.vertices.size() == b.vertices.size());
  REQUIRE(a.triangles.size() == b.triangles.size());
  for (std::size_t i = 0; i < a.vertices.size(); ++i) CHECK(a.vertices[i] == b.vertices[i]);
  for (std::size_t i = 0; i < a.triangles.size(); ++i) CHECK(a.triangles[i] == b.triangles[i]);
  CHECK(parseStl(kTetra, "t").triangles.size() == 2);
}

TEST_CASE("parseStl errors name the display name", "[collision][mesh]") {
  CHECK(errorOf("") == "STL file 'mem.stl': is empty");
  CHECK(errorOf("solid x\nendsolid x\n") == "STL file 'mem.stl': contains no triangles");
  CHECK_THROWS_AS(parseStl(kTetra, "t", 0.0), ParameterError);
  CHECK_THROWS_AS(parseStl(kTetra, "t", NAN), ParameterError);
}

TEST_CASE("a vertex that overflows once scaled is an error, not an infinite mesh", "[collision][mesh][edge]") {
  // Finite in the file (3e38 is a valid float), infinite times 1e300: the scale is refused
  // above 1e9, and every vertex once scaled must lie within +-1e9 mm.
  CHECK(errorOf(binaryOne(3e38f), 1e300).find("scale must be a finite number in (0, 1e9]") != std::string::npos);
  CHECK(errorOf(binaryOne(3e38f), 1.0).find("beyond +-1e9 mm once scaled") != std::string::npos);
  CHECK(errorOf(binaryOne(1e9f), 1.0).empty());
}

TEST_CASE("readStl refuses devices instead of reading them forever", "[collision][mesh][edge]") {
  // /dev/zero would never end; a directory would read as empty.
  std::string what;
  try {
    readStl("/dev/zero");
  } catch (const Error& e) {
    what = e.what();
  }
  CHECK(what == "STL file '/dev/zero': is not a regular file");
  CHECK_THROWS_AS(readStl(ARCIK_SOURCE_DIR), Error);
}

namespace {

std::string facet(double z) {
  char buf[256];
  std::snprintf(buf, sizeof buf,
                "facet normal 0 0 1\n outer loop\n  vertex 0 0 %g\n  vertex 10 0 %g\n  vertex 0 10 %g\n endloop\nendfacet\n",
                z, z, z);
  return buf;
}

// A binary STL of `held` triangles whose header announces `announced`.
std::string binaryAnnouncing(std::uint32_t announced, std::uint32_t held, const std::string& header = "") {
  std::string s(80, '\0');
  std::memcpy(&s[0], header.data(), std::min<std::size_t>(header.size(), 80));
  s.append(reinterpret_cast<const char*>(&announced), 4);
  for (std::uint32_t i = 0; i < held; ++i) {
    const float z = static_cast<float>(i);
    const float f[12] = {0, 0, 1, 0, 0, z, 10, 0, z, 0, 10, z};
    s.append(reinterpret_cast<const char*>(f), sizeof f);
    s.append(2, '\0');
  }
  return s;
}

}  // namespace

TEST_CASE("E26 an ASCII STL with several solids keeps every solid", "[collision][mesh][edge]") {
  // Exporters write one solid per part; the names on endsolid need not match; blank lines between.
  const std::string two = "solid plate\n" + facet(0) + "endsolid plate\n\n  \nsolid lid\n" + facet(5) + facet(9) +
                          "endsolid other_name\n";
  CHECK(parseStl(two, "two").triangles.size() == 3);
  CHECK(parseStl("solid\n" + facet(0) + "endsolid\nsolid\n" + facet(1) + "endsolid", "bare").triangles.size() == 2);
  CHECK(parseStl("\r\n  solid crlf\r\n" + facet(0) + "endsolid crlf\r\n", "crlf").triangles.size() == 1);
  // Garbage between the blocks, a solid inside a solid, a missing final endsolid: errors.
  CHECK_THAT(errorOf("solid a\n" + facet(0) + "endsolid a\ngarbage\nsolid b\n" + facet(1) + "endsolid b\n"),
             Catch::Contains("line 10: unexpected 'garbage' after the 'endsolid' of solid 1"));
  CHECK_THAT(errorOf("solid a\n" + facet(0) + "endsolid a\n" + facet(1)),
             Catch::Contains("unexpected 'facet' after the 'endsolid' of solid 1"));
  CHECK_THAT(errorOf("solid a\n" + facet(0) + "solid b\n" + facet(1) + "endsolid b\n"),
             Catch::Contains("'solid' inside solid 1 (its 'endsolid' is missing)"));
  CHECK_THAT(errorOf("solid a\n" + facet(0) + "endsolid a\nsolid b\n" + facet(1)),
             Catch::Contains("truncated ASCII STL: no 'endsolid' for solid 2"));
}

TEST_CASE("E26 a binary STL must hold exactly the triangles its header announces", "[collision][mesh][edge]") {
  CHECK(parseStl(binaryAnnouncing(2, 2), "ok").triangles.size() == 2);
  // Fewer announced than held: the rest would be dropped silently.
  CHECK(errorOf(binaryAnnouncing(1, 3)) ==
        "STL file 'mem.stl': binary STL with trailing data: the header announces 1 triangles (134 bytes) but the "
        "file has 234 bytes (3 triangles)");
  CHECK(errorOf(binaryAnnouncing(3, 1)) ==
        "STL file 'mem.stl': truncated binary STL: the header announces 3 triangles (234 bytes) but the file has "
        "134 bytes (1 triangles)");
  CHECK_THAT(errorOf(binaryAnnouncing(1, 1) + "xyz"), Catch::Contains("(1 triangles and 3 bytes)"));
  // The same when the header starts with "solid" (binary bytes: not read as ASCII).
  CHECK_THAT(errorOf(binaryAnnouncing(1, 2, "solid exported by a CAD tool")),
             Catch::Contains("header announces 1 triangles (134 bytes) but the file has 184 bytes (2 triangles)"));
  CHECK(parseStl(binaryAnnouncing(2, 2, "solid exported by a CAD tool"), "s").triangles.size() == 2);
}

TEST_CASE("E23 mesh scale times coordinates stays within +-1e9 mm", "[collision][mesh][edge]") {
  CHECK(parseStl(kTetra, "t", 1e8).vertices.size() == 4);  // 10 * 1e8 = 1e9: the limit
  CHECK_THAT(errorOf(kTetra, 1e9), Catch::Contains("has a vertex beyond +-1e9 mm once scaled (1e+10 mm)"));
  CHECK_THROWS_WITH(parseStl(kTetra, "t", 1e10), Catch::Contains("scale must be a finite number in (0, 1e9]"));
}
