#pragma once
// What a restart may change in the case. A checkpoint keeps a copy of the case it was
// written under; a restart compares the case it is given with that copy, key by key,
// and refuses changes to anything the saved state was computed with, unless the user
// names the key (--allow-changed).
#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace partita {

// Every scalar of a case as "dotted.key" -> its text ("list[2]" for list items, "~" for null).
std::map<std::string, std::string> flatten_case(const YAML::Node& root);

// Keys a continued run may change freely: how many steps, the run's deadlines and
// progress line, post-processing, and per node its executable, threads and output.
bool free_on_restart(const std::string& key);

// Whether --allow-changed's `allowed` (keys, or whole sections: "time") names `key`.
bool allowed_on_restart(const std::string& key, const std::vector<std::string>& allowed);

// The changes from `before` to `now` a restart must not make, one line each
// ("key: old -> new"); `allowed` names keys (or whole sections: "nodes.fluid.flow")
// the user lets change.
std::vector<std::string> restart_case_changes(const YAML::Node& before, const YAML::Node& now,
                                              const std::vector<std::string>& allowed);

// Compares the case file `case_file` with the copy a checkpoint kept in `restart_dir`
// (case.yaml, whose FNV-1a hash `expected_hash` the coordinator's state records); throws
// a ConfigError listing every change that is not allowed, or naming a copy that was
// altered after it was written.
void check_restart_case(const std::string& restart_dir, std::uint64_t expected_hash, const std::string& case_file,
                        const std::vector<std::string>& allowed);

}  // namespace partita
