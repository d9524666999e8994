// The layering rules of CONVENTIONS.md, checked on the source tree: algorithm code (common/
// outside common/bus, and sim/model) includes no Fast DDS header, no generated topic header
// (msg/...) and no bus header; and no generated code is kept under idl/ (it is generated into the
// build tree at build time).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

fs::path source_dir() {
  const char* d = std::getenv("TP_SOURCE_DIR");
  return d ? fs::path(d) : fs::path();
}

bool is_source(const fs::path& p) {
  const auto e = p.extension().string();
  return e == ".hpp" || e == ".cpp" || e == ".h" || e == ".cc" || e == ".cxx" || e == ".hh" ||
         e == ".ipp" || e == ".inl";
}

struct Scan {
  std::size_t files = 0;
  std::vector<std::string> violations;  ///< "path:line: include"
};

/// Every #include of a forbidden prefix in the source files below `root`, except below the
/// directories in `allowed` (relative to `root`).
Scan forbidden_includes(const fs::path& root, const std::vector<fs::path>& allowed) {
  static const std::regex include_re(R"(^\s*#\s*include\s*[<"]([^>"]+)[>"])");
  static const std::vector<std::string> forbidden = {"fastdds/", "fastrtps/", "fastcdr/", "msg/",
                                                     "bus/"};
  Scan scan;
  for (auto it = fs::recursive_directory_iterator(root); it != fs::recursive_directory_iterator();
       ++it) {
    const auto rel = fs::relative(it->path(), root);
    bool skip = false;
    for (const auto& a : allowed) {
      if (rel == a) skip = true;
    }
    if (skip) {
      if (it->is_directory()) it.disable_recursion_pending();
      continue;
    }
    if (!it->is_regular_file() || !is_source(it->path())) continue;
    ++scan.files;
    std::ifstream f(it->path());
    std::string line;
    for (int n = 1; std::getline(f, line); ++n) {
      std::smatch m;
      if (!std::regex_search(line, m, include_re)) continue;
      const std::string inc = m[1];
      // The topic names and the topic table are plain C++ (checked below): the keystore tool
      // derives permissions from them.
      if (inc == "bus/topics.hpp" || inc == "bus/topic_table.hpp") continue;
      for (const auto& bad : forbidden) {
        if (inc.rfind(bad, 0) == 0) {
          scan.violations.push_back(it->path().string() + ":" + std::to_string(n) + ": " + inc);
        }
      }
    }
  }
  return scan;
}

/// Generated topic code (fastddsgen output) found below `root`.
std::vector<std::string> generated_files(const fs::path& root) {
  std::vector<std::string> found;
  for (const auto& e : fs::recursive_directory_iterator(root)) {
    if (!e.is_regular_file()) continue;
    const std::string name = e.path().filename().string();
    const auto ext = e.path().extension().string();
    if (name.find("PubSubTypes.") != std::string::npos ||
        name.find("TypeObject.") != std::string::npos || ext == ".cxx") {
      found.push_back(e.path().string());
    }
  }
  return found;
}

std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += "  " + x + "\n";
  return s;
}

class Layering : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_FALSE(source_dir().empty()) << "TP_SOURCE_DIR is not set (run through ctest)";
    ASSERT_TRUE(fs::is_directory(source_dir() / "common")) << source_dir();
  }
};

/// A throw-away tree for checking that the checks themselves see a violation.
struct TempTree {
  fs::path root = fs::path(::testing::TempDir()) / ("tp_layering_" + std::to_string(::getpid()));
  TempTree() {
    fs::remove_all(root);
    fs::create_directories(root);
  }
  ~TempTree() { fs::remove_all(root); }
  void write(const fs::path& rel, const std::string& text) const {
    fs::create_directories((root / rel).parent_path());
    std::ofstream(root / rel) << text;
  }
};

}  // namespace

TEST_F(Layering, TheCheckFindsEachKindOfForbiddenInclude) {
  TempTree t;
  t.write("guidance/a.hpp", "#include <fastdds/dds/topic/Topic.hpp>\n");
  t.write("guidance/b.cpp", "  #  include \"msg/nav.h\"\n");
  t.write("control/c.hpp", "#include <fastcdr/Cdr.h>\n#include <fastrtps/config.h>\n");
  t.write("control/d.cpp", "#include \"bus/bus.hpp\"\n");
  t.write("control/ok.cpp", "#include \"guidance/path.hpp\"\n// #include <fastdds/x.hpp>\n");
  t.write("bus/e.cpp", "#include <fastdds/dds/topic/Topic.hpp>\n");  // allowed there
  const Scan s = forbidden_includes(t.root, {"bus"});
  EXPECT_EQ(s.files, 5u);
  EXPECT_EQ(s.violations.size(), 5u) << join(s.violations);
}

TEST_F(Layering, TheCheckFindsGeneratedCode) {
  TempTree t;
  t.write("nav.idl", "module tp {};\n");
  t.write("CMakeLists.txt", "\n");
  t.write("navPubSubTypes.h", "\n");
  t.write("sub/navTypeObject.cxx", "\n");
  t.write("nav.cxx", "\n");
  EXPECT_EQ(generated_files(t.root).size(), 3u) << join(generated_files(t.root));
}

TEST_F(Layering, AlgorithmLibrariesIncludeNoDdsOrGeneratedHeaders) {
  const Scan s = forbidden_includes(source_dir() / "common", {"bus"});
  EXPECT_GT(s.files, 20u) << "too few files scanned: wrong TP_SOURCE_DIR?";
  EXPECT_TRUE(s.violations.empty()) << "only common/bus may use DDS:\n" << join(s.violations);
}

TEST_F(Layering, TheTopicTableHeadersIncludeNoDds) {
  for (const char* h : {"topics.hpp", "topic_table.hpp", "topic_table.cpp"}) {
    std::ifstream f(source_dir() / "common" / "bus" / h);
    ASSERT_TRUE(f.good()) << h;
    static const std::regex include_re(R"(^\s*#\s*include\s*[<"]([^>"]+)[>"])");
    std::string line;
    while (std::getline(f, line)) {
      std::smatch m;
      if (!std::regex_search(line, m, include_re)) continue;
      const std::string inc = m[1];
      EXPECT_TRUE(inc.find('/') == std::string::npos || inc.rfind("bus/topic", 0) == 0)
          << h << " includes " << inc;
    }
  }
}

TEST_F(Layering, PlantModelIncludesNoDdsOrGeneratedHeaders) {
  const Scan s = forbidden_includes(source_dir() / "sim" / "model", {});
  EXPECT_GT(s.files, 5u) << "too few files scanned";
  EXPECT_TRUE(s.violations.empty()) << "sim/model must stay DDS-free:\n" << join(s.violations);
}

TEST_F(Layering, NoGeneratedCodeUnderIdl) {
  const fs::path idl = source_dir() / "idl";
  ASSERT_TRUE(fs::is_directory(idl));
  std::size_t idl_files = 0;
  for (const auto& e : fs::directory_iterator(idl)) idl_files += e.path().extension() == ".idl";
  EXPECT_GE(idl_files, 5u);
  const auto gen = generated_files(idl);
  EXPECT_TRUE(gen.empty()) << "fastddsgen output belongs in the build tree:\n" << join(gen);
}
