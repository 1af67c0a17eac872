#include "partita/coordinator/restart_case.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <fstream>
#include <iterator>
#include <set>

#include "partita/coupling/case_file.hpp"
#include "partita/coupling/state_io.hpp"

namespace partita {
namespace {

void flatten(const YAML::Node& node, const std::string& path, std::map<std::string, std::string>& out) {
  switch (node.Type()) {
    case YAML::NodeType::Map:
      for (const auto& kv : node) {
        const std::string key = kv.first.as<std::string>();
        flatten(kv.second, path.empty() ? key : path + "." + key, out);
      }
      if (node.size() == 0) out[path] = "{}";
      break;
    case YAML::NodeType::Sequence:
      for (std::size_t i = 0; i < node.size(); ++i) flatten(node[i], fmt::format("{}[{}]", path, i), out);
      if (node.size() == 0) out[path] = "[]";
      break;
    case YAML::NodeType::Scalar: out[path] = node.Scalar(); break;
    default: out[path] = "~"; break;
  }
}

// "a.b[2].c" -> {"a", "b", "c"}
std::vector<std::string> segments(const std::string& key) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : key) {
    if (c == '.' || c == '[') {
      if (!cur.empty()) out.push_back(cur);
      cur.clear();
      if (c == '[') cur = "[";
    } else {
      cur += c;
    }
  }
  if (!cur.empty()) out.push_back(cur);
  return out;
}

bool under(const std::string& key, const std::string& section) {
  return key == section || (key.rfind(section, 0) == 0 && (key[section.size()] == '.' || key[section.size()] == '['));
}

}  // namespace

std::map<std::string, std::string> flatten_case(const YAML::Node& root) {
  std::map<std::string, std::string> out;
  flatten(root, "", out);
  return out;
}

bool free_on_restart(const std::string& key) {
  const auto s = segments(key);
  if (s.empty()) return true;
  if (s[0] == "run" || s[0] == "postprocess" || s[0] == "description" || s[0] == "case_directory") return true;
  if (s[0] == "time") return s.size() > 1 && s[1] == "steps";  // a run continues in legs
  if (s[0] == "nodes" && s.size() > 2) {
    if (s[2] == "executable" || s[2] == "output") return true;
    for (std::size_t i = 2; i < s.size(); ++i)
      if (s[i] == "threads") return true;  // the same answer on any number of threads
  }
  return false;
}

bool allowed_on_restart(const std::string& key, const std::vector<std::string>& allowed) {
  return std::any_of(allowed.begin(), allowed.end(), [&](const std::string& section) { return under(key, section); });
}

std::vector<std::string> restart_case_changes(const YAML::Node& before, const YAML::Node& now,
                                              const std::vector<std::string>& allowed) {
  const auto a = flatten_case(before), b = flatten_case(now);
  std::set<std::string> keys;
  for (const auto& kv : a) keys.insert(kv.first);
  for (const auto& kv : b) keys.insert(kv.first);
  std::vector<std::string> out;
  for (const auto& key : keys) {
    const auto ia = a.find(key), ib = b.find(key);
    const std::string va = ia == a.end() ? "(absent)" : ia->second, vb = ib == b.end() ? "(absent)" : ib->second;
    if (va == vb || free_on_restart(key)) continue;
    if (!allowed_on_restart(key, allowed)) out.push_back(fmt::format("{}: {} -> {}", key, va, vb));
  }
  return out;
}

void check_restart_case(const std::string& restart_dir, std::uint64_t expected_hash, const std::string& case_file,
                        const std::vector<std::string>& allowed) {
  const std::string copy = restart_dir + "/case.yaml";
  std::ifstream in(copy, std::ios::binary);
  if (!in) throw ConfigError(fmt::format("restart from {}: its case.yaml, the case it was written under, is missing", restart_dir));
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (fnv1a64(text.data(), text.size()) != expected_hash)
    throw ConfigError(fmt::format("{}: checksum mismatch, the file was changed or damaged after the checkpoint was written", copy));
  YAML::Node before, now;
  try {
    before = YAML::Load(text);
    now = YAML::LoadFile(case_file);
  } catch (const YAML::Exception& e) {
    throw ConfigError(fmt::format("restart from {}: cannot compare {} with {}: {}", restart_dir, case_file, copy, e.what()));
  }
  const auto changes = restart_case_changes(before, now, allowed);
  if (changes.empty()) return;
  std::string list;
  for (const auto& c : changes) list += "\n  " + c;
  throw ConfigError(fmt::format(
      "restart from {}: {} changes keys that the saved state was computed with (the checkpoint's case is {}):{}\n"
      "restore them, or give --allow-changed KEY for each to continue with the new value",
      restart_dir, case_file, copy, list));
}

}  // namespace partita
