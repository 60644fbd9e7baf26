#include "gmaw/core/output_manifest.h"

#include <filesystem>

#include <nlohmann/json.hpp>

#include "gmaw/core/errors.h"
#include "gmaw/core/file_io.h"
#include "gmaw/core/output_files.h"

namespace gmaw {

namespace fs = std::filesystem;

void WriteOutputManifest(const std::string& folder, const std::map<std::string, std::string>& files,
                         bool complete) {
  nlohmann::ordered_json manifest;
  manifest["schema"] = "gmaw-manifest/1";
  manifest["state"] = complete ? "complete" : "committing";
  manifest["files"] = nlohmann::ordered_json::object();
  for (const auto& [name, sha256] : files) manifest["files"][name] = sha256;
  WriteFileAtomically((fs::path(folder) / kManifestFileName).string(), manifest.dump(2) + "\n");
}

void CheckAgainstOutputManifest(const std::string& path) {
  const fs::path file(path);
  const fs::path manifest_path =
      (file.has_parent_path() ? file.parent_path() : fs::path(".")) / kManifestFileName;
  std::error_code error;
  if (!fs::exists(manifest_path, error)) return;
  const std::string where = manifest_path.string();
  nlohmann::json manifest;
  try {
    manifest = nlohmann::json::parse(ReadFile(where));
  } catch (const nlohmann::json::exception& failure) {
    throw UnusableResult(where + ": not a readable manifest (" + failure.what() +
                         "); the folder may hold a mixed set: run the pipeline again");
  }
  if (!manifest.is_object() || manifest.value("schema", "") != "gmaw-manifest/1" ||
      !manifest.contains("files") || !manifest["files"].is_object()) {
    throw UnusableResult(where + ": not a gmaw-manifest/1 document");
  }
  if (manifest.value("state", "") != "complete") {
    throw UnusableResult(where + ": the run that wrote this folder did not finish putting "
                         "its files in place (state \"" + manifest.value("state", "") +
                         "\"): " + path + " may belong to another run; run the pipeline again");
  }
  const std::string name = file.filename().string();
  const auto& files = manifest["files"];
  if (!files.contains(name) || !files[name].is_string()) {
    throw UnusableResult(path + ": not listed in " + where +
                         ": it is not a file of the run that wrote the folder");
  }
  const std::string sha256 = Sha256OfFile(path);
  if (files[name].get<std::string>() != sha256) {
    throw UnusableResult(path + ": its sha256 " + sha256.substr(0, 12) + " is not the " +
                         files[name].get<std::string>().substr(0, 12) + " that " + where +
                         " lists: the folder holds a mixed set (the file was changed or comes "
                         "from another run)");
  }
}

}  // namespace gmaw
