// delmesh report and render: the page embeds the statistics --json prints,
// its arrays hold as many elements as the counts say (and as make's own
// statistics), bad input and refused paths write nothing (exit 2), a
// compared OUTPUT that is not the input's output marks no vertex, and render
// without a Chromium exits 2. The page in a browser: tests/browser/.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdlib>
#include <cstring>
#include <iterator>
#include <sstream>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include <fmt/format.h>

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>
#include <chrono>
#include <fstream>
#include <thread>
#include "cli_test_util.h"
#include "delmesh/core/indexed_mesh.h"
#include "delmesh/io/mesh_io.h"
#include "support/fixtures.h"

namespace delmesh::cli_test {
namespace {

using cli_report = CliTest;

constexpr std::string_view kDataOpen = R"(<script id="delmesh-data" type="application/json">)";
constexpr std::string_view kBlobsOpen = R"(<script id="delmesh-blobs" type="text/plain">)";

// The text of the page's first <script> that opens with `open`.
std::string script_text(const std::string& page, std::string_view open) {
  const std::size_t from = page.find(open);
  EXPECT_NE(from, std::string::npos) << open;
  if (from == std::string::npos) return {};
  const std::size_t begin = from + open.size();
  const std::size_t end = page.find("</script>", begin);
  EXPECT_NE(end, std::string::npos);
  return page.substr(begin, end - begin);
}

// The page's data object (the JSON between its script tags).
nlohmann::json page_data(const fs::path& html) {
  return parse_json(script_text(read_bytes(html), kDataOpen));
}

// Every array descriptor {type, count, offset, chars} in `j`, in page order.
void collect_arrays(const nlohmann::json& j, std::vector<nlohmann::json>& out) {
  if (j.is_object() && j.contains("type") && j.contains("count") && j.contains("offset")) {
    out.push_back(j);
    return;
  }
  if (j.is_structured())
    for (const auto& item : j) collect_arrays(item, out);
}

// Decoded byte length of a base64 array of the page's blobs.
std::size_t decoded_bytes(const nlohmann::json& array, const std::string& blobs) {
  const std::size_t offset = array["offset"], chars = array["chars"];
  EXPECT_LE(offset + chars, blobs.size());
  const std::string data = blobs.substr(offset, chars);
  EXPECT_EQ(
      data.find_first_not_of("ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/="),
      std::string::npos);
  std::size_t pad = 0;
  while (pad < data.size() && data[data.size() - 1 - pad] == '=') ++pad;
  return data.size() / 4 * 3 - pad;
}

bool page_missing(const RunResult& r) {
  return r.exit_code == 2 && contains_ci(r.err, "built without the report page");
}

TEST_F(cli_report, PageCarriesTheStatisticsAndArraysOfTheirCounts) {
  const fs::path in = tmp("knot.obj"), html = tmp("knot.html");
  ASSERT_EQ(run_delmesh({"generate", "torus-knot", "-o", in.string()}).exit_code, 0);
  const RunResult r = run_delmesh({"report", in.string(), "-o", html.string(), "--json", "-q"});
  if (page_missing(r)) GTEST_SKIP() << "delmesh built without the report page";
  ASSERT_EQ(r.exit_code, 0) << r.describe();
  const nlohmann::json stats = parse_json(r.out);
  const nlohmann::json data = page_data(html);
  // The same statistics, but for the seconds of writing the page itself.
  nlohmann::json printed = stats, embedded = data["stats"];
  printed["report"].erase("seconds");
  embedded["report"].erase("seconds");
  EXPECT_EQ(printed, embedded);
  const auto& rep = stats["report"];
  // make's own counts against the page's arrays.
  EXPECT_EQ(rep["nld_edges"]["input"], stats["make"]["nld_edges"]["before"]);
  EXPECT_EQ(rep["added_vertices"]["total"], stats["make"]["vertices_added"]);
  EXPECT_GT(rep["nld_edges"]["input"].get<int>(), 0);
  EXPECT_EQ(rep["nld_edges"]["output"], 0);
  const auto& input = data["meshes"]["input"];
  const auto& output = data["meshes"]["output"];
  EXPECT_EQ(input["nld"]["count"], 6 * rep["nld_edges"]["input"].get<std::size_t>());
  EXPECT_EQ(output["added"]["count"], 3 * rep["added_vertices"]["total"].get<std::size_t>());
  EXPECT_EQ(output["added_kind"]["count"], rep["added_vertices"]["total"]);
  EXPECT_EQ(input["positions"]["count"], 3 * stats["make"]["input"]["vertices"].get<std::size_t>());
  EXPECT_EQ(input["triangles"]["count"], 3 * stats["make"]["input"]["faces"].get<std::size_t>());
  // Every array's base64 is its own stretch of the blobs script, each right
  // after the one before, with as many bytes as its count says.
  const std::string blobs = script_text(read_bytes(html), kBlobsOpen);
  std::vector<nlohmann::json> arrays;
  collect_arrays(data["meshes"], arrays);
  ASSERT_GE(arrays.size(), 14u);  // positions, triangles or a patch, nld, ... per side
  std::vector<std::pair<std::size_t, std::size_t>> stretches;
  for (const auto& a : arrays) {
    EXPECT_EQ(decoded_bytes(a, blobs), a["count"].get<std::size_t>() * (a["type"] == "u8" ? 1 : 4))
        << a.dump();
    stretches.emplace_back(a["offset"], a["chars"]);
  }
  std::sort(stretches.begin(), stretches.end());
  std::size_t end = 0;
  for (const auto& [offset, chars] : stretches) {
    EXPECT_EQ(offset, end);
    end = offset + chars;
  }
  EXPECT_EQ(end, blobs.size());
  std::size_t corners = 0;
  for (const auto& c : output["angle_histogram"]) corners += c.get<std::size_t>();
  EXPECT_EQ(corners, 3 * stats["make"]["output"]["faces"].get<std::size_t>());
}

// Comparing a mesh far from Delaunay with itself draws its Voronoi cells:
// the walks' budget (as delmesh voronoi) keeps the layer linear in the faces,
// with a note. Unbudgeted, this 500-face mesh's page had 197 000 segments.
TEST_F(cli_report, VoronoiLayerOfAMeshFarFromDelaunayStaysLinear) {
  const fs::path in = tmp("double_fan.obj"), html = tmp("double_fan.html");
  const IndexedMesh fan = test::double_fan(250);
  write_mesh(in, fan.positions, fan.triangles);
  const RunResult r =
      run_delmesh({"report", in.string(), in.string(), "-o", html.string(), "--json", "-q"});
  if (page_missing(r)) GTEST_SKIP() << "delmesh built without the report page";
  ASSERT_EQ(r.exit_code, 0) << r.describe();
  const nlohmann::json rep = parse_json(r.out)["report"];
  const std::size_t faces = fan.triangles.size(), edges = 3 * faces / 2;
  const std::size_t segments = rep["voronoi_segments"].get<std::size_t>();
  EXPECT_GT(segments, edges);
  EXPECT_LE(segments, 2 * edges + 1024 + 4 * faces + 8 * edges);
  EXPECT_EQ(page_data(html)["meshes"]["output"]["voronoi"]["count"], 6 * segments);
  const std::string notes = rep["notes"].dump();
  EXPECT_TRUE(contains_ci(notes, "Voronoi cells were cut short")) << notes;
}

// A flat mesh of long slivers (planar-random's sweep): make's output lies in
// the plane of its input, so every distance to the input is exactly 0, and
// the page must say so (the searches stop at 0 instead of visiting every
// box of the slivers).
// From a review: a --view the page cannot parse left the page (and render's
// picture) blank with exit 0; and without --surface-report the JSON left
// self_intersecting_pairs out instead of null, as the README says.
TEST_F(cli_report, BadViewIsAUsageErrorAndAbsentLayersAreNull) {
  const fs::path in = tmp("knot.obj"), html = tmp("knot.html");
  ASSERT_EQ(run_delmesh({"generate", "torus-knot", "--faces", "2000", "-o", in.string()}).exit_code,
            0);
  for (const char* view : {"abc", "nan,0", "30", "30,20,10", "1e3,0"}) {
    for (const char* command : {"report", "render"}) {
      const fs::path out = tmp(std::string(command) == "report" ? "v.html" : "v.png");
      const RunResult r = run_delmesh({command, in.string(), "-o", out.string(), "--view", view});
      EXPECT_EQ(r.exit_code, 2) << command << " --view " << view << ": " << r.describe();
      EXPECT_TRUE(contains_ci(r.err, "view")) << r.describe();
      EXPECT_FALSE(fs::exists(out)) << command << " --view " << view;
    }
  }
  // A picture named other than .png would carry PNG bytes under that name.
  const RunResult jpg = run_delmesh({"render", in.string(), "-o", tmp("k.jpg").string()});
  EXPECT_EQ(jpg.exit_code, 2) << jpg.describe();
  EXPECT_FALSE(fs::exists(tmp("k.jpg")));
  const RunResult r = run_delmesh(
      {"report", in.string(), "-o", html.string(), "--json", "-q", "--view", "-45,12.5"});
  if (page_missing(r)) GTEST_SKIP() << "delmesh built without the report page";
  ASSERT_EQ(r.exit_code, 0) << r.describe();
  const nlohmann::json stats = parse_json(r.out);
  ASSERT_TRUE(stats["report"].contains("self_intersecting_pairs")) << r.out.substr(0, 2000);
  EXPECT_TRUE(stats["report"]["self_intersecting_pairs"].is_null());
  EXPECT_TRUE(stats["report"]["self_intersecting_faces"].is_null());
}

TEST_F(cli_report, FlatSliverMeshIsAtDistanceZeroFromItsOutput) {
  const fs::path in = tmp("flat.ply"), html = tmp("flat.html");
  ASSERT_EQ(
      run_delmesh({"generate", "planar-random", "--faces", "20000", "-o", in.string()}).exit_code,
      0);
  const RunResult r = run_delmesh({"report", in.string(), "-o", html.string(), "--json", "-q"});
  if (page_missing(r)) GTEST_SKIP() << "delmesh built without the report page";
  ASSERT_EQ(r.exit_code, 0) << r.describe();
  const nlohmann::json stats = parse_json(r.out);
  EXPECT_GT(stats["make"]["swaps"].get<std::size_t>(), 1000u);
  EXPECT_EQ(stats["report"]["max_distance_to_input"].get<double>(), 0.0);
}

// The elements of a page array (a descriptor into the blobs' base64).
template <class T>
std::vector<T> decode_array(const nlohmann::json& array, const std::string& blobs) {
  const char* type = sizeof(T) == 1 ? "u8" : std::is_same_v<T, float> ? "f32" : "u32";
  EXPECT_EQ(array["type"], type);
  const std::string text = blobs.substr(array["offset"], array["chars"]);
  std::string bytes;
  std::uint32_t bits = 0;
  int have = 0;
  for (const char c : text) {
    if (c == '=') break;
    const std::size_t digit =
        std::string_view("ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/")
            .find(c);
    bits = bits << 6 | static_cast<std::uint32_t>(digit);
    if ((have += 6) >= 8) bytes.push_back(static_cast<char>(bits >> (have -= 8) & 0xff));
  }
  std::vector<T> out(array["count"].get<std::size_t>());
  EXPECT_EQ(bytes.size(), out.size() * sizeof(T));
  if (!out.empty())  // memcpy to the null data() of an empty vector is undefined
    std::memcpy(out.data(), bytes.data(), std::min(bytes.size(), out.size() * sizeof(T)));
  return out;
}
std::vector<float> decode_floats(const nlohmann::json& array, const std::string& blobs) {
  return decode_array<float>(array, blobs);
}

// The output's faces as the page gives them: the whole list, or the input's
// with the patch applied.
std::vector<std::uint32_t> page_output_triangles(const nlohmann::json& data,
                                                 const std::string& blobs) {
  const nlohmann::json& out = data["meshes"]["output"];
  if (out["triangle_patch"].is_null()) return decode_array<std::uint32_t>(out["triangles"], blobs);
  const nlohmann::json& patch = out["triangle_patch"];
  std::vector<std::uint32_t> tri =
      decode_array<std::uint32_t>(data["meshes"]["input"]["triangles"], blobs);
  const std::vector<std::uint32_t> changed = decode_array<std::uint32_t>(patch["changed"], blobs);
  const std::vector<std::uint32_t> corners =
      decode_array<std::uint32_t>(patch["changed_triangles"], blobs);
  const std::vector<std::uint32_t> appended = decode_array<std::uint32_t>(patch["appended"], blobs);
  tri.resize(3 * patch["faces"].get<std::size_t>() - appended.size());
  for (std::size_t i = 0; i < changed.size(); ++i)
    std::copy_n(corners.begin() + 3 * i, 3, tri.begin() + 3 * changed[i]);
  tri.insert(tri.end(), appended.begin(), appended.end());
  return tri;
}

// The faces of an OBJ file written by delmesh ("f a b c", from 1), from 0.
std::vector<std::uint32_t> obj_triangles(const std::string& text) {
  std::vector<std::uint32_t> tri;
  std::istringstream lines(text);
  for (std::string line; std::getline(lines, line);) {
    if (line.rfind("f ", 0) != 0) continue;
    std::istringstream f(line.substr(2));
    for (std::uint32_t v = 0; f >> v;) tri.push_back(v - 1);
  }
  return tri;
}

// The output's faces on the page are make's output faces, in its order,
// whether the page sends them as a patch on the input's (few changed: a
// noisy sphere, a bumpy torus) or whole (most changed: a torus knot).
TEST_F(cli_report, OutputFacesAreMakesWholeOrAsAPatch) {
  for (const auto& [family, patched] :
       {std::pair{"noisy-sphere", true}, {"bumpy-torus", true}, {"torus-knot", false}}) {
    SCOPED_TRACE(family);
    const fs::path in = tmp("in.obj"), made = tmp("made.obj"), html = tmp("page.html");
    ASSERT_EQ(run_delmesh({"generate", family, "--faces", "3000", "-o", in.string(), "--force"})
                  .exit_code,
              0);
    const RunResult r = run_delmesh({"report", in.string(), "-o", html.string(), "-q", "--force"});
    if (page_missing(r)) GTEST_SKIP() << "delmesh built without the report page";
    ASSERT_EQ(r.exit_code, 0) << r.describe();
    ASSERT_EQ(run_delmesh({"make", in.string(), "-o", made.string(), "-q", "--force"}).exit_code,
              0);
    const std::string page = read_bytes(html);
    const nlohmann::json data = parse_json(script_text(page, kDataOpen));
    EXPECT_EQ(data["meshes"]["output"]["triangle_patch"].is_null(), !patched);
    const std::vector<std::uint32_t> expected = obj_triangles(read_bytes(made));
    ASSERT_FALSE(expected.empty());
    EXPECT_EQ(page_output_triangles(data, script_text(page, kBlobsOpen)), expected);
  }
}

// Segments (6 floats each) as a sorted list of unordered endpoint pairs.
std::vector<std::array<float, 6>> segment_set(const std::vector<float>& v) {
  std::vector<std::array<float, 6>> out;
  for (std::size_t i = 0; i + 6 <= v.size(); i += 6) {
    std::array<float, 6> s;
    std::copy_n(v.begin() + static_cast<std::ptrdiff_t>(i), 6, s.begin());
    if (std::lexicographical_compare(s.begin() + 3, s.end(), s.begin(), s.begin() + 3))
      std::swap_ranges(s.begin(), s.begin() + 3, s.begin() + 3);
    out.push_back(s);
  }
  std::sort(out.begin(), out.end());
  return out;
}

// The output's layers take what they can from the input's (the corners of
// faces make left alone, the tests of edges between two of them): they must
// be what the same page shows for make's output read as an input, where
// every layer is computed afresh. Meshes where make leaves most faces alone
// (few NLD edges), changes most, and has a boundary kept or split; and the
// compare mode, where the faces left alone are found by comparing the files.
TEST_F(cli_report, OutputLayersAreTheOutputsOwnAsAnInput) {
  struct Case {
    const char* family;
    const char* faces;
    std::vector<std::string> options;
  };
  const std::vector<Case> cases = {
      {"noisy-sphere", "5000", {}},
      {"torus-knot", "3000", {}},
      {"hemisphere", "4000", {}},
      {"hemisphere", "4000", {"--boundary", "keep"}},
      {"planar-random", "3000", {"--feature-threshold", "0.9"}},
  };
  int both_kinds = 0;
  for (const Case& c : cases) {
    SCOPED_TRACE(fmt::format("{} {}", c.family, fmt::join(c.options, " ")));
    const fs::path in = tmp("in.ply"), out = tmp("out.ply");
    const fs::path made = tmp("made.html"), fresh = tmp("fresh.html"), compared = tmp("cmp.html");
    ASSERT_EQ(run_delmesh({"generate", c.family, "--faces", c.faces, "-o", in.string()}).exit_code,
              0);
    std::vector<std::string> make = {"make", in.string(), "-o", out.string(), "-q", "--force"};
    make.insert(make.end(), c.options.begin(), c.options.end());
    ASSERT_EQ(run_delmesh(make).exit_code, 0);
    std::vector<std::string> report = {"report", in.string(), "-o", made.string(), "-q"};
    report.insert(report.end(), c.options.begin(), c.options.end());
    const RunResult r = run_delmesh(report);
    if (page_missing(r)) GTEST_SKIP() << "delmesh built without the report page";
    ASSERT_EQ(r.exit_code, 0) << r.describe();
    std::vector<std::string> as_input = {"report", out.string(), "-o", fresh.string(), "-q"};
    as_input.insert(as_input.end(), c.options.begin(), c.options.end());
    ASSERT_EQ(run_delmesh(as_input).exit_code, 0);
    std::vector<std::string> compare = {"report", in.string(),       out.string(),
                                        "-o",     compared.string(), "-q"};
    compare.insert(compare.end(), c.options.begin(), c.options.end());
    ASSERT_EQ(run_delmesh(compare).exit_code, 0);

    const std::string fresh_blobs = script_text(read_bytes(fresh), kBlobsOpen);
    const nlohmann::json fresh_data = page_data(fresh);
    const nlohmann::json& own = fresh_data["meshes"]["input"];
    std::size_t changed_faces = 0;
    for (const fs::path& page : {made, compared}) {
      SCOPED_TRACE(page.filename().string());
      const std::string blobs = script_text(read_bytes(page), kBlobsOpen);
      const nlohmann::json data = page_data(page);
      const nlohmann::json& side = data["meshes"]["output"];
      EXPECT_EQ(side["angle_histogram"], own["angle_histogram"]);
      EXPECT_EQ(decode_array<float>(side["min_angle"], blobs),
                decode_array<float>(own["min_angle"], fresh_blobs));
      EXPECT_EQ(decode_array<std::uint8_t>(side["sign"], blobs),
                decode_array<std::uint8_t>(own["sign"], fresh_blobs));
      // Segments in edge order: a mesh read from a file numbers its edges
      // in its own way.
      EXPECT_EQ(segment_set(decode_array<float>(side["nld"], blobs)),
                segment_set(decode_array<float>(own["nld"], fresh_blobs)));
      EXPECT_EQ(segment_set(decode_array<float>(side["folded"], blobs)),
                segment_set(decode_array<float>(own["folded"], fresh_blobs)));
      const std::vector<std::uint32_t> tri = page_output_triangles(data, blobs);
      const std::vector<std::uint32_t> before =
          decode_array<std::uint32_t>(data["meshes"]["input"]["triangles"], blobs);
      changed_faces = 0;
      for (std::size_t f = 0; f < tri.size() / 3; ++f)
        changed_faces +=
            3 * f + 2 >= before.size() ||
            !std::equal(tri.begin() + 3 * f, tri.begin() + 3 * f + 3, before.begin() + 3 * f);
    }
    both_kinds += changed_faces > 0 && changed_faces < own["faces"].get<std::size_t>();
  }
  // Faces left alone beside changed ones, where the reuse stops.
  EXPECT_GE(both_kinds, 3);

  // A compared OUTPUT with a hole cut into the input (the faces around a
  // vertex of planar-random's slivers): the edges around the hole are
  // interior in the input but boundary in the output, so their tests are not
  // the input's, though the faces beside them are.
  const fs::path in = tmp("sphere.obj"), cut = tmp("cut.obj");
  const fs::path compared = tmp("cut-cmp.html"), fresh = tmp("cut.html");
  ASSERT_EQ(
      run_delmesh({"generate", "planar-random", "--faces", "2000", "-o", in.string()}).exit_code,
      0);
  std::istringstream lines(read_bytes(in));
  std::string text;
  int removed = 0;
  for (std::string line; std::getline(lines, line);) {
    std::istringstream words(line);
    std::vector<std::string> w{std::istream_iterator<std::string>(words), {}};
    if (!w.empty() && w[0] == "f" && std::find(w.begin() + 1, w.end(), "500") != w.end()) {
      ++removed;
      continue;
    }
    text += line + "\n";
  }
  ASSERT_GE(removed, 3);
  write_file(cut, text);
  ASSERT_EQ(
      run_delmesh({"report", in.string(), cut.string(), "-o", compared.string(), "-q"}).exit_code,
      0);
  ASSERT_EQ(run_delmesh({"report", cut.string(), "-o", fresh.string(), "-q", "--boundary", "split"})
                .exit_code,
            0);
  const nlohmann::json a = page_data(compared), b = page_data(fresh);
  const std::string a_blobs = script_text(read_bytes(compared), kBlobsOpen);
  const std::string b_blobs = script_text(read_bytes(fresh), kBlobsOpen);
  EXPECT_EQ(decode_array<std::uint8_t>(a["meshes"]["output"]["sign"], a_blobs),
            decode_array<std::uint8_t>(b["meshes"]["input"]["sign"], b_blobs));
  EXPECT_EQ(segment_set(decode_array<float>(a["meshes"]["output"]["nld"], a_blobs)),
            segment_set(decode_array<float>(b["meshes"]["input"]["nld"], b_blobs)));
  // Some edge of the hole's rim is NLD only as a boundary edge (obtuse).
  const auto whole = segment_set(decode_array<float>(a["meshes"]["input"]["nld"], a_blobs));
  const auto holed = segment_set(decode_array<float>(b["meshes"]["input"]["nld"], b_blobs));
  EXPECT_FALSE(std::includes(whole.begin(), whole.end(), holed.begin(), holed.end()));
}

// OBJ text with every vertex's coordinates times 2^e.
std::string scaled_obj(const std::string& obj, int e) {
  std::string text;
  std::istringstream lines(obj);
  for (std::string line; std::getline(lines, line);) {
    if (line.rfind("v ", 0) == 0) {
      std::istringstream v(line.substr(2));
      double x = 0, y = 0, z = 0;
      v >> x >> y >> z;
      line = fmt::format("v {} {} {}", std::ldexp(x, e), std::ldexp(y, e), std::ldexp(z, e));
    }
    text += line + "\n";
  }
  return text;
}

// Coordinates near the ends of the double range (2^-1000, 2^1000): the
// report runs, its largest distance to the input is the unit mesh's times
// the power of two, exactly, and the page's floats are the unit page's
// times a power of two, none overflowing or lost to underflow (the
// distances used to underflow to a refusal at 1e-300 and overflow beyond
// 1e150, and the page's floats to overflow beyond 1e38).
TEST_F(cli_report, PowerOfTwoScalesScaleTheDistanceExactly) {
  const fs::path unit = tmp("unit.obj");
  ASSERT_EQ(
      run_delmesh({"generate", "torus-knot", "--faces", "3000", "-o", unit.string()}).exit_code, 0);
  const auto run = [&](const fs::path& in) {
    return run_delmesh(
        {"report", in.string(), "-o", tmp("page.html").string(), "--json", "-q", "--force"});
  };
  const RunResult first = run(unit);
  if (page_missing(first)) GTEST_SKIP() << "delmesh built without the report page";
  ASSERT_EQ(first.exit_code, 0) << first.describe();
  const nlohmann::json base = parse_json(first.out);
  const std::string unit_page = read_bytes(tmp("page.html"));
  const nlohmann::json unit_data = parse_json(script_text(unit_page, kDataOpen));
  const std::string unit_blobs = script_text(unit_page, kBlobsOpen);
  EXPECT_EQ(unit_data["page_scale"], 1.0);
  const double d = base["report"]["max_distance_to_input"].get<double>();
  ASSERT_GT(d, 0.0);
  for (const int e : {-1000, 1000}) {
    SCOPED_TRACE(e);
    const fs::path scaled = tmp("scaled.obj");
    write_file(scaled, scaled_obj(read_bytes(unit), e));
    const RunResult r = run(scaled);
    ASSERT_EQ(r.exit_code, 0) << r.describe();
    const nlohmann::json s = parse_json(r.out);
    EXPECT_EQ(s["report"]["max_distance_to_input"].get<double>(), std::ldexp(d, e));
    EXPECT_EQ(s["report"]["nld_edges"], base["report"]["nld_edges"]);
    // The page's floats are the unit page's times a power of two (its
    // page_scale brings the extent near 1): finite, and the same shape.
    const std::string scaled_page = read_bytes(tmp("page.html"));
    const nlohmann::json data = parse_json(script_text(scaled_page, kDataOpen));
    const std::string blobs = script_text(scaled_page, kBlobsOpen);
    const double factor = data["page_scale"].get<double>() * std::ldexp(1.0, e);
    EXPECT_EQ(factor, std::exp2(std::round(std::log2(factor))));
    for (const auto& [side, key] :
         {std::pair{"input", "positions"}, {"input", "nld"}, {"output", "distance"}}) {
      const std::vector<float> a = decode_floats(unit_data["meshes"][side][key], unit_blobs);
      const std::vector<float> b = decode_floats(data["meshes"][side][key], blobs);
      ASSERT_EQ(a.size(), b.size()) << side << key;
      ASSERT_FALSE(a.empty()) << side << key;
      for (std::size_t i = 0; i < a.size(); ++i) {
        ASSERT_TRUE(std::isfinite(b[i]) && (a[i] == 0) == (b[i] == 0)) << side << key << i;
        ASSERT_EQ(b[i], static_cast<float>(a[i] * factor)) << side << key << i;
      }
    }
    EXPECT_FALSE(data["notes"].empty());
  }
  // At subnormal coordinates (the power of two that brings them near 1,
  // 2^1040, is no double): the report used to die (SIGFPE) and its note to
  // say 2^2147483647. make refuses such a mesh now (its split points would
  // lose bits), so the report that runs it says so and writes nothing; the
  // page of the mesh against itself is drawn. The coordinates have lost
  // bits, so only the page's soundness is checked.
  const fs::path tiny = tmp("subnormal.obj"), tiny_html = tmp("tiny.html");
  write_file(tiny, scaled_obj(read_bytes(unit), -1040));
  const RunResult refused = run_delmesh({"report", tiny.string(), "-o", tiny_html.string(), "-q"});
  EXPECT_EQ(refused.exit_code, 2) << refused.describe();
  EXPECT_NE(refused.err.find("subnormal"), std::string::npos) << refused.describe();
  EXPECT_FALSE(fs::exists(tiny_html));
  const RunResult r =
      run_delmesh({"report", tiny.string(), tiny.string(), "-o", tiny_html.string(), "-q"});
  ASSERT_EQ(r.exit_code, 0) << r.describe();
  const std::string tiny_page = read_bytes(tiny_html);
  const nlohmann::json data = parse_json(script_text(tiny_page, kDataOpen));
  EXPECT_EQ(data["page_scale"].get<double>(), std::ldexp(1.0, 1023));
  EXPECT_NE(data["notes"].dump().find("2^1023"), std::string::npos) << data["notes"].dump();
  const std::vector<float> p =
      decode_floats(data["meshes"]["input"]["positions"], script_text(tiny_page, kBlobsOpen));
  ASSERT_FALSE(p.empty());
  EXPECT_TRUE(std::all_of(p.begin(), p.end(), [](float x) { return std::isfinite(x); }));
  EXPECT_TRUE(std::any_of(p.begin(), p.end(), [](float x) { return x != 0; }));
}

// The page's data is a <script> element's text: a path holding "</script"
// would end it and one holding "<!--<script" would keep the real end tag
// from ending it. No '<' may reach the text; the JSON still gives the path.
TEST_F(cli_report, PathsWithScriptTagsStayInsideTheData) {
  fs::create_directory(tmp("x<"));
  for (const fs::path& in : {tmp("x<") / "script><b>.obj", tmp("a<!--<script>.obj")}) {
    const fs::path html = tmp("page.html");
    const std::string name = in.string();
    ASSERT_EQ(run_delmesh({"generate", "tetrahedron", "-o", in.string()}).exit_code, 0);
    const RunResult r = run_delmesh({"report", in.string(), "-o", html.string(), "-q", "--force"});
    if (page_missing(r)) GTEST_SKIP() << "delmesh built without the report page";
    ASSERT_EQ(r.exit_code, 0) << r.describe();
    const std::string text = script_text(read_bytes(html), kDataOpen);
    EXPECT_EQ(text.find('<'), std::string::npos) << name;
    EXPECT_EQ(parse_json(text)["stats"]["report"]["input_path"], in.string()) << name;
  }
}

TEST_F(cli_report, BadInputAndRefusedPathsWriteNothing) {
  const fs::path bad = tmp("bad.obj"), html = tmp("bad.html");
  write_file(bad, "v 0 0 0\nv 1 0 0\nf 1 2 3\n");
  const RunResult r = run_delmesh({"report", bad.string(), "-o", html.string()});
  if (page_missing(r)) GTEST_SKIP() << "delmesh built without the report page";
  EXPECT_EQ(r.exit_code, 2) << r.describe();
  EXPECT_FALSE(fs::exists(html));
  const fs::path in = tmp("knot.obj");
  ASSERT_EQ(run_delmesh({"generate", "torus-knot", "-o", in.string()}).exit_code, 0);
  EXPECT_EQ(run_delmesh({"report", in.string(), "-o", tmp("missing/x.html").string()}).exit_code,
            2);
  EXPECT_EQ(run_delmesh({"report", in.string(), "-o", in.string()}).exit_code, 2);
  // --json prints on stdout, so the page cannot go there as well.
  for (const char* out : {"-", "/dev/stdout"}) {
    const RunResult both = run_delmesh({"report", in.string(), "-o", out, "--json"});
    EXPECT_EQ(both.exit_code, 2) << both.describe();
    EXPECT_TRUE(both.out.empty()) << out;
    EXPECT_NE(both.err.find("standard output"), std::string::npos) << both.err;
  }
  EXPECT_EQ(list_dir(tmp()).size(), 2u);  // bad.obj, knot.obj
}

TEST_F(cli_report, ComparedMeshThatIsNotTheOutputMarksNothing) {
  const fs::path a = tmp("a.obj"), b = tmp("b.obj"), html = tmp("ab.html");
  ASSERT_EQ(run_delmesh({"generate", "torus-knot", "-o", a.string()}).exit_code, 0);
  ASSERT_EQ(run_delmesh({"generate", "noisy-sphere", "-o", b.string()}).exit_code, 0);
  const RunResult r =
      run_delmesh({"report", a.string(), b.string(), "-o", html.string(), "--json"});
  if (page_missing(r)) GTEST_SKIP() << "delmesh built without the report page";
  ASSERT_EQ(r.exit_code, 0) << r.describe();
  const nlohmann::json stats = parse_json(r.out);
  EXPECT_EQ(stats["report"]["mode"], "compare");
  EXPECT_EQ(stats["report"]["added_vertices"]["total"], 0);
  EXPECT_TRUE(stats["make"].is_null());
  EXPECT_TRUE(contains_ci(r.err, "not its output"));
  // The same faces 3 above: every vertex and face of it is at 3 from the
  // input, though the faces have the input's indices (found by review: the
  // faces were taken for the input's and nothing was measured, 0).
  const fs::path square = tmp("square.obj"), lifted = tmp("lifted.obj");
  write_file(square, "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3\nf 1 3 4\n");
  write_file(lifted, "v 0 0 3\nv 1 0 3\nv 1 1 3\nv 0 1 3\nf 1 2 3\nf 1 3 4\n");
  const RunResult moved = run_delmesh(
      {"report", square.string(), lifted.string(), "-o", html.string(), "--json", "--force"});
  ASSERT_EQ(moved.exit_code, 0) << moved.describe();
  EXPECT_EQ(parse_json(moved.out)["report"]["max_distance_to_input"].get<double>(), 3.0);
  const RunResult same = run_delmesh(
      {"report", square.string(), square.string(), "-o", html.string(), "--json", "--force"});
  ASSERT_EQ(same.exit_code, 0) << same.describe();
  EXPECT_EQ(parse_json(same.out)["report"]["max_distance_to_input"].get<double>(), 0.0);
}

TEST_F(cli_report, RenderWithoutChromiumExits2) {
  const fs::path in = tmp("knot.obj"), png = tmp("knot.png");
  ASSERT_EQ(run_delmesh({"generate", "torus-knot", "-o", in.string()}).exit_code, 0);
  ::setenv("DELMESH_CHROMIUM", tmp("no-such-chromium").c_str(), 1);
  const RunResult r = run_delmesh({"render", in.string(), "-o", png.string()});
  ::unsetenv("DELMESH_CHROMIUM");
  if (page_missing(r)) GTEST_SKIP() << "delmesh built without the report page";
  EXPECT_EQ(r.exit_code, 2) << r.describe();
  EXPECT_FALSE(fs::exists(png));
}

// The page is HTML: a name that says otherwise (a mesh's) is refused before
// the work, and a mesh already there is left alone, as render refuses a
// picture not named .png.
TEST_F(cli_report, APageNamedAsAMeshIsRefused) {
  const fs::path in = tmp("tet.obj"), mesh = tmp("page.obj");
  ASSERT_EQ(run_delmesh({"generate", "tetrahedron", "-o", in.string()}).exit_code, 0);
  write_file(mesh, "v 0 0 0\n");
  const RunResult r = run_delmesh({"report", in.string(), "-o", mesh.string(), "--force"});
  if (page_missing(r)) GTEST_SKIP() << "delmesh built without the report page";
  EXPECT_EQ(r.exit_code, 2) << r.describe();
  EXPECT_NE(r.err.find("name it .html"), std::string::npos) << r.err;
  EXPECT_EQ(read_bytes(mesh), "v 0 0 0\n");
  const fs::path upper = tmp("PAGE.HTM");
  EXPECT_EQ(run_delmesh({"report", in.string(), "-o", upper.string(), "-q"}).exit_code, 0);
  EXPECT_TRUE(fs::exists(upper));
}

// Whether process `pid` runs (a zombie no longer does).
bool running(pid_t pid) {
  std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
  std::string line;
  if (!std::getline(stat, line)) return false;
  const std::size_t close = line.rfind(')');
  return close != std::string::npos && close + 2 < line.size() && line[close + 2] != 'Z';
}

// Stopped by a signal while "Chromium" runs (here a script that starts a
// helper of its own, as Chromium does), render kills the whole process
// group, removes its temporary folder and dies of the signal: before, the
// folder stayed and both processes ran on under pid 1.
TEST_F(cli_report, RenderStoppedByASignalLeavesNothingRunningOrBehind) {
  const fs::path in = tmp("tet.obj"), png = tmp("tet.png"), pids = tmp("pids.txt");
  const fs::path fake = tmp("fake-chromium.sh"), temp = tmp("tmpdir");
  ASSERT_EQ(run_delmesh({"generate", "tetrahedron", "-o", in.string()}).exit_code, 0);
  write_file(fake, "#!/bin/sh\nsleep 1234 &\necho $! > " + pids.string() + ".part\necho $$ >> " +
                       pids.string() + ".part\nmv " + pids.string() + ".part " + pids.string() +
                       "\nexec sleep 1235\n");
  fs::permissions(fake, fs::perms::owner_all);
  fs::create_directory(temp);
  ::setenv("DELMESH_CHROMIUM", fake.c_str(), 1);
  ::setenv("TMPDIR", temp.c_str(), 1);
  std::vector<std::string> storage{DELMESH_EXE, "render", in.string(), "-o", png.string()};
  std::vector<char*> argv;
  for (auto& a : storage) argv.push_back(a.data());
  argv.push_back(nullptr);
  const pid_t pid = ::fork();
  if (pid == 0) {
    const int null = ::open("/dev/null", O_WRONLY);
    ::dup2(null, 1);
    ::dup2(null, 2);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  ::unsetenv("DELMESH_CHROMIUM");
  ::unsetenv("TMPDIR");
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (!fs::exists(pids) && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  ::kill(pid, SIGINT);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (WIFEXITED(status) && WEXITSTATUS(status) == 2)
    GTEST_SKIP() << "delmesh built without the report page";
  ASSERT_TRUE(fs::exists(pids)) << "the fake Chromium never ran";
  EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGINT) << status;
  EXPECT_TRUE(fs::is_empty(temp));
  EXPECT_FALSE(fs::exists(png));
  std::ifstream list(pids);
  pid_t helper = 0, script = 0;
  list >> helper >> script;
  ASSERT_GT(helper, 0);
  const auto gone = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while ((running(helper) || running(script)) && std::chrono::steady_clock::now() < gone)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  EXPECT_FALSE(running(helper));
  EXPECT_FALSE(running(script));
  if (running(helper)) ::kill(helper, SIGKILL);
  if (running(script)) ::kill(script, SIGKILL);
}

// Options that change nothing in the run are named, as make names them.
TEST_F(cli_report, OptionsWithoutEffectAreNamed) {
  const fs::path in = tmp("tet.obj"), page = tmp("tet.html"), png = tmp("tet.png");
  ASSERT_EQ(run_delmesh({"generate", "tetrahedron", "-o", in.string()}).exit_code, 0);
  const RunResult r =
      run_delmesh({"report", in.string(), "-o", page.string(), "--split-rule", "shell", "-q"});
  if (page_missing(r)) GTEST_SKIP() << "delmesh built without the report page";
  ASSERT_EQ(r.exit_code, 0) << r.describe();
  EXPECT_NE(r.err.find("--split-rule has no effect without --preserve-geometry"), std::string::npos)
      << r.err;
  const RunResult kept = run_delmesh({"report", in.string(), "-o", page.string(), "--force",
                                      "--split-rule", "shell", "--preserve-geometry", "-q"});
  ASSERT_EQ(kept.exit_code, 0) << kept.describe();
  EXPECT_EQ(kept.err.find("--split-rule"), std::string::npos) << kept.err;
  // The self-intersections are found only with --surface-report (the
  // warning comes before Chromium is looked for).
  ::setenv("DELMESH_CHROMIUM", tmp("no-such-chromium").c_str(), 1);
  const RunResult render =
      run_delmesh({"render", in.string(), "-o", png.string(), "--layers", "nld,selfint"});
  ::unsetenv("DELMESH_CHROMIUM");
  EXPECT_NE(render.err.find("--layers selfint draws nothing without --surface-report"),
            std::string::npos)
      << render.err;
}

}  // namespace
}  // namespace delmesh::cli_test
