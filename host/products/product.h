// What each product of a bake returns: the files it wrote, its section of the manifest, its warnings and its
// timings. host/batch/bake.cpp runs the products in order and gathers these into the manifest (host/batch/manifest.h).
#pragma once
#include <filesystem>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "stages/environment.h"
#include "batch/job_schema.h"
#include "batch/manifest.h"

namespace envbake {

class ClRuntime;

// What every product reads: the device, the job, its resolved environment and the folder it writes into.
struct ProductContext {
  ClRuntime& cl;
  const Job& job;
  const Environment& env;
  std::filesystem::path dir;
  std::function<void(const std::string&)> stage;  // progress: the stage starting

  void say(const std::string& s) const {
    if (stage) stage(s);
  }
};

struct ProductResult {
  std::vector<ManifestFile> files;
  nlohmann::ordered_json section;  // null: the product has no section of its own (gltf_light, preview)
  std::vector<std::string> warnings;
  std::vector<std::pair<std::string, double>> timings_ms;

  void addFiles(const nlohmann::ordered_json& entries) {
    for (const auto& e : entries) files.push_back(manifestFile(e));
  }
};

// Throws naming the product when a baked value is NaN or infinite (an internal error: the inputs are sanitised).
void requireFinite(const std::vector<float>& values, const std::string& what);

}  // namespace envbake
