// The layering of src/emdem: every folder is a layer (CMake's EMDEM_LAYERS, lowest first), and
// a file may include only its own layer and the ones below it. The electrical network reads the
// contacts through engine/contacts.hpp, never the stepper.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

std::vector<std::string> layers() {
  std::vector<std::string> out;
  std::stringstream ss(EMDEM_LAYERS);
  std::string l;
  while (std::getline(ss, l, ',')) out.push_back(l);
  return out;
}

struct Include {
  std::string file, target;  // the including file (relative to src/emdem) and "folder/name.hpp"
  int line;
};

std::vector<Include> includes(const fs::path& root) {
  std::vector<Include> out;
  const std::regex re(R"re(^\s*#\s*include\s*"emdem/([^"]+)")re");
  for (const auto& e : fs::recursive_directory_iterator(root)) {
    if (!e.is_regular_file()) continue;
    const std::string ext = e.path().extension().string();
    if (ext != ".hpp" && ext != ".cpp") continue;
    std::ifstream f(e.path());
    std::string line;
    int n = 0;
    while (std::getline(f, line)) {
      ++n;
      std::smatch m;
      if (std::regex_search(line, m, re)) out.push_back({fs::relative(e.path(), root).string(), m[1].str(), n});
    }
  }
  return out;
}

std::string folder(const std::string& rel) { return rel.substr(0, rel.find('/')); }

// One message per include that names a folder outside the layers or a higher layer.
std::vector<std::string> upward(const std::vector<Include>& inc, const std::vector<std::string>& ls) {
  std::map<std::string, std::size_t> rank;
  for (std::size_t k = 0; k < ls.size(); ++k) rank[ls[k]] = k;
  std::vector<std::string> out;
  for (const Include& i : inc) {
    const std::string from = folder(i.file), to = folder(i.target);
    const std::string at = "src/emdem/" + i.file + ":" + std::to_string(i.line) + ": ";
    if (!rank.count(from) || !rank.count(to))
      out.push_back(at + "includes emdem/" + i.target + " outside the layers of EMDEM_LAYERS");
    else if (rank[to] > rank[from])
      out.push_back(at + "layer '" + from + "' includes emdem/" + i.target + " from the higher layer '" + to + "'");
  }
  return out;
}

}  // namespace

TEST(Layers, EveryFolderIsALayer) {
  const auto ls = layers();
  ASSERT_GE(ls.size(), 5u);
  for (const auto& e : fs::directory_iterator(fs::path(EMDEM_SOURCE_DIR) / "src/emdem"))
    if (e.is_directory()) {
      EXPECT_NE(std::find(ls.begin(), ls.end(), e.path().filename().string()), ls.end())
          << "src/emdem/" << e.path().filename().string() << " is not in EMDEM_LAYERS (CMakeLists.txt)";
    }
}

TEST(Layers, NoIncludePointsUp) {
  const auto inc = includes(fs::path(EMDEM_SOURCE_DIR) / "src/emdem");
  ASSERT_GT(inc.size(), 50u);  // the scan found the sources
  for (const std::string& v : upward(inc, layers())) ADD_FAILURE() << v;
}

TEST(Layers, ProbesReadContactsNotTheStepper) {
  for (const Include& i : includes(fs::path(EMDEM_SOURCE_DIR) / "src/emdem")) {
    const std::string from = folder(i.file);
    if (from == "electric") {
      EXPECT_NE(i.target, "engine/stepper.hpp") << "src/emdem/" << i.file << ":" << i.line
                                                << ": the network reads engine/contacts.hpp, not the stepper";
    }
  }
}

TEST(Layers, CheckCatchesAnUpwardInclude) {
  const std::vector<Include> made_up = {{"engine/stepper.cpp", "io/case.hpp", 3},
                                        {"io/case.cpp", "engine/world.hpp", 4},
                                        {"core/units.cpp", "core/units.hpp", 1},
                                        {"engine/world.hpp", "nowhere/x.hpp", 5}};
  const auto v = upward(made_up, layers());
  ASSERT_EQ(v.size(), 2u);
  EXPECT_NE(v[0].find("src/emdem/engine/stepper.cpp:3: layer 'engine' includes emdem/io/case.hpp"), std::string::npos) << v[0];
  EXPECT_NE(v[1].find("outside the layers"), std::string::npos) << v[1];
}
