// Mutation fuzzer for motif::urdf::load (scripts/fuzz_urdf.sh builds it under ASan+UBSan):
// mutates the shipped URDFs (byte flips, numbers replaced by nan/inf/-1/huge, tags and
// attributes deleted, duplicated or swapped), loads a random base/tip pair of link names and
// accepts only a result or std::invalid_argument. Anything else (another exception, a crash,
// a sanitizer report) stops the run. Usage: fuzz_urdf SECONDS SEED FILE...
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <motif/core/random.hpp>
#include <motif/urdf/urdf.hpp>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

namespace {

std::string mutate(std::string s, motif::Xoshiro256& g) {
  auto pick = [&](std::size_t n) {
    return static_cast<std::size_t>(g.uniform() * static_cast<double>(n)) % std::max<std::size_t>(n, 1);
  };
  const int edits = 1 + static_cast<int>(pick(4));
  static const char* numbers[] = {"nan",    "-nan",   "inf", "-inf", "-1",  "0",    "1e308",
                                  "-1e308", "1e-320", "",    "x",    "1 2", "0 0 0"};
  static const char* tags[] = {"<joint",
                               "</joint>",
                               "<link",
                               "</link>",
                               "<parent",
                               "<child",
                               "<origin",
                               "<limit",
                               "<axis",
                               "<inertial>",
                               "<collision>",
                               "<geometry>",
                               "<box",
                               "<cylinder",
                               "<sphere",
                               "<mesh filename=\"m\"/>",
                               "type=\"floating\"",
                               "type=\"planar\"",
                               "type=\"fixed\"",
                               "type=\"prismatic\"",
                               "\"",
                               ">",
                               "/>"};
  for (int e = 0; e < edits && !s.empty(); ++e) {
    const std::size_t at = pick(s.size());
    switch (pick(6)) {
      case 0:  // flip a byte
        s[at] = static_cast<char>(32 + pick(95));
        break;
      case 1: {  // replace a number
        static const std::regex number(R"(-?[0-9]+\.?[0-9]*(e-?[0-9]+)?)");
        std::vector<std::pair<std::size_t, std::size_t>> spans;
        for (auto it = std::sregex_iterator(s.begin(), s.end(), number); it != std::sregex_iterator(); ++it)
          spans.emplace_back(static_cast<std::size_t>(it->position()), static_cast<std::size_t>(it->length()));
        if (spans.empty()) break;
        const auto [p, n] = spans[pick(spans.size())];
        s.replace(p, n, numbers[pick(std::size(numbers))]);
        break;
      }
      case 2:  // delete a span
        s.erase(at, pick(200));
        break;
      case 3:  // duplicate a span
        s.insert(at, s.substr(pick(s.size()), pick(300)));
        break;
      case 4:  // insert a tag fragment
        s.insert(at, tags[pick(std::size(tags))]);
        break;
      default: {  // swap two link names in a parent/child attribute
        static const std::regex link_attr(R"(link=\"([^\"]*)\")");
        std::vector<std::string> names;
        for (auto it = std::sregex_iterator(s.begin(), s.end(), link_attr); it != std::sregex_iterator(); ++it)
          names.push_back((*it)[1]);
        if (names.size() < 2) break;
        const std::string from = "link=\"" + names[pick(names.size())] + "\"";
        const std::size_t where = s.find(from);
        if (where != std::string::npos) s.replace(where, from.size(), "link=\"" + names[pick(names.size())] + "\"");
      }
    }
  }
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 4) {
    std::cerr << "usage: fuzz_urdf SECONDS SEED FILE...\n";
    return 2;
  }
  const double seconds = std::stod(argv[1]);
  motif::Xoshiro256 g(std::stoull(argv[2]));
  std::vector<std::string> originals;
  for (int i = 3; i < argc; ++i) {
    std::ifstream in(argv[i]);
    std::stringstream ss;
    ss << in.rdbuf();
    originals.push_back(ss.str());
  }
  std::cerr.setstate(std::ios::failbit);  // urdfdom's console messages
  const std::string path = "/tmp/motif_fuzz_urdf_" + std::to_string(::getpid()) + ".urdf";
  const auto start = std::chrono::steady_clock::now();
  long tried = 0, loaded = 0, rejected = 0;
  while (std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() < seconds) {
    const std::string xml = mutate(originals[static_cast<std::size_t>(tried) % originals.size()], g);
    std::ofstream(path) << xml;
    static const std::regex link_name(R"(<link\s+name=\"([^\"]*)\")");
    std::vector<std::string> names;
    for (auto it = std::sregex_iterator(xml.begin(), xml.end(), link_name); it != std::sregex_iterator(); ++it)
      names.push_back((*it)[1]);
    if (names.empty()) names.push_back("none");
    const std::string base = names[static_cast<std::size_t>(g.uniform() * 3) % names.size()];
    const std::string tip =
        names[static_cast<std::size_t>(g.uniform() * static_cast<double>(names.size())) % names.size()];
    ++tried;
    try {
      const auto r = motif::urdf::load(path, base, tip);
      ++loaded;
    } catch (const std::invalid_argument&) {
      ++rejected;
    }
  }
  std::remove(path.c_str());
  std::printf(
      "fuzz_urdf: %ld mutated URDFs tried in %.0f s: %ld loaded, %ld rejected with std::invalid_argument, 0 crashes\n",
      tried, seconds, loaded, rejected);
  return 0;
}
